//! One update of the hand (paper §Hand Deformation): the skeleton
//! articulates to the joint angles and the sweeps follow it ([`Posed`]);
//! then the [`Pipeline`] runs the stages on that one value, in order:
//! Eq. (1) and blending → the palm-control surface and Eq. (2) → folding →
//! collision detection and response (the thumb on the fingers resolved on
//! the skin) → the flesh's volume given back (then folding and the response
//! once more, and a last volume step) → crumpled skin smoothed out (and one
//! more volume step) → normals. Everything that does not
//! depend on the pose (bindings, weights, primitives, welding) is built once
//! with the pipeline, and every buffer an update writes is allocated then.

use glam::{Quat, Vec3, Vec3A};

use crate::geom::weld::WeldedMesh;
use crate::geom::Frame;
use crate::hand::baseline::skinning::{Method, Skinning};
use crate::hand::error::HandError;
use crate::hand::model::dof::{Bends, Pose};
use crate::hand::model::mesh::{compute_normals, Mesh, WeldMap};
use crate::hand::model::skeleton::{Digit, Rig, BONE_COUNT, JOINT_COUNT};
use crate::hand::stages::binding::{self, Bindings};
use crate::hand::stages::collide::skin::SKIN_SOFT_AGAIN;
use crate::hand::stages::collide::{Collisions, Response, Settings, SkinContact};
use crate::hand::stages::flesh::{Flesh, BULGE_SOFT};
use crate::hand::stages::fold::Folding;
use crate::hand::stages::palm::Palm;
use crate::hand::stages::relax::Relax;
use crate::hand::stages::sweep::Sweep;

/// The posed skeleton: the joint angles, the bone frames and joint centres
/// they give, and the five sweeps through them. Every stage reads this one
/// value.
#[derive(Debug, Clone)]
pub struct Posed {
    /// The joint angles, in the order of [`crate::hand::model::dof::DOFS`].
    pub angles: Pose,
    /// How bent each joint is.
    pub bends: Bends,
    /// Bone frames (see [`BONE_COUNT`]).
    pub frames: [Frame; BONE_COUNT],
    /// Joint centres, in the order of [`crate::hand::JointId`].
    pub joints: [Vec3; JOINT_COUNT],
    /// The five sweeps, thumb first.
    pub sweeps: [Sweep; 5],
    /// Key-frame scratch for rebuilding a sweep.
    keys: Vec<Frame>,
}

impl Posed {
    /// The rig at its rest pose.
    #[must_use]
    pub fn rest(rig: &Rig) -> Posed {
        let mut posed = Posed {
            angles: rig.rest_pose,
            bends: Bends::new(&rig.rest_pose, &rig.rest_pose),
            frames: [Frame::IDENTITY; BONE_COUNT],
            joints: [Vec3::ZERO; JOINT_COUNT],
            sweeps: Digit::ALL.map(|d| Sweep::new(rig, d)),
            keys: Vec::with_capacity(12),
        };
        rig.pose(&posed.angles, &mut posed.frames, &mut posed.joints);
        posed
    }

    /// Poses the skeleton and the sweeps at `angles`. Allocates nothing.
    pub fn pose(&mut self, rig: &Rig, angles: &Pose) {
        self.angles = *angles;
        self.bends = Bends::new(angles, &rig.rest_pose);
        rig.pose(angles, &mut self.frames, &mut self.joints);
        self.follow(rig);
    }

    /// [`Posed::pose`] with bone `bone` (and the bones below it on its
    /// digit) turned by `angle` radians about its own axis, past any limit:
    /// no DOF twists a phalanx, so this shows what a method does to a
    /// twisted limb.
    pub fn pose_twisted(&mut self, rig: &Rig, angles: &Pose, bone: usize, angle: f32) {
        self.angles = *angles;
        self.bends = Bends::new(angles, &rig.rest_pose);
        rig.pose(angles, &mut self.frames, &mut self.joints);
        if bone < BONE_COUNT && angle.is_finite() {
            let base = self.frames[bone];
            let turn = Quat::from_axis_angle(base.y_axis(), angle);
            let digit = rig.bones[bone].digit;
            for b in bone..BONE_COUNT {
                let spec = rig.bones[b];
                if spec.digit != digit {
                    break;
                }
                let f = &mut self.frames[b];
                f.rotation = (turn * f.rotation).normalize();
                f.origin = base.origin + turn * (f.origin - base.origin);
                let end = spec.end.index();
                self.joints[end] = base.origin + turn * (self.joints[end] - base.origin);
            }
        }
        self.follow(rig);
    }

    /// Rebuilds the sweeps through the current frames and joints.
    fn follow(&mut self, rig: &Rig) {
        for s in &mut self.sweeps {
            s.update(rig, &self.frames, &self.joints, &mut self.keys);
        }
    }
}

/// Switches of the deformation pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Rebuild the palm from the palm-control surface (default on). Off, the
    /// palm follows the sweeps alone and crushes as in the paper's Fig. 2(f).
    pub palm_surface: bool,
    /// Project skin that crosses a joint's cross-sectional plane back to its
    /// side (default on; [`crate::hand::stages::fold`]).
    pub fold_at_joints: bool,
    /// Push skin out of contacts and objects (default on;
    /// [`crate::hand::stages::collide`]). Off, contacts are still reported.
    pub resolve_collisions: bool,
    /// Give every phalanx and the palm their rest volume back after folding
    /// and the response, as a bulge beside creases and contacts (default on;
    /// [`crate::hand::stages::flesh`]).
    pub keep_volume: bool,
    /// Smooth out skin the other stages leave crumpled, whose triangles
    /// cross (default on; [`crate::hand::stages::relax`]).
    pub relax_crumples: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            palm_surface: true,
            fold_at_joints: true,
            resolve_collisions: true,
            keep_volume: true,
            relax_crumples: true,
        }
    }
}

/// The stages of one hand, built once from its rest mesh and rig, and the
/// buffers every update writes.
#[derive(Debug, Clone)]
pub struct Pipeline {
    pub(crate) bindings: Bindings,
    pub(crate) palm: Palm,
    pub(crate) folding: Folding,
    pub(crate) collisions: Collisions,
    response: Response,
    pub(crate) skin: SkinContact,
    flesh: Flesh,
    relax: Relax,
    pub(crate) skinning: Skinning,
    weld: WeldMap,
    pub(crate) options: Options,
    /// Sweeps (the paper) or a skinning baseline.
    pub(crate) method: Method,
    // Output, allocated once.
    deformed: Vec<Vec3>,
    scratch: Vec<Vec3A>,
    positions: Vec<f32>,
    normals: Vec<f32>,
    joint_positions: Vec<f32>,
}

impl Pipeline {
    /// Binds `mesh` to the rig's sweeps (at rest, in `rest`) and builds
    /// every stage. Refuses meshes that are not hands.
    pub fn new(mesh: &Mesh, rig: &Rig, rest: &Posed) -> Result<Pipeline, HandError> {
        let mut bindings = binding::bind(&mesh.positions, &rest.sweeps);
        check_is_hand(mesh, &bindings, &rest.sweeps)?;
        let n = mesh.positions.len();
        let weld = WeldMap::new(&mesh.positions);
        let welded = WeldedMesh::new(&mesh.positions, &mesh.indices, &weld.canonical);
        binding::smooth_thumb_weights(
            &mut bindings,
            &mesh.positions,
            &welded,
            &weld.canonical,
            &rest.sweeps,
        );
        let mut rest_normals = vec![0.0; 3 * n];
        compute_normals(
            &mesh.positions,
            &mesh.indices,
            &weld,
            &mut vec![Vec3A::ZERO; n],
            &mut rest_normals,
        );
        let palm = Palm::new(mesh, rig, &bindings, &rest_normals)?;
        let folding = Folding::new(rig, &rest.sweeps, &bindings);
        let collisions = Collisions::new(
            &mesh.positions,
            &rest.sweeps,
            &bindings,
            &palm,
            Settings::default(),
        )?;
        let response = Response::new(&collisions, n);
        let skin = SkinContact::new(
            &mesh.positions,
            &mesh.indices,
            &rest.sweeps,
            &bindings,
            palm.vertex_indices(),
        );
        let flesh = Flesh::new(&mesh.positions, &mesh.indices, &rest.sweeps, &bindings);
        let mut relax = Relax::new(&mesh.positions, welded, &weld.canonical, &bindings);
        relax.bind(rest);
        let skinning = Skinning::new(mesh.skin.as_ref(), &bindings, &rest.sweeps, rig, n);
        Ok(Pipeline {
            bindings,
            palm,
            folding,
            collisions,
            response,
            skin,
            flesh,
            relax,
            skinning,
            weld,
            options: Options::default(),
            method: Method::Sweep,
            deformed: vec![Vec3::ZERO; n],
            scratch: vec![Vec3A::ZERO; n],
            positions: vec![0.0; 3 * n],
            normals: vec![0.0; 3 * n],
            joint_positions: vec![0.0; 3 * JOINT_COUNT],
        })
    }

    /// Rebuilds the collision primitives with other sampling intervals,
    /// keeping the objects.
    pub fn set_collision_settings(
        &mut self,
        rest_mesh: &Mesh,
        rest: &Posed,
        settings: Settings,
    ) -> Result<(), HandError> {
        let mut fresh = Collisions::new(
            &rest_mesh.positions,
            &rest.sweeps,
            &self.bindings,
            &self.palm,
            settings,
        )?;
        fresh.take_objects(&mut self.collisions);
        self.response = Response::new(&fresh, rest_mesh.positions.len());
        self.collisions = fresh;
        Ok(())
    }

    /// Deforms the skin to `posed`: Eq. (1) and blending → palm surface and
    /// Eq. (2) → folding → collisions → the flesh's volume (then folding and
    /// the response once more, so the bulges stay clear, and a last volume
    /// step) → crumples smoothed (and a volume step) → normals, or a
    /// skinning baseline.
    /// Allocates nothing.
    pub fn run(&mut self, rest_mesh: &Mesh, posed: &Posed) {
        if self.method == Method::Sweep {
            self.sweep(posed);
        } else {
            self.skin(rest_mesh, posed);
        }
        self.finish(rest_mesh, posed);
    }

    /// The paper's stages.
    fn sweep(&mut self, posed: &Posed) {
        binding::reconstruct(&self.bindings, posed, &mut self.deformed);
        if self.options.palm_surface {
            self.palm.update(posed, &mut self.deformed);
        } else {
            // The palm planes still follow the (sweeps') palm.
            self.palm.track(&self.deformed);
        }
        if self.options.keep_volume {
            self.flesh.mark(&self.deformed);
        }
        if self.options.fold_at_joints {
            self.folding.apply(posed, &mut self.deformed);
        }
        if self.options.resolve_collisions {
            self.collisions
                .detect(posed, &self.palm, Some(&mut self.response));
            self.response.apply(&self.collisions, &mut self.deformed);
            self.skin.apply(posed, &mut self.deformed);
        } else {
            self.collisions.detect(posed, &self.palm, None);
        }
        if self.options.keep_volume {
            self.flesh.apply(posed, &mut self.deformed);
            // The bulges stay on their side of the joints and out of the
            // contacts: one more pass of each (the contacts found above),
            // the response's with a narrow soft zone, so that it moves the
            // skin that crossed and not the bulge beside it.
            if self.options.fold_at_joints {
                self.folding.apply(posed, &mut self.deformed);
            }
            if self.options.resolve_collisions {
                self.response
                    .apply_within(&self.collisions, &mut self.deformed, BULGE_SOFT);
                self.skin
                    .apply_within(posed, &mut self.deformed, SKIN_SOFT_AGAIN);
            }
            // Those passes take back some of the flesh given (a bulge beside a
            // crease crosses its plane again): one more step gives it back.
            if self.options.fold_at_joints || self.options.resolve_collisions {
                self.flesh.settle(&mut self.deformed);
            }
        }
        if self.options.relax_crumples {
            self.relax.apply(posed, &mut self.deformed);
            // Smoothed, a pleat's skin stands out again: one more volume
            // step (every update, so that it does not switch on with the
            // first crumple).
            if self.options.keep_volume {
                self.flesh.settle(&mut self.deformed);
            }
            // Objects are rigid: skin the smoothing moved into one goes back
            // out.
            if self.options.resolve_collisions {
                self.response
                    .keep_out_of_objects(&self.collisions, &mut self.deformed);
            }
        }
    }

    /// The LBS or DQS baseline: the skin follows the bones alone; contacts
    /// are found (for comparison) but nothing responds to them.
    fn skin(&mut self, rest_mesh: &Mesh, posed: &Posed) {
        self.skinning.pose(posed);
        if self.method == Method::Lbs {
            self.skinning.lbs(&rest_mesh.positions, &mut self.deformed);
        } else {
            self.skinning.dqs(&rest_mesh.positions, &mut self.deformed);
        }
        self.palm.track(&self.deformed);
        self.collisions.detect(posed, &self.palm, None);
    }

    /// Positions, normals and joints out of the deformed skin.
    fn finish(&mut self, rest_mesh: &Mesh, posed: &Posed) {
        for (o, p) in self.positions.chunks_exact_mut(3).zip(&self.deformed) {
            o.copy_from_slice(&p.to_array());
        }
        compute_normals(
            &self.deformed,
            &rest_mesh.indices,
            &self.weld,
            &mut self.scratch,
            &mut self.normals,
        );
        for (o, p) in self.joint_positions.chunks_exact_mut(3).zip(&posed.joints) {
            o.copy_from_slice(&p.to_array());
        }
    }

    /// Vertices moved by the last response (see [`Response::moved`]).
    #[must_use]
    pub fn moved(&self) -> u32 {
        self.response.moved()
    }

    /// Deformed positions after the last run: x, y, z a vertex.
    #[must_use]
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }

    /// Deformed positions as vectors.
    #[must_use]
    pub fn deformed(&self) -> &[Vec3] {
        &self.deformed
    }

    /// Unit normals after the last run: x, y, z a vertex.
    #[must_use]
    pub fn normals(&self) -> &[f32] {
        &self.normals
    }

    /// Posed joint centres after the last run, 25 × (x, y, z).
    #[must_use]
    pub fn joint_positions(&self) -> &[f32] {
        &self.joint_positions
    }
}

/// Refuses meshes that are not hands: every digit must own skin of its own
/// and most of the skin must lie near the skeleton.
fn check_is_hand(mesh: &Mesh, bindings: &Bindings, sweeps: &[Sweep; 5]) -> Result<(), HandError> {
    let n = mesh.positions.len();
    let (lo, hi) = mesh.bounds();
    let size = (hi - lo).length();
    let reach: f32 = sweeps
        .iter()
        .map(|s| {
            let o = s.key_origins();
            o.windows(2).map(|w| (w[1] - w[0]).length()).sum::<f32>()
        })
        .fold(0.0, f32::max);
    if size > 4.0 * reach || size < 0.25 * reach {
        return Err(HandError::NotAHand(format!(
            "the mesh is {size:.3} across but the skeleton reaches {reach:.3}: they do not fit each other"
        )));
    }
    for d in Digit::ALL {
        let s = &sweeps[d.index()];
        let t_mcp = s.joint_param(1);
        let own = (0..n)
            .filter(|&v| bindings.primary[v] == d)
            .filter(|&v| {
                bindings
                    .of(v)
                    .iter()
                    .any(|b| b.sweep as usize == d.index() && b.t() > t_mcp)
            })
            .count();
        if (own as f32) < 0.01 * n as f32 {
            return Err(HandError::NotAHand(format!(
                "almost no skin surrounds the bones of the {} ({own} of {n} vertices)",
                d.name()
            )));
        }
    }
    Ok(())
}

//! The hand: a skin mesh bound to five control sweeps, posed by named DOFs
//! (paper §Hand Deformation).
//!
//! One update: the skeleton articulates to the joint angles → the sweeps are
//! rebuilt from it → every vertex is rebuilt from its sweeps by Eq. (1) and
//! blended → the palm-control surface is re-interpolated and the palm
//! vertices rebuilt from it by Eq. (2), less their palm-line depth → normals
//! are recomputed. Everything that does not depend on the
//! pose (bindings, weights, welding) is computed once when the hand is made.

use glam::Vec3;

use crate::geom::Frame;
use crate::hand::baseline::skinning::{Method, Skinning};
use crate::hand::error::HandError;
use crate::hand::io::gltf_import;
use crate::hand::model::default_hand;
use crate::hand::model::dof::{self, Pose, DOFS, DOF_COUNT, PRESET_NAMES};
use crate::hand::model::mesh::{compute_normals, Material, Mesh, WeldMap};
use crate::hand::model::skeleton::{Digit, RestJoints, Rig, Side, BONE_COUNT, JOINT_COUNT};
use crate::hand::stages::binding::{self, Bindings};
use crate::hand::stages::collide::{Collisions, Contact, Object, Settings, Shape};
use crate::hand::stages::fold::Folding;
use crate::hand::stages::palm::{self, Palm, PalmLine};
use crate::hand::stages::sweep::Sweep;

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
}

impl Default for Options {
    fn default() -> Self {
        Options {
            palm_surface: true,
            fold_at_joints: true,
            resolve_collisions: true,
        }
    }
}

/// Names accepted by [`Hand::set_option`] and [`Hand::option`].
pub const OPTION_NAMES: [&str; 5] = [
    "palmSurface",
    "foldAtJoints",
    "resolveCollisions",
    "sphereSpacing",
    "planeStep",
];

/// Default width (half-width of the valley) and depth of the default hand's
/// creases, metres.
pub const CREASE_WIDTH: f32 = 0.004;
/// See [`CREASE_WIDTH`].
pub const CREASE_DEPTH: f32 = 0.0012;

/// A posable hand.
#[derive(Debug, Clone)]
pub struct Hand {
    pub(crate) rest: Mesh,
    pub(crate) material: Material,
    pub(crate) weld: WeldMap,
    pub(crate) rig: Rig,
    pub(crate) limits: [(f32, f32); DOF_COUNT],
    pub(crate) angles: Pose,
    pub(crate) sweeps: [Sweep; 5],
    pub(crate) bindings: Bindings,
    pub(crate) palm: Palm,
    pub(crate) folding: Folding,
    pub(crate) collisions: Collisions,
    pub(crate) options: Options,
    /// Sweeps (the paper) or a skinning baseline.
    pub(crate) method: Method,
    pub(crate) skinning: Skinning,
    /// Ids of the default creases this hand was made with (still there
    /// unless removed).
    pub(crate) creases: Vec<u32>,
    /// Presets already fitted to this hand, in the order of `PRESET_NAMES`.
    pub(crate) fitted: [Option<Pose>; PRESET_NAMES.len()],
    // Per-update state and output buffers, allocated once.
    pub(crate) frames: [Frame; BONE_COUNT],
    pub(crate) joints: [Vec3; JOINT_COUNT],
    pub(crate) keys: Vec<Frame>,
    pub(crate) deformed: Vec<Vec3>,
    pub(crate) scratch: Vec<glam::Vec3A>,
    pub(crate) positions: Vec<f32>,
    pub(crate) normals: Vec<f32>,
    pub(crate) joint_positions: Vec<f32>,
}

impl Hand {
    /// The project's default hand (see [`default_hand`]) with about
    /// `resolution` vertices, mirrored for a left hand.
    pub fn default_hand(side: Side, resolution: u32) -> Result<Hand, HandError> {
        if !(default_hand::MIN_RESOLUTION..=default_hand::MAX_RESOLUTION).contains(&resolution) {
            return Err(HandError::InvalidArgument(format!(
                "resolution {resolution} is outside {}..={} vertices",
                default_hand::MIN_RESOLUTION,
                default_hand::MAX_RESOLUTION
            )));
        }
        let (mut mesh, mut joints) = default_hand::generate(resolution);
        if side == Side::Left {
            mesh.mirror_x();
            joints.mirror_x();
        }
        let mut hand = Hand::from_mesh(mesh, joints, Some(side))?;
        // The creases are dormant at rest, so the positions from_mesh made
        // stand as they are.
        for crease in palm::default_creases() {
            let id = hand.palm.add_line(&crease, CREASE_WIDTH, CREASE_DEPTH)?;
            hand.creases.push(id);
        }
        Ok(hand)
    }

    /// A rigged glTF 2.0 hand from the bytes of a `.glb` file.
    pub fn from_glb(bytes: &[u8]) -> Result<Hand, HandError> {
        let imported = gltf_import::import_glb(bytes)?;
        let mut hand = Hand::from_mesh(imported.mesh, imported.joints, imported.side_hint)?;
        if let Some(m) = imported.material {
            hand.material = m;
        }
        Ok(hand)
    }

    /// A hand from a mesh in its rest pose and the rest joint centres.
    /// `side` is decided from the geometry when `None`.
    pub fn from_mesh(
        mesh: Mesh,
        joints: RestJoints,
        side: Option<Side>,
    ) -> Result<Hand, HandError> {
        mesh.validate()?;
        let rig = Rig::new(&joints, side)?;
        let sweeps = Digit::ALL.map(|d| Sweep::new(&rig, d));
        let bindings = binding::bind(&mesh.positions, &sweeps);
        check_is_hand(&mesh, &bindings, &sweeps)?;
        let mut limits = [(0.0, 0.0); DOF_COUNT];
        for (i, spec) in DOFS.iter().enumerate() {
            let (lo, hi) = (spec.min_deg.to_radians(), spec.max_deg.to_radians());
            // Widen to the modelled rest pose, so `rest` stays reachable.
            let r = rig.rest_pose[i];
            limits[i] = (lo.min(r), hi.max(r));
        }
        let n = mesh.positions.len();
        let weld = WeldMap::new(&mesh.positions);
        let mut rest_normals = vec![0.0; 3 * n];
        compute_normals(
            &mesh.positions,
            &mesh.indices,
            &weld,
            &mut vec![glam::Vec3A::ZERO; n],
            &mut rest_normals,
        );
        let palm = Palm::new(&mesh, &rig, &bindings, &rest_normals)?;
        let folding = Folding::new(&rig, &sweeps, &bindings);
        let collisions = Collisions::new(
            &mesh.positions,
            &sweeps,
            &bindings,
            &palm,
            Settings::default(),
        )?;
        let skinning = Skinning::new(mesh.skin.as_ref(), &bindings, &sweeps, n);
        let mut hand = Hand {
            material: Material::skin(),
            method: Method::Sweep,
            skinning,
            palm,
            folding,
            collisions,
            options: Options::default(),
            fitted: [None; PRESET_NAMES.len()],
            creases: Vec::new(),
            angles: rig.rest_pose,
            weld,
            limits,
            sweeps,
            bindings,
            frames: [Frame::IDENTITY; BONE_COUNT],
            joints: [Vec3::ZERO; JOINT_COUNT],
            keys: Vec::with_capacity(12),
            deformed: vec![Vec3::ZERO; n],
            scratch: vec![glam::Vec3A::ZERO; n],
            positions: vec![0.0; 3 * n],
            normals: vec![0.0; 3 * n],
            joint_positions: vec![0.0; 3 * JOINT_COUNT],
            rig,
            rest: mesh,
        };
        hand.update();
        Ok(hand)
    }

    /// Which hand.
    #[must_use]
    pub fn side(&self) -> Side {
        self.rig.side
    }

    /// How the skin looks: the loaded file's material, or the built-in
    /// skin ([`Material::skin`]). Exports carry it.
    #[must_use]
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The mesh in its rest pose, as given.
    #[must_use]
    pub fn rest_mesh(&self) -> &Mesh {
        &self.rest
    }

    /// The skeleton.
    #[must_use]
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The five sweeps, thumb first, in their current pose.
    #[must_use]
    pub fn sweeps(&self) -> &[Sweep; 5] {
        &self.sweeps
    }

    /// The vertex bindings.
    #[must_use]
    pub fn bindings(&self) -> &Bindings {
        &self.bindings
    }

    /// Number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.rest.positions.len()
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.rest.indices.len() / 3
    }

    /// Triangle indices, three a triangle.
    #[must_use]
    pub fn indices(&self) -> &[u32] {
        &self.rest.indices
    }

    /// Deformed positions after the last [`Hand::update`]: x, y, z a vertex.
    #[must_use]
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }

    /// Deformed positions as vectors.
    #[must_use]
    pub fn deformed(&self) -> &[Vec3] {
        &self.deformed
    }

    /// Unit normals after the last [`Hand::update`]: x, y, z a vertex.
    #[must_use]
    pub fn normals(&self) -> &[f32] {
        &self.normals
    }

    /// Posed joint centres after the last update, 25 × (x, y, z) in the
    /// order of [`crate::hand::JointId`].
    #[must_use]
    pub fn joint_positions(&self) -> &[f32] {
        &self.joint_positions
    }

    /// Posed bone frames after the last update (see [`BONE_COUNT`]).
    #[must_use]
    pub fn bone_frames(&self) -> &[Frame; BONE_COUNT] {
        &self.frames
    }

    /// The posed hand as a glTF 2.0 binary (see [`crate::hand::io::gltf_export`]);
    /// `skinned` adds a skeleton and weights.
    #[must_use]
    pub fn to_glb(&self, skinned: bool) -> Vec<u8> {
        crate::hand::io::gltf_export::export_glb(self, skinned)
    }

    /// Every DOF name, in a fixed order.
    pub fn dof_names() -> impl Iterator<Item = &'static str> {
        DOFS.iter().map(|d| d.name)
    }

    fn dof(name: &str) -> Result<usize, HandError> {
        dof::dof_index(name).ok_or_else(|| HandError::UnknownName {
            kind: "DOF",
            name: name.to_string(),
            hint: "names look like \"index.mcp.flex\"; see dofNames()".into(),
        })
    }

    /// The current angle of a DOF, radians.
    pub fn angle(&self, name: &str) -> Result<f32, HandError> {
        Ok(self.angles[Hand::dof(name)?])
    }

    /// All current angles, in the order of [`Hand::dof_names`].
    #[must_use]
    pub fn angles(&self) -> &Pose {
        &self.angles
    }

    /// The `(min, max)` limits of a DOF, radians.
    pub fn limits(&self, name: &str) -> Result<(f32, f32), HandError> {
        Ok(self.limits[Hand::dof(name)?])
    }

    /// Sets a DOF, clamped to its limits; returns the value set. Takes
    /// effect at the next [`Hand::update`]. NaN and infinities are refused.
    pub fn set_angle(&mut self, name: &str, radians: f32) -> Result<f32, HandError> {
        let i = Hand::dof(name)?;
        if !radians.is_finite() {
            return Err(HandError::NotFinite(format!("angle {radians} for {name}")));
        }
        let (lo, hi) = self.limits[i];
        self.angles[i] = radians.clamp(lo, hi);
        Ok(self.angles[i])
    }

    /// Sets every angle at once (clamped); refuses the whole pose, leaving
    /// the hand as it was, if any value is not finite.
    pub fn set_angles(&mut self, pose: &Pose) -> Result<(), HandError> {
        if let Some(i) = pose.iter().position(|a| !a.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "angle {} for {}",
                pose[i], DOFS[i].name
            )));
        }
        for (i, &a) in pose.iter().enumerate() {
            self.angles[i] = a.clamp(self.limits[i].0, self.limits[i].1);
        }
        Ok(())
    }

    /// The names of the presets.
    #[must_use]
    pub fn preset_names() -> &'static [&'static str] {
        &PRESET_NAMES
    }

    /// The angles of a preset on this hand (clamped to its limits). Presets
    /// about contact are fitted to the hand's proportions: a
    /// fist's fingers curl until they press on the palm and its thumb onto
    /// the fingers; a pinch's thumb and index close until their tips meet.
    pub fn preset(&self, name: &str) -> Result<Pose, HandError> {
        Hand::check_preset(name)?;
        if name == "rest" {
            return Ok(self.rig.rest_pose);
        }
        let table = dof::preset_degrees(name).expect("a preset checked above");
        let mut pose = [0.0; DOF_COUNT];
        for (dof_name, deg) in table {
            let i = dof::dof_index(dof_name).expect("preset tables name real DOFs");
            pose[i] = deg.to_radians();
        }
        for (i, a) in pose.iter_mut().enumerate() {
            *a = a.clamp(self.limits[i].0, self.limits[i].1);
        }
        Ok(self.fit_preset(name, pose))
    }

    /// The error for a name that is no preset's.
    pub fn check_preset(name: &str) -> Result<(), HandError> {
        if name == "rest" || dof::preset_degrees(name).is_some() {
            return Ok(());
        }
        Err(HandError::UnknownName {
            kind: "preset",
            name: name.to_string(),
            hint: format!("presets are {}", PRESET_NAMES.join(", ")),
        })
    }

    /// Sets every angle to a preset's. The first call for a preset fits it
    /// to this hand (see [`Hand::preset`]); later calls reuse the result.
    pub fn set_preset(&mut self, name: &str) -> Result<(), HandError> {
        let k = PRESET_NAMES.iter().position(|p| *p == name);
        if let Some(pose) = k.and_then(|k| self.fitted[k]) {
            self.angles = pose;
            return Ok(());
        }
        let pose = self.preset(name)?;
        if let Some(k) = k {
            self.fitted[k] = Some(pose);
        }
        self.angles = pose;
        Ok(())
    }

    /// How the skin follows the skeleton.
    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    /// Switches between the sweeps and the LBS and DQS baselines. Takes
    /// effect at the next update.
    pub fn set_method(&mut self, method: Method) {
        self.method = method;
    }

    /// The LBS/DQS weights and motions.
    #[must_use]
    pub fn skinning(&self) -> &Skinning {
        &self.skinning
    }

    /// The pipeline's switches.
    #[must_use]
    pub fn options(&self) -> Options {
        self.options
    }

    /// Sets an option by name (see [`OPTION_NAMES`]); booleans are given as
    /// 0 (off) or any other number (on); `sphereSpacing` is metres between
    /// collision spheres along a digit and `planeStep` the step of the palm
    /// planes in `(u, v)` (changing either rebuilds the collision
    /// primitives, keeping the objects). Takes effect at the next update.
    pub fn set_option(&mut self, name: &str, value: f32) -> Result<(), HandError> {
        if !value.is_finite() {
            return Err(HandError::NotFinite(format!("option {name} = {value}")));
        }
        match name {
            "palmSurface" => self.options.palm_surface = value != 0.0,
            "foldAtJoints" => self.options.fold_at_joints = value != 0.0,
            "resolveCollisions" => self.options.resolve_collisions = value != 0.0,
            "sphereSpacing" | "planeStep" => {
                let mut settings = self.collisions.settings();
                if name == "sphereSpacing" {
                    settings.sphere_spacing = value;
                } else {
                    settings.plane_step = value;
                }
                let rest_sweeps = Digit::ALL.map(|d| Sweep::new(&self.rig, d));
                let mut fresh = Collisions::new(
                    &self.rest.positions,
                    &rest_sweeps,
                    &self.bindings,
                    &self.palm,
                    settings,
                )?;
                fresh.take_objects(&mut self.collisions);
                self.collisions = fresh;
                self.fitted = [None; PRESET_NAMES.len()];
            }
            _ => return Err(unknown_option(name)),
        }
        Ok(())
    }

    /// The value of an option (booleans as 0 or 1).
    pub fn option(&self, name: &str) -> Result<f32, HandError> {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        Ok(match name {
            "palmSurface" => flag(self.options.palm_surface),
            "foldAtJoints" => flag(self.options.fold_at_joints),
            "resolveCollisions" => flag(self.options.resolve_collisions),
            "sphereSpacing" => self.collisions.settings().sphere_spacing,
            "planeStep" => self.collisions.settings().plane_step,
            _ => return Err(unknown_option(name)),
        })
    }

    /// The fold planes.
    #[must_use]
    pub fn folding(&self) -> &Folding {
        &self.folding
    }

    /// The collision primitives, objects and the last update's contacts.
    #[must_use]
    pub fn collisions(&self) -> &Collisions {
        &self.collisions
    }

    /// The contacts found by the last update.
    #[must_use]
    pub fn contacts(&self) -> &[Contact] {
        self.collisions.contacts()
    }

    /// Adds an object (a ball, a table, a capsule) the hand touches; returns
    /// its id. Takes effect at the next update.
    pub fn add_object(&mut self, shape: Shape) -> Result<u32, HandError> {
        self.collisions.add_object(shape)
    }

    /// Moves an object (see [`Collisions::move_object`]).
    pub fn move_object(&mut self, id: u32, to: Vec3) -> Result<(), HandError> {
        self.collisions.move_object(id, to)
    }

    /// Replaces an object's shape.
    pub fn set_object(&mut self, id: u32, shape: Shape) -> Result<(), HandError> {
        self.collisions.set_object(id, shape)
    }

    /// Removes an object.
    pub fn remove_object(&mut self, id: u32) -> Result<(), HandError> {
        self.collisions.remove_object(id)
    }

    /// Grasps an object: each finger's flexions grow together from straight,
    /// and the thumb moves from open toward opposition, each stopping where
    /// it first presses 1 mm into the object (a digit that never reaches it
    /// ends fully closed); other angles are kept. Takes effect at the next
    /// update.
    pub fn grasp(&mut self, id: u32) -> Result<(), HandError> {
        self.angles = self.grasp_pose(id)?;
        Ok(())
    }

    /// The objects.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        self.collisions.objects()
    }

    /// The palm-control surface.
    #[must_use]
    pub fn palm(&self) -> &Palm {
        &self.palm
    }

    /// Adds a palm line (see [`Palm::add_line`]); `uv` holds `u, v` pairs.
    /// Returns its id. The hand is unchanged on error.
    pub fn add_palm_line(&mut self, uv: &[f32], width: f32, depth: f32) -> Result<u32, HandError> {
        if uv.len() % 2 != 0 {
            return Err(HandError::InvalidArgument(format!(
                "palm line points come as u, v pairs; got {} numbers",
                uv.len()
            )));
        }
        let pts: Vec<glam::Vec2> = uv
            .chunks_exact(2)
            .map(|p| glam::Vec2::new(p[0], p[1]))
            .collect();
        self.palm.add_line(&pts, width, depth)
    }

    /// Removes a palm line by id.
    pub fn remove_palm_line(&mut self, id: u32) -> Result<(), HandError> {
        self.palm.remove_line(id)
    }

    /// Removes every palm line.
    pub fn clear_palm_lines(&mut self) {
        self.creases.clear();
        self.palm.clear_lines();
    }

    /// Fits the DOFs (within their limits) to MediaPipe Hands' 21 world
    /// landmarks, x, y, z each (see [`crate::hand::io::track`]). `side` is the hand
    /// the landmarks are of (this hand's when `None`); the other side's are
    /// mirrored. The descent starts from the current angles, so a stream of
    /// frames stays continuous. The hand is unchanged on error.
    pub fn set_from_landmarks(
        &mut self,
        points: &[f32],
        side: Option<Side>,
    ) -> Result<(), HandError> {
        let tracked = crate::hand::io::track::from_landmarks(points)?;
        self.fit_tracked(&tracked, side)
    }

    /// Fits the DOFs to the 25 WebXR joints: 75 numbers (positions) or 400
    /// (4 × 4 poses, column-major). As [`Hand::set_from_landmarks`].
    pub fn set_from_xr_joints(
        &mut self,
        data: &[f32],
        side: Option<Side>,
    ) -> Result<(), HandError> {
        let tracked = crate::hand::io::track::from_xr_joints(data)?;
        self.fit_tracked(&tracked, side)
    }

    fn fit_tracked(
        &mut self,
        tracked: &crate::hand::io::track::Tracked,
        side: Option<Side>,
    ) -> Result<(), HandError> {
        self.angles = crate::hand::io::track::fit(
            &self.rig,
            &self.limits,
            tracked,
            side.unwrap_or(self.rig.side),
            &self.angles,
        )?;
        Ok(())
    }

    /// The pose and palm lines as a short URL-safe string (see
    /// [`crate::hand::io::state`]); [`Hand::decode_state`] restores it.
    #[must_use]
    pub fn encode_state(&self) -> String {
        let lines = self.palm.lines();
        let creases = !self.creases.is_empty()
            && self
                .creases
                .iter()
                .all(|id| lines.iter().any(|l| l.id == *id));
        let others = lines
            .iter()
            .filter(|l| !(creases && self.creases.contains(&l.id)))
            .map(|l| crate::hand::io::state::LineState {
                points: l.points.clone(),
                width: l.width,
                depth: l.depth,
            })
            .collect();
        crate::hand::io::state::encode(&crate::hand::io::state::State {
            pose: self.angles,
            creases,
            lines: others,
        })
    }

    /// Restores a pose and palm lines from [`Hand::encode_state`]'s string
    /// (angles within their quantisation step, clamped to this hand's
    /// limits; strokes within 1/4095 in `u` and `v`). Garbage, a truncated
    /// or damaged string, a newer version or a string over
    /// [`crate::hand::io::state::MAX_CHARS`] is an error naming the problem, and the
    /// hand is left as it was. Takes effect at the next update.
    pub fn decode_state(&mut self, s: &str) -> Result<(), HandError> {
        let state = Self::read_state(s)?;
        self.set_angles(&state.pose)?;
        self.palm.clear_lines();
        self.creases.clear();
        if state.creases {
            for crease in palm::default_creases() {
                let id = self.palm.add_line(&crease, CREASE_WIDTH, CREASE_DEPTH)?;
                self.creases.push(id);
            }
        }
        for l in &state.lines {
            // Decoded lines are always valid (2+ points in [0, 1]², width
            // and depth in range), so this cannot fail half way.
            self.palm.add_line_as_is(&l.points, l.width, l.depth)?;
        }
        Ok(())
    }

    /// The error [`Hand::decode_state`] would give for `s`, if any, without
    /// changing the hand.
    pub fn check_state(&self, s: &str) -> Result<(), HandError> {
        Self::read_state(s).map(drop)
    }

    /// A state string decoded and checked against what a palm holds.
    fn read_state(s: &str) -> Result<crate::hand::io::state::State, HandError> {
        let state = crate::hand::io::state::decode(s)?;
        let lines = state.lines.len() + if state.creases { palm::CREASES } else { 0 };
        if lines > palm::MAX_LINES {
            return Err(HandError::InvalidArgument(format!(
                "the state string has {lines} palm lines; a palm holds at most {}",
                palm::MAX_LINES
            )));
        }
        Ok(state)
    }

    /// The palm lines.
    #[must_use]
    pub fn palm_lines(&self) -> &[PalmLine] {
        self.palm.lines()
    }

    /// The `(u, v)` where a ray meets the posed palm surface (as of the last
    /// update), if it does.
    #[must_use]
    pub fn pick_palm(&self, origin: Vec3, direction: Vec3) -> Option<glam::Vec2> {
        self.palm.pick(origin, direction)
    }

    /// Deforms the mesh to the current angles: skeleton → sweeps → Eq. (1)
    /// and blending → palm surface and Eq. (2) → normals. Allocates nothing.
    pub fn update(&mut self) {
        self.rig
            .pose(&self.angles, &mut self.frames, &mut self.joints);
        self.deform();
    }

    /// [`Hand::update`] with bone `bone` (and the bones below it) turned by
    /// `angle` radians about its own axis, past any limit: the twist test
    /// of the quality metrics (no DOF twists a phalanx; this shows what each
    /// method does to a twisted limb).
    pub fn update_twisted(&mut self, bone: usize, angle: f32) {
        self.rig
            .pose(&self.angles, &mut self.frames, &mut self.joints);
        if bone < BONE_COUNT && angle.is_finite() {
            let base = self.frames[bone];
            let turn = glam::Quat::from_axis_angle(base.y_axis(), angle);
            let digit = self.rig.bones[bone].digit;
            for b in bone..BONE_COUNT {
                let spec = self.rig.bones[b];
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
        self.deform();
    }

    /// Everything after the skeleton, from `frames` and `joints`.
    fn deform(&mut self) {
        for s in &mut self.sweeps {
            s.update(&self.rig, &self.frames, &self.joints, &mut self.keys);
        }
        if self.method != Method::Sweep {
            self.skin();
            return;
        }
        binding::reconstruct(&self.bindings, &self.sweeps, &mut self.deformed);
        if self.options.palm_surface {
            self.palm.update(
                &self.angles,
                &self.frames,
                &self.rig.hand,
                &mut self.deformed,
            );
        } else {
            // The palm planes still follow the (sweeps') palm.
            self.palm.track(&self.deformed);
        }
        if self.options.fold_at_joints {
            self.folding
                .apply(&self.rig, &self.frames, &self.sweeps, &mut self.deformed);
        }
        let respond = self.options.resolve_collisions;
        self.collisions
            .detect(&self.angles, &self.sweeps, &self.palm, respond);
        if respond {
            self.collisions.respond(&mut self.deformed);
        }
        self.finish_update();
    }

    /// The LBS or DQS baseline: the skin follows the bones alone; contacts
    /// are found (for comparison) but nothing responds to them.
    fn skin(&mut self) {
        self.skinning.pose(&self.rig, &self.frames);
        if self.method == Method::Lbs {
            self.skinning.lbs(&self.rest.positions, &mut self.deformed);
        } else {
            self.skinning.dqs(&self.rest.positions, &mut self.deformed);
        }
        self.palm.track(&self.deformed);
        self.collisions
            .detect(&self.angles, &self.sweeps, &self.palm, false);
        self.finish_update();
    }

    /// Positions, normals and joints out of the deformed skin.
    fn finish_update(&mut self) {
        for (o, p) in self.positions.chunks_exact_mut(3).zip(&self.deformed) {
            o.copy_from_slice(&p.to_array());
        }
        compute_normals(
            &self.deformed,
            &self.rest.indices,
            &self.weld,
            &mut self.scratch,
            &mut self.normals,
        );
        for (o, p) in self.joint_positions.chunks_exact_mut(3).zip(&self.joints) {
            o.copy_from_slice(&p.to_array());
        }
    }
}

fn unknown_option(name: &str) -> HandError {
    HandError::UnknownName {
        kind: "option",
        name: name.to_string(),
        hint: format!("options are {}", OPTION_NAMES.join(", ")),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::model::synthetic;

    fn hand() -> Hand {
        let j = synthetic::joints();
        Hand::from_mesh(synthetic::mesh(&j), j, None).expect("synthetic hand binds")
    }

    fn max_err(a: &[f32], b: &[f32]) -> f32 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    }

    #[test]
    fn side_is_found_from_the_geometry() {
        let h = hand();
        assert_eq!(h.side(), Side::Right);
        let mut j = synthetic::joints();
        let mut m = synthetic::mesh(&j);
        j.mirror_x();
        m.mirror_x();
        assert_eq!(Hand::from_mesh(m, j, None).unwrap().side(), Side::Left);
    }

    #[test]
    fn rest_gives_the_mesh_back() {
        let mut h = hand();
        let rest: Vec<f32> = h
            .rest_mesh()
            .positions
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        assert!(
            max_err(h.positions(), &rest) < 1e-6,
            "{}",
            max_err(h.positions(), &rest)
        );
        h.set_preset("fist").unwrap();
        h.update();
        assert!(max_err(h.positions(), &rest) > 0.01);
        h.set_preset("rest").unwrap();
        h.update();
        assert!(max_err(h.positions(), &rest) < 1e-6);
    }

    #[test]
    fn rest_pose_of_the_synthetic_hand_is_near_flat() {
        let h = hand();
        for (i, spec) in DOFS.iter().enumerate() {
            let a = h.rig().rest_pose[i].to_degrees();
            if spec.digit != Digit::Thumb {
                assert!(a.abs() < 12.0, "{} rests at {a}°", spec.name);
            }
        }
    }

    #[test]
    fn flexing_closes_toward_the_palm() {
        for side in [Side::Right, Side::Left] {
            let mut j = synthetic::joints();
            let mut m = synthetic::mesh(&j);
            if side == Side::Left {
                j.mirror_x();
                m.mirror_x();
            }
            let mut h = Hand::from_mesh(m, j, Some(side)).unwrap();
            let palm = h.rig().hand.z_axis();
            let tip0 = Vec3::from_slice(&h.joint_positions()[3 * 9..]);
            h.set_angle("index.mcp.flex", 1.2).unwrap();
            h.update();
            let tip1 = Vec3::from_slice(&h.joint_positions()[3 * 9..]);
            assert!(
                (tip1 - tip0).dot(palm) > 0.03,
                "{side:?}: index tip moved {}",
                tip1 - tip0
            );
            // Abduction spreads the index away from the middle finger (toward the thumb).
            h.set_preset("flat").unwrap();
            h.set_angle("index.mcp.abd", 0.3).unwrap();
            h.update();
            let tip2 = Vec3::from_slice(&h.joint_positions()[3 * 9..]);
            let thumb_side = (h.rig().rest_joints.get(crate::hand::JointId::ThumbCmc)
                - h.rig().hand.origin)
                .dot(h.rig().hand.x_axis())
                .signum();
            h.set_angle("index.mcp.abd", 0.0).unwrap();
            h.update();
            let tip3 = Vec3::from_slice(&h.joint_positions()[3 * 9..]);
            assert!(
                (tip2 - tip3).dot(h.rig().hand.x_axis()) * thumb_side > 0.005,
                "{side:?}"
            );
        }
    }

    #[test]
    fn moving_one_finger_leaves_the_others() {
        let mut h = hand();
        let before = h.positions().to_vec();
        let t_mcp: Vec<f32> = h.sweeps().iter().map(|s| s.joint_param(1)).collect();
        h.set_angle("middle.mcp.flex", 1.4).unwrap();
        h.set_angle("middle.pip.flex", 1.5).unwrap();
        h.update();
        let after = h.positions();
        let mut moved_middle = 0;
        for v in 0..h.vertex_count() {
            let bs = h.bindings().of(v);
            let d =
                (Vec3::from_slice(&after[3 * v..]) - Vec3::from_slice(&before[3 * v..])).length();
            let primary = h.bindings().primary[v];
            let beyond = bs.iter().any(|b| {
                b.sweep as usize == primary.index() && b.t() > t_mcp[primary.index()] + 0.05
            });
            if primary != Digit::Middle && beyond {
                assert!(d == 0.0, "vertex {v} of {primary:?} moved {d}");
            }
            if primary == Digit::Middle && d > 0.005 {
                moved_middle += 1;
            }
        }
        assert!(moved_middle > 100);
    }

    #[test]
    fn small_angle_changes_move_vertices_a_little() {
        let mut h = hand();
        h.set_preset("relaxed").unwrap();
        h.update();
        let a = h.positions().to_vec();
        for name in Hand::dof_names() {
            let v = h.angle(name).unwrap();
            let (lo, hi) = h.limits(name).unwrap();
            let step = if v + 1e-3 <= hi { 1e-3 } else { -1e-3 };
            assert!(v + step >= lo);
            h.set_angle(name, v + step).unwrap();
            h.update();
            // 1 mrad at up to ~0.2 m from a joint moves skin ≤ 0.2 mm.
            let e = max_err(h.positions(), &a);
            assert!(e < 4e-4, "{name}: {e}");
            h.set_angle(name, v).unwrap();
        }
    }

    #[test]
    fn every_preset_is_finite_and_bad_input_is_refused() {
        let mut h = hand();
        for p in Hand::preset_names() {
            h.set_preset(p).unwrap();
            h.update();
            assert!(h.positions().iter().all(|x| x.is_finite()), "{p}");
            assert!(h.normals().iter().all(|x| x.is_finite()), "{p}");
        }
        let before = *h.angles();
        assert!(h
            .set_angle("index.mcp.flex", f32::NAN)
            .unwrap_err()
            .to_string()
            .contains("finite"));
        assert!(h
            .set_angle("index.knuckle.flex", 0.1)
            .unwrap_err()
            .to_string()
            .contains("index.knuckle.flex"));
        assert!(h
            .set_preset("karate")
            .unwrap_err()
            .to_string()
            .contains("karate"));
        assert_eq!(&before, h.angles());
        assert_eq!(
            h.set_angle("index.pip.flex", 10.0).unwrap(),
            h.limits("index.pip.flex").unwrap().1
        );
    }
}

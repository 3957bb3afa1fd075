//! The [`Hand`] a caller holds: a skin mesh bound to five control sweeps,
//! posed by named DOFs. It makes hands (the default hand, glTF, a mesh and
//! its joints, a mesh alone with its skeleton found), keeps the angles, presets, options, objects, palm lines and
//! the pose-sharing state, and hands each update to the
//! [`crate::hand::pipeline`].

use glam::Vec3;

use crate::geom::Frame;
use crate::hand::baseline::skinning::{Method, Skinning};
use crate::hand::error::HandError;
use crate::hand::fit::presets::Fitter;
use crate::hand::io::{gltf_import, plain};
use crate::hand::model::dof::{self, Pose, DOFS, DOF_COUNT, PRESET_NAMES};
use crate::hand::model::mesh::{Material, Mesh};
use crate::hand::model::skeleton::{RestJoints, Rig, Side, BONE_COUNT};
use crate::hand::model::{default_hand, find_skeleton};
use crate::hand::pipeline::{Options, Pipeline, Posed};
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::collide::{Collisions, Contact, Object, Settings, Shape};
use crate::hand::stages::fold::Folding;
use crate::hand::stages::palm::{self, Palm, PalmLine};
use crate::hand::stages::sweep::Sweep;

/// Default width (half-width of the valley) and depth of the default hand's
/// creases, metres.
pub const CREASE_WIDTH: f32 = 0.004;
/// See [`CREASE_WIDTH`].
pub const CREASE_DEPTH: f32 = 0.0012;

/// A posable hand.
#[derive(Debug, Clone)]
pub struct Hand {
    rest: Mesh,
    material: Material,
    rig: Rig,
    limits: [(f32, f32); DOF_COUNT],
    /// The angles set, posed at the next update.
    angles: Pose,
    /// The skeleton and sweeps as of the last update.
    posed: Posed,
    pipeline: Pipeline,
    /// Ids of the default creases this hand was made with (still there
    /// unless removed).
    creases: Vec<u32>,
    /// Presets already fitted to this hand, in the order of `PRESET_NAMES`.
    fitted: [Option<Pose>; PRESET_NAMES.len()],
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
        let mut hand = Hand::from_rig(mesh, joints, Some(side))?;
        // The creases are dormant at rest, so the positions from_rig made
        // stand as they are.
        for crease in palm::default_creases() {
            let id = hand
                .pipeline
                .palm
                .add_line(&crease, CREASE_WIDTH, CREASE_DEPTH)?;
            hand.creases.push(id);
        }
        Ok(hand)
    }

    /// A glTF 2.0 hand from the bytes of a `.glb` file: rigged, with its
    /// own rig; without a skin, with the skeleton found from the mesh
    /// ([`Hand::fit_skeleton`]).
    pub fn from_glb(bytes: &[u8]) -> Result<Hand, HandError> {
        Hand::from_glb_with(bytes, false)
    }

    /// [`Hand::from_glb`], with the skeleton found from the mesh even when
    /// the file has a rig (`fit_skeleton`); the file's skin weights are
    /// kept for the skinning baselines.
    pub fn from_glb_with(bytes: &[u8], fit_skeleton: bool) -> Result<Hand, HandError> {
        let (mesh, material) = match gltf_import::import_glb(bytes) {
            Ok(imported) if !fit_skeleton => {
                let mut hand = Hand::from_rig(imported.mesh, imported.joints, imported.side_hint)?;
                if let Some(m) = imported.material {
                    hand.material = m;
                }
                return Ok(hand);
            }
            Ok(imported) => (imported.mesh, imported.material),
            Err(HandError::NoSkin(_)) => gltf_import::import_glb_mesh(bytes)?,
            Err(e) => return Err(e),
        };
        let mut hand = Hand::fit_skeleton(mesh, None)?;
        if let Some(m) = material {
            hand.material = m;
        }
        Ok(hand)
    }

    /// A hand from a triangle mesh alone (`positions`, three `indices` a
    /// triangle): one hand in any position and orientation, in metres,
    /// centimetres or millimetres, fingers open or slightly curled. See
    /// [`Hand::fit_skeleton`].
    pub fn from_mesh(
        positions: &[Vec3],
        indices: &[u32],
        side: Option<Side>,
    ) -> Result<Hand, HandError> {
        let mesh = Mesh {
            positions: positions.to_vec(),
            indices: indices.to_vec(),
            uvs: None,
            skin: None,
        };
        Hand::fit_skeleton(mesh, side)
    }

    /// A hand from a Wavefront OBJ file's text ([`plain::read_obj`]).
    pub fn from_obj(text: &str, side: Option<Side>) -> Result<Hand, HandError> {
        Hand::fit_skeleton(plain::read_obj(text)?, side)
    }

    /// A hand from an STL file's bytes, binary or ASCII
    /// ([`plain::read_stl`]).
    pub fn from_stl(bytes: &[u8], side: Option<Side>) -> Result<Hand, HandError> {
        Hand::fit_skeleton(plain::read_stl(bytes)?, side)
    }

    /// A hand from `mesh` with the skeleton determined from its surface
    /// ([`find_skeleton`]): brought to metres first (from centimetres or
    /// millimetres, judged by its size; a model of no unit is scaled to a
    /// hand's size), then its 25 joints found; `side`
    /// is decided from them when `None`. A mesh that is not one hand is a
    /// [`HandError::NotAHand`] saying why.
    pub fn fit_skeleton(mut mesh: Mesh, side: Option<Side>) -> Result<Hand, HandError> {
        mesh.validate()?;
        let k = find_skeleton::to_metres(&mesh);
        if k != 1.0 {
            for p in &mut mesh.positions {
                *p *= k;
            }
        }
        let joints = find_skeleton::find_joints(&mesh)?;
        Hand::from_rig(mesh, joints, side)
    }

    /// A hand from a mesh in its rest pose and the rest joint centres.
    /// `side` is decided from the geometry when `None`.
    pub fn from_rig(mesh: Mesh, joints: RestJoints, side: Option<Side>) -> Result<Hand, HandError> {
        mesh.validate()?;
        let rig = Rig::new(&joints, side)?;
        let posed = Posed::rest(&rig);
        let pipeline = Pipeline::new(&mesh, &rig, &posed)?;
        let mut limits = [(0.0, 0.0); DOF_COUNT];
        for (i, spec) in DOFS.iter().enumerate() {
            let (lo, hi) = (spec.min_deg.to_radians(), spec.max_deg.to_radians());
            // Widen to the modelled rest pose, so `rest` stays reachable.
            let r = rig.rest_pose[i];
            limits[i] = (lo.min(r), hi.max(r));
        }
        let mut hand = Hand {
            material: Material::skin(),
            pipeline,
            fitted: [None; PRESET_NAMES.len()],
            creases: Vec::new(),
            angles: rig.rest_pose,
            posed,
            limits,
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

    /// The stages and what the last update wrote.
    #[must_use]
    pub fn pipeline(&self) -> &Pipeline {
        &self.pipeline
    }

    /// The skeleton and sweeps as of the last update.
    #[must_use]
    pub fn posed(&self) -> &Posed {
        &self.posed
    }

    /// The five sweeps, thumb first, in their current pose.
    #[must_use]
    pub fn sweeps(&self) -> &[Sweep; 5] {
        &self.posed.sweeps
    }

    /// The vertex bindings.
    #[must_use]
    pub fn bindings(&self) -> &Bindings {
        &self.pipeline.bindings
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
        self.pipeline.positions()
    }

    /// Deformed positions as vectors.
    #[must_use]
    pub fn deformed(&self) -> &[Vec3] {
        self.pipeline.deformed()
    }

    /// Unit normals after the last [`Hand::update`]: x, y, z a vertex.
    #[must_use]
    pub fn normals(&self) -> &[f32] {
        self.pipeline.normals()
    }

    /// Posed joint centres after the last update, 25 × (x, y, z) in the
    /// order of [`crate::hand::JointId`].
    #[must_use]
    pub fn joint_positions(&self) -> &[f32] {
        self.pipeline.joint_positions()
    }

    /// Posed bone frames after the last update (see [`BONE_COUNT`]).
    #[must_use]
    pub fn bone_frames(&self) -> &[Frame; BONE_COUNT] {
        &self.posed.frames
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
            hint: "names are <finger>.<joint>.<axis>, like \"index.mcp.flex\"".into(),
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
        Ok(self.fitter().fit_preset(name, pose))
    }

    /// A fitter of this hand's angles, from its last posed skeleton.
    fn fitter(&self) -> Fitter<'_> {
        Fitter::new(&self.rig, &self.limits, &self.pipeline, &self.posed)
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
        self.pipeline.method
    }

    /// Switches between the sweeps and the LBS and DQS baselines. Takes
    /// effect at the next update.
    pub fn set_method(&mut self, method: Method) {
        self.pipeline.method = method;
    }

    /// The LBS/DQS weights and motions.
    #[must_use]
    pub fn skinning(&self) -> &Skinning {
        &self.pipeline.skinning
    }

    /// The pipeline's switches.
    #[must_use]
    pub fn options(&self) -> Options {
        self.pipeline.options
    }

    /// Sets the pipeline's switches. Takes effect at the next update.
    pub fn set_options(&mut self, options: Options) {
        self.pipeline.options = options;
    }

    /// How densely the collision primitives sample the hand.
    #[must_use]
    pub fn collision_settings(&self) -> Settings {
        self.pipeline.collisions.settings()
    }

    /// Rebuilds the collision primitives at other sampling intervals
    /// (keeping the objects); out-of-range settings are refused, leaving
    /// the hand as it was. Presets are fitted again. Takes effect at the
    /// next update.
    pub fn set_collision_settings(&mut self, settings: Settings) -> Result<(), HandError> {
        let rest = Posed::rest(&self.rig);
        self.pipeline
            .set_collision_settings(&self.rest, &rest, settings)?;
        self.fitted = [None; PRESET_NAMES.len()];
        Ok(())
    }

    /// The fold planes.
    #[must_use]
    pub fn folding(&self) -> &Folding {
        &self.pipeline.folding
    }

    /// The collision primitives, objects and the last update's contacts.
    #[must_use]
    pub fn collisions(&self) -> &Collisions {
        &self.pipeline.collisions
    }

    /// The contacts found by the last update.
    #[must_use]
    pub fn contacts(&self) -> &[Contact] {
        self.pipeline.collisions.contacts()
    }

    /// Adds an object (a ball, a table, a capsule) the hand touches; returns
    /// its id. Takes effect at the next update.
    pub fn add_object(&mut self, shape: Shape) -> Result<u32, HandError> {
        self.pipeline.collisions.add_object(shape)
    }

    /// Moves an object (see [`Collisions::move_object`]).
    pub fn move_object(&mut self, id: u32, to: Vec3) -> Result<(), HandError> {
        self.pipeline.collisions.move_object(id, to)
    }

    /// Replaces an object's shape.
    pub fn set_object(&mut self, id: u32, shape: Shape) -> Result<(), HandError> {
        self.pipeline.collisions.set_object(id, shape)
    }

    /// Removes an object.
    pub fn remove_object(&mut self, id: u32) -> Result<(), HandError> {
        self.pipeline.collisions.remove_object(id)
    }

    /// Grasps an object: each finger's flexions grow together from
    /// straight, then the thumb moves from open into opposition, each
    /// stopping where its skin (Eq. (1)) first presses half a millimetre
    /// into the object, the thumb also where it presses as far into a
    /// finger's skin; a thumb that lands on a finger tries wider paths
    /// round the grip. A digit that reaches nothing ends fully closed;
    /// other angles are kept. Takes effect at the next update.
    pub fn grasp(&mut self, id: u32) -> Result<(), HandError> {
        self.angles = self.fitter().grasp_pose(id, self.angles)?;
        Ok(())
    }

    /// The objects.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        self.pipeline.collisions.objects()
    }

    /// The palm-control surface.
    #[must_use]
    pub fn palm(&self) -> &Palm {
        &self.pipeline.palm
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
        self.pipeline.palm.add_line(&pts, width, depth)
    }

    /// Removes a palm line by id.
    pub fn remove_palm_line(&mut self, id: u32) -> Result<(), HandError> {
        self.pipeline.palm.remove_line(id)
    }

    /// Removes every palm line.
    pub fn clear_palm_lines(&mut self) {
        self.creases.clear();
        self.pipeline.palm.clear_lines();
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
        let lines = self.pipeline.palm.lines();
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
        let palm = &mut self.pipeline.palm;
        palm.clear_lines();
        self.creases.clear();
        if state.creases {
            for crease in palm::default_creases() {
                let id = palm.add_line(&crease, CREASE_WIDTH, CREASE_DEPTH)?;
                self.creases.push(id);
            }
        }
        for l in &state.lines {
            // Decoded lines are always valid (2+ points in [0, 1]², width
            // and depth in range), so this cannot fail half way.
            palm.add_line_as_is(&l.points, l.width, l.depth)?;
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
        self.pipeline.palm.lines()
    }

    /// The `(u, v)` where a ray meets the posed palm surface (as of the last
    /// update), if it does.
    #[must_use]
    pub fn pick_palm(&self, origin: Vec3, direction: Vec3) -> Option<glam::Vec2> {
        self.pipeline.palm.pick(origin, direction)
    }

    /// Deforms the mesh to the current angles: skeleton and sweeps, then
    /// the stages of [`crate::hand::pipeline`]. Allocates nothing.
    pub fn update(&mut self) {
        self.posed.pose(&self.rig, &self.angles);
        self.pipeline.run(&self.rest, &self.posed);
    }

    /// [`Hand::update`] with bone `bone` (and the bones below it) turned by
    /// `angle` radians about its own axis, past any limit: the twist test
    /// of the quality metrics (see [`Posed::pose_twisted`]).
    pub fn update_twisted(&mut self, bone: usize, angle: f32) {
        self.posed
            .pose_twisted(&self.rig, &self.angles, bone, angle);
        self.pipeline.run(&self.rest, &self.posed);
    }
}

//! Rigged glTF 2.0 binary hands (`.glb`).
//!
//! [`import_glb`] reads a skinned hand mesh and its skeleton from the bytes of
//! a `.glb` file and returns an [`ImportedHand`]: the mesh, the 25 canonical
//! joints ([`JointId`]) in the skin's rest (bind) pose, and the side the
//! file's names claim, in world space, in metres.
//!
//! It reads bytes only: no file system and no external URIs (a buffer that
//! refers to a file is an error naming it; base64 `data:` URIs are decoded).
//! The `gltf` crate splits the container and decodes the accessors; every
//! index, offset, stride and count it would trust is checked first, so the
//! import never panics, and every problem is a [`HandError`] whose message
//! says what is wrong.
//!
//! # What is read
//!
//! The skinned mesh is the node that has both a mesh and a skin (if several
//! do, the one with the most vertices; the first of those on a tie). Its
//! `TRIANGLES` primitives are merged into one [`Mesh`] in order, nothing
//! welded (UV seams stay duplicated vertices); primitives of other modes are
//! skipped, and one without indices gets sequential ones. `TEXCOORD_0` is
//! kept when every primitive has it; `JOINTS_0`/`WEIGHTS_0` (and `_1`)
//! become [`SkinWeights`] on canonical joints when every primitive has them.
//! Accessors may be float or (normalised) integer, interleaved, or sparse.
//!
//! # Joints
//!
//! Skin joints are matched by their node names, word by word and ignoring
//! case: WebXR (`index-finger-phalanx-proximal`), OpenXR
//! (`XR_HAND_JOINT_INDEX_PROXIMAL_EXT`), Mixamo (`mixamorig:RightHandIndex1`),
//! VRM 1.0 and 0.x (`RightIndexProximal`), Unreal (`index_01_r`), Rigify
//! (`f_index.01.R`) and other numbered rigs; `Left`/`Right`/`L`/`R` give
//! [`ImportedHand::side_hint`]. Finger metacarpals and tips a convention
//! lacks are synthesised (on the wrist → knuckle line; at the mesh's end of
//! the last bone); other missing joints are a [`HandError::MissingJoints`].
//!
//! # Space, units, plausibility
//!
//! Vertices and joints are put in world space through the skin's bind pose
//! (inverse bind matrices and the node hierarchy); a mirroring armature
//! keeps faces outward; a rig without scale that is longer than 1 m is taken
//! to be in centimetres (or millimetres). The result must look like a hand
//! (0.03–1 m long, no degenerate or folded-back bones, a mesh the skeleton's
//! size with vertices along every digit), or the import fails with
//! [`HandError::NotAHand`] saying why.
//!
//! The submodules hold the details: `read` (container, buffers,
//! accessors), `mesh` (primitives, material), `names` (joint names),
//! `nodes` (hierarchy, skinned node), `rig` (bind pose, synthesis, checks).

mod mesh;
mod names;
mod nodes;
mod read;
mod rig;

use glam::Vec3;

use crate::hand::error::HandError;
use crate::hand::model::mesh::{Material, Mesh, SkinWeights};
use crate::hand::model::skeleton::{JointId, RestJoints, Side, JOINT_COUNT};

/// A hand read from a `.glb`, in world space (metres), in the skin's rest
/// (bind) pose.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedHand {
    /// The skinned mesh, vertices in the file's order, with canonical skin
    /// weights when the file has them.
    pub mesh: Mesh,
    /// The 25 canonical joints (some possibly synthesised, see the module
    /// documentation).
    pub joints: RestJoints,
    /// Side named by the file (joint names like `Left`/`Right`, `_l`/`_r`,
    /// `mixamorig:LeftHand`), if any.
    pub side_hint: Option<Side>,
    /// The material of the mesh's first triangle primitive that has one
    /// (its factors; textures are not carried).
    pub material: Option<Material>,
}

fn bad(message: impl Into<String>) -> HandError {
    HandError::InvalidGlb(message.into())
}

/// Reads a rigged hand from the bytes of a glTF 2.0 binary (`.glb`).
///
/// See the [module documentation](self) for what is supported, how joints
/// are named and synthesised, and how the result is put in world space.
///
/// # Errors
///
/// - [`HandError::InvalidGlb`]: not a glTF binary (wrong magic, truncated,
///   bad JSON, not glTF), external buffers, out-of-range accessors or
///   indices, inconsistent counts.
/// - [`HandError::NoMesh`] / [`HandError::NoSkin`]: no (triangle) mesh, or a
///   mesh without a skin.
/// - [`HandError::MissingJoints`]: canonical joints that are neither in the
///   skin nor synthesisable, by WebXR name.
/// - [`HandError::NotFinite`]: a NaN or infinite position, weight or
///   transform.
/// - [`HandError::NotAHand`]: the mesh and skeleton do not look like a hand.
pub fn import_glb(bytes: &[u8]) -> Result<ImportedHand, HandError> {
    let file = read::GlbFile::new(bytes)?;
    let root = file.root();
    let tree = nodes::NodeTree::new(root)?;
    let chosen = nodes::choose_node(root, &tree, true)?;
    let skin = root
        .skins
        .get(chosen.skin)
        .ok_or_else(|| bad(format!("skin {} does not exist", chosen.skin)))?;
    let joint_nodes = nodes::skin_joint_nodes(skin, chosen.skin, &tree)?;
    let raw = mesh::read_mesh(&file, chosen.mesh, joint_nodes.len())?;
    let rig = rig::map_joints(&file, skin, &joint_nodes, &tree, chosen.node, &raw)?;

    // Into world space.
    let (mut positions, indices) = to_world(&raw, rig.bind_to_world, "the rig's transform")?;

    let skin_weights: Option<SkinWeights> = raw
        .influences
        .as_ref()
        .map(|inf| rig::canonical_weights(inf, &rig.slot_joint));
    let mut joints = rig.joints;
    rig::synthesise_joints(&mut joints, &positions);
    let missing: Vec<String> = JointId::ALL
        .iter()
        .filter(|j| joints[j.index()].is_none())
        .map(|j| j.webxr_name().to_string())
        .collect();
    if !missing.is_empty() {
        return Err(HandError::MissingJoints(missing));
    }
    let mut joint_positions = [Vec3::ZERO; JOINT_COUNT];
    for (out, j) in joint_positions.iter_mut().zip(joints.iter()) {
        *out = j.unwrap_or(Vec3::ZERO);
    }
    if let Some(j) = JointId::ALL
        .iter()
        .find(|j| !joint_positions[j.index()].is_finite())
    {
        return Err(HandError::NotFinite(format!(
            "joint {} has position {}",
            j.webxr_name(),
            joint_positions[j.index()]
        )));
    }

    // Units: a rig without scale in centimetres (or millimetres).
    let length = rig::hand_length(&joint_positions);
    if length > 1.0 {
        let scale = if length * 0.01 <= 1.0 { 0.01 } else { 0.001 };
        for p in positions.iter_mut().chain(joint_positions.iter_mut()) {
            *p *= scale;
        }
    }
    rig::check_hand(&joint_positions, &positions)?;

    let mesh = Mesh {
        positions,
        indices,
        uvs: raw.uvs,
        skin: skin_weights,
    };
    mesh.validate()?;
    Ok(ImportedHand {
        mesh,
        joints: RestJoints {
            positions: joint_positions,
        },
        side_hint: rig.side,
        material: mesh::read_material(root, chosen.mesh),
    })
}

/// The mesh of a glTF 2.0 binary without a rig (or ignoring it): the node
/// with the largest triangle mesh (the first of those on a tie), in world
/// space, its primitives merged as [`import_glb`] merges them; no skin
/// weights; the file's units (the caller brings it to metres). Returns its
/// material as well.
pub fn import_glb_mesh(bytes: &[u8]) -> Result<(Mesh, Option<Material>), HandError> {
    let file = read::GlbFile::new(bytes)?;
    let root = file.root();
    let tree = nodes::NodeTree::new(root)?;
    let chosen = nodes::choose_node(root, &tree, false)?;
    // Influences, if any, are read (any joint number) and dropped.
    let raw = mesh::read_mesh(&file, chosen.mesh, usize::MAX)?;
    let what = format!("node {}'s transform", chosen.node);
    let (positions, indices) = to_world(&raw, tree.global(chosen.node), &what)?;
    let mesh = Mesh {
        positions,
        indices,
        uvs: raw.uvs,
        skin: None,
    };
    mesh.validate()?;
    Ok((mesh, mesh::read_material(root, chosen.mesh)))
}

/// `raw`'s positions through `world` (`what` names it in the error for a
/// position that is not finite there) and its triangles, turned round
/// where `world` mirrors so that they still face out.
fn to_world(
    raw: &mesh::RawMesh,
    world: glam::Mat4,
    what: &str,
) -> Result<(Vec<Vec3>, Vec<u32>), HandError> {
    let positions: Vec<Vec3> = raw
        .positions
        .iter()
        .map(|&p| world.transform_point3(p))
        .collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(HandError::NotFinite(format!(
            "vertex {i} has position {} once {what} is applied",
            positions[i]
        )));
    }
    let mut indices = raw.indices.clone();
    if world.determinant() < 0.0 {
        for tri in indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
    }
    Ok((positions, indices))
}

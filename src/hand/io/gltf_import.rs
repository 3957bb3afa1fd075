//! Rigged glTF 2.0 binary hands (`.glb`).
//!
//! [`import_glb`] reads a skinned hand mesh and its skeleton from the bytes of
//! a `.glb` file and returns an [`ImportedHand`]: the mesh, the 25 canonical
//! joints ([`JointId`]) in the skin's rest (bind) pose, and the side the
//! file's names claim, in world space, in metres.
//!
//! It reads bytes only: no file system and no external URIs. A buffer that
//! refers to an external file is an error naming it; embedded `data:` URIs
//! (base64) are decoded. It never panics: every index, offset and count in
//! the file is checked before use (the container and the accessors are read
//! here rather than by the `gltf` crate's reader, which trusts them), and
//! every problem is a [`HandError`] whose message says what is wrong.
//!
//! # What is read
//!
//! The skinned mesh is the node that has both a mesh and a skin (if several
//! do, the one with the most vertices; the first of those on a tie). All its
//! `TRIANGLES` primitives are merged into one [`Mesh`], primitive after
//! primitive, each keeping its vertex order; nothing is welded (UV seams stay
//! duplicated vertices). Primitives of other modes are skipped (and listed
//! in the error if nothing remains). A primitive without indices gets
//! sequential ones. `TEXCOORD_0` is kept when every primitive has it.
//! `JOINTS_0`/`WEIGHTS_0` (and `JOINTS_1`/`WEIGHTS_1` when present) become
//! [`SkinWeights`] on canonical joints when every primitive has them.
//! Accessors may be float or (normalised) integer, interleaved, or sparse.
//!
//! # Joint names
//!
//! Each skin joint's node name is split into words (at separators `. _ - :`
//! and spaces, at camelCase and letter/number boundaries, after dropping a
//! `namespace:` and a `mixamorig`/`mixamorig1`/`mixamorig_` prefix) and
//! matched case-insensitively:
//!
//! - WebXR (`wrist`, `thumb-metacarpal`, `index-finger-phalanx-proximal`,
//!   `pinky-finger-tip`, ...) and OpenXR (`XR_HAND_JOINT_INDEX_PROXIMAL_EXT`,
//!   `index_proximal`, ...); a `palm` joint is not canonical.
//! - Mixamo (`mixamorig:RightHand`, `RightHandThumb1..4` = CMC, MCP, IP,
//!   tip; `RightHandIndex1..4` = MCP, PIP, DIP, tip; `Middle`, `Ring`,
//!   `Pinky`). Other numbered rigs (`J_Bip_R_Index1`, Unreal `index_01_r`,
//!   Rigify `f_index.01.R`) read the same way: thumb 1 is the metacarpal,
//!   finger 1 the proximal phalanx.
//! - VRM 1.0 (`RightHand`, `RightThumbMetacarpal/Proximal/Distal`,
//!   `RightIndexProximal/Intermediate/Distal`, `RightLittle...`) and VRM 0.x
//!   (`RightThumbProximal/Intermediate/Distal`, where the thumb's `Proximal`
//!   is its metacarpal: chosen when a thumb `Intermediate` exists and no
//!   thumb `Metacarpal` does).
//! - Side words: `Left`/`Right`, `L`/`R` (`hand_l`, `J_Bip_R_Hand`, `Hand.L`).
//!
//! A wrist is a joint whose words are only `hand` or `wrist` (plus side and
//! filler words such as `joint`, `xr`, `ext`, `bip`, `def`). Bones with
//! `end`, `nub`, `ik`, `twist`, `ctrl`, ... in their name are never
//! canonical. Canonical names on nodes below the skin's joints but not in the
//! skin (leaf tip bones often are not) are used too.
//!
//! [`ImportedHand::side_hint`] is the side named by the canonical joints. If
//! a skin holds both hands, the side with more canonical joints is used (on
//! a tie, the one carrying more skin weight).
//!
//! # Synthesised joints
//!
//! Where a convention has no such joint:
//!
//! - A finger's CMC (Mixamo, VRM, Unreal have no finger metacarpals) is put
//!   on the segment from the wrist to that finger's MCP, at the fraction
//!   measured on the WebXR generic hand: 0.34 (index), 0.32 (middle), 0.33
//!   (ring), 0.50 (little), so that the metacarpal bases fan out from near
//!   the wrist.
//! - A missing tip (VRM has none) extends the last bone: from the DIP (thumb:
//!   IP) along the PIP→DIP (thumb: MCP→IP) direction to the farthest mesh
//!   vertex of that phalanx lying near the axis (within 1.5 × the phalanx's
//!   median radius `r`), minus 1.5 `r`. Vertices belong to the phalanx whose
//!   bone is nearest to them. The 1.5 is measured on the WebXR generic hand,
//!   whose tip joints sit 1.2–1.7 `r` inside the fingertip (WebXR puts a
//!   joint about one joint radius inside the skin); with it the synthesised
//!   tips of that hand land within 4 mm of its real ones. Without such
//!   vertices (or with an implausible result) the tip is 0.5 × the middle
//!   phalanx's length beyond the DIP (that hand's ratio is 0.43–0.58).
//!
//! Joints still missing after that are reported as
//! [`HandError::MissingJoints`] with their WebXR names.
//!
//! # Space and units
//!
//! For skin joint `j`, the bind transform is `B_j = inverse(IBM_j)` and the
//! joint node's global transform from the node hierarchy is `G_j` (node
//! order is irrelevant; joints may be flat siblings or a deep hierarchy).
//! The mesh vertices are in the skin's bind space; `M = G_wrist · IBM_wrist`
//! takes bind space to world space (it carries an armature's rotation and a
//! root scale such as 0.01 for centimetre rigs). Vertices become `M · v` and
//! joints `M · B_j · 0`. A joint named on a node outside the skin is placed
//! through its nearest skin ancestor `a`: `M · B_a · G_a⁻¹ · G_node · 0`.
//! When the skin has no inverse bind matrices (all identity, so `B_j` says
//! nothing), each joint is at the origin of its node's global transform
//! `G_j`, and the vertices are placed by the mesh node's global transform, as
//! an unskinned mesh would be, so that mesh and joints share world space.
//! If `M` mirrors (negative determinant) the triangle winding is reversed so
//! faces still point outward.
//!
//! Units: if, after that, the hand is longer than 1 m from the wrist to the
//! middle fingertip (realistic hands measure 0.12–0.30 m), the rig carried
//! no scale and is taken to be in centimetres (everything divided by 100),
//! or in millimetres (divided by 1000) if it is still longer than 1 m.
//!
//! # Plausibility
//!
//! The result must look like a hand, or the import fails with
//! [`HandError::NotAHand`] saying why: the wrist-to-middle-tip length must
//! be 0.03–1 m, no bone may be shorter than 1% of that, each digit's joints
//! must lead away from the wrist, the mesh's bounding box diagonal must be
//! 0.5–4 × the hand length, and each digit's phalanx bones must be the
//! nearest bones of at least 4% of the vertices, within 0.15 × the hand
//! length (a cube with a hand skeleton fails that).

use std::borrow::Cow;

use glam::{Mat4, Quat, Vec2, Vec3};
use gltf::json;
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::mesh::{Mode, Semantic};
use json::validation::Checked;

use crate::hand::error::HandError;
use crate::hand::model::mesh::{check_size, Material, Mesh, SkinWeights};
use crate::hand::model::skeleton::{Digit, JointId, RestJoints, Side, JOINT_COUNT};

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

/// Largest number of elements read from one accessor.
const MAX_ELEMENTS: u64 = 1 << 24;
/// Largest number of components an accessor without a buffer view (all
/// zeros) may ask for.
const MAX_ZERO_COMPONENTS: u64 = 1 << 20;
/// Skin influence sets read (`JOINTS_0`/`WEIGHTS_0`, `JOINTS_1`/`WEIGHTS_1`).
const INFLUENCE_SETS: usize = 2;
/// Where a synthesised finger CMC lies on the wrist→MCP segment (index,
/// middle, ring, little), measured on the WebXR generic hand.
const CMC_FRACTIONS: [f32; 4] = [0.34, 0.32, 0.33, 0.50];
/// A synthesised tip stops this many finger radii short of the farthest
/// vertex (measured on the WebXR generic hand: 1.2–1.7).
const TIP_RADIUS_FRACTION: f32 = 1.5;
/// A synthesised tip without usable vertices lies this many middle-phalanx
/// lengths beyond the DIP (WebXR generic hand: 0.43–0.58).
const TIP_FALLBACK_FRACTION: f32 = 0.5;
/// Each digit's bones must be nearest to at least this fraction of vertices.
const MIN_DIGIT_VERTEX_FRACTION: f32 = 0.04;
/// Extensions whose data this importer cannot decode.
const UNSUPPORTED_EXTENSIONS: [&str; 3] = [
    "KHR_draco_mesh_compression",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
];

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
    let glb = split_glb(bytes)?;
    let root = parse_json(glb.json)?;
    let ctx = Ctx {
        root: &root,
        buffers: resolve_buffers(&root, glb.bin),
    };
    let tree = NodeTree::new(&root)?;
    let chosen = choose_skinned_node(&root, &tree)?;
    let skin = root
        .skins
        .get(chosen.skin)
        .ok_or_else(|| bad(format!("skin {} does not exist", chosen.skin)))?;
    let joint_nodes = skin_joint_nodes(skin, chosen.skin, &tree)?;
    let raw = read_mesh(&ctx, chosen.mesh, joint_nodes.len())?;
    let rig = map_joints(&ctx, skin, &joint_nodes, &tree, chosen.node, &raw)?;

    // Into world space.
    let m = rig.bind_to_world;
    let mut positions: Vec<Vec3> = raw
        .positions
        .iter()
        .map(|&p| m.transform_point3(p))
        .collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(HandError::NotFinite(format!(
            "vertex {i} has position {} once the rig's transform is applied",
            positions[i]
        )));
    }
    let mut indices = raw.indices;
    if m.determinant() < 0.0 {
        for tri in indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
    }

    let skin_weights = raw
        .influences
        .as_ref()
        .map(|inf| canonical_weights(inf, &rig.slot_joint));
    let mut joints = rig.joints;
    synthesise_joints(&mut joints, &positions);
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
    let length = hand_length(&joint_positions);
    if length > 1.0 {
        let scale = if length * 0.01 <= 1.0 { 0.01 } else { 0.001 };
        for p in positions.iter_mut().chain(joint_positions.iter_mut()) {
            *p *= scale;
        }
    }
    check_hand(&joint_positions, &positions)?;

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
        material: read_material(&root, chosen.mesh),
    })
}

/// The first material a triangle primitive of the mesh names, its factors
/// clamped into their ranges; `None` when there is none (or it does not
/// exist).
fn read_material(root: &json::Root, mesh: usize) -> Option<Material> {
    let index = root
        .meshes
        .get(mesh)?
        .primitives
        .iter()
        .filter(|p| is_triangles(p))
        .find_map(|p| p.material)?;
    let m = root.materials.get(index.value())?;
    let pbr = &m.pbr_metallic_roughness;
    let unit = |x: f32| {
        if x.is_finite() {
            x.clamp(0.0, 1.0)
        } else {
            1.0
        }
    };
    Some(Material {
        name: m
            .name
            .clone()
            .unwrap_or_else(|| format!("material {}", index.value())),
        base_color: pbr.base_color_factor.0.map(unit),
        metallic: unit(pbr.metallic_factor.0),
        roughness: unit(pbr.roughness_factor.0),
        double_sided: m.double_sided,
    })
}

// ---------------------------------------------------------------------------
// Container and JSON
// ---------------------------------------------------------------------------

struct Glb<'a> {
    json: &'a [u8],
    bin: Option<&'a [u8]>,
}

fn le_u32(bytes: &[u8], at: usize) -> Option<u32> {
    let s = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes(s.try_into().ok()?))
}

fn split_glb(bytes: &[u8]) -> Result<Glb<'_>, HandError> {
    if bytes.is_empty() {
        return Err(bad("empty input: there are no bytes to read"));
    }
    let magic = bytes.get(..4).unwrap_or(bytes);
    if magic != b"glTF" {
        if bytes.len() < 4 && b"glTF".starts_with(bytes) {
            return Err(bad(format!(
                "truncated: a glTF binary header is 12 bytes, got {}",
                bytes.len()
            )));
        }
        let text = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
        let hint = if text {
            " (this looks like a text .gltf; only the binary .glb form can be imported)"
        } else {
            ""
        };
        return Err(bad(format!(
            "not a glTF binary: wrong magic \"{}\" (a .glb starts with \"glTF\"){hint}",
            magic.escape_ascii()
        )));
    }
    let (Some(version), Some(declared)) = (le_u32(bytes, 4), le_u32(bytes, 8)) else {
        return Err(bad(format!(
            "truncated: a glTF binary header is 12 bytes, got {}",
            bytes.len()
        )));
    };
    if version != 2 {
        return Err(bad(format!(
            "unsupported glTF binary version {version}; only version 2 can be imported"
        )));
    }
    let declared = declared as usize;
    if declared > bytes.len() {
        return Err(bad(format!(
            "truncated: file says {declared} bytes, got {}",
            bytes.len()
        )));
    }
    let body = bytes
        .get(12..declared)
        .filter(|b| b.len() >= 8)
        .ok_or_else(|| {
            bad(format!(
                "the header says the file is {declared} bytes, too short to hold a JSON chunk"
            ))
        })?;

    let mut at = 0usize;
    let mut index = 0usize;
    let mut json = None;
    let mut bin = None;
    while body.len().saturating_sub(at) >= 8 {
        let (Some(len), Some(kind)) = (le_u32(body, at), body.get(at + 4..at + 8)) else {
            break;
        };
        let start = at + 8;
        let name = match kind {
            b"JSON" => "JSON",
            b"BIN\0" => "BIN",
            _ => "unknown",
        };
        let end = start
            .checked_add(len as usize)
            .filter(|&e| e <= body.len())
            .ok_or_else(|| {
                bad(format!(
                    "truncated: {name} chunk {index} says {len} bytes, only {} remain",
                    body.len() - start
                ))
            })?;
        let data = body.get(start..end).unwrap_or_default();
        match (index, kind) {
            (0, b"JSON") => json = Some(data),
            (0, _) => {
                return Err(bad(format!(
                    "the first chunk must be JSON, found \"{}\"",
                    kind.escape_ascii()
                )));
            }
            (_, b"JSON") => return Err(bad("the file has a second JSON chunk")),
            (_, b"BIN\0") if bin.is_none() => bin = Some(data),
            _ => {} // Unknown chunks are skipped, as the spec asks.
        }
        at = end;
        index += 1;
    }
    let json = json.ok_or_else(|| bad("the file has no JSON chunk"))?;
    Ok(Glb { json, bin })
}

fn parse_json(bytes: &[u8]) -> Result<json::Root, HandError> {
    let value: json::Value = json::deserialize::from_slice(bytes)
        .map_err(|e| bad(format!("the JSON chunk is not valid JSON: {e}")))?;
    let Some(object) = value.as_object() else {
        return Err(bad(
            "valid JSON but not glTF: the top level is not an object",
        ));
    };
    let Some(asset) = object.get("asset") else {
        return Err(bad("valid JSON but not glTF: there is no \"asset\" object"));
    };
    let Some(version) = asset.get("version").and_then(|v| v.as_str()) else {
        return Err(bad(
            "valid JSON but not glTF: \"asset\" has no \"version\" string",
        ));
    };
    if !(version == "2" || version.starts_with("2.")) {
        return Err(bad(format!(
            "glTF version {version:?} is not supported; only 2.x is"
        )));
    }
    let root: json::Root = json::deserialize::from_value(value)
        .map_err(|e| bad(format!("valid JSON but not glTF 2.0: {e}")))?;
    if let Some(ext) = root
        .extensions_required
        .iter()
        .find(|e| UNSUPPORTED_EXTENSIONS.contains(&e.as_str()))
    {
        return Err(bad(format!(
            "the file requires the extension {ext}, which this importer cannot decode (export it without mesh compression)"
        )));
    }
    Ok(root)
}

/// The document and its buffers' bytes (or why a buffer is unusable; that is
/// an error only if the buffer is read).
struct Ctx<'a> {
    root: &'a json::Root,
    buffers: Vec<Result<Cow<'a, [u8]>, String>>,
}

impl Ctx<'_> {
    fn buffer(&self, i: usize) -> Result<&[u8], HandError> {
        match self.buffers.get(i) {
            None => Err(bad(format!(
                "buffer {i} does not exist (the file has {})",
                self.buffers.len()
            ))),
            Some(Err(m)) => Err(bad(m.clone())),
            Some(Ok(d)) => Ok(d),
        }
    }
}

fn resolve_buffers<'a>(
    root: &json::Root,
    bin: Option<&'a [u8]>,
) -> Vec<Result<Cow<'a, [u8]>, String>> {
    root.buffers
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let declared = b.byte_length.0;
            let (data, source): (Cow<'a, [u8]>, &str) = match b.uri.as_deref() {
                None => match bin {
                    Some(bin) => (Cow::Borrowed(bin), "the BIN chunk"),
                    None => return Err(format!("buffer {i} has no uri and the file has no BIN chunk")),
                },
                Some(uri) if uri.starts_with("data:") => {
                    let data = decode_data_uri(uri)
                        .ok_or_else(|| format!("buffer {i} has a data: URI that is not valid base64"))?;
                    (Cow::Owned(data), "its data: URI")
                }
                Some(uri) => {
                    return Err(format!(
                        "buffer {i} refers to an external file {uri:?}; only self-contained .glb files can be imported"
                    ))
                }
            };
            if (data.len() as u64) < declared {
                return Err(format!("buffer {i} says {declared} bytes but {source} holds only {}", data.len()));
            }
            let declared = declared as usize;
            Ok(match data {
                Cow::Borrowed(d) => Cow::Borrowed(d.get(..declared).unwrap_or(d)),
                Cow::Owned(mut v) => {
                    v.truncate(declared);
                    Cow::Owned(v)
                }
            })
        })
        .collect()
}

/// Decodes `data:[<type>];base64,<data>`.
fn decode_data_uri(uri: &str) -> Option<Vec<u8>> {
    let comma = uri.find(',')?;
    let header = uri.get(..comma)?;
    if !header.ends_with(";base64") {
        return None;
    }
    let mut out = Vec::with_capacity(uri.len() / 4 * 3);
    let mut acc: u32 = 0;
    let mut bits = 0u32;
    for c in uri.get(comma + 1..)?.bytes() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Some(out)
}

// ---------------------------------------------------------------------------
// Accessors
// ---------------------------------------------------------------------------

/// An accessor's elements as numbers (normalised when the accessor is).
#[derive(Debug)]
struct Acc {
    label: String,
    ty: Type,
    ct: ComponentType,
    normalized: bool,
    count: usize,
    comps: usize,
    data: Vec<f64>,
}

impl Acc {
    fn get(&self, element: usize, component: usize) -> f64 {
        self.data
            .get(element * self.comps + component)
            .copied()
            .unwrap_or(0.0)
    }

    fn expect(&self, want: Type) -> Result<(), HandError> {
        if self.ty == want {
            Ok(())
        } else {
            Err(bad(format!(
                "{} is {}, expected {}",
                self.label,
                type_name(self.ty),
                type_name(want)
            )))
        }
    }
}

fn type_name(t: Type) -> &'static str {
    match t {
        Type::Scalar => "SCALAR",
        Type::Vec2 => "VEC2",
        Type::Vec3 => "VEC3",
        Type::Vec4 => "VEC4",
        Type::Mat2 => "MAT2",
        Type::Mat3 => "MAT3",
        Type::Mat4 => "MAT4",
    }
}

/// (columns, rows) of an element.
fn shape(t: Type) -> (usize, usize) {
    match t {
        Type::Scalar => (1, 1),
        Type::Vec2 => (1, 2),
        Type::Vec3 => (1, 3),
        Type::Vec4 => (1, 4),
        Type::Mat2 => (2, 2),
        Type::Mat3 => (3, 3),
        Type::Mat4 => (4, 4),
    }
}

fn component_size(ct: ComponentType) -> usize {
    match ct {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

fn decode(ct: ComponentType, bytes: &[u8], at: usize, normalized: bool) -> Option<f64> {
    let take = |n: usize| bytes.get(at..at.checked_add(n)?);
    // The raw integer and, for normalised values, the largest magnitude it
    // stands for 1.0 at (signed values clamp at -1, as glTF specifies).
    let (v, max) = match ct {
        ComponentType::I8 => (
            f64::from(i8::from_le_bytes(take(1)?.try_into().ok()?)),
            127.0,
        ),
        ComponentType::U8 => (
            f64::from(u8::from_le_bytes(take(1)?.try_into().ok()?)),
            255.0,
        ),
        ComponentType::I16 => (
            f64::from(i16::from_le_bytes(take(2)?.try_into().ok()?)),
            32767.0,
        ),
        ComponentType::U16 => (
            f64::from(u16::from_le_bytes(take(2)?.try_into().ok()?)),
            65535.0,
        ),
        ComponentType::U32 => (
            f64::from(u32::from_le_bytes(take(4)?.try_into().ok()?)),
            f64::from(u32::MAX),
        ),
        ComponentType::F32 => {
            return Some(f64::from(f32::from_le_bytes(take(4)?.try_into().ok()?)))
        }
    };
    Some(if normalized { (v / max).max(-1.0) } else { v })
}

/// The bytes of buffer view `v` and its stride for elements of `elem` bytes.
fn view_bytes<'c>(
    ctx: &'c Ctx,
    v: usize,
    label: &str,
    elem: usize,
) -> Result<(&'c [u8], usize), HandError> {
    let view = ctx.root.buffer_views.get(v).ok_or_else(|| {
        bad(format!(
            "{label} uses buffer view {v}, which does not exist (the file has {})",
            ctx.root.buffer_views.len()
        ))
    })?;
    let b = view.buffer.value();
    let buffer = ctx.buffer(b)?;
    let start = view.byte_offset.map_or(0, |o| o.0);
    let len = view.byte_length.0;
    let end = start
        .checked_add(len)
        .filter(|&e| e <= buffer.len() as u64)
        .ok_or_else(|| {
            bad(format!(
                "buffer view {v} (bytes {start}..{}) lies outside buffer {b} ({} bytes)",
                start.saturating_add(len),
                buffer.len()
            ))
        })?;
    let stride = view.byte_stride.map_or(elem, |s| s.0);
    if stride < elem {
        return Err(bad(format!("buffer view {v} has byteStride {stride}, less than the {elem}-byte elements of {label}")));
    }
    let bytes = buffer.get(start as usize..end as usize).unwrap_or_default();
    Ok((bytes, stride))
}

fn read_accessor(ctx: &Ctx, index: usize, what: &str) -> Result<Acc, HandError> {
    let a = ctx.root.accessors.get(index).ok_or_else(|| {
        bad(format!(
            "{what}: accessor {index} does not exist (the file has {})",
            ctx.root.accessors.len()
        ))
    })?;
    let label = format!("accessor {index} ({what})");
    let Checked::Valid(GenericComponentType(ct)) = a.component_type else {
        return Err(bad(format!("{label} has an unknown componentType")));
    };
    let Checked::Valid(ty) = a.type_ else {
        return Err(bad(format!("{label} has an unknown type")));
    };
    let (cols, rows) = shape(ty);
    let csize = component_size(ct);
    // Matrix columns start on 4-byte boundaries.
    let col_stride = if cols > 1 {
        (rows * csize + 3) & !3
    } else {
        rows * csize
    };
    let elem = cols * col_stride;
    let comps = cols * rows;
    if a.count.0 > MAX_ELEMENTS {
        return Err(bad(format!(
            "{label} has {} elements, more than the {MAX_ELEMENTS} this importer reads",
            a.count.0
        )));
    }
    let count = a.count.0 as usize;
    let mut data = Vec::new();
    match a.buffer_view {
        Some(v) => {
            let v = v.value();
            let (bytes, stride) = view_bytes(ctx, v, &label, elem)?;
            let offset = a.byte_offset.map_or(0, |o| o.0);
            let needed = if count == 0 {
                0
            } else {
                u128::from(offset) + stride as u128 * (count as u128 - 1) + elem as u128
            };
            if needed > bytes.len() as u128 {
                return Err(bad(format!(
                    "{label} is out of bounds: {count} elements from byte {offset} with stride {stride} need {needed} bytes, but buffer view {v} holds {}",
                    bytes.len()
                )));
            }
            let offset = offset as usize;
            data.reserve_exact(count * comps);
            for e in 0..count {
                let base = offset + e * stride;
                for c in 0..cols {
                    for r in 0..rows {
                        let at = base + c * col_stride + r * csize;
                        let value = decode(ct, bytes, at, a.normalized)
                            .ok_or_else(|| bad(format!("{label}: element {e} is out of bounds")))?;
                        data.push(value);
                    }
                }
            }
        }
        None => {
            if (count * comps) as u64 > MAX_ZERO_COMPONENTS {
                return Err(bad(format!(
                    "{label} has no buffer view and {count} elements"
                )));
            }
            data = vec![0.0; count * comps];
        }
    }
    if let Some(sparse) = &a.sparse {
        let n = sparse.count.0;
        if n > count as u64 {
            return Err(bad(format!(
                "{label} has {n} sparse elements, more than its {count} elements"
            )));
        }
        let n = n as usize;
        let Checked::Valid(json::accessor::IndexComponentType(ict)) = sparse.indices.component_type
        else {
            return Err(bad(format!(
                "{label} has sparse indices of an unknown componentType"
            )));
        };
        let isize_ = component_size(ict);
        let (ibytes, _) = view_bytes(ctx, sparse.indices.buffer_view.value(), &label, isize_)?;
        let (vbytes, _) = view_bytes(ctx, sparse.values.buffer_view.value(), &label, elem)?;
        let ioff = sparse.indices.byte_offset.0 as u128;
        let voff = sparse.values.byte_offset.0 as u128;
        if ioff + (n * isize_) as u128 > ibytes.len() as u128
            || voff + (n * elem) as u128 > vbytes.len() as u128
        {
            return Err(bad(format!(
                "{label}: its sparse indices or values are out of bounds"
            )));
        }
        let (ioff, voff) = (ioff as usize, voff as usize);
        for s in 0..n {
            let target = decode(ict, ibytes, ioff + s * isize_, false).unwrap_or(f64::MAX);
            if target >= count as f64 {
                return Err(bad(format!(
                    "{label}: sparse index {target} is out of range for {count} elements"
                )));
            }
            let target = target as usize;
            for c in 0..cols {
                for r in 0..rows {
                    let at = voff + s * elem + c * col_stride + r * csize;
                    let value = decode(ct, vbytes, at, a.normalized).ok_or_else(|| {
                        bad(format!("{label}: sparse value {s} is out of bounds"))
                    })?;
                    if let Some(slot) = data.get_mut(target * comps + c * rows + r) {
                        *slot = value;
                    }
                }
            }
        }
    }
    Ok(Acc {
        label,
        ty,
        ct,
        normalized: a.normalized,
        count,
        comps,
        data,
    })
}

fn read_vec3s(ctx: &Ctx, index: usize, what: &str) -> Result<Vec<Vec3>, HandError> {
    let a = read_accessor(ctx, index, what)?;
    a.expect(Type::Vec3)?;
    Ok((0..a.count)
        .map(|e| Vec3::new(a.get(e, 0) as f32, a.get(e, 1) as f32, a.get(e, 2) as f32))
        .collect())
}

fn read_vec2s(ctx: &Ctx, index: usize, what: &str) -> Result<Vec<Vec2>, HandError> {
    let a = read_accessor(ctx, index, what)?;
    a.expect(Type::Vec2)?;
    Ok((0..a.count)
        .map(|e| Vec2::new(a.get(e, 0) as f32, a.get(e, 1) as f32))
        .collect())
}

fn read_vec4s(ctx: &Ctx, index: usize, what: &str) -> Result<Acc, HandError> {
    let a = read_accessor(ctx, index, what)?;
    a.expect(Type::Vec4)?;
    Ok(a)
}

fn read_indices(ctx: &Ctx, index: usize, what: &str) -> Result<Vec<u32>, HandError> {
    let a = read_accessor(ctx, index, what)?;
    a.expect(Type::Scalar)?;
    if !matches!(
        a.ct,
        ComponentType::U8 | ComponentType::U16 | ComponentType::U32
    ) || a.normalized
    {
        return Err(bad(format!("{} must hold unsigned integers", a.label)));
    }
    Ok((0..a.count).map(|e| a.get(e, 0) as u32).collect())
}

fn read_mat4s(ctx: &Ctx, index: usize, what: &str) -> Result<Vec<Mat4>, HandError> {
    let a = read_accessor(ctx, index, what)?;
    a.expect(Type::Mat4)?;
    Ok((0..a.count)
        .map(|e| {
            let mut cols = [0f32; 16];
            for (k, c) in cols.iter_mut().enumerate() {
                *c = a.get(e, k) as f32;
            }
            Mat4::from_cols_array(&cols)
        })
        .collect())
}

// ---------------------------------------------------------------------------
// Nodes
// ---------------------------------------------------------------------------

struct NodeTree {
    names: Vec<String>,
    parent: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    global: Vec<Mat4>,
}

impl NodeTree {
    fn new(root: &json::Root) -> Result<Self, HandError> {
        let n = root.nodes.len();
        let names: Vec<String> = root
            .nodes
            .iter()
            .map(|node| node.name.clone().unwrap_or_default())
            .collect();
        let label = |i: usize| format!("node {i} {:?}", names.get(i).map_or("", String::as_str));
        let mut local = Vec::with_capacity(n);
        for (i, node) in root.nodes.iter().enumerate() {
            let m = match node.matrix {
                Some(m) => Mat4::from_cols_array(&m),
                None => {
                    let t = Vec3::from_array(node.translation.unwrap_or([0.0; 3]));
                    let q = node
                        .rotation
                        .map_or(Quat::IDENTITY, |r| Quat::from_array(r.0));
                    let s = Vec3::from_array(node.scale.unwrap_or([1.0; 3]));
                    let len = q.length();
                    if !(len.is_finite() && len > 1e-6) {
                        return Err(bad(format!(
                            "{} has a zero or non-finite rotation",
                            label(i)
                        )));
                    }
                    Mat4::from_scale_rotation_translation(s, q / len, t)
                }
            };
            if !m.is_finite() {
                return Err(HandError::NotFinite(format!(
                    "{} has a non-finite transform",
                    label(i)
                )));
            }
            local.push(m);
        }
        let mut parent: Vec<Option<usize>> = vec![None; n];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (p, node) in root.nodes.iter().enumerate() {
            for c in node.children.iter().flatten() {
                let c = c.value();
                if c >= n {
                    return Err(bad(format!(
                        "{} lists child {c}, but the file has {n} nodes",
                        label(p)
                    )));
                }
                if c == p {
                    return Err(bad(format!("{} is its own child", label(p))));
                }
                match parent[c] {
                    Some(q) if q == p => continue,
                    Some(q) => {
                        return Err(bad(format!(
                            "{} has two parents (nodes {q} and {p})",
                            label(c)
                        )));
                    }
                    None => {}
                }
                parent[c] = Some(p);
                children[p].push(c);
            }
        }
        let mut global: Vec<Option<Mat4>> = vec![None; n];
        for i in 0..n {
            if global[i].is_some() {
                continue;
            }
            let mut chain = vec![i];
            let mut cur = i;
            while let Some(p) = parent[cur] {
                if global[p].is_some() {
                    break;
                }
                if chain.len() > n {
                    return Err(bad(format!(
                        "the node hierarchy has a cycle through {}",
                        label(i)
                    )));
                }
                chain.push(p);
                cur = p;
            }
            let mut acc = parent[cur]
                .and_then(|p| global[p])
                .unwrap_or(Mat4::IDENTITY);
            for &c in chain.iter().rev() {
                acc *= local[c];
                global[c] = Some(acc);
            }
        }
        let global: Vec<Mat4> = global
            .into_iter()
            .map(|g| g.unwrap_or(Mat4::IDENTITY))
            .collect();
        if let Some(i) = global.iter().position(|g| !g.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "the global transform of {} is not finite",
                label(i)
            )));
        }
        Ok(Self {
            names,
            parent,
            children,
            global,
        })
    }

    fn name(&self, i: usize) -> &str {
        self.names.get(i).map_or("", String::as_str)
    }

    fn global(&self, i: usize) -> Mat4 {
        self.global.get(i).copied().unwrap_or(Mat4::IDENTITY)
    }

    fn parent(&self, i: usize) -> Option<usize> {
        self.parent.get(i).copied().flatten()
    }

    /// `i` and its ancestors, nearest first.
    fn ancestry(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let n = self.names.len();
        std::iter::successors(Some(i), move |&c| self.parent(c)).take(n + 1)
    }
}

struct Chosen {
    node: usize,
    mesh: usize,
    skin: usize,
}

fn is_triangles(p: &json::mesh::Primitive) -> bool {
    p.mode == Checked::Valid(Mode::Triangles)
}

fn choose_skinned_node(root: &json::Root, tree: &NodeTree) -> Result<Chosen, HandError> {
    let mut best: Option<(Chosen, u64)> = None;
    for (i, node) in root.nodes.iter().enumerate() {
        let (Some(m), Some(s)) = (node.mesh, node.skin) else {
            continue;
        };
        let (m, s) = (m.value(), s.value());
        let mesh = root.meshes.get(m).ok_or_else(|| {
            bad(format!(
                "node {i} uses mesh {m}, which does not exist (the file has {})",
                root.meshes.len()
            ))
        })?;
        if root.skins.get(s).is_none() {
            return Err(bad(format!(
                "node {i} uses skin {s}, which does not exist (the file has {})",
                root.skins.len()
            )));
        }
        let vertices = mesh
            .primitives
            .iter()
            .filter(|p| is_triangles(p))
            .filter_map(|p| p.attributes.get(&Checked::Valid(Semantic::Positions)))
            .filter_map(|a| root.accessors.get(a.value()))
            .fold(0u64, |acc, a| acc.saturating_add(a.count.0));
        if best.as_ref().is_none_or(|(_, v)| vertices > *v) {
            best = Some((
                Chosen {
                    node: i,
                    mesh: m,
                    skin: s,
                },
                vertices,
            ));
        }
    }
    if let Some((chosen, vertices)) = best {
        // Refused before anything is read: a mesh over the limits would
        // take seconds and hundreds of megabytes to bind.
        let triangles = root.meshes[chosen.mesh]
            .primitives
            .iter()
            .filter(|p| is_triangles(p))
            .filter_map(|p| {
                p.indices
                    .or_else(|| {
                        p.attributes
                            .get(&Checked::Valid(Semantic::Positions))
                            .copied()
                    })
                    .and_then(|a| root.accessors.get(a.value()))
            })
            .fold(0u64, |acc, a| acc.saturating_add(a.count.0 / 3));
        check_size(&format!("mesh {}", chosen.mesh), vertices, triangles)?;
        return Ok(chosen);
    }
    if root.meshes.is_empty() {
        return Err(HandError::NoMesh("the file has no meshes".into()));
    }
    match root.nodes.iter().position(|n| n.mesh.is_some()) {
        Some(i) => Err(HandError::NoSkin(format!(
            "node {i} {:?} has a mesh but no skin; a rigged (skinned) hand is needed",
            tree.name(i)
        ))),
        None => Err(HandError::NoMesh(
            "the file has meshes but no node places one".into(),
        )),
    }
}

fn skin_joint_nodes(
    skin: &json::Skin,
    index: usize,
    tree: &NodeTree,
) -> Result<Vec<usize>, HandError> {
    let n = tree.names.len();
    skin.joints
        .iter()
        .map(|j| {
            let j = j.value();
            if j < n {
                Ok(j)
            } else {
                Err(bad(format!(
                    "skin {index} lists joint node {j}, but the file has {n} nodes"
                )))
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Mesh
// ---------------------------------------------------------------------------

/// Up to eight (skin joint slot, weight) pairs a vertex.
type Influences = [(u32, f32); 4 * INFLUENCE_SETS];

#[derive(Default)]
struct RawMesh {
    positions: Vec<Vec3>,
    indices: Vec<u32>,
    uvs: Option<Vec<Vec2>>,
    influences: Option<Vec<Influences>>,
}

fn read_mesh(ctx: &Ctx, mesh_index: usize, joint_count: usize) -> Result<RawMesh, HandError> {
    let mesh = ctx
        .root
        .meshes
        .get(mesh_index)
        .ok_or_else(|| bad(format!("mesh {mesh_index} does not exist")))?;
    let mesh_name = mesh.name.as_deref().unwrap_or("");
    let mut positions: Vec<Vec3> = Vec::new();
    let mut indices: Vec<u32> = Vec::new();
    let mut uvs: Option<Vec<Vec2>> = Some(Vec::new());
    let mut influences: Option<Vec<Influences>> = Some(Vec::new());
    let mut skipped = Vec::new();
    let mut used = 0usize;
    for (p, prim) in mesh.primitives.iter().enumerate() {
        match prim.mode {
            Checked::Valid(Mode::Triangles) => {}
            Checked::Valid(mode) => {
                skipped.push(format!("primitive {p} ({mode:?})"));
                continue;
            }
            Checked::Invalid => {
                skipped.push(format!("primitive {p} (unknown mode)"));
                continue;
            }
        }
        used += 1;
        let attr = |s: Semantic| prim.attributes.get(&Checked::Valid(s)).map(|i| i.value());
        let pos_index = attr(Semantic::Positions)
            .ok_or_else(|| bad(format!("primitive {p} has no POSITION attribute")))?;
        let pos = read_vec3s(ctx, pos_index, &format!("POSITION of primitive {p}"))?;
        let n = pos.len();
        let base = positions.len();
        if base + n > u32::MAX as usize {
            return Err(bad("the mesh has too many vertices"));
        }
        if let Some(v) = pos.iter().position(|v| !v.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "vertex {} (element {v} of primitive {p}'s POSITION) has position {}",
                base + v,
                pos[v]
            )));
        }
        match prim.indices {
            Some(ix) => {
                let idx = read_indices(ctx, ix.value(), &format!("indices of primitive {p}"))?;
                if idx.len() % 3 != 0 {
                    return Err(bad(format!(
                        "primitive {p} has {} indices, not a multiple of 3 (triangles)",
                        idx.len()
                    )));
                }
                if let Some(&i) = idx.iter().find(|&&i| i as usize >= n) {
                    return Err(bad(format!(
                        "primitive {p}: triangle index {i} is out of range for its {n} vertices"
                    )));
                }
                indices.extend(idx.iter().map(|&i| i + base as u32));
            }
            None => {
                if n % 3 != 0 {
                    return Err(bad(format!(
                        "primitive {p} has no indices and {n} vertices, not a multiple of 3 (triangles)"
                    )));
                }
                indices.extend((0..n as u32).map(|i| i + base as u32));
            }
        }
        positions.extend_from_slice(&pos);

        if let Some(all) = &mut uvs {
            match attr(Semantic::TexCoords(0)) {
                Some(t) => {
                    let uv = read_vec2s(ctx, t, &format!("TEXCOORD_0 of primitive {p}"))?;
                    check_count(uv.len(), n, "TEXCOORD_0", p)?;
                    all.extend(uv);
                }
                None => uvs = None,
            }
        }
        if let Some(all) = &mut influences {
            match read_influences(ctx, &attr, n, p, base, joint_count)? {
                Some(inf) => all.extend(inf),
                None => influences = None,
            }
        }
    }
    if used == 0 {
        return Err(HandError::NoMesh(if skipped.is_empty() {
            format!("mesh {mesh_index} {mesh_name:?} has no primitives")
        } else {
            format!(
                "mesh {mesh_index} {mesh_name:?} has no triangle primitives (skipped {})",
                skipped.join(", ")
            )
        }));
    }
    Ok(RawMesh {
        positions,
        indices,
        uvs,
        influences,
    })
}

fn check_count(got: usize, vertices: usize, what: &str, primitive: usize) -> Result<(), HandError> {
    if got == vertices {
        Ok(())
    } else {
        Err(bad(format!(
            "accessor count mismatch: primitive {primitive}'s {what} has {got} elements for {vertices} vertices"
        )))
    }
}

fn read_influences(
    ctx: &Ctx,
    attr: &dyn Fn(Semantic) -> Option<usize>,
    n: usize,
    p: usize,
    base: usize,
    joint_count: usize,
) -> Result<Option<Vec<Influences>>, HandError> {
    let mut out = vec![[(0u32, 0f32); 4 * INFLUENCE_SETS]; n];
    for set in 0..INFLUENCE_SETS {
        let (Some(j), Some(w)) = (
            attr(Semantic::Joints(set as u32)),
            attr(Semantic::Weights(set as u32)),
        ) else {
            if set == 0 {
                return Ok(None);
            }
            break;
        };
        let ja = read_vec4s(ctx, j, &format!("JOINTS_{set} of primitive {p}"))?;
        let wa = read_vec4s(ctx, w, &format!("WEIGHTS_{set} of primitive {p}"))?;
        check_count(ja.count, n, &format!("JOINTS_{set}"), p)?;
        check_count(wa.count, n, &format!("WEIGHTS_{set}"), p)?;
        for (v, slots) in out.iter_mut().enumerate() {
            for k in 0..4 {
                let slot = ja.get(v, k);
                let weight = wa.get(v, k) as f32;
                if !weight.is_finite() {
                    return Err(HandError::NotFinite(format!(
                        "vertex {} has skin weight {weight}",
                        base + v
                    )));
                }
                let weight = weight.max(0.0);
                if weight > 0.0 && !(slot >= 0.0 && slot < joint_count as f64) {
                    return Err(bad(format!(
                        "vertex {}: JOINTS_{set} names joint {slot}, but the skin has {joint_count} joints",
                        base + v
                    )));
                }
                slots[set * 4 + k] = (slot as u32, weight);
            }
        }
    }
    Ok(Some(out))
}

// ---------------------------------------------------------------------------
// Joint names
// ---------------------------------------------------------------------------

#[derive(Debug, Clone, Copy, PartialEq)]
enum Segment {
    Metacarpal,
    Proximal,
    Intermediate,
    Distal,
    Tip,
    Number(u32),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Wrist,
    Digit(Digit, Segment),
    Other,
}

/// Words that say nothing about which joint a name is.
const FILLER: [&str; 24] = [
    "finger",
    "fingers",
    "phalanx",
    "phalange",
    "phalanges",
    "joint",
    "jnt",
    "xr",
    "ext",
    "j",
    "bip",
    "def",
    "org",
    "b",
    "bn",
    "bone",
    "c",
    "sk",
    "skin",
    "deform",
    "rig",
    "armature",
    "f",
    "digit",
];
/// Words that make a bone non-canonical (helpers, ends, controls).
const DISQUALIFY: [&str; 16] = [
    "end", "nub", "leaf", "ik", "fk", "twist", "ctrl", "control", "pole", "target", "helper",
    "roll", "mch", "null", "socket", "ref",
];

/// Splits a bone name into lowercase words (see the module documentation).
fn name_words(name: &str) -> Vec<String> {
    let mut s = name;
    if let Some(i) = s.rfind([':', '|']) {
        s = s.get(i + 1..).unwrap_or("");
    }
    if s.len() >= 9
        && s.get(..9)
            .is_some_and(|p| p.eq_ignore_ascii_case("mixamorig"))
    {
        s = s.get(9..).unwrap_or("");
        s = s.trim_start_matches(|c: char| c.is_ascii_digit());
        s = s.trim_start_matches(['_', '-', '.', ' ']);
    }
    // Blender's duplicate suffix `.001`.
    if let Some(i) = s.rfind('.') {
        let suffix = s.get(i + 1..).unwrap_or("");
        if suffix.len() == 3 && suffix.bytes().all(|b| b.is_ascii_digit()) {
            s = s.get(..i).unwrap_or(s);
        }
    }
    let chars: Vec<char> = s.chars().collect();
    let mut words = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            if !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
            continue;
        }
        if let Some(&prev) = i.checked_sub(1).and_then(|j| chars.get(j)) {
            let next = chars.get(i + 1).copied();
            let boundary = (prev.is_lowercase() && c.is_uppercase())
                || (prev.is_alphabetic() && c.is_numeric())
                || (prev.is_numeric() && c.is_alphabetic())
                || (prev.is_uppercase()
                    && c.is_uppercase()
                    && next.is_some_and(char::is_lowercase));
            if boundary && !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
        }
        cur.extend(c.to_lowercase());
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

/// The side and joint kind a bone name says.
fn parse_name(name: &str) -> (Option<Side>, Kind) {
    let mut side = None;
    let mut conflicting = false;
    let mut digit = None;
    let mut segment = None;
    let mut number = None;
    let mut hand = false;
    let mut other = false;
    let mut disqualified = false;
    let mut set_side = |s: Side| {
        if side.is_some_and(|old| old != s) {
            conflicting = true;
        }
        side = Some(s);
    };
    for w in name_words(name) {
        match w.as_str() {
            "left" | "l" | "lt" => set_side(Side::Left),
            "right" | "r" | "rt" => set_side(Side::Right),
            "thumb" | "pollex" if digit.is_none() => digit = Some(Digit::Thumb),
            "index" | "pointer" | "forefinger" if digit.is_none() => digit = Some(Digit::Index),
            "middle" if digit.is_none() => digit = Some(Digit::Middle),
            "middle" => segment = segment.or(Some(Segment::Intermediate)),
            "ring" if digit.is_none() => digit = Some(Digit::Ring),
            "little" | "pinky" | "pinkie" | "small" if digit.is_none() => {
                digit = Some(Digit::Little)
            }
            "metacarpal" | "metacarpus" | "meta" => segment = Some(Segment::Metacarpal),
            "proximal" | "prox" => segment = Some(Segment::Proximal),
            "intermediate" | "medial" | "inter" | "mid" => segment = Some(Segment::Intermediate),
            "distal" | "dist" => segment = Some(Segment::Distal),
            "tip" | "tips" => segment = Some(Segment::Tip),
            "hand" | "wrist" => hand = true,
            w if DISQUALIFY.contains(&w) => disqualified = true,
            w if w.chars().all(|c| c.is_ascii_digit()) => {
                if digit.is_some() && number.is_none() {
                    number = w.parse().ok();
                }
            }
            w if FILLER.contains(&w) => {}
            _ => other = true,
        }
    }
    let side = if conflicting { None } else { side };
    let kind = if disqualified {
        Kind::Other
    } else if let Some(d) = digit {
        match segment.or(number.map(Segment::Number)) {
            Some(s) => Kind::Digit(d, s),
            None => Kind::Other,
        }
    } else if hand && !other {
        Kind::Wrist
    } else {
        Kind::Other
    };
    (side, kind)
}

/// The canonical joint of a parsed name. `vrm0_thumb`: the thumb's
/// `Proximal` is its metacarpal.
fn joint_of(kind: Kind, vrm0_thumb: bool) -> Option<JointId> {
    match kind {
        Kind::Wrist => Some(JointId::Wrist),
        Kind::Other => None,
        Kind::Digit(d, seg) => {
            let k = if d == Digit::Thumb {
                match seg {
                    Segment::Metacarpal => 0,
                    Segment::Proximal => usize::from(!vrm0_thumb),
                    Segment::Intermediate => 1,
                    Segment::Distal => 2,
                    Segment::Tip => 3,
                    Segment::Number(n @ 1..=4) => n as usize - 1,
                    Segment::Number(_) => return None,
                }
            } else {
                match seg {
                    Segment::Metacarpal => 0,
                    Segment::Proximal => 1,
                    Segment::Intermediate => 2,
                    Segment::Distal => 3,
                    Segment::Tip => 4,
                    Segment::Number(n @ 0..=4) => n as usize,
                    Segment::Number(_) => return None,
                }
            };
            d.joints().get(k).copied()
        }
    }
}

// ---------------------------------------------------------------------------
// Rig: names to canonical joints, bind pose in world space
// ---------------------------------------------------------------------------

struct Rig {
    /// Canonical joints found in the file, in world space (file units).
    joints: [Option<Vec3>; JOINT_COUNT],
    /// The canonical joint each skin joint slot's weights go to.
    slot_joint: Vec<JointId>,
    /// Bind space to world space.
    bind_to_world: Mat4,
    side: Option<Side>,
}

struct Named {
    node: usize,
    /// Skin joint slot, or `None` for a node below the skin's joints.
    slot: Option<usize>,
    side: Option<Side>,
    kind: Kind,
}

fn map_joints(
    ctx: &Ctx,
    skin: &json::Skin,
    joint_nodes: &[usize],
    tree: &NodeTree,
    mesh_node: usize,
    raw: &RawMesh,
) -> Result<Rig, HandError> {
    let n = tree.names.len();
    // Skin joints first, then named nodes below them that are not in the skin.
    let mut in_skin = vec![None; n];
    for (slot, &node) in joint_nodes.iter().enumerate() {
        if in_skin[node].is_none() {
            in_skin[node] = Some(slot);
        }
    }
    let mut named: Vec<Named> = joint_nodes
        .iter()
        .enumerate()
        .map(|(slot, &node)| {
            let (side, kind) = parse_name(tree.name(node));
            Named {
                node,
                slot: Some(slot),
                side,
                kind,
            }
        })
        .collect();
    let mut seen = vec![false; n];
    let mut stack: Vec<usize> = joint_nodes.to_vec();
    while let Some(node) = stack.pop() {
        if std::mem::replace(&mut seen[node], true) {
            continue;
        }
        for &c in tree.children.get(node).map_or(&[][..], Vec::as_slice) {
            if !seen[c] {
                stack.push(c);
                if in_skin[c].is_none() && c != mesh_node {
                    let (side, kind) = parse_name(tree.name(c));
                    if kind != Kind::Other {
                        named.push(Named {
                            node: c,
                            slot: None,
                            side,
                            kind,
                        });
                    }
                }
            }
        }
    }

    // Which hand.
    let mut mass = vec![0f64; joint_nodes.len()];
    if let Some(inf) = &raw.influences {
        for &(slot, w) in inf.iter().flatten() {
            if let Some(m) = mass.get_mut(slot as usize) {
                *m += f64::from(w);
            }
        }
    }
    let tally = |s: Side| {
        named
            .iter()
            .filter(|x| x.side == Some(s) && x.kind != Kind::Other)
            .fold((0usize, 0f64), |(c, m), x| {
                (
                    c + 1,
                    m + x.slot.and_then(|k| mass.get(k)).copied().unwrap_or(0.0),
                )
            })
    };
    let (left, right) = (tally(Side::Left), tally(Side::Right));
    let side = match (left.0, right.0) {
        (0, 0) => None,
        (l, r) if l > r => Some(Side::Left),
        (l, r) if r > l => Some(Side::Right),
        _ if left.1 > right.1 => Some(Side::Left),
        _ => Some(Side::Right),
    };
    named.retain(|x| x.kind != Kind::Other && (x.side.is_none() || x.side == side));
    let thumb_has = |seg: Segment| {
        named
            .iter()
            .any(|x| x.kind == Kind::Digit(Digit::Thumb, seg))
    };
    let vrm0_thumb = thumb_has(Segment::Intermediate) && !thumb_has(Segment::Metacarpal);

    // Canonical joint of each named node; the first source of each joint.
    let mut node_joint: Vec<Option<JointId>> = vec![None; n];
    let mut source: [Option<&Named>; JOINT_COUNT] = [None; JOINT_COUNT];
    for x in &named {
        if let Some(j) = joint_of(x.kind, vrm0_thumb) {
            node_joint[x.node] = Some(j);
            if source[j.index()].is_none() {
                source[j.index()] = Some(x);
            }
        }
    }

    // Bind pose.
    let ibms = match skin.inverse_bind_matrices {
        Some(a) => {
            let m = read_mat4s(ctx, a.value(), "inverse bind matrices")?;
            if m.len() < joint_nodes.len() {
                return Err(bad(format!(
                    "the skin has {} joints but only {} inverse bind matrices",
                    joint_nodes.len(),
                    m.len()
                )));
            }
            Some(m)
        }
        None => None,
    };
    let bind = |slot: usize| -> Result<Mat4, HandError> {
        let Some(ibms) = &ibms else {
            return Ok(Mat4::IDENTITY);
        };
        let label = || {
            format!(
                "the inverse bind matrix of joint {slot} {:?}",
                tree.name(joint_nodes[slot])
            )
        };
        let ibm = ibms.get(slot).copied().unwrap_or(Mat4::IDENTITY);
        if !ibm.is_finite() {
            return Err(HandError::NotFinite(format!("{} is not finite", label())));
        }
        let b = ibm.inverse();
        if ibm.determinant() == 0.0 || !b.is_finite() {
            return Err(bad(format!("{} is singular", label())));
        }
        Ok(b)
    };
    let ibm_of = |slot: usize| {
        ibms.as_ref()
            .and_then(|m| m.get(slot))
            .copied()
            .unwrap_or(Mat4::IDENTITY)
    };
    let anchor = source[JointId::Wrist.index()]
        .and_then(|x| x.slot)
        .or_else(|| source.iter().flatten().find_map(|x| x.slot))
        .unwrap_or(0);
    let anchor_node = joint_nodes.get(anchor).copied();
    let (m, from) = match (anchor_node, &ibms) {
        (Some(node), Some(_)) => (tree.global(node) * ibm_of(anchor), node),
        _ => (tree.global(mesh_node), mesh_node),
    };
    if !m.is_finite() || m.determinant() == 0.0 || !m.inverse().is_finite() {
        return Err(HandError::NotAHand(format!(
            "the transform from bind space to world space (at node {from} {:?}) is degenerate (a zero, infinite or NaN scale)",
            tree.name(from)
        )));
    }

    let mut joints = [None; JOINT_COUNT];
    for (j, src) in source.iter().enumerate() {
        let Some(x) = src else { continue };
        let p = match (x.slot, &ibms) {
            (Some(slot), Some(_)) => m.transform_point3(bind(slot)?.w_axis.truncate()),
            (Some(_), None) => tree.global(x.node).w_axis.truncate(),
            (None, _) => {
                let ancestor = tree
                    .ancestry(x.node)
                    .skip(1)
                    .find_map(|a| in_skin[a].map(|s| (a, s)));
                match (ancestor, &ibms) {
                    (Some((a, slot)), Some(_)) => {
                        let rel = tree.global(a).inverse() * tree.global(x.node);
                        m.transform_point3((bind(slot)? * rel).w_axis.truncate())
                    }
                    _ => tree.global(x.node).w_axis.truncate(),
                }
            }
        };
        joints[j] = Some(p);
    }

    // Skin slots to canonical joints: the slot's own joint, else its nearest
    // canonical ancestor, else the wrist.
    let slot_joint = joint_nodes
        .iter()
        .map(|&node| {
            tree.ancestry(node)
                .find_map(|a| node_joint[a])
                .unwrap_or(JointId::Wrist)
        })
        .collect();
    Ok(Rig {
        joints,
        slot_joint,
        bind_to_world: m,
        side,
    })
}

fn canonical_weights(influences: &[Influences], slot_joint: &[JointId]) -> SkinWeights {
    let mut joints = Vec::with_capacity(influences.len());
    let mut weights = Vec::with_capacity(influences.len());
    for inf in influences {
        let mut acc: Vec<(u8, f32)> = Vec::with_capacity(inf.len());
        for &(slot, w) in inf {
            if w <= 0.0 {
                continue;
            }
            let j = slot_joint
                .get(slot as usize)
                .copied()
                .unwrap_or(JointId::Wrist)
                .index() as u8;
            match acc.iter_mut().find(|(k, _)| *k == j) {
                Some((_, total)) => *total += w,
                None => acc.push((j, w)),
            }
        }
        acc.sort_by(|a, b| b.1.total_cmp(&a.1));
        acc.truncate(4);
        let sum: f32 = acc.iter().map(|(_, w)| w).sum();
        let mut js = [0u8; 4];
        let mut ws = [0f32; 4];
        if sum > 0.0 && sum.is_finite() {
            for (k, &(j, w)) in acc.iter().enumerate() {
                js[k] = j;
                ws[k] = w / sum;
            }
        } else {
            ws[0] = 1.0;
        }
        joints.push(js);
        weights.push(ws);
    }
    SkinWeights { joints, weights }
}

// ---------------------------------------------------------------------------
// Synthesis and plausibility
// ---------------------------------------------------------------------------

/// The bones of the canonical skeleton whose two ends are known: per digit,
/// wrist → first joint, then joint to joint.
fn bones(joints: &[Option<Vec3>; JOINT_COUNT]) -> Vec<(JointId, JointId, Vec3, Vec3)> {
    let mut out = Vec::new();
    for d in Digit::ALL {
        let mut prev = JointId::Wrist;
        for &j in d.joints() {
            if let (Some(a), Some(b)) = (joints[prev.index()], joints[j.index()]) {
                out.push((prev, j, a, b));
            }
            prev = j;
        }
    }
    out
}

fn segment_distance_squared(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    (p - (a + ab * t)).length_squared()
}

/// For each vertex, the index in `bones` of the nearest bone and the squared
/// distance to it.
fn nearest_bones(
    positions: &[Vec3],
    bones: &[(JointId, JointId, Vec3, Vec3)],
) -> Vec<(usize, f32)> {
    positions
        .iter()
        .map(|&p| {
            bones.iter().enumerate().fold(
                (usize::MAX, f32::INFINITY),
                |best, (k, &(_, _, a, b))| {
                    let d = segment_distance_squared(p, a, b);
                    if d < best.1 {
                        (k, d)
                    } else {
                        best
                    }
                },
            )
        })
        .collect()
}

fn synthesise_joints(joints: &mut [Option<Vec3>; JOINT_COUNT], positions: &[Vec3]) {
    // Finger CMCs on the wrist → MCP segment.
    for (d, fraction) in Digit::FINGERS.into_iter().zip(CMC_FRACTIONS) {
        let j = d.joints();
        let (Some(&cmc), Some(&mcp)) = (j.first(), j.get(1)) else {
            continue;
        };
        if joints[cmc.index()].is_none() {
            if let (Some(w), Some(m)) = (joints[JointId::Wrist.index()], joints[mcp.index()]) {
                joints[cmc.index()] = Some(w.lerp(m, fraction));
            }
        }
    }
    // Tips: extend the last bone, first provisionally by its predecessor's
    // length, then to the mesh.
    let mut pending = Vec::new();
    for d in Digit::ALL {
        let j = d.joints();
        let k = j.len();
        let (Some(&tip), Some(&last), Some(&before)) = (j.get(k - 1), j.get(k - 2), j.get(k - 3))
        else {
            continue;
        };
        if joints[tip.index()].is_some() {
            continue;
        }
        let (Some(a), Some(b)) = (joints[before.index()], joints[last.index()]) else {
            continue;
        };
        let length = a.distance(b);
        let Some(dir) = (b - a).try_normalize() else {
            continue;
        };
        joints[tip.index()] = Some(b + dir * length);
        pending.push((tip, last, b, dir, length));
    }
    if pending.is_empty() {
        return;
    }
    let bone_list = bones(joints);
    let nearest = nearest_bones(positions, &bone_list);
    for (tip, last, base, dir, length) in pending {
        let Some(bone) = bone_list
            .iter()
            .position(|&(a, b, _, _)| a == last && b == tip)
        else {
            continue;
        };
        let mut samples: Vec<(f32, f32)> = positions
            .iter()
            .zip(&nearest)
            .filter(|(_, &(k, _))| k == bone)
            .filter_map(|(&p, _)| {
                let v = p - base;
                let t = v.dot(dir);
                (t > 0.0).then(|| (t, (v - dir * t).length()))
            })
            .collect();
        let mut extent = TIP_FALLBACK_FRACTION * length;
        if samples.len() >= 3 {
            let mut radii: Vec<f32> = samples.iter().map(|&(_, r)| r).collect();
            radii.sort_by(f32::total_cmp);
            let radius = radii[radii.len() / 2];
            samples.retain(|&(_, r)| r <= 1.5 * radius);
            let farthest = samples.iter().map(|&(t, _)| t).fold(0.0f32, f32::max);
            let e = farthest - TIP_RADIUS_FRACTION * radius;
            if e.is_finite() && e > 0.25 * length && e < 2.0 * length {
                extent = e;
            }
        }
        joints[tip.index()] = Some(base + dir * extent);
    }
}

fn hand_length(joints: &[Vec3; JOINT_COUNT]) -> f32 {
    joints[JointId::Wrist.index()].distance(joints[JointId::MiddleTip.index()])
}

fn digit_label(d: Digit) -> &'static str {
    [
        "thumb",
        "index finger",
        "middle finger",
        "ring finger",
        "little finger",
    ][d.index()]
}

fn check_hand(joints: &[Vec3; JOINT_COUNT], positions: &[Vec3]) -> Result<(), HandError> {
    let length = hand_length(joints);
    if !(0.03..=1.0).contains(&length) {
        return Err(HandError::NotAHand(format!(
            "the skeleton measures {length:.4} m from the wrist to the middle fingertip; a hand measures about 0.12–0.30 m"
        )));
    }
    for d in Digit::ALL {
        let mut prev = JointId::Wrist;
        let mut prev_dir: Option<Vec3> = None;
        for &j in d.joints() {
            let (a, b) = (joints[prev.index()], joints[j.index()]);
            let bone = a.distance(b);
            if bone < 0.01 * length {
                return Err(HandError::NotAHand(format!(
                    "the bone {} → {} is degenerate ({bone:.5} m long)",
                    prev.webxr_name(),
                    j.webxr_name()
                )));
            }
            // A bind pose may be curled (a fist), but no joint of a hand
            // turns its chain back on itself.
            let dir = (b - a) / bone;
            if let Some(p) = prev_dir {
                let turn = p.angle_between(dir).to_degrees();
                if turn > 150.0 {
                    return Err(HandError::NotAHand(format!(
                        "the {} joints fold back on themselves: at {} the chain turns {turn:.0}° (a finger joint bends at most about 120°)",
                        digit_label(d),
                        prev.webxr_name()
                    )));
                }
            }
            prev_dir = Some(dir);
            prev = j;
        }
    }
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let diagonal = lo.distance(hi);
    let ratio = diagonal / length;
    if !(0.5..=4.0).contains(&ratio) {
        let size = if ratio < 0.5 { "smaller" } else { "larger" };
        return Err(HandError::NotAHand(format!(
            "the mesh (bounding box diagonal {diagonal:.4} m) is much {size} than the skeleton ({length:.4} m from wrist to middle fingertip)"
        )));
    }
    let all: [Option<Vec3>; JOINT_COUNT] = joints.map(Some);
    let bone_list = bones(&all);
    let nearest = nearest_bones(positions, &bone_list);
    let near = (0.15 * length).powi(2);
    for d in Digit::ALL {
        // The digit's phalanges (the thumb's metacarpal too: it is not in the palm).
        let first = if d == Digit::Thumb { 1 } else { 2 };
        let own = &d.joints()[first..];
        let count = nearest
            .iter()
            .filter(|&&(k, dist)| {
                dist <= near
                    && bone_list
                        .get(k)
                        .is_some_and(|&(_, b, _, _)| own.contains(&b))
            })
            .count();
        let fraction = count as f32 / positions.len().max(1) as f32;
        if fraction < MIN_DIGIT_VERTEX_FRACTION {
            return Err(HandError::NotAHand(format!(
                "only {count} of {} vertices ({:.1}%) lie along the {} bones; a hand mesh has at least {:.0}% on each digit",
                positions.len(),
                fraction * 100.0,
                digit_label(d),
                MIN_DIGIT_VERTEX_FRACTION * 100.0
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(name: &str) -> (Option<Side>, Option<JointId>) {
        let (side, kind) = parse_name(name);
        (side, joint_of(kind, false))
    }

    #[test]
    fn names_of_the_common_conventions() {
        use JointId::*;
        let cases: &[(&str, Option<Side>, Option<JointId>)] = &[
            ("wrist", None, Some(Wrist)),
            ("thumb-metacarpal", None, Some(ThumbCmc)),
            ("thumb-phalanx-proximal", None, Some(ThumbMcp)),
            ("index-finger-phalanx-intermediate", None, Some(IndexPip)),
            ("pinky-finger-tip", None, Some(LittleTip)),
            ("palm", None, None),
            ("XR_HAND_JOINT_WRIST_EXT", None, Some(Wrist)),
            ("XR_HAND_JOINT_PALM_EXT", None, None),
            ("XR_HAND_JOINT_LITTLE_DISTAL_EXT", None, Some(LittleDip)),
            ("index_proximal", None, Some(IndexMcp)),
            ("mixamorig:RightHand", Some(Side::Right), Some(Wrist)),
            (
                "mixamorig1:LeftHandThumb1",
                Some(Side::Left),
                Some(ThumbCmc),
            ),
            (
                "mixamorig_RightHandIndex1",
                Some(Side::Right),
                Some(IndexMcp),
            ),
            ("RightHandPinky4", Some(Side::Right), Some(LittleTip)),
            ("mixamorig:RightHandIndex4_End", Some(Side::Right), None),
            ("mixamorig:RightForeArm", Some(Side::Right), None),
            ("mixamorig:Hips", None, None),
            ("RightThumbMetacarpal", Some(Side::Right), Some(ThumbCmc)),
            ("leftMiddleIntermediate", Some(Side::Left), Some(MiddlePip)),
            ("RightLittleDistal", Some(Side::Right), Some(LittleDip)),
            ("J_Bip_R_Index1", Some(Side::Right), Some(IndexMcp)),
            ("J_Bip_L_Hand", Some(Side::Left), Some(Wrist)),
            ("hand_r", Some(Side::Right), Some(Wrist)),
            ("Hand.L", Some(Side::Left), Some(Wrist)),
            ("index_01_l", Some(Side::Left), Some(IndexMcp)),
            ("thumb_01_l", Some(Side::Left), Some(ThumbCmc)),
            ("DEF-f_ring.02.R", Some(Side::Right), Some(RingPip)),
            ("hand_ik.R", Some(Side::Right), None),
            ("RHand", Some(Side::Right), Some(Wrist)),
        ];
        for &(name, side, joint) in cases {
            assert_eq!(
                kind(name),
                (side, joint),
                "{name}: words {:?}",
                name_words(name)
            );
        }
        let (_, k) = parse_name("RightThumbProximal");
        assert_eq!(joint_of(k, true), Some(JointId::ThumbCmc));
        assert_eq!(joint_of(k, false), Some(JointId::ThumbMcp));
    }

    #[test]
    fn interleaved_normalised_and_sparse_accessors() {
        // Three vertices interleaved as [f32; 3] position + [u16; 2] normalised
        // UV (stride 16); then a sparse index (u8) and value (vec3) for an
        // accessor that replaces vertex 1; then an i8 normalised scalar.
        let mut bin = Vec::new();
        for v in 0..3u16 {
            for c in 0..3 {
                bin.extend((f32::from(v) + 0.25 * c as f32).to_le_bytes());
            }
            bin.extend((v * 32767).to_le_bytes());
            bin.extend(65535u16.to_le_bytes());
        }
        bin.extend([1u8, 0, 0, 0]);
        for c in [9.0f32, 8.0, 7.0] {
            bin.extend(c.to_le_bytes());
        }
        bin.extend([0x80u8, 0x7f, 0, 0]);
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{}}}],
            "bufferViews":[{{"buffer":0,"byteLength":48,"byteStride":16}},
              {{"buffer":0,"byteOffset":48,"byteLength":1}},
              {{"buffer":0,"byteOffset":52,"byteLength":12}},
              {{"buffer":0,"byteOffset":64,"byteLength":2}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}},
              {{"bufferView":0,"byteOffset":12,"componentType":5123,"normalized":true,"count":3,"type":"VEC2"}},
              {{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","sparse":{{"count":1,
                "indices":{{"bufferView":1,"componentType":5121}},"values":{{"bufferView":2}}}}}},
              {{"bufferView":3,"componentType":5120,"normalized":true,"count":2,"type":"SCALAR"}},
              {{"componentType":5126,"count":2,"type":"VEC3","sparse":{{"count":1,
                "indices":{{"bufferView":1,"componentType":5121}},"values":{{"bufferView":2}}}}}}]}}"#,
            bin.len()
        );
        let root = parse_json(json.as_bytes()).unwrap();
        let ctx = Ctx {
            root: &root,
            buffers: vec![Ok(Cow::Owned(bin))],
        };
        let p = read_vec3s(&ctx, 0, "p").unwrap();
        assert_eq!(
            p,
            vec![
                Vec3::new(0.0, 0.25, 0.5),
                Vec3::new(1.0, 1.25, 1.5),
                Vec3::new(2.0, 2.25, 2.5)
            ]
        );
        let uv = read_vec2s(&ctx, 1, "uv").unwrap();
        assert!(
            (uv[1] - Vec2::new(0.5, 1.0)).length() < 1e-4
                && (uv[2] - Vec2::ONE).length() < 1e-4
                && uv[0] == Vec2::Y,
            "{uv:?}"
        );
        let s = read_vec3s(&ctx, 2, "sparse").unwrap();
        assert_eq!(s[1], Vec3::new(9.0, 8.0, 7.0));
        assert_eq!(s[2], p[2]);
        let n = read_accessor(&ctx, 3, "i8").unwrap();
        assert_eq!((n.get(0, 0), n.get(1, 0)), (-1.0, 1.0));
        let z = read_vec3s(&ctx, 4, "zeros").unwrap();
        assert_eq!(z, vec![Vec3::ZERO, Vec3::new(9.0, 8.0, 7.0)]);
        assert!(read_vec2s(&ctx, 0, "p")
            .unwrap_err()
            .to_string()
            .contains("is VEC3, expected VEC2"));
        assert!(read_accessor(&ctx, 5, "x")
            .unwrap_err()
            .to_string()
            .contains("accessor 5 does not exist"));
    }

    #[test]
    fn base64_data_uris() {
        assert_eq!(
            decode_data_uri("data:application/octet-stream;base64,AAEC/w==").unwrap(),
            vec![0, 1, 2, 255]
        );
        assert_eq!(
            decode_data_uri("data:application/gltf-buffer;base64,aGFuZA").unwrap(),
            b"hand".to_vec()
        );
        assert!(decode_data_uri("data:text/plain,hello").is_none());
        assert!(decode_data_uri("data:;base64,a*b").is_none());
    }

    #[test]
    fn container_errors() {
        let msg = |b: &[u8]| {
            split_glb(b)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(msg(b"").contains("empty"));
        assert!(msg(b"glT").contains("truncated"));
        assert!(msg(b"{\"asset\":1}").contains("text .gltf"));
        let mut h = b"glTF".to_vec();
        h.extend(2u32.to_le_bytes());
        h.extend(8u32.to_le_bytes());
        assert!(msg(&h).contains("too short"), "{}", msg(&h));
        h[4] = 1;
        assert!(msg(&h).contains("version 1"));
    }
}

//! Writing the posed hand as a glTF 2.0 binary (`.glb`).
//!
//! The mesh carries positions, normals, triangle indices, its material
//! ([`Hand::material`]: the loaded file's factors, or the built-in skin)
//! and, when the input had them, its texture coordinates. Skinned, it also carries the 25-joint
//! skeleton (WebXR joint names, rooted at the wrist), posed as the hand is,
//! with that pose as the bind pose, and four joint weights a vertex derived
//! from the sweep binding (the LBS/DQS baselines' weights,
//! [`crate::hand::baseline::skinning::derived_weights`]: each sweep weight goes to the bone
//! its `t` falls on, blended smoothly across joints, the four largest kept
//! and normalised). Blender or three.js can then keep posing it with linear
//! blend skinning.

use glam::{Mat4, Vec3};

use crate::geom::Frame;
use crate::hand::facade::Hand;
use crate::hand::model::skeleton::{Digit, JointId, BONE_START, JOINT_COUNT};

/// A little-endian byte buffer of bufferViews, each 4-byte aligned.
struct Bin {
    data: Vec<u8>,
    views: Vec<(usize, usize, Option<u32>)>,
}

impl Bin {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while self.data.len() % 4 != 0 {
            self.data.push(0);
        }
        self.views.push((self.data.len(), bytes.len(), target));
        self.data.extend_from_slice(bytes);
        self.views.len() - 1
    }
}

fn f32_bytes(v: impl IntoIterator<Item = f32>) -> Vec<u8> {
    v.into_iter().flat_map(f32::to_le_bytes).collect()
}

fn num(x: f32) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "0".into()
    }
}

/// The world frame of each joint in the current pose: the wrist takes the
/// hand's frame, every other joint the frame of the bone that starts at it
/// (a tip, that of the bone that ends at it).
fn joint_frames(hand: &Hand) -> [Frame; JOINT_COUNT] {
    let rig = hand.rig();
    let frames = hand.bone_frames();
    let p = hand.joint_positions();
    let at = |j: JointId| Vec3::from_slice(&p[3 * j.index()..3 * j.index() + 3]);
    let mut out = [Frame::IDENTITY; JOINT_COUNT];
    out[JointId::Wrist.index()] = Frame::new(rig.hand.rotation, at(JointId::Wrist));
    for d in Digit::ALL {
        let js = d.joints();
        let b0 = BONE_START[d.index()];
        for (k, &j) in js.iter().enumerate() {
            let bone = b0 + k.min(js.len() - 2);
            out[j.index()] = Frame::new(frames[bone].rotation, at(j));
        }
    }
    out
}

fn parent(j: JointId) -> Option<JointId> {
    if j == JointId::Wrist {
        return None;
    }
    for d in Digit::ALL {
        let js = d.joints();
        if let Some(k) = js.iter().position(|&x| x == j) {
            return Some(if k == 0 { JointId::Wrist } else { js[k - 1] });
        }
    }
    None
}

/// Four joints and weights a vertex (see the module docs), flat.
fn skin_weights(hand: &Hand) -> (Vec<u8>, Vec<f32>) {
    let w = crate::hand::baseline::skinning::derived_weights(
        hand.bindings(),
        hand.sweeps(),
        hand.vertex_count(),
    );
    (
        w.joints.iter().flatten().copied().collect(),
        w.weights.iter().flatten().copied().collect(),
    )
}

/// The posed hand as a `.glb`; `skinned` adds the skeleton and weights.
#[must_use]
pub fn export_glb(hand: &Hand, skinned: bool) -> Vec<u8> {
    let n = hand.vertex_count();
    let mut bin = Bin {
        data: Vec::new(),
        views: Vec::new(),
    };
    let mut accessors: Vec<String> = Vec::new();
    let pos = hand.deformed();
    let (lo, hi) = pos.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let v = bin.view(
        &f32_bytes(pos.iter().flat_map(|p| p.to_array())),
        Some(34962),
    );
    accessors.push(format!(
        r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC3","min":[{},{},{}],"max":[{},{},{}]}}"#,
        num(lo.x), num(lo.y), num(lo.z), num(hi.x), num(hi.y), num(hi.z)
    ));
    let v = bin.view(&f32_bytes(hand.normals().iter().copied()), Some(34962));
    accessors.push(format!(
        r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC3"}}"#
    ));
    let mut attributes = vec![r#""POSITION":0"#.to_string(), r#""NORMAL":1"#.to_string()];
    if let Some(uvs) = &hand.rest_mesh().uvs {
        let v = bin.view(&f32_bytes(uvs.iter().flat_map(|p| [p.x, p.y])), Some(34962));
        attributes.push(format!(r#""TEXCOORD_0":{}"#, accessors.len()));
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC2"}}"#
        ));
    }
    let idx = hand.indices();
    let v = bin.view(
        &idx.iter()
            .flat_map(|i| i.to_le_bytes())
            .collect::<Vec<u8>>(),
        Some(34963),
    );
    let indices = accessors.len();
    accessors.push(format!(
        r#"{{"bufferView":{v},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
        idx.len()
    ));
    let mut nodes = Vec::new();
    let mut extra = String::new();
    if skinned {
        let (joints, weights) = skin_weights(hand);
        let v = bin.view(&joints, Some(34962));
        attributes.push(format!(r#""JOINTS_0":{}"#, accessors.len()));
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5121,"count":{n},"type":"VEC4"}}"#
        ));
        let v = bin.view(&f32_bytes(weights), Some(34962));
        attributes.push(format!(r#""WEIGHTS_0":{}"#, accessors.len()));
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5126,"count":{n},"type":"VEC4"}}"#
        ));
        let world = joint_frames(hand);
        let ibm: Vec<f32> = world
            .iter()
            .flat_map(|f| {
                // The inverse of a rigid frame, built as one (rotation⁻¹ and
                // −rotation⁻¹·origin), so its last row is exactly 0 0 0 1 as
                // glTF requires, whatever the float arithmetic (a general
                // 4 × 4 inverse in SIMD gives 0.99999988).
                let inv = f.rotation.inverse();
                Mat4::from_rotation_translation(inv, -(inv * f.origin)).to_cols_array()
            })
            .collect();
        let v = bin.view(&f32_bytes(ibm), None);
        let ibm_acc = accessors.len();
        accessors.push(format!(
            r#"{{"bufferView":{v},"componentType":5126,"count":{JOINT_COUNT},"type":"MAT4"}}"#
        ));
        // Node 0 is the mesh; joints are nodes 1 + JointId::index().
        for j in JointId::ALL {
            let local = match parent(j) {
                Some(p) => world[p.index()].inverse().mul(&world[j.index()]),
                None => world[j.index()],
            };
            let children: Vec<String> = JointId::ALL
                .iter()
                .filter(|&&c| parent(c) == Some(j))
                .map(|c| (1 + c.index()).to_string())
                .collect();
            let q = local.rotation.normalize();
            let t = local.origin;
            let kids = if children.is_empty() {
                String::new()
            } else {
                format!(r#","children":[{}]"#, children.join(","))
            };
            nodes.push(format!(
                r#"{{"name":"{}","translation":[{},{},{}],"rotation":[{},{},{},{}]{kids}}}"#,
                j.webxr_name(),
                num(t.x),
                num(t.y),
                num(t.z),
                num(q.x),
                num(q.y),
                num(q.z),
                num(q.w)
            ));
        }
        let joint_list: Vec<String> = (1..=JOINT_COUNT).map(|k| k.to_string()).collect();
        extra = format!(
            r#","skins":[{{"name":"hand","inverseBindMatrices":{ibm_acc},"skeleton":{},"joints":[{}]}}]"#,
            1 + JointId::Wrist.index(),
            joint_list.join(",")
        );
    }
    let mesh_node = if skinned {
        r#"{"name":"hand","mesh":0,"skin":0}"#.to_string()
    } else {
        r#"{"name":"hand","mesh":0}"#.to_string()
    };
    let mut all_nodes = vec![mesh_node];
    all_nodes.extend(nodes);
    let roots = if skinned {
        format!("0,{}", 1 + JointId::Wrist.index())
    } else {
        "0".into()
    };
    while bin.data.len() % 4 != 0 {
        bin.data.push(0);
    }
    let views: Vec<String> = bin
        .views
        .iter()
        .map(|&(offset, length, target)| match target {
            Some(t) => format!(
                r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{length},"target":{t}}}"#
            ),
            None => format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{length}}}"#),
        })
        .collect();
    let m = hand.material();
    let [r, g, b, a] = m.base_color.map(num);
    let material = format!(
        r#"{{"name":{},"pbrMetallicRoughness":{{"baseColorFactor":[{r},{g},{b},{a}],"metallicFactor":{},"roughnessFactor":{}}}{}}}"#,
        gltf::json::serialize::to_string(&m.name).unwrap_or_else(|_| "\"skin\"".into()),
        num(m.metallic),
        num(m.roughness),
        if m.double_sided {
            r#","doubleSided":true"#
        } else {
            ""
        }
    );
    let json = format!(
        r#"{{"asset":{{"version":"2.0","generator":"sweephand {}"}},"scene":0,"scenes":[{{"nodes":[{roots}]}}],"nodes":[{}],"materials":[{material}],"meshes":[{{"name":"hand","primitives":[{{"attributes":{{{}}},"indices":{indices},"material":0,"mode":4}}]}}],"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{}}}]{extra}}}"#,
        env!("CARGO_PKG_VERSION"),
        all_nodes.join(","),
        attributes.join(","),
        accessors.join(","),
        views.join(","),
        bin.data.len()
    );
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.data.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.data.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin.data);
    out
}

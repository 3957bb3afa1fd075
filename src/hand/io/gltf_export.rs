//! Writing the posed hand as a glTF 2.0 binary (`.glb`).
//!
//! The mesh carries positions, normals, triangle indices, its material
//! ([`Hand::material`]: the loaded file's factors, or the built-in skin)
//! and, when the input had them, its texture coordinates. Skinned, it also
//! carries the 25-joint skeleton (WebXR joint names, rooted at the wrist),
//! posed as the hand is, with that pose as the bind pose, and four joint
//! weights a vertex derived from the sweep binding (the LBS/DQS baselines'
//! weights, [`crate::hand::baseline::skinning::derived_weights`]: each sweep
//! weight goes to the bone its `t` falls on, blended smoothly across joints,
//! the four largest kept and normalised). Blender or three.js can then keep
//! posing it with linear blend skinning.
//!
//! The document is a `gltf-json` [`json::Root`], serialised by the crate;
//! [`gltf::Glb`] writes the container (chunk headers and padding).

use std::borrow::Cow;
use std::collections::BTreeMap;

use glam::{Mat4, Vec3};
use gltf::json;
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::buffer::Target;
use json::mesh::{Mode, Semantic};
use json::validation::{Checked::Valid, USize64};
use json::Index;

use crate::geom::Frame;
use crate::hand::facade::Hand;
use crate::hand::model::skeleton::{Digit, JointId, BONE_START, JOINT_COUNT};

/// The document being written and its one binary buffer, whose views each
/// start on a 4-byte boundary.
struct Document {
    root: json::Root,
    bin: Vec<u8>,
}

impl Document {
    /// Adds `bytes` to the buffer as a view, and an accessor of `count`
    /// elements of `ty` over it.
    fn accessor(
        &mut self,
        bytes: &[u8],
        target: Option<Target>,
        component: ComponentType,
        count: usize,
        ty: Type,
    ) -> Index<json::Accessor> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let view = self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(self.bin.len())),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: Default::default(),
        });
        self.bin.extend_from_slice(bytes);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(ty),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// Float vertex attributes: `N` floats each.
    fn floats<const N: usize>(&mut self, values: &[[f32; N]], ty: Type) -> Index<json::Accessor> {
        let bytes: Vec<u8> = values
            .iter()
            .flatten()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        self.accessor(
            &bytes,
            Some(Target::ArrayBuffer),
            ComponentType::F32,
            values.len(),
            ty,
        )
    }
}

/// `x`, or 0 where it is not finite (JSON has no NaN or infinity).
fn finite(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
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

/// The node of joint `j`: node 0 is the mesh, joints follow in
/// [`JointId::index`] order.
fn joint_node(j: JointId) -> Index<json::Node> {
    Index::new(1 + j.index() as u32)
}

/// Adds the skeleton, posed as the hand is, and its skin; returns the skin.
fn add_skin(doc: &mut Document, hand: &Hand) -> Index<json::Skin> {
    let world = joint_frames(hand);
    let ibm: Vec<[f32; 16]> = world
        .iter()
        .map(|f| {
            // The inverse of a rigid frame, built as one (rotation⁻¹ and
            // −rotation⁻¹·origin), so its last row is exactly 0 0 0 1 as
            // glTF requires, whatever the float arithmetic (a general
            // 4 × 4 inverse in SIMD gives 0.99999988).
            let inv = f.rotation.inverse();
            Mat4::from_rotation_translation(inv, -(inv * f.origin)).to_cols_array()
        })
        .collect();
    let bytes: Vec<u8> = ibm.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
    let ibm = doc.accessor(&bytes, None, ComponentType::F32, JOINT_COUNT, Type::Mat4);
    for j in JointId::ALL {
        let local = match parent(j) {
            Some(p) => world[p.index()].inverse().mul(&world[j.index()]),
            None => world[j.index()],
        };
        let children: Vec<Index<json::Node>> = JointId::ALL
            .into_iter()
            .filter(|&c| parent(c) == Some(j))
            .map(joint_node)
            .collect();
        let q = local.rotation.normalize();
        doc.root.push(json::Node {
            name: Some(j.webxr_name().to_string()),
            translation: Some(local.origin.to_array().map(finite)),
            rotation: Some(json::scene::UnitQuaternion(q.to_array().map(finite))),
            children: (!children.is_empty()).then_some(children),
            ..Default::default()
        });
    }
    doc.root.push(json::Skin {
        extensions: None,
        extras: Default::default(),
        inverse_bind_matrices: Some(ibm),
        joints: JointId::ALL.into_iter().map(joint_node).collect(),
        name: Some("hand".into()),
        skeleton: Some(joint_node(JointId::Wrist)),
    })
}

/// The material's factors as glTF writes them.
fn material(hand: &Hand) -> json::Material {
    let m = hand.material();
    json::Material {
        name: Some(m.name.clone()),
        double_sided: m.double_sided,
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor(m.base_color.map(finite)),
            metallic_factor: json::material::StrengthFactor(finite(m.metallic)),
            roughness_factor: json::material::StrengthFactor(finite(m.roughness)),
            ..Default::default()
        },
        ..Default::default()
    }
}

/// The posed hand as a `.glb`; `skinned` adds the skeleton and weights.
#[must_use]
pub fn export_glb(hand: &Hand, skinned: bool) -> Vec<u8> {
    let mut doc = Document {
        root: json::Root::default(),
        bin: Vec::new(),
    };
    doc.root.asset.generator = Some(format!("sweephand {}", env!("CARGO_PKG_VERSION")));

    let pos: Vec<[f32; 3]> = hand.deformed().iter().map(|p| p.to_array()).collect();
    let (lo, hi) = hand.deformed().iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let position = doc.floats(&pos, Type::Vec3);
    let bound = |v: Vec3| Some(json::Value::from(v.to_array().map(finite).to_vec()));
    let accessor = &mut doc.root.accessors[position.value()];
    accessor.min = bound(lo);
    accessor.max = bound(hi);
    let normals: Vec<[f32; 3]> = hand
        .normals()
        .chunks_exact(3)
        .map(|n| [n[0], n[1], n[2]])
        .collect();
    let mut attributes = BTreeMap::new();
    attributes.insert(Valid(Semantic::Positions), position);
    attributes.insert(Valid(Semantic::Normals), doc.floats(&normals, Type::Vec3));
    if let Some(uvs) = &hand.rest_mesh().uvs {
        let uvs: Vec<[f32; 2]> = uvs.iter().map(|t| t.to_array()).collect();
        attributes.insert(Valid(Semantic::TexCoords(0)), doc.floats(&uvs, Type::Vec2));
    }
    let idx = hand.indices();
    let bytes: Vec<u8> = idx.iter().flat_map(|i| i.to_le_bytes()).collect();
    let indices = doc.accessor(
        &bytes,
        Some(Target::ElementArrayBuffer),
        ComponentType::U32,
        idx.len(),
        Type::Scalar,
    );

    if skinned {
        let w = crate::hand::baseline::skinning::derived_weights(
            hand.bindings(),
            hand.sweeps(),
            hand.vertex_count(),
        );
        let joints: Vec<u8> = w.joints.iter().flatten().copied().collect();
        let joints = doc.accessor(
            &joints,
            Some(Target::ArrayBuffer),
            ComponentType::U8,
            w.joints.len(),
            Type::Vec4,
        );
        attributes.insert(Valid(Semantic::Joints(0)), joints);
        attributes.insert(
            Valid(Semantic::Weights(0)),
            doc.floats(&w.weights, Type::Vec4),
        );
    }
    let material = doc.root.push(material(hand));
    let mesh = doc.root.push(json::Mesh {
        extensions: None,
        extras: Default::default(),
        name: Some("hand".into()),
        primitives: vec![json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material: Some(material),
            mode: Valid(Mode::Triangles),
            targets: None,
        }],
        weights: None,
    });
    // Node 0 is the mesh; the skin's joints follow it (see `joint_node`).
    let mesh_node = doc.root.push(json::Node {
        name: Some("hand".into()),
        mesh: Some(mesh),
        ..Default::default()
    });
    let mut scene_nodes = vec![mesh_node];
    if skinned {
        let skin = add_skin(&mut doc, hand);
        doc.root.nodes[mesh_node.value()].skin = Some(skin);
        scene_nodes.push(joint_node(JointId::Wrist));
    }
    let scene = doc.root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: None,
        nodes: scene_nodes,
    });
    doc.root.scene = Some(scene);
    while doc.bin.len() % 4 != 0 {
        doc.bin.push(0);
    }
    doc.root.push(json::Buffer {
        byte_length: USize64::from(doc.bin.len()),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });

    let json = json::serialize::to_vec(&doc.root).expect("a glTF document serialises to JSON");
    gltf::Glb {
        // `to_vec` writes the header from the chunks' lengths.
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: Cow::Owned(json),
        bin: Some(Cow::Owned(doc.bin)),
    }
    .to_vec()
    .expect("writing to a Vec cannot fail")
}

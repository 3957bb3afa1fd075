//! A small glTF 2.0 binary (`.glb`) writer for tests: one skinned mesh (one
//! or more primitives), a node list with local TRS or matrices, a skin with
//! inverse bind matrices. The JSON is written by hand so that tests can edit
//! it (see [`Builder::to_parts`]) to make broken files.

#![allow(dead_code)]

use glam::{Mat4, Quat, Vec2, Vec3};

/// A node of the file (a joint, an armature root, ...).
#[derive(Debug, Clone)]
pub struct Node {
    /// The node's name.
    pub name: String,
    /// Index of the parent node in [`Builder::nodes`].
    pub parent: Option<usize>,
    /// Local translation.
    pub translation: Vec3,
    /// Local rotation.
    pub rotation: Quat,
    /// Local scale.
    pub scale: Vec3,
    /// Written as `matrix` instead of TRS when set.
    pub matrix: Option<Mat4>,
}

impl Node {
    /// A node with an identity transform.
    pub fn new(name: &str, parent: Option<usize>) -> Self {
        Self {
            name: name.to_string(),
            parent,
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
            matrix: None,
        }
    }

    /// A node whose local transform is `local` (decomposed into TRS).
    pub fn with_local(name: &str, parent: Option<usize>, local: Mat4) -> Self {
        let (scale, rotation, translation) = local.to_scale_rotation_translation();
        Self {
            name: name.to_string(),
            parent,
            translation,
            rotation,
            scale,
            matrix: None,
        }
    }
}

/// One triangle primitive.
#[derive(Debug, Clone, Default)]
pub struct Primitive {
    /// POSITION.
    pub positions: Vec<Vec3>,
    /// Triangle indices; `None` writes a non-indexed primitive.
    pub indices: Option<Vec<u32>>,
    /// TEXCOORD_0.
    pub uvs: Option<Vec<Vec2>>,
    /// JOINTS_0 (skin joint slots), written as u8 when all fit, else u16.
    pub joints: Option<Vec<[u16; 4]>>,
    /// WEIGHTS_0.
    pub weights: Option<Vec<[f32; 4]>>,
    /// glTF primitive mode (4 = triangles).
    pub mode: u32,
}

/// A whole file.
#[derive(Debug, Clone, Default)]
pub struct Builder {
    /// The mesh's primitives.
    pub primitives: Vec<Primitive>,
    /// All nodes but the mesh node, in file order.
    pub nodes: Vec<Node>,
    /// Skin joints (indices into `nodes`); `None` writes no skin.
    pub skin_joints: Option<Vec<usize>>,
    /// One inverse bind matrix per skin joint; `None` leaves them out.
    pub ibms: Option<Vec<Mat4>>,
    /// Parent of the mesh node (which is written after `nodes`).
    pub mesh_parent: Option<usize>,
    /// Leave the mesh out entirely.
    pub no_mesh: bool,
}

#[derive(Default)]
struct Writer {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Writer {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        let target = target.map_or(String::new(), |t| format!(",\"target\":{t}"));
        self.views.push(format!(
            "{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{}{target}}}",
            bytes.len()
        ));
        self.views.len() - 1
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        component: u32,
        count: usize,
        ty: &str,
        extra: &str,
        target: Option<u32>,
    ) -> usize {
        let view = self.view(bytes, target);
        self.accessors.push(format!(
            "{{\"bufferView\":{view},\"componentType\":{component},\"count\":{count},\"type\":\"{ty}\"{extra}}}"
        ));
        self.accessors.len() - 1
    }

    fn floats(
        &mut self,
        values: impl IntoIterator<Item = f32>,
        count: usize,
        ty: &str,
        extra: &str,
    ) -> usize {
        let bytes: Vec<u8> = values.into_iter().flat_map(f32::to_le_bytes).collect();
        self.accessor(&bytes, 5126, count, ty, extra, Some(34962))
    }
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn json_floats(v: &[f32]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("[{}]", items.join(","))
}

impl Builder {
    /// A builder for one triangle primitive.
    pub fn new(positions: Vec<Vec3>, indices: Option<Vec<u32>>) -> Self {
        Self {
            primitives: vec![Primitive {
                positions,
                indices,
                mode: 4,
                ..Default::default()
            }],
            ..Default::default()
        }
    }

    /// The JSON chunk's text and the BIN chunk's bytes. Accessor 0 is the
    /// first primitive's POSITION; the buffer is buffer 0 with no uri.
    pub fn to_parts(&self) -> (String, Vec<u8>) {
        let mut w = Writer::default();
        let mut prims = Vec::new();
        for p in &self.primitives {
            let finite: Vec<Vec3> = p
                .positions
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            let lo = finite.iter().fold(Vec3::splat(f32::MAX), |a, &b| a.min(b));
            let hi = finite.iter().fold(Vec3::splat(f32::MIN), |a, &b| a.max(b));
            let (lo, hi) = if finite.is_empty() {
                (Vec3::ZERO, Vec3::ZERO)
            } else {
                (lo, hi)
            };
            let minmax = format!(
                ",\"min\":{},\"max\":{}",
                json_floats(&lo.to_array()),
                json_floats(&hi.to_array())
            );
            let pos = w.floats(
                p.positions.iter().flat_map(|v| v.to_array()),
                p.positions.len(),
                "VEC3",
                &minmax,
            );
            let mut attrs = vec![format!("\"POSITION\":{pos}")];
            let mut indices = String::new();
            if let Some(ix) = &p.indices {
                let max = ix.iter().copied().max().unwrap_or(0);
                let (bytes, component): (Vec<u8>, u32) = if max < 65536 {
                    (
                        ix.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(),
                        5123,
                    )
                } else {
                    (ix.iter().flat_map(|&i| i.to_le_bytes()).collect(), 5125)
                };
                let a = w.accessor(&bytes, component, ix.len(), "SCALAR", "", Some(34963));
                indices = format!(",\"indices\":{a}");
            }
            if let Some(uv) = &p.uvs {
                let a = w.floats(uv.iter().flat_map(|v| v.to_array()), uv.len(), "VEC2", "");
                attrs.push(format!("\"TEXCOORD_0\":{a}"));
            }
            if let Some(j) = &p.joints {
                let small = j.iter().flatten().all(|&x| x < 256);
                let (bytes, component): (Vec<u8>, u32) = if small {
                    (j.iter().flatten().map(|&x| x as u8).collect(), 5121)
                } else {
                    (
                        j.iter().flatten().flat_map(|&x| x.to_le_bytes()).collect(),
                        5123,
                    )
                };
                let a = w.accessor(&bytes, component, j.len(), "VEC4", "", Some(34962));
                attrs.push(format!("\"JOINTS_0\":{a}"));
            }
            if let Some(wt) = &p.weights {
                let a = w.floats(wt.iter().flatten().copied(), wt.len(), "VEC4", "");
                attrs.push(format!("\"WEIGHTS_0\":{a}"));
            }
            let mode = if p.mode == 4 {
                String::new()
            } else {
                format!(",\"mode\":{}", p.mode)
            };
            prims.push(format!(
                "{{\"attributes\":{{{}}}{indices}{mode}}}",
                attrs.join(",")
            ));
        }

        let mut children: Vec<Vec<usize>> = vec![Vec::new(); self.nodes.len()];
        let mut roots = Vec::new();
        for (i, n) in self.nodes.iter().enumerate() {
            match n.parent {
                Some(p) => children[p].push(i),
                None => roots.push(i),
            }
        }
        let mesh_node = self.nodes.len();
        match self.mesh_parent {
            Some(p) if !self.no_mesh => children[p].push(mesh_node),
            _ if !self.no_mesh => roots.push(mesh_node),
            _ => {}
        }
        let mut nodes: Vec<String> = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let mut s = format!("{{\"name\":{}", json_string(&n.name));
                match n.matrix {
                    Some(m) => {
                        s.push_str(&format!(",\"matrix\":{}", json_floats(&m.to_cols_array())))
                    }
                    None => {
                        s.push_str(&format!(
                            ",\"translation\":{}",
                            json_floats(&n.translation.to_array())
                        ));
                        s.push_str(&format!(
                            ",\"rotation\":{}",
                            json_floats(&n.rotation.to_array())
                        ));
                        s.push_str(&format!(",\"scale\":{}", json_floats(&n.scale.to_array())));
                    }
                }
                if !children[i].is_empty() {
                    let c: Vec<String> = children[i].iter().map(|c| c.to_string()).collect();
                    s.push_str(&format!(",\"children\":[{}]", c.join(",")));
                }
                s.push('}');
                s
            })
            .collect();

        let mut skins = String::new();
        if let Some(joints) = &self.skin_joints {
            let ibm = match &self.ibms {
                Some(m) => {
                    let a = w.floats(
                        m.iter().flat_map(|m| m.to_cols_array()),
                        m.len(),
                        "MAT4",
                        "",
                    );
                    format!(",\"inverseBindMatrices\":{a}")
                }
                None => String::new(),
            };
            let j: Vec<String> = joints.iter().map(|j| j.to_string()).collect();
            skins = format!(",\"skins\":[{{\"joints\":[{}]{ibm}}}]", j.join(","));
        }
        let mut meshes = String::new();
        if !self.no_mesh {
            let skin = if self.skin_joints.is_some() {
                ",\"skin\":0"
            } else {
                ""
            };
            nodes.push(format!("{{\"name\":\"hand_mesh\",\"mesh\":0{skin}}}"));
            meshes = format!(
                ",\"meshes\":[{{\"name\":\"hand\",\"primitives\":[{}]}}]",
                prims.join(",")
            );
        }
        while w.bin.len() % 4 != 0 {
            w.bin.push(0);
        }
        let r: Vec<String> = roots.iter().map(|r| r.to_string()).collect();
        let json = format!(
            "{{\"asset\":{{\"version\":\"2.0\",\"generator\":\"sweephand tests\"}},\"scene\":0,\"scenes\":[{{\"nodes\":[{}]}}],\"nodes\":[{}]{meshes}{skins},\"accessors\":[{}],\"bufferViews\":[{}],\"buffers\":[{{\"byteLength\":{}}}]}}",
            r.join(","),
            nodes.join(","),
            w.accessors.join(","),
            w.views.join(","),
            w.bin.len()
        );
        (json, w.bin)
    }

    /// The `.glb` bytes.
    pub fn build(&self) -> Vec<u8> {
        let (json, bin) = self.to_parts();
        glb(&json, Some(&bin))
    }
}

/// A `.glb` container: header, JSON chunk (padded with spaces), optional BIN
/// chunk (padded with zeros).
pub fn glb(json: &str, bin: Option<&[u8]>) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut b = bin.map(<[u8]>::to_vec);
    if let Some(b) = &mut b {
        while b.len() % 4 != 0 {
            b.push(0);
        }
    }
    let total = 12 + 8 + j.len() + b.as_ref().map_or(0, |b| 8 + b.len());
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    if let Some(b) = b {
        out.extend_from_slice(&(b.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&b);
    }
    out
}

/// Standard base64 with padding (for `data:` URIs).
pub fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let n = (u32::from(chunk[0]) << 16)
            | (u32::from(*chunk.get(1).unwrap_or(&0)) << 8)
            | u32::from(*chunk.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

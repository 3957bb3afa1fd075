//! Triangle meshes: the skin the sweeps deform.
//!
//! Vertices are kept exactly as the input has them (same order, UV seams kept
//! as duplicated vertices); [`WeldMap`] groups vertices that share a position
//! so that normals are smooth across seams.

use glam::{Vec2, Vec3, Vec3A};

pub use crate::geom::weld::WeldMap;
use crate::hand::error::HandError;
use crate::hand::model::skeleton::JOINT_COUNT;

/// Per-vertex skin weights from the input file (up to four influences),
/// with joints numbered as [`crate::hand::model::skeleton::JointId`]. Used by the skinning
/// baselines; the sweep deformation does not need them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SkinWeights {
    /// Four joint indices per vertex, each `< JOINT_COUNT`.
    pub joints: Vec<[u8; 4]>,
    /// Four weights per vertex, summing to 1.
    pub weights: Vec<[f32; 4]>,
}

/// The most vertices a hand may have. Binding costs about 5 µs a vertex
/// natively (a 776,000-vertex hand took 3.6 s and 440 MB, and 55 ms an
/// update), so larger meshes are refused rather than freezing the page;
/// simplify them first.
pub const MAX_VERTICES: usize = 300_000;
/// The most triangles a hand may have.
pub const MAX_TRIANGLES: usize = 2 * MAX_VERTICES;

/// The error for a mesh over the size limits, if it is.
pub(crate) fn check_size(what: &str, vertices: u64, triangles: u64) -> Result<(), HandError> {
    if vertices > MAX_VERTICES as u64 {
        return Err(HandError::TooLarge(format!(
            "{what} has {vertices} vertices; a hand may have at most {MAX_VERTICES} (simplify it first)"
        )));
    }
    if triangles > MAX_TRIANGLES as u64 {
        return Err(HandError::TooLarge(format!(
            "{what} has {triangles} triangles; a hand may have at most {MAX_TRIANGLES} (simplify it first)"
        )));
    }
    Ok(())
}

/// How the skin looks, as glTF's metallic-roughness material gives it:
/// factors only (a file's textures are not carried).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// The material's name.
    pub name: String,
    /// Linear RGBA base colour.
    pub base_color: [f32; 4],
    /// Metalness, 0 … 1.
    pub metallic: f32,
    /// Roughness, 0 … 1.
    pub roughness: f32,
    /// Whether back faces are drawn.
    pub double_sided: bool,
}

impl Material {
    /// The built-in hand's skin: the page's skin colour (sRGB 0.86, 0.60,
    /// 0.47), not metallic, fairly rough.
    #[must_use]
    pub fn skin() -> Material {
        Material {
            name: "sweephand skin".into(),
            base_color: [0.716, 0.319, 0.188, 1.0],
            metallic: 0.0,
            roughness: 0.6,
            double_sided: false,
        }
    }
}

/// A triangle mesh in metres.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangle corner indices, three per triangle, counter-clockwise seen
    /// from outside.
    pub indices: Vec<u32>,
    /// Texture coordinates, when the input had them.
    pub uvs: Option<Vec<Vec2>>,
    /// Skin weights, when the input had them.
    pub skin: Option<SkinWeights>,
}

impl Mesh {
    /// Number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Checks the mesh is usable: at least one triangle, no more than
    /// [`MAX_VERTICES`] and [`MAX_TRIANGLES`], indices in range, finite
    /// positions, attribute arrays of the vertex count.
    pub fn validate(&self) -> Result<(), HandError> {
        let n = self.positions.len();
        check_size("the mesh", n as u64, (self.indices.len() / 3) as u64)?;
        if n == 0 || self.indices.len() < 3 {
            return Err(HandError::NoMesh("the mesh has no triangles".into()));
        }
        // A file's reader checks its own indices first; these reach a
        // caller who passed the mesh itself.
        if self.indices.len() % 3 != 0 {
            return Err(HandError::InvalidArgument(format!(
                "index count {} is not a multiple of 3",
                self.indices.len()
            )));
        }
        if let Some(bad) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(HandError::InvalidArgument(format!(
                "triangle index {bad} is out of range for {n} vertices"
            )));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "vertex {i} has position {}",
                self.positions[i]
            )));
        }
        if let Some(uv) = &self.uvs {
            if uv.len() != n {
                return Err(HandError::InvalidGlb(format!(
                    "{} texture coordinates for {n} vertices",
                    uv.len()
                )));
            }
        }
        if let Some(s) = &self.skin {
            if s.joints.len() != n || s.weights.len() != n {
                return Err(HandError::InvalidGlb(format!(
                    "{} skin joints and {} weights for {n} vertices",
                    s.joints.len(),
                    s.weights.len()
                )));
            }
            if s.joints
                .iter()
                .flatten()
                .any(|&j| j as usize >= JOINT_COUNT)
            {
                return Err(HandError::InvalidGlb(
                    "skin joint index out of range".into(),
                ));
            }
        }
        Ok(())
    }

    /// Mirrors the mesh through the plane x = 0 (right hand ↔ left hand),
    /// flipping the triangle winding so faces still point outward.
    pub fn mirror_x(&mut self) {
        for p in &mut self.positions {
            p.x = -p.x;
        }
        for tri in self.indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
    }

    /// Axis-aligned bounds `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }
}

/// Area-weighted smooth vertex normals of `positions`, written into `out`
/// (three floats a vertex). Vertices that share a position (per `weld`) get
/// the same normal. Allocates nothing: `scratch` must hold one `Vec3A` a
/// vertex.
pub fn compute_normals(
    positions: &[Vec3],
    indices: &[u32],
    weld: &WeldMap,
    scratch: &mut [Vec3A],
    out: &mut [f32],
) {
    debug_assert_eq!(scratch.len(), positions.len());
    debug_assert_eq!(out.len(), positions.len() * 3);
    scratch.fill(Vec3A::ZERO);
    let at = |i: usize| Vec3A::from(positions[i]);
    if weld.is_identity() {
        // No seams: no indirection (the default hand).
        for tri in indices.chunks_exact(3) {
            let (a, b, d) = (tri[0] as usize, tri[1] as usize, tri[2] as usize);
            let pa = at(a);
            // The cross product's length is twice the area: area weighting for free.
            let n = (at(b) - pa).cross(at(d) - pa);
            scratch[a] += n;
            scratch[b] += n;
            scratch[d] += n;
        }
        for (o, n) in out.chunks_exact_mut(3).zip(scratch.iter()) {
            o.copy_from_slice(&n.normalize_or(Vec3A::Y).to_array());
        }
        return;
    }
    let c = &weld.canonical;
    for tri in indices.chunks_exact(3) {
        let (a, b, d) = (tri[0] as usize, tri[1] as usize, tri[2] as usize);
        let pa = at(a);
        let n = (at(b) - pa).cross(at(d) - pa);
        scratch[c[a] as usize] += n;
        scratch[c[b] as usize] += n;
        scratch[c[d] as usize] += n;
    }
    for (i, o) in out.chunks_exact_mut(3).enumerate() {
        let n = scratch[c[i] as usize].normalize_or(Vec3A::Y);
        o.copy_from_slice(&n.to_array());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            indices: vec![0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3],
            ..Default::default()
        }
    }

    #[test]
    fn normals_point_outward_on_a_tetrahedron() {
        let m = tetra();
        let weld = WeldMap::new(&m.positions);
        let mut scratch = vec![Vec3A::ZERO; 4];
        let mut out = vec![0.0; 12];
        compute_normals(&m.positions, &m.indices, &weld, &mut scratch, &mut out);
        let centre = Vec3::splat(0.25);
        for i in 0..4 {
            let n = Vec3::from_slice(&out[i * 3..]);
            assert!((n.length() - 1.0).abs() < 1e-6);
            assert!(
                n.dot(m.positions[i] - centre) > 0.0,
                "vertex {i} normal {n} points inward"
            );
        }
    }

    #[test]
    fn mirror_keeps_normals_outward() {
        let mut m = tetra();
        m.mirror_x();
        let weld = WeldMap::new(&m.positions);
        let mut scratch = vec![Vec3A::ZERO; 4];
        let mut out = vec![0.0; 12];
        compute_normals(&m.positions, &m.indices, &weld, &mut scratch, &mut out);
        let centre = Vec3::new(-0.25, 0.25, 0.25);
        for i in 0..4 {
            let n = Vec3::from_slice(&out[i * 3..]);
            assert!(n.dot(m.positions[i] - centre) > 0.0);
        }
    }

    #[test]
    fn validate_names_the_problem() {
        let mut m = tetra();
        m.indices.push(9);
        m.indices.push(0);
        m.indices.push(1);
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("index 9"), "{e}");
        let mut m = tetra();
        m.positions[2].y = f32::NAN;
        assert!(m.validate().unwrap_err().to_string().contains("vertex 2"));
    }
}

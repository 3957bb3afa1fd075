//! The skinned mesh's primitives, merged, and its material.
//!
//! `TRIANGLES` primitives are concatenated in order, each keeping its vertex
//! order and its indices offset by the vertices before it; primitives of
//! other modes are skipped (and listed if nothing remains). Texture
//! coordinates and skin influences are kept only when every primitive has
//! them. Influences stay on the skin's joint slots here; [`super::rig`] maps
//! them onto canonical joints.

use glam::{Vec2, Vec3};
use gltf::json;
use json::mesh::{Mode, Semantic};
use json::validation::Checked;

use super::bad;
use super::read::GlbFile;
use crate::hand::error::HandError;
use crate::hand::model::mesh::Material;

/// Skin influence sets read (`JOINTS_0`/`WEIGHTS_0`, `JOINTS_1`/`WEIGHTS_1`).
const INFLUENCE_SETS: usize = 2;

/// Up to eight (skin joint slot, weight) pairs a vertex.
pub(super) type Influences = [(u32, f32); 4 * INFLUENCE_SETS];

/// The merged primitives, in the skin's bind space.
#[derive(Default)]
pub(super) struct RawMesh {
    pub(super) positions: Vec<Vec3>,
    pub(super) indices: Vec<u32>,
    pub(super) uvs: Option<Vec<Vec2>>,
    pub(super) influences: Option<Vec<Influences>>,
}

pub(super) fn is_triangles(p: &json::mesh::Primitive) -> bool {
    p.mode == Checked::Valid(Mode::Triangles)
}

/// Reads and merges the triangle primitives of mesh `mesh_index`, whose skin
/// has `joint_count` joints.
pub(super) fn read_mesh(
    file: &GlbFile<'_>,
    mesh_index: usize,
    joint_count: usize,
) -> Result<RawMesh, HandError> {
    let mesh = file
        .root()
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
        let pos = file.vec3s(pos_index, &format!("POSITION of primitive {p}"))?;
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
                let idx = file.indices(ix.value(), &format!("indices of primitive {p}"))?;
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
                    let uv = file.vec2s(t, &format!("TEXCOORD_0 of primitive {p}"))?;
                    check_count(uv.len(), n, "TEXCOORD_0", p)?;
                    all.extend(uv);
                }
                None => uvs = None,
            }
        }
        if let Some(all) = &mut influences {
            match read_influences(file, &attr, n, p, base, joint_count)? {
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

/// The influences of primitive `p`'s `n` vertices (the first at `base` in
/// the merged mesh), or `None` if it has no `JOINTS_0`/`WEIGHTS_0`.
fn read_influences(
    file: &GlbFile<'_>,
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
        let ja = file.vec4s(j, &format!("JOINTS_{set} of primitive {p}"))?;
        let wa = file.vec4s(w, &format!("WEIGHTS_{set} of primitive {p}"))?;
        check_count(ja.len(), n, &format!("JOINTS_{set}"), p)?;
        check_count(wa.len(), n, &format!("WEIGHTS_{set}"), p)?;
        for (v, (slots, (js, ws))) in out.iter_mut().zip(ja.iter().zip(&wa)).enumerate() {
            for k in 0..4 {
                let slot = js[k];
                let weight = ws[k] as f32;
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

/// The first material a triangle primitive of the mesh names, its factors
/// clamped into their ranges; `None` when there is none (or it does not
/// exist).
pub(super) fn read_material(root: &json::Root, mesh: usize) -> Option<Material> {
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

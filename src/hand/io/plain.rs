//! Hand meshes without a rig: Wavefront OBJ text and STL (binary or
//! ASCII), read with the `tobj` and `stl_io` crates. Every polygon becomes
//! triangles (fans); all of an OBJ's objects and groups are one mesh; an
//! STL's vertices, repeated per triangle, are shared by position. What they
//! give is a [`Mesh`] with no skin weights, in the file's units (the caller
//! brings it to metres).

use std::io::Cursor;

use glam::{Vec2, Vec3};

use crate::hand::error::HandError;
use crate::hand::model::mesh::{check_size, Mesh};

/// The triangle mesh of an OBJ file's text (every object and group; its
/// texture coordinates when every vertex has them; materials ignored).
pub fn read_obj(text: &str) -> Result<Mesh, HandError> {
    // The crate's optional features add fields.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj_buf(&mut Cursor::new(text.as_bytes()), &options, |_| {
        Ok(Default::default())
    })
    .map_err(|e| HandError::InvalidArgument(format!("not a readable OBJ file: {e}")))?;
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    let mut uvs = Some(Vec::new());
    for m in &models {
        let mesh = &m.mesh;
        let base = positions.len() as u32;
        positions.extend(
            mesh.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        let count = mesh.positions.len() / 3;
        match &mut uvs {
            Some(list) if mesh.texcoords.len() == count * 2 => {
                list.extend(
                    mesh.texcoords
                        .chunks_exact(2)
                        .map(|t| Vec2::new(t[0], 1.0 - t[1])),
                );
            }
            _ => uvs = None,
        }
        if let Some(&i) = mesh.indices.iter().find(|&&i| i as usize >= count) {
            return Err(HandError::InvalidArgument(format!(
                "OBJ object {:?}: face index {} is out of range for {count} vertices",
                m.name,
                i + 1
            )));
        }
        indices.extend(mesh.indices.iter().map(|&i| base + i));
        check_size(
            "the OBJ mesh",
            positions.len() as u64,
            (indices.len() / 3) as u64,
        )?;
    }
    if indices.is_empty() {
        return Err(HandError::NoMesh("the OBJ file has no faces".into()));
    }
    Ok(Mesh {
        positions,
        indices,
        uvs,
        skin: None,
    })
}

/// The triangle mesh of an STL file's bytes (binary or ASCII), its
/// vertices shared by position.
pub fn read_stl(bytes: &[u8]) -> Result<Mesh, HandError> {
    // A binary STL says how many triangles it holds: refuse a count over
    // the limits before reading them.
    if bytes.len() >= 84 && !bytes.starts_with(b"solid") {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        check_size("the STL mesh", u64::from(count) * 3, u64::from(count))?;
    }
    let mesh = stl_io::read_stl(&mut Cursor::new(bytes))
        .map_err(|e| HandError::InvalidArgument(format!("not a readable STL file: {e}")))?;
    check_size(
        "the STL mesh",
        mesh.vertices.len() as u64,
        mesh.faces.len() as u64,
    )?;
    if mesh.faces.is_empty() {
        return Err(HandError::NoMesh("the STL file has no triangles".into()));
    }
    let positions = mesh
        .vertices
        .iter()
        .map(|v| Vec3::from_array(v.0))
        .collect();
    let mut indices = Vec::with_capacity(mesh.faces.len() * 3);
    for f in &mesh.faces {
        indices.extend(f.vertices.iter().map(|&i| i as u32));
    }
    Ok(Mesh {
        positions,
        indices,
        uvs: None,
        skin: None,
    })
}

//! Counts skin folds per preset: triangles whose normal is more than 90°
//! from a neighbour's when the two were within 45° at rest.
//! Run: `cargo run --release --example skin_folds [default|webxr]`.
#[path = "../tests/common/hands.rs"]
mod hands;
use std::collections::HashMap;

use glam::Vec3;
use sweephand::hand::Hand;

fn face_normals(p: &[Vec3], idx: &[u32]) -> Vec<Vec3> {
    idx.chunks(3)
        .map(|t| {
            (p[t[1] as usize] - p[t[0] as usize])
                .cross(p[t[2] as usize] - p[t[0] as usize])
                .normalize_or_zero()
        })
        .collect()
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = hands::load(&which);
    let n0 = face_normals(&h.rest_mesh().positions, h.indices());
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (f, t) in h.indices().chunks(3).enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            edges.entry((a, b)).or_default().push(f);
        }
    }
    let mut line = Vec::new();
    for preset in Hand::preset_names() {
        h.set_preset(preset).unwrap();
        h.update();
        let n1 = face_normals(h.deformed(), h.indices());
        let mut folded = vec![false; n0.len()];
        for fs in edges.values().filter(|f| f.len() == 2) {
            let (a, b) = (fs[0], fs[1]);
            if n0[a].dot(n0[b]) > 45f32.to_radians().cos() && n1[a].dot(n1[b]) < 0.0 {
                folded[a] = true;
                folded[b] = true;
            }
        }
        line.push(format!(
            "{preset} {}",
            folded.iter().filter(|f| **f).count()
        ));
    }
    println!("{which} ({} triangles): {}", n0.len(), line.join(", "));
}

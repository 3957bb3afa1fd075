//! Palm measurements at `fist`, sweeps alone vs the palm-control surface:
//! - crush: the thinnest the flesh gets between a finger's metacarpal axis
//!   and the palmar skin just short of its MCP joint, against rest;
//! - step: the largest offset the palm stage puts between a palm vertex on
//!   the palm region's border and its neighbour outside it.
//!
//! Run: `cargo run --release --example palm_metrics`.
use glam::Vec3;
use sweephand::hand::pipeline::Options;
use sweephand::hand::{Hand, Side};
use sweephand::quality::PalmFlesh;

fn main() {
    let webxr = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/webxr-generic-hand-right.glb"
    ))
    .expect("WebXR hand");
    for (name, mut h) in [
        ("default", Hand::default_hand(Side::Right, 7500).unwrap()),
        ("webxr", Hand::from_glb(&webxr).unwrap()),
    ] {
        h.clear_palm_lines();
        let rest = h.rest_mesh().positions.clone();
        let n = rest.len();
        let mut palm = vec![false; n];
        for v in h.palm().vertex_indices() {
            palm[v] = true;
        }
        // Neighbours across the palm region's border.
        let mut border = vec![false; n];
        for t in h.indices().chunks(3) {
            for k in 0..3 {
                let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
                if palm[a] != palm[b] {
                    border[if palm[a] { a } else { b }] = true;
                }
            }
        }
        // Crush: the thinnest flesh between a metacarpal and the palmar
        // skin just short of its MCP (the quality metrics' measure).
        let flesh = PalmFlesh::new(&h);
        let thinnest_rest = flesh.rest_depth();
        h.set_preset("fist").unwrap();
        // The palm stage alone: folding and the collision response (which
        // presses the fingertips into the palm) come after it.
        h.set_options(Options {
            fold_at_joints: false,
            ..h.options()
        });
        h.set_options(Options {
            resolve_collisions: false,
            ..h.options()
        });
        h.set_options(Options {
            palm_surface: false,
            ..h.options()
        });
        h.update();
        let sweeps = h.deformed().to_vec();
        h.set_options(Options {
            palm_surface: true,
            ..h.options()
        });
        h.update();
        let surf = h.deformed().to_vec();
        let mut frames = [sweephand::geom::Frame::IDENTITY; 19];
        let mut joints = [Vec3::ZERO; 25];
        h.rig().pose(h.angles(), &mut frames, &mut joints);
        let step = (0..n)
            .filter(|&v| border[v])
            .map(|v| (surf[v] - sweeps[v]).length())
            .fold(0.0f32, f32::max);
        if let Some((d, v)) = (0..n)
            .filter(|&v| border[v])
            .map(|v| ((surf[v] - sweeps[v]).length(), v))
            .max_by(|a, b| a.0.total_cmp(&b.0))
        {
            let (u, w, dd) = h.palm().surface().project(rest[v]);
            eprintln!(
                "  largest step {:.2} mm at vertex {v}, rest uv ({u:.2}, {w:.2}), d {:.1} mm",
                d * 1e3,
                dd * 1e3
            );
        }
        let mean_step = (0..n)
            .filter(|&v| border[v])
            .map(|v| (surf[v] - sweeps[v]).length())
            .sum::<f32>()
            / border.iter().filter(|b| **b).count() as f32;
        println!(
            "{name}: {} palm vertices ({} on the border); thinnest flesh between a metacarpal and the palmar skin short of its MCP: rest {:.1} mm, fist sweeps alone {:.1} mm, fist with palm surface {:.1} mm; border step at fist: max {:.2} mm, mean {:.2} mm",
            h.palm().vertex_count(), border.iter().filter(|b| **b).count(),
            thinnest_rest * 1e3, flesh.depth(&sweeps, &frames) * 1e3, flesh.depth(&surf, &frames) * 1e3, step * 1e3, mean_step * 1e3
        );
    }
}

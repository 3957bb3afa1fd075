//! The crumple smoothing alone (`src/hand/stages/relax.rs`), timed: each
//! hand posed with every other stage on, then `Relax::apply` run on a copy
//! of that skin, best of 9 runs of 200; and how many vertices it moves.
//! Run: `cargo run --release --example relax_timing`.
#[path = "../tests/common/hands.rs"]
mod hands;
use sweephand::geom::weld::WeldedMesh;
use sweephand::hand::pipeline::Options;
use sweephand::hand::stages::relax::Relax;
fn main() {
    for name in ["default", "webxr"] {
        let mut h = hands::load(name);
        let canon = sweephand::geom::weld::canonical(&h.rest_mesh().positions);
        let rest = &h.rest_mesh().positions;
        let welded = WeldedMesh::new(rest, h.indices(), &canon);
        let mut relax = Relax::new(rest, welded, &canon, h.bindings());
        h.set_preset("rest").unwrap();
        h.update();
        relax.bind(h.posed());
        for pose in ["flat", "fist", "pinch", "grasp"] {
            let ball = hands::pose(&mut h, pose);
            h.set_options(Options {
                relax_crumples: false,
                ..Options::default()
            });
            h.update();
            let input = h.deformed().to_vec();
            let mut p = input.clone();
            let mut best = f64::MAX;
            for _ in 0..9 {
                let t0 = std::time::Instant::now();
                for _ in 0..200 {
                    p.copy_from_slice(&input);
                    relax.apply(h.posed(), &mut p);
                }
                best = best.min(t0.elapsed().as_secs_f64() * 1e3 / 200.0);
            }
            let moved = input
                .iter()
                .zip(&p)
                .filter(|(a, b)| (**a - **b).length() > 1e-7)
                .count();
            println!(
                "{name} {pose}: relax stage {:.3} ms (best of 9 × 200), {moved} vertices moved",
                best
            );
            if let Some(id) = ball {
                h.remove_object(id).unwrap();
            }
            h.set_options(Options::default());
        }
    }
}

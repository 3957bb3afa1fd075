//! Native per-update cost of folding, collision detection and the response
//! on the default hand, at `fist` (many contacts), `pinch` and `flat` (none),
//! and while grasping a ball. Run:
//! `cargo run --release --example collision_timing [default|webxr]`.
//! (The benchmark suite proper is `cargo bench`; this is for profiling.)
#[path = "../tests/common/hands.rs"]
mod hands;
use std::time::Instant;

use sweephand::hand::pipeline::Options;
use sweephand::hand::stages::collide::Response;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t = Vec::with_capacity(runs);
    for _ in 0..runs {
        let s = Instant::now();
        f();
        t.push(s.elapsed().as_secs_f64() * 1e6);
    }
    median(t)
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = hands::load(&which);
    println!(
        "{which}: {} vertices, {} spheres, {} palm planes",
        h.vertex_count(),
        h.collisions().spheres().len(),
        h.collisions().planes().count()
    );
    for pose in ["flat", "pinch", "fist", "ball"] {
        let mut ball = None;
        if pose == "ball" {
            ball = Some(hands::hold_ball(&mut h));
        } else {
            h.set_preset(pose).unwrap();
        }
        h.update();
        let runs = 1000;
        let all = time(runs, || h.update());
        h.set_options(Options {
            resolve_collisions: false,
            ..h.options()
        });
        h.set_options(Options {
            fold_at_joints: false,
            ..h.options()
        });
        let neither = time(runs, || h.update());
        h.set_options(Options {
            resolve_collisions: true,
            ..h.options()
        });
        h.set_options(Options {
            fold_at_joints: true,
            ..h.options()
        });
        // Each stage alone, on copies, from the skin as the update left it.
        h.update();
        let (posed, palm) = (h.posed().clone(), h.palm().clone());
        let mut folding = h.folding().clone();
        let mut pos = h.deformed().to_vec();
        let fold = time(runs, || folding.apply(&posed, &mut pos));
        let mut c = h.collisions().clone();
        let mut response = Response::new(&c, pos.len());
        let detect = time(runs, || c.detect(&posed, &palm, Some(&mut response)));
        let respond = time(runs, || response.apply(&c, &mut pos));
        println!(
            "{pose:>6}: update {all:.0} µs (with folding and response off {neither:.0}); \
             folding {fold:.0} µs, detection {detect:.0} µs, response {respond:.0} µs; {} contacts",
            h.contacts().len()
        );
        if let Some(id) = ball {
            h.remove_object(id).unwrap();
        }
    }
}

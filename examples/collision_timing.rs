//! Native per-update cost of folding, collision detection and the response
//! on the default hand, at `fist` (many contacts), `pinch` and `flat` (none),
//! and while grasping a ball. Run:
//! `cargo run --release --example collision_timing [default|webxr]`.
//! (The benchmark suite proper is `cargo bench`; this is for profiling.)
use std::time::Instant;

use sweephand::hand::collide::Shape;
use sweephand::hand::{Hand, Side};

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
    let mut h = if which == "webxr" {
        Hand::from_glb(
            &std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../shared/hands/webxr-generic-hand-right.glb"
            ))
            .unwrap(),
        )
        .unwrap()
    } else {
        Hand::default_hand(Side::Right, 7500).unwrap()
    };
    println!(
        "{which}: {} vertices, {} spheres, {} palm planes",
        h.vertex_count(),
        h.collisions().spheres().len(),
        h.collisions().planes().count()
    );
    for pose in ["flat", "pinch", "fist", "ball"] {
        let mut ball = None;
        if pose == "ball" {
            h.set_preset("flat").unwrap();
            h.update();
            let (p, n) = h
                .palm()
                .point_normal(&h.palm().surface().basis_at(0.55, 0.5));
            let id = h
                .add_object(Shape::Sphere {
                    center: p + n * 0.039,
                    radius: 0.035,
                })
                .unwrap();
            h.grasp(id).unwrap();
            ball = Some(id);
        } else {
            h.set_preset(pose).unwrap();
        }
        h.update();
        let runs = 1000;
        let all = time(runs, || h.update());
        h.set_option("resolveCollisions", 0.0).unwrap();
        let no_response = time(runs, || h.update());
        h.set_option("foldAtJoints", 0.0).unwrap();
        let neither = time(runs, || h.update());
        h.set_option("resolveCollisions", 1.0).unwrap();
        h.set_option("foldAtJoints", 1.0).unwrap();
        // Detection alone, on a copy of the collision model.
        h.update();
        let mut c = h.collisions().clone();
        let (angles, sweeps, palm) = (*h.angles(), h.sweeps().clone(), h.palm().clone());
        let detect = time(runs, || c.detect(&angles, &sweeps, &palm, true));
        let mut pos = h.deformed().to_vec();
        let respond = time(runs, || c.respond(&mut pos));
        println!(
            "{pose:>6}: update {all:.0} µs (no response {no_response:.0}, no folding or response {neither:.0}); \
             folding {:.0} µs, detection {detect:.0} µs, response {respond:.0} µs; {} contacts",
            no_response - neither,
            h.contacts().len()
        );
        if let Some(id) = ball {
            h.remove_object(id).unwrap();
        }
    }
}

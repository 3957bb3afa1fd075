//! Native timing of `Hand::update()` for quick profiling (the benchmark suite
//! proper is `cargo bench`). Run: `cargo run --release --example update_timing`.
use std::time::Instant;

use sweephand::hand::{Hand, Side};

fn main() {
    let webxr = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/webxr-generic-hand-right.glb"
    ));
    let mut cases: Vec<(String, Hand, f64)> = Vec::new();
    for res in [7500, 30000] {
        let t = Instant::now();
        let h = Hand::default_hand(Side::Right, res).expect("default hand");
        cases.push((format!("default {res}"), h, t.elapsed().as_secs_f64() * 1e3));
    }
    if let Ok(bytes) = webxr {
        let t = Instant::now();
        let h = Hand::from_glb(&bytes).expect("webxr hand");
        cases.push(("webxr".into(), h, t.elapsed().as_secs_f64() * 1e3));
    }
    for (name, mut h, setup_ms) in cases {
        let a = h.preset("flat").unwrap();
        let b = h.preset("fist").unwrap();
        let mut times = Vec::new();
        for f in 0..2000 {
            let s = ((f as f32) * 0.01).sin() * 0.5 + 0.5;
            let mut p = a;
            for i in 0..p.len() {
                p[i] = a[i] + (b[i] - a[i]) * s;
            }
            h.set_angles(&p).unwrap();
            let t = Instant::now();
            h.update();
            times.push(t.elapsed().as_secs_f64() * 1e6);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{name:>14}: {:>6} vertices, set-up {setup_ms:.1} ms, update median {:.0} µs (p10 {:.0}, p90 {:.0})",
            h.vertex_count(),
            times[times.len() / 2],
            times[times.len() / 10],
            times[times.len() * 9 / 10]
        );
    }
}

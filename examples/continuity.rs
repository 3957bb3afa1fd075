//! How far the skin moves for a small change of one angle: for random poses
//! within the limits (every DOF at 0.05 … 0.95 of its range, and a second
//! set with the thumb's CMC and MCP at 0.7 … 0.95, across the palm), one
//! DOF nudged by 0.002 rad, the largest vertex move. Every feature on, and
//! again with folding and the response off (the sweeps and the palm alone,
//! whose moves are the rigid motion of the bones). Deterministic: the same
//! seed gives the same poses.
//!
//! Run: `cargo run --release --example continuity [-- webxr|default] [N]`

#[path = "../tests/common/hands.rs"]
mod hands;

use glam::Vec3;
use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;

/// The nudge (radians) and the bound on the move it causes (m).
const NUDGE: f32 = 0.002;
const BOUND: f32 = 0.0005;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(2000);
    let named: Vec<&str> = ["default", "webxr"]
        .into_iter()
        .filter(|w| args.iter().any(|a| a == w))
        .collect();
    let which = if named.is_empty() {
        vec!["default", "webxr"]
    } else {
        named
    };
    for name in which {
        let mut h = hands::load(name);
        for (set, thumb_in_palm) in [("any pose", false), ("thumb in palm", true)] {
            for (label, opts) in [
                ("every feature", Options::default()),
                (
                    "no folding, no response",
                    Options {
                        fold_at_joints: false,
                        resolve_collisions: false,
                        keep_volume: false,
                        relax_crumples: false,
                        ..Options::default()
                    },
                ),
            ] {
                h.set_options(opts);
                let mut moves = scan(&mut h, n, thumb_in_palm);
                moves.sort_by(|a, b| a.0.total_cmp(&b.0));
                let at = |q: f32| moves[((moves.len() - 1) as f32 * q) as usize].0 * 1000.0;
                let over = moves.iter().filter(|m| m.0 > BOUND).count();
                let worst = moves.last().unwrap();
                println!(
                    "{name:8} {set:14} {label:24} median {:.3} p99 {:.3} max {:.3} mm (DOF {}, vertex {}); over {:.1} mm: {over} of {n}",
                    at(0.5),
                    at(0.99),
                    worst.0 * 1000.0,
                    Hand::dof_names().nth(worst.2).unwrap(),
                    worst.1,
                    BOUND * 1000.0,
                );
                if opts == Options::default() {
                    // Which stage makes the worst move.
                    let stages: Vec<String> = hands::pipeline_stages()
                        .iter()
                        .map(|(l, o)| {
                            h.set_options(*o);
                            let (m, v) = nudge(&mut h, &worst.3, worst.2);
                            format!("{l} {:.3} (v{v})", m * 1000.0)
                        })
                        .collect();
                    println!("    worst by stage: {}", stages.join(", "));
                    if std::env::var("POSE").is_ok() {
                        println!("    pose {:?}", worst.3);
                    }
                }
            }
        }
    }
}

/// `n` random nudges: (largest move, its vertex, the DOF).
fn scan(h: &mut Hand, n: usize, thumb_in_palm: bool) -> Vec<(f32, usize, usize, [f32; 24])> {
    let mut seed: u64 = 0x5eed_0001;
    let mut random = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    let limits: Vec<(f32, f32)> = Hand::dof_names().map(|d| h.limits(d).unwrap()).collect();
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let mut pose = [0.0f32; 24];
        for (k, (a, &(lo, hi))) in pose.iter_mut().zip(&limits).enumerate() {
            let f = if thumb_in_palm && k < 2 {
                0.7 + 0.25 * random()
            } else {
                0.05 + 0.9 * random()
            };
            *a = lo + (hi - lo) * f;
        }
        let dof = if thumb_in_palm {
            (random() * 4.0) as usize % 4
        } else {
            (random() * 24.0) as usize % 24
        };
        let (most, at) = nudge(h, &pose, dof);
        out.push((most, at, dof, pose));
    }
    out
}

/// The largest move (and its vertex) when DOF `dof` of `pose` is nudged.
fn nudge(h: &mut Hand, pose: &[f32; 24], dof: usize) -> (f32, usize) {
    let a = posed(h, pose);
    let mut p = *pose;
    p[dof] += NUDGE;
    let b = posed(h, &p);
    let (mut most, mut at) = (0.0f32, 0);
    for (v, (p, q)) in a.iter().zip(&b).enumerate() {
        let d = (*p - *q).length();
        if d > most {
            (most, at) = (d, v);
        }
    }
    (most, at)
}

fn posed(h: &mut Hand, pose: &[f32; 24]) -> Vec<Vec3> {
    h.set_angles(pose).unwrap();
    h.update();
    h.deformed().to_vec()
}

//! What each stage of the pipeline gains or loses, pose by pose: for the
//! default hand and the WebXR hand, at every preset and holding a ball,
//! the intersecting triangle pairs, the worst digit segment's volume ratio,
//! the whole hand's, how deep the skin sinks into the ball, and the time of
//! one update — for the sweeps alone, + palm surface, + folding,
//! + the response, + the flesh's volume (every feature), and DQS.
//!
//! Run: `cargo run --release --example stages [-- webxr|default] [fist …]`
//! (`PAIRS=1` also counts the pairs by the segments they join: `in1/mi1`
//! is index P1 against middle P1, segment 0 the palm short of the MCP).

#[path = "../tests/common/hands.rs"]
mod hands;

use std::time::Instant;

use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;
use sweephand::quality::{intersect, Regions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which: Vec<&str> = ["default", "webxr"]
        .into_iter()
        .filter(|h| {
            args.is_empty()
                || args.iter().any(|a| a == h)
                || !args.iter().any(|a| a == "default" || a == "webxr")
        })
        .collect();
    let mut poses: Vec<String> = Hand::preset_names()[1..]
        .iter()
        .map(|s| s.to_string())
        .collect();
    poses.push("grasp".into());
    let picked: Vec<&String> = poses.iter().filter(|p| args.contains(p)).collect();
    let poses: Vec<String> = if picked.is_empty() {
        poses.clone()
    } else {
        picked.into_iter().cloned().collect()
    };
    let stages = [
        (
            "sweeps",
            Options {
                palm_surface: false,
                fold_at_joints: false,
                resolve_collisions: false,
                keep_volume: false,
            },
        ),
        (
            "+palm",
            Options {
                palm_surface: true,
                fold_at_joints: false,
                resolve_collisions: false,
                keep_volume: false,
            },
        ),
        (
            "+fold",
            Options {
                palm_surface: true,
                fold_at_joints: true,
                resolve_collisions: false,
                keep_volume: false,
            },
        ),
        (
            "+response",
            Options {
                keep_volume: false,
                ..Options::default()
            },
        ),
        ("+flesh", Options::default()),
    ];
    for name in which {
        let mut h = hands::load(name);
        let regions = Regions::new(&h);
        let canon = intersect::weld(&h.rest_mesh().positions);
        let nseg = regions.regions.len() - 2;
        for pose in &poses {
            let ball = if pose == "grasp" {
                Some(hands::hold_ball_radius(&mut h, 0.028))
            } else {
                h.set_preset(pose).unwrap();
                None
            };
            for (label, opt, method) in stages
                .iter()
                .map(|(l, o)| (*l, *o, Method::Sweep))
                .chain([("dqs", Options::default(), Method::Dqs)])
            {
                h.set_method(method);
                h.set_options(opt);
                h.update();
                let reps = 20;
                let t0 = Instant::now();
                for _ in 0..reps {
                    h.update();
                }
                let ms = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
                let r = regions.ratios(h.deformed());
                let (wi, w) = r[..nseg]
                    .iter()
                    .enumerate()
                    .map(|(i, &v)| (i, v))
                    .max_by(|a, b| (a.1 - 1.0).abs().total_cmp(&(b.1 - 1.0).abs()))
                    .unwrap();
                let list = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon);
                let pairs = list.len();
                if std::env::var("PAIRS").is_ok() && label != "dqs" {
                    let mut by: std::collections::BTreeMap<String, usize> = Default::default();
                    for &(a, b) in &list {
                        let ta = tri_label(&h, a as usize);
                        let tb = tri_label(&h, b as usize);
                        let (x, y) = if ta <= tb { (ta, tb) } else { (tb, ta) };
                        *by.entry(format!("{x}/{y}")).or_default() += 1;
                    }
                    println!("    {by:?}");
                }
                let sink = h
                    .objects()
                    .iter()
                    .map(|o| {
                        h.deformed()
                            .iter()
                            .map(|&p| -o.shape.distance(p).0)
                            .fold(0.0f32, f32::max)
                    })
                    .fold(0.0f32, f32::max);
                println!(
                    "{name:8} {pose:10} {label:10} pairs {pairs:4}  worst {:10} {w:.3}  palm {:.3}  hand {:.3}  sink {:5.2} mm  {ms:.3} ms",
                    regions.regions[wi].name,
                    r[nseg],
                    r[nseg + 1],
                    sink * 1e3
                );
            }
            h.set_method(Method::Sweep);
            h.set_options(Options::default());
            if let Some(id) = ball {
                h.remove_object(id).unwrap();
            }
        }
    }
}

/// `digit.segment` of a triangle's first vertex (by its primary binding).
fn tri_label(h: &Hand, tri: usize) -> String {
    let v = h.indices()[3 * tri] as usize;
    let b = h.bindings();
    let d = b.primary[v];
    let Some(item) = b.of(v).iter().find(|i| i.sweep as usize == d.index()) else {
        return "?".into();
    };
    let s = &h.sweeps()[d.index()];
    let last = d.joints().len() - 1;
    let mut seg = 0;
    for k in 1..last {
        if item.t() >= s.joint_param(k) {
            seg = k;
        }
    }
    format!("{}{}", &d.name()[..2], seg)
}

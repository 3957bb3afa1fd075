//! What each stage of the pipeline gains or loses, pose by pose: for the
//! default hand and the WebXR hand, at every preset and holding a ball
//! (the 35 mm ball of `docs/quality.md`),
//! the intersecting triangle pairs, the worst digit segment's volume ratio,
//! the whole hand's, how deep the skin sinks into the ball, and the time of
//! one update — for the sweeps alone, then with the palm surface, folding,
//! the response, the flesh's volume and the crumples smoothed added one at
//! a time (the last: every feature), and DQS.
//!
//! Run: `cargo run --release --example stages [-- webxr|default] [fist …]`
//! (`default-fit`, `webxr-fit`: the same mesh with the skeleton found from
//! the mesh; a path to an `.obj` or `.stl` hand: that mesh, fitted).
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
    let picked = |all: &[&str]| -> Vec<String> {
        let some: Vec<String> = all
            .iter()
            .filter(|x| args.iter().any(|a| a == *x))
            .map(|x| x.to_string())
            .collect();
        if some.is_empty() {
            all.iter().map(|x| x.to_string()).collect()
        } else {
            some
        }
    };
    let hands_named = ["default", "webxr", "default-fit", "webxr-fit"];
    let mut which = picked(&hands_named);
    // Mesh files (.obj, .stl) named on the command line, with a fitted
    // skeleton, or the default hand at a resolution (`default30000`).
    let files: Vec<String> = args
        .iter()
        .filter(|a| {
            let l = a.to_ascii_lowercase();
            let resolution = l
                .strip_prefix("default")
                .is_some_and(|r| r.parse::<u32>().is_ok());
            l.ends_with(".obj") || l.ends_with(".stl") || resolution
        })
        .cloned()
        .collect();
    if !files.is_empty() {
        which = files;
    } else if !args.iter().any(|a| hands_named.contains(&a.as_str())) {
        which.truncate(2);
    }
    let mut all: Vec<&str> = Hand::preset_names()[1..].to_vec();
    all.push("grasp");
    let poses = picked(&all);
    for name in &which {
        let mut h = hands::load(name);
        let regions = Regions::new(&h);
        let canon = intersect::weld(&h.rest_mesh().positions);
        let nseg = regions.regions.len() - 2;
        for pose in &poses {
            let ball = hands::pose(&mut h, pose);
            for (label, opt, method) in hands::pipeline_stages()
                .into_iter()
                .map(|(l, o)| (l, o, Method::Sweep))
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
                if std::env::var("PAIRS").is_ok() {
                    let mut by: std::collections::BTreeMap<String, usize> = Default::default();
                    for &(a, b) in &list {
                        let ta = tri_label(&h, a as usize);
                        let tb = tri_label(&h, b as usize);
                        let (x, y) = if ta <= tb { (ta, tb) } else { (tb, ta) };
                        *by.entry(format!("{x}/{y}")).or_default() += 1;
                    }
                    println!("    {by:?}");
                }
                println!(
                    "{name:8} {pose:10} {label:24} pairs {pairs:4}  worst {:10} {w:.3}  palm {:.3}  hand {:.3}  sink {:5.2} mm  {ms:.3} ms",
                    regions.regions[wi].name,
                    r[nseg],
                    r[nseg + 1],
                    hands::sink_mm(&h)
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
    let Some(item) = b.to(v, d.index()) else {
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

//! Counts pairs of non-adjacent skin triangles that intersect (an exact
//! triangle–triangle test, `tests/common/intersect.rs`) per pose, with
//! folding off and on, then the response (with the flesh and the crumples'
//! smoothing) off and on, and breaks them down by part.
//! Run: `cargo run --release --example intersections [default|webxr]`.
#[path = "../tests/common/hands.rs"]
mod hands;
#[path = "../tests/common/intersect.rs"]
mod intersect;

use std::collections::BTreeMap;

use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;

fn part(h: &Hand, v: u32) -> String {
    let d = h.bindings().primary[v as usize];
    let s = &h.sweeps()[d.index()];
    let t = h
        .bindings()
        .to(v as usize, d.index())
        .map_or(0.0, |b| b.t());
    if t < s.joint_param(1) {
        "palm".into()
    } else {
        d.name().into()
    }
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = hands::load(&which);
    let canon = intersect::weld(&h.rest_mesh().positions);
    for pose in ["fist", "pinch", "ok", "victory", "ball"] {
        let mut ball = None;
        if pose == "ball" {
            ball = Some(hands::hold_ball(&mut h));
        } else {
            h.set_preset(pose).unwrap();
        }
        let mut line = Vec::new();
        for (fold, resolve) in [(false, false), (true, false), (true, true)] {
            // The flesh and the crumples' smoothing with the response.
            h.set_options(Options {
                fold_at_joints: fold,
                resolve_collisions: resolve,
                keep_volume: resolve,
                relax_crumples: resolve,
                ..h.options()
            });
            h.update();
            let pairs = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon);
            let mut by: BTreeMap<String, usize> = BTreeMap::new();
            for (a, b) in &pairs {
                let pa = part(&h, h.indices()[3 * *a as usize]);
                let pb = part(&h, h.indices()[3 * *b as usize]);
                let key = if pa <= pb {
                    format!("{pa}-{pb}")
                } else {
                    format!("{pb}-{pa}")
                };
                *by.entry(key).or_default() += 1;
            }
            line.push(format!(
                "fold {fold} resolve {resolve}: {} {:?}",
                pairs.len(),
                by
            ));
        }
        if let Some(id) = ball {
            h.remove_object(id).unwrap();
        }
        println!("{which} {pose}:\n  {}", line.join("\n  "));
    }
}

//! Counts pairs of non-adjacent skin triangles that intersect (an exact
//! triangle–triangle test, `tests/common/intersect.rs`) per pose, with
//! folding and collision response off and on, and breaks them down by part.
//! Run: `cargo run --release --example intersections [default|webxr]`.
#[path = "../tests/common/intersect.rs"]
mod intersect;

use std::collections::BTreeMap;

use sweephand::hand::collide::Shape;
use sweephand::hand::{Hand, Side};

fn load(which: &str) -> Hand {
    if which == "webxr" {
        Hand::from_glb(
            &std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../shared/hands/webxr-generic-hand-right.glb"
            ))
            .expect("WebXR hand"),
        )
        .unwrap()
    } else {
        Hand::default_hand(Side::Right, 7500).unwrap()
    }
}

fn part(h: &Hand, v: u32) -> String {
    let d = h.bindings().primary[v as usize];
    let s = &h.sweeps()[d.index()];
    let t = h
        .bindings()
        .of(v as usize)
        .iter()
        .find(|b| b.sweep as usize == d.index())
        .map_or(0.0, |b| b.t());
    if t < s.joint_param(1) {
        "palm".into()
    } else {
        d.name().into()
    }
}

/// A ball of 35 mm radius resting on the palm, grasped.
fn hold_ball(h: &mut Hand) -> u32 {
    h.set_preset("flat").unwrap();
    h.update();
    let basis = h.palm().surface().basis_at(0.55, 0.5);
    let (p, n) = h.palm().point_normal(&basis);
    let radius = 0.035;
    let id = h
        .add_object(Shape::Sphere {
            center: p + n * (radius + 0.004),
            radius,
        })
        .unwrap();
    h.grasp(id).unwrap();
    id
}

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = load(&which);
    let canon = intersect::weld(&h.rest_mesh().positions);
    for pose in ["fist", "pinch", "ok", "victory", "ball"] {
        let mut ball = None;
        if pose == "ball" {
            ball = Some(hold_ball(&mut h));
        } else {
            h.set_preset(pose).unwrap();
        }
        let mut line = Vec::new();
        for (fold, resolve) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)] {
            h.set_option("foldAtJoints", fold).unwrap();
            h.set_option("resolveCollisions", resolve).unwrap();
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

//! Popping: the largest step any vertex takes between two frames of an
//! animation, with every feature on, over the same with folding, the
//! response and the flesh off (the sweeps and the palm alone). Two
//! animations of 120 steps each: flat → fist, and flat → holding a ball
//! (the ball in place from the first frame).
//!
//! Run: `cargo run --release --example popping`

#[path = "../tests/common/hands.rs"]
mod hands;

use sweephand::hand::model::dof::Pose;
use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;

const STEPS: usize = 120;

fn largest_step(h: &mut Hand, from: &Pose, to: &Pose) -> f32 {
    let mut last: Option<Vec<glam::Vec3>> = None;
    let mut most = 0.0f32;
    for k in 0..=STEPS {
        let s = k as f32 / STEPS as f32;
        let mut p = *from;
        for (x, (a, b)) in p.iter_mut().zip(from.iter().zip(to)) {
            *x = a + (b - a) * s;
        }
        h.set_angles(&p).unwrap();
        h.update();
        let now = h.deformed().to_vec();
        if let Some(prev) = &last {
            for (a, b) in prev.iter().zip(&now) {
                most = most.max((*a - *b).length());
            }
        }
        last = Some(now);
    }
    most
}

fn main() {
    let off = Options {
        fold_at_joints: false,
        resolve_collisions: false,
        keep_volume: false,
        ..Options::default()
    };
    for name in ["default", "webxr"] {
        let mut h = hands::load(name);
        let flat = h.preset("flat").unwrap();
        let fist = h.preset("fist").unwrap();
        let id = hands::hold_ball(&mut h);
        let grasp = *h.angles();
        let mut steps = Vec::new();
        for (label, to, ball) in [("fist", fist, false), ("grasp", grasp, true)] {
            if !ball {
                h.remove_object(id).ok();
            }
            let mut pair = [0.0f32; 2];
            for (i, o) in [Options::default(), off].into_iter().enumerate() {
                h.set_options(o);
                pair[i] = largest_step(&mut h, &flat, &to);
            }
            h.set_options(Options::default());
            steps.push(format!(
                "{label}: {:.2} mm with every feature, {:.2} mm without, ratio {:.2}",
                pair[0] * 1e3,
                pair[1] * 1e3,
                pair[0] / pair[1]
            ));
            if !ball {
                let _ = hands::hold_ball(&mut h);
            }
        }
        println!("{name}: {}", steps.join("; "));
    }
}

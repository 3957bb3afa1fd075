//! How sensitive posing is to where the joints are: the default hand and
//! the WebXR hand (their meshes without skin weights, so LBS/DQS weights
//! come from the sweep binding for both) at `fist`, with their own rig and
//! with every joint of it moved 2 mm in a random direction (five draws, a
//! fixed seed); intersecting triangle pairs for the sweeps (every feature)
//! and for DQS.
//! Run: `cargo run --release --example joint_noise`.
#[path = "../tests/common/hands.rs"]
mod hands;

use glam::Vec3;
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::{Hand, JointId};
use sweephand::quality::intersect;

/// How far each joint moves, metres.
const MOVE: f32 = 0.002;

fn main() {
    // xorshift64: a fixed sequence of uniform numbers in [0, 1).
    let mut seed = 12345u64;
    let mut uniform = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f32 / (1u64 << 53) as f32
    };
    let mut direction = || loop {
        let v = Vec3::new(uniform(), uniform(), uniform()) * 2.0 - Vec3::ONE;
        if (0.1..=1.0).contains(&v.length()) {
            break v.normalize();
        }
    };
    for which in ["default", "webxr"] {
        let own = hands::load(which);
        let canon = intersect::weld(&own.rest_mesh().positions);
        let mut mesh = own.rest_mesh().clone();
        mesh.skin = None;
        let mut counts = Vec::new();
        for draw in 0..6 {
            let mut joints = own.rig().rest_joints;
            if draw > 0 {
                for id in JointId::ALL {
                    joints.positions[id.index()] += direction() * MOVE;
                }
            }
            let mut h = Hand::from_rig(mesh.clone(), joints, Some(own.side())).unwrap();
            h.set_preset("fist").unwrap();
            let mut pairs = [0; 2];
            for (k, method) in [Method::Sweep, Method::Dqs].into_iter().enumerate() {
                h.set_method(method);
                h.update();
                pairs[k] = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon).len();
            }
            counts.push(format!("{}/{}", pairs[0], pairs[1]));
        }
        println!(
            "{which} fist, pairs sweeps/DQS: own rig {}; every joint moved {} mm: {}",
            counts[0],
            MOVE * 1e3,
            counts[1..].join(" ")
        );
    }
}

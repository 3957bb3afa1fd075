//! The LBS and DQS baselines: the rest pose gives the rest mesh back, a
//! rigid-ish pose moves the skin with the bones, and the two differ the way
//! the methods do (DQS keeps a twisted limb's girth where LBS collapses it).

#[path = "common/hands.rs"]
mod hands;

use glam::Vec3;
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::{Hand, Side};

/// The default hand (3,000 vertices) and the WebXR hand.
fn both() -> Vec<(&'static str, Hand)> {
    vec![
        ("default", Hand::default_hand(Side::Right, 3000).unwrap()),
        ("webxr", hands::webxr()),
    ]
}

fn max_gap(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0, f32::max)
}

#[test]
fn every_method_gives_the_rest_mesh_at_rest() {
    for (name, mut hand) in both() {
        hand.set_preset("rest").unwrap();
        for m in [Method::Lbs, Method::Dqs] {
            hand.set_method(m);
            hand.update();
            let gap = max_gap(hand.deformed(), &hand.rest_mesh().positions);
            assert!(gap < 1e-5, "{name} {}: {gap} m from rest", m.name());
        }
    }
}

#[test]
fn the_imported_hand_uses_its_files_weights_and_the_default_hand_derived_ones() {
    let hands = both();
    assert!(!hands[0].1.skinning().from_file(), "{}", hands[0].0);
    assert!(hands[1].1.skinning().from_file(), "{}", hands[1].0);
    for (name, hand) in &hands {
        for ws in &hand.skinning().weights().weights {
            let sum: f32 = ws.iter().sum();
            assert!((sum - 1.0).abs() < 1e-4, "{name}: weights sum to {sum}");
        }
    }
}

#[test]
fn baselines_follow_the_bones_and_differ_from_each_other_where_joints_bend() {
    let mut hand = Hand::default_hand(Side::Right, 3000).unwrap();
    hand.set_preset("fist").unwrap();
    let mut out = Vec::new();
    for m in [Method::Sweep, Method::Lbs, Method::Dqs] {
        hand.set_method(m);
        hand.update();
        assert!(hand.deformed().iter().all(|p| p.is_finite()));
        out.push(hand.deformed().to_vec());
    }
    // The fingertips go where the skeleton's tips go, with every method.
    let tips = hand.joint_positions();
    let tip = Vec3::from_slice(&tips[3 * 9..3 * 9 + 3]); // index tip
    for (k, pts) in out.iter().enumerate() {
        let nearest = pts
            .iter()
            .map(|p| (*p - tip).length())
            .fold(f32::INFINITY, f32::min);
        assert!(
            nearest < 0.015,
            "method {k}: nearest skin {nearest} m from the index tip"
        );
    }
    let lbs_dqs = max_gap(&out[1], &out[2]);
    assert!(
        lbs_dqs > 1e-4 && lbs_dqs < 0.02,
        "LBS vs DQS differ by {lbs_dqs}"
    );
    assert!(max_gap(&out[0], &out[1]) > 1e-3);
    // Back to sweeps gives the sweeps' result again, bit for bit.
    hand.set_method(Method::Sweep);
    hand.update();
    assert_eq!(hand.deformed(), &out[0][..]);
}

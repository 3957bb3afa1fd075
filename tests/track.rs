//! Poses from trackers by round trip: joints computed from a known pose,
//! moved, turned, scaled (and mirrored for the other hand), are fitted back
//! to within a few degrees per DOF.

use glam::{Quat, Vec3};
use sweephand::hand::io::track::MEDIAPIPE;
use sweephand::hand::model::dof::DOFS;
use sweephand::hand::{Hand, HandError, JointId, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

fn joints(h: &mut Hand) -> Vec<Vec3> {
    h.update();
    h.joint_positions()
        .chunks(3)
        .map(Vec3::from_slice)
        .collect()
}

/// A camera-like transform: turned, scaled, moved.
fn camera(p: Vec3) -> Vec3 {
    Quat::from_euler(glam::EulerRot::XYZ, 0.7, -1.1, 2.3) * (p * 1.15) + Vec3::new(0.3, -0.2, 1.4)
}

/// The largest DOF error. A straight thumb (MCP and IP flexion near 0)
/// looks the same whatever its CMC twist, so its twist is left out there.
fn worst_error(a: &Hand, b: &Hand) -> (f32, &'static str) {
    let straight = ["thumb.mcp.flex", "thumb.ip.flex"]
        .iter()
        .all(|n| a.angle(n).unwrap().abs() < 5f32.to_radians());
    DOFS.iter()
        .enumerate()
        .filter(|(_, d)| !(straight && d.name == "thumb.cmc.twist"))
        .map(|(i, d)| ((a.angles()[i] - b.angles()[i]).abs().to_degrees(), d.name))
        .fold((0.0, ""), |m, x| if x.0 > m.0 { x } else { m })
}

#[test]
fn landmarks_of_every_preset_fit_back_within_a_few_degrees() {
    for (name, mut h) in [
        ("default", Hand::default_hand(Side::Right, 2000).unwrap()),
        ("webxr", Hand::from_glb(WEBXR).unwrap()),
    ] {
        let mut report = Vec::new();
        for preset in [
            "relaxed",
            "fist",
            "victory",
            "point",
            "ok",
            "pinch",
            "thumbs-up",
        ] {
            h.set_preset(preset).unwrap();
            let j = joints(&mut h);
            let pts: Vec<f32> = MEDIAPIPE
                .iter()
                .flat_map(|id| camera(j[id.index()]).to_array())
                .collect();
            let mut fitted = Hand::default_hand(Side::Right, 1000).unwrap();
            if name == "webxr" {
                fitted = Hand::from_glb(WEBXR).unwrap();
            }
            fitted.set_preset("flat").unwrap();
            fitted.set_from_landmarks(&pts, None).unwrap();
            let (err, dof) = worst_error(&h, &fitted);
            report.push(format!("{preset} {err:.1}° ({dof})"));
            assert!(err < 5.0, "{name} {preset}: {dof} off by {err:.1}°");
        }
        println!("{name} landmarks: worst DOF error {}", report.join(", "));
    }
}

#[test]
fn webxr_joints_and_a_mirrored_hand_fit_back() {
    let mut right = Hand::default_hand(Side::Right, 2000).unwrap();
    right.set_preset("victory").unwrap();
    let j = joints(&mut right);
    // 25 poses as 4×4 column-major matrices.
    let mut poses = Vec::new();
    for id in JointId::ALL {
        let m = glam::Mat4::from_translation(camera(j[id.index()]));
        poses.extend_from_slice(&m.to_cols_array());
    }
    let mut fitted = Hand::default_hand(Side::Right, 1000).unwrap();
    fitted.set_from_xr_joints(&poses, None).unwrap();
    let (err, dof) = worst_error(&right, &fitted);
    println!("webxr joints: worst DOF error {err:.1}° ({dof})");
    assert!(err < 5.0, "{dof} off by {err:.1}°");
    // The right hand's landmarks drive a left hand to the same angles.
    let pts: Vec<f32> = MEDIAPIPE
        .iter()
        .flat_map(|id| camera(j[id.index()]).to_array())
        .collect();
    let mut left = Hand::default_hand(Side::Left, 1000).unwrap();
    left.set_from_landmarks(&pts, Some(Side::Right)).unwrap();
    let (err, dof) = worst_error(&right, &left);
    println!("mirrored: worst DOF error {err:.1}° ({dof})");
    assert!(err < 5.0, "mirrored: {dof} off by {err:.1}°");
}

#[test]
fn bad_tracker_input_is_refused_and_changes_nothing() {
    let mut h = Hand::default_hand(Side::Right, 1000).unwrap();
    h.set_preset("ok").unwrap();
    let before = *h.angles();
    let e = h.set_from_landmarks(&[0.0; 60], None).unwrap_err();
    assert!(e.to_string().contains("21 landmarks"), "{e}");
    let mut nan = vec![0.1f32; 63];
    nan[7] = f32::NAN;
    assert!(matches!(
        h.set_from_landmarks(&nan, None),
        Err(HandError::NotFinite(_))
    ));
    let e = h.set_from_landmarks(&[0.0; 63], None).unwrap_err();
    assert!(e.to_string().contains("collinear"), "{e}");
    let e = h.set_from_xr_joints(&[0.0; 74], None).unwrap_err();
    assert!(e.to_string().contains("25 joints"), "{e}");
    assert_eq!(h.angles(), &before);
}

//! Hands and scenes shared by the tests and the examples (included with
//! `#[path]`).
#![allow(dead_code)]

use sweephand::hand::stages::collide::Shape;
use sweephand::hand::{Hand, Side};

/// The WebXR generic right hand, from `tests/fixtures/`.
pub fn webxr() -> Hand {
    let bytes = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/webxr-generic-hand-right.glb"
    ))
    .expect("the WebXR hand in tests/fixtures/");
    Hand::from_glb(&bytes).expect("the WebXR hand loads")
}

/// `"webxr"` or (anything else) the default right hand at 7,500 vertices.
pub fn load(which: &str) -> Hand {
    if which == "webxr" {
        webxr()
    } else {
        Hand::default_hand(Side::Right, 7500).expect("the default hand")
    }
}

/// A 35 mm ball resting 4 mm off the middle of the flat palm, grasped.
/// Returns its id.
pub fn hold_ball(h: &mut Hand) -> u32 {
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

/// A ball of `radius` metres resting 4 mm off the middle of the flat palm,
/// grasped. Returns its id.
pub fn hold_ball_radius(h: &mut Hand, radius: f32) -> u32 {
    h.set_preset("flat").unwrap();
    h.update();
    let basis = h.palm().surface().basis_at(0.55, 0.5);
    let (p, n) = h.palm().point_normal(&basis);
    let id = h
        .add_object(Shape::Sphere {
            center: p + n * (radius + 0.004),
            radius,
        })
        .unwrap();
    h.grasp(id).unwrap();
    id
}

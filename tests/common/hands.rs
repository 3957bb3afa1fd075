//! Hands and scenes shared by the tests and the examples (included with
//! `#[path]`).
#![allow(dead_code)]

use sweephand::hand::pipeline::Options;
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

/// Poses the hand at a preset, or at `grasp`: holding a ball
/// ([`hold_ball`], whose id it returns).
pub fn pose(h: &mut Hand, p: &str) -> Option<u32> {
    if p == "grasp" {
        Some(hold_ball(h))
    } else {
        h.set_preset(p).expect("preset");
        None
    }
}

/// How deep (mm) the skin lies inside the hand's objects.
pub fn sink_mm(h: &Hand) -> f32 {
    h.objects()
        .iter()
        .flat_map(|o| h.deformed().iter().map(|&p| -o.shape.distance(p).0))
        .fold(0.0f32, f32::max)
        * 1e3
}

/// The pipeline's stages added one at a time: sweeps only, + palm
/// surface, + folding, + response, + the flesh (every feature).
pub fn pipeline_stages() -> [(&'static str, Options); 5] {
    let none = Options {
        palm_surface: false,
        fold_at_joints: false,
        resolve_collisions: false,
        keep_volume: false,
    };
    [
        ("sweeps only", none),
        (
            "+ palm surface",
            Options {
                palm_surface: true,
                ..none
            },
        ),
        (
            "+ folding",
            Options {
                palm_surface: true,
                fold_at_joints: true,
                ..none
            },
        ),
        (
            "+ response",
            Options {
                keep_volume: false,
                ..Options::default()
            },
        ),
        ("+ flesh (every feature)", Options::default()),
    ]
}

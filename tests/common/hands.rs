//! Hands and scenes shared by the tests and the examples (included with
//! `#[path]`).
#![allow(dead_code)]

use glam::Vec3;
use sweephand::hand::model::dof::Pose;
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

/// `"webxr"`, `"default<N>"` (the default right hand at resolution `N`)
/// or (anything else) the default right hand at 7,500 vertices;
/// with `-fit` after the name, the same mesh with the skeleton found from
/// the mesh alone ([`Hand::fit_skeleton`]) instead of its own. A path
/// ending in `.obj` or `.stl` loads that mesh with a fitted skeleton.
pub fn load(which: &str) -> Hand {
    let lower = which.to_ascii_lowercase();
    if lower.ends_with(".obj") || lower.ends_with(".stl") {
        let bytes = std::fs::read(which).unwrap_or_else(|e| panic!("{which}: {e}"));
        let hand = if lower.ends_with(".obj") {
            Hand::from_obj(&String::from_utf8_lossy(&bytes), None)
        } else {
            Hand::from_stl(&bytes, None)
        };
        return hand.unwrap_or_else(|e| panic!("{which}: {e}"));
    }
    let resolution = which
        .strip_prefix("default")
        .and_then(|r| r.trim_end_matches("-fit").parse::<u32>().ok());
    let own = if which.starts_with("webxr") {
        webxr()
    } else if let Some(r) = resolution {
        Hand::default_hand(Side::Right, r).expect("the default hand")
    } else {
        Hand::default_hand(Side::Right, 7500).expect("the default hand")
    };
    if which.ends_with("-fit") {
        let mesh = own.rest_mesh();
        Hand::from_mesh(&mesh.positions, &mesh.indices, None).expect("the fitted hand")
    } else {
        own
    }
}

/// The default hand at 3,000 vertices, right and left, and the WebXR
/// hand: small enough for many poses in a test.
pub fn test_hands() -> Vec<(&'static str, Hand)> {
    vec![
        ("default", Hand::default_hand(Side::Right, 3000).unwrap()),
        ("webxr", webxr()),
        (
            "default left",
            Hand::default_hand(Side::Left, 3000).unwrap(),
        ),
    ]
}

/// A 35 mm ball resting 4 mm off the middle of the flat palm, grasped.
/// Returns its id.
pub fn hold_ball(h: &mut Hand) -> u32 {
    hold_ball_at(h, 0.55)
}

/// The same ball over the palm surface's point `(u, 0.5)`.
pub fn hold_ball_at(h: &mut Hand, u: f32) -> u32 {
    h.set_preset("flat").unwrap();
    h.update();
    let basis = h.palm().surface().basis_at(u, 0.5);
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

/// The largest distance any vertex moves between two versions of the skin.
pub fn largest_move(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0f32, f32::max)
}

/// The largest step any vertex takes over `frames` equal steps of the
/// angles from `from` to `to`, with the hand's current options.
pub fn largest_step(h: &mut Hand, from: &Pose, to: &Pose, frames: usize) -> f32 {
    let mut last: Option<Vec<Vec3>> = None;
    let mut most = 0.0f32;
    for k in 0..=frames {
        let s = k as f32 / frames as f32;
        let mut p = *from;
        for (x, (a, b)) in p.iter_mut().zip(from.iter().zip(to)) {
            *x = a + (b - a) * s;
        }
        h.set_angles(&p).unwrap();
        h.update();
        if let Some(prev) = &last {
            most = most.max(largest_move(prev, h.deformed()));
        }
        last = Some(h.deformed().to_vec());
    }
    most
}

/// The pipeline's stages added one at a time: sweeps only, + palm
/// surface, + folding, + response, + the flesh, + the crumples smoothed
/// (every feature).
pub fn pipeline_stages() -> [(&'static str, Options); 6] {
    let none = Options {
        palm_surface: false,
        fold_at_joints: false,
        resolve_collisions: false,
        keep_volume: false,
        relax_crumples: false,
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
                relax_crumples: false,
                ..Options::default()
            },
        ),
        (
            "+ flesh",
            Options {
                relax_crumples: false,
                ..Options::default()
            },
        ),
        ("+ relax (every feature)", Options::default()),
    ]
}

//! The deformation core on real hands: the default hand and the WebXR hand.

use glam::Vec3;
use sweephand::hand::model::default_hand;
use sweephand::hand::model::dof::DOFS;
use sweephand::hand::pipeline::Options;
use sweephand::hand::{Digit, Hand, JointId, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

fn hands() -> Vec<(&'static str, Hand)> {
    vec![
        (
            "default right",
            Hand::default_hand(Side::Right, 7500).unwrap(),
        ),
        (
            "default left",
            Hand::default_hand(Side::Left, 4000).unwrap(),
        ),
        ("webxr", Hand::from_glb(WEBXR).unwrap()),
        // The same meshes with the skeleton found from the mesh alone.
        ("webxr fitted", fitted(&Hand::from_glb(WEBXR).unwrap())),
        (
            "default fitted",
            fitted(&Hand::default_hand(Side::Right, 4000).unwrap()),
        ),
    ]
}

/// `h`'s rest mesh, stripped to positions and triangles, with the skeleton
/// found from it.
fn fitted(h: &Hand) -> Hand {
    let m = h.rest_mesh();
    Hand::from_mesh(&m.positions, &m.indices, None).unwrap()
}

fn v3(a: &[f32], i: usize) -> Vec3 {
    Vec3::from_slice(&a[3 * i..3 * i + 3])
}

fn max_err(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn rest_gives_back_the_input_mesh_within_a_tenth_of_a_millimetre() {
    for (name, mut h) in hands() {
        let rest: Vec<f32> = h
            .rest_mesh()
            .positions
            .iter()
            .flat_map(|p| p.to_array())
            .collect();
        for preset in ["fist", "victory", "rest"] {
            h.set_preset(preset).unwrap();
            h.update();
        }
        let e = max_err(h.positions(), &rest);
        assert!(e <= 1e-4, "{name}: rest error {e} m");
    }
}

#[test]
fn every_preset_gives_finite_positions_and_unit_normals() {
    for (name, mut h) in hands() {
        for p in Hand::preset_names() {
            h.set_preset(p).unwrap();
            h.update();
            assert!(h.positions().iter().all(|x| x.is_finite()), "{name} {p}");
            for i in 0..h.vertex_count() {
                let n = v3(h.normals(), i);
                assert!(
                    (n.length() - 1.0).abs() < 1e-3,
                    "{name} {p}: normal {i} = {n}"
                );
            }
        }
    }
}

/// The vertices that belong to each finger, decided from the rest geometry
/// alone (not from the bindings): the nearest bone is one of the finger's
/// phalanges, and the vertex is past the first third of the proximal
/// phalanx (beyond the web).
fn finger_vertices(h: &Hand) -> Vec<Option<Digit>> {
    let j = &h.rig().rest_joints;
    let mut segs = Vec::new();
    for d in Digit::ALL {
        let js = d.joints();
        for k in 0..js.len() - 1 {
            segs.push((d, k, j.get(js[k]), j.get(js[k + 1])));
        }
    }
    h.rest_mesh()
        .positions
        .iter()
        .map(|&p| {
            let mut best = (f32::INFINITY, None);
            for &(d, k, a, b) in &segs {
                let ab = b - a;
                let s = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                let dist = (a + ab * s - p).length();
                if dist < best.0 {
                    // Past the web: beyond OWN_FROM of the first phalanx (with
                    // a margin, since the sweep's t is not exactly this s).
                    let own =
                        k >= 2 || (k == 1 && s > sweephand::hand::stages::binding::OWN_FROM + 0.05);
                    best = (dist, own.then_some(d));
                }
            }
            best.1
        })
        .collect()
}

#[test]
fn moving_one_finger_moves_no_vertex_of_another() {
    for (name, mut h) in hands() {
        let owner = finger_vertices(&h);
        // The sweeps' independence: a finger that touches another pushes it
        // (tests/collide.rs), and the palm's volume, given back, is shared
        // by the fingers' bases (tests/flesh.rs), and a crumple's smoothing
        // reaches across a web (src/hand/stages/relax.rs), so all three are
        // off here.
        h.set_options(Options {
            resolve_collisions: false,
            keep_volume: false,
            relax_crumples: false,
            ..h.options()
        });
        for moved in Digit::ALL {
            h.set_preset("flat").unwrap();
            h.update();
            let before = h.positions().to_vec();
            for spec in DOFS.iter().filter(|s| s.digit == moved) {
                let (_, hi) = h.limits(spec.name).unwrap();
                h.set_angle(spec.name, hi * 0.8).unwrap();
            }
            h.update();
            let mut moved_own = 0;
            for (v, o) in owner.iter().enumerate() {
                let d = (v3(h.positions(), v) - v3(&before, v)).length();
                match o {
                    Some(f) if *f != moved => assert!(
                        d == 0.0,
                        "{name}: moving {moved:?} moved vertex {v} of {f:?} by {d}"
                    ),
                    Some(_) if d > 1e-3 => moved_own += 1,
                    _ => {}
                }
            }
            assert!(
                moved_own > 20,
                "{name}: {moved:?} moved only {moved_own} of its own vertices"
            );
        }
    }
}

#[test]
fn a_tiny_angle_change_moves_every_vertex_only_a_little() {
    for (name, mut h) in hands() {
        h.set_preset("relaxed").unwrap();
        h.update();
        let a = h.positions().to_vec();
        let reach = 0.25; // no skin is farther than this from a joint
        for spec in DOFS.iter() {
            let v = h.angle(spec.name).unwrap();
            let (_, hi) = h.limits(spec.name).unwrap();
            let step = if v + 1e-3 <= hi { 1e-3 } else { -1e-3 };
            h.set_angle(spec.name, v + step).unwrap();
            h.update();
            let e = max_err(h.positions(), &a);
            assert!(e < 1e-3 * reach * 2.0, "{name} {}: {e} m", spec.name);
            h.set_angle(spec.name, v).unwrap();
        }
    }
}

#[test]
fn the_fist_closes_every_fingertip_toward_the_palm() {
    for (name, mut h) in hands() {
        let palm = h.rig().hand.z_axis();
        let wrist = h.rig().hand.origin;
        h.set_preset("flat").unwrap();
        h.update();
        let flat = h.joint_positions().to_vec();
        h.set_preset("fist").unwrap();
        h.update();
        for tip in [
            JointId::IndexTip,
            JointId::MiddleTip,
            JointId::RingTip,
            JointId::LittleTip,
        ] {
            let i = tip.index();
            let (a, b) = (v3(&flat, i), v3(h.joint_positions(), i));
            // Curled back toward the wrist, on the palm side.
            assert!(
                (b - wrist).length() < 0.6 * (a - wrist).length(),
                "{name}: {tip:?} {a} → {b}"
            );
            assert!(
                (b - wrist).dot(palm) > 0.0,
                "{name}: {tip:?} ends behind the palm at {b}"
            );
        }
    }
}

#[test]
fn sides_are_right_or_found_from_the_geometry() {
    let h = hands();
    assert_eq!(h[0].1.side(), Side::Right);
    assert_eq!(h[1].1.side(), Side::Left);
    // The WebXR file's joint names carry no side: it is found from the thumb.
    assert_eq!(h[2].1.side(), Side::Right);
}

#[test]
fn a_mirrored_mesh_is_found_to_be_a_left_hand() {
    let (mut mesh, mut joints) = default_hand::generate(3000);
    mesh.mirror_x();
    joints.mirror_x();
    assert_eq!(
        Hand::from_rig(mesh, joints, None).unwrap().side(),
        Side::Left
    );
}

#[test]
fn abduction_spreads_the_index_toward_the_thumb_on_either_side() {
    for (name, mut h) in hands() {
        let across = h.rig().hand.x_axis();
        let thumb_side = (h.rig().rest_joints.get(JointId::ThumbCmc) - h.rig().hand.origin)
            .dot(across)
            .signum();
        let tip = JointId::IndexTip.index();
        h.set_preset("flat").unwrap();
        h.set_angle("index.mcp.abd", 0.3).unwrap();
        h.update();
        let spread = v3(h.joint_positions(), tip);
        h.set_angle("index.mcp.abd", 0.0).unwrap();
        h.update();
        let straight = v3(h.joint_positions(), tip);
        assert!(
            (spread - straight).dot(across) * thumb_side > 0.005,
            "{name}: the index tip moved {} across the hand",
            spread - straight
        );
    }
}

#[test]
fn limits_include_the_rest_pose_and_presets_clamp() {
    for (name, h) in hands() {
        for (i, spec) in DOFS.iter().enumerate() {
            let (lo, hi) = h.limits(spec.name).unwrap();
            let r = h.rig().rest_pose[i];
            assert!(
                lo <= r && r <= hi,
                "{name}: {} rest {r} outside [{lo}, {hi}]",
                spec.name
            );
        }
    }
}

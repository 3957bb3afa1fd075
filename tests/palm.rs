//! The palm-control surface and palm lines on real hands.

use glam::Vec3;
use sweephand::hand::pipeline::Options;
use sweephand::hand::{Hand, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

fn hands() -> Vec<(&'static str, Hand)> {
    vec![
        ("default", Hand::default_hand(Side::Right, 7500).unwrap()),
        ("webxr", Hand::from_glb(WEBXR).unwrap()),
    ]
}

fn sweeps_and_surface(h: &mut Hand) -> (Vec<Vec3>, Vec<Vec3>) {
    h.set_options(Options {
        palm_surface: false,
        ..h.options()
    });
    h.update();
    let a = h.deformed().to_vec();
    h.set_options(Options {
        palm_surface: true,
        ..h.options()
    });
    h.update();
    (a, h.deformed().to_vec())
}

#[test]
fn every_hand_has_54_points_8_moving_and_a_bound_palm() {
    for (name, h) in hands() {
        let p = h.palm();
        assert_eq!(p.grid().len(), 54, "{name}");
        assert_eq!(p.moving().len(), 8, "{name}");
        assert_eq!((0..54).filter(|&i| p.is_moving(i)).count(), 8, "{name}");
        assert!(
            p.vertex_count() > h.vertex_count() / 20,
            "{name}: only {} palm vertices",
            p.vertex_count()
        );
    }
}

#[test]
fn at_rest_the_surface_gives_the_modelled_palm_back() {
    for (name, mut h) in hands() {
        h.clear_palm_lines();
        h.set_preset("rest").unwrap();
        let (a, b) = sweeps_and_surface(&mut h);
        let rest_err = h
            .palm()
            .vertex_indices()
            .map(|v| (b[v] - h.rest_mesh().positions[v]).length())
            .fold(0.0, f32::max);
        assert!(rest_err <= 1e-4, "{name}: rest palm error {rest_err}");
        let e = h
            .palm()
            .vertex_indices()
            .map(|v| (a[v] - b[v]).length())
            .fold(0.0, f32::max);
        assert!(e <= 1e-4, "{name}: rest, surface vs sweeps {e}");
    }
}

/// At `flat` no joint of the palm's formula is bent: the moving points sit
/// at their sweep-deformed positions, and the palm is the sweeps' palm.
#[test]
fn at_flat_the_surface_gives_the_sweeps_palm_back() {
    for (name, mut h) in hands() {
        h.clear_palm_lines();
        h.set_preset("flat").unwrap();
        let (a, b) = sweeps_and_surface(&mut h);
        let e = h
            .palm()
            .vertex_indices()
            .map(|v| (a[v] - b[v]).length())
            .fold(0.0, f32::max);
        assert!(e <= 1e-4, "{name}: flat, surface vs sweeps {e}");
    }
}

#[test]
fn bending_one_mcp_raises_the_palm_only_near_it() {
    for (name, mut h) in hands() {
        h.clear_palm_lines();
        h.set_preset("flat").unwrap();
        h.update();
        let before = h.deformed().to_vec();
        h.set_angle("index.mcp.flex", 90f32.to_radians()).unwrap();
        h.update();
        let after = h.deformed().to_vec();
        let j = h.rig().rest_joints.positions;
        let (index, others) = (j[6], [j[16], j[21]]);
        let mut near_index = 0.0f32;
        for v in h.palm().vertex_indices() {
            let p = h.rest_mesh().positions[v];
            let moved = (after[v] - before[v]).length();
            if others.iter().any(|o| (p - *o).length() < 0.02) && (p - index).length() > 0.035 {
                assert!(
                    moved < 5e-4,
                    "{name}: vertex {v} near the ring/little MCP moved {moved}"
                );
            }
            if (p - index).length() < 0.025 {
                near_index = near_index.max(moved);
            }
        }
        assert!(
            near_index > 1e-3,
            "{name}: the palm near the index MCP moved only {near_index}"
        );
    }
}

#[test]
fn the_surface_lessens_the_crush_under_the_mcp_line() {
    for (name, mut h) in hands() {
        h.clear_palm_lines();
        h.set_preset("fist").unwrap();
        let (sweeps, surface) = sweeps_and_surface(&mut h);
        // Depth of flesh over each metacarpal's axis, just short of its MCP.
        let j = h.rig().rest_joints.positions;
        let mut frames = [sweephand::geom::Frame::IDENTITY; 19];
        let mut joints = [Vec3::ZERO; 25];
        h.rig().pose(h.angles(), &mut frames, &mut joints);
        let z = h.rig().hand.z_axis();
        let mut worst = [f32::INFINITY; 2];
        for (k, (c, m)) in [(5usize, 6usize), (10, 11), (15, 16), (20, 21)]
            .into_iter()
            .enumerate()
        {
            let axis = (j[m] - j[c]).normalize();
            for v in h.palm().vertex_indices() {
                let p = h.rest_mesh().positions[v];
                let s = (p - j[m]).dot(axis);
                let off = p - j[m] - axis * s;
                if s < -0.005 && s > -0.02 && (off - z * off.dot(z)).length() < 0.01 {
                    for (w, q) in worst.iter_mut().zip([&sweeps, &surface]) {
                        let l = frames[3 + 4 * k].to_local(q[v]);
                        *w = w.min((l.x * l.x + l.z * l.z).sqrt());
                    }
                }
            }
        }
        assert!(
            worst[1] > worst[0],
            "{name}: flesh {:.1} mm with the surface vs {:.1} mm with sweeps alone",
            worst[1] * 1e3,
            worst[0] * 1e3
        );
    }
}

#[test]
fn a_palm_line_is_dormant_flat_and_follows_palm_line_depth() {
    for (name, mut h) in hands() {
        h.clear_palm_lines();
        let stroke = [0.2f32, 0.2, 0.5, 0.5, 0.8, 0.8];
        let depth = 0.002;
        let id = h.add_palm_line(&stroke, 0.003, depth).unwrap();
        // The vertex deepest in the line at full activation, with its weights.
        let (v, w, line) = h
            .palm()
            .line_weights()
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .unwrap();
        assert!(
            line > 0.9 * depth,
            "{name}: no vertex lies on the line ({line})"
        );
        let offset =
            |h: &mut Hand, preset: Option<&str>, tweak: Option<(&str, f32)>| -> (f32, [f32; 5]) {
                if let Some(p) = preset {
                    h.set_preset(p).unwrap();
                }
                if let Some((dof, a)) = tweak {
                    h.set_angle(dof, a).unwrap();
                }
                h.update();
                let with = h.deformed()[v];
                let lines = h.palm_lines().to_vec();
                h.clear_palm_lines();
                h.update();
                let without = h.deformed()[v];
                for l in lines {
                    let uv: Vec<f32> = l.points.iter().flat_map(|p| [p.x, p.y]).collect();
                    h.add_palm_line(&uv, l.width, l.depth).unwrap();
                }
                (
                    (with - without).length(),
                    h.palm().joint_activation(&h.posed().bends),
                )
            };
        // The palm stage alone: folding, the collision response, the
        // flesh's volume and the crumples' smoothing come after it and
        // would move this vertex too.
        h.set_options(Options {
            fold_at_joints: false,
            resolve_collisions: false,
            keep_volume: false,
            relax_crumples: false,
            ..h.options()
        });
        let (flat, _) = offset(&mut h, Some("flat"), None);
        assert!(flat < 1e-6, "{name}: line depth {flat} at flat");
        let (fist, act) = offset(&mut h, Some("fist"), None);
        let expected = line * (0..5).map(|k| act[k] * w[k]).sum::<f32>();
        assert!(expected > 0.0, "{name}: the line is dormant at fist");
        assert!(
            (fist - expected).abs() <= 0.01 * expected,
            "{name}: depth {fist} at fist, formula {expected}"
        );
        // Partial activation: one joint at half its range (from rest).
        let idx = sweephand::hand::model::dof::dof_index("index.mcp.flex").unwrap();
        let half = 0.5 * (h.rig().rest_pose[idx] + 90f32.to_radians());
        let (part, act) = offset(&mut h, Some("rest"), Some(("index.mcp.flex", half)));
        assert!((act[1] - 0.5).abs() < 1e-5, "{name}: activation {}", act[1]);
        let expected = line * (0..5).map(|k| act[k] * w[k]).sum::<f32>();
        assert!(
            (part - expected).abs() <= 0.01 * expected.max(1e-5) + 1e-7,
            "{name}: depth {part}, formula {expected}"
        );
        h.remove_palm_line(id).ok();
    }
}

#[test]
fn bad_palm_lines_are_refused_and_change_nothing() {
    let (_, mut h) = hands().remove(1);
    assert!(h
        .add_palm_line(&[0.1, 0.1], 0.002, 0.001)
        .unwrap_err()
        .to_string()
        .contains("at least 2 points"));
    assert!(h
        .add_palm_line(&[0.1, f32::NAN, 0.5, 0.5], 0.002, 0.001)
        .unwrap_err()
        .to_string()
        .contains("finite"));
    assert!(h
        .add_palm_line(&[0.1, 0.1, 0.5], 0.002, 0.001)
        .unwrap_err()
        .to_string()
        .contains("pairs"));
    assert!(h
        .add_palm_line(&[0.1, 0.1, 0.5, 0.5], 5.0, 0.001)
        .unwrap_err()
        .to_string()
        .contains("width"));
    assert!(h
        .add_palm_line(&[0.1, 0.1, 0.5, 0.5], 0.002, -1.0)
        .unwrap_err()
        .to_string()
        .contains("depth"));
    assert!(h
        .remove_palm_line(99)
        .unwrap_err()
        .to_string()
        .contains("99"));
    assert!(h.palm_lines().is_empty());
    // Points outside [0, 1]² are clipped into it.
    h.add_palm_line(&[-0.5, 0.5, 1.5, 0.5], 0.002, 0.001)
        .unwrap();
    assert!(h.palm_lines()[0]
        .points
        .iter()
        .all(|p| (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y)));
}

#[test]
fn a_stroke_drawn_fast_or_slow_is_the_same_line() {
    let (_, mut h) = hands().remove(1);
    let fast = [0.2f32, 0.3, 0.8, 0.6];
    let slow: Vec<f32> = (0..=50)
        .flat_map(|i| {
            let s = i as f32 / 50.0;
            [0.2 + 0.6 * s, 0.3 + 0.3 * s]
        })
        .collect();
    h.add_palm_line(&fast, 0.002, 0.001).unwrap();
    h.add_palm_line(&slow, 0.002, 0.001).unwrap();
    let (a, b) = (&h.palm_lines()[0].points, &h.palm_lines()[1].points);
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(b.iter()) {
        assert!((*p - *q).length() < 1e-4);
    }
}

#[test]
fn picking_finds_the_palm_from_in_front_and_misses_beside_it() {
    let (_, mut h) = hands().remove(0);
    h.update();
    let z = h.rig().hand.z_axis();
    let centre = h.palm().surface().eval(0.5, 0.5);
    let uv = h
        .pick_palm(centre + z * 0.1, -z)
        .expect("a ray into the palm hits it");
    assert!((uv - glam::Vec2::splat(0.5)).length() < 0.02, "{uv}");
    assert!(h
        .pick_palm(centre + h.rig().hand.x_axis() * 0.5 + z * 0.1, -z)
        .is_none());
    assert!(h.pick_palm(centre, Vec3::new(f32::NAN, 0.0, 1.0)).is_none());
}

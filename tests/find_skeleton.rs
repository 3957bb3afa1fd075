//! The skeleton determined from the mesh alone: hands whose rig is known
//! (the WebXR generic hand and the default hand, each also as a left hand,
//! turned, moved and in millimetres) are stripped to positions and
//! triangles, fitted, and their joints compared with the rig's.
#[path = "common/hands.rs"]
mod hands;

use glam::{Quat, Vec3};
use sweephand::hand::model::mesh::Mesh;
use sweephand::hand::model::skeleton::{Digit, JointId};
use sweephand::hand::{Hand, HandError, Side};

/// How far (metres) a fitted joint may be from the rig's: the wrist and
/// the metacarpals' bases 10 mm, every other joint 5 mm.
fn tolerance(j: JointId) -> f32 {
    let base = j == JointId::Wrist
        || Digit::FINGERS.iter().any(|d| d.joints()[0] == j)
        || j == JointId::ThumbCmc;
    if base {
        0.010
    } else {
        0.005
    }
}

/// A rigid move and a change of unit applied to a mesh and its joints.
struct Placement {
    name: &'static str,
    turn: Quat,
    shift: Vec3,
    unit: f32,
    mirror: bool,
}

fn placements() -> Vec<Placement> {
    vec![
        Placement {
            name: "as is",
            turn: Quat::IDENTITY,
            shift: Vec3::ZERO,
            unit: 1.0,
            mirror: false,
        },
        Placement {
            name: "left",
            turn: Quat::IDENTITY,
            shift: Vec3::ZERO,
            unit: 1.0,
            mirror: true,
        },
        Placement {
            name: "turned, moved, mm",
            turn: Quat::from_euler(glam::EulerRot::XYZ, 1.1, -0.7, 2.3),
            shift: Vec3::new(0.4, -1.2, 0.3),
            unit: 1000.0,
            mirror: false,
        },
        Placement {
            name: "left, turned, cm",
            turn: Quat::from_euler(glam::EulerRot::XYZ, -2.0, 0.4, 0.9),
            shift: Vec3::new(-0.05, 0.2, 0.1),
            unit: 100.0,
            mirror: true,
        },
    ]
}

/// The joints of `hand`'s rig placed by `p` (in metres) and the mesh
/// placed by `p` (in its unit).
fn place(hand: &Hand, p: &Placement) -> (Vec<Vec3>, Mesh) {
    let mut mesh = hand.rest_mesh().clone();
    let mut joints: Vec<Vec3> = hand.rig().rest_joints.positions.to_vec();
    if p.mirror {
        mesh.mirror_x();
        for j in &mut joints {
            j.x = -j.x;
        }
    }
    let f = |q: Vec3| p.turn * q + p.shift;
    for q in &mut mesh.positions {
        *q = f(*q) * p.unit;
    }
    mesh.skin = None;
    (joints.into_iter().map(f).collect(), mesh)
}

/// Fits every placement of `hand`; returns the worst error over all
/// (metres, joint, placement) and checks each joint and the side.
fn check(which: &str, hand: &Hand) -> (f32, JointId, &'static str) {
    let mut worst = (0.0f32, JointId::Wrist, "");
    for p in placements() {
        let (joints, mesh) = place(hand, &p);
        let fitted = Hand::from_mesh(&mesh.positions, &mesh.indices, None)
            .unwrap_or_else(|e| panic!("{which} {}: {e}", p.name));
        let want = if p.mirror { Side::Left } else { Side::Right };
        assert_eq!(fitted.side(), want, "{which} {}: the side", p.name);
        let mut line = String::new();
        for j in JointId::ALL {
            let e = (fitted.rig().rest_joints.get(j) - joints[j.index()]).length();
            line += &format!(" {}:{:.1}", j.webxr_name(), e * 1e3);
            if e > worst.0 {
                worst = (e, j, p.name);
            }
            assert!(
                e <= tolerance(j),
                "{which} {}: {} is {:.1} mm from the rig's",
                p.name,
                j.webxr_name(),
                e * 1e3
            );
        }
        println!("{which} {}:{line}", p.name);
    }
    worst
}

#[test]
fn the_webxr_hands_skeleton_is_found_from_its_mesh() {
    let (e, j, p) = check("webxr", &hands::webxr());
    println!("webxr worst {:.2} mm at {} ({p})", e * 1e3, j.webxr_name());
}

#[test]
fn the_default_hands_skeleton_is_found_from_its_mesh() {
    let h = Hand::default_hand(Side::Right, 7500).unwrap();
    let (e, j, p) = check("default", &h);
    println!(
        "default worst {:.2} mm at {} ({p})",
        e * 1e3,
        j.webxr_name()
    );
}

/// Shapes that are not one hand are refused with a reason.
#[test]
fn meshes_that_are_not_hands_are_refused() {
    fn sphere(centre: Vec3, r: f32) -> (Vec<Vec3>, Vec<u32>) {
        let (rows, cols) = (24u32, 48u32);
        let mut p = Vec::new();
        for i in 0..=rows {
            let t = std::f32::consts::PI * i as f32 / rows as f32;
            for j in 0..cols {
                let f = std::f32::consts::TAU * j as f32 / cols as f32;
                p.push(centre + Vec3::new(t.sin() * f.cos(), t.cos(), t.sin() * f.sin()) * r);
            }
        }
        let mut ix = Vec::new();
        for i in 0..rows {
            for j in 0..cols {
                let (a, b) = (i * cols + j, i * cols + (j + 1) % cols);
                let (c, d) = (a + cols, b + cols);
                ix.extend([a, c, b, b, c, d]);
            }
        }
        (p, ix)
    }
    let not_a_hand = |p: &[Vec3], ix: &[u32], what: &str| {
        let e = Hand::from_mesh(p, ix, None).unwrap_err();
        assert!(
            matches!(e, HandError::NotAHand(_) | HandError::NoMesh(_)),
            "{what}: {e}"
        );
        println!("{what}: {e}");
    };
    let (p, ix) = sphere(Vec3::ZERO, 0.08);
    not_a_hand(&p, &ix, "a sphere");
    // A cube, subdivided.
    let (p, ix) = {
        let n = 12u32;
        let mut p = Vec::new();
        let mut ix = Vec::new();
        for axis in 0..3 {
            for side in [-1.0f32, 1.0] {
                let base = p.len() as u32;
                for i in 0..=n {
                    for j in 0..=n {
                        let (u, v) = (
                            i as f32 / n as f32 * 2.0 - 1.0,
                            j as f32 / n as f32 * 2.0 - 1.0,
                        );
                        let mut q = [0.0f32; 3];
                        q[axis] = side;
                        q[(axis + 1) % 3] = u;
                        q[(axis + 2) % 3] = v;
                        p.push(Vec3::from_array(q) * 0.05);
                    }
                }
                for i in 0..n {
                    for j in 0..n {
                        let a = base + i * (n + 1) + j;
                        let (b, c, d) = (a + 1, a + n + 1, a + n + 2);
                        if side > 0.0 {
                            ix.extend([a, c, b, b, c, d]);
                        } else {
                            ix.extend([a, b, c, b, d, c]);
                        }
                    }
                }
            }
        }
        (p, ix)
    };
    not_a_hand(&p, &ix, "a cube");
    // Two hands side by side.
    let h = hands::webxr();
    let m = h.rest_mesh();
    let mut p = m.positions.clone();
    p.extend(m.positions.iter().map(|q| *q + Vec3::new(0.3, 0.0, 0.0)));
    let n = m.positions.len() as u32;
    let mut ix = m.indices.clone();
    ix.extend(m.indices.iter().map(|i| i + n));
    not_a_hand(&p, &ix, "two hands");
    // No triangles.
    not_a_hand(&m.positions, &[], "no triangles");
    // A NaN position.
    let mut p = m.positions.clone();
    p[7].y = f32::NAN;
    let e = Hand::from_mesh(&p, &m.indices, None).unwrap_err();
    assert!(matches!(e, HandError::NotFinite(_)), "{e}");
}

/// Duplicate vertices (a file split at seams, an STL's per triangle) and
/// holes (a missing patch of skin) do not change what is found much.
#[test]
fn duplicate_vertices_and_holes_are_handled() {
    let h = hands::webxr();
    let m = h.rest_mesh();
    let rig = &h.rig().rest_joints;
    // Every triangle its own three vertices.
    let p: Vec<Vec3> = m.indices.iter().map(|&i| m.positions[i as usize]).collect();
    let ix: Vec<u32> = (0..p.len() as u32).collect();
    let split = Hand::from_mesh(&p, &ix, None).unwrap();
    // A hole: the triangles round a vertex on the middle finger's proximal
    // phalanx gone (the palm itself must be whole: the palm-control surface
    // stands on skin both sides of it).
    let inside = (rig.get(JointId::MiddleMcp) + rig.get(JointId::MiddlePip)) * 0.5;
    let centre = *m
        .positions
        .iter()
        .min_by(|a, b| (**a - inside).length().total_cmp(&(**b - inside).length()))
        .unwrap();
    let mut holed = m.indices.clone();
    let before = holed.len();
    let near = |i: u32| (m.positions[i as usize] - centre).length() < 0.008;
    let kept: Vec<u32> = holed
        .chunks_exact(3)
        .filter(|t| !t.iter().any(|&i| near(i)))
        .flatten()
        .copied()
        .collect();
    holed = kept;
    assert!(holed.len() < before, "the hole removes triangles");
    let with_hole = Hand::from_mesh(&m.positions, &holed, None).unwrap();
    for (what, fitted) in [("split", &split), ("holed", &with_hole)] {
        for j in JointId::ALL {
            let e = (fitted.rig().rest_joints.get(j) - rig.get(j)).length();
            assert!(
                e <= tolerance(j),
                "{what}: {} {:.1} mm",
                j.webxr_name(),
                e * 1e3
            );
        }
    }
}

/// What is found does not depend on where the mesh is: the joints of a
/// turned, moved, rescaled or mirrored mesh are the turned, moved or
/// mirrored joints of the mesh as it is, within 2 mm (each digit's base is
/// found to the nearest ring, a hundredth of the tip's distance from the
/// centre, and rounding can move it by one; measured: 1.7 mm at most, at a
/// thumb metacarpal).
#[test]
fn the_fit_follows_the_mesh_when_it_is_moved_or_mirrored() {
    for h in [
        hands::webxr(),
        Hand::default_hand(Side::Right, 3000).unwrap(),
    ] {
        let m = h.rest_mesh();
        let base = Hand::from_mesh(&m.positions, &m.indices, None).unwrap();
        let want = base.rig().rest_joints;
        let mut worst = 0.0f32;
        for p in placements() {
            let (_, mesh) = place(&h, &p);
            let fitted = Hand::from_mesh(&mesh.positions, &mesh.indices, None).unwrap();
            for j in JointId::ALL {
                let mut q = want.get(j);
                if p.mirror {
                    q.x = -q.x;
                }
                let q = p.turn * q + p.shift;
                let e = (fitted.rig().rest_joints.get(j) - q).length();
                assert!(
                    e < 2e-3,
                    "{}: {} moved {:.2} mm against the mesh",
                    p.name,
                    j.webxr_name(),
                    e * 1e3
                );
                worst = worst.max(e);
            }
        }
        println!(
            "{} vertices: the fit follows the mesh within {:.2} mm",
            m.positions.len(),
            worst * 1e3
        );
    }
}

/// A fitted skeleton places the thumb's base elsewhere than the file's rig:
/// on the WebXR mesh the fist's index tip lay 10 mm deep in it while the
/// collision spheres (which start past the thumb's metacarpal) barely
/// touched, and the response crushed the tip to 0.42 of its volume. The
/// fit now judges the laid thumb on the skin too: every segment keeps its
/// volume at the fitted fist, thumbs-up and point, as on the own rig.
#[test]
fn a_fitted_hands_fist_does_not_crush_a_fingertip() {
    use sweephand::quality::Regions;
    let own = hands::webxr();
    let m = own.rest_mesh();
    let mut h = Hand::from_mesh(&m.positions, &m.indices, None).unwrap();
    let regions = Regions::new(&h);
    let segments = regions.regions.len() - 2;
    for pose in ["fist", "thumbs-up", "point"] {
        h.set_preset(pose).unwrap();
        h.update();
        let r = regions.ratios(h.deformed());
        for (g, &v) in regions.regions[..segments].iter().zip(&r[..segments]) {
            assert!(
                (0.97..=1.03).contains(&v),
                "fitted WebXR {pose}: {} keeps {v} of its volume",
                g.name
            );
        }
    }
}

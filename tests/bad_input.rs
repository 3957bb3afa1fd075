//! The bad-input table: every kind of wrong input the library takes, each
//! with the error it must give and proof that nothing changed.
//!
//! Calls on a hand are checked against a hand worth keeping (posed, with a
//! palm line and an object): after the refused call it must pose to the
//! very same skin, angles, lines, objects and state string. Files are
//! checked for their message; a refused file makes no hand, and the page's
//! keeping of the previous hand is tested in `tests/browser/page.test.mjs`.
//! `tests/gltf_import.rs` and `tests/state.rs` go deeper into each format.

#[path = "common/glb.rs"]
mod glb;
#[path = "common/raw_state.rs"]
mod raw_state;

use glam::{Mat4, Vec3};
use sweephand::hand::io::gltf_import::import_glb;
use sweephand::hand::io::state::MAX_CHARS;
use sweephand::hand::model::mesh::{MAX_TRIANGLES, MAX_VERTICES};
use sweephand::hand::stages::collide::Settings;
use sweephand::hand::stages::collide::Shape;
use sweephand::hand::{Hand, HandError, JointId, Mesh, RestJoints, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

// ---------------------------------------------------------------------------
// Calls on a hand
// ---------------------------------------------------------------------------

/// A posed hand with a palm line and a ball.
fn subject() -> Hand {
    let mut h = Hand::default_hand(Side::Right, 1000).unwrap();
    h.set_preset("pinch").unwrap();
    h.add_palm_line(&[0.2, 0.3, 0.5, 0.45, 0.8, 0.5], 0.004, 0.002)
        .unwrap();
    h.add_object(Shape::Sphere {
        center: Vec3::new(0.0, 0.05, 0.06),
        radius: 0.02,
    })
    .unwrap();
    h.update();
    h
}

/// Everything a refused call must leave as it was.
#[derive(Debug, PartialEq)]
struct Seen {
    angles: Vec<f32>,
    state: String,
    positions: Vec<f32>,
    normals: Vec<f32>,
    lines: usize,
    objects: Vec<String>,
    options: String,
}

fn seen(h: &mut Hand) -> Seen {
    h.update();
    Seen {
        angles: h.angles().to_vec(),
        state: h.encode_state(),
        positions: h.positions().to_vec(),
        normals: h.normals().to_vec(),
        lines: h.palm_lines().len(),
        objects: h
            .collisions()
            .objects()
            .iter()
            .map(|o| format!("{o:?}"))
            .collect(),
        options: format!("{:?} {:?}", h.options(), h.collision_settings()),
    }
}

type Call = Box<dyn Fn(&mut Hand) -> Result<(), HandError>>;

/// The hand's collision settings with another sphere spacing.
fn spacing(h: &Hand, sphere_spacing: f32) -> Settings {
    Settings {
        sphere_spacing,
        ..h.collision_settings()
    }
}

fn call(f: impl Fn(&mut Hand) -> Result<(), HandError> + 'static) -> Call {
    Box::new(f)
}

/// Runs every row on a fresh copy of the subject: each must fail with a
/// message holding all its phrases and change nothing.
fn check_calls(rows: Vec<(&str, &[&str], Call)>) {
    let base = subject();
    let mut failures = Vec::new();
    for (what, phrases, f) in rows {
        let mut h = base.clone();
        let before = seen(&mut h);
        match f(&mut h) {
            Ok(()) => failures.push(format!("{what}: accepted")),
            Err(e) => {
                let m = e.to_string();
                if let Some(p) = phrases.iter().find(|p| !m.contains(*p)) {
                    failures.push(format!("{what}: {m:?} does not say {p:?}"));
                }
                if seen(&mut h) != before {
                    failures.push(format!("{what}: refused ({m}) but the hand changed"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn bad_angles_and_names_are_refused_and_change_nothing() {
    let mut whole = subject().angles().to_owned();
    whole[7] = f32::NAN;
    check_calls(vec![
        (
            "a NaN angle",
            &["not a finite number", "NaN", "index.mcp.flex"],
            call(|h| h.set_angle("index.mcp.flex", f32::NAN).map(drop)),
        ),
        (
            "an infinite angle",
            &["not a finite number", "inf", "thumb.cmc.abd"],
            call(|h| h.set_angle("thumb.cmc.abd", f32::INFINITY).map(drop)),
        ),
        (
            "a minus infinite angle",
            &["not a finite number", "-inf"],
            call(|h| h.set_angle("ring.dip.flex", f32::NEG_INFINITY).map(drop)),
        ),
        (
            "a NaN in a whole pose (none of it is set)",
            &["not a finite number", "index.mcp.abd"],
            call(move |h| h.set_angles(&whole)),
        ),
        (
            "a misspelt DOF",
            &["unknown DOF name \"index.mcp.flx\""],
            call(|h| h.set_angle("index.mcp.flx", 0.5).map(drop)),
        ),
        (
            "a joint the finger does not have",
            &["unknown DOF name \"index.ip.flex\""],
            call(|h| h.set_angle("index.ip.flex", 0.5).map(drop)),
        ),
        (
            "an empty DOF name",
            &["unknown DOF name \"\""],
            call(|h| h.set_angle("", 0.5).map(drop)),
        ),
        (
            "an unknown preset",
            &["unknown preset name \"fits\"", "fist"],
            call(|h| h.set_preset("fits")),
        ),
        (
            "a NaN sphere spacing",
            &["sphere spacing NaN m"],
            call(|h| h.set_collision_settings(spacing(h, f32::NAN))),
        ),
        (
            "a negative sphere spacing",
            &["sphere spacing -0.004 m"],
            call(|h| h.set_collision_settings(spacing(h, -0.004))),
        ),
        (
            "an infinite plane step",
            &["plane step inf"],
            call(|h| {
                h.set_collision_settings(Settings {
                    plane_step: f32::INFINITY,
                    ..h.collision_settings()
                })
            }),
        ),
    ]);
}

#[test]
fn huge_angles_clamp_to_the_limits() {
    // Finite but absurd values are not errors: setting clamps (the
    // convention for every DOF), and the rest of the hand is untouched.
    let mut h = subject();
    let before = h.angles().to_owned();
    let (lo, hi) = h.limits("middle.pip.flex").unwrap();
    assert_eq!(h.set_angle("middle.pip.flex", 1e30).unwrap(), hi);
    assert_eq!(h.set_angle("middle.pip.flex", -f32::MAX).unwrap(), lo);
    assert_eq!(
        h.set_angle("middle.pip.flex", f32::MIN_POSITIVE).unwrap(),
        f32::MIN_POSITIVE.clamp(lo, hi)
    );
    let i = Hand::dof_names()
        .position(|n| n == "middle.pip.flex")
        .unwrap();
    for (k, (a, b)) in before.iter().zip(h.angles()).enumerate() {
        if k != i {
            assert_eq!(a, b);
        }
    }
    h.update();
    assert!(h.positions().iter().all(|x| x.is_finite()));
}

#[test]
fn bad_strokes_and_objects_are_refused_and_change_nothing() {
    check_calls(vec![
        (
            "a stroke with NaN",
            &["not a finite number"],
            call(|h| {
                h.add_palm_line(&[0.2, 0.3, f32::NAN, 0.5], 0.004, 0.002)
                    .map(drop)
            }),
        ),
        (
            "a stroke with infinity",
            &["not a finite number"],
            call(|h| {
                h.add_palm_line(&[0.2, 0.3, 0.5, f32::INFINITY], 0.004, 0.002)
                    .map(drop)
            }),
        ),
        (
            "a stroke of one point",
            &["2"],
            call(|h| h.add_palm_line(&[0.2, 0.3], 0.004, 0.002).map(drop)),
        ),
        (
            "an odd number of coordinates",
            &["u, v pairs", "3 numbers"],
            call(|h| h.add_palm_line(&[0.2, 0.3, 0.5], 0.004, 0.002).map(drop)),
        ),
        (
            "a NaN width",
            &["width"],
            call(|h| {
                h.add_palm_line(&[0.2, 0.3, 0.5, 0.5], f32::NAN, 0.002)
                    .map(drop)
            }),
        ),
        (
            "a negative width",
            &["width"],
            call(|h| {
                h.add_palm_line(&[0.2, 0.3, 0.5, 0.5], -0.004, 0.002)
                    .map(drop)
            }),
        ),
        (
            "an infinite depth",
            &["depth"],
            call(|h| {
                h.add_palm_line(&[0.2, 0.3, 0.5, 0.5], 0.004, f32::INFINITY)
                    .map(drop)
            }),
        ),
        (
            "removing a line that is not there",
            &["77"],
            call(|h| h.remove_palm_line(77)),
        ),
        (
            "a ball with a NaN centre",
            &["not a finite number"],
            call(|h| {
                h.add_object(Shape::Sphere {
                    center: Vec3::new(0.0, f32::NAN, 0.0),
                    radius: 0.02,
                })
                .map(drop)
            }),
        ),
        (
            "a ball of negative radius",
            &["radius"],
            call(|h| {
                h.add_object(Shape::Sphere {
                    center: Vec3::ZERO,
                    radius: -0.02,
                })
                .map(drop)
            }),
        ),
        (
            "a table with a zero normal",
            &["normal"],
            call(|h| {
                h.add_object(Shape::Plane {
                    point: Vec3::ZERO,
                    normal: Vec3::ZERO,
                })
                .map(drop)
            }),
        ),
        (
            "moving an object to infinity",
            &["not a finite number"],
            call(|h| {
                let id = h.collisions().objects()[0].id;
                h.move_object(id, Vec3::splat(f32::INFINITY))
            }),
        ),
        (
            "moving an object that is not there",
            &["77"],
            call(|h| h.move_object(77, Vec3::ZERO)),
        ),
        (
            "grasping an object that is not there",
            &["77"],
            call(|h| h.grasp(77)),
        ),
        (
            "removing an object that is not there",
            &["77"],
            call(|h| h.remove_object(77)),
        ),
        (
            "landmarks with NaN",
            &["not a finite number"],
            call(|h| {
                let mut p = vec![0.01f32; 63];
                p[10] = f32::NAN;
                h.set_from_landmarks(&p, None).map(drop)
            }),
        ),
        (
            "landmarks of the wrong count",
            &["21"],
            call(|h| h.set_from_landmarks(&[0.0; 60], None).map(drop)),
        ),
    ]);
}

#[test]
fn bad_state_strings_are_refused_and_change_nothing() {
    let good = subject().encode_state();
    let n = good.len();
    let cut = |k: usize| good[..k].to_string();
    let mut rows: Vec<(&str, &[&str], Call)> = vec![];
    let mut string_row = |what: &'static str, phrases: &'static [&'static str], s: String| {
        rows.push((what, phrases, call(move |h| h.decode_state(&s))));
    };
    string_row("an empty string", &["empty"], String::new());
    string_row(
        "garbage",
        &["not a base64url character"],
        "hello world!".into(),
    );
    string_row(
        "markup",
        &["not a base64url character"],
        "<img src=x onerror=alert(1)>".into(),
    );
    string_row("truncated to one character", &["state string"], cut(1));
    string_row("truncated to half", &["state string"], cut(n / 2));
    string_row("truncated by one", &["state string"], cut(n - 1));
    string_row(
        "one character too many",
        &["stray character"],
        format!("{good}A"),
    );
    string_row(
        "four characters too many",
        &["checksum"],
        format!("{good}AAAA"),
    );
    string_row("over-long", &["limit"], "A".repeat(MAX_CHARS + 1));
    string_row("a megabyte", &["limit"], "A".repeat(1 << 20));
    string_row(
        "version 0 (older than any)",
        &["version 0", "versions 1 to"],
        raw_state::encode_raw(&[0u8; 38]),
    );
    let mut future = vec![9u8, 0];
    future.extend([0u8; 36]);
    string_row(
        "a version from the future",
        &["version 9", "versions 1 to"],
        raw_state::encode_raw(&future),
    );
    let mut sixteen = vec![1u8, 1];
    sixteen.extend([0x80u8; 36]);
    sixteen.push(16);
    for _ in 0..16 {
        sixteen.extend([100, 100, 0, 2, 0x10, 0x01, 0x00, 0x80, 0x08, 0x00]);
    }
    string_row(
        "sixteen palm lines",
        &["16 palm lines", "at most 15"],
        raw_state::encode_raw(&sixteen),
    );
    let mut flipped = good.clone().into_bytes();
    flipped[10] = if flipped[10] == b'A' { b'B' } else { b'A' };
    string_row(
        "one character changed",
        &["checksum"],
        String::from_utf8(flipped).unwrap(),
    );
    check_calls(rows);
}

// ---------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------

/// A rigged `.glb` of `mesh` with a flat skeleton of the 25 WebXR joints
/// at `joints`.
fn rig_file(mesh: &Mesh, joints: &RestJoints) -> glb::Builder {
    let skin = mesh.skin.as_ref().expect("a skinned mesh");
    let mut b = glb::Builder::new(mesh.positions.clone(), Some(mesh.indices.clone()));
    b.primitives[0].joints = Some(skin.joints.iter().map(|j| j.map(u16::from)).collect());
    b.primitives[0].weights = Some(skin.weights.clone());
    b.nodes = JointId::ALL
        .iter()
        .map(|&j| {
            let mut n = glb::Node::new(j.webxr_name(), None);
            n.translation = joints.get(j);
            n
        })
        .collect();
    b.skin_joints = Some((0..JointId::ALL.len()).collect());
    b.ibms = Some(
        JointId::ALL
            .iter()
            .map(|&j| Mat4::from_translation(-joints.get(j)))
            .collect(),
    );
    b
}

/// The WebXR hand as [`rig_file`] writes it, and its imported mesh.
fn webxr_file() -> (glb::Builder, Mesh, RestJoints) {
    let h = import_glb(WEBXR).unwrap();
    (rig_file(&h.mesh, &h.joints), h.mesh, h.joints)
}

fn refused(what: &str, bytes: &[u8], phrases: &[&str]) -> HandError {
    let e = match Hand::from_glb(bytes) {
        Ok(_) => panic!("{what}: accepted"),
        Err(e) => e,
    };
    let m = e.to_string();
    for p in phrases {
        assert!(m.contains(p), "{what}: {m:?} does not say {p:?}");
    }
    e
}

/// Poses every preset and checks the skin and its normals stay finite.
fn poses_finite(h: &mut Hand) {
    for p in Hand::preset_names() {
        h.set_preset(p).unwrap();
        h.update();
        assert!(h.positions().iter().all(|x| x.is_finite()), "{p}");
        assert!(h.normals().iter().all(|x| x.is_finite()), "{p}");
    }
}

#[test]
fn the_rewritten_webxr_file_is_a_hand() {
    // The baseline the file rows below break.
    let (b, mesh, _) = webxr_file();
    let mut h = Hand::from_glb(&b.build()).unwrap();
    assert_eq!(h.vertex_count(), mesh.positions.len());
    poses_finite(&mut h);
}

#[test]
fn broken_containers_are_refused() {
    let mut zip = b"PK\x03\x04".to_vec();
    zip.resize(64, 0);
    refused("a zip file", &zip, &["not a valid .glb", "wrong magic"]);
    refused("no bytes", b"", &["empty"]);
    refused(
        "a text glTF",
        br#"{"asset":{"version":"2.0"}}"#,
        &["text .gltf"],
    );
    let n = WEBXR.len();
    for at in [1, 4, 11, 12, 19, 20, 21, 100, 1000, n / 2, n - 8, n - 1] {
        let e = refused(&format!("cut at {at}"), &WEBXR[..at], &["truncated"]);
        assert!(matches!(e, HandError::InvalidGlb(_)), "{at}: {e}");
    }
    let mut v1 = WEBXR.to_vec();
    v1[4] = 1;
    refused("glTF 1 container", &v1, &["version 1"]);
}

#[test]
fn json_that_is_not_gltf_is_refused() {
    refused(
        "some other JSON",
        &glb::glb(r#"{"name":"a hand","vertices":[1,2,3]}"#, None),
        &["not glTF"],
    );
    refused("a JSON array", &glb::glb("[1,2,3]", None), &["not glTF"]);
    refused(
        "cut JSON",
        &glb::glb("{\"asset\": ", None),
        &["not valid JSON"],
    );
    refused(
        "glTF 1.0 JSON",
        &glb::glb(r#"{"asset":{"version":"1.0"}}"#, None),
        &["version \"1.0\""],
    );
}

#[test]
fn accessors_out_of_range_are_refused() {
    let (b, mesh, _) = webxr_file();
    let (json, bin) = b.to_parts();
    let n = mesh.positions.len();
    let count = format!("\"count\":{n},\"type\":\"VEC3\"");
    assert!(json.contains(&count));
    let more = json.replacen(&count, &format!("\"count\":{},\"type\":\"VEC3\"", n + 1), 1);
    refused(
        "a POSITION count past its view",
        &glb::glb(&more, Some(&bin)),
        &["accessor 0", "out of bounds"],
    );
    let huge = json.replacen(&count, "\"count\":4294967295,\"type\":\"VEC3\"", 1);
    refused(
        "a POSITION count of 2³² − 1",
        &glb::glb(&huge, Some(&bin)),
        &["too large", "4294967295 vertices"],
    );
    let offset = json.replacen(
        "{\"bufferView\":0,",
        "{\"bufferView\":0,\"byteOffset\":400000000,",
        1,
    );
    refused(
        "an accessor offset past its view",
        &glb::glb(&offset, Some(&bin)),
        &["accessor 0", "out of bounds"],
    );
    let view = json.replacen("\"byteOffset\":0,", "\"byteOffset\":90000000,", 1);
    refused(
        "a buffer view past the buffer",
        &glb::glb(&view, Some(&bin)),
        &["buffer view 0", "outside buffer 0"],
    );
    let missing = json.replacen("\"POSITION\":0", "\"POSITION\":77", 1);
    refused(
        "an accessor that does not exist",
        &glb::glb(&missing, Some(&bin)),
        &["accessor 77 does not exist"],
    );
    let mut b = b.clone();
    b.primitives[0].indices.as_mut().unwrap()[7] = n as u32 + 5;
    refused(
        "an index past the vertices",
        &b.build(),
        &[&format!("index {} is out of range", n + 5)],
    );
}

#[test]
fn non_finite_positions_are_refused() {
    for (what, x) in [
        ("NaN", f32::NAN),
        ("inf", f32::INFINITY),
        ("-inf", f32::NEG_INFINITY),
    ] {
        let (mut b, _, _) = webxr_file();
        b.primitives[0].positions[5].y = x;
        let e = refused(what, &b.build(), &["vertex 5", what]);
        assert!(matches!(e, HandError::NotFinite(_)), "{e}");
    }
}

#[test]
fn degenerate_triangles_are_posed_without_nan() {
    // A tenth of the triangles collapsed to an edge or a point, and more
    // added that are slivers of three points on a line: such a file loads
    // (real meshes have a few) and poses to finite skin and normals.
    let (mut b, mesh, _) = webxr_file();
    let idx = b.primitives[0].indices.as_mut().unwrap();
    for (k, t) in idx.chunks_exact_mut(3).enumerate() {
        match k % 20 {
            0 => t[1] = t[0],
            10 => t.fill(t[2]),
            _ => {}
        }
    }
    let prim = &mut b.primitives[0];
    let base = prim.positions.len() as u32;
    let (a, c) = (mesh.positions[0], mesh.positions[1]);
    prim.positions.extend([a, (a + c) * 0.5, c]);
    prim.indices
        .as_mut()
        .unwrap()
        .extend([base, base + 1, base + 2]);
    let w = prim.weights.as_mut().unwrap();
    w.extend([w[0], w[0], w[1]]);
    let j = prim.joints.as_mut().unwrap();
    j.extend([j[0], j[0], j[1]]);
    let mut h = Hand::from_glb(&b.build()).unwrap();
    poses_finite(&mut h);
    // Nothing but degenerate triangles: no surface to pose.
    let (mut b, _, _) = webxr_file();
    for t in b.primitives[0]
        .indices
        .as_mut()
        .unwrap()
        .chunks_exact_mut(3)
    {
        t[1] = t[0];
    }
    refused("only degenerate triangles", &b.build(), &["not a hand"]);
}

fn largest_difference(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn duplicate_triangles_change_nothing() {
    // Every triangle twice (a file that repeats its faces): the same hand.
    let (b, _, _) = webxr_file();
    let mut twice = b.clone();
    let idx = twice.primitives[0].indices.as_mut().unwrap();
    let copy = idx.clone();
    idx.extend(copy);
    let mut a = Hand::from_glb(&b.build()).unwrap();
    let mut d = Hand::from_glb(&twice.build()).unwrap();
    for p in ["fist", "pinch", "victory"] {
        a.set_preset(p).unwrap();
        d.set_preset(p).unwrap();
        a.update();
        d.update();
        let far = largest_difference(a.positions(), d.positions());
        assert!(far < 1e-5, "{p}: positions differ by {far}");
        let turn = largest_difference(a.normals(), d.normals());
        assert!(turn < 1e-4, "{p}: normals differ by {turn}");
    }
}

#[test]
fn files_without_a_usable_skin_are_refused() {
    // A mesh with no skin is no error: its skeleton is found from the mesh
    // (tests/find_skeleton.rs checks how well).
    let (mut b, _, joints) = webxr_file();
    b.skin_joints = None;
    let h = Hand::from_glb(&b.build()).expect("a mesh with no skin gets its skeleton found");
    let worst = joints
        .positions
        .iter()
        .zip(h.rig().rest_joints.positions.iter())
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0f32, f32::max);
    assert!(worst < 0.01, "a found joint is {worst} m from the rig's");
    let (mut b, _, _) = webxr_file();
    b.nodes[0].name = "root".into();
    b.nodes[16].name = "Bone.016".into();
    let e = refused(
        "a skin missing joints",
        &b.build(),
        &["missing joints", "wrist", "ring-finger-phalanx-proximal"],
    );
    assert!(matches!(e, HandError::MissingJoints(_)));
    refused(
        "no mesh at all",
        &glb::glb(r#"{"asset":{"version":"2.0"}}"#, None),
        &["no meshes"],
    );
}

#[test]
fn a_cube_is_not_a_hand() {
    // A box the hand's size, on the hand's skeleton.
    let (mut b, mesh, _) = webxr_file();
    let (lo, hi) = mesh.bounds();
    let corner = |k: usize| {
        Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let p = &mut b.primitives[0];
    p.positions = (0..8).map(corner).collect();
    p.indices = Some(vec![
        0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
        1, 3, 5, 3, 7, 5,
    ]);
    p.joints = Some(vec![[0, 0, 0, 0]; 8]);
    p.weights = Some(vec![[1.0, 0.0, 0.0, 0.0]; 8]);
    let e = refused("a cube", &b.build(), &["not a hand"]);
    assert!(matches!(e, HandError::NotAHand(_)), "{e}");
    // Without its skin, the skeleton is looked for on the mesh, and not found.
    b.skin_joints = None;
    let e = refused("a cube with no skin", &b.build(), &["not a hand"]);
    assert!(matches!(e, HandError::NotAHand(_)), "{e}");
}

/// OBJ and STL files that are broken, empty, out of range, not finite or
/// too large are refused saying so.
#[test]
fn broken_obj_and_stl_files_are_refused() {
    let obj = |text: &str, phrases: &[&str]| {
        let e = Hand::from_obj(text, None).unwrap_err().to_string();
        for p in phrases {
            assert!(e.contains(p), "OBJ {text:?}: {e:?} does not say {p:?}");
        }
    };
    obj("", &["no faces"]);
    obj("v 0 0 0\nv 1 0 0\n", &["no faces"]);
    obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", &["OBJ"]);
    obj("v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", &["finite"]);
    obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &["not a hand"]);
    obj("v a b c\nf 1 2 3\n", &["OBJ"]);
    let stl = |bytes: &[u8], phrases: &[&str]| {
        let e = Hand::from_stl(bytes, None).unwrap_err().to_string();
        for p in phrases {
            assert!(
                e.contains(p),
                "STL of {} bytes: {e:?} does not say {p:?}",
                bytes.len()
            );
        }
    };
    stl(&[], &["STL"]);
    stl(
        b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n",
        &["STL"],
    );
    // A binary header that claims a billion triangles.
    let mut huge = vec![0u8; 84];
    huge[80..84].copy_from_slice(&1_000_000_000u32.to_le_bytes());
    stl(&huge, &["too large"]);
    // Claims two triangles, holds one.
    let mut short = vec![0u8; 84 + 50];
    short[80..84].copy_from_slice(&2u32.to_le_bytes());
    stl(&short, &["STL"]);
    // One triangle, with an infinite corner.
    let mut inf = vec![0u8; 84 + 50];
    inf[80..84].copy_from_slice(&1u32.to_le_bytes());
    inf[84 + 12..84 + 16].copy_from_slice(&f32::INFINITY.to_le_bytes());
    let e = Hand::from_stl(&inf, None).unwrap_err();
    assert!(
        matches!(
            e,
            HandError::NotFinite(_) | HandError::NotAHand(_) | HandError::InvalidArgument(_)
        ),
        "{e}"
    );
}

#[test]
fn a_million_vertices_are_refused_over_the_documented_limit() {
    // Refused from the accessor counts, before anything is read or bound.
    let (mut b, mesh, _) = webxr_file();
    let n = 1_000_000;
    let m = mesh.positions.len();
    let p = &mut b.primitives[0];
    p.positions = (0..n).map(|i| mesh.positions[i % m]).collect();
    p.joints = Some((0..n).map(|i| p.joints.as_ref().unwrap()[i % m]).collect());
    p.weights = Some((0..n).map(|i| p.weights.as_ref().unwrap()[i % m]).collect());
    let e = refused(
        "a million vertices",
        &b.build(),
        &[
            "too large",
            "1000000 vertices",
            &format!("at most {MAX_VERTICES}"),
        ],
    );
    assert!(matches!(e, HandError::TooLarge(_)));
    // Few vertices but too many triangles.
    let (mut b, _, _) = webxr_file();
    let idx = b.primitives[0].indices.as_mut().unwrap();
    let tri = idx[..3].to_vec();
    while idx.len() / 3 <= MAX_TRIANGLES {
        idx.extend_from_slice(&tri);
    }
    refused(
        "too many triangles",
        &b.build(),
        &[
            "too large",
            "triangles",
            &format!("at most {MAX_TRIANGLES}"),
        ],
    );
    // The same limit for a mesh handed over directly.
    let h = import_glb(WEBXR).unwrap();
    let mut big = h.mesh.clone();
    big.positions = (0..MAX_VERTICES + 1)
        .map(|i| h.mesh.positions[i % m])
        .collect();
    big.skin = None;
    big.uvs = None;
    let e = Hand::from_rig(big, h.joints, None).unwrap_err();
    assert!(e.to_string().contains("at most 300000"), "{e}");
}

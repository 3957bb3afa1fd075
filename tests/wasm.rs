//! The JS API, exercised inside wasm under Node (`wasm-pack test --node`).
#![cfg(target_arch = "wasm32")]

use sweephand::api_for_tests::JsHand;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

fn opts(side: &str, resolution: f64) -> JsValue {
    let o = js_sys::Object::new();
    js_sys::Reflect::set(&o, &"side".into(), &side.into()).unwrap();
    js_sys::Reflect::set(&o, &"resolution".into(), &resolution.into()).unwrap();
    o.into()
}

fn bytes(b: &[u8]) -> JsValue {
    js_sys::Uint8Array::from(b).into()
}

fn message(e: wasm_bindgen::JsError) -> String {
    let v: JsValue = e.into();
    js_sys::Reflect::get(&v, &"message".into())
        .unwrap()
        .as_string()
        .unwrap()
}

#[wasm_bindgen_test]
fn default_hand_has_views_of_the_right_sizes() {
    let h = JsHand::default_hand(None).unwrap();
    let n = h.vertex_count();
    assert!((5000..10000).contains(&n), "{n}");
    assert_eq!(h.positions().length() as usize, 3 * n);
    assert_eq!(h.normals().length() as usize, 3 * n);
    assert_eq!(h.indices().length() as usize, 3 * h.triangle_count());
    assert_eq!(h.joint_positions().length(), 75);
    assert_eq!(h.side(), "right");
}

#[wasm_bindgen_test]
fn left_hand_and_resolution_options() {
    let h = JsHand::default_hand(Some(opts("left", 3000.0).into())).unwrap();
    assert_eq!(h.side(), "left");
    assert!((2000..4000).contains(&h.vertex_count()));
    let e = message(
        JsHand::default_hand(Some(opts("middle", 3000.0).into()))
            .err()
            .unwrap(),
    );
    assert!(e.contains("side"), "{e}");
    let e = message(
        JsHand::default_hand(Some(opts("left", 10.0).into()))
            .err()
            .unwrap(),
    );
    assert!(e.contains("resolution"), "{e}");
}

#[wasm_bindgen_test]
fn rest_preset_gives_back_the_webxr_mesh() {
    let mut h = JsHand::from_glb(bytes(WEBXR), None).unwrap();
    assert_eq!(h.vertex_count(), 1360);
    let rest = h.positions().to_vec();
    h.set_preset("fist".into()).unwrap();
    h.update();
    let fist = h.positions().to_vec();
    let moved = rest
        .iter()
        .zip(&fist)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(moved > 0.02, "fist moved the skin only {moved} m");
    h.set_preset("rest".into()).unwrap();
    h.update();
    let back = h.positions().to_vec();
    let err = rest
        .iter()
        .zip(&back)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(err <= 1e-4, "rest error {err} m");
}

#[wasm_bindgen_test]
fn angles_clamp_and_bad_values_leave_the_hand_unchanged() {
    let mut h = JsHand::default_hand(Some(opts("right", 2000.0).into())).unwrap();
    let lim = h.limits("index.pip.flex".into()).unwrap().to_vec();
    assert_eq!(h.set_angle("index.pip.flex".into(), 9.0).unwrap(), lim[1]);
    let before = h.angle("index.pip.flex".into()).unwrap();
    let e = message(
        h.set_angle("index.pip.flex".into(), f64::NAN)
            .err()
            .unwrap(),
    );
    assert!(e.contains("finite"), "{e}");
    assert_eq!(h.angle("index.pip.flex".into()).unwrap(), before);
    let e = message(h.set_angle("index.pop.flex".into(), 0.1).err().unwrap());
    assert!(e.contains("index.pop.flex"), "{e}");
    let e = message(h.set_preset("karate".into()).err().unwrap());
    assert!(e.contains("karate"), "{e}");
    assert_eq!(h.dof_names().length(), 24);
    assert_eq!(h.preset_names().length(), 9);
}

#[wasm_bindgen_test]
fn broken_glb_is_a_clear_error() {
    let e = message(JsHand::from_glb(bytes(&[1, 2, 3]), None).err().unwrap());
    assert!(e.contains("glb"), "{e}");
    let e = message(
        JsHand::from_glb(bytes(&WEBXR[..WEBXR.len() / 2]), None)
            .err()
            .unwrap(),
    );
    assert!(e.contains("glb") || e.contains("truncated"), "{e}");
}

#[wasm_bindgen_test]
fn contacts_objects_and_options_inside_wasm() {
    let mut h = JsHand::default_hand(Some(opts("left", 3000.0).into())).unwrap();
    h.set_preset("pinch".into()).unwrap();
    h.update();
    let c = h.contacts().to_vec();
    assert!(!c.is_empty() && c.len() % 9 == 0, "{} numbers", c.len());
    let thumb_index = c
        .chunks(9)
        .any(|k| (k[7] as u32, k[8] as u32) == (0, 1) || (k[7] as u32, k[8] as u32) == (1, 0));
    assert!(thumb_index, "no thumb–index contact at pinch");
    assert_eq!(JsHand::part_name(5.0.into()).unwrap(), "palm");
    assert_eq!(JsHand::part_name(9.0.into()).unwrap(), "object:3");
    for bad in [-1.0, 1.5, 6.0, f64::NAN] {
        assert!(JsHand::part_name(bad.into()).is_err(), "{bad}");
    }
    assert!(JsHand::part_name(JsValue::NULL).is_err());
    let v3 = |a: [f32; 3]| JsValue::from(js_sys::Float32Array::from(&a[..]));
    let e = message(h.add_sphere(v3([f32::NAN, 0.0, 0.0]), 0.03).unwrap_err());
    assert!(e.contains("not a finite number"), "{e}");
    let id = h.add_sphere(v3([0.0, 0.0, 0.0]), 0.03).unwrap();
    h.move_object(f64::from(id), v3([1.0, 1.0, 1.0])).unwrap();
    h.remove_object(f64::from(id)).unwrap();
    let e = message(h.remove_object(f64::from(id)).unwrap_err());
    assert!(e.contains(&format!("no object has id {id}")), "{e}");
    h.set_option("resolveCollisions".into(), JsValue::FALSE)
        .unwrap();
    assert_eq!(h.get_option("resolveCollisions".into()).unwrap(), 0.0);
    // A number where a name belongs is an error, not a trap.
    let e = message(h.set_preset(JsValue::from_f64(42.0)).unwrap_err());
    assert!(
        e.contains("the preset name must be a string, not number"),
        "{e}"
    );
}

/// The skeleton found from the WebXR hand's mesh alone, in wasm: the
/// joints lie near the rig's and the hand poses.
#[wasm_bindgen_test]
fn a_plain_mesh_gets_its_skeleton_found() {
    let rigged = JsHand::from_glb(bytes(WEBXR), None).unwrap();
    let positions = js_sys::Float32Array::from(rigged.positions().to_vec().as_slice());
    let indices = js_sys::Uint32Array::from(rigged.indices().to_vec().as_slice());
    let mut h = JsHand::from_mesh(positions.into(), indices.into(), None).unwrap();
    assert_eq!(h.side(), "right");
    let (a, b) = (
        rigged.joint_positions().to_vec(),
        h.joint_positions().to_vec(),
    );
    let worst = a
        .chunks_exact(3)
        .zip(b.chunks_exact(3))
        .map(|(p, q)| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        })
        .fold(0.0f32, f32::max);
    assert!(worst < 0.01, "a found joint is {worst} m from the rig's");
    h.set_preset("fist".into()).unwrap();
    h.update();
    assert!(h.positions().to_vec().iter().all(|x| x.is_finite()));
    let e = message(
        JsHand::from_mesh(
            js_sys::Float32Array::new_with_length(9).into(),
            js_sys::Uint32Array::from(&[0u32, 1, 2][..]).into(),
            None,
        )
        .err()
        .unwrap(),
    );
    assert!(e.contains("not a hand"), "{e}");
}

//! glTF export read back natively: the gltf crate parses it, the posed
//! positions come back, and a skinned export is a hand sweephand can pose.

use sweephand::hand::io::gltf_import::import_glb;
use sweephand::hand::{Hand, HandError, Side};

#[test]
fn exports_read_back() {
    let mut h = Hand::default_hand(Side::Left, 3000).unwrap();
    // A curled pose is a valid bind pose.
    h.set_preset("point").unwrap();
    h.update();
    for skinned in [false, true] {
        let glb = h.to_glb(skinned);
        let doc = gltf::Gltf::from_slice(&glb).expect("a valid glb");
        assert_eq!(doc.meshes().count(), 1);
        assert_eq!(doc.skins().count(), usize::from(skinned));
        match import_glb(&glb) {
            Ok(imported) => {
                assert!(skinned);
                assert_eq!(imported.mesh.positions.len(), h.vertex_count());
                let worst = imported
                    .mesh
                    .positions
                    .iter()
                    .zip(h.deformed())
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0, f32::max);
                assert!(worst < 1e-6, "positions moved by {worst}");
            }
            Err(e) => {
                assert!(!skinned, "{e}");
                assert!(matches!(e, HandError::NoSkin(_)), "{e}");
            }
        }
    }
    // The skinned export is a hand: it binds and poses again.
    let mut again = Hand::from_glb(&h.to_glb(true)).unwrap();
    assert_eq!(again.side(), Side::Left);
    again.set_preset("fist").unwrap();
    again.update();
    assert!(again.positions().iter().all(|x| x.is_finite()));
}

#[test]
fn exports_carry_the_material() {
    // The WebXR hand's own material comes through an export and back.
    let bytes = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/webxr-generic-hand-right.glb"
    ))
    .unwrap();
    let webxr = Hand::from_glb(&bytes).unwrap();
    let m = webxr.material();
    assert_eq!(m.name, "lambert2");
    assert_eq!(m.base_color, [0.5, 0.5, 0.5, 1.0]);
    assert_eq!((m.metallic, m.roughness), (0.0, 0.552_786_4));
    for skinned in [false, true] {
        let doc = gltf::Gltf::from_slice(&webxr.to_glb(skinned)).unwrap();
        let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
        let mat = prim.material();
        assert_eq!(mat.name(), Some("lambert2"));
        let pbr = mat.pbr_metallic_roughness();
        assert_eq!(pbr.base_color_factor(), [0.5, 0.5, 0.5, 1.0]);
        assert_eq!(pbr.roughness_factor(), 0.552_786_4);
    }
    let again = Hand::from_glb(&webxr.to_glb(true)).unwrap();
    assert_eq!(again.material(), m);
    // The built-in hand exports its skin colour.
    let own = Hand::default_hand(Side::Right, 1000).unwrap();
    let doc = gltf::Gltf::from_slice(&own.to_glb(false)).unwrap();
    let mat = doc.materials().next().expect("a material");
    assert_eq!(mat.name(), Some("sweephand skin"));
    assert_eq!(
        mat.pbr_metallic_roughness().base_color_factor(),
        own.material().base_color
    );
}

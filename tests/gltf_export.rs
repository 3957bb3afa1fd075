//! glTF export read back natively: the gltf crate parses it, the posed
//! positions come back, and a skinned export is a hand sweephand can pose.

use sweephand::hand::gltf_import::import_glb;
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

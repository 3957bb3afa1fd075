//! Prints how far the `rest` pose is from the input mesh (should be ~0).
//! Run: `cargo run --release --example rest_error`.
use sweephand::hand::{Hand, Side};

fn main() {
    let webxr = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/webxr-generic-hand-right.glb"
    ))
    .expect("the WebXR hand beside the repo");
    for (name, mut h) in [
        (
            "default right",
            Hand::default_hand(Side::Right, 7500).unwrap(),
        ),
        (
            "default left",
            Hand::default_hand(Side::Left, 7500).unwrap(),
        ),
        ("webxr", Hand::from_glb(&webxr).unwrap()),
    ] {
        h.set_preset("fist").unwrap();
        h.update();
        h.set_preset("rest").unwrap();
        h.update();
        let e = h
            .deformed()
            .iter()
            .zip(&h.rest_mesh().positions)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f32::max);
        println!(
            "{name}: {} vertices, max distance from the input mesh at rest: {:.2e} m",
            h.vertex_count(),
            e
        );
    }
}

//! Prints the contacts per preset.
//! Run: `cargo run --release --example contacts [default|webxr]`.
use sweephand::hand::{Hand, Side};

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = if which == "webxr" {
        Hand::from_glb(
            &std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../shared/hands/webxr-generic-hand-right.glb"
            ))
            .expect("WebXR hand"),
        )
        .unwrap()
    } else {
        Hand::default_hand(Side::Right, 7500).unwrap()
    };
    println!("{} spheres", h.collisions().spheres().len());
    for preset in Hand::preset_names() {
        h.set_preset(preset).unwrap();
        h.update();
        let mut pairs: std::collections::BTreeMap<String, (usize, f32)> = Default::default();
        for c in h.contacts() {
            let e = pairs
                .entry(format!("{}-{}", c.a.name(), c.b.name()))
                .or_default();
            e.0 += 1;
            e.1 = e.1.max(c.depth * 1000.0);
        }
        println!(
            "{preset}: {} contacts, fold moved {}, response moved {}: {:?}",
            h.contacts().len(),
            h.folding().moved(),
            h.collisions().moved(),
            pairs
        );
    }
}

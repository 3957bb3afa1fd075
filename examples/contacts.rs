//! Prints the contacts per preset.
//! Run: `cargo run --release --example contacts [default|webxr]`.
#[path = "../tests/common/hands.rs"]
mod hands;
use sweephand::hand::Hand;

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "default".into());
    let mut h = hands::load(&which);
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
            h.pipeline().moved(),
            pairs
        );
    }
}

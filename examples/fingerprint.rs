//! A hash of the posed skin's bits at every preset and the grasp, both
//! hands, every feature on: two builds that print the same lines pose the
//! hand bit for bit alike (for changes meant to be pure speed).
//! Run: `cargo run --release --example fingerprint [-- default|webxr|default<N>]`.
#[path = "../tests/common/hands.rs"]
mod hands;

use sweephand::hand::Hand;

/// FNV-1a over the positions' bits.
fn hash(points: &[glam::Vec3]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in points {
        for c in p.to_array() {
            for b in c.to_bits().to_le_bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let which: Vec<&str> = if args.is_empty() {
        vec!["default", "webxr"]
    } else {
        args.iter().map(String::as_str).collect()
    };
    let mut poses: Vec<&str> = Hand::preset_names()[1..].to_vec();
    poses.push("grasp");
    for name in which {
        let mut h = hands::load(name);
        for pose in &poses {
            let ball = hands::pose(&mut h, pose);
            h.update();
            println!("{name:8} {pose:10} {:016x}", hash(h.deformed()));
            if let Some(id) = ball {
                h.remove_object(id).unwrap();
            }
        }
    }
}

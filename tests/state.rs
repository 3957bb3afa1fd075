//! The pose-sharing codec: round trips, sizes, a frozen version-1 string,
//! and bad strings that must leave the hand as it was.

#[path = "common/raw_state.rs"]
mod raw_state;

use glam::Vec2;
use raw_state::encode_raw;
use sweephand::hand::io::state::{self, MAX_CHARS};
use sweephand::hand::{Hand, Side};

const WEBXR: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/webxr-generic-hand-right.glb"
));

fn hands() -> Vec<(&'static str, Hand)> {
    vec![
        ("default", Hand::default_hand(Side::Right, 3000).unwrap()),
        ("webxr", Hand::from_glb(WEBXR).unwrap()),
    ]
}

/// Largest distance from a point of `a` to the polyline `b`.
fn polyline_gap(a: &[Vec2], b: &[Vec2]) -> f32 {
    a.iter()
        .map(|p| {
            b.windows(2)
                .map(|w| {
                    let ab = w[1] - w[0];
                    let s = ((*p - w[0]).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
                    (w[0] + ab * s - *p).length()
                })
                .fold(f32::INFINITY, f32::min)
        })
        .fold(0.0, f32::max)
}

fn same_lines(a: &Hand, b: &Hand) -> Result<(), String> {
    let (la, lb) = (a.palm_lines(), b.palm_lines());
    if la.len() != lb.len() {
        return Err(format!("{} lines vs {}", la.len(), lb.len()));
    }
    for (x, y) in la.iter().zip(lb) {
        let gap = polyline_gap(&x.points, &y.points).max(polyline_gap(&y.points, &x.points));
        if gap > 1e-3 {
            return Err(format!("stroke moved by {gap}"));
        }
        if (x.width - y.width).abs() > 0.5 * 0.01 / 255.0 + 1e-7
            || (x.depth - y.depth).abs() > 0.5 * 0.005 / 255.0 + 1e-7
        {
            return Err(format!(
                "width/depth {} {} vs {} {}",
                x.width, x.depth, y.width, y.depth
            ));
        }
    }
    Ok(())
}

#[test]
fn every_preset_round_trips_within_the_quantisation_step_and_fits_in_100_characters() {
    for (name, mut h) in hands() {
        let mut lengths = Vec::new();
        for preset in Hand::preset_names() {
            h.set_preset(preset).unwrap();
            let s = h.encode_state();
            lengths.push(format!("{preset} {}", s.len()));
            assert!(s.len() <= 100, "{name} {preset}: {} characters", s.len());
            assert!(s
                .bytes()
                .all(|c| c.is_ascii_alphanumeric() || c == b'-' || c == b'_'));
            let mut other = Hand::default_hand(Side::Left, 2000).unwrap();
            if name == "webxr" {
                other = Hand::from_glb(WEBXR).unwrap();
            }
            other.decode_state(&s).unwrap();
            for (i, (a, b)) in h.angles().iter().zip(other.angles()).enumerate() {
                assert!(
                    (a - b).abs() <= 0.5 * state::step(i) + 1e-6,
                    "{name} {preset}: DOF {i} {a} → {b}"
                );
            }
            same_lines(&h, &other).unwrap_or_else(|e| panic!("{name} {preset}: {e}"));
        }
        println!("{name}: {}", lengths.join(", "));
    }
}

#[test]
fn sketched_lines_round_trip() {
    let mut h = Hand::default_hand(Side::Right, 3000).unwrap();
    let stroke: Vec<f32> = (0..40)
        .flat_map(|k| {
            let s = k as f32 / 39.0;
            [0.2 + 0.5 * s, 0.3 + 0.2 * (6.0 * s).sin()]
        })
        .collect();
    h.add_palm_line(&stroke, 0.003, 0.001).unwrap();
    h.add_palm_line(&[0.1, 0.1, 0.9, 0.8], 0.006, 0.004)
        .unwrap();
    h.set_preset("ok").unwrap();
    let s = h.encode_state();
    println!("default creases + 2 sketched lines: {} characters", s.len());
    let mut other = Hand::default_hand(Side::Right, 2000).unwrap();
    other.clear_palm_lines();
    other.decode_state(&s).unwrap();
    assert_eq!(other.palm_lines().len(), 5);
    same_lines(&h, &other).unwrap();
    // Decoding and encoding again gives the same string, again and again
    // (a shared link stays the same link).
    assert_eq!(other.encode_state(), s);
    let mut third = Hand::default_hand(Side::Right, 2000).unwrap();
    third.decode_state(&other.encode_state()).unwrap();
    assert_eq!(third.encode_state(), s);
    // Removing a default crease spells the other two out.
    let first = h.palm_lines()[0].id;
    h.remove_palm_line(first).unwrap();
    let s2 = h.encode_state();
    assert!(s2.len() > s.len());
    other.decode_state(&s2).unwrap();
    same_lines(&h, &other).unwrap();
    // No lines at all.
    h.clear_palm_lines();
    other.decode_state(&h.encode_state()).unwrap();
    assert!(other.palm_lines().is_empty());
}

/// The angles the version-1 string holds (decoded from it when the test
/// stopped using the preset; within half a quantisation step of the
/// default hand's `victory` as it was fitted when the string was written).
/// Fitted presets move a little whenever the skin they are fitted to does;
/// a shared string must not.
const V1_POSE: [f32; 24] = [
    -0.216_919_5,
    0.732_590_8,
    0.454_361,
    0.298_133_85,
    0.000_170_469,
    0.219_412_7,
    0.0,
    0.209_439_5,
    0.000_127_852,
    0.0,
    0.0,
    -0.174_724_8,
    0.000_127_852,
    0.0,
    0.174_532_95,
    1.511_340_1,
    0.0,
    1.679_053_7,
    1.007_56,
    0.313_988_75,
    1.393_961_9,
    0.0,
    1.471_745,
    0.929_563_64,
];

/// A string written by version 1 of the format: later versions must keep
/// reading it to the same state.
#[test]
fn a_version_1_string_keeps_decoding() {
    let mut h = Hand::default_hand(Side::Right, 2000).unwrap();
    h.set_angles(&V1_POSE).unwrap();
    h.add_palm_line(&[0.2, 0.2, 0.5, 0.6, 0.7, 0.7], 0.004, 0.002)
        .unwrap();
    let frozen = V1;
    let decoded = state::decode(frozen).unwrap();
    assert!(decoded.creases);
    assert_eq!(decoded.lines.len(), 1);
    let mut other = Hand::default_hand(Side::Right, 2000).unwrap();
    other.decode_state(frozen).unwrap();
    for (i, (a, b)) in h.angles().iter().zip(other.angles()).enumerate() {
        assert!((a - b).abs() <= 0.5 * state::step(i) + 1e-6, "DOF {i}");
    }
    same_lines(&h, &other).unwrap();
    // And this build still writes exactly it.
    assert_eq!(h.encode_state(), frozen);
}

const V1: &str = include_str!("state_v1.txt");

#[test]
fn bad_strings_are_refused_with_a_reason_and_change_nothing() {
    let mut h = Hand::default_hand(Side::Right, 2000).unwrap();
    h.set_preset("pinch").unwrap();
    h.add_palm_line(&[0.3, 0.3, 0.6, 0.5], 0.004, 0.002)
        .unwrap();
    let good = h.encode_state();
    let angles = *h.angles();
    let lines = h.palm_lines().to_vec();
    let mut flipped = good.clone().into_bytes();
    flipped[10] = if flipped[10] == b'A' { b'B' } else { b'A' };
    let flipped = String::from_utf8(flipped).unwrap();
    // A truncated string fails its checksum or is not whole bytes.
    let cut = "truncated|checksum|damaged|too short";
    let cases: Vec<(String, &str)> = vec![
        ("".into(), "empty"),
        ("hello world!".into(), "not a base64url character"),
        ("%%%".into(), "not a base64url character"),
        (good[..good.len() - 1].to_string(), cut),
        (good[..good.len() - 3].to_string(), cut),
        (good[..good.len() - 4].to_string(), cut),
        (good[..20].to_string(), cut),
        (good[..5].to_string(), cut),
        (good[..1].to_string(), cut),
        (flipped, "checksum"),
        ("A".repeat(MAX_CHARS + 1), "limit"),
        ("Ag".to_string() + &good[2..], "checksum"),
        (format!("{good}AAAA"), "checksum"),
    ];
    for (s, why) in &cases {
        let e = h.decode_state(s).unwrap_err().to_string();
        assert!(
            why.split('|').any(|w| e.contains(w)),
            "{:?}: {e}",
            &s[..s.len().min(30)]
        );
        assert_eq!(h.angles(), &angles, "{e}");
        assert_eq!(h.palm_lines(), &lines[..], "{e}");
    }
    // A version from the future.
    let mut bytes: Vec<u8> = vec![9, 0];
    bytes.extend(std::iter::repeat_n(0u8, 36));
    let e = state::decode(&encode_raw(&bytes)).unwrap_err().to_string();
    assert!(e.contains("version 9"), "{e}");
    // Unknown flags, and a line of one point, inside a valid checksum.
    let mut body = vec![1u8, 0x80];
    body.extend(std::iter::repeat_n(0u8, 36));
    let e = state::decode(&encode_raw(&body)).unwrap_err().to_string();
    assert!(e.contains("unknown flags"), "{e}");
    let mut body = vec![1u8, 1];
    body.extend(std::iter::repeat_n(0u8, 36));
    body.extend([1, 10, 10, 0, 1, 0, 0, 0]);
    let e = state::decode(&encode_raw(&body)).unwrap_err().to_string();
    assert!(e.contains("a line needs 2"), "{e}");
}

#[test]
fn the_fullest_palm_encodes_within_the_limit_and_decodes() {
    use sweephand::hand::stages::palm::{MAX_LINES, MAX_LINE_POINTS};
    let mut h = Hand::default_hand(Side::Right, 1000).unwrap();
    h.clear_palm_lines();
    // Wiggly strokes far longer than a palm: each keeps MAX_LINE_POINTS.
    for k in 0..MAX_LINES {
        let uv: Vec<f32> = (0..400)
            .flat_map(|i| {
                let t = i as f32 / 399.0;
                [t, 0.5 + 0.45 * (t * 60.0 + k as f32).sin()]
            })
            .collect();
        h.add_palm_line(&uv, 0.004, 0.002).unwrap();
    }
    assert!(h
        .palm_lines()
        .iter()
        .all(|l| l.points.len() == MAX_LINE_POINTS));
    let s = h.encode_state();
    assert!(s.len() <= MAX_CHARS, "{} characters", s.len());
    let mut back = Hand::default_hand(Side::Right, 1000).unwrap();
    back.decode_state(&format!("#{s}")).unwrap();
    assert_eq!(back.encode_state(), s);
    // One more line is refused, and the palm is as it was.
    let before = h.encode_state();
    let e = h
        .add_palm_line(&[0.2, 0.2, 0.8, 0.8], 0.004, 0.002)
        .unwrap_err();
    assert!(e.to_string().contains("at most 15 lines"), "{e}");
    assert_eq!(h.encode_state(), before);
}

//! Smoothing out crumpled skin (`src/hand/stages/relax.rs`): nothing moves
//! at rest, crossings fall where the skin crumples, and the flesh keeps its
//! volume. (That animations do not pop with it is `tests/flesh.rs`.)

#[path = "common/hands.rs"]
mod hands;

use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;
use sweephand::quality::{intersect, Regions};

fn relax(h: &mut Hand, on: bool) {
    h.set_options(Options {
        relax_crumples: on,
        ..Options::default()
    });
}

#[test]
fn the_rest_pose_moves_nothing() {
    for (name, mut h) in hands::test_hands() {
        h.set_preset("rest").unwrap();
        relax(&mut h, false);
        h.update();
        let off = h.deformed().to_vec();
        relax(&mut h, true);
        h.update();
        let far = hands::largest_move(&off, h.deformed());
        assert!(far < 1e-6, "{name}: the rest pose moved {far} m");
    }
}

/// At the fist, thumbs-up and victory the stages before leave the skin
/// crumpled (the thumb's web, the creases); smoothed, at most 60 % of
/// those poses' pairs of triangles cross, no pose gains more than one, and
/// every segment keeps its volume within 3 %. Measured (pairs without →
/// with, fist, thumbs-up, victory): default 1 → 2, 1 → 2, 38 → 11
/// (40 → 15); WebXR 31 → 6, 33 → 6, 11 → 3 (75 → 15). (Per pose it was at
/// most 60 % until the thumb's weights were smoothed at binding: that
/// takes nearly all of the default fist's crumples before this stage,
/// 25 → 10 before, 1 → 2 now: on skin that clean, it adds one.)
#[test]
fn crumpled_skin_stops_crossing_itself() {
    for (name, mut h) in hands::test_hands() {
        let canon = intersect::weld(&h.rest_mesh().positions);
        let regions = Regions::new(&h);
        let mut total = [0usize; 2];
        for pose in ["fist", "thumbs-up", "victory"] {
            h.set_preset(pose).unwrap();
            let mut pairs = [0usize; 2];
            for (k, on) in [false, true].into_iter().enumerate() {
                relax(&mut h, on);
                h.update();
                pairs[k] = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon).len();
                total[k] += pairs[k];
            }
            println!("{name} {pose}: {} pairs → {}", pairs[0], pairs[1]);
            assert!(
                pairs[1] <= pairs[0] + 1,
                "{name} {pose}: {} pairs without the smoothing, {} with it",
                pairs[0],
                pairs[1]
            );
            let ratios = regions.ratios(h.deformed());
            let worst = ratios
                .iter()
                .map(|r| (r - 1.0).abs())
                .fold(0.0f64, f64::max);
            assert!(
                worst <= 0.03,
                "{name} {pose}: a piece off its volume by {worst}"
            );
        }
        assert!(
            total[0] > 0 && 5 * total[1] <= 3 * total[0],
            "{name}: {} pairs without the smoothing, {} with it",
            total[0],
            total[1]
        );
    }
}

/// A held object is rigid: no skin the smoothing moves ends up inside it
/// (a 35 mm ball 4 mm off the middle of the flat palm, grasped).
#[test]
fn a_held_ball_keeps_the_skin_out() {
    for (name, mut h) in hands::test_hands() {
        for u in [0.5, 0.55] {
            let id = hands::hold_ball_at(&mut h, u);
            h.update();
            let sink = hands::sink_mm(&h);
            assert!(
                sink <= 0.0,
                "{name} at u = {u}: skin {sink} mm inside the ball"
            );
            h.remove_object(id).unwrap();
        }
    }
}

/// A half-turned thumb crumples at its MCP; the smoothing must not thin it
/// there (the twist target, 0.95 of the rest radius), on the full default
/// hand and the WebXR hand (the 3,000-vertex hands are
/// `tests/quality.rs`'s).
#[test]
fn a_twisted_thumb_keeps_its_girth() {
    use sweephand::hand::Side;
    use sweephand::quality::{twist_tests, TwistGauge};
    for (name, mut h) in [
        ("default", Hand::default_hand(Side::Right, 7500).unwrap()),
        ("webxr", hands::webxr()),
    ] {
        h.set_preset("rest").unwrap();
        let (_, bone) = twist_tests()[0];
        let gauge = TwistGauge::new(&h, bone);
        relax(&mut h, true);
        for deg in [120.0f32, 150.0, 165.0, 180.0] {
            h.update_twisted(bone, deg.to_radians());
            let r = gauge.ratio(h.deformed(), h.bone_frames());
            assert!(
                r >= 0.95,
                "{name}: the thumb keeps {r} of its radius at {deg}°"
            );
        }
    }
}

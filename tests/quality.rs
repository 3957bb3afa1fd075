//! The quality metrics (`src/quality`) on a reduced pose set: checks of the
//! metrics themselves, and the results that are properties of the methods
//! (DQS keeps a twisted limb's girth where LBS collapses it). The full
//! table is `npm run evaluate` (`docs/quality.md`).

#[path = "common/hands.rs"]
mod hands;

use glam::{Quat, Vec3};
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::{Hand, Side};
use sweephand::quality::{edge_stretch, twist_tests, PalmFlesh, Regions, TwistGauge};

/// Each region's volume ratio at `fist` (deformed over rest volume), per
/// hand and method, in the order of [`Regions::new`]: thumb P1, P2; index,
/// middle, ring, little P1, P2, P3; palm; the whole hand. These are measured
/// values kept as a regression ratchet, not targets: a region may keep its
/// volume better, but may not move farther from 1 than its measured ratio
/// by more than [`RATCHET_VOLUME_MARGIN`].
#[rustfmt::skip]
const RATCHET_FIST_VOLUME: [(&str, Method, [f64; 16]); 6] = [
    ("default", Method::Sweep, [1.0001, 1.0002, 1.0004, 1.0029, 1.0026, 1.0006, 1.0008, 1.0006, 1.0002, 1.0008, 1.0008, 1.0006, 1.0014, 1.0012, 1.0003, 1.0010]),
    ("default", Method::Lbs,   [1.0147, 1.0060, 0.9900, 0.9895, 1.0008, 0.9943, 0.9865, 1.0123, 1.0191, 0.9779, 0.9942, 0.9919, 0.9790, 0.9728, 0.9694, 0.9510]),
    ("default", Method::Dqs,   [0.9947, 1.0061, 0.9958, 0.9903, 1.0100, 0.9972, 0.9801, 1.0139, 1.0061, 0.9921, 0.9920, 0.9958, 0.9796, 0.9738, 0.9793, 0.9738]),
    ("webxr",   Method::Sweep, [1.0000, 1.0000, 1.0027, 1.0014, 1.0053, 1.0057, 1.0069, 1.0043, 1.0055, 1.0058, 1.0015, 1.0034, 1.0042, 1.0024, 1.0001, 0.9998]),
    ("webxr",   Method::Lbs,   [0.9919, 0.9998, 0.8584, 1.0221, 0.9547, 0.9465, 0.8815, 0.9437, 0.9953, 0.9775, 0.9344, 0.9062, 0.9170, 0.9646, 0.9602, 0.9234]),
    ("webxr",   Method::Dqs,   [1.0064, 0.9995, 0.9307, 1.0355, 0.9730, 1.0019, 0.8943, 0.9670, 1.0249, 0.9916, 0.9403, 0.9849, 0.9269, 0.9956, 0.9661, 0.9576]),
];

/// How much farther from 1 than measured a ratio of
/// [`RATCHET_FIST_VOLUME`] may go.
const RATCHET_VOLUME_MARGIN: f64 = 0.02;

fn both() -> Vec<(&'static str, Hand)> {
    vec![
        ("default", Hand::default_hand(Side::Right, 3000).unwrap()),
        ("webxr", hands::webxr()),
    ]
}

#[test]
fn regions_are_closed_and_measure_one_at_rest_and_under_rigid_motion() {
    for (name, hand) in both() {
        let r = Regions::new(&hand);
        let names: Vec<&str> = r.regions.iter().map(|g| g.name.as_str()).collect();
        assert_eq!(names.len(), 16, "{name}: {names:?}");
        assert_eq!(names[0], "thumb.P1");
        assert_eq!(names[14], "palm");
        assert_eq!(names[15], "hand");
        for (g, v) in r.regions.iter().zip(r.rest_volumes()) {
            assert!(
                g.triangle_count() > 20,
                "{name} {}: {} triangles",
                g.name,
                g.triangle_count()
            );
            assert!(
                g.name == "hand" || g.loop_count() >= 1,
                "{name} {}: no boundary",
                g.name
            );
            assert!(
                *v > 1e-7 && v.is_finite(),
                "{name} {}: rest volume {v}",
                g.name
            );
        }
        let rest = &hand.rest_mesh().positions;
        for ratio in r.ratios(rest) {
            assert!((ratio - 1.0).abs() < 1e-9);
        }
        // Turned and moved as a whole, every region keeps its volume.
        let q = Quat::from_axis_angle(Vec3::new(0.2, 1.0, 0.4).normalize(), 2.0);
        let moved: Vec<Vec3> = rest
            .iter()
            .map(|p| q * *p + Vec3::new(0.3, -1.0, 2.0))
            .collect();
        for (g, ratio) in r.regions.iter().zip(r.ratios(&moved)) {
            assert!(
                (ratio - 1.0).abs() < 1e-4,
                "{name} {}: {ratio} after a rigid motion",
                g.name
            );
        }
        let st = edge_stretch(rest, &moved, hand.indices());
        assert!(
            (st.max - 1.0).abs() < 1e-4 && (st.min - 1.0).abs() < 1e-4,
            "{st:?}"
        );
    }
}

#[test]
fn every_method_measures_the_fist() {
    for (name, mut hand) in both() {
        let r = Regions::new(&hand);
        let flesh = PalmFlesh::new(&hand);
        assert!(
            flesh.rest_depth() > 0.005 && flesh.rest_depth() < 0.03,
            "{name}: {}",
            flesh.rest_depth()
        );
        hand.set_preset("fist").unwrap();
        for m in Method::ALL {
            hand.set_method(m);
            hand.update();
            let (_, _, row) = RATCHET_FIST_VOLUME
                .iter()
                .find(|(h, method, _)| *h == name && *method == m)
                .expect("a measured row for every hand and method");
            let ratios = r.ratios(hand.deformed());
            println!("{name} {}: fist volume ratios {ratios:.4?}", m.name());
            assert_eq!(ratios.len(), row.len(), "{name}");
            for ((g, ratio), measured) in r.regions.iter().zip(&ratios).zip(row) {
                assert!(
                    (ratio - 1.0).abs() <= (measured - 1.0).abs() + RATCHET_VOLUME_MARGIN,
                    "{name} {} {}: volume ratio {ratio:.4}, measured {measured:.4}",
                    m.name(),
                    g.name
                );
            }
            let crush = flesh.crush(hand.deformed(), hand.bone_frames());
            assert!(
                (0.0..0.02).contains(&crush),
                "{name} {}: crush {crush}",
                m.name()
            );
            // A regression ratchet for the sweeps: measured 1.14 mm (the
            // default hand at 3,000 vertices) and 0.79 mm (WebXR). The
            // target, under 1 mm, holds at the default resolution (0.77 mm,
            // docs/quality.md), not at this coarse one.
            assert!(
                m != Method::Sweep || crush < 0.0013,
                "{name} sweeps: crush {:.2} mm",
                crush * 1e3
            );
            let st = edge_stretch(&hand.rest_mesh().positions, hand.deformed(), hand.indices());
            assert!(
                st.max >= st.p99 && st.p99 >= 1.0 && st.min <= 1.0 && st.min > 0.0,
                "{st:?}"
            );
        }
    }
}

/// The target: at every preset and holding a ball, every digit segment
/// within [0.97, 1.03] of its rest volume and the whole hand within
/// [0.98, 1.02], on the right and left default hands and the WebXR hand.
#[test]
fn the_sweeps_keep_every_segments_volume() {
    let mut all = both();
    all.push((
        "default left",
        Hand::default_hand(Side::Left, 3000).unwrap(),
    ));
    for (name, mut hand) in all {
        let r = Regions::new(&hand);
        let palm = r.regions.iter().position(|g| g.name == "palm").unwrap();
        let mut poses: Vec<&str> = Hand::preset_names()[1..].to_vec();
        poses.push("grasp");
        for pose in poses {
            let ball = hands::pose(&mut hand, pose);
            hand.update();
            let ratios = r.ratios(hand.deformed());
            for (g, ratio) in r.regions[..palm].iter().zip(&ratios) {
                assert!(
                    (0.97..=1.03).contains(ratio),
                    "{name} {pose} {}: volume ratio {ratio:.4}",
                    g.name
                );
            }
            let whole = ratios[ratios.len() - 1];
            assert!(
                (0.98..=1.02).contains(&whole),
                "{name} {pose}: the hand's volume ratio {whole:.4}"
            );
            if let Some(id) = ball {
                hand.remove_object(id).unwrap();
            }
        }
    }
}

#[test]
fn sweeps_and_dqs_keep_a_twisted_limbs_girth_where_lbs_collapses() {
    for (name, mut hand) in both() {
        hand.set_preset("rest").unwrap();
        for (test, bone) in twist_tests() {
            let gauge = TwistGauge::new(&hand, bone);
            assert!(
                gauge.slice_count() >= 4,
                "{name} {test}: {} slices",
                gauge.slice_count()
            );
            let mut at = |m: Method, deg: f32| {
                hand.set_method(m);
                hand.update_twisted(bone, deg.to_radians());
                gauge.ratio(hand.deformed(), hand.bone_frames())
            };
            for m in Method::ALL {
                assert!(
                    (at(m, 0.0) - 1.0).abs() < 1e-3,
                    "{name} {test} {}: untwisted",
                    m.name()
                );
            }
            let (lbs, dqs) = (at(Method::Lbs, 180.0), at(Method::Dqs, 180.0));
            assert!(
                lbs < 0.5,
                "{name} {test}: LBS keeps {lbs} of the radius at 180°"
            );
            assert!(dqs > 0.95, "{name} {test}: DQS keeps {dqs}");
            // LBS collapses progressively.
            assert!(at(Method::Lbs, 90.0) > lbs);
            // The sweeps keep it at every angle, the half turn included
            // (the target: 0.95).
            for deg in (0..=18).map(|k| 10.0 * k as f32) {
                let sweep = at(Method::Sweep, deg);
                assert!(
                    sweep >= 0.95,
                    "{name} {test}: sweeps keep {sweep} of the radius at {deg}°"
                );
            }
        }
    }
}

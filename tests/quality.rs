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
            for (g, ratio) in r.regions.iter().zip(r.ratios(hand.deformed())) {
                assert!(
                    ratio > 0.2 && ratio < 2.0,
                    "{name} {} {}: {ratio}",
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
            let st = edge_stretch(&hand.rest_mesh().positions, hand.deformed(), hand.indices());
            assert!(
                st.max >= st.p99 && st.p99 >= 1.0 && st.min <= 1.0 && st.min > 0.0,
                "{st:?}"
            );
        }
    }
}

#[test]
fn dqs_keeps_a_twisted_limbs_girth_where_lbs_collapses() {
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
            let sweep = at(Method::Sweep, 180.0);
            assert!(
                sweep.is_finite() && sweep > lbs,
                "{name} {test}: sweeps {sweep} vs LBS {lbs}"
            );
        }
    }
}

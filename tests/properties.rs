//! Property tests (proptest): for random poses within the limits, positions
//! are finite, stay near the rest mesh, come out bit for bit the same every
//! time, and move little for a small change of angle; random call
//! sequences never panic.

// Native only: proptest is a native dev-dependency (the wasm suite runs
// tests/wasm.rs).
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/hands.rs"]
mod hands;

use std::sync::OnceLock;

use glam::Vec3;
use proptest::prelude::*;
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::pipeline::Options;
use sweephand::hand::stages::collide::Settings;
use sweephand::hand::{Hand, Side};

fn base() -> &'static Hand {
    static H: OnceLock<Hand> = OnceLock::new();
    H.get_or_init(|| Hand::default_hand(Side::Right, 1000).expect("default hand"))
}

/// A pose as fractions of each DOF's range, turned into angles.
fn pose_of(hand: &Hand, fractions: &[f32]) -> [f32; 24] {
    let mut p = [0.0; 24];
    for ((a, f), name) in p.iter_mut().zip(fractions).zip(Hand::dof_names()) {
        let (lo, hi) = hand.limits(name).unwrap();
        *a = lo + (hi - lo) * f;
    }
    p
}

fn posed(hand: &mut Hand, pose: &[f32; 24]) -> Vec<Vec3> {
    hand.set_angles(pose).unwrap();
    hand.update();
    hand.deformed().to_vec()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn poses_within_the_limits_give_finite_skin_near_the_rest_mesh(
        fractions in prop::collection::vec(0.0f32..=1.0, 24),
        method in 0usize..3,
    ) {
        let mut h = base().clone();
        h.set_method(Method::ALL[method]);
        let pose = pose_of(&h, &fractions);
        let p = posed(&mut h, &pose);
        let (lo, hi) = h.rest_mesh().bounds();
        let size = (hi - lo).length();
        let wrist = h.rig().hand.origin;
        for (v, q) in p.iter().enumerate() {
            prop_assert!(q.is_finite(), "vertex {v} is {q}");
            // Nothing leaves the hand's reach from the wrist.
            prop_assert!((*q - wrist).length() < 1.2 * size, "vertex {v} at {q}, {} from the wrist", (*q - wrist).length());
        }
        prop_assert!(h.normals().iter().all(|x| x.is_finite()));
    }

    #[test]
    fn the_same_pose_gives_the_same_skin_bit_for_bit(fractions in prop::collection::vec(0.0f32..=1.0, 24)) {
        let (mut a, mut b) = (base().clone(), base().clone());
        let pose = pose_of(&a, &fractions);
        // b gets there by another way: through another pose first.
        b.set_preset("fist").unwrap();
        b.update();
        let pa = posed(&mut a, &pose);
        let pb = posed(&mut b, &pose);
        prop_assert!(pa == pb, "positions differ");
        prop_assert!(a.normals() == b.normals(), "normals differ");
    }

    #[test]
    fn a_small_change_of_angle_moves_the_skin_a_little_without_the_response(
        fractions in prop::collection::vec(0.05f32..=0.95, 24),
        dof in 0usize..24,
    ) {
        let mut h = base().clone();
        h.set_options(Options { resolve_collisions: false, ..h.options() });
        nudge(&mut h, &fractions, dof)?;
    }

    /// With the collision response the skin can move fast (a thumb sunk
    /// deep in the palm is pushed out along the mean of the palm planes it
    /// overlaps, and that mean moves as planes ease in and out; the flesh
    /// bulges beside what was pushed), so here the bound is looser (4 mm;
    /// over 20,000 cases of this hand the largest move is 1.3 mm, and
    /// 2.7 mm with the thumb in the palm: `examples/continuity.rs` measures
    /// it) and continuity is checked by bisection: halving toward the
    /// larger change eight times must leave a small step, where a jump
    /// would stay as large.
    #[test]
    fn a_small_change_of_angle_moves_the_skin_continuously(
        fractions in prop::collection::vec(0.05f32..=0.95, 24),
        dof in 0usize..24,
    ) {
        let h = base().clone();
        let pose = pose_of(&h, &fractions);
        continuous(h, pose, dof)?;
    }

    /// The same with the thumb across the palm, where the response works
    /// hardest.
    #[test]
    fn a_small_change_of_angle_moves_the_skin_continuously_with_the_thumb_in_the_palm(
        thumb in prop::collection::vec(0.7f32..=0.95, 2),
        fractions in prop::collection::vec(0.05f32..=0.95, 22),
        dof in 0usize..4,
    ) {
        let h = base().clone();
        let pose = pose_of(&h, &[thumb, fractions].concat());
        continuous(h, pose, dof)?;
    }

    #[test]
    fn random_call_sequences_never_panic(ops in prop::collection::vec((0u8..10, any::<f32>(), any::<u8>()), 0..24)) {
        let mut h = base().clone();
        let names: Vec<&str> = Hand::dof_names().collect();
        for (op, x, k) in ops {
            match op {
                0 => { let _ = h.set_angle(names[k as usize % names.len()], x); }
                1 => { let _ = h.set_preset(Hand::preset_names()[k as usize % Hand::preset_names().len()]); }
                2 => { let _ = set_option(&mut h, k, x); }
                3 => h.set_method(Method::ALL[k as usize % 3]),
                4 => { let _ = h.add_palm_line(&[0.2, 0.3, x, 0.5, 0.7, 0.6], 0.004, 0.001); }
                5 => { let _ = h.remove_palm_line(u32::from(k)); }
                6 => { let _ = h.add_object(sweephand::hand::stages::collide::Shape::Sphere { center: Vec3::new(0.0, 0.06, x.clamp(-1.0, 1.0) * 0.05), radius: 0.03 }); }
                7 => { let _ = h.grasp(u32::from(k % 4)); }
                8 => { let s = h.encode_state(); h.decode_state(&s).unwrap(); }
                _ => h.update(),
            }
        }
        h.update();
        prop_assert!(h.positions().iter().all(|x| x.is_finite()));
    }
}

/// Poses the hand, nudges one DOF by 0.002 rad (about 0.1°) and checks no
/// vertex moves more than 2 mm: a vertex 0.2 m from the joint moves 0.4 mm,
/// folds may add a little, never a jump.
fn nudge(h: &mut Hand, fractions: &[f32], dof: usize) -> Result<(), TestCaseError> {
    let pose = pose_of(h, fractions);
    let p0 = posed(h, &pose);
    let mut nudged = pose;
    nudged[dof] += 0.002;
    let step = largest_move(&p0, &posed(h, &nudged));
    prop_assert!(
        step < 0.002,
        "a 0.002 rad nudge of DOF {dof} moved a vertex {step} m"
    );
    Ok(())
}

/// Nudges DOF `dof` of `pose` by 0.002 rad: no vertex may move more than
/// 4 mm, and halving toward the larger change eight times must leave less
/// than 0.1 mm (a jump stays as large however small the step).
fn continuous(mut h: Hand, pose: [f32; 24], dof: usize) -> Result<(), TestCaseError> {
    let mut at = |x: f32| {
        let mut p = pose;
        p[dof] += x;
        posed(&mut h, &p)
    };
    let (mut lo, mut hi) = (0.0f32, 0.002f32);
    let (mut a, mut b) = (at(lo), at(hi));
    let whole = largest_move(&a, &b);
    prop_assert!(
        whole < 0.004,
        "a 0.002 rad nudge of DOF {dof} moved a vertex {whole} m"
    );
    for _ in 0..8 {
        let mid = 0.5 * (lo + hi);
        let m = at(mid);
        if largest_move(&a, &m) >= largest_move(&m, &b) {
            (hi, b) = (mid, m);
        } else {
            (lo, a) = (mid, m);
        }
    }
    let step = largest_move(&a, &b);
    prop_assert!(
            step < 0.0001,
            "DOF {dof} jumps: {step} m between {lo} and {hi} rad past the pose (the whole nudge moved {whole} m)"
        );
    Ok(())
}

fn largest_move(a: &[Vec3], b: &[Vec3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0f32, f32::max)
}

/// Found by a scan of nudges with the thumb across the palm: here the
/// limit of a push rose at once by 13 mm when a sphere came within the
/// tested range of another digit's spheres (6 mm jump of one vertex for
/// 0.0000625 rad of thumb MCP flexion).
#[test]
fn the_push_limit_eases_in_with_its_overlap() {
    let pose = [
        0.129_186_75,
        0.720_097_7,
        0.595_418_3,
        0.500_664_5,
        -0.085_672_036,
        0.731_572_87,
        1.234_693_6,
        0.129_478_4,
        0.838_175_54,
        0.718_254_57,
        1.154_441_7,
        -0.006_214_976_3,
        0.349_087_63,
        0.616_020_7,
        0.088_685_91,
        0.687_424_4,
        0.021_106_526,
        0.858_270_17,
        -0.007_283_091_5,
        0.029_695_27,
        1.398_471_5,
        0.042_426_93,
        0.172_353_58,
        1.298_486_5,
    ];
    continuous(base().clone(), pose, 3).unwrap();
}

/// Found by the thumb-in-palm property: the thumb's base drawn deep
/// across the palm crumples the palm surface under it, and there a tangent
/// plane's normal swung by 50° for 0.002 rad of thumb CMC flexion, moving a
/// thumb vertex 7.4 mm. Such planes ease out of the response.
#[test]
fn a_crumpled_palm_surface_does_not_swing_the_push() {
    let fractions = [
        0.911_758_8,
        0.875_648_4,
        0.689_705_9,
        0.792_594_25,
        0.590_275_47,
        0.505_270_5,
        0.469_985_3,
        0.405_242_62,
        0.865_588_37,
        0.05,
        0.348_701_98,
        0.206_835_18,
        0.515_100_8,
        0.905_728_7,
        0.338_978_32,
        0.351_449_7,
        0.05,
        0.553_826,
        0.05,
        0.05,
        0.05,
        0.05,
        0.05,
        0.05,
    ];
    let h = base().clone();
    let pose = pose_of(&h, &fractions);
    continuous(h, pose, 0).unwrap();
    // The whole nudge now moves the skin well under the 4 mm the property
    // allows.
    let mut h = base().clone();
    let a = posed(&mut h, &pose);
    let mut nudged = pose;
    nudged[0] += 0.002;
    let step = largest_move(&a, &posed(&mut h, &nudged));
    assert!(step < 0.002, "a 0.002 rad nudge moved a vertex {step} m");
}

/// The largest move of any vertex of `h` when DOF `dof` of `pose`
/// (angles) is nudged by 0.002 rad.
fn nudged_move(h: &mut Hand, pose: [f32; 24], dof: &str) -> f32 {
    let k = Hand::dof_names().position(|n| n == dof).unwrap();
    let a = posed(h, &pose);
    let mut nudged = pose;
    nudged[k] += 0.002;
    largest_move(&a, &posed(h, &nudged))
}

/// Found by `examples/continuity.rs` on the WebXR hand: a thumb vertex
/// drawn to within 0.35 mm of the index's axis, where its angle round the
/// axis (and so the index's radius looked up there and the way out) swung
/// for the least move: 4.0 mm for 0.002 rad of index MCP flexion. The skin
/// contact eases out near the other digit's axis.
#[test]
fn skin_deep_in_another_digit_is_not_swung_round_its_axis() {
    let pose = [
        0.080_341_1,
        0.333_843_17,
        0.441_000_16,
        0.073_078_066,
        0.113_505_99,
        0.512_041_57,
        1.338_311_6,
        -0.207_603_84,
        0.414_069_15,
        0.833_667_64,
        1.278_378_2,
        -0.173_275,
        1.027_077_1,
        0.194_782_08,
        0.168_536_08,
        1.283_948_4,
        0.166_588_22,
        0.657_110_6,
        0.389_624_27,
        0.380_618_2,
        1.321_852_4,
        0.009_961_009,
        0.634_912_13,
        0.429_445_65,
    ];
    let step = nudged_move(&mut hands::webxr(), pose, "index.mcp.flex");
    assert!(step < 0.0006, "a 0.002 rad nudge moved a vertex {step} m");
}

/// Found by `examples/continuity.rs` on the default hand with the thumb
/// across the palm: a piece of flesh almost all pressed made the volume
/// solve nearly singular, and its move swung from +2 mm to −2 mm (a
/// 7.6 mm step of one vertex for 0.002 rad of thumb CMC flexion). The
/// solve is damped; the largest step here is now 1.1 mm.
#[test]
fn a_pressed_piece_of_flesh_does_not_swing_its_bulge() {
    let pose = [
        0.057_887_91,
        0.552_368_5,
        -0.038_211_927,
        -0.027_789_816,
        0.037_927_613,
        1.265_380_6,
        1.179_817,
        0.171_022_89,
        0.948_549_45,
        1.111_922_1,
        -0.262_741_15,
        0.203_950_73,
        0.957_240_4,
        0.257_779,
        0.218_496_43,
        1.000_745_3,
        0.106_685_13,
        1.313_761,
        1.302_275_5,
        0.249_826_73,
        0.114_424_59,
        0.145_716_49,
        0.618_897_5,
        0.439_128_9,
    ];
    let step = nudged_move(&mut hands::load("default"), pose, "thumb.cmc.flex");
    assert!(step < 0.0015, "a 0.002 rad nudge moved a vertex {step} m");
}

/// Found by `examples/continuity.rs` on the default hand with the thumb
/// across the palm: skin at the edge of a contact took no bulge once it
/// was pushed [`PRESSED`] (0.8 mm), while its piece gave back 2 mm, so a
/// little more push took several times as much bulge off it (4.1 mm for
/// 0.002 rad of thumb MCP flexion). A large bulge now fades out over
/// three quarters of itself in push; the largest step here is 1.0 mm.
///
/// [`PRESSED`]: sweephand::hand::stages::flesh::PRESSED
#[test]
fn skin_at_the_edge_of_a_contact_loses_its_bulge_gradually() {
    let pose = [
        -0.09088105,
        0.60857743,
        0.3643514,
        0.7249222,
        -0.0826724,
        0.39567006,
        0.7703012,
        0.14396536,
        1.0180506,
        0.16049552,
        1.3770536,
        -0.14698052,
        1.030083,
        1.2418578,
        0.12044226,
        0.5672214,
        -0.06398253,
        0.45478153,
        1.2291437,
        0.031128943,
        0.97185564,
        0.3432785,
        0.7296832,
        0.8541801,
    ];
    let step = nudged_move(&mut hands::load("default"), pose, "thumb.mcp.flex");
    assert!(step < 0.0015, "a 0.002 rad nudge moved a vertex {step} m");
}

/// One of the pipeline's options, chosen by `k`, set from `x`.
fn set_option(h: &mut Hand, k: u8, x: f32) -> Result<(), sweephand::hand::HandError> {
    let (o, s) = (h.options(), h.collision_settings());
    match k % 5 {
        0 => h.set_options(Options {
            palm_surface: x != 0.0,
            ..o
        }),
        1 => h.set_options(Options {
            fold_at_joints: x != 0.0,
            ..o
        }),
        2 => h.set_options(Options {
            resolve_collisions: x != 0.0,
            ..o
        }),
        3 => {
            return h.set_collision_settings(Settings {
                sphere_spacing: x,
                ..s
            })
        }
        _ => return h.set_collision_settings(Settings { plane_step: x, ..s }),
    }
    Ok(())
}

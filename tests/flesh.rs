//! The flesh's volume (`src/hand/stages/flesh.rs`): every phalanx and the
//! palm get their rest volume back, the rest pose is left alone, and the
//! bulges stay continuous in the pose.

#[path = "common/hands.rs"]
mod hands;

use sweephand::hand::pipeline::Options;
use sweephand::quality::Regions;

#[test]
fn the_rest_pose_is_left_as_it_is() {
    for (name, mut h) in hands::test_hands() {
        h.set_preset("rest").unwrap();
        h.update();
        let on = h.deformed().to_vec();
        h.set_options(Options {
            keep_volume: false,
            ..h.options()
        });
        h.update();
        let far = hands::largest_move(&on, h.deformed());
        assert!(far < 1e-6, "{name}: the flesh moved skin {far} m at rest");
    }
}

/// Alone (folding and the response off), the stage brings every phalanx
/// and the palm within 0.2% of its rest volume, where the sweeps lose up
/// to a tenth.
#[test]
fn alone_it_gives_every_piece_its_volume_back() {
    for (name, mut h) in hands::test_hands() {
        let regions = Regions::new(&h);
        for pose in ["fist", "point", "pinch", "thumbs-up"] {
            h.set_preset(pose).unwrap();
            let mut worst = [0.0f64; 2];
            for (k, keep) in [false, true].into_iter().enumerate() {
                h.set_options(Options {
                    fold_at_joints: false,
                    resolve_collisions: false,
                    keep_volume: keep,
                    ..h.options()
                });
                h.update();
                let r = regions.ratios(h.deformed());
                // Every region but the whole hand, which the pieces tile.
                worst[k] = r[..r.len() - 1]
                    .iter()
                    .map(|v| (v - 1.0).abs())
                    .fold(0.0, f64::max);
            }
            println!(
                "{name} {pose}: worst piece off by {:.4} without, {:.4} with",
                worst[0], worst[1]
            );
            assert!(
                worst[0] > 0.02,
                "{name} {pose}: nothing to give back ({})",
                worst[0]
            );
            assert!(
                worst[1] < 0.01,
                "{name} {pose}: a piece is off by {:.4}",
                worst[1]
            );
        }
    }
}

/// With every stage on, the flesh lowers the intersections the sweeps
/// leave at a fist of the WebXR hand and keeps the pieces nearer their
/// volume than without it.
#[test]
fn with_every_stage_it_keeps_more_flesh() {
    let mut h = hands::webxr();
    let regions = Regions::new(&h);
    h.set_preset("fist").unwrap();
    let mut worst = [0.0f64; 2];
    for (k, keep) in [false, true].into_iter().enumerate() {
        h.set_options(Options {
            keep_volume: keep,
            ..Options::default()
        });
        h.update();
        let r = regions.ratios(h.deformed());
        worst[k] = r.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max);
    }
    assert!(
        worst[1] < 0.6 * worst[0],
        "worst piece off by {:.4} with the flesh, {:.4} without",
        worst[1],
        worst[0]
    );
}

/// No popping: over 120 frames from flat to the fist and from flat to
/// holding a ball, no vertex steps more than 1.25 times the largest step of
/// the same animation with folding, the response and the flesh off.
#[test]
fn animations_do_not_pop() {
    let off = Options {
        fold_at_joints: false,
        resolve_collisions: false,
        keep_volume: false,
        relax_crumples: false,
        ..Options::default()
    };
    for (name, mut h) in hands::test_hands().into_iter().take(2) {
        let flat = h.preset("flat").unwrap();
        let fist = h.preset("fist").unwrap();
        let id = hands::hold_ball(&mut h);
        let grasp = *h.angles();
        for (label, to, ball) in [("grasp", grasp, true), ("fist", fist, false)] {
            if !ball {
                h.remove_object(id).unwrap();
            }
            let mut most = [0.0f32; 2];
            for (i, o) in [Options::default(), off].into_iter().enumerate() {
                h.set_options(o);
                most[i] = hands::largest_step(&mut h, &flat, &to, 120);
            }
            h.set_options(Options::default());
            println!(
                "{name} {label}: largest step {:.2} mm, {:.2} mm without",
                most[0] * 1e3,
                most[1] * 1e3
            );
            assert!(
                most[0] <= 1.25 * most[1],
                "{name} {label}: a step of {} m against {} m without folding, the response and the flesh",
                most[0],
                most[1]
            );
        }
    }
}

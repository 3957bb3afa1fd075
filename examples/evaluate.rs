//! The quality evaluation (`src/quality`): every method × preset × metric
//! for the default hand and the WebXR hand, and the twist tests, as JSON on
//! stdout. `npm run evaluate` turns it into `docs/quality.md`.
//!
//! Run: `cargo run --release --example evaluate [-- --quick]` (`--quick`:
//! the fist only, twists at 0°, 90° and 180°).

use std::fmt::Write;

#[path = "../tests/common/hands.rs"]
mod hands;

use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::pipeline::Options;
use sweephand::hand::Hand;
use sweephand::quality::contact::ContactGauge;
use sweephand::quality::{edge_stretch, intersect, twist_tests, PalmFlesh, Regions, TwistGauge};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    // Every preset but `rest` (where every method gives the rest mesh).
    let mut presets: Vec<&str> = if quick {
        vec!["fist"]
    } else {
        Hand::preset_names()[1..].to_vec()
    };
    // Holding a ball (tests/common/hands.rs: a 35 mm ball on the palm, grasped).
    presets.push("grasp");
    let angles: Vec<u32> = if quick {
        vec![0, 90, 180]
    } else {
        (0..=18).map(|k| k * 10).collect()
    };
    let mut out = String::from("{\"hands\":[");
    for (hi, name) in ["default", "webxr"].into_iter().enumerate() {
        let mut h = hands::load(name);
        let regions = Regions::new(&h);
        let flesh = PalmFlesh::new(&h);
        let gauge = ContactGauge::new(&regions);
        let rest = h.rest_mesh().positions.clone();
        let canon = intersect::weld(&rest);
        let names: Vec<String> = regions
            .regions
            .iter()
            .map(|r| format!("\"{}\"", r.name))
            .collect();
        let _ = write!(
            out,
            "{}{{\"name\":\"{name}\",\"vertices\":{},\"regions\":[{}],\"palmFleshMm\":{:.2},\"weightsFromFile\":{},\"methods\":[",
            if hi > 0 { "," } else { "" },
            h.vertex_count(),
            names.join(","),
            flesh.rest_depth() * 1e3,
            h.skinning().from_file()
        );
        for (mi, m) in Method::ALL.into_iter().enumerate() {
            h.set_method(m);
            let _ = write!(
                out,
                "{}{{\"method\":\"{}\",\"poses\":[",
                if mi > 0 { "," } else { "" },
                m.name()
            );
            for (pi, p) in presets.iter().enumerate() {
                let ball = hands::pose(&mut h, p);
                h.update();
                let sink = hands::sink_mm(&h);
                let ratios = regions.ratios(h.deformed());
                let pairs = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon).len();
                let st = edge_stretch(&rest, h.deformed(), h.indices());
                let crush = flesh.crush(h.deformed(), h.bone_frames());
                let list: Vec<String> = ratios.iter().map(|r| format!("{r:.4}")).collect();
                let contact = contact_json(&gauge, &h);
                let _ = write!(
                    out,
                    "{}{{\"pose\":\"{p}\",\"volume\":[{}],\"crushMm\":{:.2},\"sinkMm\":{sink:.2},\"pairs\":{pairs},\"stretch\":{:.3},\"stretchP99\":{:.3},\"shrink\":{:.3},{contact}}}",
                    if pi > 0 { "," } else { "" },
                    list.join(","),
                    crush * 1e3,
                    st.max,
                    st.p99,
                    st.min
                );
                eprintln!(
                    "{name} {} {p}: {pairs} pairs, crush {:.2} mm",
                    m.name(),
                    crush * 1e3
                );
                if let Some(id) = ball {
                    h.remove_object(id).expect("the ball");
                }
            }
            out.push_str("],\"twist\":[");
            h.set_preset("rest").expect("rest");
            for (ti, (test, bone)) in twist_tests().into_iter().enumerate() {
                let gauge = TwistGauge::new(&h, bone);
                let series: Vec<String> = angles
                    .iter()
                    .map(|&deg| {
                        h.update_twisted(bone, (deg as f32).to_radians());
                        format!("{:.4}", gauge.ratio(h.deformed(), h.bone_frames()))
                    })
                    .collect();
                let _ = write!(
                    out,
                    "{}{{\"test\":\"{test}\",\"slices\":{},\"degrees\":[{}],\"radius\":[{}]}}",
                    if ti > 0 { "," } else { "" },
                    gauge.slice_count(),
                    angles
                        .iter()
                        .map(u32::to_string)
                        .collect::<Vec<_>>()
                        .join(","),
                    series.join(",")
                );
            }
            out.push_str("]}");
        }
        // The sweeps stage by stage: what each one gains or loses.
        out.push_str("],\"stages\":[");
        h.set_method(Method::Sweep);
        for (si, (stage, options)) in hands::pipeline_stages().into_iter().enumerate() {
            h.set_options(options);
            let _ = write!(
                out,
                "{}{{\"stage\":\"{stage}\",\"poses\":[",
                if si > 0 { "," } else { "" }
            );
            for (pi, p) in presets.iter().enumerate() {
                let ball = hands::pose(&mut h, p);
                h.update();
                let ratios = regions.ratios(h.deformed());
                let pairs = intersect::intersecting_pairs(h.deformed(), h.indices(), &canon).len();
                let list: Vec<String> = ratios.iter().map(|r| format!("{r:.4}")).collect();
                let _ = write!(
                    out,
                    "{}{{\"pose\":\"{p}\",\"volume\":[{}],\"sinkMm\":{:.2},\"pairs\":{pairs},{}}}",
                    if pi > 0 { "," } else { "" },
                    list.join(","),
                    hands::sink_mm(&h),
                    contact_json(&gauge, &h)
                );
                if let Some(id) = ball {
                    h.remove_object(id).expect("the ball");
                }
            }
            out.push_str("]}");
        }
        h.set_options(Options::default());
        out.push_str("]}");
    }
    out.push_str("]}");
    println!("{out}");
}

/// `"padGapMm"`: the signed gap between the thumb's and the index's distal
/// pads (the nearer of the two ways; negative: overlap), and
/// `"objectGapsMm"`: each digit's signed gap to the first held object
/// (empty without one).
fn contact_json(gauge: &ContactGauge, h: &Hand) -> String {
    let p = h.deformed();
    let pad = gauge
        .gap_between(p, "thumb.P2", "index.P3")
        .unwrap_or(f32::NAN);
    let objects = h
        .objects()
        .first()
        .map(|o| {
            gauge
                .object_gaps(p, &o.shape)
                .iter()
                .map(|g| format!("{:.2}", g * 1e3))
                .collect::<Vec<_>>()
                .join(",")
        })
        .unwrap_or_default();
    format!("\"padGapMm\":{:.2},\"objectGapsMm\":[{objects}]", pad * 1e3)
}

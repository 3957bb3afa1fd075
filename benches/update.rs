#![allow(missing_docs)] // criterion_group! makes an undocumented function
//! Native benchmarks of one update, stage by stage and whole, on the
//! default hand at about 7,500 vertices, at a fist (every stage busy).
//! `cargo bench` (criterion). The Node/wasm table is `npm run bench`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use glam::Vec3;
use sweephand::geom::Frame;
use sweephand::hand::baseline::skinning::Method;
use sweephand::hand::model::mesh::{compute_normals, WeldMap};
use sweephand::hand::model::skeleton::{BONE_COUNT, JOINT_COUNT};
use sweephand::hand::pipeline::Options;
use sweephand::hand::stages::binding;
use sweephand::hand::stages::collide::Response;
use sweephand::hand::{Hand, Side};

fn hand_at_fist(resolution: u32) -> Hand {
    let mut h = Hand::default_hand(Side::Right, resolution).expect("default hand");
    h.set_preset("fist").unwrap();
    h.update();
    h
}

fn stages(c: &mut Criterion) {
    let h = hand_at_fist(7500);
    let rig = h.rig().clone();
    let angles = *h.angles();
    let mut frames = [Frame::IDENTITY; BONE_COUNT];
    let mut joints = [Vec3::ZERO; JOINT_COUNT];
    let mut g = c.benchmark_group("stage (default hand, 7,272 vertices, fist)");
    g.bench_function("skeleton", |b| {
        b.iter(|| rig.pose(&angles, &mut frames, &mut joints))
    });
    let mut posed = h.posed().clone();
    g.bench_function("skeleton and sweep rebuild (5 sweeps, tabulated)", |b| {
        b.iter(|| posed.pose(&rig, &angles))
    });
    let mut out = h.deformed().to_vec();
    g.bench_function("vertex reconstruction and blending (Eq. 1)", |b| {
        b.iter(|| binding::reconstruct(h.bindings(), &posed, &mut out))
    });
    let mut palm = h.palm().clone();
    g.bench_function("palm surface and palm vertices (Eq. 2, lines)", |b| {
        b.iter(|| palm.update(&posed, &mut out))
    });
    let mut folding = h.folding().clone();
    g.bench_function("folding at joints", |b| {
        b.iter_batched_ref(
            || out.clone(),
            |p| folding.apply(&posed, p),
            BatchSize::SmallInput,
        )
    });
    let mut col = h.collisions().clone();
    let mut response = Response::new(&col, out.len());
    g.bench_function("collision detection", |b| {
        b.iter(|| col.detect(&posed, &palm, Some(&mut response)))
    });
    g.bench_function("collision response", |b| {
        b.iter_batched_ref(
            || out.clone(),
            |p| response.apply(&col, p),
            BatchSize::SmallInput,
        )
    });
    let weld = WeldMap::new(&h.rest_mesh().positions);
    let mut scratch = vec![glam::Vec3A::ZERO; out.len()];
    let mut normals = vec![0.0f32; 3 * out.len()];
    g.bench_function("normals", |b| {
        b.iter(|| compute_normals(&out, h.indices(), &weld, &mut scratch, &mut normals))
    });
    g.finish();
}

fn whole(c: &mut Criterion) {
    let mut g = c.benchmark_group("update()");
    for res in [7500u32, 30000] {
        let mut h = hand_at_fist(res);
        let n = h.vertex_count();
        g.bench_function(format!("all features, {n} vertices"), |b| {
            b.iter(|| h.update())
        });
        h.set_options(Options {
            palm_surface: false,
            fold_at_joints: false,
            resolve_collisions: false,
            keep_volume: false,
            relax_crumples: false,
        });
        g.bench_function(format!("sweeps only, {n} vertices"), |b| {
            b.iter(|| h.update())
        });
        h.set_method(Method::Lbs);
        g.bench_function(format!("LBS, {n} vertices"), |b| b.iter(|| h.update()));
        h.set_method(Method::Dqs);
        g.bench_function(format!("DQS, {n} vertices"), |b| b.iter(|| h.update()));
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(40).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = stages, whole
}
criterion_main!(benches);

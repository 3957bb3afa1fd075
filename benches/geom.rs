#![allow(missing_docs)] // criterion_group! makes an undocumented function
//! Native benchmarks of the B-spline surface queries (`src/geom/surface`):
//! projection, ray casting and evaluation from a precomputed basis, on a
//! wavy 9 × 10 height field and a 6 × 7 cylinder patch. `cargo bench --bench
//! geom` (criterion).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3;
use sweephand::geom::surface::SurfaceBasis;
use sweephand::geom::{BSplineSurface, SurfaceInterpolation};

/// The surface through a row-major `rows × cols` grid from `f(r, c)`.
fn surface(rows: usize, cols: usize, f: impl Fn(usize, usize) -> Vec3) -> BSplineSurface {
    let grid: Vec<Vec3> = (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (r, c)))
        .map(|(r, c)| f(r, c))
        .collect();
    BSplineSurface::interpolate(
        &SurfaceInterpolation::chord_length(&grid, rows, cols),
        &grid,
    )
}

/// z = 0.1 sin(3x) cos(2y) on [-1, 1] × [-1, 1.2], slightly uneven in x.
fn wavy() -> BSplineSurface {
    surface(9, 10, |r, c| {
        let s = r as f32 / 8.0;
        let x = -1.0 + 2.0 * (s + 0.05 * (std::f32::consts::PI * s).sin());
        let y = -1.0 + 2.2 * c as f32 / 9.0;
        Vec3::new(x, y, 0.1 * (3.0 * x).sin() * (2.0 * y).cos())
    })
}

/// A cylinder patch of radius 1.3 and height 2 over about 109°.
fn cylinder() -> BSplineSurface {
    surface(6, 7, |r, c| {
        let th = -0.95 + 1.9 * r as f32 / 5.0;
        Vec3::new(1.3 * th.cos(), 1.3 * th.sin(), 2.0 * c as f32 / 6.0)
    })
}

/// Deterministic pseudo-random points around the surfaces.
fn points(n: usize) -> Vec<Vec3> {
    let mut state = 5u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 40) as f32) / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| Vec3::new(-1.2 + 2.4 * next(), -1.2 + 2.6 * next(), next() - 0.5))
        .collect()
}

fn queries(c: &mut Criterion) {
    let (wavy, cylinder) = (wavy(), cylinder());
    let pts = points(100);
    let mut g = c.benchmark_group("surface queries (100 each)");
    for (name, s) in [("wavy 9×10", &wavy), ("cylinder 6×7", &cylinder)] {
        g.bench_function(format!("project, {name}"), |b| {
            b.iter(|| {
                for &p in &pts {
                    black_box(s.project(black_box(p)));
                }
            })
        });
    }
    g.bench_function("raycast, wavy 9×10", |b| {
        b.iter(|| {
            for &p in &pts {
                let o = Vec3::new(p.x, p.y, 2.0);
                let dir = Vec3::new(0.1 * p.y, -0.1 * p.x, -1.0);
                black_box(wavy.raycast(black_box(o), dir));
            }
        })
    });
    g.bench_function("raycast, cylinder 6×7", |b| {
        b.iter(|| {
            for (k, &p) in pts.iter().enumerate() {
                let th = -0.8 + 1.6 * (k as f32 / pts.len() as f32);
                let o = Vec3::new(4.0 * th.cos(), 4.0 * th.sin(), 1.0 + p.z);
                let dir = Vec3::new(-th.cos(), -th.sin() + 0.3 * p.x, 0.1);
                black_box(cylinder.raycast(black_box(o), dir));
            }
        })
    });
    g.finish();
    let bases: Vec<SurfaceBasis> = (0..3000)
        .map(|k| wavy.basis_at((k % 61) as f32 / 60.0, (k / 61) as f32 / 50.0))
        .collect();
    c.bench_function("eval_basis × 3000, wavy 9×10", |b| {
        b.iter(|| {
            let mut acc = Vec3::ZERO;
            for basis in &bases {
                let (p, su, sv) = wavy.eval_basis(black_box(basis));
                acc += p + su + sv;
            }
            acc
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = queries
}
criterion_main!(benches);

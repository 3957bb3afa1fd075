//! Test surfaces shared by the surface tests: a plane, a cylinder, sphere
//! caps, a wavy height field, and assorted grids.

use core::f32::consts::{FRAC_PI_2, FRAC_PI_4};

use glam::Vec3;

use super::{BSplineSurface, SurfaceInterpolation};

/// Row-major grid from `f(r, c)`.
pub(super) fn grid(rows: usize, cols: usize, f: impl Fn(usize, usize) -> Vec3) -> Vec<Vec3> {
    (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (r, c)))
        .map(|(r, c)| f(r, c))
        .collect()
}

pub(super) fn surface(
    g: &[Vec3],
    rows: usize,
    cols: usize,
) -> (SurfaceInterpolation, BSplineSurface) {
    let interp = SurfaceInterpolation::chord_length(g, rows, cols);
    let s = BSplineSurface::interpolate(&interp, g);
    (interp, s)
}

/// Deterministic pseudo-random numbers in [0, 1).
pub(super) struct Lcg(pub(super) u64);

impl Lcg {
    pub(super) fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// `(u, v)` on an `n × n` grid of `[0, 1]²`, ends included.
pub(super) fn params_grid(n: usize) -> impl Iterator<Item = (f32, f32)> {
    (0..=n).flat_map(move |i| (0..=n).map(move |j| (i as f32 / n as f32, j as f32 / n as f32)))
}

pub(super) const PLANE_X: [f32; 6] = [0.0, 0.1, 0.35, 0.5, 0.9, 1.3];

pub(super) const PLANE_Y: [f32; 7] = [0.0, 0.2, 0.3, 0.7, 0.8, 1.1, 1.5];

pub(super) fn plane_frame() -> (Vec3, Vec3, Vec3) {
    (
        Vec3::new(0.2, -0.1, 0.5),
        Vec3::new(1.0, 0.2, 0.1),
        Vec3::new(-0.3, 1.0, 0.4),
    )
}

/// A planar patch o + a·x + b·y sampled at non-uniform x, y; with
/// chord-length parameters the surface is exactly
/// o + a·1.3·u + b·1.5·v.
pub(super) fn plane() -> (SurfaceInterpolation, BSplineSurface) {
    let (o, a, b) = plane_frame();
    let g = grid(6, 7, |r, c| o + a * PLANE_X[r] + b * PLANE_Y[c]);
    surface(&g, 6, 7)
}

pub(super) fn plane_point(u: f32, v: f32) -> Vec3 {
    let (o, a, b) = plane_frame();
    o + a * (1.3 * u) + b * (1.5 * v)
}

pub(super) const CYL_R: f32 = 1.3;

pub(super) const CYL_H: f32 = 2.0;

pub(super) const CYL_THETA0: f32 = -0.95; // about −54°

pub(super) const CYL_SPAN: f32 = 1.9; // about 109°

/// Rows along the angle, columns along the height (axis z).
pub(super) fn cylinder(rows: usize, cols: usize) -> (SurfaceInterpolation, BSplineSurface) {
    let g = grid(rows, cols, |r, c| {
        let th = CYL_THETA0 + CYL_SPAN * r as f32 / (rows - 1) as f32;
        let z = CYL_H * c as f32 / (cols - 1) as f32;
        Vec3::new(CYL_R * th.cos(), CYL_R * th.sin(), z)
    });
    surface(&g, rows, cols)
}

pub(super) fn radial(p: Vec3) -> Vec3 {
    Vec3::new(p.x, p.y, 0.0).normalize()
}

pub(super) fn cylinder_error(s: &BSplineSurface) -> f32 {
    params_grid(200)
        .map(|(u, v)| {
            let p = s.eval(u, v);
            (Vec3::new(p.x, p.y, 0.0).length() - CYL_R).abs()
        })
        .fold(0.0, f32::max)
}

pub(super) const SPH_C: Vec3 = Vec3::new(0.1, 0.2, -0.3);

pub(super) const SPH_R: f32 = 0.8;

/// A 90° × 90° cap without singularity: a cube-map face.
pub(super) fn sphere_face(n: usize) -> BSplineSurface {
    let g = grid(n, n, |r, c| {
        let x = (-FRAC_PI_4 + FRAC_PI_2 * r as f32 / (n - 1) as f32).tan();
        let y = (-FRAC_PI_4 + FRAC_PI_2 * c as f32 / (n - 1) as f32).tan();
        SPH_C + Vec3::new(x, y, 1.0).normalize() * SPH_R
    });
    surface(&g, n, n).1
}

/// A 90° × 90° latitude–longitude cap whose row 0 is the pole.
pub(super) fn sphere_pole_cap(n: usize) -> (Vec<Vec3>, SurfaceInterpolation, BSplineSurface) {
    let g = grid(n, n, |r, c| {
        let polar = FRAC_PI_2 * r as f32 / (n - 1) as f32;
        let lon = FRAC_PI_2 * c as f32 / (n - 1) as f32;
        SPH_C
            + Vec3::new(
                polar.sin() * lon.cos(),
                polar.sin() * lon.sin(),
                polar.cos(),
            ) * SPH_R
    });
    let (i, s) = surface(&g, n, n);
    (g, i, s)
}

pub(super) fn sphere_check(s: &BSplineSurface, radial_tol: f32, what: &str) {
    let cos1 = 1f32.to_radians().cos();
    for (u, v) in params_grid(60) {
        let p = s.eval(u, v);
        let e = ((p - SPH_C).length() - SPH_R).abs();
        assert!(e <= radial_tol, "{what}: radial error {e:e} at ({u}, {v})");
        let n = s.normal(u, v);
        let c = n.dot((p - SPH_C).normalize()).abs();
        assert!(c > cos1, "{what}: normal at ({u}, {v}): cos = {c}");
    }
}

pub(super) fn wave(x: f32, y: f32) -> f32 {
    0.1 * (3.0 * x).sin() * (2.0 * y).cos()
}

/// z = 0.1 sin(3x) cos(2y), 9 × 10 grid on [-1, 1] × [-1, 1.2],
/// slightly uneven spacing.
pub(super) fn wavy() -> (Vec<Vec3>, SurfaceInterpolation, BSplineSurface) {
    let g = grid(9, 10, |r, c| {
        let s = r as f32 / 8.0;
        let t = c as f32 / 9.0;
        let x = -1.0 + 2.0 * (s + 0.05 * (core::f32::consts::PI * s).sin());
        let y = -1.0 + 2.2 * t;
        Vec3::new(x, y, wave(x, y))
    });
    let (i, s) = surface(&g, 9, 10);
    (g, i, s)
}

/// Brute-force closest distance on a dense parameter grid.
pub(super) fn brute_force_distance(s: &BSplineSurface, p: Vec3, n: usize) -> f32 {
    params_grid(n)
        .map(|(u, v)| s.eval(u, v).distance(p))
        .fold(f32::INFINITY, f32::min)
}

/// Assorted grids, including low degrees and duplicated grid lines.
pub(super) fn assorted() -> Vec<(Vec<Vec3>, usize, usize)> {
    let f = |x: f32, y: f32| Vec3::new(x + 0.1 * y * y, y - 0.2 * x, (x * 2.0).sin() * y + 0.3);
    let mk = |rows: usize, cols: usize| {
        grid(rows, cols, |r, c| {
            f(r as f32 / rows as f32 * 1.7, c as f32 / cols as f32 * 1.3)
        })
    };
    let mut dup = mk(6, 5);
    // Rows 2 and 3 identical; columns 0 and 1 identical.
    for c in 0..5 {
        dup[3 * 5 + c] = dup[2 * 5 + c];
    }
    for r in 0..6 {
        dup[r * 5 + 1] = dup[r * 5];
    }
    vec![
        (mk(2, 2), 2, 2),
        (mk(3, 3), 3, 3),
        (mk(2, 6), 2, 6),
        (mk(5, 3), 5, 3),
        (mk(4, 4), 4, 4),
        (mk(9, 12), 9, 12),
        (wavy().0, 9, 10),
        (sphere_pole_cap(7).0, 7, 7),
        (dup, 6, 5),
    ]
}

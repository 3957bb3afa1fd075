//! Bicubic B-spline surfaces on `[0, 1]²` by global interpolation of a grid.
//!
//! A tensor-product surface of degrees `(p, q)` with an `m × n` control net
//! `P_{ij}` and clamped knot vectors `U`, `V` is
//!
//! ```text
//! S(u, v) = Σ_i Σ_j N_{i,p}(u) N_{j,q}(v) P_{ij}.
//! ```
//!
//! Interpolating an `m × n` grid of points `Q_{rc}` (Piegl & Tiller, *The
//! NURBS Book*, 2nd ed., §9.2.5) needs one parameter per grid row `ū_r` and
//! per grid column `v̄_c`; [`SurfaceInterpolation`] takes them as the
//! chord-length parameters averaged over all grid lines (P&T eq. 9.9) and
//! keeps one [`InterpolationMatrix`](super::InterpolationMatrix) per
//! direction. [`BSplineSurface`] then solves in two sweeps, each a set of
//! curve interpolations: first the curve through every grid row (in `v`),
//! then, across those curves, the curve through every column of their
//! control points (in `u`). Since both
//! matrices are inverted once, re-interpolating a moved grid at the same
//! parameters ([`BSplineSurface::update`]) allocates nothing.
//!
//! Evaluation uses the Cox–de Boor recurrence with derivatives (P&T A2.3);
//! [`BSplineSurface::basis_at`] precomputes the basis of a fixed `(u, v)` so
//! that `S`, `S_u`, `S_v` there are a few dot products with the moving
//! control points ([`BSplineSurface::eval_basis`]).
//!
//! The geometric queries — orthogonal projection
//! ([`BSplineSurface::project`]) and ray casting
//! ([`BSplineSurface::raycast`]) — evaluate the surface in `f64` from the
//! `f32` control points, so their Newton iterations see a smooth function
//! rather than `f32` rounding noise.
//!
//! [`SurfaceInterpolation`] and the solve live in `interp.rs`, the
//! projection and the ray cast in `query.rs`.

use glam::{DVec3, Vec3};

use super::bspline::{ders_basis_funs, find_span};

mod interp;
mod query;
#[cfg(test)]
mod testing;

pub use interp::SurfaceInterpolation;

/// Derivatives shorter than this fraction of `extent + magnitude` of the
/// control net (see [`BSplineSurface::normal`]) are treated as vanished:
/// below it, `f32` rounding of the control points dominates their direction.
const DEGENERATE_DERIVATIVE: f32 = 1e-4;

/// `|S_u × S_v| ≤ this · |S_u| |S_v|` counts as parallel derivatives.
const DEGENERATE_SINE: f32 = 1e-4;

/// Parameter offsets, tried in order, at which [`BSplineSurface::normal`]
/// re-evaluates the normal where the surface degenerates.
const NORMAL_FALLBACK_STEPS: [f32; 4] = [1e-3, 1e-2, 5e-2, 0.2];

/// The basis of a [`BSplineSurface`] at a fixed parameter `(u, v)`,
/// from [`BSplineSurface::basis_at`], for [`BSplineSurface::eval_basis`].
///
/// `span_u` is the knot span of `u` (P&T A2.1), so the non-zero basis
/// functions in `u` are `N_{span_u − p + a}`, `a = 0 … p`, with values
/// `nu[a]` and first derivatives `dnu[a]`; likewise in `v`. Entries past the
/// degree are zero. With `P` the control net,
///
/// ```text
/// S   = Σ_a Σ_b  nu[a]  nv[b] P[span_u−p+a][span_v−q+b]
/// S_u = Σ_a Σ_b dnu[a]  nv[b] P[…]
/// S_v = Σ_a Σ_b  nu[a] dnv[b] P[…]
/// ```
///
/// The basis depends only on the knots, which a surface keeps across
/// [`BSplineSurface::update`] at the same [`SurfaceInterpolation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceBasis {
    /// Knot span index of `u`, in `degree_u ..= rows − 1`.
    pub span_u: usize,
    /// Knot span index of `v`, in `degree_v ..= cols − 1`.
    pub span_v: usize,
    /// The non-zero basis functions in `u`.
    pub nu: [f32; 4],
    /// Their derivatives `d/du`.
    pub dnu: [f32; 4],
    /// The non-zero basis functions in `v`.
    pub nv: [f32; 4],
    /// Their derivatives `d/dv`.
    pub dnv: [f32; 4],
}

/// A tensor-product B-spline surface `S(u, v)` on `[0, 1]²`, of degree ≤ 3
/// in each direction, interpolating a grid of points (see
/// [`SurfaceInterpolation`]).
///
/// `u` runs across the grid rows and `v` along them;
/// `S(u_r, v_c) = grid[r * cols + c]`. Evaluation clamps `(u, v)` to
/// `[0, 1]²`. The surface is `C²` where cubic.
#[derive(Clone, Debug)]
pub struct BSplineSurface {
    rows: usize,
    cols: usize,
    degree_u: usize,
    degree_v: usize,
    knots_u: Vec<f32>,
    knots_v: Vec<f32>,
    /// Row-major `rows × cols` control net.
    control: Vec<Vec3>,
    /// Scratch: one column of the control net before / after the `u` solve.
    column_in: Vec<Vec3>,
    column_out: Vec<Vec3>,
    /// Diagonal of the control net's bounding box.
    extent: f32,
    /// Largest absolute control point coordinate.
    magnitude: f32,
}

/// Equal when the degrees, knots and control nets are (scratch ignored).
impl PartialEq for BSplineSurface {
    fn eq(&self, o: &Self) -> bool {
        self.rows == o.rows
            && self.cols == o.cols
            && self.degree_u == o.degree_u
            && self.degree_v == o.degree_v
            && self.knots_u == o.knots_u
            && self.knots_v == o.knots_v
            && self.control == o.control
    }
}

/// `S` and its derivatives up to second order, in `f64`.
#[derive(Clone, Copy, Debug, Default)]
struct Jet {
    s: DVec3,
    su: DVec3,
    sv: DVec3,
    suu: DVec3,
    suv: DVec3,
    svv: DVec3,
}

impl BSplineSurface {
    /// The point `S(u, v)`, `(u, v)` clamped to `[0, 1]²`.
    #[must_use]
    pub fn eval(&self, u: f32, v: f32) -> Vec3 {
        self.derivatives(u, v).0
    }

    /// `(S, S_u, S_v)` at `(u, v)` clamped to `[0, 1]²` (one-sided
    /// derivatives on the boundary). Identical to
    /// `eval_basis(&basis_at(u, v))`.
    #[must_use]
    pub fn derivatives(&self, u: f32, v: f32) -> (Vec3, Vec3, Vec3) {
        self.eval_basis(&self.basis_at(u, v))
    }

    /// The unit normal `S_u × S_v / |S_u × S_v|` at `(u, v)` clamped to
    /// `[0, 1]²`.
    ///
    /// Where the surface degenerates — a derivative shorter than `10⁻⁴` of
    /// the control net's bounding-box diagonal plus its largest coordinate
    /// (e.g. along the collapsed row of a pole), or `S_u`, `S_v` parallel
    /// to within `10⁻⁴` rad — the normal is taken nearby instead: at
    /// `(u ± h, v ± h)`, stepping towards the middle of the domain, for
    /// `h = 10⁻³, 10⁻², 0.05, 0.2` in turn. The orientation stays that of
    /// `S_u × S_v`. If no direction is found (the surface is a point or a
    /// curve around `(u, v)`), the zero vector is returned.
    #[must_use]
    pub fn normal(&self, u: f32, v: f32) -> Vec3 {
        let (u, v) = (clamp_param(u), clamp_param(v));
        let (_, su, sv) = self.derivatives(u, v);
        if let Some(n) = self.safe_normal(su, sv) {
            return n;
        }
        for h in NORMAL_FALLBACK_STEPS {
            let u2 = if u < 0.5 { u + h } else { u - h };
            let v2 = if v < 0.5 { v + h } else { v - h };
            let (_, su, sv) = self.derivatives(u2, v2);
            if let Some(n) = self.safe_normal(su, sv) {
                return n;
            }
        }
        Vec3::ZERO
    }

    /// `S_u × S_v` normalised, or `None` if the derivatives are too short
    /// or too parallel to give a direction (see [`Self::normal`]).
    fn safe_normal(&self, su: Vec3, sv: Vec3) -> Option<Vec3> {
        let floor = DEGENERATE_DERIVATIVE * (self.extent + self.magnitude);
        let (lu, lv) = (su.length(), sv.length());
        if !(lu > floor && lv > floor) {
            return None;
        }
        let c = su.cross(sv);
        let lc = c.length();
        (lc > DEGENERATE_SINE * lu * lv).then(|| c / lc)
    }

    /// The control net, row-major `rows × cols` (`P[i][j]` at
    /// `i * cols + j`, `i` along `u`).
    #[inline]
    #[must_use]
    pub fn control_points(&self) -> &[Vec3] {
        &self.control
    }

    /// Number of control rows (= grid rows, along `u`).
    #[inline]
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of control columns (= grid columns, along `v`).
    #[inline]
    #[must_use]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Degree in `u`: 3, or `rows − 1` for fewer than 4 rows.
    #[inline]
    #[must_use]
    pub fn degree_u(&self) -> usize {
        self.degree_u
    }

    /// Degree in `v`: 3, or `cols − 1` for fewer than 4 columns.
    #[inline]
    #[must_use]
    pub fn degree_v(&self) -> usize {
        self.degree_v
    }

    /// The clamped knot vector in `u`, `rows + degree_u + 1` values.
    #[inline]
    #[must_use]
    pub fn knots_u(&self) -> &[f32] {
        &self.knots_u
    }

    /// The clamped knot vector in `v`, `cols + degree_v + 1` values.
    #[inline]
    #[must_use]
    pub fn knots_v(&self) -> &[f32] {
        &self.knots_v
    }

    /// The basis at a fixed `(u, v)` (clamped to `[0, 1]²`): knot spans, and
    /// the `degree + 1` non-zero basis functions and their first
    /// derivatives in each direction, computed in `f64` and rounded.
    ///
    /// It depends only on the knots, so it can be computed once (e.g. per
    /// bound vertex) and reused with [`eval_basis`](Self::eval_basis) as
    /// the control points move.
    #[must_use]
    pub fn basis_at(&self, u: f32, v: f32) -> SurfaceBasis {
        let (span_u, bu) = basis_ders(&self.knots_u, self.rows, self.degree_u, f64::from(u), 1);
        let (span_v, bv) = basis_ders(&self.knots_v, self.cols, self.degree_v, f64::from(v), 1);
        SurfaceBasis {
            span_u,
            span_v,
            nu: bu[0].map(|x| x as f32),
            dnu: bu[1].map(|x| x as f32),
            nv: bv[0].map(|x| x as f32),
            dnv: bv[1].map(|x| x as f32),
        }
    }

    /// `(S, S_u, S_v)` from a precomputed basis: `2 (p+1)(q+1)` multiply-adds
    /// of `Vec3` (32 for a bicubic) plus `3 (p+1)`; allocation-free.
    ///
    /// # Panics
    ///
    /// If `b` has spans out of range for this surface (a basis from a
    /// surface with another grid size).
    #[inline]
    #[must_use]
    pub fn eval_basis(&self, b: &SurfaceBasis) -> (Vec3, Vec3, Vec3) {
        let cols = self.cols;
        let first_u = b.span_u - self.degree_u;
        let first_v = b.span_v - self.degree_v;
        let mut s = Vec3::ZERO;
        let mut su = Vec3::ZERO;
        let mut sv = Vec3::ZERO;
        if self.degree_u == 3 && self.degree_v == 3 {
            // Bicubic: fixed 4 × 4 block, unrolled.
            let start = first_u * cols + first_v;
            let block = &self.control[start..start + 3 * cols + 4];
            for a in 0..4 {
                let row = &block[a * cols..a * cols + 4];
                let c0 = row[0] * b.nv[0] + row[1] * b.nv[1] + row[2] * b.nv[2] + row[3] * b.nv[3];
                let c1 =
                    row[0] * b.dnv[0] + row[1] * b.dnv[1] + row[2] * b.dnv[2] + row[3] * b.dnv[3];
                s += c0 * b.nu[a];
                su += c0 * b.dnu[a];
                sv += c1 * b.nu[a];
            }
            return (s, su, sv);
        }
        let nv = self.degree_v + 1;
        let rows = self.control[first_u * cols..]
            .chunks_exact(cols)
            .take(self.degree_u + 1);
        for ((row, &nu), &dnu) in rows.zip(&b.nu).zip(&b.dnu) {
            let mut c0 = Vec3::ZERO;
            let mut c1 = Vec3::ZERO;
            for ((&p, &n), &dn) in row[first_v..first_v + nv].iter().zip(&b.nv).zip(&b.dnv) {
                c0 += p * n;
                c1 += p * dn;
            }
            s += c0 * nu;
            su += c0 * dnu;
            sv += c1 * nu;
        }
        (s, su, sv)
    }

    /// `S` and its derivatives up to `order` (≤ 2) at `(u, v)` clamped to
    /// `[0, 1]²`, in `f64`; higher-order fields are left zero.
    fn jet(&self, u: f64, v: f64, order: usize) -> Jet {
        let (span_u, bu) = basis_ders(&self.knots_u, self.rows, self.degree_u, u, order);
        let (span_v, bv) = basis_ders(&self.knots_v, self.cols, self.degree_v, v, order);
        let cols = self.cols;
        let first_u = span_u - self.degree_u;
        let first_v = span_v - self.degree_v;
        let nv = self.degree_v + 1;
        let mut j = Jet::default();
        let rows = self.control[first_u * cols..]
            .chunks_exact(cols)
            .take(self.degree_u + 1);
        for (a, row) in rows.enumerate() {
            let row = &row[first_v..first_v + nv];
            // c[k] = Σ_b (d^k/dv^k N_b(v)) P_ab.
            let mut c = [DVec3::ZERO; 3];
            for (b, p) in row.iter().enumerate() {
                let p = p.as_dvec3();
                for (ck, bk) in c.iter_mut().zip(&bv).take(order + 1) {
                    *ck += p * bk[b];
                }
            }
            j.s += c[0] * bu[0][a];
            if order >= 1 {
                j.su += c[0] * bu[1][a];
                j.sv += c[1] * bu[0][a];
            }
            if order >= 2 {
                j.suu += c[0] * bu[2][a];
                j.suv += c[1] * bu[1][a];
                j.svv += c[2] * bu[0][a];
            }
        }
        j
    }

    /// `extent + magnitude` of the control net, the length scale of the
    /// tolerances (at least the smallest positive normal `f64`).
    fn scale(&self) -> f64 {
        f64::from(self.extent + self.magnitude).max(f64::MIN_POSITIVE)
    }
}

/// Clamps a parameter to `[0, 1]` (NaN passes through).
#[inline]
fn clamp_param(t: f32) -> f32 {
    t.clamp(0.0, 1.0)
}

/// `f64` [`clamp_param`].
#[inline]
fn clamp_param64(t: f64) -> f64 {
    t.clamp(0.0, 1.0)
}

/// The knot span of `u` (clamped to `[0, 1]`) and the non-zero basis
/// functions and their derivatives up to `order` (≤ 2), in `f64`:
/// `ders[k][j] = d^k/du^k N_{span−p+j, p}(u)` (P&T A2.3, shared with the
/// curves in `bspline.rs`).
fn basis_ders(
    knots: &[f32],
    n: usize,
    degree: usize,
    u: f64,
    order: usize,
) -> (usize, [[f64; 4]; 3]) {
    let u = clamp_param64(u);
    let span = find_span(knots, n, degree, u);
    (span, ders_basis_funs(knots, span, u, degree, order))
}

#[cfg(test)]
mod tests {
    use super::testing::*;
    use super::*;
    use crate::geom::bspline::CubicBSpline;
    use crate::geom::testing::assert_close;

    #[test]
    fn plane_is_reproduced_everywhere() {
        let (interp, s) = plane();
        assert_eq!((s.degree_u(), s.degree_v()), (3, 3));
        for (k, &u) in interp.u_params().iter().enumerate() {
            assert!(
                (u - PLANE_X[k] / 1.3).abs() < 1e-6,
                "{:?}",
                interp.u_params()
            );
        }
        for (k, &v) in interp.v_params().iter().enumerate() {
            assert!(
                (v - PLANE_Y[k] / 1.5).abs() < 1e-6,
                "{:?}",
                interp.v_params()
            );
        }
        let (_, a, b) = plane_frame();
        let n = a.cross(b).normalize();
        for (u, v) in params_grid(40) {
            assert_close(s.eval(u, v), plane_point(u, v), 1e-5, "plane point");
            let (_, su, sv) = s.derivatives(u, v);
            assert_close(su, a * 1.3, 1e-4, "S_u");
            assert_close(sv, b * 1.5, 1e-4, "S_v");
            assert!(s.normal(u, v).dot(n) > 1.0 - 1e-6, "normal at {u}, {v}");
        }
    }

    #[test]
    fn cylinder_normals_are_radial() {
        let (_, s) = cylinder(6, 7);
        let cos1 = 1f32.to_radians().cos();
        for (u, v) in params_grid(60) {
            let n = s.normal(u, v);
            assert!((n.length() - 1.0).abs() < 1e-5);
            // S_u × S_v points outward for increasing angle × height.
            let c = n.dot(radial(s.eval(u, v)));
            assert!(c > cos1, "({u}, {v}): cos = {c}");
        }
    }

    #[test]
    fn sphere_cap_stays_on_the_sphere_with_radial_normals() {
        sphere_check(&sphere_face(7), 1e-3 * SPH_R, "cube face 7×7");
        sphere_check(&sphere_face(13), 1e-4 * SPH_R, "cube face 13×13");
        let (_, _, pole) = sphere_pole_cap(7);
        sphere_check(&pole, 1e-3 * SPH_R, "pole cap 7×7");
        // At and near the pole S_v vanishes; the normal falls back.
        let axis = Vec3::Z;
        for u in [0.0, 1e-6, 1e-5, 1e-4, 1e-3] {
            for v in [0.0, 0.3, 1.0] {
                let n = pole.normal(u, v);
                assert!((n.length() - 1.0).abs() < 1e-5);
                let ang = n.dot(axis).abs().min(1.0).acos().to_degrees();
                assert!(ang < 0.5, "pole normal at ({u}, {v}) off by {ang}°");
            }
        }
        // Projection onto the pole cap, against the exact sphere.
        for &(polar, lon) in &[(0.0f32, 0.0f32), (0.2, 0.3), (0.8, 1.2), (1.4, 0.1)] {
            let dir = Vec3::new(
                polar.sin() * lon.cos(),
                polar.sin() * lon.sin(),
                polar.cos(),
            );
            for d in [-0.3, 0.0, 0.2] {
                let (u, v, dd) = pole.project(SPH_C + dir * (SPH_R + d));
                let foot = pole.eval(u, v);
                assert!(
                    (dd.abs() - d.abs()).abs() < 2e-3,
                    "{polar}, {lon}, {d}: {dd}"
                );
                assert!((foot - SPH_C).normalize().dot(dir) > 1.0 - 1e-5);
            }
        }
    }

    #[test]
    fn eval_basis_equals_derivatives() {
        for (g, rows, cols) in assorted() {
            let (_, s) = surface(&g, rows, cols);
            for (u, v) in params_grid(37) {
                let b = s.basis_at(u, v);
                assert_eq!(s.eval_basis(&b), s.derivatives(u, v));
                assert_eq!(s.eval_basis(&b).0, s.eval(u, v));
                // And with the f64 jet used by the queries.
                let j = s.jet(f64::from(u), f64::from(v), 1);
                let (p, su, sv) = s.eval_basis(&b);
                assert_close(p, j.s.as_vec3(), 1e-5, "S vs f64");
                assert_close(
                    su,
                    j.su.as_vec3(),
                    1e-4 * j.su.length().max(1.0) as f32,
                    "S_u vs f64",
                );
                assert_close(
                    sv,
                    j.sv.as_vec3(),
                    1e-4 * j.sv.length().max(1.0) as f32,
                    "S_v vs f64",
                );
            }
        }
    }

    #[test]
    fn basis_agrees_with_the_curve_basis() {
        // The u-basis of a surface is the basis of a curve at the same
        // interpolation matrix.
        for n in [2usize, 3, 4, 5, 9, 14] {
            let params: Vec<f32> = (0..n)
                .map(|k| ((k as f32) / (n - 1) as f32).powf(1.3))
                .collect();
            let interp = SurfaceInterpolation::from_params(&params, &[0.0, 0.4, 1.0]);
            let s = BSplineSurface::interpolate(&interp, &vec![Vec3::ONE; 3 * n]);
            let curve = CubicBSpline::interpolate_with(interp.u_matrix(), &vec![Vec3::ZERO; n]);
            for i in 0..=300 {
                let t = i as f32 / 300.0;
                let (span, nb) = curve.basis(t);
                let b = s.basis_at(t, 0.3);
                assert_eq!(b.span_u, span, "n = {n}, t = {t}");
                for k in 0..4 {
                    assert!(
                        (b.nu[k] - nb[k]).abs() < 1e-6,
                        "n = {n}, t = {t}: {:?} vs {nb:?}",
                        b.nu
                    );
                }
                let sum: f32 = b.nu.iter().sum();
                let dsum: f32 = b.dnu.iter().sum();
                assert!(
                    (sum - 1.0).abs() < 1e-6 && dsum.abs() < 1e-3,
                    "{sum} {dsum}"
                );
            }
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        for (g, rows, cols) in assorted().into_iter().take(7) {
            let (_, s) = surface(&g, rows, cols);
            let h = 1e-3;
            for i in 0..=20 {
                for j in 0..=20 {
                    let u = 0.002 + 0.996 * i as f32 / 20.0;
                    let v = 0.002 + 0.996 * j as f32 / 20.0;
                    let (_, su, sv) = s.derivatives(u, v);
                    let fu = (s.eval(u + h, v) - s.eval(u - h, v)) / (2.0 * h);
                    let fv = (s.eval(u, v + h) - s.eval(u, v - h)) / (2.0 * h);
                    assert_close(fu, su, 3e-3 * su.length().max(1.0), "S_u vs FD");
                    assert_close(fv, sv, 3e-3 * sv.length().max(1.0), "S_v vs FD");
                    // Second derivatives of the f64 jet, too.
                    let (uf, vf, hf) = (f64::from(u), f64::from(v), f64::from(h));
                    let j0 = s.jet(uf, vf, 2);
                    let fuu = (s.jet(uf + hf, vf, 1).su - s.jet(uf - hf, vf, 1).su) / (2.0 * hf);
                    let fuv = (s.jet(uf, vf + hf, 1).su - s.jet(uf, vf - hf, 1).su) / (2.0 * hf);
                    let fvv = (s.jet(uf, vf + hf, 1).sv - s.jet(uf, vf - hf, 1).sv) / (2.0 * hf);
                    for (a, b) in [(fuu, j0.suu), (fuv, j0.suv), (fvv, j0.svv)] {
                        // Second derivatives of a quadratic jump across its
                        // knots, and differences carry their own error: a
                        // loose bound.
                        assert!(
                            (a - b).length() <= 2e-2 * b.length().max(1.0),
                            "{a:?} vs {b:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn eval_clamps_parameters() {
        let (_, s) = plane();
        assert_eq!(s.eval(-1.0, 0.5), s.eval(0.0, 0.5));
        assert_eq!(s.eval(0.3, 7.0), s.eval(0.3, 1.0));
        assert_eq!(s.normal(2.0, -2.0), s.normal(1.0, 0.0));
    }
}

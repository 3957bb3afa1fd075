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
//! keeps one [`InterpolationMatrix`] per direction. [`BSplineSurface`] then
//! solves in two sweeps, each a set of curve interpolations: first the curve
//! through every grid row (in `v`), then, across those curves, the curve
//! through every column of their control points (in `u`). Since both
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

use glam::{DVec3, Vec3};

use super::bspline::{ders_basis_funs, find_span, InterpolationMatrix};

/// Shortest gap between consecutive averaged parameters, as a fraction of
/// the mean gap; shorter gaps (coincident grid lines) are widened to it so
/// the parameters stay strictly increasing (as
/// [`InterpolationMatrix::chord_length`] does for curves).
const MIN_PARAM_GAP_FRACTION: f64 = 1e-3;

/// A grid line shorter than this fraction of the longest line of its
/// direction is degenerate (e.g. the row of a pole) and left out of the
/// parameter average, as P&T §9.2.5 prescribes for zero-length lines.
const DEGENERATE_LINE_FRACTION: f64 = 1e-6;

/// Derivatives shorter than this fraction of `extent + magnitude` of the
/// control net (see [`BSplineSurface::normal`]) are treated as vanished:
/// below it, `f32` rounding of the control points dominates their direction.
const DEGENERATE_DERIVATIVE: f32 = 1e-4;

/// `|S_u × S_v| ≤ this · |S_u| |S_v|` counts as parallel derivatives.
const DEGENERATE_SINE: f32 = 1e-4;

/// Parameter offsets, tried in order, at which [`BSplineSurface::normal`]
/// re-evaluates the normal where the surface degenerates.
const NORMAL_FALLBACK_STEPS: [f32; 4] = [1e-3, 1e-2, 5e-2, 0.2];

/// Coarse samples per knot span in each direction taken by
/// [`BSplineSurface::project`] before refining.
const PROJECT_SAMPLES_PER_SPAN: usize = 4;

/// Minimum number of coarse sample intervals per direction in
/// [`BSplineSurface::project`] (matters for 1–2 span surfaces).
const PROJECT_MIN_INTERVALS: usize = 12;

/// Best coarse local minima refined by Newton in
/// [`BSplineSurface::project`].
const PROJECT_MAX_STARTS: usize = 8;

/// Iteration cap of the projection Newton refinement.
const PROJECT_MAX_ITERS: usize = 60;

/// Damping increases tried per projection Newton iteration.
const PROJECT_MAX_DAMPING: usize = 24;

/// Parameter step below which the projection Newton refinement stops.
const PROJECT_PARAM_TOLERANCE: f64 = 1e-12;

/// Cells per knot span in each direction into which
/// [`BSplineSurface::raycast`] tessellates a span patch whose control hull
/// the ray meets.
const RAY_CELLS_PER_SPAN: usize = 8;

/// Iteration cap of the ray Newton refinement.
const RAY_MAX_ITERS: usize = 40;

/// Residual `|S − (o + t·dir)|`, relative to `extent + magnitude`, below
/// which a ray Newton iterate counts as a hit.
const RAY_TOLERANCE: f64 = 1e-8;

/// Barycentric slack when intersecting a ray with a cell's two triangles:
/// near misses still seed Newton, from the nearest point of the triangle's
/// plane.
const RAY_TRIANGLE_SLACK: f64 = 0.25;

/// The fixed part of interpolating an `m × n` grid of points by a
/// B-spline surface: the parameters in `u` (one per grid row) and `v` (one
/// per grid column), and the two [`InterpolationMatrix`]es built from them.
///
/// Built once from a rest grid; re-interpolating a moved grid at the same
/// parameters ([`BSplineSurface::update`]) then allocates nothing.
///
/// Grids are row-major: `grid[r * cols + c]` is the point of row `r`
/// (parameter `u_r`) and column `c` (parameter `v_c`). Each direction is
/// cubic with ≥ 4 points, and of degree `count − 1` below that (2 points: a
/// line, 3: a quadratic), as for curves.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceInterpolation {
    u: InterpolationMatrix,
    v: InterpolationMatrix,
}

impl SurfaceInterpolation {
    /// Averaged chord-length parameters of the grid (P&T §9.2.5, eq. 9.9).
    ///
    /// For `u`, every grid column `c` (a line of `rows` points) gets its
    /// normalised cumulative chord length `ū^c_r`, and `ū_r` is their mean
    /// over the columns; `v` likewise over the rows. A line shorter than
    /// `10⁻⁶` of the longest line of its direction (e.g. the collapsed row
    /// of a pole) is left out of the mean; if every line is, the parameters
    /// are uniform. Gaps between consecutive parameters below `10⁻³` of the
    /// mean gap (coincident grid lines) are widened to it, so the
    /// parameters stay strictly increasing and the surface still passes
    /// through every grid point.
    ///
    /// # Panics
    ///
    /// If `rows < 2`, `cols < 2`, or `grid.len() != rows * cols`.
    #[must_use]
    pub fn chord_length(grid: &[Vec3], rows: usize, cols: usize) -> Self {
        check_grid_shape(grid.len(), rows, cols);
        let u = averaged_chord_params(rows, cols, |line, k| grid[k * cols + line]);
        let v = averaged_chord_params(cols, rows, |line, k| grid[line * cols + k]);
        Self::from_params(&u, &v)
    }

    /// Interpolation at the given parameters: `u` has one value per grid
    /// row, `v` one per grid column.
    ///
    /// # Panics
    ///
    /// As [`InterpolationMatrix::from_params`] for either direction: fewer
    /// than 2 values, not strictly increasing, or not running from 0 to 1
    /// (within `10⁻⁴`, snapped).
    #[must_use]
    pub fn from_params(u: &[f32], v: &[f32]) -> Self {
        Self {
            u: InterpolationMatrix::from_params(u),
            v: InterpolationMatrix::from_params(v),
        }
    }

    /// Number of grid rows (points along `u`).
    #[inline]
    #[must_use]
    pub fn rows(&self) -> usize {
        self.u.len()
    }

    /// Number of grid columns (points along `v`).
    #[inline]
    #[must_use]
    pub fn cols(&self) -> usize {
        self.v.len()
    }

    /// The parameter `u_r` of each grid row, strictly increasing from 0 to 1.
    #[inline]
    #[must_use]
    pub fn u_params(&self) -> &[f32] {
        self.u.params()
    }

    /// The parameter `v_c` of each grid column, strictly increasing from 0
    /// to 1.
    #[inline]
    #[must_use]
    pub fn v_params(&self) -> &[f32] {
        self.v.params()
    }

    /// The curve interpolation matrix in `u` (across the rows).
    #[inline]
    #[must_use]
    pub fn u_matrix(&self) -> &InterpolationMatrix {
        &self.u
    }

    /// The curve interpolation matrix in `v` (along each row).
    #[inline]
    #[must_use]
    pub fn v_matrix(&self) -> &InterpolationMatrix {
        &self.v
    }
}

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
    /// The surface through `grid` (row-major, `interp.rows() × interp.cols()`)
    /// at the parameters of `interp`.
    ///
    /// It is built from curves: first the curve through each grid row (in
    /// `v`), then, across them, the curve through each column of their
    /// control points (in `u`). Both are the matrix–vector products of
    /// [`InterpolationMatrix::solve_into`].
    ///
    /// # Panics
    ///
    /// If `grid.len() != interp.rows() * interp.cols()`.
    #[must_use]
    pub fn interpolate(interp: &SurfaceInterpolation, grid: &[Vec3]) -> Self {
        let (rows, cols) = (interp.rows(), interp.cols());
        let mut s = Self {
            rows,
            cols,
            degree_u: interp.u.degree(),
            degree_v: interp.v.degree(),
            knots_u: interp.u.knots().to_vec(),
            knots_v: interp.v.knots().to_vec(),
            control: vec![Vec3::ZERO; rows * cols],
            column_in: vec![Vec3::ZERO; rows],
            column_out: vec![Vec3::ZERO; rows],
            extent: 0.0,
            magnitude: 0.0,
        };
        s.update(interp, grid);
        s
    }

    /// Re-interpolates a moved grid in place: afterwards `self` equals
    /// `BSplineSurface::interpolate(interp, grid)`. Allocates nothing.
    ///
    /// # Panics
    ///
    /// If `interp` is not of the surface's `rows × cols`, or
    /// `grid.len() != rows * cols`.
    pub fn update(&mut self, interp: &SurfaceInterpolation, grid: &[Vec3]) {
        let (rows, cols) = (self.rows, self.cols);
        assert!(
            interp.rows() == rows && interp.cols() == cols,
            "surface has a {rows} × {cols} grid, interpolation is for {} × {}",
            interp.rows(),
            interp.cols()
        );
        assert_eq!(
            grid.len(),
            rows * cols,
            "surface grid is {rows} × {cols} = {} points, got {}",
            rows * cols,
            grid.len()
        );
        // Same sizes mean the same degrees; the knots may differ if `interp`
        // has other parameters.
        self.knots_u.copy_from_slice(interp.u.knots());
        self.knots_v.copy_from_slice(interp.v.knots());

        // The curve through each grid row, in v.
        for (src, dst) in grid
            .chunks_exact(cols)
            .zip(self.control.chunks_exact_mut(cols))
        {
            interp.v.solve_into(src, dst);
        }
        // Across those curves, in u: the curve through each column of
        // their control points.
        for c in 0..cols {
            for (x, row) in self
                .column_in
                .iter_mut()
                .zip(self.control.chunks_exact(cols))
            {
                *x = row[c];
            }
            interp.u.solve_into(&self.column_in, &mut self.column_out);
            for (&x, row) in self
                .column_out
                .iter()
                .zip(self.control.chunks_exact_mut(cols))
            {
                row[c] = x;
            }
        }

        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &p in &self.control {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        self.extent = (hi - lo).length();
        self.magnitude = lo.abs().max(hi.abs()).max_element();
    }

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

    /// Orthogonal projection of `p` onto the surface: the parameters
    /// `(u, v)` ∈ `[0, 1]²` of the closest surface point, and the signed
    /// distance `d = (p − S(u, v)) · normal(u, v)` along the normal.
    ///
    /// Where the closest point is interior, `p = S(u, v) + d · normal(u, v)`
    /// and `|d|` is the distance. Where it lies on the boundary (for `p`
    /// beyond an edge), `p − S` has a tangential part too and `d` is only
    /// its normal component.
    ///
    /// Method: the squared distance `D = |S − p|²` is sampled on a grid of
    /// parameters — 4 per knot span in each direction, and at least 12
    /// intervals per direction (13 × 17 = 221 samples for a 6 × 7 cubic
    /// grid), ends included. The (up to) 8 lowest discrete local minima of
    /// the samples (each ≤ its 8 neighbours) are refined by Newton's method
    /// on `∇D/2 = [(S−p)·S_u, (S−p)·S_v] = 0`, with the full Hessian
    /// (`S_u·S_u + (S−p)·S_uu`, …), safeguarded by Levenberg damping (a
    /// step must decrease `D`, else the damping grows tenfold; the Hessian
    /// must be positive definite) and clamped to `[0, 1]²`. On the boundary
    /// a parameter whose gradient points outward is held fixed and the
    /// reduced system is solved for the other, so the iterate slides along
    /// the edge; at a corner with both held the corner is the answer. The
    /// lowest refined `D` wins. Everything runs in `f64`.
    ///
    /// A minimum narrower than the sampling (a fold thinner than a quarter
    /// of a knot span) can be missed. Meant for binding, not per frame:
    /// a few µs to tens of µs.
    #[must_use]
    pub fn project(&self, p: Vec3) -> (f32, f32, f32) {
        let pd = p.as_dvec3();
        let us = sample_params(&self.knots_u, self.rows, self.degree_u);
        let vs = sample_params(&self.knots_v, self.cols, self.degree_v);
        let basis_u: Vec<(usize, [f64; 4])> = us
            .iter()
            .map(|&u| {
                let (s, d) = basis_ders(&self.knots_u, self.rows, self.degree_u, u, 0);
                (s - self.degree_u, d[0])
            })
            .collect();
        let basis_v: Vec<(usize, [f64; 4])> = vs
            .iter()
            .map(|&v| {
                let (s, d) = basis_ders(&self.knots_v, self.cols, self.degree_v, v, 0);
                (s - self.degree_v, d[0])
            })
            .collect();

        // Sampled D, separably: for each u sample the isocurve's control
        // points q_j = Σ_a N_a(u) P_aj, then each v sample from them.
        let (nu, nv) = (us.len(), vs.len());
        let mut dist2 = Vec::with_capacity(nu * nv);
        let mut q = vec![DVec3::ZERO; self.cols];
        for (first_u, wu) in &basis_u {
            let first_u = *first_u;
            for (j, qj) in q.iter_mut().enumerate() {
                *qj = wu
                    .iter()
                    .take(self.degree_u + 1)
                    .enumerate()
                    .fold(DVec3::ZERO, |acc, (a, &w)| {
                        acc + self.control[(first_u + a) * self.cols + j].as_dvec3() * w
                    });
            }
            for (first_v, wv) in &basis_v {
                let first_v = *first_v;
                let s = q[first_v..=first_v + self.degree_v]
                    .iter()
                    .zip(wv)
                    .fold(DVec3::ZERO, |acc, (&qj, &w)| acc + qj * w);
                dist2.push((s - pd).length_squared());
            }
        }

        // The lowest discrete local minima, sorted by D.
        let mut starts = [(f64::INFINITY, 0usize); PROJECT_MAX_STARTS];
        let mut n_starts = 0;
        for a in 0..nu {
            for b in 0..nv {
                let d = dist2[a * nv + b];
                let is_min = (a.saturating_sub(1)..(a + 2).min(nu)).all(|a2| {
                    (b.saturating_sub(1)..(b + 2).min(nv)).all(|b2| d <= dist2[a2 * nv + b2])
                });
                if !is_min {
                    continue;
                }
                if n_starts < PROJECT_MAX_STARTS {
                    n_starts += 1;
                } else if d >= starts[PROJECT_MAX_STARTS - 1].0 {
                    continue;
                }
                // Insertion into the sorted prefix.
                let mut k = n_starts - 1;
                while k > 0 && starts[k - 1].0 > d {
                    starts[k] = starts[k - 1];
                    k -= 1;
                }
                starts[k] = (d, a * nv + b);
            }
        }
        if n_starts == 0 {
            // Only with a non-finite p (NaN distances): any start will do.
            n_starts = 1;
        }

        let mut best = (0.0, 0.0, f64::INFINITY);
        for &(_, idx) in &starts[..n_starts] {
            let (u, v, d2) = self.refine_projection(pd, us[idx / nv], vs[idx % nv]);
            if d2 < best.2 || best.2.is_nan() {
                best = (u, v, d2);
            }
        }
        let (u, v) = (best.0 as f32, best.1 as f32);
        let foot = self.jet(f64::from(u), f64::from(v), 0).s;
        let n = self.normal(u, v).as_dvec3();
        (u, v, (pd - foot).dot(n) as f32)
    }

    /// Safeguarded, bound-constrained Newton minimisation of `|S − p|²`
    /// from `(u, v)`; returns the final `(u, v, D)`.
    fn refine_projection(&self, p: DVec3, mut u: f64, mut v: f64) -> (f64, f64, f64) {
        let mut j = self.jet(u, v, 2);
        let mut r = j.s - p;
        let mut f = r.length_squared();
        let mut lambda = 0.0f64;
        for _ in 0..PROJECT_MAX_ITERS {
            let gu = r.dot(j.su);
            let gv = r.dot(j.sv);
            let huu = j.su.length_squared() + r.dot(j.suu);
            let huv = j.su.dot(j.sv) + r.dot(j.suv);
            let hvv = j.sv.length_squared() + r.dot(j.svv);
            // Active bounds: on the boundary with the descent direction
            // pointing out of the domain.
            let fix_u = (u <= 0.0 && gu > 0.0) || (u >= 1.0 && gu < 0.0);
            let fix_v = (v <= 0.0 && gv > 0.0) || (v >= 1.0 && gv < 0.0);
            if fix_u && fix_v {
                break;
            }
            let scale = huu.abs() + hvv.abs() + f64::MIN_POSITIVE;
            let mut moved = None;
            for _ in 0..PROJECT_MAX_DAMPING {
                let mu = lambda * scale;
                let step = damped_newton_step(fix_u, fix_v, [huu + mu, huv, hvv + mu], [gu, gv]);
                let Some((du, dv)) = step else {
                    lambda = increase_damping(lambda);
                    continue;
                };
                let un = clamp_param64(u + du);
                let vn = clamp_param64(v + dv);
                if un == u && vn == v {
                    // No representable move left: converged.
                    return (u, v, f);
                }
                let jn = self.jet(un, vn, 2);
                let rn = jn.s - p;
                let fnew = rn.length_squared();
                if fnew <= f {
                    moved = Some((un - u).abs().max((vn - v).abs()));
                    (u, v, j, r, f) = (un, vn, jn, rn, fnew);
                    lambda = if lambda < 1e-12 { 0.0 } else { lambda * 0.1 };
                    break;
                }
                lambda = increase_damping(lambda);
            }
            match moved {
                Some(step) if step > PROJECT_PARAM_TOLERANCE || lambda > 0.0 => {}
                _ => break,
            }
        }
        (u, v, f)
    }

    /// The first intersection of the ray `origin + t·dir`, `t ≥ 0`, with the
    /// surface over `[0, 1]²`: `(u, v, t)` with `t` in units of `dir`
    /// (which need not be normalised), or `None` if the ray misses (or
    /// `dir` is zero or anything is non-finite).
    ///
    /// Method: every knot-span patch lies in the convex hull of its
    /// `(p+1)(q+1)` control points, so only patches whose control-point
    /// bounding box the ray meets are visited, nearest box entry first, and
    /// none whose entry lies beyond the best hit so far. A visited patch is
    /// tessellated into 8 × 8 cells (evaluated separably on a 17 × 17 grid
    /// of corners and centres); each cell whose bounding box — corners and
    /// centre, widened by 1.5× the centre's deviation from the corners'
    /// mean — the ray meets seeds Newton on the 3 × 3 system
    /// `S(u, v) − (o + t·dir) = 0` (unknowns `u, v, t`; `u, v` clamped to
    /// `[0, 1]²`, so a root outside the domain does not converge) from
    /// where the ray crosses the cell's two triangles (with some
    /// barycentric slack), or else from the cell centre. Roots with
    /// `t ≥ 0` (up to `f32` rounding: an origin on the surface gives 0)
    /// compete and the smallest `t` wins. Two hits closer together than a
    /// cell (a ray grazing within about 1/8 of a knot span) may resolve to
    /// either one, and a ray only tangent to the surface may be reported as
    /// a miss. Meant for picking: 10–30 µs for a 9 × 10 grid.
    #[must_use]
    pub fn raycast(&self, origin: Vec3, dir: Vec3) -> Option<(f32, f32, f32)> {
        if !(origin.is_finite() && dir.is_finite()) || dir == Vec3::ZERO {
            return None;
        }
        let o = origin.as_dvec3();
        let d = dir.as_dvec3();
        let pad = 1e-6 * self.scale();
        let (du, dv) = (self.degree_u, self.degree_v);
        // Patches whose control hull the ray meets, nearest entry first.
        let mut patches: Vec<(f64, usize, usize)> = Vec::new();
        for i in du..self.rows {
            if self.knots_u[i + 1] <= self.knots_u[i] {
                continue;
            }
            for j in dv..self.cols {
                if self.knots_v[j + 1] <= self.knots_v[j] {
                    continue;
                }
                let mut lo = DVec3::INFINITY;
                let mut hi = DVec3::NEG_INFINITY;
                for row in self.control[(i - du) * self.cols..]
                    .chunks_exact(self.cols)
                    .take(du + 1)
                {
                    for p in &row[j - dv..=j] {
                        lo = lo.min(p.as_dvec3());
                        hi = hi.max(p.as_dvec3());
                    }
                }
                if let Some((t_near, _)) = ray_box(o, d, lo - pad, hi + pad) {
                    patches.push((t_near, i, j));
                }
            }
        }
        patches.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(f64, f64, f64)> = None;
        for &(t_near, i, j) in &patches {
            if best.is_some_and(|b| t_near > b.2) {
                break;
            }
            self.raycast_patch(o, d, i, j, &mut best);
        }
        best.map(|(u, v, t)| (u as f32, v as f32, t as f32))
    }

    /// Tessellates the knot-span patch `(span_u, span_v)` and refines hits
    /// of the ray into `best` (see [`Self::raycast`]).
    fn raycast_patch(
        &self,
        o: DVec3,
        d: DVec3,
        span_u: usize,
        span_v: usize,
        best: &mut Option<(f64, f64, f64)>,
    ) {
        const N: usize = RAY_CELLS_PER_SPAN;
        const M: usize = 2 * N + 1;
        let (du, dv) = (self.degree_u, self.degree_v);
        let knot = |knots: &[f32], k: usize| f64::from(knots[k]);
        let (u0, u1) = (knot(&self.knots_u, span_u), knot(&self.knots_u, span_u + 1));
        let (v0, v1) = (knot(&self.knots_v, span_v), knot(&self.knots_v, span_v + 1));
        // Half-cell parameters: even k are cell corners, odd k centres.
        let param = |k: usize, a: f64, b: f64| {
            if k == M - 1 {
                b
            } else {
                a + (b - a) * k as f64 / (M - 1) as f64
            }
        };
        let mut us = [0.0f64; M];
        let mut vs = [0.0f64; M];
        let mut bu = [[0.0f64; 4]; M];
        let mut bv = [[0.0f64; 4]; M];
        for k in 0..M {
            us[k] = param(k, u0, u1);
            vs[k] = param(k, v0, v1);
            bu[k] = ders_basis_funs(&self.knots_u, span_u, us[k], du, 0)[0];
            bv[k] = ders_basis_funs(&self.knots_v, span_v, vs[k], dv, 0)[0];
        }
        // Separable evaluation on the (2N+1)² half-cell grid.
        let mut pts = [[DVec3::ZERO; M]; M];
        let first = (span_u - du) * self.cols + span_v - dv;
        for (row_pts, wu) in pts.iter_mut().zip(&bu) {
            let mut q = [DVec3::ZERO; 4];
            for (a, &w) in wu.iter().enumerate().take(du + 1) {
                let row = &self.control[first + a * self.cols..][..=dv];
                for (qb, p) in q.iter_mut().zip(row) {
                    *qb += p.as_dvec3() * w;
                }
            }
            for (pt, wv) in row_pts.iter_mut().zip(&bv) {
                *pt = q
                    .iter()
                    .zip(wv)
                    .fold(DVec3::ZERO, |acc, (&qb, &w)| acc + qb * w);
            }
        }
        let pad = 1e-6 * self.scale();
        let d2 = d.length_squared();
        for a in 0..N {
            let (ka, km, kb) = (2 * a, 2 * a + 1, 2 * a + 2);
            for b in 0..N {
                let (la, lm, lb) = (2 * b, 2 * b + 1, 2 * b + 2);
                let c00 = pts[ka][la];
                let c10 = pts[kb][la];
                let c01 = pts[ka][lb];
                let c11 = pts[kb][lb];
                let m = pts[km][lm];
                let dev = (m - 0.25 * (c00 + c10 + c01 + c11)).length();
                let lo = c00.min(c10).min(c01).min(c11).min(m) - (1.5 * dev + pad);
                let hi = c00.max(c10).max(c01).max(c11).max(m) + (1.5 * dev + pad);
                let Some((t_near, _)) = ray_box(o, d, lo, hi) else {
                    continue;
                };
                if best.is_some_and(|bst| t_near > bst.2) {
                    continue;
                }
                let (ua, ub, va, vb) = (us[ka], us[kb], vs[la], vs[lb]);
                let (hu, hv) = (ub - ua, vb - va);
                let mut seeded = false;
                // Triangle (c00, c10, c11): local (s, t) = (β + γ, γ).
                if let Some((beta, gamma, t)) = ray_triangle(o, d, c00, c10, c11) {
                    seeded = true;
                    self.refine_ray(o, d, ua + (beta + gamma) * hu, va + gamma * hv, t, best);
                }
                // Triangle (c00, c11, c01): local (s, t) = (β, β + γ).
                if let Some((beta, gamma, t)) = ray_triangle(o, d, c00, c11, c01) {
                    seeded = true;
                    self.refine_ray(o, d, ua + beta * hu, va + (beta + gamma) * hv, t, best);
                }
                if !seeded {
                    self.refine_ray(o, d, us[km], vs[lm], (m - o).dot(d) / d2, best);
                }
            }
        }
    }

    /// Newton on `S(u, v) − o − t·d = 0` from `(u, v, t)`; a converged root
    /// with `t ≥ 0` nearer than `best` replaces it.
    fn refine_ray(
        &self,
        o: DVec3,
        d: DVec3,
        mut u: f64,
        mut v: f64,
        mut t: f64,
        best: &mut Option<(f64, f64, f64)>,
    ) {
        let tol = RAY_TOLERANCE * self.scale();
        u = clamp_param64(u);
        v = clamp_param64(v);
        for _ in 0..RAY_MAX_ITERS {
            let j = self.jet(u, v, 1);
            let g = j.s - o - d * t;
            let (c0, c1, c2) = (j.su, j.sv, -d);
            let c12 = c1.cross(c2);
            let det = c0.dot(c12);
            let singular = det.abs() <= 1e-14 * c0.length() * c1.length() * c2.length();
            if singular || det.is_nan() {
                // Singular (tangent ray or degenerate surface): stop here
                // and let the residual decide.
                break;
            }
            // Cramer's rule for [S_u S_v −d] x = −g.
            let rhs = -g;
            let x0 = rhs.dot(c12) / det;
            let x1 = c0.dot(rhs.cross(c2)) / det;
            let x2 = c0.dot(c1.cross(rhs)) / det;
            let un = clamp_param64(u + x0);
            let vn = clamp_param64(v + x1);
            let tn = t + x2;
            if !(un.is_finite() && vn.is_finite() && tn.is_finite()) {
                return;
            }
            let small = (un - u).abs().max((vn - v).abs()) <= 1e-13 && x2.abs() * d.length() <= tol;
            (u, v, t) = (un, vn, tn);
            if small {
                break;
            }
        }
        // A root: the residual at the final iterate vanishes (with the
        // parameters clamped, a root outside the domain does not).
        if (self.jet(u, v, 0).s - o - d * t).length() > tol {
            return;
        }
        // The origin may sit on the surface up to f32 rounding.
        let t_min = -1e-6 * self.scale() / d.length();
        if t < t_min {
            return;
        }
        let t = t.max(0.0);
        if best.is_none_or(|b| t < b.2) {
            *best = Some((u, v, t));
        }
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

/// Next Levenberg damping factor.
#[inline]
fn increase_damping(lambda: f64) -> f64 {
    if lambda == 0.0 {
        1e-6
    } else {
        lambda * 10.0
    }
}

/// Solves `H δ = −g` for the free parameters of the damped 2 × 2 Hessian
/// `h = [h_uu, h_uv, h_vv]` (fixed ones get `δ = 0`), or `None` if the
/// free block is not positive definite.
fn damped_newton_step(fix_u: bool, fix_v: bool, h: [f64; 3], g: [f64; 2]) -> Option<(f64, f64)> {
    let [huu, huv, hvv] = h;
    let [gu, gv] = g;
    match (fix_u, fix_v) {
        (true, true) => Some((0.0, 0.0)),
        (true, false) => (hvv > 0.0).then(|| (0.0, -gv / hvv)),
        (false, true) => (huu > 0.0).then(|| (-gu / huu, 0.0)),
        (false, false) => {
            let det = huu * hvv - huv * huv;
            (huu > 0.0 && det > 0.0)
                .then(|| ((huv * gv - hvv * gu) / det, (huv * gu - huu * gv) / det))
        }
    }
}

/// Checks a grid's shape.
fn check_grid_shape(len: usize, rows: usize, cols: usize) {
    assert!(
        rows >= 2 && cols >= 2,
        "surface interpolation needs at least a 2 × 2 grid, got {rows} × {cols}"
    );
    assert_eq!(
        len,
        rows * cols,
        "a {rows} × {cols} grid has {} points, got {len}",
        rows * cols
    );
}

/// P&T eq. 9.9: the normalised cumulative chord lengths of `lines` lines of
/// `count` points each (`point(line, k)`), averaged over the non-degenerate
/// lines, with short gaps widened (see
/// [`SurfaceInterpolation::chord_length`]). In `f64`.
fn averaged_chord_params(
    count: usize,
    lines: usize,
    point: impl Fn(usize, usize) -> Vec3,
) -> Vec<f32> {
    let length = |line: usize| -> f64 {
        (1..count)
            .map(|k| f64::from(point(line, k).distance(point(line, k - 1))))
            .sum()
    };
    let longest = (0..lines)
        .map(length)
        .filter(|l| l.is_finite())
        .fold(0.0f64, f64::max);
    let mut acc = vec![0.0f64; count];
    let mut used = 0usize;
    for line in 0..lines {
        let total = length(line);
        if !(total.is_finite() && longest > 0.0 && total > DEGENERATE_LINE_FRACTION * longest) {
            continue;
        }
        used += 1;
        let mut run = 0.0;
        for (k, x) in acc.iter_mut().enumerate().skip(1) {
            run += f64::from(point(line, k).distance(point(line, k - 1)));
            *x += run / total;
        }
    }
    let last = (count - 1) as f64;
    if used == 0 {
        return (0..count).map(|k| (k as f64 / last) as f32).collect();
    }
    // Widen short gaps (the mean gap is 1 / (count − 1)) and renormalise.
    let floor = MIN_PARAM_GAP_FRACTION / last;
    let gaps: Vec<f64> = acc
        .windows(2)
        .map(|w| ((w[1] - w[0]) / used as f64).max(floor))
        .collect();
    let total: f64 = gaps.iter().sum();
    let mut params = Vec::with_capacity(count);
    params.push(0.0f32);
    let mut run = 0.0;
    for g in &gaps[..count - 2] {
        run += g;
        params.push((run / total) as f32);
    }
    params.push(1.0);
    params
}

/// Sample parameters of [`BSplineSurface::project`] in one direction:
/// equally spaced in every non-empty knot span, ends included.
fn sample_params(knots: &[f32], n: usize, degree: usize) -> Vec<f64> {
    let spans = n - degree;
    let per_span = PROJECT_SAMPLES_PER_SPAN.max(PROJECT_MIN_INTERVALS.div_ceil(spans));
    let mut out = Vec::with_capacity(spans * per_span + 1);
    for i in degree..n {
        let (a, b) = (f64::from(knots[i]), f64::from(knots[i + 1]));
        if b > a {
            out.extend((0..per_span).map(|s| a + (b - a) * s as f64 / per_span as f64));
        }
    }
    out.push(1.0);
    out
}

/// Entry and exit `t` (entry clamped to ≥ 0) of the ray `o + t·d` through
/// the box `[lo, hi]`, or `None` if it misses.
fn ray_box(o: DVec3, d: DVec3, lo: DVec3, hi: DVec3) -> Option<(f64, f64)> {
    let mut t0 = 0.0f64;
    let mut t1 = f64::INFINITY;
    for k in 0..3 {
        let (ok, dk, lk, hk) = (o[k], d[k], lo[k], hi[k]);
        if dk == 0.0 {
            if ok < lk || ok > hk {
                return None;
            }
            continue;
        }
        let (a, b) = ((lk - ok) / dk, (hk - ok) / dk);
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        t0 = t0.max(a);
        t1 = t1.min(b);
        if t0 > t1 || t0.is_nan() || t1.is_nan() {
            return None;
        }
    }
    Some((t0, t1))
}

/// Möller–Trumbore: barycentric `(β, γ)` of the point where the ray meets
/// the plane of triangle `(a, b, c)` (`a + β(b − a) + γ(c − a)`), and its
/// `t`, if inside the triangle widened by [`RAY_TRIANGLE_SLACK`].
fn ray_triangle(o: DVec3, d: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, f64, f64)> {
    let e1 = b - a;
    let e2 = c - a;
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() <= 1e-300 || det.is_nan() {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - a;
    let beta = tv.dot(pv) * inv;
    let qv = tv.cross(e1);
    let gamma = d.dot(qv) * inv;
    let t = e2.dot(qv) * inv;
    let s = RAY_TRIANGLE_SLACK;
    (beta >= -s && gamma >= -s && beta + gamma <= 1.0 + s && t.is_finite()).then(|| {
        // Seed from the nearest point of the (slightly widened) triangle.
        let beta = beta.clamp(0.0, 1.0);
        let gamma = gamma.clamp(0.0, 1.0 - beta);
        (beta, gamma, t)
    })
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
    use super::*;
    use crate::geom::bspline::CubicBSpline;
    use crate::geom::testing::assert_close;
    use core::f32::consts::{FRAC_PI_2, FRAC_PI_4};

    /// Row-major grid from `f(r, c)`.
    fn grid(rows: usize, cols: usize, f: impl Fn(usize, usize) -> Vec3) -> Vec<Vec3> {
        (0..rows)
            .flat_map(|r| (0..cols).map(move |c| (r, c)))
            .map(|(r, c)| f(r, c))
            .collect()
    }

    fn surface(g: &[Vec3], rows: usize, cols: usize) -> (SurfaceInterpolation, BSplineSurface) {
        let interp = SurfaceInterpolation::chord_length(g, rows, cols);
        let s = BSplineSurface::interpolate(&interp, g);
        (interp, s)
    }

    /// Deterministic pseudo-random numbers in [0, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / (1u64 << 24) as f32
        }
    }

    /// `(u, v)` on an `n × n` grid of `[0, 1]²`, ends included.
    fn params_grid(n: usize) -> impl Iterator<Item = (f32, f32)> {
        (0..=n).flat_map(move |i| (0..=n).map(move |j| (i as f32 / n as f32, j as f32 / n as f32)))
    }

    // ---- plane --------------------------------------------------------

    const PLANE_X: [f32; 6] = [0.0, 0.1, 0.35, 0.5, 0.9, 1.3];
    const PLANE_Y: [f32; 7] = [0.0, 0.2, 0.3, 0.7, 0.8, 1.1, 1.5];

    fn plane_frame() -> (Vec3, Vec3, Vec3) {
        (
            Vec3::new(0.2, -0.1, 0.5),
            Vec3::new(1.0, 0.2, 0.1),
            Vec3::new(-0.3, 1.0, 0.4),
        )
    }

    /// A planar patch o + a·x + b·y sampled at non-uniform x, y; with
    /// chord-length parameters the surface is exactly
    /// o + a·1.3·u + b·1.5·v.
    fn plane() -> (SurfaceInterpolation, BSplineSurface) {
        let (o, a, b) = plane_frame();
        let g = grid(6, 7, |r, c| o + a * PLANE_X[r] + b * PLANE_Y[c]);
        surface(&g, 6, 7)
    }

    fn plane_point(u: f32, v: f32) -> Vec3 {
        let (o, a, b) = plane_frame();
        o + a * (1.3 * u) + b * (1.5 * v)
    }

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
    fn plane_projection_returns_foot_and_offset() {
        let (_, s) = plane();
        let (_, a, b) = plane_frame();
        let n = a.cross(b).normalize();
        let (mut worst_uv, mut worst_d, mut near_uv) = (0.0f32, 0.0f32, 0.0f32);
        for (u0, v0) in params_grid(12) {
            for d in [-0.4, -0.01, 0.0, 0.003, 0.25, 2.0] {
                let p = plane_point(u0, v0) + n * d;
                let (u, v, dd) = s.project(p);
                assert!(
                    (u - u0).abs() < 1e-5 && (v - v0).abs() < 1e-5 && (dd - d).abs() < 1e-5,
                    "({u0}, {v0}, {d}) → ({u}, {v}, {dd})"
                );
                if d.abs() <= 0.25 {
                    near_uv = near_uv.max((u - u0).abs()).max((v - v0).abs());
                }
                worst_uv = worst_uv.max((u - u0).abs()).max((v - v0).abs());
                worst_d = worst_d.max((dd - d).abs());
            }
        }
        eprintln!(
            "plane projection: max |Δu|, |Δv| = {worst_uv:e} ({near_uv:e} for |d| ≤ 0.25), \
             max |Δd| = {worst_d:e}"
        );
    }

    #[test]
    fn projection_clamps_to_the_right_boundary_point() {
        let (_, s) = plane();
        let (o, a, b) = plane_frame();
        let n = a.cross(b).normalize();
        // In-plane directions perpendicular to each edge, pointing out.
        let out_u0 = -(a - b * (a.dot(b) / b.length_squared())).normalize(); // beyond u = 0
        let out_v1 = (b - a * (a.dot(b) / a.length_squared())).normalize(); // beyond v = 1
        for v0 in [0.0, 0.1, 0.5, 0.93, 1.0] {
            for (off, h) in [(0.2, 0.0), (1.0, 0.3), (0.05, -0.1)] {
                let p = plane_point(0.0, v0) + out_u0 * off + n * h;
                let (u, v, d) = s.project(p);
                assert_eq!(u, 0.0, "v0 = {v0}");
                assert!((v - v0).abs() < 1e-5, "v0 = {v0}: {v}");
                assert!((d - h).abs() < 1e-5, "normal part {h}: {d}");
            }
        }
        for u0 in [0.0, 0.3, 0.77, 1.0] {
            let p = plane_point(u0, 1.0) + out_v1 * 0.4 - n * 0.2;
            let (u, v, d) = s.project(p);
            assert_eq!(v, 1.0);
            assert!((u - u0).abs() < 1e-5, "u0 = {u0}: {u}");
            assert!((d + 0.2).abs() < 1e-5);
        }
        // Past a corner along the diagonal of both outward directions.
        let p = o + out_u0 * 0.3 - out_v1 * 0.3 + n * 0.1;
        let (u, v, _) = s.project(p);
        assert_eq!((u, v), (0.0, 0.0));
    }

    // ---- cylinder -----------------------------------------------------

    const CYL_R: f32 = 1.3;
    const CYL_H: f32 = 2.0;
    const CYL_THETA0: f32 = -0.95; // about −54°
    const CYL_SPAN: f32 = 1.9; // about 109°

    /// Rows along the angle, columns along the height (axis z).
    fn cylinder(rows: usize, cols: usize) -> (SurfaceInterpolation, BSplineSurface) {
        let g = grid(rows, cols, |r, c| {
            let th = CYL_THETA0 + CYL_SPAN * r as f32 / (rows - 1) as f32;
            let z = CYL_H * c as f32 / (cols - 1) as f32;
            Vec3::new(CYL_R * th.cos(), CYL_R * th.sin(), z)
        });
        surface(&g, rows, cols)
    }

    fn radial(p: Vec3) -> Vec3 {
        Vec3::new(p.x, p.y, 0.0).normalize()
    }

    fn cylinder_error(s: &BSplineSurface) -> f32 {
        params_grid(200)
            .map(|(u, v)| {
                let p = s.eval(u, v);
                (Vec3::new(p.x, p.y, 0.0).length() - CYL_R).abs()
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn cylinder_converges_at_fourth_order() {
        let (_, coarse) = cylinder(6, 7);
        let (_, fine) = cylinder(11, 13);
        let (e1, e2) = (cylinder_error(&coarse), cylinder_error(&fine));
        eprintln!(
            "cylinder radial error: 6×7 {e1:e}, 11×13 {e2:e}, ratio {:.1}",
            e1 / e2
        );
        assert!(e1 / e2 >= 8.0, "e(6×7) = {e1:e}, e(11×13) = {e2:e}");
        assert!(e1 < 2e-3 * CYL_R, "e(6×7) = {e1:e}");
        // Height is linear in the grid and reproduced.
        for (u, v) in params_grid(20) {
            assert!((coarse.eval(u, v).z - CYL_H * v).abs() < 1e-5);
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
    fn cylinder_projection_recovers_radial_offsets() {
        let (_, s) = cylinder(6, 7);
        let tol = 2.0 * cylinder_error(&s) + 1e-5;
        let mut worst = 0.0f32;
        for i in 0..=10 {
            // Away from the edges: a point 0.5 inside near an edge is about as
            // close to the edge as to its radial foot.
            let th = CYL_THETA0 + CYL_SPAN * (0.1 + 0.8 * i as f32 / 10.0);
            for z in [0.0, 0.37, 1.0, 1.9] {
                for d in [-0.5, -0.05, 0.0, 0.08, 0.6] {
                    let p = Vec3::new((CYL_R + d) * th.cos(), (CYL_R + d) * th.sin(), z);
                    let (u, v, dd) = s.project(p);
                    worst = worst.max((dd - d).abs());
                    assert!((dd - d).abs() <= tol, "θ = {th}, z = {z}, d = {d}: {dd}");
                    let foot = s.eval(u, v);
                    assert!(
                        (foot.y.atan2(foot.x) - th).abs() < 4e-3,
                        "θ = {th}, z = {z}, d = {d}: ({u}, {v}, {dd}) foot {foot:?}"
                    );
                    assert!((foot.z - z).abs() < 1e-4, "z = {z}: {}", foot.z);
                }
            }
        }
        eprintln!("cylinder projection: worst |Δd| = {worst:e}, tolerance {tol:e}");
    }

    // ---- sphere -------------------------------------------------------

    const SPH_C: Vec3 = Vec3::new(0.1, 0.2, -0.3);
    const SPH_R: f32 = 0.8;

    /// A 90° × 90° cap without singularity: a cube-map face.
    fn sphere_face(n: usize) -> BSplineSurface {
        let g = grid(n, n, |r, c| {
            let x = (-FRAC_PI_4 + FRAC_PI_2 * r as f32 / (n - 1) as f32).tan();
            let y = (-FRAC_PI_4 + FRAC_PI_2 * c as f32 / (n - 1) as f32).tan();
            SPH_C + Vec3::new(x, y, 1.0).normalize() * SPH_R
        });
        surface(&g, n, n).1
    }

    /// A 90° × 90° latitude–longitude cap whose row 0 is the pole.
    fn sphere_pole_cap(n: usize) -> (Vec<Vec3>, SurfaceInterpolation, BSplineSurface) {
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

    fn sphere_check(s: &BSplineSurface, radial_tol: f32, what: &str) {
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

    // ---- wavy height field -------------------------------------------

    fn wave(x: f32, y: f32) -> f32 {
        0.1 * (3.0 * x).sin() * (2.0 * y).cos()
    }

    /// z = 0.1 sin(3x) cos(2y), 9 × 10 grid on [-1, 1] × [-1, 1.2],
    /// slightly uneven spacing.
    fn wavy() -> (Vec<Vec3>, SurfaceInterpolation, BSplineSurface) {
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
    fn brute_force_distance(s: &BSplineSurface, p: Vec3, n: usize) -> f32 {
        params_grid(n)
            .map(|(u, v)| s.eval(u, v).distance(p))
            .fold(f32::INFINITY, f32::min)
    }

    #[test]
    fn projection_matches_brute_force_on_a_wavy_surface() {
        let (_, _, s) = wavy();
        let mut rng = Lcg(7);
        let mut worst_excess = f32::NEG_INFINITY;
        let mut worst_gap = 0.0f32;
        let mut best_gain = 0.0f32;
        for k in 0..150 {
            // Mostly near the surface, some far, some outside the domain.
            let spread = if k % 5 == 0 { 1.5 } else { 0.3 };
            let p = Vec3::new(
                -1.6 + 3.2 * rng.next(),
                -1.6 + 3.4 * rng.next(),
                (rng.next() - 0.5) * 2.0 * spread,
            );
            let (u, v, d) = s.project(p);
            assert!(
                (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v),
                "{u}, {v}"
            );
            let found = s.eval(u, v).distance(p);
            let bf = brute_force_distance(&s, p, 300);
            worst_excess = worst_excess.max(found - bf);
            best_gain = best_gain.max(bf - found);
            assert!(
                found <= bf + 1e-5,
                "p = {p:?}: found {found}, brute force {bf}"
            );
            assert!(d.abs() <= found + 1e-5);
            // An interior foot: p − S is along the normal.
            if u > 0.0 && u < 1.0 && v > 0.0 && v < 1.0 {
                worst_gap = worst_gap.max((d.abs() - found).abs());
                assert!(
                    (d.abs() - found).abs() < 1e-5,
                    "p = {p:?}: d = {d}, |p − S| = {found}"
                );
            }
        }
        eprintln!(
            "wavy projection: max(found − brute force) = {worst_excess:e}, \
             max(| |d| − |p − S| |) interior = {worst_gap:e}, \
             max(brute force − found) = {best_gain:e}"
        );
    }

    #[test]
    fn projection_outside_the_domain_lands_on_the_boundary() {
        let (g, _, s) = wavy();
        for p in [
            Vec3::new(-3.0, 0.1, 0.05),
            Vec3::new(2.5, -0.4, -0.2),
            Vec3::new(0.2, 4.0, 0.0),
            Vec3::new(-5.0, -5.0, 1.0),
        ] {
            let (u, v, _) = s.project(p);
            let on_boundary = u == 0.0 || u == 1.0 || v == 0.0 || v == 1.0;
            assert!(on_boundary, "p = {p:?}: ({u}, {v})");
            let found = s.eval(u, v).distance(p);
            assert!(
                found <= brute_force_distance(&s, p, 400) + 1e-5,
                "p = {p:?}"
            );
        }
        // Far beyond a corner: the corner point.
        let (u, v, _) = s.project(g[0] + Vec3::new(-10.0, -10.0, 0.0));
        assert_eq!((u, v), (0.0, 0.0));
    }

    // ---- interpolation, update, basis --------------------------------

    /// Assorted grids, including low degrees and duplicated grid lines.
    fn assorted() -> Vec<(Vec<Vec3>, usize, usize)> {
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

    #[test]
    fn interpolates_every_grid_point_at_its_parameters() {
        for (g, rows, cols) in assorted() {
            let (interp, s) = surface(&g, rows, cols);
            assert_eq!((s.rows(), s.cols()), (rows, cols));
            assert_eq!(s.degree_u(), (rows - 1).min(3));
            assert_eq!(s.degree_v(), (cols - 1).min(3));
            assert!(interp.u_params().windows(2).all(|w| w[1] > w[0]));
            assert!(interp.v_params().windows(2).all(|w| w[1] > w[0]));
            for (r, &u) in interp.u_params().iter().enumerate() {
                for (c, &v) in interp.v_params().iter().enumerate() {
                    // Duplicated grid lines sit 10⁻³ of a gap apart: a
                    // worse-conditioned solve (as for curves).
                    let tol = if (rows, cols) == (6, 5) { 3e-4 } else { 1e-5 };
                    assert_close(
                        s.eval(u, v),
                        g[r * cols + c],
                        tol,
                        &format!("{rows}×{cols} grid point"),
                    );
                }
            }
            // No wild excursions (duplicates linger, they do not loop).
            for (u, v) in params_grid(50) {
                assert!(s.eval(u, v).length() < 5.0);
            }
        }
    }

    #[test]
    fn update_equals_fresh_interpolation_in_place() {
        let (g, interp, mut s) = wavy();
        let moved: Vec<Vec3> = g
            .iter()
            .enumerate()
            .map(|(k, &p)| p + Vec3::new(0.01 * k as f32, -0.3, (k as f32 * 0.7).sin() * 0.2))
            .collect();
        let ptr = s.control_points().as_ptr();
        s.update(&interp, &moved);
        assert_eq!(s, BSplineSurface::interpolate(&interp, &moved));
        assert_eq!(s.control_points().as_ptr(), ptr);
        for (r, &u) in interp.u_params().iter().enumerate() {
            for (c, &v) in interp.v_params().iter().enumerate() {
                assert_close(s.eval(u, v), moved[r * 10 + c], 1e-5, "moved grid point");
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
                        // Second derivatives jump across knots (C¹ there for
                        // cubics only at... C² in fact), so a loose bound.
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

    // ---- chord-length parameters -------------------------------------

    #[test]
    fn chord_length_params_are_averaged_over_grid_lines() {
        // Column 0 at x = 0, 1, 3 (params 0, 1/3, 1); column 1 at x = 0, 3, 4
        // (params 0, 3/4, 1): u = (0, 13/24, 1). Rows of two points: v = (0, 1).
        let g = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(3.0, 1.0, 0.0),
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(4.0, 1.0, 0.0),
        ];
        let interp = SurfaceInterpolation::chord_length(&g, 3, 2);
        assert_eq!((interp.rows(), interp.cols()), (3, 2));
        assert!(
            (interp.u_params()[1] - 13.0 / 24.0).abs() < 1e-6,
            "{:?}",
            interp.u_params()
        );
        assert_eq!(interp.v_params(), &[0.0, 1.0]);
    }

    #[test]
    fn degenerate_grid_lines_are_left_out_of_the_average() {
        // A fan: row 0 collapsed to one point, other rows with v-spacing
        // (0, 0.1, 0.5, 1) of their length.
        let spacing = [0.0, 0.1, 0.5, 1.0];
        let g = grid(4, 4, |r, c| {
            let rad = r as f32;
            let a = spacing[c];
            Vec3::new(rad * (1.0 - a), rad * a, 0.0)
        });
        let interp = SurfaceInterpolation::chord_length(&g, 4, 4);
        for (a, b) in interp.v_params().iter().zip(spacing) {
            assert!((a - b).abs() < 1e-6, "{:?}", interp.v_params());
        }
    }

    #[test]
    fn all_coincident_points_give_a_constant_surface() {
        let p = Vec3::new(1.0, -2.0, 0.5);
        let (interp, s) = surface(&[p; 12], 3, 4);
        assert_eq!(interp.u_params(), &[0.0, 0.5, 1.0]);
        for (u, v) in params_grid(10) {
            assert_close(s.eval(u, v), p, 1e-5, "constant");
        }
        // No direction anywhere: the zero normal.
        assert_eq!(s.normal(0.3, 0.3), Vec3::ZERO);
        let (u, v, d) = s.project(Vec3::ZERO);
        assert!((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v) && d == 0.0);
        // The surface is the point p: a ray through it may hit at t = 1,
        // a ray past it misses.
        if let Some((_, _, t)) = s.raycast(Vec3::ZERO, p) {
            assert!((t - 1.0).abs() < 1e-5);
        }
        assert!(s.raycast(Vec3::ZERO, p + Vec3::X * 0.1).is_none());
    }

    // ---- low degree ---------------------------------------------------

    #[test]
    fn two_by_two_grid_is_the_bilinear_patch() {
        // A hyperbolic paraboloid z = x y on the unit square.
        let g = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 1.0),
        ];
        let (_, s) = surface(&g, 2, 2);
        assert_eq!((s.degree_u(), s.degree_v()), (1, 1));
        let f = |u: f32, v: f32| Vec3::new(u, v, u * v);
        for (u, v) in params_grid(20) {
            assert_close(s.eval(u, v), f(u, v), 1e-6, "bilinear");
            let (_, su, sv) = s.derivatives(u, v);
            assert_close(su, Vec3::new(1.0, 0.0, v), 1e-5, "S_u");
            assert_close(sv, Vec3::new(0.0, 1.0, u), 1e-5, "S_v");
            let n = Vec3::new(-v, -u, 1.0).normalize();
            assert!(s.normal(u, v).dot(n) > 1.0 - 1e-6);
        }
        // Projection of an offset point, and a vertical ray.
        let (u0, v0) = (0.3, 0.8);
        let n = Vec3::new(-v0, -u0, 1.0).normalize();
        let (u, v, d) = s.project(f(u0, v0) + n * 0.1);
        assert!((u - u0).abs() < 1e-5 && (v - v0).abs() < 1e-5 && (d - 0.1).abs() < 1e-5);
        let (u, v, t) = s
            .raycast(Vec3::new(u0, v0, 5.0), Vec3::new(0.0, 0.0, -2.0))
            .unwrap();
        assert!((u - u0).abs() < 1e-5 && (v - v0).abs() < 1e-5);
        assert!((t - (5.0 - u0 * v0) / 2.0).abs() < 1e-5);
    }

    #[test]
    fn three_by_three_grid_reproduces_a_biquadratic() {
        // With u = x and v = y as parameters, (x, y, f(x, y)) with f of
        // degree 2 in each variable is in the spline space.
        let f = |x: f32, y: f32| Vec3::new(x, y, x * x - x * y + 0.5 * y * y + x * x * y * y);
        let (us, vs) = ([0.0, 0.3, 1.0], [0.0, 0.6, 1.0]);
        let g = grid(3, 3, |r, c| f(us[r], vs[c]));
        let interp = SurfaceInterpolation::from_params(&us, &vs);
        let s = BSplineSurface::interpolate(&interp, &g);
        assert_eq!((s.degree_u(), s.degree_v()), (2, 2));
        for (u, v) in params_grid(20) {
            assert_close(s.eval(u, v), f(u, v), 1e-5, "biquadratic");
        }
        let p = Vec3::new(0.4, 0.5, 1.0);
        let (u, v, _) = s.project(p);
        assert!(s.eval(u, v).distance(p) <= brute_force_distance(&s, p, 300) + 1e-5);
        let (u, v, t) = s.raycast(Vec3::new(0.7, 0.2, -3.0), Vec3::Z).unwrap();
        assert!((u - 0.7).abs() < 1e-5 && (v - 0.2).abs() < 1e-5);
        assert!((t - 3.0 - f(0.7, 0.2).z).abs() < 1e-5);
    }

    #[test]
    fn mixed_degrees_interpolate_and_project() {
        for (rows, cols) in [(2, 5), (5, 2), (3, 7), (4, 3)] {
            let g = grid(rows, cols, |r, c| {
                let (x, y) = (
                    r as f32 / (rows - 1) as f32,
                    1.5 * c as f32 / (cols - 1) as f32,
                );
                Vec3::new(x, y, 0.2 * (2.0 * y).sin() + 0.1 * x * x)
            });
            let (interp, s) = surface(&g, rows, cols);
            for (r, &u) in interp.u_params().iter().enumerate() {
                for (c, &v) in interp.v_params().iter().enumerate() {
                    assert_close(s.eval(u, v), g[r * cols + c], 1e-5, "grid point");
                }
            }
            let mut rng = Lcg(rows as u64 * 31 + cols as u64);
            for _ in 0..20 {
                let p = Vec3::new(
                    1.4 * rng.next() - 0.2,
                    1.9 * rng.next() - 0.2,
                    rng.next() - 0.5,
                );
                let (u, v, _) = s.project(p);
                assert!(s.eval(u, v).distance(p) <= brute_force_distance(&s, p, 200) + 1e-5);
            }
        }
    }

    // ---- raycast ------------------------------------------------------

    #[test]
    fn raycast_hits_the_plane_at_known_points() {
        let (_, s) = plane();
        let (_, a, b) = plane_frame();
        let n = a.cross(b).normalize();
        let mut rng = Lcg(3);
        for _ in 0..60 {
            let (u0, v0) = (rng.next(), rng.next());
            let target = plane_point(u0, v0);
            // Oblique direction, random length, from either side.
            let side = if rng.next() < 0.5 { 1.0 } else { -1.0 };
            let dir =
                -(n * side + a * (rng.next() - 0.5) + b * (rng.next() - 0.5)) * (0.5 + rng.next());
            let origin = target - dir * 2.5;
            let (u, v, t) = s.raycast(origin, dir).expect("hit");
            assert!(
                (u - u0).abs() < 1e-5 && (v - v0).abs() < 1e-5,
                "({u0}, {v0}) → ({u}, {v})"
            );
            assert!((t - 2.5).abs() < 1e-5, "t = {t}");
        }
        // Misses: pointing away, parallel to the plane, outside the patch.
        let c = plane_point(0.5, 0.5);
        assert!(s.raycast(c + n, n).is_none());
        assert!(s.raycast(c + n * 0.1, a).is_none());
        assert!(s.raycast(plane_point(1.3, 0.5) + n, -n).is_none());
        assert!(s.raycast(plane_point(0.5, -0.2) - n, n).is_none());
        assert!(s.raycast(c + n, Vec3::ZERO).is_none());
        assert!(s.raycast(c + n, Vec3::NAN).is_none());
        // Origin on the surface: t = 0.
        let (_, _, t) = s.raycast(c, -n).unwrap();
        assert!(t.abs() < 1e-5);
    }

    #[test]
    fn raycast_cylinder_returns_the_nearer_of_two_hits() {
        let (_, s) = cylinder(11, 13);
        let tol = 10.0 * cylinder_error(&s) + 1e-5;
        let check = |origin: Vec3, dir: Vec3, expect: Option<Vec3>| {
            let hit = s.raycast(origin, dir);
            match (hit, expect) {
                (None, None) => {}
                (Some((u, v, t)), Some(e)) => {
                    let p = s.eval(u, v);
                    assert_close(p, origin + dir * t, 1e-5, "hit lies on the ray");
                    assert_close(p, e, tol, "hit point");
                }
                _ => panic!("{origin:?} + t {dir:?}: {hit:?}, expected {expect:?}"),
            }
        };
        // Chords across the patch (from outside, grazing to steep): enter at
        // angle −α, leave at +α; the first hit is at −α for +y rays.
        for deg in [10.0f32, 25.0, 40.0, 50.0] {
            let al = deg.to_radians();
            let x = CYL_R * al.cos();
            let y = CYL_R * al.sin();
            for z in [0.1, 1.3] {
                check(Vec3::new(x, -3.0, z), Vec3::Y, Some(Vec3::new(x, -y, z)));
                check(
                    Vec3::new(x, 3.0, z),
                    -Vec3::Y * 0.5,
                    Some(Vec3::new(x, y, z)),
                );
            }
        }
        // Very grazing chords, on the coarse and the fine grid: the hit is
        // the entry side, on the ray and on the cylinder.
        for (rows, cols) in [(6, 7), (11, 13)] {
            let (_, s) = cylinder(rows, cols);
            let err = cylinder_error(&s);
            for deg in [0.75f32, 1.5, 3.0, 6.0] {
                // Aim at the surface's own radius at θ = 0 so the chord
                // exists for the spline too.
                let x = s.eval(-CYL_THETA0 / CYL_SPAN, 0.5).x * deg.to_radians().cos();
                for (oy, dy) in [(-3.0f32, 1.0f32), (3.0, -1.0)] {
                    let o = Vec3::new(x, oy, 0.7);
                    let d = Vec3::new(0.0, dy, 0.0);
                    let (u, v, t) = s.raycast(o, d).expect("grazing hit");
                    let p = s.eval(u, v);
                    assert_close(p, o + d * t, 1e-5, "grazing hit on the ray");
                    assert!(p.y * dy < 0.0, "{rows}×{cols}, {deg}°: far hit {p:?}");
                    let r = Vec3::new(p.x, p.y, 0.0).length();
                    assert!((r - CYL_R).abs() <= err + 1e-5, "radius {r}");
                }
            }
        }
        // From the axis outwards: one hit at radius r.
        for th in [-0.8f32, 0.0, 0.5, 0.9] {
            let d = Vec3::new(th.cos(), th.sin(), 0.3);
            let e = Vec3::new(CYL_R * th.cos(), CYL_R * th.sin(), 0.5 + 0.3 * CYL_R);
            check(Vec3::new(0.0, 0.0, 0.5), d, Some(e));
        }
        // From outside straight at the axis: the front.
        check(
            Vec3::new(5.0, 0.0, 1.0),
            -Vec3::X,
            Some(Vec3::new(CYL_R, 0.0, 1.0)),
        );
        // Misses: past the rim, above the top, outside the angle range,
        // pointing away.
        check(Vec3::new(CYL_R * 1.01, -3.0, 1.0), Vec3::Y, None);
        check(Vec3::new(5.0, 0.0, 2.5), -Vec3::X, None);
        // Through the axis from behind: the patch from inside.
        check(
            Vec3::new(-5.0, 0.0, 1.0),
            Vec3::X,
            Some(Vec3::new(CYL_R, 0.0, 1.0)),
        );
        check(Vec3::new(5.0, 0.0, 1.0), Vec3::X, None);
        // A chord across the back (x < 0), outside the patch's angles.
        check(Vec3::new(-0.5, -3.0, 1.0), Vec3::Y, None);
    }

    #[test]
    fn raycast_vertical_rays_on_the_wavy_surface() {
        let (_, _, s) = wavy();
        let mut rng = Lcg(11);
        for _ in 0..80 {
            let x = -0.9 + 1.8 * rng.next();
            let y = -0.9 + 2.0 * rng.next();
            for (z0, dz) in [(2.0, -1.0), (-2.0, 1.0)] {
                let (u, v, t) = s
                    .raycast(Vec3::new(x, y, z0), Vec3::new(0.0, 0.0, dz))
                    .expect("hit");
                let p = s.eval(u, v);
                assert!(
                    (p.x - x).abs() < 1e-5 && (p.y - y).abs() < 1e-5,
                    "{p:?} vs ({x}, {y})"
                );
                assert!((p.z - (z0 + dz * t)).abs() < 1e-5);
                assert!((p.z - wave(x, y)).abs() < 1e-2, "{} vs {}", p.z, wave(x, y));
            }
        }
        // Oblique rays: the hit is consistent with a dense march along the ray.
        for _ in 0..30 {
            let o = Vec3::new(-1.5 + 3.0 * rng.next(), -1.5 + 3.0 * rng.next(), 0.6);
            let target = Vec3::new(-0.8 + 1.6 * rng.next(), -0.8 + 1.8 * rng.next(), 0.0);
            let dir = target - o;
            let hit = s.raycast(o, dir).expect("hit");
            let p = s.eval(hit.0, hit.1);
            assert_close(p, o + dir * hit.2, 1e-5, "hit on the ray");
            // No earlier crossing: along the ray before t, the ray stays
            // above the surface point below it (the wave is a graph here).
            for k in 0..200 {
                let q = o + dir * (hit.2 * k as f32 / 200.0);
                let (u, v, d) = s.project(q);
                let _ = (u, v);
                assert!(
                    d > -1e-4,
                    "ray dips below the surface before the hit at step {k}"
                );
            }
        }
    }

    // ---- panics -------------------------------------------------------

    #[test]
    #[should_panic(expected = "at least a 2 × 2 grid")]
    fn single_row_panics() {
        let _ = SurfaceInterpolation::chord_length(&[Vec3::ZERO, Vec3::X, Vec3::Y], 1, 3);
    }

    #[test]
    #[should_panic(expected = "grid has 6 points")]
    fn wrong_grid_length_panics() {
        let _ = SurfaceInterpolation::chord_length(&[Vec3::ZERO; 5], 2, 3);
    }

    #[test]
    #[should_panic(expected = "surface grid is 2 × 3")]
    fn interpolate_with_wrong_grid_length_panics() {
        let interp = SurfaceInterpolation::from_params(&[0.0, 1.0], &[0.0, 0.5, 1.0]);
        let _ = BSplineSurface::interpolate(&interp, &[Vec3::ZERO; 4]);
    }

    #[test]
    #[should_panic(expected = "interpolation is for 3 × 3")]
    fn update_with_other_interpolation_panics() {
        let interp = SurfaceInterpolation::from_params(&[0.0, 1.0], &[0.0, 0.5, 1.0]);
        let mut s = BSplineSurface::interpolate(&interp, &[Vec3::ZERO; 6]);
        let other = SurfaceInterpolation::from_params(&[0.0, 0.5, 1.0], &[0.0, 0.5, 1.0]);
        s.update(&other, &[Vec3::ZERO; 9]);
    }

    // ---- timing (run with --ignored --nocapture) ----------------------

    #[test]
    #[ignore = "timing report"]
    fn timing() {
        use std::time::Instant;
        let (_, _, s) = wavy();
        let (_, cyl) = cylinder(6, 7);
        let mut rng = Lcg(5);
        let pts: Vec<Vec3> = (0..2000)
            .map(|_| {
                Vec3::new(
                    -1.2 + 2.4 * rng.next(),
                    -1.2 + 2.6 * rng.next(),
                    rng.next() - 0.5,
                )
            })
            .collect();
        for (name, surf) in [("wavy 9×10", &s), ("cylinder 6×7", &cyl)] {
            let t0 = Instant::now();
            let mut acc = 0.0;
            for &p in &pts {
                acc += surf.project(p).2;
            }
            let dt = t0.elapsed().as_secs_f64() / pts.len() as f64;
            eprintln!("{name}: project {:.1} µs ({acc})", dt * 1e6);
        }
        let t0 = Instant::now();
        let mut hits = 0;
        for &p in &pts {
            let o = Vec3::new(p.x, p.y, 2.0);
            let dir = Vec3::new(0.1 * p.y, -0.1 * p.x, -1.0);
            hits += usize::from(s.raycast(o, dir).is_some());
        }
        let dt = t0.elapsed().as_secs_f64() / pts.len() as f64;
        eprintln!("wavy 9×10: raycast {:.1} µs ({hits} hits)", dt * 1e6);
        let t0 = Instant::now();
        let mut hits = 0;
        for (k, &p) in pts.iter().enumerate() {
            let th = -0.8 + 1.6 * (k as f32 / pts.len() as f32);
            let o = Vec3::new(4.0 * th.cos(), 4.0 * th.sin(), 1.0 + p.z);
            hits += usize::from(
                cyl.raycast(o, Vec3::new(-th.cos(), -th.sin() + 0.3 * p.x, 0.1))
                    .is_some(),
            );
        }
        let dt = t0.elapsed().as_secs_f64() / pts.len() as f64;
        eprintln!("cylinder 6×7: raycast {:.1} µs ({hits} hits)", dt * 1e6);
        let bases: Vec<SurfaceBasis> = (0..3000)
            .map(|k| s.basis_at((k % 61) as f32 / 60.0, (k / 61) as f32 / 50.0))
            .collect();
        let t0 = Instant::now();
        let reps = 200;
        let mut acc = Vec3::ZERO;
        for _ in 0..reps {
            for b in &bases {
                let (p, su, sv) = s.eval_basis(std::hint::black_box(b));
                acc += p + su + sv;
            }
        }
        let dt = t0.elapsed().as_secs_f64() / reps as f64;
        eprintln!("eval_basis × 3000: {:.1} µs ({acc:?})", dt * 1e6);
    }
}

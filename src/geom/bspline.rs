//! Clamped cubic B-spline curves on `[0, 1]` by global interpolation.
//!
//! A curve of degree `p` with control points `P_0 … P_{n-1}` and a clamped
//! knot vector `U = {0, …, 0, u_{p+1}, …, u_{n-1}, 1, …, 1}` (`p + 1` copies of
//! each end, `n + p + 1` knots in all) is
//!
//! ```text
//! C(t) = Σ_i N_{i,p}(t) P_i
//! ```
//!
//! with the Cox–de Boor basis functions `N_{i,p}`. Global interpolation
//! (Piegl & Tiller, *The NURBS Book*, 2nd ed., §9.2.1, algorithm A9.1) takes
//! `n` data points `Q_k` with parameters `ū_k`, places the interior knots by
//! averaging the parameters (P&T eq. 9.8) and solves the `n × n` collocation
//! system `Σ_i N_{i,p}(ū_k) P_i = Q_k` for the control points.
//!
//! The knots and the collocation matrix depend only on the parameters, so
//! [`InterpolationMatrix`] inverts that matrix once (in `f64`); interpolating
//! new points at the same parameters is then a matrix–vector product
//! ([`InterpolationMatrix::solve_into`], [`CubicBSpline::update`]) that
//! allocates nothing — the case of a curve through moving points.
//!
//! Evaluation uses the triangular Cox–de Boor recurrence (P&T A2.2) and its
//! derivative form (P&T A2.3).

use core::ops::{Add, Div, Mul, Sub};

use glam::{Vec2, Vec3, Vec4};

/// Vector types a B-spline can be built over (glam [`Vec2`], [`Vec3`] and
/// [`Vec4`] implement it).
///
/// Only the vector-space operations are needed to evaluate and interpolate;
/// [`dot`](SplinePoint::dot) is used by geometric queries.
pub trait SplinePoint:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f32, Output = Self>
{
    /// The zero vector.
    const ZERO: Self;

    /// The Euclidean inner product.
    fn dot(self, o: Self) -> f32;
}

impl SplinePoint for Vec2 {
    const ZERO: Self = Vec2::ZERO;

    #[inline]
    fn dot(self, o: Self) -> f32 {
        Vec2::dot(self, o)
    }
}

impl SplinePoint for Vec3 {
    const ZERO: Self = Vec3::ZERO;

    #[inline]
    fn dot(self, o: Self) -> f32 {
        Vec3::dot(self, o)
    }
}

impl SplinePoint for Vec4 {
    const ZERO: Self = Vec4::ZERO;

    #[inline]
    fn dot(self, o: Self) -> f32 {
        Vec4::dot(self, o)
    }
}

/// Highest degree used: cubic.
const MAX_DEGREE: usize = 3;

/// Tolerance on the end parameters accepted by
/// [`InterpolationMatrix::from_params`] before they are snapped to 0 and 1.
const END_PARAM_TOLERANCE: f32 = 1e-4;

/// Shortest chord, as a fraction of the mean chord, that
/// [`InterpolationMatrix::chord_length`] lets through; shorter chords
/// (coincident consecutive points) are lengthened to it so that the
/// parameters stay strictly increasing.
const MIN_CHORD_FRACTION: f64 = 1e-3;

/// Coarse samples per non-empty knot span taken by
/// [`CubicBSpline::closest_param`] before refining.
const CLOSEST_SAMPLES_PER_SPAN: usize = 8;

/// Iteration cap of the safeguarded Newton refinement.
const CLOSEST_MAX_ITERS: usize = 40;

/// Parameter step below which the Newton refinement stops (about two ulps
/// of `f32` on `[0.5, 1]`).
const CLOSEST_PARAM_TOLERANCE: f32 = 1e-7;

/// The fixed part of global cubic B-spline interpolation of `n` points at
/// given parameters: the knot vector and the inverse of the `n × n`
/// collocation matrix.
///
/// The knot vector is clamped (`p + 1` zeros and ones) with interior knots
/// placed by averaging `p` consecutive parameters (P&T eq. 9.8),
///
/// ```text
/// u_{j+p} = (1/p) Σ_{i=j}^{j+p-1} ū_i,   j = 1 … n-p-1,
/// ```
///
/// which satisfies the Schoenberg–Whitney conditions, so the collocation
/// matrix `A_{ki} = N_{i,p}(ū_k)` is non-singular (it is also totally
/// positive and banded). It is inverted once at build time in `f64` by
/// Gauss–Jordan elimination with partial pivoting; interpolating points at
/// these parameters is then `P = A⁻¹ Q`, a matrix–vector product that
/// allocates nothing. The inverse of a banded matrix is dense, so a solve
/// costs `n²` multiply-adds — meant for the tens of points a sweep curve has.
///
/// The degree is 3 when `n ≥ 4` and `n - 1` otherwise: two points give the
/// straight line through them, three the interpolating quadratic (a single
/// Bézier segment in both cases).
#[derive(Clone, Debug, PartialEq)]
pub struct InterpolationMatrix {
    degree: usize,
    params: Vec<f32>,
    knots: Vec<f32>,
    /// Row-major `n × n` inverse of the collocation matrix:
    /// `control[i] = Σ_k inverse[i * n + k] · points[k]`.
    inverse: Vec<f32>,
}

impl InterpolationMatrix {
    /// Interpolation at chord-length parameters of `points` (P&T eq. 9.5):
    /// `ū_0 = 0`, `ū_k = ū_{k-1} + |Q_k - Q_{k-1}| / L`, `ū_{n-1} = 1`,
    /// with `L` the total chord length.
    ///
    /// Coincident consecutive points would give equal parameters and a
    /// singular system. Instead every chord shorter than `10⁻³` of the mean
    /// chord is lengthened to that, so the parameters stay strictly
    /// increasing and the curve still passes through every point; it simply
    /// lingers (near-zero speed) between duplicates. If all points coincide
    /// the parameters are uniform and the curve is that single point.
    ///
    /// # Panics
    ///
    /// If fewer than 2 points are given.
    #[must_use]
    pub fn chord_length(points: &[Vec3]) -> Self {
        assert!(
            points.len() >= 2,
            "B-spline interpolation needs at least 2 points, got {}",
            points.len()
        );
        let params = chord_length_params(points);
        Self::from_params(&params)
    }

    /// Interpolation at the given parameters.
    ///
    /// The first and last parameter must be 0 and 1; values within `10⁻⁴`
    /// of them are accepted and snapped to exactly 0 and 1.
    ///
    /// # Panics
    ///
    /// If fewer than 2 parameters are given, if they are not strictly
    /// increasing (this also rejects NaN), or if the first is not 0 or the
    /// last is not 1.
    #[must_use]
    pub fn from_params(params: &[f32]) -> Self {
        let params = validated_params(params);
        let n = params.len();
        let degree = (n - 1).min(MAX_DEGREE);

        // Knots in f64 so the collocation matrix is built from the same
        // (unrounded) averages the f32 knots are rounded from.
        let params64: Vec<f64> = params.iter().map(|&u| f64::from(u)).collect();
        let knots64 = averaged_knots(&params64, degree);

        // Collocation matrix A_{ki} = N_{i,p}(ū_k): row k has the p + 1
        // non-zero basis values at ū_k in columns span - p … span.
        let mut a = vec![0.0f64; n * n];
        for (k, &u) in params64.iter().enumerate() {
            let span = find_span(&knots64, n, degree, u);
            let basis = basis_funs(&knots64, span, u, degree);
            for (j, &b) in basis.iter().take(degree + 1).enumerate() {
                a[k * n + span - degree + j] = b;
            }
        }
        let inverse = invert(&mut a, n).into_iter().map(|x| x as f32).collect();

        Self {
            degree,
            params,
            knots: knots64.into_iter().map(|k| k as f32).collect(),
            inverse,
        }
    }

    /// The parameter of each data point, strictly increasing from 0 to 1.
    #[inline]
    #[must_use]
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The clamped knot vector, `len() + degree() + 1` values.
    #[inline]
    #[must_use]
    pub fn knots(&self) -> &[f32] {
        &self.knots
    }

    /// Number of data points (and of control points).
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Always `false`: an interpolation matrix has at least 2 points.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// Degree of the interpolant: 3, or `len() - 1` when fewer than 4
    /// points (2 points give a line, 3 a quadratic).
    #[inline]
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Control points of the curve through `points` at [`params`](Self::params):
    /// `control = A⁻¹ · points`. Allocates nothing.
    ///
    /// # Panics
    ///
    /// If `points` or `control` do not have [`len`](Self::len) elements.
    pub fn solve_into<T: SplinePoint>(&self, points: &[T], control: &mut [T]) {
        let n = self.len();
        assert_eq!(
            points.len(),
            n,
            "interpolation matrix built for {n} points, got {}",
            points.len()
        );
        assert_eq!(
            control.len(),
            n,
            "interpolation matrix built for {n} control points, got {}",
            control.len()
        );
        for (c, row) in control.iter_mut().zip(self.inverse.chunks_exact(n)) {
            *c = row
                .iter()
                .zip(points)
                .fold(T::ZERO, |acc, (&w, &q)| acc + q * w);
        }
    }
}

/// A clamped B-spline curve of degree ≤ 3 on `[0, 1]`, built by global
/// interpolation (see [`InterpolationMatrix`]).
///
/// The curve is `C²` (for degree 3) and passes through each data point at
/// its parameter. Evaluation clamps `t` to `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicBSpline<T: SplinePoint = Vec3> {
    degree: usize,
    knots: Vec<f32>,
    control: Vec<T>,
}

impl<T: SplinePoint> CubicBSpline<T> {
    /// The curve through `points` at the parameters of `m`.
    ///
    /// # Panics
    ///
    /// If `points.len() != m.len()`.
    #[must_use]
    pub fn interpolate_with(m: &InterpolationMatrix, points: &[T]) -> Self {
        let mut control = vec![T::ZERO; m.len()];
        m.solve_into(points, &mut control);
        Self {
            degree: m.degree(),
            knots: m.knots().to_vec(),
            control,
        }
    }

    /// Re-interpolates in place: afterwards `self` equals
    /// `CubicBSpline::interpolate_with(m, points)`. Allocates nothing.
    ///
    /// # Panics
    ///
    /// If `points.len()` or `m.len()` differ from the number of control
    /// points of `self`.
    pub fn update(&mut self, m: &InterpolationMatrix, points: &[T]) {
        m.solve_into(points, &mut self.control);
        // Same n means the same degree and knot count; the knots themselves
        // may differ if `m` has other parameters.
        self.degree = m.degree();
        self.knots.copy_from_slice(m.knots());
    }

    /// The point `C(t)`, `t` clamped to `[0, 1]`.
    #[must_use]
    pub fn eval(&self, t: f32) -> T {
        let (span, basis) = self.basis(t);
        self.combine(span, &basis)
    }

    /// The first derivative `dC/dt` (P&T A2.3), `t` clamped to `[0, 1]`.
    ///
    /// At the ends this is the one-sided derivative.
    #[must_use]
    pub fn derivative(&self, t: f32) -> T {
        let [_, d1, _] = self.derivatives(t);
        d1
    }

    /// The second derivative `d²C/dt²` (P&T A2.3), `t` clamped to `[0, 1]`.
    ///
    /// Zero for a line (degree 1).
    #[must_use]
    pub fn second_derivative(&self, t: f32) -> T {
        let [_, _, d2] = self.derivatives(t);
        d2
    }

    /// `[C(t), C'(t), C''(t)]` from one basis evaluation.
    #[must_use]
    fn derivatives(&self, t: f32) -> [T; 3] {
        let t = clamp_param(t);
        let span = find_span(&self.knots, self.control.len(), self.degree, t);
        let ders = ders_basis_funs(&self.knots, span, t, self.degree, 2);
        ders.map(|basis| self.combine(span, &basis))
    }

    /// `Σ_k basis[k] · P_{span - p + k}`: the point for a basis from
    /// [`CubicBSpline::basis`]. With fixed
    /// parameters (the knots do not move when the points do) the basis of a
    /// parameter can be computed once and used for every re-interpolation.
    #[inline]
    #[must_use]
    pub fn combine(&self, span: usize, basis: &[f32; 4]) -> T {
        let first = span - self.degree;
        self.control[first..=span]
            .iter()
            .zip(basis)
            .fold(T::ZERO, |acc, (&p, &b)| acc + p * b)
    }

    /// The control points, one per data point.
    #[inline]
    #[must_use]
    pub fn control_points(&self) -> &[T] {
        &self.control
    }

    /// The clamped knot vector.
    #[inline]
    #[must_use]
    pub fn knots(&self) -> &[f32] {
        &self.knots
    }

    /// Degree of the curve: 3, or 1 / 2 for curves through 2 / 3 points.
    #[inline]
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knot span index and the `degree + 1` non-zero basis values at
    /// `t` (clamped to `[0, 1]`), for precomputing per-sample bases:
    ///
    /// ```text
    /// eval(t) == Σ_{k=0}^{degree} basis[k] · control_points()[span - degree + k]
    /// ```
    ///
    /// Entries past `degree` are zero. The values are non-negative and sum
    /// to 1 (partition of unity).
    #[must_use]
    pub fn basis(&self, t: f32) -> (usize, [f32; 4]) {
        let t = clamp_param(t);
        let span = find_span(&self.knots, self.control.len(), self.degree, t);
        (span, basis_funs(&self.knots, span, t, self.degree))
    }
}

impl CubicBSpline<Vec3> {
    /// The curve through `points` at their chord-length parameters (see
    /// [`InterpolationMatrix::chord_length`], which also says how coincident
    /// consecutive points are handled).
    ///
    /// # Panics
    ///
    /// If fewer than 2 points are given.
    #[must_use]
    pub fn interpolate(points: &[Vec3]) -> Self {
        Self::interpolate_with(&InterpolationMatrix::chord_length(points), points)
    }

    /// Parameter in `[0, 1]` of the point of the curve closest to `p`,
    /// searched globally.
    ///
    /// The squared distance `D(t) = |C(t) - p|²` has stationary points where
    /// `g(t) = (C(t) - p)·C'(t) = 0`. The curve is first sampled at 8
    /// equally spaced parameters in every non-empty knot span (so at
    /// `8·(n - degree) + 1` parameters, ends included) evaluating `g`; each
    /// sign change of `g` from negative to positive brackets a local minimum
    /// of `D`, which is refined by Newton's method on `g = 0`
    /// (`g' = |C'|² + (C - p)·C''`) safeguarded by bisection: a step that
    /// leaves the shrinking bracket, or a non-positive `g'`, is replaced by
    /// the bracket midpoint, so the iterate stays inside `[0, 1]`. An end is
    /// a candidate too when `D` grows from it into the interior (so a point
    /// beyond an end clamps to it). The candidate with the smallest distance
    /// wins, so a point near a curl picks the nearer branch as long as the
    /// sampling resolves the curl.
    ///
    /// Cost: `8·(n - degree) + 1` evaluations of `C, C'` plus a few Newton
    /// steps per bracketed minimum; meant for binding, not per-frame use.
    #[must_use]
    pub fn closest_param(&self, p: Vec3) -> f32 {
        let spans = self.control.len() - self.degree;
        let samples = CLOSEST_SAMPLES_PER_SPAN * spans;

        let dist2 = |t: f32| (self.eval(t) - p).length_squared();
        let g_at = |t: f32| {
            let [c, d1, _] = self.derivatives(t);
            ((c - p).dot(d1), (c - p).length_squared())
        };

        let mut best_t = 0.0;
        let mut best_d2 = f32::INFINITY;
        let mut consider = |t: f32, d2: f32| {
            if d2 < best_d2 {
                best_t = t;
                best_d2 = d2;
            }
        };

        let mut prev: Option<(f32, f32)> = None;
        for j in 0..=samples {
            // Sample j lies in span p + j / 8 (the last one is t = 1).
            let span = self.degree + (j / CLOSEST_SAMPLES_PER_SPAN).min(spans - 1);
            let s = (j - (span - self.degree) * CLOSEST_SAMPLES_PER_SPAN) as f32
                / CLOSEST_SAMPLES_PER_SPAN as f32;
            let (a, b) = (self.knots[span], self.knots[span + 1]);
            let t = if j == samples { 1.0 } else { a + (b - a) * s };

            let (g, d2) = g_at(t);
            // An end is a local minimum of D when D grows into the interior.
            // Interior samples are not candidates: every interior minimum is
            // bracketed by a sign change of g, and near a flat minimum a
            // sample can beat the refined point by f32 rounding of D alone.
            if (j == 0 && g >= 0.0) || (j == samples && g <= 0.0) {
                consider(t, d2);
            }
            if let Some((t_prev, g_prev)) = prev {
                if g_prev < 0.0 && g >= 0.0 {
                    let t_min = self.refine_closest(p, t_prev, t);
                    consider(t_min, dist2(t_min));
                }
            }
            prev = Some((t, g));
        }
        best_t
    }

    /// Safeguarded Newton on `g(t) = (C(t) - p)·C'(t) = 0` in `[lo, hi]`
    /// with `g(lo) < 0 ≤ g(hi)` (a minimum of the distance lies inside).
    fn refine_closest(&self, p: Vec3, mut lo: f32, mut hi: f32) -> f32 {
        let mut t = 0.5 * (lo + hi);
        for _ in 0..CLOSEST_MAX_ITERS {
            let [c, d1, d2] = self.derivatives(t);
            let r = c - p;
            let g = r.dot(d1);
            if g == 0.0 {
                return t;
            }
            // Keep the sign-change invariant: the root stays in [lo, hi].
            if g < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let dg = d1.length_squared() + r.dot(d2);
            let newton = t - g / dg;
            let next = if dg > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - t).abs() <= CLOSEST_PARAM_TOLERANCE {
                return next;
            }
            t = next;
        }
        t
    }
}

/// Clamps `t` to `[0, 1]` (NaN passes through and evaluates to NaN).
#[inline]
fn clamp_param(t: f32) -> f32 {
    t.clamp(0.0, 1.0)
}

/// Normalised cumulative chord length with short chords lengthened (see
/// [`InterpolationMatrix::chord_length`]). Accumulated in `f64`.
fn chord_length_params(points: &[Vec3]) -> Vec<f32> {
    let n = points.len();
    let mut chords: Vec<f64> = points
        .windows(2)
        .map(|w| f64::from(w[1].distance(w[0])))
        .collect();
    let total: f64 = chords.iter().sum();
    if total <= 0.0 || !total.is_finite() {
        // All points coincide (or are not finite): uniform parameters.
        return (0..n).map(|k| k as f32 / (n - 1) as f32).collect();
    }
    let floor = MIN_CHORD_FRACTION * total / (n - 1) as f64;
    for c in &mut chords {
        *c = c.max(floor);
    }
    let total: f64 = chords.iter().sum();
    let mut params = Vec::with_capacity(n);
    params.push(0.0);
    let mut acc = 0.0;
    for c in &chords[..n - 2] {
        acc += c;
        params.push((acc / total) as f32);
    }
    params.push(1.0);
    params
}

/// Checks the interpolation parameters and snaps the ends to 0 and 1.
pub(crate) fn validated_params(params: &[f32]) -> Vec<f32> {
    let n = params.len();
    assert!(n >= 2, "interpolation needs at least 2 parameters, got {n}");
    for (i, w) in params.windows(2).enumerate() {
        assert!(
            w[1] > w[0],
            "interpolation parameters must be strictly increasing, \
             but params[{}] = {} and params[{}] = {}",
            i,
            w[0],
            i + 1,
            w[1]
        );
    }
    assert!(
        params[0].abs() <= END_PARAM_TOLERANCE,
        "the first interpolation parameter must be 0, got {}",
        params[0]
    );
    assert!(
        (params[n - 1] - 1.0).abs() <= END_PARAM_TOLERANCE,
        "the last interpolation parameter must be 1, got {}",
        params[n - 1]
    );
    let mut params = params.to_vec();
    params[0] = 0.0;
    params[n - 1] = 1.0;
    // Snapping can only break monotonicity if params[1] or params[n-2] was
    // within the tolerance of an end.
    assert!(
        params.windows(2).all(|w| w[1] > w[0]),
        "interpolation parameters must be strictly increasing after \
         snapping the ends to 0 and 1"
    );
    params
}

/// Clamped knot vector with averaged interior knots (P&T eq. 9.8).
fn averaged_knots(params: &[f64], degree: usize) -> Vec<f64> {
    let n = params.len();
    let mut knots = Vec::with_capacity(n + degree + 1);
    knots.extend(core::iter::repeat_n(0.0, degree + 1));
    for j in 1..n - degree {
        let sum: f64 = params[j..j + degree].iter().sum();
        knots.push(sum / degree as f64);
    }
    knots.extend(core::iter::repeat_n(1.0, degree + 1));
    knots
}

/// Inverts the row-major `n × n` matrix `a` (destroyed) by Gauss–Jordan
/// elimination with partial pivoting.
fn invert(a: &mut [f64], n: usize) -> Vec<f64> {
    let mut inv = vec![0.0f64; n * n];
    for i in 0..n {
        inv[i * n + i] = 1.0;
    }
    for col in 0..n {
        // Partial pivoting: the largest remaining entry of this column.
        let pivot_row = (col..n)
            .max_by(|&r, &s| a[r * n + col].abs().total_cmp(&a[s * n + col].abs()))
            .unwrap_or(col);
        let pivot = a[pivot_row * n + col];
        // Schoenberg–Whitney holds for averaged knots and strictly
        // increasing parameters, so this is only reachable with parameters
        // so close that the matrix is singular in f64.
        assert!(
            pivot.abs() > f64::EPSILON,
            "collocation matrix is singular: interpolation parameters too close"
        );
        if pivot_row != col {
            for j in 0..n {
                a.swap(pivot_row * n + j, col * n + j);
                inv.swap(pivot_row * n + j, col * n + j);
            }
        }
        let scale = 1.0 / pivot;
        for j in 0..n {
            a[col * n + j] *= scale;
            inv[col * n + j] *= scale;
        }
        for r in 0..n {
            let f = a[r * n + col];
            if r == col || f == 0.0 {
                continue;
            }
            for j in 0..n {
                a[r * n + j] -= f * a[col * n + j];
                inv[r * n + j] -= f * inv[col * n + j];
            }
        }
    }
    inv
}

/// The real-number operations the basis recurrences need, so they run in
/// `f64` when building the collocation matrix and in `f32` when evaluating.
pub(crate) trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    fn from_usize(n: usize) -> Self;
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn from_usize(n: usize) -> Self {
        n as f32
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn from_usize(n: usize) -> Self {
        n as f64
    }
}

/// Knot span index `i` with `U[i] ≤ u < U[i+1]`, in `degree ..= n - 1`
/// (P&T A2.1, by binary search); `u = 1` gives the last non-empty span.
/// The knots may be stored in another precision than the arithmetic
/// (`f32` knots, `f64` evaluation).
#[inline]
pub(crate) fn find_span<F: Real, K: Copy + Into<F>>(
    knots: &[K],
    n: usize,
    degree: usize,
    u: F,
) -> usize {
    if u >= knots[n].into() {
        return n - 1;
    }
    // knots[degree] = 0 and knots[n] = 1; the interior knots in between
    // that are ≤ u count how many spans u is past the first.
    degree + knots[degree + 1..n].partition_point(|&k| k.into() <= u)
}

/// The `degree + 1` non-zero basis functions `N_{span-p+j, p}(u)`,
/// `j = 0 … p` (P&T A2.2); entries past `degree` are zero.
#[inline]
fn basis_funs<F: Real>(knots: &[F], span: usize, u: F, degree: usize) -> [F; 4] {
    let mut n = [F::ZERO; 4];
    let mut left = [F::ZERO; 4];
    let mut right = [F::ZERO; 4];
    n[0] = F::ONE;
    for j in 1..=degree {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = F::ZERO;
        for r in 0..j {
            // Denominator u_{span+r+1} - u_{span+r+1-j} > 0 because the
            // span is non-empty.
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
    n
}

/// The non-zero basis functions and their derivatives up to `order` (≤ 2)
/// at `u`: `ders[k][j] = d^k/du^k N_{span-p+j, p}(u)` (P&T A2.3). Derivatives
/// of order above the degree (or above `order`) are zero. `span` need not
/// contain `u`: the span's polynomial piece is evaluated wherever `u` is.
pub(crate) fn ders_basis_funs<F: Real, K: Copy + Into<F>>(
    knots: &[K],
    span: usize,
    u: F,
    degree: usize,
    order: usize,
) -> [[F; 4]; 3] {
    let knots = |i: usize| -> F { knots[i].into() };
    let p = degree;
    // ndu: upper triangle (incl. diagonal) holds the basis functions of
    // every degree ≤ p, ndu[r][j] = N_{span-j+r, j}; the strict lower
    // triangle holds the knot differences used as denominators.
    let mut ndu = [[F::ZERO; 4]; 4];
    let mut left = [F::ZERO; 4];
    let mut right = [F::ZERO; 4];
    ndu[0][0] = F::ONE;
    for j in 1..=p {
        left[j] = u - knots(span + 1 - j);
        right[j] = knots(span + j) - u;
        let mut saved = F::ZERO;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }

    let mut ders = [[F::ZERO; 4]; 3];
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    let nd = p.min(order).min(2);
    for r in 0..=p {
        // a[s][j]: coefficients of the k-th derivative as a combination of
        // degree p-k basis functions (P&T eq. 2.10), two alternating rows.
        let mut a = [[F::ZERO; 4]; 2];
        let (mut s1, mut s2) = (0, 1);
        a[0][0] = F::ONE;
        for k in 1..=nd {
            let pk = p - k;
            let mut d = F::ZERO;
            if r >= k {
                let rk = r - k;
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            // j runs over the terms whose basis functions exist:
            // j1 = max(1, k - r), j2 = min(k - 1, p - r).
            let j1 = if r + 1 >= k { 1 } else { k - r };
            let j2 = if r <= pk + 1 { k - 1 } else { p - r };
            for j in j1..=j2 {
                // r + j - k ≥ 0 since j ≥ k - r.
                let rkj = r + j - k;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rkj];
                d = d + a[s2][j] * ndu[rkj][pk];
            }
            if r <= pk {
                a[s2][k] = (F::ZERO - a[s1][k - 1]) / ndu[pk + 1][r];
                d = d + a[s2][k] * ndu[r][pk];
            }
            ders[k][r] = d;
            core::mem::swap(&mut s1, &mut s2);
        }
    }
    // Multiply by p! / (p - k)!.
    let mut factor = F::from_usize(p);
    for (k, row) in ders.iter_mut().enumerate().skip(1).take(nd) {
        for v in row.iter_mut().take(p + 1) {
            *v = *v * factor;
        }
        factor = factor * F::from_usize(p - k);
    }
    ders
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::testing::assert_close;
    use core::f32::consts::{PI, TAU};

    /// Irregular but strictly increasing parameters on [0, 1].
    fn irregular_params(n: usize) -> Vec<f32> {
        let mut acc = 0.0f64;
        let mut raw = vec![0.0f64];
        for k in 1..n {
            // Gaps between 1 and 2.5, deterministic.
            acc += 1.0 + 1.5 * (((k * 7919) % 13) as f64 / 12.0);
            raw.push(acc);
        }
        raw.iter().map(|&x| (x / acc) as f32).collect()
    }

    fn cubic(u: f32) -> Vec3 {
        let (a, b, c, d) = (
            Vec3::new(0.3, -1.0, 2.0),
            Vec3::new(1.5, 0.5, -2.0),
            Vec3::new(-2.0, 3.0, 1.0),
            Vec3::new(1.0, -2.5, 0.7),
        );
        a + b * u + c * u * u + d * u * u * u
    }

    fn cubic_d1(u: f32) -> Vec3 {
        let (b, c, d) = (
            Vec3::new(1.5, 0.5, -2.0),
            Vec3::new(-2.0, 3.0, 1.0),
            Vec3::new(1.0, -2.5, 0.7),
        );
        b + c * (2.0 * u) + d * (3.0 * u * u)
    }

    fn cubic_d2(u: f32) -> Vec3 {
        let (c, d) = (Vec3::new(-2.0, 3.0, 1.0), Vec3::new(1.0, -2.5, 0.7));
        c * 2.0 + d * (6.0 * u)
    }

    fn arc_points(n: usize, radius: f32, sweep: f32) -> Vec<Vec3> {
        (0..n)
            .map(|k| {
                let a = sweep * k as f32 / (n - 1) as f32;
                Vec3::new(radius * a.cos(), radius * a.sin(), 0.0)
            })
            .collect()
    }

    fn s_curve_points(n: usize) -> Vec<Vec3> {
        (0..n)
            .map(|k| {
                let x = -1.0 + 2.0 * k as f32 / (n - 1) as f32;
                Vec3::new(x, 0.5 * (PI * x).sin(), 0.1 * x)
            })
            .collect()
    }

    fn brute_force_closest(c: &CubicBSpline, p: Vec3) -> (f32, f32) {
        let m = 20_000;
        (0..=m)
            .map(|i| {
                let t = i as f32 / m as f32;
                (t, c.eval(t).distance(p))
            })
            .fold((0.0, f32::INFINITY), |b, x| if x.1 < b.1 { x } else { b })
    }

    #[test]
    fn knots_are_clamped_and_averaged() {
        let params = [0.0, 0.2, 0.3, 0.7, 0.8, 1.0];
        let m = InterpolationMatrix::from_params(&params);
        assert_eq!(m.degree(), 3);
        assert_eq!(m.len(), 6);
        assert!(!m.is_empty());
        let k = m.knots();
        assert_eq!(k.len(), 6 + 3 + 1);
        assert_eq!(&k[..4], &[0.0; 4]);
        assert_eq!(&k[6..], &[1.0; 4]);
        // P&T eq. 9.8: u_4 = (0.2 + 0.3 + 0.7)/3, u_5 = (0.3 + 0.7 + 0.8)/3.
        assert!((k[4] - 0.4).abs() < 1e-6);
        assert!((k[5] - 0.6).abs() < 1e-6);
        assert_eq!(m.params(), &params);
    }

    #[test]
    fn degree_drops_for_few_points() {
        assert_eq!(InterpolationMatrix::from_params(&[0.0, 1.0]).degree(), 1);
        assert_eq!(
            InterpolationMatrix::from_params(&[0.0, 0.4, 1.0]).degree(),
            2
        );
        assert_eq!(
            InterpolationMatrix::from_params(&[0.0, 0.4, 0.5, 1.0]).degree(),
            3
        );
        let m = InterpolationMatrix::from_params(&[0.0, 0.4, 1.0]);
        assert_eq!(m.knots(), &[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
    }

    #[test]
    fn straight_line_is_reproduced() {
        let a = Vec3::new(0.5, -1.0, 2.0);
        let dir = Vec3::new(1.0, 2.0, -0.5).normalize();
        for n in 2..=20 {
            // Irregular spacing along the line.
            let s: Vec<f32> = irregular_params(n).iter().map(|u| 3.0 * u).collect();
            let pts: Vec<Vec3> = s.iter().map(|&si| a + dir * si).collect();
            let c = CubicBSpline::interpolate(&pts);
            assert_eq!(c.degree(), (n - 1).min(3));
            // Chord-length parameters of collinear points are s / L, and a
            // line is in the spline space, so C(t) = a + t L dir exactly.
            for i in 0..=50 {
                let t = i as f32 / 50.0;
                assert_close(c.eval(t), a + dir * (3.0 * t), 2e-5, "line point");
                assert_close(c.derivative(t), dir * 3.0, 1e-3, "line derivative");
                assert!(c.derivative(t).normalize().dot(dir) > 1.0 - 1e-6);
                assert_close(c.second_derivative(t), Vec3::ZERO, 1e-2, "line C''");
            }
        }
    }

    #[test]
    fn cubic_polynomial_is_reproduced() {
        for n in 4..=12 {
            let params = irregular_params(n);
            let m = InterpolationMatrix::from_params(&params);
            let pts: Vec<Vec3> = params.iter().map(|&u| cubic(u)).collect();
            let c = CubicBSpline::interpolate_with(&m, &pts);
            for i in 0..=200 {
                let t = i as f32 / 200.0;
                assert_close(c.eval(t), cubic(t), 1e-5, "cubic point");
                assert_close(c.derivative(t), cubic_d1(t), 1e-4, "cubic C'");
                assert_close(c.second_derivative(t), cubic_d2(t), 1e-3, "cubic C''");
            }
        }
    }

    #[test]
    fn lower_degree_polynomials_with_two_and_three_points() {
        // Two points: the line through them.
        let (p0, p1) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.0, 4.0));
        let c = CubicBSpline::interpolate(&[p0, p1]);
        assert_eq!(c.degree(), 1);
        for i in 0..=10 {
            let t = i as f32 / 10.0;
            assert_close(c.eval(t), p0.lerp(p1, t), 1e-6, "segment");
            assert_close(c.derivative(t), p1 - p0, 1e-5, "segment C'");
            assert_eq!(c.second_derivative(t), Vec3::ZERO);
        }
        // Three points on a quadratic: reproduced exactly.
        let q = |u: f32| Vec3::new(1.0 + u, 2.0 * u * u - u, 0.5 - 3.0 * u * u);
        let dq = |u: f32| Vec3::new(1.0, 4.0 * u - 1.0, -6.0 * u);
        let params = [0.0, 0.35, 1.0];
        let m = InterpolationMatrix::from_params(&params);
        let c = CubicBSpline::interpolate_with(&m, &params.map(q));
        assert_eq!(c.degree(), 2);
        for i in 0..=50 {
            let t = i as f32 / 50.0;
            assert_close(c.eval(t), q(t), 1e-5, "quadratic");
            assert_close(c.derivative(t), dq(t), 1e-4, "quadratic C'");
            assert_close(
                c.second_derivative(t),
                Vec3::new(0.0, 4.0, -6.0),
                1e-3,
                "C''",
            );
        }
    }

    #[test]
    fn interpolates_every_point_at_its_parameter() {
        for n in 2..=20 {
            let pts = s_curve_points(n);
            let m = InterpolationMatrix::chord_length(&pts);
            let c = CubicBSpline::interpolate_with(&m, &pts);
            for (&u, &q) in m.params().iter().zip(&pts) {
                assert_close(c.eval(u), q, 2e-6, "data point");
            }
        }
    }

    #[test]
    fn chord_length_params_are_normalised_cumulative_lengths() {
        let pts = [
            Vec3::ZERO,
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 3.0, 0.0),
            Vec3::new(1.0, 3.0, 1.0),
        ];
        let m = InterpolationMatrix::chord_length(&pts);
        let expect = [0.0, 0.2, 0.8, 1.0];
        for (a, b) in m.params().iter().zip(expect) {
            assert!((a - b).abs() < 1e-6, "{:?}", m.params());
        }
    }

    #[test]
    fn update_equals_fresh_interpolation() {
        let pts = s_curve_points(9);
        let m = InterpolationMatrix::chord_length(&pts);
        let mut c = CubicBSpline::interpolate_with(&m, &pts);
        let moved: Vec<Vec3> = pts
            .iter()
            .enumerate()
            .map(|(k, &p)| p + Vec3::new(0.1 * k as f32, -0.3, (k as f32).sin()))
            .collect();
        let knots_ptr = c.knots().as_ptr();
        let control_ptr = c.control_points().as_ptr();
        c.update(&m, &moved);
        assert_eq!(c, CubicBSpline::interpolate_with(&m, &moved));
        // In place: the buffers were reused.
        assert_eq!(c.knots().as_ptr(), knots_ptr);
        assert_eq!(c.control_points().as_ptr(), control_ptr);
        for (&u, &q) in m.params().iter().zip(&moved) {
            assert_close(c.eval(u), q, 1e-5, "moved point");
        }
    }

    #[test]
    fn works_over_vec4() {
        let params = irregular_params(7);
        let m = InterpolationMatrix::from_params(&params);
        let f = |u: f32| Vec4::new(u, u * u, u * u * u, 1.0 - u);
        let pts: Vec<Vec4> = params.iter().map(|&u| f(u)).collect();
        let c = CubicBSpline::<Vec4>::interpolate_with(&m, &pts);
        for i in 0..=20 {
            let t = i as f32 / 20.0;
            assert!((c.eval(t) - f(t)).length() < 1e-5);
        }
    }

    #[test]
    fn circle_arc_converges_at_fourth_order() {
        let radius = 1.0;
        let sweep = 1.5 * PI;
        let max_radial_error = |n: usize| {
            let c = CubicBSpline::interpolate(&arc_points(n, radius, sweep));
            (0..=4000)
                .map(|i| (c.eval(i as f32 / 4000.0).length() - radius).abs())
                .fold(0.0f32, f32::max)
        };
        let e8 = max_radial_error(8);
        let e16 = max_radial_error(16);
        let e32 = max_radial_error(32);
        // h⁴ would give 16× per doubling; ask for at least 8×.
        assert!(e8 / e16 >= 8.0, "e8 = {e8:e}, e16 = {e16:e}");
        assert!(e16 / e32 >= 8.0, "e16 = {e16:e}, e32 = {e32:e}");
        assert!(e32 < 1e-4, "e32 = {e32:e}");
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for pts in [arc_points(16, 2.0, 1.5 * PI), s_curve_points(11)] {
            let c = CubicBSpline::interpolate(&pts);
            let h = 1e-3;
            for i in 1..200 {
                let t = 0.005 + 0.99 * i as f32 / 200.0;
                let fd1 = (c.eval(t + h) - c.eval(t - h)) / (2.0 * h);
                let d1 = c.derivative(t);
                assert_close(fd1, d1, 2e-3 * d1.length().max(1.0), "C' vs FD");
                let fd2 = (c.derivative(t + h) - c.derivative(t - h)) / (2.0 * h);
                let d2 = c.second_derivative(t);
                assert_close(fd2, d2, 1e-2 * d2.length().max(1.0), "C'' vs FD");
            }
        }
    }

    #[test]
    fn basis_is_a_partition_of_unity_and_reproduces_eval() {
        for n in [2, 3, 4, 5, 9, 17] {
            let c = CubicBSpline::interpolate(&s_curve_points(n));
            for i in 0..=300 {
                let t = i as f32 / 300.0;
                let (span, b) = c.basis(t);
                let p = c.degree();
                assert!(span >= p && span < c.control_points().len());
                assert!(b.iter().all(|&x| x >= 0.0), "{b:?}");
                assert!(b[p + 1..].iter().all(|&x| x == 0.0));
                let sum: f32 = b.iter().sum();
                assert!((sum - 1.0).abs() < 1e-6, "sum = {sum}");
                let ctrl = c.control_points();
                let v = (0..=p).fold(Vec3::ZERO, |acc, k| acc + ctrl[span - p + k] * b[k]);
                assert_eq!(v, c.eval(t));
            }
        }
    }

    #[test]
    fn eval_clamps_parameter() {
        let c = CubicBSpline::interpolate(&s_curve_points(6));
        assert_eq!(c.eval(-3.0), c.eval(0.0));
        assert_eq!(c.eval(7.0), c.eval(1.0));
        assert_close(c.eval(1.0), s_curve_points(6)[5], 1e-6, "end");
    }

    #[test]
    fn closest_param_on_circle_arc_offset_along_normal() {
        let radius = 1.5;
        let c = CubicBSpline::interpolate(&arc_points(12, radius, PI));
        for i in 1..40 {
            let t0 = i as f32 / 40.0;
            let foot = c.eval(t0);
            let tangent = c.derivative(t0).normalize();
            let normal = Vec3::Z.cross(tangent);
            for offset in [-0.8, -0.2, 0.0, 0.3, 1.0] {
                let t = c.closest_param(foot + normal * offset);
                assert!((t - t0).abs() < 1e-4, "t0 = {t0}, offset = {offset}: {t}");
            }
        }
    }

    #[test]
    fn closest_param_on_s_curve_offset_along_normal() {
        let c = CubicBSpline::interpolate(&s_curve_points(9));
        for i in 1..60 {
            let t0 = i as f32 / 60.0;
            let foot = c.eval(t0);
            // The curve lies in the plane spanned by (1, 0, 0.1) and y.
            let plane_normal = Vec3::new(-0.1, 0.0, 1.0).normalize();
            // In-plane normal: offsets below the smallest radius of
            // curvature (≈ 0.2) keep the foot the closest point. Offsets out
            // of the plane keep it for any distance.
            let n1 = plane_normal.cross(c.derivative(t0)).normalize();
            for p in [
                foot + n1 * 0.05,
                foot - n1 * 0.05,
                foot + plane_normal * 0.3,
                foot - plane_normal * 2.0,
            ] {
                let t = c.closest_param(p);
                assert!((t - t0).abs() < 1e-4, "t0 = {t0}: {t}");
            }
        }
    }

    #[test]
    fn closest_param_clamps_beyond_the_ends() {
        let pts = s_curve_points(7);
        let c = CubicBSpline::interpolate(&pts);
        let back = -c.derivative(0.0).normalize();
        let ahead = c.derivative(1.0).normalize();
        assert_eq!(c.closest_param(pts[0] + back * 0.5), 0.0);
        assert_eq!(c.closest_param(pts[6] + ahead * 0.5), 1.0);
        // Not simply "x < -1 clamps to 0": the interpolant bulges slightly
        // past x = -1 near its start, and the answer follows the curve.
        let p = Vec3::new(-10.0, 0.0, 0.0);
        let t = c.closest_param(p);
        assert!(c.eval(t).distance(p) <= brute_force_closest(&c, p).1 + 1e-6);
    }

    #[test]
    fn closest_param_picks_the_nearer_branch_of_a_curl() {
        // A hook: along +x, a tight turn, back along -x 0.2 above.
        let pts = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.4, 0.0, 0.0),
            Vec3::new(0.8, 0.0, 0.0),
            Vec3::new(1.0, 0.03, 0.0),
            Vec3::new(1.08, 0.1, 0.0),
            Vec3::new(1.0, 0.17, 0.0),
            Vec3::new(0.8, 0.2, 0.0),
            Vec3::new(0.5, 0.2, 0.0),
            Vec3::new(0.2, 0.2, 0.0),
        ];
        let c = CubicBSpline::interpolate(&pts);
        // Closer to the upper (later) branch: 0.05 vs ~0.13.
        let p = Vec3::new(0.5, 0.15, 0.0);
        let t = c.closest_param(p);
        assert!(t > 0.6, "t = {t}");
        assert!((c.eval(t).y - 0.2).abs() < 0.01);
        // Closer to the lower branch.
        let t = c.closest_param(Vec3::new(0.5, 0.04, 0.0));
        assert!(t < 0.4, "t = {t}");
        // And against brute force for points all around the curl.
        for i in 0..30 {
            for j in 0..12 {
                let p = Vec3::new(
                    -0.1 + 1.3 * i as f32 / 29.0,
                    -0.1 + 0.4 * j as f32 / 11.0,
                    0.02,
                );
                let t = c.closest_param(p);
                let (_, d_bf) = brute_force_closest(&c, p);
                assert!(c.eval(t).distance(p) <= d_bf + 1e-6, "p = {p:?}");
            }
        }
    }

    #[test]
    fn closest_param_matches_brute_force_on_a_spiral() {
        let pts: Vec<Vec3> = (0..25)
            .map(|k| {
                let a = TAU * 1.8 * k as f32 / 24.0;
                let r = 1.0 + 0.15 * a;
                Vec3::new(r * a.cos(), r * a.sin(), 0.05 * a)
            })
            .collect();
        let c = CubicBSpline::interpolate(&pts);
        for i in 0..15 {
            for j in 0..15 {
                let p = Vec3::new(
                    -3.0 + 6.0 * i as f32 / 14.0,
                    -3.0 + 6.0 * j as f32 / 14.0,
                    0.3,
                );
                let t = c.closest_param(p);
                assert!((0.0..=1.0).contains(&t));
                let (_, d_bf) = brute_force_closest(&c, p);
                assert!(c.eval(t).distance(p) <= d_bf + 1e-5, "p = {p:?}");
            }
        }
    }

    #[test]
    fn closest_param_on_two_point_segment() {
        let c = CubicBSpline::interpolate(&[Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)]);
        assert!((c.closest_param(Vec3::new(0.5, 1.0, -1.0)) - 0.25).abs() < 1e-6);
        assert_eq!(c.closest_param(Vec3::new(-1.0, 1.0, 0.0)), 0.0);
        assert_eq!(c.closest_param(Vec3::new(3.0, 1.0, 0.0)), 1.0);
    }

    #[test]
    fn coincident_consecutive_points_are_nudged_apart() {
        let mut pts = s_curve_points(8);
        pts.insert(4, pts[4]);
        pts.insert(0, pts[0]);
        let m = InterpolationMatrix::chord_length(&pts);
        assert!(m.params().windows(2).all(|w| w[1] > w[0]));
        let c = CubicBSpline::interpolate_with(&m, &pts);
        for (&u, &q) in m.params().iter().zip(&pts) {
            assert_close(c.eval(u), q, 1e-4, "duplicate data point");
        }
        // No wild excursion between the duplicates.
        for i in 0..=1000 {
            let v = c.eval(i as f32 / 1000.0);
            assert!(v.is_finite() && v.length() < 2.0, "{v:?}");
        }
    }

    #[test]
    fn all_coincident_points_give_a_constant_curve() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let c = CubicBSpline::interpolate(&[p; 5]);
        for i in 0..=10 {
            assert_close(c.eval(i as f32 / 10.0), p, 1e-6, "constant");
            assert_close(c.derivative(i as f32 / 10.0), Vec3::ZERO, 1e-5, "C'");
        }
        // Every parameter is equally close; any answer in [0, 1] will do.
        let t = c.closest_param(Vec3::ZERO);
        assert!((0.0..=1.0).contains(&t));
        assert_close(c.eval(t), p, 1e-6, "closest on a constant curve");
    }

    #[test]
    fn end_params_are_snapped() {
        let m = InterpolationMatrix::from_params(&[1e-6, 0.5, 0.99999]);
        assert_eq!(m.params(), &[0.0, 0.5, 1.0]);
    }

    #[test]
    #[should_panic(expected = "at least 2 points")]
    fn one_point_panics() {
        let _ = CubicBSpline::interpolate(&[Vec3::ONE]);
    }

    #[test]
    #[should_panic(expected = "strictly increasing")]
    fn repeated_params_panic() {
        let _ = InterpolationMatrix::from_params(&[0.0, 0.5, 0.5, 1.0]);
    }

    #[test]
    #[should_panic(expected = "strictly increasing")]
    fn nan_params_panic() {
        let _ = InterpolationMatrix::from_params(&[0.0, f32::NAN, 1.0]);
    }

    #[test]
    #[should_panic(expected = "must be 1")]
    fn params_not_ending_at_one_panic() {
        let _ = InterpolationMatrix::from_params(&[0.0, 0.5, 0.9]);
    }

    #[test]
    #[should_panic(expected = "built for 4 points")]
    fn update_with_wrong_length_panics() {
        let pts = s_curve_points(4);
        let m = InterpolationMatrix::chord_length(&pts);
        let mut c = CubicBSpline::interpolate_with(&m, &pts);
        c.update(&m, &pts[..3]);
    }
}

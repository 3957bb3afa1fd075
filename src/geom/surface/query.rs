//! Geometric queries on a [`BSplineSurface`]: orthogonal projection
//! ([`BSplineSurface::project`]) and ray casting
//! ([`BSplineSurface::raycast`]), both evaluated in `f64`.

use glam::{DVec3, Vec3};

use super::{basis_ders, clamp_param64, BSplineSurface};
use crate::geom::bspline::ders_basis_funs;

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

impl BSplineSurface {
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

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;
    use crate::geom::testing::assert_close;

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
}

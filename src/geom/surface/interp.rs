//! Interpolating a grid: the fixed part ([`SurfaceInterpolation`]: the
//! averaged chord-length parameters and the two curve matrices) and the
//! two-sweep solve ([`BSplineSurface::interpolate`],
//! [`BSplineSurface::update`]).

use glam::Vec3;

use super::BSplineSurface;
use crate::geom::bspline::InterpolationMatrix;

/// Shortest gap between consecutive averaged parameters, as a fraction of
/// the mean gap; shorter gaps (coincident grid lines) are widened to it so
/// the parameters stay strictly increasing (as
/// [`InterpolationMatrix::chord_length`] does for curves).
const MIN_PARAM_GAP_FRACTION: f64 = 1e-3;

/// A grid line shorter than this fraction of the longest line of its
/// direction is degenerate (e.g. the row of a pole) and left out of the
/// parameter average, as P&T §9.2.5 prescribes for zero-length lines.
const DEGENERATE_LINE_FRACTION: f64 = 1e-6;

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

#[cfg(test)]
mod tests {
    use super::super::testing::*;
    use super::*;
    use crate::geom::testing::assert_close;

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
}

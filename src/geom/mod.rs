//! General geometry: nothing here knows about hands.
//!
//! - [`bspline`]: cubic B-spline curve interpolation with chord-length
//!   parametrisation, evaluation, derivatives and closest-point queries.
//! - [`quat_curve`]: unit-quaternion curves through key orientations.
//! - [`frame`]: rigid frames (rotation + origin).
//! - [`shape`]: simple solids by their signed distance.

pub mod bspline;
pub mod frame;
pub mod quat_curve;
pub mod shape;
pub mod surface;

pub use bspline::{CubicBSpline, InterpolationMatrix};
pub use frame::Frame;
pub use quat_curve::{QuatCurve, QuatInterpolation, SegmentSlerp};
pub use surface::{BSplineSurface, SurfaceInterpolation};

/// Helpers shared by the geometry tests.
#[cfg(test)]
pub(crate) mod testing {
    use glam::Vec3;

    /// Asserts `|a − b| ≤ tol`, naming `what`.
    #[track_caller]
    pub fn assert_close(a: Vec3, b: Vec3, tol: f32, what: &str) {
        assert!(
            (a - b).length() <= tol,
            "{what}: {a:?} vs {b:?} (|Δ| = {:e})",
            (a - b).length()
        );
    }
}

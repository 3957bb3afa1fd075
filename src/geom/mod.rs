//! General geometry: nothing here knows about hands.
//!
//! - [`bspline`]: cubic B-spline curve interpolation with chord-length
//!   parametrisation, evaluation, derivatives and closest-point queries.
//! - [`quat_curve`]: unit-quaternion curves through key orientations.
//! - [`frame`]: rigid frames (rotation + origin).

pub mod bspline;
pub mod frame;
pub mod quat_curve;
pub mod surface;

pub use bspline::{CubicBSpline, InterpolationMatrix};
pub use frame::Frame;
pub use quat_curve::{QuatCurve, QuatInterpolation};
pub use surface::{BSplineSurface, SurfaceInterpolation};

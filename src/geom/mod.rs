//! General geometry: nothing here knows about hands.
//!
//! - [`bspline`]: cubic B-spline curve interpolation with chord-length
//!   parametrisation, evaluation, derivatives and closest-point queries.
//! - [`surface`]: bicubic B-spline surfaces interpolating a grid, with
//!   closest-point and ray queries.
//! - [`quat_curve`]: unit-quaternion curves through key orientations.
//! - [`frame`]: rigid frames (rotation + origin).
//! - [`sdf`]: signed distance primitives (round cones, ellipsoids, and the
//!   simple solids objects are made of).
//! - [`isosurface`]: meshing the zero set of a signed distance field.
//! - [`intersect`]: exact triangle–triangle intersection and the
//!   intersecting pairs of a mesh.
//! - [`weld`]: which vertices of a mesh share a position.

pub mod bspline;
pub mod frame;
pub mod intersect;
pub mod isosurface;
pub mod quat_curve;
pub mod sdf;
pub mod surface;
pub mod weld;

pub use bspline::{CubicBSpline, InterpolationMatrix};
pub use frame::Frame;
pub use quat_curve::{QuatCurve, QuatInterpolation, SegmentSlerp};
pub use surface::{BSplineSurface, SurfaceInterpolation};

#[cfg(test)]
pub(crate) mod testing;

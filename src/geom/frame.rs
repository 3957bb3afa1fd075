//! Rigid frames: a rotation followed by a translation.

use glam::{Mat3, Quat, Vec3};

/// A rigid frame: rotation then translation, `world = rotation · local + origin`.
///
/// The columns of the rotation matrix are the frame's axes in world space
/// ([`x_axis`](Self::x_axis), [`y_axis`](Self::y_axis),
/// [`z_axis`](Self::z_axis)); `origin` is where the frame's origin lies in
/// world space. `rotation` is expected to be a unit quaternion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Orientation of the frame's axes in world space (unit).
    pub rotation: Quat,
    /// Position of the frame's origin in world space.
    pub origin: Vec3,
}

impl Default for Frame {
    #[inline]
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Frame {
    /// The world frame: no rotation, origin at zero.
    pub const IDENTITY: Frame = Frame {
        rotation: Quat::IDENTITY,
        origin: Vec3::ZERO,
    };

    /// A frame with the given (unit) rotation and origin.
    #[inline]
    #[must_use]
    pub const fn new(rotation: Quat, origin: Vec3) -> Self {
        Self { rotation, origin }
    }

    /// The frame whose axes in world space are `x`, `y`, `z`.
    ///
    /// The axes are expected to be orthonormal and right-handed; they are
    /// re-orthonormalised by Gram–Schmidt starting from `z` and then `y`
    /// (`z` keeps its direction, `y` loses its `z` component, and
    /// `x = y × z`), so `x` only matters as a fallback: if `z` is zero it
    /// is rebuilt as `x × y`, and if `y` is (nearly) parallel to `z` it is
    /// rebuilt as `z × x`. If the input gives no usable direction at all,
    /// an arbitrary orthonormal completion is used. The result is always a
    /// proper rotation, so left-handed input has its `x` flipped.
    #[must_use]
    pub fn from_axes(x: Vec3, y: Vec3, z: Vec3, origin: Vec3) -> Self {
        // Relative threshold below which a direction is considered lost.
        const EPS: f32 = 1e-6;
        let z = z
            .try_normalize()
            .or_else(|| x.cross(y).try_normalize())
            .unwrap_or(Vec3::Z);
        let y_perp = y - z * y.dot(z);
        let y = if y_perp.length_squared() > EPS * EPS * y.length_squared().max(f32::MIN_POSITIVE) {
            y_perp.normalize()
        } else {
            // y is unusable: take the part of x orthogonal to z, turned by
            // 90° about z (z × x ⟂ z, and x = y × z holds for it).
            z.cross(x)
                .try_normalize()
                .unwrap_or_else(|| z.any_orthonormal_vector())
        };
        let x = y.cross(z);
        let rotation = Quat::from_mat3(&Mat3::from_cols(x, y, z)).normalize();
        Self { rotation, origin }
    }

    /// A point given in this frame, expressed in world space.
    #[inline]
    #[must_use]
    pub fn to_world(&self, local: Vec3) -> Vec3 {
        self.rotation * local + self.origin
    }

    /// A world-space point, expressed in this frame.
    #[inline]
    #[must_use]
    pub fn to_local(&self, world: Vec3) -> Vec3 {
        // The inverse of a unit quaternion is its conjugate.
        self.rotation.conjugate() * (world - self.origin)
    }

    /// A direction given in this frame, expressed in world space (rotation
    /// only).
    #[inline]
    #[must_use]
    pub fn dir_to_world(&self, v: Vec3) -> Vec3 {
        self.rotation * v
    }

    /// A world-space direction, expressed in this frame (rotation only).
    #[inline]
    #[must_use]
    pub fn dir_to_local(&self, v: Vec3) -> Vec3 {
        self.rotation.conjugate() * v
    }

    /// The frame's x axis in world space.
    #[inline]
    #[must_use]
    pub fn x_axis(&self) -> Vec3 {
        self.rotation * Vec3::X
    }

    /// The frame's y axis in world space.
    #[inline]
    #[must_use]
    pub fn y_axis(&self) -> Vec3 {
        self.rotation * Vec3::Y
    }

    /// The frame's z axis in world space.
    #[inline]
    #[must_use]
    pub fn z_axis(&self) -> Vec3 {
        self.rotation * Vec3::Z
    }

    /// Composition `self ∘ child`: `child` is expressed in `self`, the
    /// result in `self`'s parent, so
    /// `self.mul(&child).to_world(p) == self.to_world(child.to_world(p))`.
    #[inline]
    #[must_use]
    pub fn mul(&self, child: &Frame) -> Frame {
        Frame {
            rotation: (self.rotation * child.rotation).normalize(),
            origin: self.to_world(child.origin),
        }
    }

    /// The inverse frame: `self.inverse().to_world(p) == self.to_local(p)`.
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Frame {
        // world = R local + o  ⇒  local = R⁻¹ world - R⁻¹ o.
        let rotation = self.rotation.conjugate();
        Frame {
            rotation,
            origin: -(rotation * self.origin),
        }
    }

    /// Interpolation from `self` (`s = 0`) to `o` (`s = 1`): the origin
    /// linearly, the rotation by slerp along the shorter arc.
    #[inline]
    #[must_use]
    pub fn lerp(&self, o: &Frame, s: f32) -> Frame {
        Frame {
            rotation: self.rotation.slerp(o.rotation, s),
            origin: self.origin.lerp(o.origin, s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::EulerRot;

    fn frame_a() -> Frame {
        Frame::new(
            Quat::from_euler(EulerRot::XYZ, 0.4, -1.1, 2.3),
            Vec3::new(1.0, -2.0, 0.5),
        )
    }

    fn frame_b() -> Frame {
        Frame::new(
            Quat::from_axis_angle(Vec3::new(0.3, 1.0, -0.2).normalize(), 0.9),
            Vec3::new(-0.3, 0.7, 2.0),
        )
    }

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    fn same_frame(a: &Frame, b: &Frame) -> bool {
        a.rotation.dot(b.rotation).abs() > 1.0 - 1e-6 && close(a.origin, b.origin)
    }

    const POINTS: [Vec3; 4] = [
        Vec3::ZERO,
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(-0.5, 0.1, -4.0),
        Vec3::new(0.0, -1.0, 0.2),
    ];

    #[test]
    fn local_world_round_trip() {
        let f = frame_a();
        for p in POINTS {
            assert!(close(f.to_local(f.to_world(p)), p));
            assert!(close(f.to_world(f.to_local(p)), p));
            assert!(close(f.dir_to_local(f.dir_to_world(p)), p));
        }
        assert!(close(f.to_world(Vec3::ZERO), f.origin));
        assert_eq!(Frame::IDENTITY.to_world(POINTS[1]), POINTS[1]);
        assert_eq!(Frame::default(), Frame::IDENTITY);
    }

    #[test]
    fn axes_are_rotation_columns() {
        let f = frame_a();
        let m = Mat3::from_quat(f.rotation);
        assert!(close(f.x_axis(), m.x_axis));
        assert!(close(f.y_axis(), m.y_axis));
        assert!(close(f.z_axis(), m.z_axis));
        assert!(close(f.to_world(Vec3::X), f.origin + f.x_axis()));
        assert!(close(f.x_axis().cross(f.y_axis()), f.z_axis()));
    }

    #[test]
    fn mul_composes_and_inverse_undoes() {
        let (a, b) = (frame_a(), frame_b());
        let ab = a.mul(&b);
        for p in POINTS {
            assert!(close(ab.to_world(p), a.to_world(b.to_world(p))));
            assert!(close(a.inverse().to_world(p), a.to_local(p)));
        }
        assert!(same_frame(&a.mul(&a.inverse()), &Frame::IDENTITY));
        assert!(same_frame(&a.inverse().mul(&a), &Frame::IDENTITY));
        assert!(same_frame(&a.inverse().inverse(), &a));
        assert!(same_frame(&ab.inverse(), &b.inverse().mul(&a.inverse())));
        assert!(same_frame(&a.mul(&Frame::IDENTITY), &a));
    }

    #[test]
    fn from_axes_round_trip() {
        let f = frame_a();
        let g = Frame::from_axes(f.x_axis(), f.y_axis(), f.z_axis(), f.origin);
        assert!(same_frame(&f, &g));
        assert!(close(g.x_axis(), f.x_axis()));
    }

    #[test]
    fn from_axes_reorthonormalises_z_then_y() {
        // Slightly skewed, unnormalised axes.
        let z = Vec3::new(0.0, 0.0, 2.0);
        let y = Vec3::new(0.1, 3.0, 0.4);
        let x = Vec3::new(5.0, 0.2, 0.0);
        let f = Frame::from_axes(x, y, z, Vec3::ONE);
        assert!(close(f.z_axis(), Vec3::Z));
        assert!(close(f.y_axis(), Vec3::new(0.1, 3.0, 0.0).normalize()));
        assert!(close(f.x_axis(), f.y_axis().cross(f.z_axis())));
        assert!((f.rotation.length() - 1.0).abs() < 1e-6);
        assert_eq!(f.origin, Vec3::ONE);
    }

    #[test]
    fn from_axes_degenerate_inputs() {
        // y parallel to z: rebuilt from x.
        let f = Frame::from_axes(Vec3::X, Vec3::Z, Vec3::Z, Vec3::ZERO);
        assert!(close(f.x_axis(), Vec3::X));
        assert!(close(f.y_axis(), Vec3::Y));
        assert!(close(f.z_axis(), Vec3::Z));
        // z zero: rebuilt as x × y.
        let f = Frame::from_axes(Vec3::Y, Vec3::Z, Vec3::ZERO, Vec3::ZERO);
        assert!(close(f.z_axis(), Vec3::X));
        assert!(close(f.x_axis(), Vec3::Y));
        // Nothing usable: still a rotation.
        let f = Frame::from_axes(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
        assert!((f.rotation.length() - 1.0).abs() < 1e-6);
        assert!(close(f.x_axis().cross(f.y_axis()), f.z_axis()));
        // Left-handed input: x is flipped to make a proper rotation.
        let f = Frame::from_axes(-Vec3::X, Vec3::Y, Vec3::Z, Vec3::ZERO);
        assert!(close(f.x_axis(), Vec3::X));
    }

    #[test]
    fn lerp_interpolates_origin_and_rotation() {
        let (a, b) = (frame_a(), frame_b());
        assert!(same_frame(&a.lerp(&b, 0.0), &a));
        assert!(same_frame(&a.lerp(&b, 1.0), &b));
        let m = a.lerp(&b, 0.5);
        assert!(close(m.origin, 0.5 * (a.origin + b.origin)));
        let half = a.rotation.angle_between(m.rotation);
        assert!((half - 0.5 * a.rotation.angle_between(b.rotation)).abs() < 1e-4);
        // Short way even if b's quaternion has the other sign.
        let nb = Frame::new(-b.rotation, b.origin);
        assert!(same_frame(&a.lerp(&nb, 0.5), &m));
    }
}

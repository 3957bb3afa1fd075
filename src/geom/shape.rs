//! Simple solids by their signed distance: balls, half-spaces, capsules.

use glam::Vec3;

/// A simple solid: a ball, a half-space or a capsule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A ball.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// A half-space (a table): solid below the plane.
    Plane {
        /// A point on it.
        point: Vec3,
        /// Unit normal, out of the solid.
        normal: Vec3,
    },
    /// A segment swept by a sphere.
    Capsule {
        /// One end of the axis.
        a: Vec3,
        /// The other.
        b: Vec3,
        /// Radius.
        radius: f32,
    },
}

impl Shape {
    /// Signed distance of `p` from the surface (negative inside) and the
    /// outward unit normal of the closest surface point.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> (f32, Vec3) {
        match *self {
            Shape::Sphere { center, radius } => {
                let d = p - center;
                let l = d.length();
                let n = if l > 1e-12 { d / l } else { Vec3::Y };
                (l - radius, n)
            }
            Shape::Plane { point, normal } => ((p - point).dot(normal), normal),
            Shape::Capsule { a, b, radius } => {
                let ab = b - a;
                let s = ((p - a).dot(ab) / ab.length_squared().max(1e-20)).clamp(0.0, 1.0);
                Shape::Sphere {
                    center: a + ab * s,
                    radius,
                }
                .distance(p)
            }
        }
    }

    /// The same shape moved so that its reference point (a sphere's centre,
    /// a plane's point, a capsule's midpoint) is at `to`.
    #[must_use]
    pub fn translated(&self, to: Vec3) -> Shape {
        match *self {
            Shape::Sphere { radius, .. } => Shape::Sphere { center: to, radius },
            Shape::Plane { normal, .. } => Shape::Plane { point: to, normal },
            Shape::Capsule { a, b, radius } => {
                let half = (b - a) * 0.5;
                Shape::Capsule {
                    a: to - half,
                    b: to + half,
                    radius,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_distances() {
        let s = Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let (d, n) = s.distance(Vec3::new(0.0, 2.0, 0.0));
        assert!((d - 1.0).abs() < 1e-6 && (n - Vec3::Y).length() < 1e-6);
        let p = Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
        };
        assert!((p.distance(Vec3::new(3.0, -0.5, 1.0)).0 + 0.5).abs() < 1e-6);
        let c = Shape::Capsule {
            a: Vec3::ZERO,
            b: Vec3::X,
            radius: 0.5,
        };
        assert!((c.distance(Vec3::new(0.5, 1.0, 0.0)).0 - 0.5).abs() < 1e-6);
        assert!((c.distance(Vec3::new(2.0, 0.0, 0.0)).0 - 0.5).abs() < 1e-6);
    }

    #[test]
    fn translated_moves_the_reference_point() {
        let c = Shape::Capsule {
            a: Vec3::ZERO,
            b: Vec3::X,
            radius: 0.5,
        };
        assert_eq!(
            c.translated(Vec3::Y),
            Shape::Capsule {
                a: Vec3::new(-0.5, 1.0, 0.0),
                b: Vec3::new(0.5, 1.0, 0.0),
                radius: 0.5
            }
        );
    }
}

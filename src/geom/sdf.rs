//! Signed distance primitives: shapes given by a field that is negative
//! inside, zero on the surface and close to the distance near it.
//!
//! - [`RoundCone`] and [`Ellipsoid`], for building fields by smooth minima
//!   and meshing them ([`crate::geom::isosurface`]). Each has a bounding
//!   ball with a factor bounding the field from below outside it, so that a
//!   caller can tell where a shape cannot matter.
//! - [`Shape`]: simple solids (a ball, a half-space, a capsule) by their
//!   exact signed distance and outward normal, for contact tests.

use glam::Vec3;

/// A round cone (tapered capsule) between two balls, with an elliptic
/// cross-section: squeezed across its axis in one direction.
#[derive(Clone, Copy, Debug)]
pub struct RoundCone {
    a: Vec3,
    u: Vec3,
    v: Vec3,
    w: Vec3,
    len: f32,
    ra: f32,
    rb: f32,
    inv_flat: f32,
    scale: f32,
    sin: f32,
    cos: f32,
}

impl RoundCone {
    /// The round cone from `a` (radius `ra`) to `b` (radius `rb`), its
    /// cross-section squeezed to `flat` (≤ 1) of its width along the
    /// direction of `squeeze` (made perpendicular to the axis).
    #[must_use]
    pub fn new(a: Vec3, b: Vec3, ra: f32, rb: f32, squeeze: Vec3, flat: f32) -> Self {
        let len = a.distance(b);
        let w = (b - a) / len;
        let v = (squeeze - w * squeeze.dot(w)).normalize();
        let u = v.cross(w);
        let sin = (ra - rb) / len;
        Self {
            a,
            u,
            v,
            w,
            len,
            ra,
            rb,
            inv_flat: 1.0 / flat,
            // The squeezed distance is exact in the squeezed space; halfway
            // between its two bounds in real space.
            scale: 0.5 * (1.0 + flat),
            sin,
            cos: (1.0 - sin * sin).sqrt(),
        }
    }

    /// The field at `p`.
    #[inline]
    #[must_use]
    pub fn eval(&self, p: Vec3) -> f32 {
        // Quilez's round cone, in the cone's frame (axis `w`).
        let q = p - self.a;
        let x = q.dot(self.u);
        let y = q.dot(self.v) * self.inv_flat;
        let z = q.dot(self.w);
        let r = (x * x + y * y).sqrt();
        let k = -self.sin * r + self.cos * z;
        let d = if k < 0.0 {
            (r * r + z * z).sqrt() - self.ra
        } else if k > self.cos * self.len {
            let dz = z - self.len;
            (r * r + dz * dz).sqrt() - self.rb
        } else {
            r * self.cos + z * self.sin - self.ra
        };
        d * self.scale
    }

    /// A ball `(centre, radius)` holding the cone, and a factor `f` such
    /// that the field is at least `f` times the distance to the ball.
    #[must_use]
    pub fn bound(&self) -> (Vec3, f32, f32) {
        (
            self.a + self.w * (0.5 * self.len),
            0.5 * self.len + self.ra.max(self.rb),
            0.9 * self.scale,
        )
    }
}

/// An ellipsoid with semi-axes `r` along the orthonormal `axes`.
#[derive(Clone, Copy, Debug)]
pub struct Ellipsoid {
    c: Vec3,
    axes: [Vec3; 3],
    inv_r: Vec3,
    inv_r2: Vec3,
    r_min: f32,
    r_max: f32,
}

impl Ellipsoid {
    /// The ellipsoid centred at `c` with semi-axes `r` along the
    /// orthonormal `axes`.
    #[must_use]
    pub fn new(c: Vec3, axes: [Vec3; 3], r: Vec3) -> Self {
        Self {
            c,
            axes,
            inv_r: r.recip(),
            inv_r2: (r * r).recip(),
            r_min: r.min_element(),
            r_max: r.max_element(),
        }
    }

    /// An ellipsoid whose first axis is `along` and whose second lies in the
    /// plane of `along` and `up`, closest to `up`.
    #[must_use]
    pub fn oriented(c: Vec3, along: Vec3, up: Vec3, r: Vec3) -> Self {
        let a0 = along.normalize();
        let a1 = (up - a0 * up.dot(a0)).normalize();
        Self::new(c, [a0, a1, a0.cross(a1)], r)
    }

    /// The field at `p`.
    #[inline]
    #[must_use]
    pub fn eval(&self, p: Vec3) -> f32 {
        // Quilez's ellipsoid bound k0 (k0 − 1) / k1, accurate near the surface.
        let q = p - self.c;
        let l = Vec3::new(
            q.dot(self.axes[0]),
            q.dot(self.axes[1]),
            q.dot(self.axes[2]),
        );
        let k0 = (l * self.inv_r).length();
        let k1 = (l * self.inv_r2).length();
        if k1 < 1e-12 {
            -self.r_min
        } else {
            k0 * (k0 - 1.0) / k1
        }
    }

    /// A ball `(centre, radius)` holding the ellipsoid, and a factor `f`
    /// such that the field is at least `f` times the distance to the ball
    /// (Quilez's bound is at least `r_min / r_max` times the distance).
    #[must_use]
    pub fn bound(&self) -> (Vec3, f32, f32) {
        (self.c, self.r_max, 0.95 * self.r_min / self.r_max)
    }
}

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

    /// Points on a lattice around the origin.
    fn lattice(half: f32, n: i32) -> impl Iterator<Item = Vec3> {
        let s = half / n as f32;
        (-n..=n).flat_map(move |i| {
            (-n..=n).flat_map(move |j| {
                (-n..=n).map(move |k| Vec3::new(i as f32, j as f32, k as f32) * s)
            })
        })
    }

    #[test]
    fn an_unsqueezed_round_cone_is_a_distance() {
        let c = RoundCone::new(
            Vec3::ZERO,
            Vec3::new(0.0, 10.0, 0.0),
            3.0,
            2.0,
            Vec3::Z,
            1.0,
        );
        // Beyond each end, on the axis; across the middle.
        assert!((c.eval(Vec3::new(0.0, -5.0, 0.0)) - 2.0).abs() < 1e-5);
        assert!((c.eval(Vec3::new(0.0, 15.0, 0.0)) - 3.0).abs() < 1e-5);
        assert!(c.eval(Vec3::new(0.0, 5.0, 0.0)) < -2.0);
        let side = c.eval(Vec3::new(4.0, 5.0, 0.0));
        assert!(side > 1.0 && side < 1.6, "{side}");
    }

    #[test]
    fn a_squeezed_round_cone_is_thinner_along_the_squeeze() {
        let c = RoundCone::new(
            Vec3::ZERO,
            Vec3::new(0.0, 10.0, 0.0),
            3.0,
            3.0,
            Vec3::Z,
            0.5,
        );
        let mid = Vec3::new(0.0, 5.0, 0.0);
        assert!(c.eval(mid + Vec3::X * 2.9) < 0.0);
        assert!(c.eval(mid + Vec3::Z * 1.4) < 0.0);
        assert!(c.eval(mid + Vec3::Z * 1.6) > 0.0);
    }

    #[test]
    fn an_ellipsoid_has_its_semi_axes() {
        let e = Ellipsoid::oriented(
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::Y,
            Vec3::Z,
            Vec3::new(4.0, 2.0, 1.0),
        );
        let c = Vec3::new(1.0, 2.0, 3.0);
        for (dir, r) in [(Vec3::Y, 4.0), (Vec3::Z, 2.0), (Vec3::X, 1.0)] {
            assert!(e.eval(c + dir * r).abs() < 1e-5, "{dir}");
            assert!(e.eval(c + dir * (r * 0.9)) < 0.0);
            assert!(e.eval(c + dir * (r * 1.1)) > 0.0);
        }
        assert_eq!(e.eval(c), -1.0);
    }

    /// Checks that `f` is at least `factor` times the distance to the ball
    /// `(centre, radius)` outside it, on a lattice.
    fn check_bound(
        name: &str,
        f: impl Fn(Vec3) -> f32,
        (centre, radius, factor): (Vec3, f32, f32),
    ) {
        for p in lattice(20.0, 12) {
            let d = p.distance(centre) - radius;
            if d > 0.0 {
                assert!(
                    f(p) >= factor * d,
                    "{name} at {p}: {} < {factor} × {d}",
                    f(p)
                );
            }
        }
    }

    #[test]
    fn the_fields_respect_their_bounds() {
        let c = RoundCone::new(Vec3::X, Vec3::new(2.0, 6.0, -1.0), 3.0, 1.5, Vec3::Z, 0.8);
        check_bound("cone", |p| c.eval(p), c.bound());
        let e = Ellipsoid::oriented(Vec3::Y, Vec3::X, Vec3::Z, Vec3::new(5.0, 2.0, 3.0));
        check_bound("ellipsoid", |p| e.eval(p), e.bound());
    }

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

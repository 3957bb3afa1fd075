//! Unit-quaternion curves through key orientations.
//!
//! A [`QuatCurve`] passes through key rotations `q_i` at parameters `ū_i`
//! on `[0, 1]`, either piecewise by spherical linear interpolation
//! ([`QuatInterpolation::Linear`]) or by a cubic B-spline through the keys
//! in `R⁴` projected back onto the unit sphere
//! ([`QuatInterpolation::Smooth`]).
//!
//! `q` and `-q` are the same rotation, so before interpolating, the keys are
//! sign-aligned: each is negated if needed so that `q_{i-1}·q_i ≥ 0`. The
//! curve then takes the short way between consecutive keys.

use glam::{Quat, Vec4};

use super::bspline::{validated_params, CubicBSpline, InterpolationMatrix};

/// How a [`QuatCurve`] interpolates between its keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum QuatInterpolation {
    /// The paper's choice: slerp between consecutive keys. Constant angular
    /// velocity within a segment, but it jumps at the keys (`C⁰`).
    #[default]
    Linear,
    /// `C²` option: a cubic B-spline through the sign-aligned keys in `R⁴`
    /// at the given parameters, normalised. The result is as
    /// smooth as the spline wherever it stays away from the origin, so the
    /// angular velocity is continuous at the keys. Not constant speed.
    Smooth,
}

/// A unit-quaternion curve through key orientations at given parameters on
/// `[0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuatCurve {
    mode: QuatInterpolation,
    params: Vec<f32>,
    /// Unit, sign-aligned keys.
    keys: Vec<Quat>,
    /// Present in [`QuatInterpolation::Smooth`] mode only.
    smooth: Option<SmoothPart>,
}

/// The B-spline machinery of [`QuatInterpolation::Smooth`].
#[derive(Clone, Debug, PartialEq)]
struct SmoothPart {
    matrix: InterpolationMatrix,
    spline: CubicBSpline<Vec4>,
    /// The keys as `Vec4`, reused by [`QuatCurve::update`].
    scratch: Vec<Vec4>,
}

impl QuatCurve {
    /// The curve through `keys[i]` at `params[i]`.
    ///
    /// Keys are normalised and sign-aligned (see the module docs). In
    /// [`Smooth`](QuatInterpolation::Smooth) mode the curve builds its own
    /// [`InterpolationMatrix`] from `params`, so later
    /// [`update`](Self::update)s are cheap.
    ///
    /// # Panics
    ///
    /// If fewer than 2 keys are given, if `params` and `keys` differ in
    /// length, or if `params` are not strictly increasing from 0 to 1 (as
    /// for [`InterpolationMatrix::from_params`]).
    #[must_use]
    pub fn new(params: &[f32], keys: &[Quat], mode: QuatInterpolation) -> Self {
        assert_eq!(
            params.len(),
            keys.len(),
            "quaternion curve needs one parameter per key"
        );
        let mut aligned = keys.to_vec();
        align_keys(keys, &mut aligned);
        let (params, smooth) = match mode {
            QuatInterpolation::Linear => (validated_params(params), None),
            QuatInterpolation::Smooth => {
                let matrix = InterpolationMatrix::from_params(params);
                let scratch: Vec<Vec4> = aligned.iter().map(|&q| Vec4::from(q)).collect();
                let spline = CubicBSpline::interpolate_with(&matrix, &scratch);
                (
                    matrix.params().to_vec(),
                    Some(SmoothPart {
                        matrix,
                        spline,
                        scratch,
                    }),
                )
            }
        };
        Self {
            mode,
            params,
            keys: aligned,
            smooth,
        }
    }

    /// Replaces the keys, keeping the parameters and mode. Allocates
    /// nothing.
    ///
    /// # Panics
    ///
    /// If `keys.len()` differs from the number of parameters.
    pub fn update(&mut self, keys: &[Quat]) {
        assert_eq!(
            keys.len(),
            self.keys.len(),
            "quaternion curve built for {} keys, got {}",
            self.keys.len(),
            keys.len()
        );
        align_keys(keys, &mut self.keys);
        if let Some(s) = &mut self.smooth {
            for (v, &q) in s.scratch.iter_mut().zip(&self.keys) {
                *v = Vec4::from(q);
            }
            s.spline.update(&s.matrix, &s.scratch);
        }
    }

    /// The unit rotation at `t`, clamped to `[0, 1]`; equal to key `i` at
    /// `params()[i]` (up to its sign, chosen by alignment, and rounding in
    /// `Smooth` mode).
    #[must_use]
    pub fn eval(&self, t: f32) -> Quat {
        let t = t.clamp(0.0, 1.0);
        if let Some(s) = &self.smooth {
            let v = s.spline.eval(t);
            // The spline through unit keys only nears the origin if
            // consecutive keys are nearly opposite rotations (≈ 180° apart);
            // fall back to slerp there rather than normalise noise.
            if v.length_squared() > 1e-6 {
                return Quat::from_vec4(v.normalize());
            }
        }
        self.slerp_at(t)
    }

    /// The segment `i` (between keys `i` and `i + 1`) and the fraction
    /// `s ∈ [0, 1]` in it of parameter `t`: fixed for a fixed `t`, whatever
    /// the keys.
    #[must_use]
    pub fn segment_of(&self, t: f32) -> (usize, f32) {
        let t = t.clamp(0.0, 1.0);
        // Segment i with params[i] ≤ t < params[i+1] (the last one for t = 1).
        let n = self.params.len();
        let i = self.params[1..n - 1].partition_point(|&u| u <= t);
        let (u0, u1) = (self.params[i], self.params[i + 1]);
        (i, ((t - u0) / (u1 - u0)).clamp(0.0, 1.0))
    }

    /// The slerp of segment `i` (see [`QuatCurve::segment_of`]), its angle
    /// found once for any number of fractions.
    #[must_use]
    pub fn segment(&self, i: usize) -> SegmentSlerp {
        SegmentSlerp::new(self.keys[i], self.keys[i + 1])
    }

    /// Whether the curve is the paper's piecewise slerp (the keys alone
    /// define it, segment by segment).
    #[must_use]
    pub fn is_piecewise_slerp(&self) -> bool {
        self.smooth.is_none()
    }

    /// Piecewise slerp at `t ∈ [0, 1]`.
    fn slerp_at(&self, t: f32) -> Quat {
        match self.segment_of(t) {
            (i, s) if s <= 0.0 => self.keys[i],
            (i, s) if s >= 1.0 => self.keys[i + 1],
            (i, s) => self.keys[i].slerp(self.keys[i + 1], s),
        }
    }

    /// The interpolation mode.
    #[inline]
    #[must_use]
    pub fn mode(&self) -> QuatInterpolation {
        self.mode
    }

    /// The key parameters, strictly increasing from 0 to 1.
    #[inline]
    #[must_use]
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// The keys as stored: unit and sign-aligned.
    #[inline]
    #[must_use]
    pub fn keys(&self) -> &[Quat] {
        &self.keys
    }
}

/// Slerp between two sign-aligned unit keys with their angle found once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentSlerp {
    q0: Vec4,
    q1: Vec4,
    theta: f32,
    /// `1 / sin θ`, or 0 where the keys are so close that a lerp does.
    inv_sin: f32,
}

impl SegmentSlerp {
    fn new(q0: Quat, q1: Quat) -> SegmentSlerp {
        let theta = q0.dot(q1).clamp(-1.0, 1.0).acos();
        SegmentSlerp {
            q0: Vec4::from(q0),
            q1: Vec4::from(q1),
            theta,
            inv_sin: if theta > 1e-4 { 1.0 / theta.sin() } else { 0.0 },
        }
    }

    /// The unit rotation at fraction `s ∈ [0, 1]`.
    #[must_use]
    pub fn at(&self, s: f32) -> Quat {
        let v = if self.inv_sin == 0.0 {
            self.q0.lerp(self.q1, s)
        } else {
            self.q0 * (((1.0 - s) * self.theta).sin() * self.inv_sin)
                + self.q1 * ((s * self.theta).sin() * self.inv_sin)
        };
        Quat::from_vec4(v.normalize())
    }
}

/// Writes `keys`, normalised and sign-aligned (`out[i-1]·out[i] ≥ 0`), to
/// `out`. The first key keeps its sign.
fn align_keys(keys: &[Quat], out: &mut [Quat]) {
    let mut prev: Option<Quat> = None;
    for (o, &k) in out.iter_mut().zip(keys) {
        let mut q = k.normalize();
        if let Some(p) = prev {
            if p.dot(q) < 0.0 {
                q = -q;
            }
        }
        *o = q;
        prev = Some(q);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::PI;
    use glam::Vec3;

    /// Rotation angle between two unit quaternions, accurate for small
    /// angles (unlike `acos` of the dot product).
    fn angle_between(a: Quat, b: Quat) -> f32 {
        let d = a.conjugate() * b;
        2.0 * Vec3::new(d.x, d.y, d.z).length().atan2(d.w.abs())
    }

    /// Angular velocity ω with q(t+h) ≈ exp(ω h) q(t), from a one-sided
    /// difference.
    fn angular_velocity(q0: Quat, q1: Quat, h: f32) -> Vec3 {
        let (axis, angle) = (q1 * q0.inverse()).to_axis_angle();
        let angle = if angle > PI { angle - 2.0 * PI } else { angle };
        axis * (angle / h)
    }

    fn sample_keys() -> (Vec<f32>, Vec<Quat>) {
        let params = vec![0.0, 0.2, 0.45, 0.7, 1.0];
        let keys = vec![
            Quat::IDENTITY,
            Quat::from_rotation_x(0.6),
            Quat::from_euler(glam::EulerRot::XYZ, 0.9, 0.5, -0.3),
            Quat::from_axis_angle(Vec3::new(1.0, 1.0, 0.0).normalize(), 1.4),
            Quat::from_rotation_z(0.8) * Quat::from_rotation_y(0.4),
        ];
        (params, keys)
    }

    fn same_rotation(a: Quat, b: Quat, tol: f32) -> bool {
        angle_between(a, b) <= tol
    }

    #[test]
    fn both_modes_pass_through_keys_and_stay_unit() {
        let (params, keys) = sample_keys();
        for mode in [QuatInterpolation::Linear, QuatInterpolation::Smooth] {
            let c = QuatCurve::new(&params, &keys, mode);
            assert_eq!(c.mode(), mode);
            assert_eq!(c.params(), &params[..]);
            for (&u, &k) in params.iter().zip(&keys) {
                assert!(same_rotation(c.eval(u), k, 1e-3), "{mode:?} at {u}");
            }
            for i in 0..=500 {
                let q = c.eval(i as f32 / 500.0);
                assert!(
                    (q.length() - 1.0).abs() < 1e-5,
                    "{mode:?}: |q| = {}",
                    q.length()
                );
            }
            assert_eq!(c.eval(-1.0), c.eval(0.0));
            assert_eq!(c.eval(2.0), c.eval(1.0));
        }
    }

    #[test]
    fn linear_is_exact_at_keys_and_slerps_at_midpoints() {
        let (params, keys) = sample_keys();
        let c = QuatCurve::new(&params, &keys, QuatInterpolation::Linear);
        for (i, &u) in params.iter().enumerate() {
            assert_eq!(c.eval(u), c.keys()[i]);
        }
        for i in 0..keys.len() - 1 {
            let mid = 0.5 * (params[i] + params[i + 1]);
            let expect = keys[i].slerp(keys[i + 1], 0.5);
            assert!(same_rotation(c.eval(mid), expect, 1e-5));
            // The midpoint is equidistant from both keys.
            let (a, b) = (
                angle_between(c.eval(mid), keys[i]),
                angle_between(c.eval(mid), keys[i + 1]),
            );
            assert!((a - b).abs() < 1e-4);
        }
    }

    #[test]
    fn flipped_key_sign_takes_the_short_way() {
        let params = [0.0, 0.5, 1.0];
        let keys = [
            Quat::IDENTITY,
            -Quat::from_rotation_y(0.8),
            Quat::from_rotation_y(1.6),
        ];
        for mode in [QuatInterpolation::Linear, QuatInterpolation::Smooth] {
            let c = QuatCurve::new(&params, &keys, mode);
            assert!(c.keys().windows(2).all(|w| w[0].dot(w[1]) >= 0.0));
            for i in 0..=100 {
                let t = i as f32 / 100.0;
                let q = c.eval(t);
                // About y, by an angle within [0, 1.6]: no detour the long
                // way round (which would pass through angles near 2π).
                assert!(Vec3::new(q.x, q.y, q.z).cross(Vec3::Y).length() < 1e-5);
                assert!(
                    angle_between(q, Quat::IDENTITY) <= 1.6 + 1e-4,
                    "{mode:?} at {t}"
                );
                assert!(angle_between(q, Quat::from_rotation_y(1.6)) <= 1.6 + 1e-4);
                if mode == QuatInterpolation::Linear {
                    // Keys equally spaced in angle: exactly rotation by 1.6 t.
                    assert!(same_rotation(q, Quat::from_rotation_y(1.6 * t), 1e-5));
                }
            }
        }
    }

    #[test]
    fn rotations_about_a_fixed_axis_stay_about_it() {
        let axis = Vec3::new(1.0, -2.0, 0.5).normalize();
        let params = [0.0, 0.15, 0.4, 0.6, 0.85, 1.0];
        let angles = [0.0, 0.3, 1.2, 1.5, 2.6, 3.0];
        let keys: Vec<Quat> = angles
            .iter()
            .map(|&a| Quat::from_axis_angle(axis, a))
            .collect();
        for mode in [QuatInterpolation::Linear, QuatInterpolation::Smooth] {
            let c = QuatCurve::new(&params, &keys, mode);
            let mut prev_angle = 0.0;
            for i in 0..=300 {
                let q = c.eval(i as f32 / 300.0);
                // q = (cos(a/2), sin(a/2) axis): its vector part is along axis.
                let v = Vec3::new(q.x, q.y, q.z);
                assert!(v.cross(axis).length() < 1e-5, "{mode:?}: {q:?}");
                let angle = 2.0 * v.dot(axis).atan2(q.w);
                if mode == QuatInterpolation::Linear {
                    // Slerp about one axis is monotone in angle.
                    assert!(angle >= prev_angle - 1e-5);
                }
                prev_angle = angle;
            }
        }
    }

    #[test]
    fn smooth_angular_velocity_is_continuous_at_keys() {
        let (params, keys) = sample_keys();
        let lin = QuatCurve::new(&params, &keys, QuatInterpolation::Linear);
        let smooth = QuatCurve::new(&params, &keys, QuatInterpolation::Smooth);
        let h = 1e-3;
        let jump = |c: &QuatCurve, u: f32| {
            let left = angular_velocity(c.eval(u - h), c.eval(u), h);
            let right = angular_velocity(c.eval(u), c.eval(u + h), h);
            (left - right).length() / left.length().max(right.length())
        };
        for &u in &params[1..params.len() - 1] {
            let (jl, js) = (jump(&lin, u), jump(&smooth, u));
            assert!(js < 0.05, "smooth relative jump {js} at {u}");
            assert!(jl > 0.2, "linear relative jump {jl} at {u}");
            assert!(js * 10.0 < jl, "at {u}: smooth {js} vs linear {jl}");
        }
    }

    #[test]
    fn update_equals_fresh_curve() {
        let (params, keys) = sample_keys();
        let moved: Vec<Quat> = keys
            .iter()
            .enumerate()
            .map(|(i, &k)| -(Quat::from_rotation_z(0.2 * i as f32) * k))
            .collect();
        for mode in [QuatInterpolation::Linear, QuatInterpolation::Smooth] {
            let mut c = QuatCurve::new(&params, &keys, mode);
            c.update(&moved);
            assert_eq!(c, QuatCurve::new(&params, &moved, mode));
        }
    }

    #[test]
    fn two_and_three_keys() {
        let a = Quat::from_rotation_x(0.3);
        let b = Quat::from_rotation_y(1.0);
        for mode in [QuatInterpolation::Linear, QuatInterpolation::Smooth] {
            let c = QuatCurve::new(&[0.0, 1.0], &[a, b], mode);
            assert!(same_rotation(c.eval(0.0), a, 1e-4));
            assert!(same_rotation(c.eval(1.0), b, 1e-4));
            // With two keys Smooth is a normalised lerp: same path as slerp.
            let mid = c.eval(0.5);
            assert!(same_rotation(mid, a.slerp(b, 0.5), 1e-4), "{mode:?}");
            let c = QuatCurve::new(&[0.0, 0.3, 1.0], &[a, b, a], mode);
            assert!(same_rotation(c.eval(0.3), b, 1e-4));
        }
    }

    #[test]
    fn unnormalised_keys_are_normalised() {
        let c = QuatCurve::new(
            &[0.0, 1.0],
            &[
                Quat::from_xyzw(0.0, 0.0, 0.0, 2.0),
                Quat::from_xyzw(0.0, 3.0, 0.0, 3.0),
            ],
            QuatInterpolation::Linear,
        );
        assert!((c.eval(0.0).length() - 1.0).abs() < 1e-6);
        assert!(same_rotation(
            c.eval(1.0),
            Quat::from_rotation_y(PI / 2.0),
            1e-5
        ));
    }

    #[test]
    #[should_panic(expected = "one parameter per key")]
    fn mismatched_lengths_panic() {
        let _ = QuatCurve::new(&[0.0, 1.0], &[Quat::IDENTITY], QuatInterpolation::Linear);
    }

    #[test]
    #[should_panic(expected = "strictly increasing")]
    fn unordered_params_panic() {
        let _ = QuatCurve::new(
            &[0.0, 0.6, 0.4, 1.0],
            &[Quat::IDENTITY; 4],
            QuatInterpolation::Linear,
        );
    }
}

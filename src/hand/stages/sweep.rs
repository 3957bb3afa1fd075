//! Control sweeps (paper §Control Sweeps).
//!
//! A sweep is a moving frame from the wrist to a digit's tip. Its trajectory
//! `T(t)` is a cubic B-spline interpolating the origins of its key frames, and
//! its orientation `Q(t)` interpolates the key frames' unit quaternions (the
//! paper's linear interpolation by default). Key frames sit at every joint
//! (orientation halfway between the two bones), with an extra frame just
//! before and just after each knuckle so the orientation turns smoothly over
//! it: 12 a finger (wrist, CMC, and 3 around each of MCP, PIP, DIP, tip) and
//! 9 for the thumb (wrist, CMC, 3 around MCP and IP, tip).
//!
//! The parameter `t ∈ [0, 1]` is the chord length of the *rest* key origins
//! and stays fixed as the pose changes, so a vertex bound at `t` stays at the
//! same place along its bone.
//!
//! Sweep-local axes follow Eq. (1): the cross-sectional plane is spanned by
//! the local `x` (toward the palm) and `y` (across the digit), and `z` runs
//! along the sweep.
//!
//! For speed every sweep is tabulated each update at [`SAMPLES`] uniform
//! values of `t` (origin and rotation matrix); a vertex is rebuilt from the
//! two samples around its `t`, blended linearly. Binding uses the same table,
//! so the rest pose gives the mesh back exactly.

use glam::{Mat3, Mat3A, Quat, Vec3, Vec3A};

use crate::geom::{CubicBSpline, Frame, InterpolationMatrix, QuatCurve, QuatInterpolation};
use crate::hand::model::skeleton::{Digit, Rig, BONE_COUNT, BONE_START, JOINT_COUNT};

/// Samples per sweep in the frame table.
pub const SAMPLES: usize = 256;

/// Sweep-local axes expressed in a bone frame: sweep `x` = bone `z` (palm
/// side), sweep `y` = bone `x`, sweep `z` = bone `y` (along the bone).
fn bone_to_sweep() -> Quat {
    Quat::from_mat3(&Mat3::from_cols(Vec3::Z, Vec3::X, Vec3::Y))
}

/// How far before and after a knuckle the extra key frames sit, as a
/// fraction of the shorter adjacent bone.
const KNUCKLE_SPREAD: f32 = 0.25;

/// A tabulated sweep: origin and rotation at [`SAMPLES`] uniform `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// `T(tᵢ)`.
    pub origin: Vec<Vec3>,
    /// `R(tᵢ)` as a matrix (columns: cross-section x, y, sweep direction).
    pub rotation: Vec<Mat3>,
    /// The same, in SIMD layout, with the step to the next sample:
    /// `(R, T, R' − R, T' − T)` for Eq. (1) over many vertices.
    pub(crate) simd: Vec<(Mat3A, Vec3A, Mat3A, Vec3A)>,
    /// How each sample's frame has turned since rest, `R(tᵢ) R₀(tᵢ)⁻¹`, as
    /// unit quaternions with no sign flip from one sample to the next (the
    /// blend turns a neighbour's point with a digit's twist by it; see
    /// `binding::reconstruct`).
    pub(crate) turn: Vec<Quat>,
}

impl SweepTable {
    fn new() -> Self {
        Self {
            origin: vec![Vec3::ZERO; SAMPLES],
            rotation: vec![Mat3::IDENTITY; SAMPLES],
            simd: vec![(Mat3A::IDENTITY, Vec3A::ZERO, Mat3A::ZERO, Vec3A::ZERO); SAMPLES],
            turn: vec![Quat::IDENTITY; SAMPLES],
        }
    }

    /// The frame at `at`: its sample's blended toward the next.
    #[must_use]
    #[inline]
    pub fn frame(&self, at: SweepPoint) -> (Mat3, Vec3) {
        let (i, f) = (at.sample as usize, at.frac);
        let (m0, m1) = (self.rotation[i], self.rotation[i + 1]);
        let m = Mat3::from_cols(
            m0.x_axis + (m1.x_axis - m0.x_axis) * f,
            m0.y_axis + (m1.y_axis - m0.y_axis) * f,
            m0.z_axis + (m1.z_axis - m0.z_axis) * f,
        );
        (m, self.origin[i].lerp(self.origin[i + 1], f))
    }

    fn fill_simd(&mut self) {
        for i in 0..SAMPLES {
            let (r, t) = (Mat3A::from(self.rotation[i]), Vec3A::from(self.origin[i]));
            let j = (i + 1).min(SAMPLES - 1);
            let (r1, t1) = (Mat3A::from(self.rotation[j]), Vec3A::from(self.origin[j]));
            self.simd[i] = (r, t, r1 - r, t1 - t);
        }
    }

    /// The point at `local` in the frame at `at`: the same as
    /// [`SweepTable::frame`] applied, in SIMD.
    #[inline]
    #[must_use]
    pub(crate) fn point(&self, at: SweepPoint, local: Vec3A) -> Vec3A {
        let (r, t, dr, dt) = &self.simd[at.sample as usize];
        *r * local + *t + (*dr * local + *dt) * at.frac
    }

    /// How the frame at `at` has turned since rest: a quaternion of that
    /// turn, not normalised (the two samples' around `at`, interpolated).
    #[inline]
    #[must_use]
    pub(crate) fn turn_at(&self, at: SweepPoint) -> Quat {
        let i = at.sample as usize;
        let (a, b) = (self.turn[i], self.turn[(i + 1).min(SAMPLES - 1)]);
        a + (b - a) * at.frac
    }

    /// A sweep-frame direction `local` at `at`, in world space (the
    /// rotation of Eq. (1) alone).
    #[inline]
    pub(crate) fn direction(&self, at: SweepPoint, local: Vec3A) -> Vec3A {
        let (r, _, dr, _) = &self.simd[at.sample as usize];
        *r * local + (*dr * local) * at.frac
    }
}

/// A place along a sweep, as the tables hold it: the sample interval that
/// holds `t` and the position inside it. Bindings, collision spheres and
/// fold planes all sit at one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Index of the table interval (`0 ..= SAMPLES − 2`).
    pub sample: u16,
    /// Position inside it, in `[0, 1]`.
    pub frac: f32,
}

impl SweepPoint {
    /// The point of parameter `t`, clamped to `[0, 1]`.
    #[must_use]
    pub fn at(t: f32) -> SweepPoint {
        let pos = t.clamp(0.0, 1.0) * (SAMPLES - 1) as f32;
        let i = (pos.floor() as usize).min(SAMPLES - 2);
        SweepPoint {
            sample: i as u16,
            frac: pos - i as f32,
        }
    }

    /// Sample `i` blended toward `i + 1` by `frac`.
    #[must_use]
    pub fn new(i: usize, frac: f32) -> SweepPoint {
        SweepPoint {
            sample: i as u16,
            frac,
        }
    }

    /// Its parameter `t`.
    #[must_use]
    pub fn t(self) -> f32 {
        (self.sample as f32 + self.frac) / (SAMPLES - 1) as f32
    }

    /// The parameter of sample `i` itself.
    #[must_use]
    pub fn t_of_sample(i: usize) -> f32 {
        SweepPoint::new(i, 0.0).t()
    }
}

/// One control sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Its digit.
    pub digit: Digit,
    matrix: InterpolationMatrix,
    origins: Vec<Vec3>,
    rotations: Vec<Quat>,
    trajectory: CubicBSpline<Vec3>,
    orientation: QuatCurve,
    /// The tabulated frames of the current pose.
    pub table: SweepTable,
    /// Index of the key frame at each of the digit's joints (CMC, MCP, …, tip).
    pub joint_keys: Vec<usize>,
    /// Where each table sample sits on the curves (fixed parameters).
    samples: Vec<SampleAt>,
    /// Each sample's rotation at rest, inverted.
    rest_inverse: Vec<Quat>,
}

/// A table sample's place on the trajectory (B-spline span and basis) and
/// on the orientation curve (slerp segment and fraction).
#[derive(Debug, Clone, Copy)]
struct SampleAt {
    span: usize,
    basis: [f32; 4],
    segment: usize,
    frac: f32,
}

/// Key frames of one digit for the given bone frames and joint positions.
fn key_frames(
    rig: &Rig,
    digit: Digit,
    frames: &[Frame; BONE_COUNT],
    joints: &[Vec3; JOINT_COUNT],
    out: &mut Vec<Frame>,
) {
    out.clear();
    let b0 = BONE_START[digit.index()];
    let js = digit.joints();
    let nb = js.len() - 1;
    let c = bone_to_sweep();
    let hand = rig.hand.rotation * c;
    let bone = |k: usize| frames[b0 + k].rotation * c;
    let len = |k: usize| rig.bones[b0 + k].length;
    let pos = |k: usize| joints[js[k].index()];
    // The wrist frame: where the CMC sits on the wrist itself, step back.
    let wrist = rig.hand.origin;
    let start = if (pos(0) - wrist).length() < 0.1 * len(0) {
        pos(0) - frames[b0].y_axis() * (0.3 * len(0))
    } else {
        wrist
    };
    out.push(Frame::new(hand, start));
    out.push(Frame::new(hand.slerp(bone(0), 0.5), pos(0)));
    for k in 1..nb {
        let spread = KNUCKLE_SPREAD * len(k - 1).min(len(k));
        out.push(Frame::new(
            bone(k - 1),
            pos(k) - frames[b0 + k - 1].y_axis() * spread,
        ));
        out.push(Frame::new(bone(k - 1).slerp(bone(k), 0.5), pos(k)));
        out.push(Frame::new(
            bone(k),
            pos(k) + frames[b0 + k].y_axis() * spread,
        ));
    }
    out.push(Frame::new(bone(nb - 1), pos(nb)));
}

impl Sweep {
    /// Builds the sweep of `digit` at the rig's rest pose.
    #[must_use]
    pub fn new(rig: &Rig, digit: Digit) -> Sweep {
        let mut frames = [Frame::IDENTITY; BONE_COUNT];
        let mut joints = [Vec3::ZERO; JOINT_COUNT];
        rig.pose(&rig.rest_pose, &mut frames, &mut joints);
        let mut keys = Vec::new();
        key_frames(rig, digit, &frames, &joints, &mut keys);
        let origins: Vec<Vec3> = keys.iter().map(|k| k.origin).collect();
        let rotations: Vec<Quat> = keys.iter().map(|k| k.rotation).collect();
        let matrix = InterpolationMatrix::chord_length(&origins);
        let trajectory = CubicBSpline::interpolate_with(&matrix, &origins);
        let orientation = QuatCurve::new(matrix.params(), &rotations, QuatInterpolation::Linear);
        let nb = digit.joints().len() - 1;
        // Keys: 0 wrist, 1 CMC, then (before, at, after) each inner joint, tip.
        let mut joint_keys = vec![1];
        joint_keys.extend((1..nb).map(|k| 3 * k));
        joint_keys.push(keys.len() - 1);
        let mut sweep = Sweep {
            digit,
            matrix,
            origins,
            rotations,
            trajectory,
            orientation,
            table: SweepTable::new(),
            joint_keys,
            samples: Vec::new(),
            rest_inverse: vec![Quat::IDENTITY; SAMPLES],
        };
        sweep.samples = (0..SAMPLES)
            .map(|i| {
                let t = SweepPoint::t_of_sample(i);
                let (span, basis) = sweep.trajectory.basis(t);
                let (segment, frac) = sweep.orientation.segment_of(t);
                SampleAt {
                    span,
                    basis,
                    segment,
                    frac,
                }
            })
            .collect();
        sweep.tabulate();
        for (inv, r) in sweep.rest_inverse.iter_mut().zip(&sweep.table.rotation) {
            *inv = Quat::from_mat3(r).conjugate();
        }
        sweep.tabulate();
        sweep
    }

    /// Number of key frames (12 a finger, 9 the thumb).
    #[must_use]
    pub fn key_count(&self) -> usize {
        self.origins.len()
    }

    /// The parameter `t` of each key frame.
    #[must_use]
    pub fn key_params(&self) -> &[f32] {
        self.matrix.params()
    }

    /// The current key frames' origins.
    #[must_use]
    pub fn key_origins(&self) -> &[Vec3] {
        &self.origins
    }

    /// The length of the polyline through the current key frames'
    /// origins, metres (at rest: the digit's length from the wrist).
    #[must_use]
    pub fn key_length(&self) -> f32 {
        self.origins
            .windows(2)
            .map(|w| (w[1] - w[0]).length())
            .sum()
    }

    /// The current key frames' orientations.
    #[must_use]
    pub fn key_rotations(&self) -> &[Quat] {
        &self.rotations
    }

    /// The parameter `t` of the digit's joint `k` (0 = CMC, last = tip).
    #[must_use]
    pub fn joint_param(&self, k: usize) -> f32 {
        self.matrix.params()[self.joint_keys[k]]
    }

    /// `T(t)` and `Q(t)` evaluated exactly (not from the table).
    #[must_use]
    pub fn eval(&self, t: f32) -> Frame {
        Frame::new(self.orientation.eval(t), self.trajectory.eval(t))
    }

    /// Rebuilds the sweep for posed bone frames and joints. Allocates nothing.
    pub fn update(
        &mut self,
        rig: &Rig,
        frames: &[Frame; BONE_COUNT],
        joints: &[Vec3; JOINT_COUNT],
        keys: &mut Vec<Frame>,
    ) {
        key_frames(rig, self.digit, frames, joints, keys);
        for (i, k) in keys.iter().enumerate() {
            self.origins[i] = k.origin;
            self.rotations[i] = k.rotation;
        }
        self.trajectory.update(&self.matrix, &self.origins);
        self.orientation.update(&self.rotations);
        self.tabulate();
    }

    /// Fills the table. The samples' `t` never change, so their B-spline
    /// bases and slerp segments are computed once ([`Sweep::new`]); per
    /// update a segment's angle is found once for all its samples.
    fn tabulate(&mut self) {
        let mut seg = (usize::MAX, self.orientation.segment(0));
        for (i, at) in self.samples.iter().enumerate() {
            self.table.origin[i] = self.trajectory.combine(at.span, &at.basis);
            let q = if self.orientation.is_piecewise_slerp() {
                if at.segment != seg.0 {
                    seg = (at.segment, self.orientation.segment(at.segment));
                }
                seg.1.at(at.frac)
            } else {
                self.orientation.eval(SweepPoint::t_of_sample(i))
            };
            self.table.rotation[i] = Mat3::from_quat(q);
            let turn = q * self.rest_inverse[i];
            self.table.turn[i] = if i > 0 && turn.dot(self.table.turn[i - 1]) < 0.0 {
                -turn
            } else {
                turn
            };
        }
        self.table.fill_simd();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::{Hand, Side};

    #[test]
    fn the_table_holds_the_curves_exactly_at_its_samples() {
        let mut h = Hand::default_hand(Side::Right, 2000).unwrap();
        for preset in ["rest", "fist", "victory"] {
            h.set_preset(preset).unwrap();
            h.update();
            for s in h.sweeps() {
                for i in (0..SAMPLES).step_by(7) {
                    let exact = s.eval(SweepPoint::t_of_sample(i));
                    let (m, o) = s.table.frame(SweepPoint::new(i, 0.0));
                    assert!(
                        (o - exact.origin).length() < 1e-6,
                        "{preset} {:?} sample {i}",
                        s.digit
                    );
                    let r = Mat3::from_quat(exact.rotation);
                    for (a, b) in [
                        (m.x_axis, r.x_axis),
                        (m.y_axis, r.y_axis),
                        (m.z_axis, r.z_axis),
                    ] {
                        assert!(
                            (a - b).length() < 1e-4,
                            "{preset} {:?} sample {i}: {a} vs {b}",
                            s.digit
                        );
                    }
                }
            }
        }
    }
}

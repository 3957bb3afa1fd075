//! The baselines the paper argues against: linear blend skinning (LBS) and
//! dual quaternion skinning (DQS, Kavan et al. 2007), driven by the same
//! skeleton and pose as the sweeps.
//!
//! Each vertex has up to four joint weights. A weight on a joint moves the
//! vertex with the bone that starts at that joint (the bone the joint
//! rotates: `IndexMcp` → the proximal phalanx); a weight on a tip moves it
//! with the bone ending there; a weight on the wrist keeps it still (the
//! wrist does not move in a pose).
//!
//! Weights come from the file for an imported hand that has them
//! (`JOINTS_0`/`WEIGHTS_0`, mapped to the canonical joints). Otherwise, and
//! for the default hand, they are derived from the sweep binding: each of a
//! vertex's sweep weights goes to the bone whose span of the sweep holds the
//! vertex's `t` (before the CMC: the wrist), passing smoothly from one bone
//! to the next over ±30 % of the shorter bone around each joint, and the
//! four largest are kept and normalised — smooth weights as a careful
//! rigger would paint them, and the ones `toGlb({ skinned: true })` writes.

use glam::{Quat, Vec3};

use crate::geom::Frame;
use crate::hand::model::mesh::SkinWeights;
use crate::hand::model::skeleton::{Digit, JointId, Rig, BONE_COUNT, BONE_START, JOINT_COUNT};
use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::sweep::Sweep;

/// How a hand's skin follows its skeleton.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The paper: control sweeps, the palm surface, folding and collisions.
    #[default]
    Sweep,
    /// Linear blend skinning.
    Lbs,
    /// Dual quaternion skinning.
    Dqs,
}

impl Method {
    /// Every method, in order.
    pub const ALL: [Method; 3] = [Method::Sweep, Method::Lbs, Method::Dqs];

    /// `sweep`, `lbs` or `dqs`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::Sweep => "sweep",
            Method::Lbs => "lbs",
            Method::Dqs => "dqs",
        }
    }

    /// The method of a name.
    #[must_use]
    pub fn parse(s: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s)
    }
}

/// Four weights a vertex from the sweep binding (see the module docs).
#[must_use]
pub fn derived_weights(bindings: &Bindings, sweeps: &[Sweep; 5], n: usize) -> SkinWeights {
    let mut joints = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for v in 0..n {
        let mut acc = [0.0f32; JOINT_COUNT];
        for item in bindings.of(v) {
            let d = Digit::ALL[item.sweep as usize];
            let (a, b, f) = owners(&sweeps[d.index()], d.joints(), item.t());
            acc[a.index()] += item.weight * (1.0 - f);
            acc[b.index()] += item.weight * f;
        }
        let mut order = [0usize; JOINT_COUNT];
        for (i, o) in order.iter_mut().enumerate() {
            *o = i;
        }
        order.sort_by(|&a, &b| acc[b].total_cmp(&acc[a]).then(a.cmp(&b)));
        let sum: f32 = order[..4].iter().map(|&j| acc[j]).sum();
        let mut js = [0u8; 4];
        let mut ws = [0f32; 4];
        if sum > 0.0 {
            for (k, &j) in order[..4].iter().enumerate() {
                let w = acc[j] / sum;
                // Unused slots hold joint 0 with weight 0, as glTF asks.
                js[k] = if w > 0.0 { j as u8 } else { 0 };
                ws[k] = w;
            }
        } else {
            js[0] = JointId::Wrist.index() as u8;
            ws[0] = 1.0;
        }
        joints.push(js);
        weights.push(ws);
    }
    SkinWeights { joints, weights }
}

/// Half-width of the blend across a joint, as a fraction of the shorter
/// bone beside it (along the sweep).
const JOINT_BLEND: f32 = 0.3;

/// Which joints' bones a point at `t` of a digit's sweep moves with: `(a,
/// b, f)` — `a` with weight `1 − f`, `b` with `f`. Across each joint the
/// weight passes smoothly from the bone before to the bone after, over
/// ±[`JOINT_BLEND`] of the shorter of the two; before the CMC it is the
/// wrist's.
fn owners(s: &Sweep, js: &[JointId], t: f32) -> (JointId, JointId, f32) {
    let m = js.len() - 1; // bones
    for k in 0..m {
        let p = s.joint_param(k);
        let before = if k == 0 { p } else { p - s.joint_param(k - 1) };
        let after = s.joint_param(k + 1) - p;
        let h = JOINT_BLEND * before.min(after);
        let prev = if k == 0 { JointId::Wrist } else { js[k - 1] };
        if h > 0.0 && (t - p).abs() < h {
            let x = (t - p + h) / (2.0 * h);
            return (prev, js[k], x * x * (3.0 - 2.0 * x));
        }
        if t < p {
            return (prev, prev, 0.0);
        }
    }
    (js[m - 1], js[m - 1], 0.0)
}

/// The bone a canonical joint's weight moves with (`None`: the wrist).
fn bone_of(j: JointId) -> Option<usize> {
    if j == JointId::Wrist {
        return None;
    }
    for d in Digit::ALL {
        let js = d.joints();
        if let Some(k) = js.iter().position(|x| *x == j) {
            // The tip moves with the last bone.
            return Some(BONE_START[d.index()] + k.min(js.len() - 2));
        }
    }
    None
}

/// A rigid motion as a unit dual quaternion: `real` rotates, `dual` carries
/// the translation (`dual = ½ t real`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct DualQuat {
    real: Quat,
    dual: Quat,
}

impl DualQuat {
    fn new(rotation: Quat, translation: Vec3) -> DualQuat {
        let t = Quat::from_xyzw(translation.x, translation.y, translation.z, 0.0);
        DualQuat {
            real: rotation,
            dual: (t * rotation) * 0.5,
        }
    }
}

/// LBS and DQS of one hand: its weights, and per-joint motions allocated
/// once.
#[derive(Debug, Clone)]
pub struct Skinning {
    weights: SkinWeights,
    /// Whether the weights are the file's own.
    from_file: bool,
    /// Per canonical joint: rotation and translation from rest to posed.
    motions: [(Quat, Vec3); JOINT_COUNT],
    /// The rig's rest bone frames, which the motions start from.
    rest_frames: [Frame; BONE_COUNT],
    duals: [DualQuat; JOINT_COUNT],
}

impl Skinning {
    /// Skinning with the file's weights when there are some for every
    /// vertex, else weights derived from the binding.
    #[must_use]
    pub fn new(
        file: Option<&SkinWeights>,
        bindings: &Bindings,
        sweeps: &[Sweep; 5],
        rig: &Rig,
        n: usize,
    ) -> Skinning {
        let usable = file.filter(|w| w.joints.len() == n && w.weights.len() == n);
        let (weights, from_file) = match usable {
            Some(w) => (w.clone(), true),
            None => (derived_weights(bindings, sweeps, n), false),
        };
        Skinning {
            weights,
            from_file,
            motions: [(Quat::IDENTITY, Vec3::ZERO); JOINT_COUNT],
            rest_frames: rig.rest_frames,
            duals: [DualQuat::new(Quat::IDENTITY, Vec3::ZERO); JOINT_COUNT],
        }
    }

    /// The weights in use.
    #[must_use]
    pub fn weights(&self) -> &SkinWeights {
        &self.weights
    }

    /// Whether they are the file's own (else derived from the binding).
    #[must_use]
    pub fn from_file(&self) -> bool {
        self.from_file
    }

    /// Takes the posed bone frames: each joint's motion from rest.
    pub fn pose(&mut self, posed: &Posed) {
        for j in JointId::ALL {
            let m = match bone_of(j) {
                None => (Quat::IDENTITY, Vec3::ZERO),
                Some(b) => {
                    let (rest, posed) = (&self.rest_frames[b], &posed.frames[b]);
                    let r = (posed.rotation * rest.rotation.inverse()).normalize();
                    (r, posed.origin - r * rest.origin)
                }
            };
            self.motions[j.index()] = m;
            self.duals[j.index()] = DualQuat::new(m.0, m.1);
        }
    }

    /// Linear blend skinning of the rest positions into `out`.
    pub fn lbs(&self, rest: &[Vec3], out: &mut [Vec3]) {
        for ((o, p), (js, ws)) in out
            .iter_mut()
            .zip(rest)
            .zip(self.weights.joints.iter().zip(&self.weights.weights))
        {
            let mut acc = Vec3::ZERO;
            for (j, w) in js.iter().zip(ws) {
                if *w != 0.0 {
                    let (r, t) = self.motions[*j as usize];
                    acc += (r * *p + t) * *w;
                }
            }
            *o = acc;
        }
    }

    /// Dual quaternion skinning of the rest positions into `out`: the
    /// weighted motions blended as dual quaternions (each in the hemisphere
    /// of the vertex's largest weight's), normalised, applied.
    pub fn dqs(&self, rest: &[Vec3], out: &mut [Vec3]) {
        for ((o, p), (js, ws)) in out
            .iter_mut()
            .zip(rest)
            .zip(self.weights.joints.iter().zip(&self.weights.weights))
        {
            let pivot = self.duals[js[0] as usize].real;
            let mut real = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
            let mut dual = real;
            for (j, w) in js.iter().zip(ws) {
                if *w == 0.0 {
                    continue;
                }
                let q = self.duals[*j as usize];
                let w = if q.real.dot(pivot) < 0.0 { -*w } else { *w };
                real = real + q.real * w;
                dual = dual + q.dual * w;
            }
            let len = real.length();
            if len < 1e-12 {
                *o = *p;
                continue;
            }
            let (real, dual) = (real / len, dual / len);
            // t = 2 · dual · conj(real).
            let t = (dual * real.conjugate()) * 2.0;
            *o = real * *p + Vec3::new(t.x, t.y, t.z);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_quaternions_move_points_as_the_rigid_motion() {
        let r = Quat::from_axis_angle(Vec3::new(0.3, 1.0, -0.2).normalize(), 1.1);
        let t = Vec3::new(0.02, -0.05, 0.1);
        let q = DualQuat::new(r, t);
        let back = (q.dual * q.real.conjugate()) * 2.0;
        assert!((Vec3::new(back.x, back.y, back.z) - t).length() < 1e-6);
    }

    #[test]
    fn every_joint_has_a_bone_but_the_wrist() {
        assert_eq!(bone_of(JointId::Wrist), None);
        assert_eq!(bone_of(JointId::ThumbCmc), Some(0));
        assert_eq!(bone_of(JointId::ThumbTip), Some(2));
        assert_eq!(bone_of(JointId::IndexMcp), Some(BONE_START[1] + 1));
        assert_eq!(bone_of(JointId::LittleTip), Some(BONE_COUNT - 1));
    }
}

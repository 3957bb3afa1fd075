//! Removing self-intersections at bending joints (paper §Folding at Joints).
//!
//! Each joint has a cross-sectional plane: the sweep's frame at the joint's
//! parameter `t_J`, whose normal is the sweep's direction there (halfway
//! between the two bones, since the key frame at a joint is). A vertex bound
//! to the sweep at `t_V < t_J` belongs below the plane and one at `t_V > t_J`
//! above it; when bending pushes it to the wrong side it is brought back to
//! the plane. The paper does this at the IP, PIP and DIP joints; we do it at
//! the MCP joints and the thumb's CMC and MCP too, where a fist folds skin
//! as well.
//!
//! Three departures keep the flesh, the band smooth and the two sides apart:
//! - the paper projects along the plane's normal, which at a bent joint
//!   points partly into the bone and so thins the flesh under it (2.4–2.8 mm
//!   under the MCPs in a fist). Each side slides back along its own bone
//!   instead (the bone before the joint toward the wrist, the one after it
//!   toward the tip), as far as it takes to reach the plane: the skin keeps
//!   its distance from the bone and bunches beside the crease, as flesh
//!   does. The slide depends on the height above the plane alone, a shear,
//!   so it turns no triangle over either;
//! - the projection is soft ([`soft_floor`]): a vertex approaching the plane
//!   is slowed over [`SOFT`] before it reaches it, so the skin meets the plane
//!   tangentially instead of with a kink, and the map along the normal is
//!   monotone, so it turns no triangle over;
//! - the two sides stop [`GAP`] short of the plane, so skin pressed together
//!   inside a bent joint touches without passing through itself.
//!
//! The correction fades in with the joint's bend (zero at the rest bend, so
//! the rest pose gives the input mesh back) and with the vertex's weight on
//! the sweep and its distance from the joint along it.

use glam::Vec3;

use crate::geom::Frame;
use crate::hand::model::skeleton::{Digit, Rig, BONE_COUNT, BONE_START};
use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::smoothstep;
use crate::hand::stages::sweep::{Sweep, SweepPoint, SweepTable};

/// How far short of the plane each side stops, metres.
pub const GAP: f32 = 0.00015;

/// Width of the soft zone before the plane, metres.
pub const SOFT: f32 = 0.002;

/// How much of each adjacent bone's length (along the sweep) a joint's band
/// reaches.
const BAND: f32 = 0.6;

/// The least cosine between a bone and its joint's plane normal that a
/// slide along the bone is divided by.
const MIN_SLIDE: f32 = 0.5;

/// Bend past the rest bend at which the correction is complete, radians.
const FULL_BEND: f32 = 30.0 * std::f32::consts::PI / 180.0;

/// The soft floor: maps a penetration `p` (how far past its limit a point
/// is; negative when it is short of it) to a value that is `p` below `-soft`
/// and rises smoothly (C¹, strictly increasing) toward 0, never reaching it.
#[inline]
#[must_use]
pub fn soft_floor(p: f32, soft: f32) -> f32 {
    if p <= -soft {
        p
    } else {
        let x = (p + soft) / soft;
        -soft + soft * x / (1.0 + x)
    }
}

/// How far to move a point out along a surface's normal when it lies
/// `height` outside the surface (negative: inside), so that it ends at
/// least [`GAP`] outside, softly (see [`soft_floor`]); 0 when it is clear
/// by more than [`SOFT`]. Folding and the collision response both use it.
#[inline]
#[must_use]
pub fn soft_push(height: f32) -> f32 {
    soft_push_within(height, SOFT)
}

/// [`soft_push`] with a soft zone of `soft` metres.
#[inline]
#[must_use]
pub fn soft_push_within(height: f32, soft: f32) -> f32 {
    let pen = GAP - height;
    if pen <= -soft {
        0.0
    } else {
        pen - soft_floor(pen, soft)
    }
}

/// One joint's fold plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldJoint {
    /// The digit.
    pub digit: Digit,
    /// Index of the joint in [`Digit::joints`].
    pub joint: usize,
    /// `t_J`.
    pub t: f32,
    at: SweepPoint,
    rest_bend: f32,
    /// Its vertices are `items[start..end]`.
    start: u32,
    end: u32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct FoldVertex {
    vertex: u32,
    /// −1 below the plane (`t_V < t_J`), +1 above.
    side: f32,
    /// Band and sweep weight.
    weight: f32,
}

/// The fold planes of a hand and the vertices near each.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Folding {
    /// The hand's axis, which the CMC joints bend from.
    hand_axis: Vec3,
    joints: Vec<FoldJoint>,
    items: Vec<FoldVertex>,
    /// Vertices moved by the last update.
    moved: u32,
}

/// The bend of a digit's joint `k`: the angle between the bones on either
/// side (the hand's axis before the CMC). Folding needs the whole turn of
/// the joint, abduction and the thumb's CMC flexion included, not only its
/// closing DOF ([`crate::hand::model::dof::Bends`]): by the closing DOF,
/// the WebXR hand's `point` keeps 83 intersecting pairs instead of 75.
fn bend(hand_axis: Vec3, frames: &[Frame; BONE_COUNT], digit: Digit, k: usize) -> f32 {
    let b = BONE_START[digit.index()] + k;
    let before = if k == 0 {
        hand_axis
    } else {
        frames[b - 1].y_axis()
    };
    before.angle_between(frames[b].y_axis())
}

/// The joints that fold, per digit, as indices into [`Digit::joints`].
fn fold_joints(digit: Digit) -> &'static [usize] {
    match digit {
        // CMC, MCP, IP.
        Digit::Thumb => &[0, 1, 2],
        // MCP, PIP, DIP.
        _ => &[1, 2, 3],
    }
}

impl Folding {
    /// Finds the fold planes and the vertices near each, at rest.
    #[must_use]
    pub fn new(rig: &Rig, sweeps: &[Sweep; 5], bindings: &Bindings) -> Folding {
        let mut out = Folding {
            hand_axis: rig.hand.y_axis(),
            ..Folding::default()
        };
        let n = bindings.primary.len();
        for s in sweeps {
            let joints = fold_joints(s.digit);
            let last = s.digit.joints().len() - 1;
            for &k in joints {
                let t = s.joint_param(k);
                let before = if k == 0 { 0.0 } else { s.joint_param(k - 1) };
                let after = s.joint_param((k + 1).min(last));
                let (lo, hi) = (BAND * (t - before), BAND * (after - t));
                let start = out.items.len() as u32;
                for v in 0..n {
                    for b in bindings.of(v) {
                        if b.sweep as usize != s.digit.index() {
                            continue;
                        }
                        let dt = b.t() - t;
                        let reach = if dt < 0.0 { lo } else { hi };
                        if reach <= 0.0 || dt.abs() >= reach {
                            continue;
                        }
                        let band = 1.0 - smoothstep((dt.abs() / reach - 0.6) / 0.4);
                        let weight = band * smoothstep((b.weight - 0.3) / 0.5);
                        if weight > 0.0 {
                            out.items.push(FoldVertex {
                                vertex: v as u32,
                                side: if dt < 0.0 { -1.0 } else { 1.0 },
                                weight,
                            });
                        }
                    }
                }
                out.joints.push(FoldJoint {
                    digit: s.digit,
                    joint: k,
                    t,
                    at: SweepPoint::at(t),
                    rest_bend: bend(out.hand_axis, &rig.rest_frames, s.digit, k),
                    start,
                    end: out.items.len() as u32,
                });
            }
        }
        out
    }

    /// The fold joints.
    #[must_use]
    pub fn joints(&self) -> &[FoldJoint] {
        &self.joints
    }

    /// The plane of a joint in the current pose: a point and the unit normal
    /// (pointing toward larger `t`).
    #[must_use]
    pub fn plane(joint: &FoldJoint, sweeps: &[Sweep; 5]) -> (Vec3, Vec3) {
        let table: &SweepTable = &sweeps[joint.digit.index()].table;
        let (m, o) = table.frame(joint.at);
        (o, m.z_axis.normalize_or_zero())
    }

    /// How many vertices the last [`Folding::apply`] moved.
    #[must_use]
    pub fn moved(&self) -> u32 {
        self.moved
    }

    /// Moves every vertex that has crossed its joint's plane back to its
    /// side. Allocates nothing.
    pub fn apply(&mut self, posed: &Posed, positions: &mut [Vec3]) {
        let mut moved = 0;
        for j in &self.joints {
            let bent = bend(self.hand_axis, &posed.frames, j.digit, j.joint);
            let strength = smoothstep((bent - j.rest_bend).abs() / FULL_BEND);
            if strength <= 0.0 {
                continue;
            }
            let (o, n) = Folding::plane(j, &posed.sweeps);
            // Each side slides back along its own bone, away from the
            // joint, rather than straight across the plane: the flesh keeps
            // its depth under the bone and bunches beside the crease.
            let b = BONE_START[j.digit.index()] + j.joint;
            let parent = if j.joint == 0 {
                self.hand_axis
            } else {
                posed.frames[b - 1].y_axis()
            };
            // Per unit of push across the plane: the bone's direction over
            // its cosine with the normal (at most twice the push, at a
            // joint bent past 120°).
            let slide = |bone: Vec3| bone * (1.0 / bone.dot(n).max(MIN_SLIDE));
            let (below, above) = (-slide(parent), slide(posed.frames[b].y_axis()));
            for fv in &self.items[j.start as usize..j.end as usize] {
                let p = &mut positions[fv.vertex as usize];
                // Its own side of the plane is outside.
                let push = soft_push(fv.side * (*p - o).dot(n));
                if push > 0.0 {
                    let u = if fv.side < 0.0 { below } else { above };
                    *p += u * (push * strength * fv.weight);
                    moved += 1;
                }
            }
        }
        self.moved = moved;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_floor_is_identity_far_below_and_bounded_above() {
        let s = 0.001;
        assert_eq!(soft_floor(-0.002, s), -0.002);
        assert_eq!(soft_floor(-s, s), -s);
        for k in 0..200 {
            let p = -s + k as f32 * 1e-4;
            let f = soft_floor(p, s);
            assert!(f < 0.0 && f <= p + 1e-9, "f({p}) = {f}");
            let g = soft_floor(p + 1e-5, s);
            assert!(g > f, "strictly increasing at {p}");
        }
        assert!(soft_floor(1.0, s) > -1e-5);
    }

    #[test]
    fn soft_floor_is_c1_at_the_start() {
        let s = 0.001;
        let h = 1e-6;
        let slope = (soft_floor(-s + h, s) - soft_floor(-s, s)) / h;
        assert!((slope - 1.0).abs() < 1e-2, "slope {slope}");
    }
}

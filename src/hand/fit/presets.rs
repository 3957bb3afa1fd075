//! Fitting presets to a hand. A preset's angles are written for a typical
//! hand; on a hand with other proportions a fist's fingertips may stop short
//! of the palm or sink into it, and a pinch may miss. Presets that are about
//! contact are therefore finished per hand: each curled finger is curled
//! (its flexions scaled together) just until it presses [`PRESS`] into the
//! palm, the thumb of a fist until it presses onto the fingers, and for a
//! pinch the thumb and index together until their tips press on each other.
//! Each is a bisection on the scale, using the hand's own collision
//! primitives.

use crate::hand::model::dof::{self, Axis, Joint, Pose};
use crate::hand::model::skeleton::Digit;
use crate::hand::Hand;

/// How far (metres) the primitives of a fitted contact overlap.
pub const PRESS: f32 = 0.001;

const STEPS: usize = 12;

/// One curl: the DOFs scaled together and the range of the scale.
struct Curl {
    dofs: Vec<usize>,
    digit: Digit,
    lo: f32,
    hi: f32,
}

fn flex_dofs(d: Digit) -> Vec<usize> {
    let joints: &[Joint] = if d == Digit::Thumb {
        &[Joint::Mcp, Joint::Ip]
    } else {
        &[Joint::Mcp, Joint::Pip, Joint::Dip]
    };
    joints
        .iter()
        .filter_map(|&j| dof::find(d, j, Axis::Flex))
        .collect()
}

/// The thumb DOFs the fits move, in the order of the degree tables below:
/// CMC flexion, abduction and twist, MCP and IP flexion.
const THUMB_AXES: [(Joint, Axis); 5] = [
    (Joint::Cmc, Axis::Flex),
    (Joint::Cmc, Axis::Abd),
    (Joint::Cmc, Axis::Twist),
    (Joint::Mcp, Axis::Flex),
    (Joint::Ip, Axis::Flex),
];

fn thumb_dofs() -> Vec<usize> {
    THUMB_AXES
        .iter()
        .filter_map(|&(j, a)| dof::find(Digit::Thumb, j, a))
        .collect()
}

/// The smallest `s` in `[0, 1]` (to 2⁻¹² of it) at which `presses` turns
/// true, for a `presses` that is false at 0 and true at 1.
fn first_press(mut presses: impl FnMut(f32) -> bool) -> f32 {
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    for _ in 0..STEPS {
        let mid = 0.5 * (lo + hi);
        if presses(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

impl Hand {
    /// `base` with the thumb's [`THUMB_AXES`] set to `degrees` (clamped).
    fn thumb_pose(&self, base: &Pose, degrees: [f32; 5]) -> Pose {
        let mut p = *base;
        for (&(j, a), deg) in THUMB_AXES.iter().zip(degrees) {
            if let Some(i) = dof::find(Digit::Thumb, j, a) {
                let (lo, hi) = self.limits[i];
                p[i] = deg.to_radians().clamp(lo, hi);
            }
        }
        p
    }

    /// Poses the skeleton and the sweeps only (no skin): enough for the
    /// collision spheres.
    fn pose_sweeps(&mut self, pose: &Pose) {
        self.rig.pose(pose, &mut self.frames, &mut self.joints);
        for s in &mut self.sweeps {
            s.update(&self.rig, &self.frames, &self.joints, &mut self.keys);
        }
    }

    /// How deep `digit`'s distal phalanx (its tip) presses into the palm
    /// in the last update (see
    /// [`crate::hand::stages::collide::Collisions::palm_press`]).
    fn palm_depth(&self, digit: Digit) -> f32 {
        let s = &self.sweeps[digit.index()];
        let dip = s.joint_param(digit.joints().len() - 2);
        self.collisions.palm_press(digit, dip)
    }

    fn scaled(&self, base: &Pose, curls: &[Curl], s: &[f32]) -> Pose {
        let mut pose = *base;
        for (c, &k) in curls.iter().zip(s) {
            for &i in &c.dofs {
                let (lo, hi) = self.limits[i];
                pose[i] = (base[i] * k).clamp(lo, hi);
            }
        }
        pose
    }

    /// Bisects every curl's scale at once (the fingers do not disturb each
    /// other's contact with the palm) for the smallest scale that presses
    /// into the palm.
    fn bisect(&mut self, base: &Pose, curls: &[Curl]) -> Pose {
        let mut lo: Vec<f32> = curls.iter().map(|c| c.lo).collect();
        let mut hi: Vec<f32> = curls.iter().map(|c| c.hi).collect();
        // A finger that does not reach the palm fully closed closes as far
        // as it can (its depth need not grow steadily as it closes: a tip
        // can slide past a plane's disc, so the bisection alone would not
        // tell).
        self.angles = self.scaled(base, curls, &hi);
        self.update();
        let reaches: Vec<bool> = curls
            .iter()
            .map(|c| self.palm_depth(c.digit) >= PRESS)
            .collect();
        for _ in 0..STEPS {
            let mid: Vec<f32> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect();
            self.angles = self.scaled(base, curls, &mid);
            self.update();
            for (k, c) in curls.iter().enumerate() {
                if self.palm_depth(c.digit) >= PRESS {
                    hi[k] = mid[k];
                } else {
                    lo[k] = mid[k];
                }
            }
        }
        for ((h, c), reached) in hi.iter_mut().zip(curls).zip(reaches) {
            if !reached {
                *h = c.hi;
            }
        }
        self.scaled(base, curls, &hi)
    }

    /// Coordinate descent on `dofs` from `base`, minimising `gap(hand)²`
    /// (metres, evaluated on the posed sweeps) plus a pull toward `base`:
    /// a millimetre of gap weighs as much as 10° of drift.
    fn descend(&mut self, base: &Pose, dofs: &[usize], gap: &dyn Fn(&Hand) -> f32) -> Pose {
        let cost = |h: &mut Hand, pose: &Pose| {
            h.pose_sweeps(pose);
            let drift: f32 = dofs
                .iter()
                .map(|&i| (pose[i] - base[i]).to_degrees().powi(2))
                .sum();
            (gap(h) * 1000.0).powi(2) + 0.01 * drift
        };
        let mut pose = *base;
        let mut best = cost(self, &pose);
        let mut step = 8f32.to_radians();
        while step > 0.2f32.to_radians() {
            let mut improved = false;
            for &i in dofs {
                for dir in [1.0, -1.0] {
                    let mut trial = pose;
                    let (lo, hi) = self.limits[i];
                    trial[i] = (pose[i] + dir * step).clamp(lo, hi);
                    let c = cost(self, &trial);
                    if c < best {
                        best = c;
                        pose = trial;
                        improved = true;
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        pose
    }

    /// Brings the thumb and index tips together so that their spheres
    /// overlap by [`PRESS`], moving the thumb's CMC, MCP and IP and the
    /// index's flexions as little as it can.
    fn close_pinch(&mut self, base: &Pose) -> Pose {
        let thumb = self.collisions.digit_spheres(Digit::Thumb);
        let index = self.collisions.digit_spheres(Digit::Index);
        if thumb.is_empty() || index.is_empty() {
            return *base;
        }
        let (ti, ii) = (thumb.end - 1, index.end - 1);
        let spheres = self.collisions.spheres();
        let target = spheres[ti].radius + spheres[ii].radius - PRESS;
        let mut dofs = thumb_dofs();
        dofs.extend(flex_dofs(Digit::Index));
        self.descend(base, &dofs, &|h: &Hand| {
            (h.collisions.centre_on(ti, &h.sweeps) - h.collisions.centre_on(ii, &h.sweeps)).length()
                - target
        })
    }

    /// Lays the thumb onto the curled fingers: it closes from an open
    /// thumb (out in front of the palm, or to the side if that one already
    /// touches) along a straight path in its DOFs toward the preset's
    /// thumb, and stops where it first presses [`PRESS`] onto the fingers or
    /// the palm.
    fn lay_thumb(&mut self, base: &Pose) -> Pose {
        // Open thumbs to close from, tried in turn until one is clear of the
        // fingers: in front of the palm, then out to the side.
        const OPEN: [[f32; 5]; 3] = [
            [-20.0, 45.0, 20.0, 5.0, 5.0],
            [-45.0, 20.0, 10.0, 0.0, 0.0],
            [-60.0, 5.0, 0.0, 0.0, 0.0],
        ];
        let fingers = Digit::FINGERS;
        let depth = |h: &mut Hand, pose: &Pose| {
            h.pose_sweeps(pose);
            h.collisions
                .depth_between(Digit::Thumb, &fingers, &h.sweeps)
                .max(h.collisions.depth_in_rest_palm(Digit::Thumb, &h.sweeps))
        };
        if depth(self, base) < PRESS {
            return *base;
        }
        for open in OPEN {
            let from = self.thumb_pose(base, open);
            let at = |s: f32| -> Pose {
                let mut p = *base;
                for i in thumb_dofs() {
                    p[i] = from[i] + (base[i] - from[i]) * s;
                }
                p
            };
            if depth(self, &at(0.0)) >= PRESS {
                continue;
            }
            return at(first_press(|s| depth(self, &at(s)) >= PRESS));
        }
        *base
    }

    /// Closes every digit onto an object, as a hand grasps: each finger's
    /// flexions grow together from straight to their limits, and the thumb
    /// moves from open toward opposition, each stopping where it first
    /// presses [`PRESS`] into the object. A digit that never reaches it
    /// ends fully closed. Other angles are kept. Returns the pose.
    pub(crate) fn grasp_pose(&self, id: u32) -> Result<Pose, crate::hand::HandError> {
        let shape = self.collisions.object(id)?.shape;
        let mut w = self.clone();
        let base = self.angles;
        let depth = |h: &mut Hand, pose: &Pose, d: Digit| {
            h.pose_sweeps(pose);
            h.collisions
                .digit_spheres(d)
                .map(|i| {
                    let c = h.collisions.centre_on(i, &h.sweeps);
                    h.collisions.spheres()[i].radius - shape.distance(c).0
                })
                .fold(f32::NEG_INFINITY, f32::max)
        };
        let mut pose = base;
        for d in Digit::ALL {
            // The digit's path: s = 0 open, s = 1 fully closed.
            let (mut open, mut closed) = (pose, pose);
            let dofs = if d == Digit::Thumb {
                open = self.thumb_pose(&pose, [-10.0, 45.0, 10.0, 0.0, 0.0]);
                closed = self.thumb_pose(&pose, [5.0, 40.0, 45.0, 50.0, 70.0]);
                thumb_dofs()
            } else {
                let dofs = flex_dofs(d);
                for &i in &dofs {
                    let (lo, hi) = self.limits[i];
                    open[i] = 0.0f32.clamp(lo, hi);
                    closed[i] = hi;
                }
                dofs
            };
            let at = |s: f32| {
                let mut p = pose;
                for &i in &dofs {
                    p[i] = open[i] + (closed[i] - open[i]) * s;
                }
                p
            };
            let s = if depth(&mut w, &at(0.0), d) >= PRESS {
                0.0
            } else if depth(&mut w, &at(1.0), d) < PRESS {
                1.0
            } else {
                first_press(|s| depth(&mut w, &at(s), d) >= PRESS)
            };
            pose = at(s);
        }
        Ok(pose)
    }

    /// Finishes a preset's angles for this hand (see the module docs).
    pub(crate) fn fit_preset(&self, name: &str, table: Pose) -> Pose {
        let curled = |d: Digit| {
            dof::find(d, Joint::Pip, Axis::Flex).is_some_and(|i| table[i] > 70f32.to_radians())
        };
        let fingers: Vec<Digit> = Digit::FINGERS.into_iter().filter(|&d| curled(d)).collect();
        let pinch = matches!(name, "pinch" | "ok");
        let thumb_over = matches!(name, "fist" | "victory" | "point");
        if fingers.is_empty() && !pinch {
            return table;
        }
        let mut w = self.clone();
        w.options.fold_at_joints = false;
        w.options.resolve_collisions = false;
        w.collisions.clear_objects();
        let mut pose = table;
        if !fingers.is_empty() {
            let curls: Vec<Curl> = fingers
                .iter()
                .map(|&d| Curl {
                    dofs: flex_dofs(d),
                    digit: d,
                    lo: 0.5,
                    hi: 1.35,
                })
                .collect();
            pose = w.bisect(&pose, &curls);
        }
        if thumb_over {
            pose = w.lay_thumb(&pose);
        }
        if pinch {
            pose = w.close_pinch(&pose);
        }
        pose
    }
}

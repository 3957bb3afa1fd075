//! Fitting presets to a hand. A preset's angles are written for a typical
//! hand; on a hand with other proportions a fist's fingertips may stop short
//! of the palm or sink into it, and a pinch may miss. Presets that are about
//! contact are therefore finished per hand: each curled finger is curled
//! (its flexions scaled together) just until it presses [`PRESS`] into the
//! palm, the thumb of a fist until it presses onto the fingers, and for a
//! pinch the thumb and index together until their tips press on each other.
//! Each is a bisection on the scale, using the hand's own collision
//! primitives.

use super::Hand;
use crate::hand::dof::{self, Axis, Joint, Pose};
use crate::hand::skeleton::Digit;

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

/// The thumb's CMC (all three axes), MCP and IP flexion.
fn thumb_dofs() -> Vec<usize> {
    let mut dofs: Vec<usize> = [Joint::Cmc, Joint::Mcp, Joint::Ip]
        .iter()
        .filter_map(|&j| dof::find(Digit::Thumb, j, Axis::Flex))
        .collect();
    dofs.extend(dof::find(Digit::Thumb, Joint::Cmc, Axis::Abd));
    dofs.extend(dof::find(Digit::Thumb, Joint::Cmc, Axis::Twist));
    dofs
}

impl Hand {
    /// How deep `digit`'s distal phalanx (its tip) presses into the palm
    /// in the last update (see
    /// [`crate::hand::collide::Collisions::palm_press`]).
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
        // A finger that never reaches the palm closes as far as it can.
        let pose = self.scaled(base, curls, &hi);
        self.angles = pose;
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
        let s: Vec<f32> = reaches
            .iter()
            .zip(&hi)
            .zip(curls)
            .map(|((&r, &h), c)| if r { h } else { c.hi })
            .collect();
        self.scaled(base, curls, &s)
    }

    /// Coordinate descent on `dofs` from `base`, minimising `gap(hand)²`
    /// (metres, evaluated on the posed sweeps) plus a pull toward `base`:
    /// a millimetre of gap weighs as much as 10° of drift.
    fn descend(&mut self, base: &Pose, dofs: &[usize], gap: &dyn Fn(&Hand) -> f32) -> Pose {
        let cost = |h: &mut Hand, pose: &Pose| {
            h.rig.pose(pose, &mut h.frames, &mut h.joints);
            for s in &mut h.sweeps {
                s.update(&h.rig, &h.frames, &h.joints, &mut h.keys);
            }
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
        let axes: [(Joint, Axis); 5] = [
            (Joint::Cmc, Axis::Flex),
            (Joint::Cmc, Axis::Abd),
            (Joint::Cmc, Axis::Twist),
            (Joint::Mcp, Axis::Flex),
            (Joint::Ip, Axis::Flex),
        ];
        let fingers = Digit::FINGERS;
        let depth = |h: &mut Hand, pose: &Pose| {
            h.rig.pose(pose, &mut h.frames, &mut h.joints);
            for s in &mut h.sweeps {
                s.update(&h.rig, &h.frames, &h.joints, &mut h.keys);
            }
            h.collisions
                .depth_between(Digit::Thumb, &fingers, &h.sweeps)
                .max(h.collisions.depth_in_rest_palm(Digit::Thumb, &h.sweeps))
        };
        if depth(self, base) < PRESS {
            return *base;
        }
        for open in OPEN {
            let mut from = *base;
            for ((j, a), deg) in axes.iter().zip(open) {
                if let Some(i) = dof::find(Digit::Thumb, *j, *a) {
                    let (lo, hi) = self.limits[i];
                    from[i] = deg.to_radians().clamp(lo, hi);
                }
            }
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
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            for _ in 0..STEPS {
                let mid = 0.5 * (lo + hi);
                if depth(self, &at(mid)) >= PRESS {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return at(hi);
        }
        *base
    }

    /// Closes every digit onto an object, as a hand grasps: each finger's
    /// flexions grow together from straight to their limits, and the thumb
    /// moves from open toward opposition, each stopping where it first
    /// presses [`PRESS`] into the object. A digit that never reaches it
    /// ends fully closed. Other angles are kept. Returns the pose.
    pub(super) fn grasp_pose(&self, id: u32) -> Result<Pose, crate::hand::HandError> {
        let shape = self
            .collisions
            .objects()
            .iter()
            .find(|o| o.id == id)
            .map(|o| o.shape)
            .ok_or_else(|| {
                let known: Vec<String> = self
                    .collisions
                    .objects()
                    .iter()
                    .map(|o| o.id.to_string())
                    .collect();
                crate::hand::collide::no_object(id, &known)
            })?;
        let mut w = self.clone();
        let base = self.angles;
        let depth = |h: &mut Hand, pose: &Pose, d: Digit| {
            h.rig.pose(pose, &mut h.frames, &mut h.joints);
            h.sweeps[d.index()].update(&h.rig, &h.frames, &h.joints, &mut h.keys);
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
            let mut open = pose;
            let mut closed = pose;
            let dofs = if d == Digit::Thumb {
                let targets = [
                    (Joint::Cmc, Axis::Flex, -10.0, 5.0),
                    (Joint::Cmc, Axis::Abd, 45.0, 40.0),
                    (Joint::Cmc, Axis::Twist, 10.0, 45.0),
                    (Joint::Mcp, Axis::Flex, 0.0, 50.0),
                    (Joint::Ip, Axis::Flex, 0.0, 70.0),
                ];
                let mut dofs = Vec::new();
                for (j, a, from, to) in targets {
                    if let Some(i) = dof::find(d, j, a) {
                        let (lo, hi) = self.limits[i];
                        open[i] = f32::to_radians(from).clamp(lo, hi);
                        closed[i] = f32::to_radians(to).clamp(lo, hi);
                        dofs.push(i);
                    }
                }
                dofs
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
            if depth(&mut w, &at(0.0), d) >= PRESS {
                pose = at(0.0);
                continue;
            }
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            if depth(&mut w, &at(1.0), d) < PRESS {
                pose = at(1.0);
                continue;
            }
            for _ in 0..STEPS {
                let mid = 0.5 * (lo + hi);
                if depth(&mut w, &at(mid), d) >= PRESS {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            pose = at(hi);
        }
        Ok(pose)
    }

    /// Finishes a preset's angles for this hand (see the module docs).
    pub(super) fn fit_preset(&self, name: &str, table: Pose) -> Pose {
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

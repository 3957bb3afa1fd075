//! Fitting presets to a hand. A preset's angles are written for a typical
//! hand; on a hand with other proportions a fist's fingertips may stop short
//! of the palm or sink into it, and a pinch may miss. Presets that are about
//! contact are therefore finished per hand: each curled finger is curled
//! (its flexions scaled together) just until it presses [`PRESS`] into the
//! palm, the thumb of a fist until it presses onto the fingers, and for a
//! pinch the thumb and index together until their tips press on each other.
//! Each is a bisection on the scale, using the hand's own collision
//! primitives. A grasp closes each digit until its skin meets the object
//! ([`GRASP_PRESS`]). A fit poses its own copy of the skeleton ([`Posed`]) and
//! reads the hand's stages without changing them.

use glam::Vec3;

use crate::hand::error::HandError;
use crate::hand::model::dof::{self, Axis, Joint, Pose, DOF_COUNT};
use crate::hand::model::skeleton::{Digit, Rig};
use crate::hand::pipeline::{Pipeline, Posed};
use crate::hand::stages::binding;
use crate::hand::stages::collide::SkinContact;
use crate::hand::stages::palm::Palm;

/// How far (metres) the primitives of a fitted contact overlap.
pub const PRESS: f32 = 0.001;

/// How far (metres) a grasping digit's skin presses into the object.
pub const GRASP_PRESS: f32 = 0.0005;

/// How deep (metres) a thumb laid on the fingers of a fist may lie in a
/// finger's skin (Eq. (1) alone) before the response: a fist's thumb
/// presses the fingers' flesh in, which the skin contact resolves (it
/// eases out only from half a digit's radius in, ~4 mm); a fingertip
/// deeper than this in the thumb's base is crushed flat by it.
pub const THUMB_SINK: f32 = 0.003;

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

/// The thumb's paths onto a held object, `(open, closed)` in degrees of
/// [`THUMB_AXES`]: in opposition from the front, then wider of the fingers
/// in two steps, for a grip whose fingers are in the way.
const THUMB_GRASPS: [([f32; 5], [f32; 5]); 3] = [
    ([-10.0, 45.0, 10.0, 0.0, 0.0], [5.0, 40.0, 45.0, 50.0, 70.0]),
    (
        [-20.0, 55.0, 10.0, 0.0, 0.0],
        [-5.0, 55.0, 45.0, 45.0, 60.0],
    ),
    (
        [-30.0, 65.0, 10.0, 0.0, 0.0],
        [-15.0, 65.0, 40.0, 40.0, 50.0],
    ),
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

/// The skin rebuilt by Eq. (1) alone and judged as the skin contact
/// judges it, for the fits the collision spheres cannot decide (they stand
/// off a coarse mesh's pads and do not cover the thumb's metacarpal).
struct SkinJudge {
    skin: Vec<Vec3>,
    contact: SkinContact,
}

impl SkinJudge {
    fn new(stages: &Pipeline) -> SkinJudge {
        SkinJudge {
            skin: vec![Vec3::ZERO; stages.bindings.primary.len()],
            contact: stages.skin.clone(),
        }
    }

    /// Rebuilds the skin on the sweeps of `posed`.
    fn rebuild(&mut self, stages: &Pipeline, posed: &Posed) {
        binding::reconstruct(&stages.bindings, posed, &mut self.skin);
    }

    /// How deep (metres) the rebuilt skins of the thumb and any of
    /// `fingers` lie in each other, the deepest (negative: the narrowest
    /// gap); `None` when none is within the contact's reach
    /// ([`SkinContact::depth_with_thumb`]).
    fn with_thumb(
        &mut self,
        posed: &Posed,
        fingers: impl IntoIterator<Item = Digit>,
    ) -> Option<f32> {
        fingers
            .into_iter()
            .filter_map(|f| self.contact.depth_with_thumb(f, posed, &self.skin))
            .reduce(f32::max)
    }
}

/// A hand's skeleton posed for fitting, beside the hand's own stages.
pub(crate) struct Fitter<'a> {
    rig: &'a Rig,
    limits: &'a [(f32, f32); DOF_COUNT],
    stages: &'a Pipeline,
    posed: Posed,
}

impl<'a> Fitter<'a> {
    /// A fitter of the hand with this rig, limits and stages, starting from
    /// its skeleton `posed`.
    pub(crate) fn new(
        rig: &'a Rig,
        limits: &'a [(f32, f32); DOF_COUNT],
        stages: &'a Pipeline,
        posed: &Posed,
    ) -> Fitter<'a> {
        Fitter {
            rig,
            limits,
            stages,
            posed: posed.clone(),
        }
    }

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
        self.posed.pose(self.rig, pose);
    }

    /// Poses the skeleton, the sweeps' skin and the palm surface (`palm`,
    /// the hand's own copied, and `skin`, scratch), then tells how deep each
    /// of `digits`' distal phalanges (its tip) presses into the palm (see
    /// [`crate::hand::stages::collide::Collisions::palm_press`]).
    fn palm_depths(
        &mut self,
        pose: &Pose,
        palm: &mut Palm,
        skin: &mut [Vec3],
        digits: &[Digit],
        out: &mut [f32],
    ) {
        self.posed.pose(self.rig, pose);
        binding::reconstruct(&self.stages.bindings, &self.posed, skin);
        if self.stages.options.palm_surface {
            palm.update(&self.posed, skin);
        } else {
            palm.track(skin);
        }
        for (o, &digit) in out.iter_mut().zip(digits) {
            let s = &self.posed.sweeps[digit.index()];
            let dip = s.joint_param(digit.joints().len() - 2);
            *o = self
                .stages
                .collisions
                .palm_press(digit, dip, &self.posed.sweeps, palm);
        }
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
        let mut palm = self.stages.palm.clone();
        let mut skin = vec![Vec3::ZERO; self.stages.bindings.primary.len()];
        let digits: Vec<Digit> = curls.iter().map(|c| c.digit).collect();
        let mut depths = vec![0.0; curls.len()];
        // A finger that does not reach the palm fully closed closes as far
        // as it can (its depth need not grow steadily as it closes: a tip
        // can slide past a plane's disc, so the bisection alone would not
        // tell).
        let closed = self.scaled(base, curls, &hi);
        self.palm_depths(&closed, &mut palm, &mut skin, &digits, &mut depths);
        let reaches: Vec<bool> = depths.iter().map(|&d| d >= PRESS).collect();
        for _ in 0..STEPS {
            let mid: Vec<f32> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect();
            let pose = self.scaled(base, curls, &mid);
            self.palm_depths(&pose, &mut palm, &mut skin, &digits, &mut depths);
            for k in 0..curls.len() {
                if depths[k] >= PRESS {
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
    fn descend(
        &mut self,
        base: &Pose,
        dofs: &[usize],
        gap: &mut dyn FnMut(&Fitter) -> f32,
    ) -> Pose {
        let mut cost = |h: &mut Fitter, pose: &Pose| {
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
    /// overlap by [`PRESS`], and on until their skins (Eq. (1) alone)
    /// touch if the spheres met first, moving the thumb's CMC, MCP and IP
    /// and the index's flexions as little as it can.
    fn close_pinch(&mut self, base: &Pose) -> Pose {
        let collisions = &self.stages.collisions;
        let thumb = collisions.digit_spheres(Digit::Thumb);
        let index = collisions.digit_spheres(Digit::Index);
        if thumb.is_empty() || index.is_empty() {
            return *base;
        }
        let (ti, ii) = (thumb.end - 1, index.end - 1);
        let spheres = collisions.spheres();
        let target = spheres[ti].radius + spheres[ii].radius - PRESS;
        let mut dofs = thumb_dofs();
        dofs.extend(flex_dofs(Digit::Index));
        let mut sphere_gap = |h: &Fitter| {
            let (c, sweeps) = (&h.stages.collisions, &h.posed.sweeps);
            (c.centre_on(ti, sweeps) - c.centre_on(ii, sweeps)).length() - target
        };
        let near = self.descend(base, &dofs, &mut sphere_gap);
        // Spheres stand off the skin where it is narrower than they are (a
        // coarse mesh's pads): where the skins are still apart, they close
        // on the skin until they touch (beyond the skin contact's reach,
        // the spheres' gap stands in).
        let mut judge = SkinJudge::new(self.stages);
        let mut skin_gap = |h: &Fitter| {
            judge.rebuild(h.stages, &h.posed);
            judge
                .with_thumb(&h.posed, [Digit::Index])
                .map_or_else(|| sphere_gap(h), |depth| -depth)
        };
        self.pose_sweeps(&near);
        if skin_gap(self) <= 0.0 {
            return near;
        }
        self.descend(&near, &dofs, &mut skin_gap)
    }

    /// Lays the thumb onto the curled fingers: it closes from an open
    /// thumb (out in front of the palm, or to the side if that one already
    /// touches) along a straight path in its DOFs toward the preset's
    /// thumb, and stops where it first presses onto the fingers or the
    /// palm: its spheres [`PRESS`] into theirs, or its skin
    /// [`THUMB_SINK`] into a finger's.
    fn lay_thumb(&mut self, base: &Pose) -> Pose {
        // Open thumbs to close from, tried in turn until one is clear of the
        // fingers: in front of the palm, then out to the side.
        const OPEN: [[f32; 5]; 3] = [
            [-20.0, 45.0, 20.0, 5.0, 5.0],
            [-45.0, 20.0, 10.0, 0.0, 0.0],
            [-60.0, 5.0, 0.0, 0.0, 0.0],
        ];
        let fingers = Digit::FINGERS;
        // How far past pressing the thumb is: on the spheres, or on the skin
        // (Eq. (1) alone, judged as the skin contact judges it) where the
        // spheres do not reach (the thumb's metacarpal and the base of its
        // first phalanx: a finger's tip can lie deep in them while the
        // spheres barely touch).
        let mut judge = SkinJudge::new(self.stages);
        let mut depth = |h: &mut Fitter, pose: &Pose| {
            h.pose_sweeps(pose);
            let (c, sweeps) = (&h.stages.collisions, &h.posed.sweeps);
            let spheres = c
                .depth_between(Digit::Thumb, &fingers, sweeps)
                .max(c.depth_in_rest_palm(Digit::Thumb, sweeps));
            judge.rebuild(h.stages, &h.posed);
            let on_skin = judge
                .with_thumb(&h.posed, fingers)
                .unwrap_or(f32::NEG_INFINITY);
            spheres.max(on_skin - THUMB_SINK + PRESS)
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
    /// flexions grow together from straight to their limits, then the
    /// thumb moves from open into opposition, each stopping where its skin
    /// (Eq. (1) alone; the response then puts it on the surface) first
    /// presses [`GRASP_PRESS`] into the object, or as far into the skin of
    /// a digit placed before it that it can touch (thumb and finger). The
    /// thumb tries its paths ([`THUMB_GRASPS`]) in turn and keeps the
    /// first that ends on the object rather than on a finger (none: the
    /// first); if none does, the thumb closes first and the fingers after
    /// it. A digit that reaches nothing ends fully closed. Other angles
    /// are kept. Returns the pose.
    pub(crate) fn grasp_pose(&mut self, id: u32, base: Pose) -> Result<Pose, HandError> {
        let shape = self.stages.collisions.object(id)?.shape;
        // Each digit's skin from its MCP on: the vertices the skin contact
        // says it owns, past its MCP.
        let bindings = &self.stages.bindings;
        let skin_of: Vec<Vec<u32>> = Digit::ALL
            .iter()
            .map(|&d| {
                let mcp = self.posed.sweeps[d.index()].joint_param(1);
                self.stages
                    .skin
                    .owned(d)
                    .iter()
                    .copied()
                    .filter(|&v| {
                        bindings
                            .of(v as usize)
                            .iter()
                            .any(|b| b.sweep as usize == d.index() && b.t() >= mcp)
                    })
                    .collect()
            })
            .collect();
        let mut judge = SkinJudge::new(self.stages);
        // How far past pressing digit `d` is (positive: it presses), on the
        // object and on the digits `placed` before it that the skin contact
        // judges against it (the thumb and a finger): its skin (Eq. (1)
        // alone) [`GRASP_PRESS`] into either (on the skin, not on the
        // collision spheres, which stand off it).
        let mut depth = |h: &mut Fitter, pose: &Pose, d: Digit, placed: &[Digit]| -> (f32, f32) {
            h.pose_sweeps(pose);
            judge.rebuild(h.stages, &h.posed);
            let sunk = skin_of[d.index()]
                .iter()
                .map(|&v| -shape.distance(judge.skin[v as usize]).0)
                .fold(f32::NEG_INFINITY, f32::max)
                - GRASP_PRESS;
            // The finger of each thumb–finger pair among them.
            let fingers = placed.iter().filter_map(|&e| match d {
                Digit::Thumb => Some(e),
                _ => (e == Digit::Thumb).then_some(d),
            });
            let on_digits = judge
                .with_thumb(&h.posed, fingers)
                .unwrap_or(f32::NEG_INFINITY)
                - GRASP_PRESS;
            (sunk, on_digits)
        };
        // Fingers first, then the thumb round their grip; a thumb that
        // lands on a finger whatever its path closes first instead.
        const FINGERS_FIRST: [Digit; 5] = [
            Digit::Index,
            Digit::Middle,
            Digit::Ring,
            Digit::Little,
            Digit::Thumb,
        ];
        let mut pose = base;
        for order in [FINGERS_FIRST, Digit::ALL] {
            pose = base;
            let mut thumb_on_object = false;
            for (n, &d) in order.iter().enumerate() {
                let placed = &order[..n];
                // The digit's paths, tried in turn: s = 0 open, s = 1 fully
                // closed. The thumb comes from the front, or wider of the
                // fingers, until it lands on the object itself.
                let paths: Vec<(Pose, Pose, Vec<usize>)> = if d == Digit::Thumb {
                    THUMB_GRASPS
                        .iter()
                        .map(|&(o, c)| {
                            (
                                self.thumb_pose(&pose, o),
                                self.thumb_pose(&pose, c),
                                thumb_dofs(),
                            )
                        })
                        .collect()
                } else {
                    let dofs = flex_dofs(d);
                    let (mut open, mut closed) = (pose, pose);
                    for &i in &dofs {
                        let (lo, hi) = self.limits[i];
                        open[i] = 0.0f32.clamp(lo, hi);
                        closed[i] = hi;
                    }
                    vec![(open, closed, dofs)]
                };
                let mut chosen = None;
                for (open, closed, dofs) in &paths {
                    let at = |s: f32| {
                        let mut p = pose;
                        for &i in dofs {
                            p[i] = open[i] + (closed[i] - open[i]) * s;
                        }
                        p
                    };
                    let mut presses = |h: &mut Fitter, s: f32| {
                        let (a, b) = depth(h, &at(s), d, placed);
                        a.max(b) >= 0.0
                    };
                    let s = if presses(self, 0.0) {
                        0.0
                    } else if !presses(self, 1.0) {
                        1.0
                    } else {
                        first_press(|s| presses(self, s))
                    };
                    let end = at(s);
                    let (on_object, on_digits) = depth(self, &end, d, placed);
                    chosen.get_or_insert(end);
                    if on_object >= -GRASP_PRESS && on_object >= on_digits {
                        chosen = Some(end);
                        thumb_on_object |= d == Digit::Thumb;
                        break;
                    }
                }
                pose = chosen.unwrap_or(pose);
            }
            if thumb_on_object {
                break;
            }
        }
        Ok(pose)
    }

    /// Finishes a preset's angles for this hand (see the module docs).
    pub(crate) fn fit_preset(&mut self, name: &str, table: Pose) -> Pose {
        let curled = |d: Digit| {
            dof::find(d, Joint::Pip, Axis::Flex).is_some_and(|i| table[i] > 70f32.to_radians())
        };
        let fingers: Vec<Digit> = Digit::FINGERS.into_iter().filter(|&d| curled(d)).collect();
        let pinch = matches!(name, "pinch" | "ok");
        let thumb_over = matches!(name, "fist" | "victory" | "point");
        if fingers.is_empty() && !pinch {
            return table;
        }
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
            pose = self.bisect(&pose, &curls);
        }
        if thumb_over {
            pose = self.lay_thumb(&pose);
        }
        if pinch {
            pose = self.close_pinch(&pose);
        }
        pose
    }
}

//! Posing by hand: joint handles and the screen-space drag solver, undo and
//! redo, and the eased animation between poses. Pure Rust, no browser.

use glam::{Mat4, Vec2, Vec3};

use super::camera::View;
use crate::geom::frame::Frame;
use crate::hand::model::dof::{Axis, Joint, Pose, DOFS, DOF_COUNT};
use crate::hand::model::skeleton::{Rig, BONE_COUNT, JOINT_COUNT};
use crate::hand::{Digit, Hand, JointId};

/// A draggable joint: the DOFs it bends and where it sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handle {
    /// `<digit>.<joint>`, e.g. `index.mcp`.
    pub name: &'static str,
    /// The joint it sits on.
    pub joint: JointId,
    /// The next joint down the chain: the point the drag moves.
    pub child: JointId,
    /// Index of its flexion DOF.
    pub flex: usize,
    /// Index of its abduction DOF, where the joint has one.
    pub abd: Option<usize>,
}

fn joint_slot(digit: Digit, joint: Joint) -> usize {
    match (digit, joint) {
        (_, Joint::Cmc) => 0,
        (_, Joint::Mcp) => 1,
        (Digit::Thumb, Joint::Ip) | (_, Joint::Pip) => 2,
        _ => 3,
    }
}

/// Every joint with a flexion DOF (17): thumb CMC, MCP, IP; each finger's
/// MCP, PIP, DIP; the ring and little fingers' CMC.
#[must_use]
pub fn handles() -> Vec<Handle> {
    DOFS.iter()
        .enumerate()
        .filter(|(_, d)| d.axis == Axis::Flex)
        .map(|(i, d)| {
            let slot = joint_slot(d.digit, d.joint);
            let chain = d.digit.joints();
            let abd = DOFS
                .iter()
                .position(|o| o.digit == d.digit && o.joint == d.joint && o.axis == Axis::Abd);
            Handle {
                name: &d.name[..d.name.len() - ".flex".len()],
                joint: chain[slot],
                child: chain[slot + 1],
                flex: i,
                abd,
            }
        })
        .collect()
}

/// Forward kinematics scratch, allocated once.
#[derive(Debug, Clone)]
pub struct Kinematics {
    frames: [Frame; BONE_COUNT],
    joints: [Vec3; JOINT_COUNT],
}

impl Default for Kinematics {
    fn default() -> Self {
        Kinematics {
            frames: [Frame::IDENTITY; BONE_COUNT],
            joints: [Vec3::ZERO; JOINT_COUNT],
        }
    }
}

impl Kinematics {
    /// How a joint moves on screen per radian of DOF `i` (px/rad), taken
    /// inward from a limit.
    fn derivative(
        &mut self,
        rig: &Rig,
        limits: &[(f32, f32); DOF_COUNT],
        pose: &Pose,
        i: usize,
        j: JointId,
        model: Mat4,
        view: &View,
    ) -> Option<Vec2> {
        const EPS: f32 = 0.01;
        let p = self.joint_px(rig, pose, j, model, view)?;
        let mut q = *pose;
        let h = if q[i] + EPS > limits[i].1 { -EPS } else { EPS };
        q[i] += h;
        Some((self.joint_px(rig, &q, j, model, view)? - p) / h)
    }

    fn joint_px(
        &mut self,
        rig: &Rig,
        pose: &Pose,
        j: JointId,
        model: Mat4,
        view: &View,
    ) -> Option<Vec2> {
        rig.pose(pose, &mut self.frames, &mut self.joints);
        view.project(model.transform_point3(self.joints[j.index()]))
            .map(|(p, _)| p)
    }
}

/// Pixels across the bend direction a drag may stray before it spreads.
const SPREAD_DEAD_ZONE: f32 = 12.0;

/// How a drag of one handle maps to angles, fixed when the drag starts.
///
/// The child joint moves, per radian of flexion, along `a` on screen; but
/// seen from the palm or the back, flexion moves it toward or away from the
/// eye and the finger only looks shorter. So flexion follows the pointer's
/// offset along a blend of `a` (as much as flexion shows on screen) and of
/// "toward the joint" (the rest): drag across the finger seen from the
/// side, or down the finger seen from the palm, and it bends. Abduction
/// follows the offset across that, at its own rate on screen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragFrame {
    start: Pose,
    /// Unit screen direction that bends, and px per radian along it.
    bend: (Vec2, f32),
    /// Unit screen direction that spreads, and px per radian.
    spread: Option<(Vec2, f32)>,
}

/// The drag frame of `handle` at `pose`; `None` when the joint cannot be
/// seen (behind the eye).
#[must_use]
pub fn begin_drag(
    rig: &Rig,
    limits: &[(f32, f32); DOF_COUNT],
    pose: &Pose,
    handle: &Handle,
    model: Mat4,
    view: &View,
    k: &mut Kinematics,
) -> Option<DragFrame> {
    let joint = k.joint_px(rig, pose, handle.joint, model, view)?;
    let child = k.joint_px(rig, pose, handle.child, model, view)?;
    let a = k.derivative(rig, limits, pose, handle.flex, handle.child, model, view)?;
    let bone = child - joint;
    let reach = bone.length().max(a.length()).max(8.0);
    let shown = (a.length() / reach).clamp(0.0, 1.0);
    let toward_joint = -bone.normalize_or(Vec2::Y);
    let dir = (a.normalize_or_zero() * shown + toward_joint * (1.0 - shown * shown).sqrt())
        .normalize_or(Vec2::Y);
    let spread = handle.abd.and_then(|abd| {
        let b = k.derivative(rig, limits, pose, abd, handle.child, model, view)?;
        let across = Vec2::new(-dir.y, dir.x);
        let rate = b.dot(across);
        (rate.abs() > 1.0).then(|| (across * rate.signum(), rate.abs()))
    });
    Some(DragFrame {
        start: *pose,
        bend: (dir, reach),
        spread,
    })
}

/// The pose for a pointer `offset` (CSS px) from where the drag started:
/// the drag frame's start pose with the handle's flexion (and abduction)
/// moved, within the limits. Returns whether `pose` changed.
pub fn drag_pose(
    frame: &DragFrame,
    handle: &Handle,
    limits: &[(f32, f32); DOF_COUNT],
    offset: Vec2,
    pose: &mut Pose,
) -> bool {
    if !offset.is_finite() {
        return false;
    }
    let before = *pose;
    let set = |pose: &mut Pose, i: usize, v: f32| pose[i] = v.clamp(limits[i].0, limits[i].1);
    let (dir, rate) = frame.bend;
    set(
        pose,
        handle.flex,
        frame.start[handle.flex] + offset.dot(dir) / rate,
    );
    if let (Some(abd), Some((dir, rate))) = (handle.abd, frame.spread) {
        // A dead zone: a drag a little off the finger's line does not spread it.
        let x = offset.dot(dir);
        let x = x.signum() * (x.abs() - SPREAD_DEAD_ZONE).max(0.0);
        set(pose, abd, frame.start[abd] + x / rate);
    }
    *pose != before
}

/// Limits of every DOF of a hand, in DOF order.
#[must_use]
pub fn all_limits(hand: &Hand) -> [(f32, f32); DOF_COUNT] {
    let mut out = [(0.0, 0.0); DOF_COUNT];
    for (o, d) in out.iter_mut().zip(DOFS.iter()) {
        *o = hand.limits(d.name).unwrap_or((0.0, 0.0));
    }
    out
}

/// One undo step: the state string (lines and flags) and the exact angles.
#[derive(Debug, Clone, PartialEq)]
struct Entry {
    state: String,
    pose: Pose,
    /// The slider being dragged when this was recorded: successive edits
    /// of the same DOF merge into one step.
    key: Option<usize>,
}

/// Undo and redo of pose and palm-line edits.
#[derive(Debug, Clone, Default)]
pub struct History {
    entries: Vec<Entry>,
    at: usize,
}

/// Steps kept.
pub const HISTORY_LIMIT: usize = 200;

impl History {
    /// Forgets everything; the hand as it is now is the only step.
    pub fn reset(&mut self, hand: &Hand) {
        self.entries.clear();
        self.entries.push(Entry {
            state: hand.encode_state(),
            pose: *hand.angles(),
            key: None,
        });
        self.at = 0;
    }

    /// Records the hand as it is now, after an edit. `key` names a slider's
    /// DOF: edits of the same DOF in a row make one step. Nothing is
    /// recorded when nothing changed.
    pub fn record(&mut self, hand: &Hand, key: Option<usize>) {
        let e = Entry {
            state: hand.encode_state(),
            pose: *hand.angles(),
            key,
        };
        if self.entries.is_empty() {
            self.entries.push(e);
            self.at = 0;
            return;
        }
        let cur = &self.entries[self.at];
        if cur.state == e.state && cur.pose == e.pose {
            return;
        }
        let merge = key.is_some() && cur.key == key && self.at > 0;
        self.entries.truncate(self.at + 1);
        if merge {
            self.entries[self.at] = e;
            return;
        }
        self.entries.push(e);
        if self.entries.len() > HISTORY_LIMIT {
            self.entries.remove(0);
        }
        self.at = self.entries.len() - 1;
    }

    /// Ends a run of slider edits: the next edit is a step of its own.
    pub fn seal(&mut self) {
        if let Some(e) = self.entries.get_mut(self.at) {
            e.key = None;
        }
    }

    /// Whether there is a step to go back to.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.at > 0
    }

    /// Whether there is a step to go forward to.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        self.at + 1 < self.entries.len()
    }

    /// Goes one step back and puts the hand in that state.
    pub fn undo(&mut self, hand: &mut Hand) -> bool {
        if !self.can_undo() {
            return false;
        }
        self.at -= 1;
        self.apply(hand)
    }

    /// Goes one step forward and puts the hand in that state.
    pub fn redo(&mut self, hand: &mut Hand) -> bool {
        if !self.can_redo() {
            return false;
        }
        self.at += 1;
        self.apply(hand)
    }

    fn apply(&mut self, hand: &mut Hand) -> bool {
        self.seal();
        let e = &self.entries[self.at];
        // Strings this history made decode; the exact angles then replace
        // the quantised ones.
        hand.decode_state(&e.state).is_ok() && hand.set_angles(&e.pose).is_ok()
    }
}

/// An eased move from one pose to another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tween {
    from: Pose,
    to: Pose,
    start: f64,
    seconds: f64,
}

impl Tween {
    /// From `from` to `to` over `seconds`, starting at `now` (seconds).
    #[must_use]
    pub fn new(from: Pose, to: Pose, now: f64, seconds: f64) -> Tween {
        Tween {
            from,
            to,
            start: now,
            seconds: seconds.max(1e-3),
        }
    }

    /// The pose at `now` and whether the move is over.
    #[must_use]
    pub fn at(&self, now: f64) -> (Pose, bool) {
        let t = ((now - self.start) / self.seconds).clamp(0.0, 1.0) as f32;
        // Smootherstep: no jolt at either end.
        let s = t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
        let mut out = self.from;
        for (o, (a, b)) in out.iter_mut().zip(self.from.iter().zip(self.to.iter())) {
            *o = a + (b - a) * s;
        }
        (out, t >= 1.0)
    }

    /// Where the move ends.
    #[must_use]
    pub fn target(&self) -> &Pose {
        &self.to
    }
}

/// The palm line nearest to `uv` within `tolerance` (in `(u, v)`), by id.
#[must_use]
pub fn line_near(hand: &Hand, uv: Vec2, tolerance: f32) -> Option<u32> {
    let mut best = (tolerance, None);
    for l in hand.palm_lines() {
        for w in l.points.windows(2) {
            let ab = w[1] - w[0];
            let s = ((uv - w[0]).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
            let d = (w[0] + ab * s - uv).length();
            if d < best.0 {
                best = (d, Some(l.id));
            }
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::Side;
    use crate::viewer::camera::{upright_frame, Camera};

    fn hand() -> Hand {
        Hand::default_hand(Side::Right, 2000).unwrap()
    }

    #[test]
    fn seventeen_handles_each_on_its_own_joint() {
        let h = handles();
        assert_eq!(h.len(), 17);
        let names: Vec<_> = h.iter().map(|h| h.name).collect();
        for n in [
            "thumb.cmc",
            "thumb.ip",
            "index.mcp",
            "little.dip",
            "ring.cmc",
        ] {
            assert!(names.contains(&n), "{n} in {names:?}");
        }
        let idx = h.iter().find(|h| h.name == "index.mcp").unwrap();
        assert_eq!(
            (idx.joint, idx.child),
            (JointId::IndexMcp, JointId::IndexPip)
        );
        assert!(idx.abd.is_some());
        assert!(h
            .iter()
            .find(|h| h.name == "index.pip")
            .unwrap()
            .abd
            .is_none());
        assert_eq!(
            h.iter().find(|h| h.name == "thumb.ip").unwrap().child,
            JointId::ThumbTip
        );
    }

    fn framed_view(hand: &Hand, yaw: f32) -> (Mat4, View) {
        let model = upright_frame(hand.joint_positions(), hand.side()).unwrap();
        let mut cam = Camera::default();
        let pts: Vec<Vec3> = hand
            .deformed()
            .iter()
            .map(|p| model.transform_point3(*p))
            .collect();
        let (lo, hi) = crate::viewer::camera::bounds(pts.into_iter()).unwrap();
        cam.frame(lo, hi);
        cam.yaw = yaw;
        (model, cam.view(Vec2::new(800.0, 600.0)))
    }

    #[test]
    fn dragging_down_the_finger_seen_from_the_palm_bends_it() {
        let mut hand = hand();
        hand.update();
        // The viewer's home view: the palm, a little from the side.
        let (model, view) = framed_view(&hand, 22f32.to_radians());
        let h = handles()
            .into_iter()
            .find(|h| h.name == "index.mcp")
            .unwrap();
        let abd = h.abd.unwrap();
        let limits = all_limits(&hand);
        let mut k = Kinematics::default();
        let rest = *hand.angles();
        let f = begin_drag(hand.rig(), &limits, &rest, &h, model, &view, &mut k).unwrap();
        let mut pose = rest;
        assert!(drag_pose(&f, &h, &limits, Vec2::new(0.0, 30.0), &mut pose));
        assert!(
            pose[h.flex] > rest[h.flex] + 0.2,
            "flex {} → {}",
            rest[h.flex],
            pose[h.flex]
        );
        assert!(
            (pose[abd] - rest[abd]).abs() < 0.1,
            "abd {} → {}",
            rest[abd],
            pose[abd]
        );
        // Only that joint's DOFs move.
        for (i, (a, b)) in pose.iter().zip(&rest).enumerate() {
            if i != h.flex && i != abd {
                assert_eq!(a, b, "{}", DOFS[i].name);
            }
        }
        // Up the finger: it straightens past rest, to its limit at most.
        let mut up = rest;
        drag_pose(&f, &h, &limits, Vec2::new(0.0, -2000.0), &mut up);
        assert_eq!(up[h.flex], limits[h.flex].0);
        // Far down: the flexion limit.
        let mut far = rest;
        drag_pose(&f, &h, &limits, Vec2::new(0.0, 2000.0), &mut far);
        assert_eq!(far[h.flex], limits[h.flex].1);
        // Sideways: it spreads, and the spread follows the pointer's side.
        let (dir, _) = f.spread.unwrap();
        let mut wide = rest;
        drag_pose(&f, &h, &limits, dir * 30.0, &mut wide);
        assert!(
            wide[abd] > rest[abd] + 0.05,
            "abd {} → {}",
            rest[abd],
            wide[abd]
        );
        let before = k
            .joint_px(hand.rig(), &rest, h.child, model, &view)
            .unwrap();
        let after = k
            .joint_px(hand.rig(), &wide, h.child, model, &view)
            .unwrap();
        assert!(
            (after - before).dot(dir) > 5.0,
            "{before} → {after} along {dir}"
        );
        // NaN changes nothing.
        let mut same = rest;
        assert!(!drag_pose(&f, &h, &limits, Vec2::NAN, &mut same));
        assert_eq!(same, rest);
    }

    #[test]
    fn dragging_across_the_finger_seen_from_the_side_bends_it_under_the_pointer() {
        let mut hand = hand();
        hand.update();
        // From the thumb side (+X of the display frame is the index side of a right hand).
        let (model, view) = framed_view(&hand, 90f32.to_radians());
        let h = handles()
            .into_iter()
            .find(|h| h.name == "index.pip")
            .unwrap();
        let limits = all_limits(&hand);
        let mut k = Kinematics::default();
        let rest = *hand.angles();
        let f = begin_drag(hand.rig(), &limits, &rest, &h, model, &view, &mut k).unwrap();
        let a = k
            .derivative(hand.rig(), &limits, &rest, h.flex, h.child, model, &view)
            .unwrap();
        let mut pose = rest;
        drag_pose(&f, &h, &limits, a.normalize() * 10.0, &mut pose);
        assert!(pose[h.flex] > rest[h.flex] + 0.05);
        // The child joint lands near the pointer.
        let start = k
            .joint_px(hand.rig(), &rest, h.child, model, &view)
            .unwrap();
        let now = k
            .joint_px(hand.rig(), &pose, h.child, model, &view)
            .unwrap();
        assert!(
            (now - (start + a.normalize() * 10.0)).length() < 4.0,
            "{start} → {now}"
        );
    }

    #[test]
    fn history_undoes_redoes_and_merges_slider_runs() {
        let mut hand = hand();
        let mut h = History::default();
        h.reset(&hand);
        let rest = hand.angle("index.mcp.flex").unwrap();
        assert!(!h.can_undo());
        hand.set_angle("index.mcp.flex", 0.3).unwrap();
        h.record(&hand, Some(6));
        hand.set_angle("index.mcp.flex", 0.5).unwrap();
        h.record(&hand, Some(6));
        h.seal();
        hand.set_preset("fist").unwrap();
        h.record(&hand, None);
        hand.clear_palm_lines();
        h.record(&hand, None);
        // Recording an unchanged hand adds nothing.
        h.record(&hand, None);
        assert!(hand.palm_lines().is_empty());
        assert!(h.undo(&mut hand));
        assert_eq!(hand.palm_lines().len(), 3);
        assert!(h.undo(&mut hand));
        assert_eq!(hand.angle("index.mcp.flex").unwrap(), 0.5);
        assert!(h.undo(&mut hand));
        assert_eq!(hand.angle("index.mcp.flex").unwrap(), rest);
        assert!(!h.undo(&mut hand));
        assert!(h.redo(&mut hand) && h.redo(&mut hand) && h.redo(&mut hand));
        assert!(hand.palm_lines().is_empty());
        assert!(!h.redo(&mut hand));
        // A new edit after an undo drops the redo branch.
        h.undo(&mut hand);
        hand.set_angle("ring.pip.flex", 0.7).unwrap();
        h.record(&hand, None);
        assert!(!h.can_redo());
    }

    #[test]
    fn tween_eases_from_start_to_end() {
        let a = [0.0; DOF_COUNT];
        let mut b = [0.0; DOF_COUNT];
        b[3] = 1.0;
        let t = Tween::new(a, b, 10.0, 0.5);
        assert_eq!(t.at(9.0), (a, false));
        let (mid, done) = t.at(10.25);
        assert!(!done && (mid[3] - 0.5).abs() < 1e-6);
        assert!(t.at(10.05).0[3] < 0.05, "slow start");
        assert_eq!(t.at(11.0), (b, true));
    }

    #[test]
    fn line_near_finds_the_crease_under_a_point() {
        let hand = hand();
        let first = &hand.palm_lines()[0];
        let p = first.points[first.points.len() / 2];
        assert_eq!(
            line_near(&hand, p + Vec2::new(0.005, 0.0), 0.03),
            Some(first.id)
        );
        assert_eq!(line_near(&hand, Vec2::new(-1.0, -1.0), 0.03), None);
    }
}

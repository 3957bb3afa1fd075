//! Posing by hand: joint handles and the screen-space drag solver, undo and
//! redo, and the eased animation between poses. Pure Rust, no browser.

use glam::{Mat4, Vec2, Vec3};

use super::camera::View;
use crate::hand::dof::{Axis, Joint, Pose, DOFS, DOF_COUNT};
use crate::hand::skeleton::{Rig, BONE_COUNT, JOINT_COUNT};
use crate::geom::frame::Frame;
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
    fn joint_px(&mut self, rig: &Rig, pose: &Pose, j: JointId, model: Mat4, view: &View) -> Option<Vec2> {
        rig.pose(pose, &mut self.frames, &mut self.joints);
        view.project(model.transform_point3(self.joints[j.index()]))
            .map(|(p, _)| p)
    }
}

/// One step of the drag: bends `handle`'s joint (flexion, and abduction
/// where it has one) so that its child joint shows as near `target` (CSS
/// pixels) as the limits allow. Damped Gauss–Newton on a numerical
/// Jacobian; the other DOFs are kept. Returns whether the pose changed.
pub fn drag_to(
    rig: &Rig,
    limits: &[(f32, f32); DOF_COUNT],
    pose: &mut Pose,
    handle: &Handle,
    target: Vec2,
    model: Mat4,
    view: &View,
    k: &mut Kinematics,
) -> bool {
    if !target.is_finite() {
        return false;
    }
    let before = *pose;
    let dofs = [Some(handle.flex), handle.abd];
    const EPS: f32 = 0.01;
    for _ in 0..8 {
        let Some(p) = k.joint_px(rig, pose, handle.child, model, view) else {
            break;
        };
        let r = p - target;
        if r.length() < 0.25 {
            break;
        }
        let mut cols = [Vec2::ZERO; 2];
        for (c, d) in cols.iter_mut().zip(dofs) {
            let Some(i) = d else { continue };
            let mut q = *pose;
            // Differences taken inward from a limit stay inside it.
            let step = if q[i] + EPS > limits[i].1 { -EPS } else { EPS };
            q[i] += step;
            if let Some(pq) = k.joint_px(rig, &q, handle.child, model, view) {
                *c = (pq - p) / step;
            }
        }
        // (JᵀJ + λI) δ = −Jᵀ r, 2×2.
        let (a, b) = (cols[0], cols[1]);
        let (jtj00, jtj01, jtj11) = (a.dot(a), a.dot(b), b.dot(b));
        let lambda = 0.05 * (jtj00 + jtj11) + 1e-3;
        let (m00, m01, m11) = (jtj00 + lambda, jtj01, jtj11 + lambda);
        let (g0, g1) = (-a.dot(r), -b.dot(r));
        let det = m00 * m11 - m01 * m01;
        if det.abs() < 1e-12 {
            break;
        }
        let mut delta = Vec2::new((g0 * m11 - g1 * m01) / det, (m00 * g1 - m01 * g0) / det);
        delta = delta.clamp_length_max(0.3);
        let mut moved = false;
        for (d, i) in [delta.x, delta.y].into_iter().zip(dofs) {
            let Some(i) = i else { continue };
            let v = (pose[i] + d).clamp(limits[i].0, limits[i].1);
            moved |= (v - pose[i]).abs() > 1e-6;
            pose[i] = v;
        }
        if !moved {
            break;
        }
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
        for n in ["thumb.cmc", "thumb.ip", "index.mcp", "little.dip", "ring.cmc"] {
            assert!(names.contains(&n), "{n} in {names:?}");
        }
        let idx = h.iter().find(|h| h.name == "index.mcp").unwrap();
        assert_eq!((idx.joint, idx.child), (JointId::IndexMcp, JointId::IndexPip));
        assert!(idx.abd.is_some());
        assert!(h.iter().find(|h| h.name == "index.pip").unwrap().abd.is_none());
        assert_eq!(h.iter().find(|h| h.name == "thumb.ip").unwrap().child, JointId::ThumbTip);
    }

    #[test]
    fn dragging_follows_the_pointer_within_the_limits() {
        let mut hand = hand();
        hand.update();
        let model = upright_frame(hand.joint_positions(), hand.side()).unwrap();
        let mut cam = Camera::default();
        let pts: Vec<Vec3> = hand.deformed().iter().map(|p| model.transform_point3(*p)).collect();
        let (lo, hi) = crate::viewer::camera::bounds(pts.into_iter()).unwrap();
        cam.frame(lo, hi);
        let view = cam.view(Vec2::new(800.0, 600.0));
        let h = handles().into_iter().find(|h| h.name == "index.mcp").unwrap();
        let limits = all_limits(&hand);
        let mut k = Kinematics::default();
        let mut pose = *hand.angles();
        let start = k.joint_px(hand.rig(), &pose, h.child, model, &view).unwrap();
        // Down the screen a little: the finger bends toward the palm.
        let target = start + Vec2::new(0.0, 25.0);
        assert!(drag_to(hand.rig(), &limits, &mut pose, &h, target, model, &view, &mut k));
        assert!(pose[h.flex] > hand.angles()[h.flex] + 0.05, "flex {} → {}", hand.angles()[h.flex], pose[h.flex]);
        let reached = k.joint_px(hand.rig(), &pose, h.child, model, &view).unwrap();
        assert!((reached - target).length() < (start - target).length() * 0.5, "{start} → {reached}, wanted {target}");
        // Only that joint's DOFs moved.
        for (i, (a, b)) in pose.iter().zip(hand.angles()).enumerate() {
            if i != h.flex && Some(i) != h.abd {
                assert_eq!(a, b, "{}", DOFS[i].name);
            }
        }
        // Far beyond reach: stops at the limit.
        let mut far = *hand.angles();
        for _ in 0..20 {
            drag_to(hand.rig(), &limits, &mut far, &h, start + Vec2::new(0.0, 2000.0), model, &view, &mut k);
        }
        assert!(far[h.flex] <= limits[h.flex].1 + 1e-6);
        assert!(!drag_to(hand.rig(), &limits, &mut far, &h, Vec2::NAN, model, &view, &mut k));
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
        assert_eq!(line_near(&hand, p + Vec2::new(0.005, 0.0), 0.03), Some(first.id));
        assert_eq!(line_near(&hand, Vec2::new(-1.0, -1.0), 0.03), None);
    }
}

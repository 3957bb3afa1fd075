//! The simplified hand skeleton of the paper's Fig. 2(a): the wrist, the
//! carpometacarpal (CMC), metacarpophalangeal (MCP), proximal and distal
//! interphalangeal (PIP, DIP) joints of the four fingers, and the CMC, MCP
//! and interphalangeal (IP) joints of the thumb, plus each digit's tip.

use glam::Vec3;

/// Which hand. A left hand is the mirror image of a right hand through the
/// plane x = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Left hand.
    Left,
    /// Right hand.
    Right,
}

impl Side {
    /// `"left"` or `"right"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// Parses `"left"`/`"right"` (any case, also `"l"`/`"r"`).
    #[must_use]
    pub fn parse(s: &str) -> Option<Side> {
        match s.to_ascii_lowercase().as_str() {
            "left" | "l" => Some(Side::Left),
            "right" | "r" => Some(Side::Right),
            _ => None,
        }
    }
}

/// A digit: the thumb or one of the four fingers. Each has one control sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Digit {
    /// Thumb (joints CMC, MCP, IP).
    Thumb = 0,
    /// Index finger.
    Index = 1,
    /// Middle finger.
    Middle = 2,
    /// Ring finger.
    Ring = 3,
    /// Little finger.
    Little = 4,
}

impl Digit {
    /// All five, thumb first.
    pub const ALL: [Digit; 5] = [
        Digit::Thumb,
        Digit::Index,
        Digit::Middle,
        Digit::Ring,
        Digit::Little,
    ];
    /// The four fingers.
    pub const FINGERS: [Digit; 4] = [Digit::Index, Digit::Middle, Digit::Ring, Digit::Little];

    /// The lowercase name used in DOF names (`thumb`, `index`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        ["thumb", "index", "middle", "ring", "little"][self as usize]
    }

    /// Position in [`Digit::ALL`].
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// Joints from the base to the tip: thumb `[CMC, MCP, IP, TIP]`, fingers
    /// `[CMC, MCP, PIP, DIP, TIP]`.
    #[must_use]
    pub fn joints(self) -> &'static [JointId] {
        use JointId::*;
        match self {
            Digit::Thumb => &[ThumbCmc, ThumbMcp, ThumbIp, ThumbTip],
            Digit::Index => &[IndexCmc, IndexMcp, IndexPip, IndexDip, IndexTip],
            Digit::Middle => &[MiddleCmc, MiddleMcp, MiddlePip, MiddleDip, MiddleTip],
            Digit::Ring => &[RingCmc, RingMcp, RingPip, RingDip, RingTip],
            Digit::Little => &[LittleCmc, LittleMcp, LittlePip, LittleDip, LittleTip],
        }
    }
}

/// Number of canonical joints (the same 25 as WebXR Hand Input).
pub const JOINT_COUNT: usize = 25;

/// The 25 canonical joints, in the order of the WebXR Hand Input spec.
/// A joint names the point at the proximal end of its bone: `IndexCmc` is the
/// base of the index metacarpal, `IndexMcp` the knuckle, `IndexTip` the
/// fingertip.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JointId {
    Wrist = 0,
    ThumbCmc,
    ThumbMcp,
    ThumbIp,
    ThumbTip,
    IndexCmc,
    IndexMcp,
    IndexPip,
    IndexDip,
    IndexTip,
    MiddleCmc,
    MiddleMcp,
    MiddlePip,
    MiddleDip,
    MiddleTip,
    RingCmc,
    RingMcp,
    RingPip,
    RingDip,
    RingTip,
    LittleCmc,
    LittleMcp,
    LittlePip,
    LittleDip,
    LittleTip,
}

impl JointId {
    /// All 25, in order.
    pub const ALL: [JointId; JOINT_COUNT] = {
        use JointId::*;
        [
            Wrist, ThumbCmc, ThumbMcp, ThumbIp, ThumbTip, IndexCmc, IndexMcp, IndexPip, IndexDip,
            IndexTip, MiddleCmc, MiddleMcp, MiddlePip, MiddleDip, MiddleTip, RingCmc, RingMcp,
            RingPip, RingDip, RingTip, LittleCmc, LittleMcp, LittlePip, LittleDip, LittleTip,
        ]
    };

    /// The WebXR Hand Input name (`wrist`, `thumb-metacarpal`,
    /// `index-finger-phalanx-proximal`, ...).
    #[must_use]
    pub fn webxr_name(self) -> &'static str {
        [
            "wrist",
            "thumb-metacarpal",
            "thumb-phalanx-proximal",
            "thumb-phalanx-distal",
            "thumb-tip",
            "index-finger-metacarpal",
            "index-finger-phalanx-proximal",
            "index-finger-phalanx-intermediate",
            "index-finger-phalanx-distal",
            "index-finger-tip",
            "middle-finger-metacarpal",
            "middle-finger-phalanx-proximal",
            "middle-finger-phalanx-intermediate",
            "middle-finger-phalanx-distal",
            "middle-finger-tip",
            "ring-finger-metacarpal",
            "ring-finger-phalanx-proximal",
            "ring-finger-phalanx-intermediate",
            "ring-finger-phalanx-distal",
            "ring-finger-tip",
            "pinky-finger-metacarpal",
            "pinky-finger-phalanx-proximal",
            "pinky-finger-phalanx-intermediate",
            "pinky-finger-phalanx-distal",
            "pinky-finger-tip",
        ][self as usize]
    }

    /// Position in [`JointId::ALL`].
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Joint centres of a hand in its rest pose (the pose the mesh was modelled
/// in), in the mesh's coordinates (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestJoints {
    /// Every joint's centre, indexed by [`JointId::index`].
    pub positions: [Vec3; JOINT_COUNT],
}

impl RestJoints {
    /// The centre of one joint.
    #[must_use]
    pub fn get(&self, j: JointId) -> Vec3 {
        self.positions[j.index()]
    }

    /// Mirrors through x = 0, as [`crate::hand::Mesh::mirror_x`] does.
    pub fn mirror_x(&mut self) {
        for p in &mut self.positions {
            p.x = -p.x;
        }
    }

    /// True when every position is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.positions.iter().all(|p| p.is_finite())
    }
}

// ---------------------------------------------------------------------------
// The rig: rest frames, anatomical zero frames, and posing.
// ---------------------------------------------------------------------------

use glam::Quat;

use crate::geom::Frame;
use crate::hand::error::HandError;
use crate::hand::model::dof::{self, Axis, Joint, Pose, DOF_COUNT};

/// Number of bones: three for the thumb, four for each finger.
pub const BONE_COUNT: usize = 19;

/// First bone of each digit in the bone list.
pub const BONE_START: [usize; 5] = [0, 3, 7, 11, 15];

/// How a bone's joint rotates (which axes its angles turn about).
///
/// A bone frame has `y` along the bone (toward its distal joint), `z` toward
/// the palm side (the way flexion moves the bone) and `x = y × z`. The local
/// rotation of a bone in its joint's zero frame is
/// `R(outer axis, a₀) · R(inner axis, a₁) · R(y, a₂)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoneKind {
    /// Thumb CMC: palmar abduction about `x` (outer), flexion in the palm
    /// plane about `z` (inner), axial rotation about `y`.
    ThumbCmc,
    /// Finger CMC: flexion about `x` (cupping), zero at rest.
    FingerCmc,
    /// MCP: abduction about `z` (outer), flexion about `x` (inner).
    Mcp,
    /// A hinge (PIP, DIP, thumb IP): flexion about `x`; its small lateral
    /// deviation at rest is kept fixed.
    Hinge,
}

/// One bone of the rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bone {
    /// Its digit.
    pub digit: Digit,
    /// How its joint rotates.
    pub kind: BoneKind,
    /// Proximal joint (the one that rotates it).
    pub start: JointId,
    /// Distal joint.
    pub end: JointId,
    /// Rest length.
    pub length: f32,
    /// The joint's anatomical zero frame, relative to the parent frame.
    pub zero: Quat,
    /// Raw angles `[outer, inner, twist]` at rest.
    pub rest: [f32; 3],
    /// Which DOF drives each slot, and the sign from DOF value to raw angle.
    pub dofs: [Option<(usize, f32)>; 3],
}

/// The skeleton of one hand: rest geometry, joint frames, and how DOFs turn
/// them. Built once from [`RestJoints`].
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// Which hand.
    pub side: Side,
    /// The hand (wrist) frame: origin at the wrist, `y` toward the middle
    /// MCP, `z` out of the palm, `x = y × z`.
    pub hand: Frame,
    /// All bones, digit by digit from the base (see [`BONE_START`]).
    pub bones: [Bone; BONE_COUNT],
    /// Rest joint positions.
    pub rest_joints: RestJoints,
    /// DOF values of the rest pose.
    pub rest_pose: Pose,
    /// Rest bone frames.
    pub rest_frames: [Frame; BONE_COUNT],
}

fn axis_of(kind: BoneKind, slot: usize) -> Vec3 {
    match (kind, slot) {
        (BoneKind::ThumbCmc, 0) => Vec3::X,
        (BoneKind::ThumbCmc, 1) => Vec3::Z,
        (_, 0) => Vec3::Z,
        (_, 1) => Vec3::X,
        _ => Vec3::Y,
    }
}

fn local_rotation(kind: BoneKind, a: [f32; 3]) -> Quat {
    Quat::from_axis_angle(axis_of(kind, 0), a[0])
        * Quat::from_axis_angle(axis_of(kind, 1), a[1])
        * Quat::from_axis_angle(Vec3::Y, a[2])
}

/// Raw `[outer, inner]` angles that turn `y` into the unit direction `c`.
fn decompose(kind: BoneKind, c: Vec3) -> [f32; 2] {
    match kind {
        // R_x(α) R_z(β) y = (−sin β, cos β cos α, cos β sin α)
        BoneKind::ThumbCmc => [c.z.atan2(c.y), (-c.x).clamp(-1.0, 1.0).asin()],
        // R_z(β) R_x(α) y = (−sin β cos α, cos β cos α, sin α)
        _ => [(-c.x).atan2(c.y), c.z.clamp(-1.0, 1.0).asin()],
    }
}

/// Default pronation of the thumb's flexion plane, turned from the palm
/// normal toward the little-finger side (radians).
const THUMB_PRONATION: f32 = 60.0 * std::f32::consts::PI / 180.0;

impl Rig {
    /// Builds the rig from rest joint positions. `side_hint` fixes the side
    /// when the caller knows it (a file's names, the default hand); otherwise
    /// it is decided from the geometry: the thumb and curled fingers lie on
    /// the palm side.
    pub fn new(joints: &RestJoints, side_hint: Option<Side>) -> Result<Rig, HandError> {
        use JointId::*;
        if !joints.is_finite() {
            return Err(HandError::NotFinite(
                "a joint position is NaN or infinite".into(),
            ));
        }
        let p = |j: JointId| joints.get(j);
        let wrist = p(Wrist);
        let scale = (p(MiddleMcp) - wrist).length();
        if scale < 1e-4 {
            return Err(HandError::NotAHand(
                "the wrist and the middle MCP joint coincide".into(),
            ));
        }
        // Every bone must have a length well above rounding noise.
        for digit in Digit::ALL {
            let js = digit.joints();
            for w in js.windows(2) {
                if (p(w[1]) - p(w[0])).length() < 1e-3 * scale {
                    return Err(HandError::NotAHand(format!(
                        "the bone from {} to {} has no length",
                        w[0].webxr_name(),
                        w[1].webxr_name()
                    )));
                }
            }
        }
        let y = (p(MiddleMcp) - wrist) / scale;
        let n_cross = (p(IndexMcp) - wrist).cross(p(LittleMcp) - wrist);
        let n_cross = (n_cross - y * n_cross.dot(y)).normalize_or_zero();
        if n_cross == Vec3::ZERO {
            return Err(HandError::NotAHand(
                "the index and little MCP joints are in line with the wrist".into(),
            ));
        }
        // For a right hand (index, little) × order gives the palm normal.
        let side = side_hint.unwrap_or_else(|| {
            let thumb =
                (p(ThumbTip) - wrist).dot(n_cross) * 3.0 + (p(ThumbIp) - wrist).dot(n_cross);
            let curl: f32 = Digit::FINGERS
                .iter()
                .map(|d| (p(d.joints()[4]) - p(d.joints()[1])).dot(n_cross))
                .sum();
            if thumb + curl >= 0.0 {
                Side::Right
            } else {
                Side::Left
            }
        });
        let s = if side == Side::Right { 1.0 } else { -1.0 };
        let z = n_cross * s;
        let x = y.cross(z);
        let hand = Frame::from_axes(x, y, z, wrist);
        let hand_rot = hand.rotation;
        let to_hand = |v: Vec3| hand_rot.inverse() * v;

        let flex = |d: Digit, j: Joint| dof::find(d, j, Axis::Flex).map(|i| (i, 1.0));
        let mut bones = Vec::with_capacity(BONE_COUNT);
        for digit in Digit::ALL {
            let js = digit.joints();
            for level in 0..js.len() - 1 {
                let (start, end) = (js[level], js[level + 1]);
                let length = (p(end) - p(start)).length();
                let (kind, dofs) = match (digit, level) {
                    (Digit::Thumb, 0) => (
                        BoneKind::ThumbCmc,
                        [
                            dof::find(digit, Joint::Cmc, Axis::Abd).map(|i| (i, 1.0)),
                            dof::find(digit, Joint::Cmc, Axis::Flex).map(|i| (i, s)),
                            dof::find(digit, Joint::Cmc, Axis::Twist).map(|i| (i, -s)),
                        ],
                    ),
                    (Digit::Thumb, 1) => (
                        BoneKind::Mcp,
                        [
                            dof::find(digit, Joint::Mcp, Axis::Abd).map(|i| (i, -s)),
                            flex(digit, Joint::Mcp),
                            None,
                        ],
                    ),
                    (Digit::Thumb, _) => (BoneKind::Hinge, [None, flex(digit, Joint::Ip), None]),
                    (_, 0) => (BoneKind::FingerCmc, [None, flex(digit, Joint::Cmc), None]),
                    (_, 1) => {
                        // Positive abduction spreads away from the middle
                        // finger; the middle finger spreads toward the thumb.
                        // A positive turn about z moves y toward −x, which is
                        // the little-finger side of a right hand.
                        let toward_thumb = matches!(digit, Digit::Index | Digit::Middle);
                        let sign = if toward_thumb { -s } else { s };
                        (
                            BoneKind::Mcp,
                            [
                                dof::find(digit, Joint::Mcp, Axis::Abd).map(|i| (i, sign)),
                                flex(digit, Joint::Mcp),
                                None,
                            ],
                        )
                    }
                    (_, 2) => (BoneKind::Hinge, [None, flex(digit, Joint::Pip), None]),
                    _ => (BoneKind::Hinge, [None, flex(digit, Joint::Dip), None]),
                };
                bones.push(Bone {
                    digit,
                    kind,
                    start,
                    end,
                    length,
                    zero: Quat::IDENTITY,
                    rest: [0.0; 3],
                    dofs,
                });
            }
        }

        // Zero frames and rest angles, walking each chain from its base.
        let mut rest_frames = [Frame::IDENTITY; BONE_COUNT];
        for digit in Digit::ALL {
            let b0 = BONE_START[digit.index()];
            let nb = digit.joints().len() - 1;
            for k in 0..nb {
                let bi = b0 + k;
                let bone = bones[bi];
                let dir = (p(bone.end) - p(bone.start)) / bone.length;
                let parent = if k == 0 {
                    Frame::new(hand_rot, p(bone.start))
                } else {
                    Frame::new(rest_frames[bi - 1].rotation, p(bone.start))
                };
                let zero = match bone.kind {
                    BoneKind::FingerCmc => Quat::from_rotation_arc(Vec3::Y, to_hand(dir)),
                    BoneKind::ThumbCmc => {
                        let index_dir = (p(IndexMcp) - p(IndexCmc)).normalize();
                        Quat::from_rotation_arc(Vec3::Y, to_hand(index_dir))
                    }
                    _ => Quat::IDENTITY,
                };
                let c = (parent.rotation * zero).inverse() * dir;
                let [a0, a1] = decompose(bone.kind, c);
                let mut rest = [a0, a1, 0.0];
                if bone.kind == BoneKind::FingerCmc {
                    rest = [0.0, 0.0, 0.0];
                }
                if bone.kind == BoneKind::ThumbCmc {
                    rest[2] = -s * thumb_pronation(joints, &parent, zero, [a0, a1], s);
                }
                bones[bi].zero = zero;
                bones[bi].rest = rest;
                rest_frames[bi] = Frame::new(
                    parent.rotation * zero * local_rotation(bone.kind, rest),
                    p(bone.start),
                );
            }
        }
        let bones: [Bone; BONE_COUNT] = bones.try_into().expect("19 bones");
        let mut rest_pose = [0.0; DOF_COUNT];
        for b in &bones {
            for slot in 0..3 {
                if let Some((i, sign)) = b.dofs[slot] {
                    rest_pose[i] = b.rest[slot] * sign;
                }
            }
        }
        // The thumb's fixed pronation is not part of its twist DOF.
        if let Some((i, _)) = bones[0].dofs[2] {
            rest_pose[i] = 0.0;
        }
        Ok(Rig {
            side,
            hand,
            bones,
            rest_joints: *joints,
            rest_pose,
            rest_frames,
        })
    }

    /// The raw angle of one slot of bone `b` for `pose`.
    fn raw(&self, b: usize, slot: usize, pose: &Pose) -> f32 {
        let bone = &self.bones[b];
        let fixed = if bone.kind == BoneKind::ThumbCmc && slot == 2 {
            bone.rest[2]
        } else {
            0.0
        };
        match bone.dofs[slot] {
            Some((i, sign)) => fixed + pose[i] * sign,
            None => bone.rest[slot],
        }
    }

    /// Poses the skeleton: writes every bone's frame (`y` along the bone,
    /// origin at its proximal joint) and every joint's position. The wrist
    /// stays where it is. Allocates nothing.
    pub fn pose(
        &self,
        pose: &Pose,
        frames: &mut [Frame; BONE_COUNT],
        joints: &mut [Vec3; JOINT_COUNT],
    ) {
        joints[JointId::Wrist.index()] = self.hand.origin;
        for digit in Digit::ALL {
            let b0 = BONE_START[digit.index()];
            let nb = digit.joints().len() - 1;
            for k in 0..nb {
                let bi = b0 + k;
                let bone = &self.bones[bi];
                let parent = if k == 0 {
                    Frame::new(self.hand.rotation, self.rest_joints.get(bone.start))
                } else {
                    let pf = frames[bi - 1];
                    Frame::new(
                        pf.rotation,
                        pf.to_world(Vec3::new(0.0, self.bones[bi - 1].length, 0.0)),
                    )
                };
                let a = [
                    self.raw(bi, 0, pose),
                    self.raw(bi, 1, pose),
                    self.raw(bi, 2, pose),
                ];
                let rot = (parent.rotation * bone.zero * local_rotation(bone.kind, a)).normalize();
                frames[bi] = Frame::new(rot, parent.origin);
                joints[bone.start.index()] = parent.origin;
                joints[bone.end.index()] = frames[bi].to_world(Vec3::new(0.0, bone.length, 0.0));
            }
        }
    }
}

/// The pronation of the thumb's flexion plane. When the rest thumb is
/// visibly curled, its curl shows the plane it flexes in; otherwise a
/// typical 60°.
fn thumb_pronation(joints: &RestJoints, parent: &Frame, zero: Quat, a: [f32; 2], s: f32) -> f32 {
    let meta = parent.rotation * zero * local_rotation(BoneKind::ThumbCmc, [a[0], a[1], 0.0]);
    let tip = (joints.get(JointId::ThumbTip) - joints.get(JointId::ThumbMcp)).normalize_or_zero();
    let local = meta.inverse() * tip;
    // The curl's direction across the bone, in the metacarpal's (x, z) plane.
    let across = Vec3::new(local.x, 0.0, local.z);
    if across.length() < (12.0f32).to_radians().sin() {
        return THUMB_PRONATION;
    }
    // Angle from z toward the little-finger side (−s·x).
    let phi = (-s * local.x).atan2(local.z);
    phi.clamp(20f32.to_radians(), 90f32.to_radians())
}

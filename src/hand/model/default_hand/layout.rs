//! The rest-pose skeleton the default hand is built on (millimetres): joint
//! centres, each digit's axis and pad direction, and the digits' radii.
//!
//! From `shared/anatomy.md`:
//!
//! - Joint spacing of the WebXR generic hand (`@webxr-input-profiles/assets`
//!   1.0.20, measured from its joint nodes): proximal / intermediate /
//!   distal-to-tip phalanges index 45.3 / 24.3 / 11.6 mm, middle
//!   46.9 / 27.5 / 12.2, ring 42.9 / 26.6 / 11.9, little 34.6 / 20.3 / 11.9,
//!   thumb metacarpal / proximal / distal-to-tip 32.5 / 33.8 / 14.9, and
//!   metacarpals index 60.8, middle 62.7, ring 58.5. The little metacarpal is
//!   48 mm here instead of 41.8 so that its base sits near the wrist like the
//!   others.
//! - Finger lengths of young adults (Chatzioglou, Pınar, Govsa, Anat Cell
//!   Biol 2024; 57(2):172): thumb 49.5, index 63.9, middle 70.7, ring 65.5,
//!   little 53.3 mm. These are measured on the palmar side from the finger's
//!   base crease, which lies at the web, about a third of the way up the
//!   proximal phalanx (for the thumb, from the MCP crease). With the joint
//!   spacing above and 3 mm of flesh beyond the tip joint, this hand's
//!   lengths measured that way are within 9 % of these figures.
//!
//! Palm about 84 mm wide at the MCP line, 95 mm from the wrist joint to the
//! middle MCP, about 24 mm thick at the MCP line and 34 mm over the middle
//! of the palm, with the metacarpals about 10 mm under the back of the hand
//! and 24 mm behind the palm's skin (flexor tendons and palmar fat: so that
//! a fist's fingertips reach the palm, as they do on real hands); finger
//! radii 9.8 mm at the base of the middle finger tapering to 7.1 mm at its
//! tip; a 28 mm wrist stub. The thumb is radially abducted 38° from the
//! index metacarpal in the palm plane, palmarly abducted 18° and pronated
//! 60°; the fingers fan from +8.5° (index) to −12° (little) about the
//! middle finger.

use glam::Vec3;

use super::MM;
use crate::hand::model::skeleton::{JointId, RestJoints, JOINT_COUNT};

/// One finger of the layout.
pub(super) struct FingerSpec {
    /// MCP joint centre.
    mcp: [f32; 3],
    /// Angle of the finger in the palm plane from +Y, positive toward +X
    /// (radial), degrees.
    spread_deg: f32,
    /// Metacarpal, proximal, intermediate, distal-to-tip lengths.
    pub(super) lengths: [f32; 4],
    /// Half-widths at the MCP, PIP, DIP and tip.
    pub(super) radii: [f32; 4],
}

pub(super) const FINGERS: [FingerSpec; 4] = [
    FingerSpec {
        mcp: [22.0, 92.0, 0.0],
        spread_deg: 8.5,
        lengths: [60.8, 45.3, 24.3, 11.6],
        radii: [10.1, 8.9, 8.0, 7.3],
    },
    FingerSpec {
        mcp: [0.0, 95.0, -1.0],
        spread_deg: 0.0,
        lengths: [62.7, 46.9, 27.5, 12.2],
        radii: [10.4, 9.2, 8.2, 7.5],
    },
    FingerSpec {
        mcp: [-20.0, 91.0, 0.0],
        spread_deg: -6.0,
        lengths: [58.5, 42.9, 26.6, 11.9],
        radii: [9.8, 8.7, 7.8, 7.2],
    },
    FingerSpec {
        mcp: [-39.0, 81.0, 2.0],
        spread_deg: -12.0,
        lengths: [48.0, 34.6, 20.3, 11.9],
        radii: [8.6, 7.6, 7.0, 6.5],
    },
];

/// Thumb CMC joint centre.
const THUMB_CMC: [f32; 3] = [24.0, 17.0, 9.0];

/// Radial abduction from the index metacarpal in the palm plane, degrees.
const THUMB_RADIAL_ABDUCTION_DEG: f32 = 38.0;

/// Palmar abduction (toward +Z), degrees.
const THUMB_PALMAR_ABDUCTION_DEG: f32 = 18.0;

/// Pronation about the thumb's own axis, degrees: the pad turns from facing
/// +Z toward the palm's centre line.
const THUMB_PRONATION_DEG: f32 = 60.0;

/// Thumb metacarpal, proximal, distal-to-tip lengths.
pub(super) const THUMB_LENGTHS: [f32; 3] = [32.5, 33.8, 14.9];

/// Thumb half-widths at the CMC, MCP, IP and tip.
pub(super) const THUMB_RADII: [f32; 4] = [12.5, 11.4, 10.2, 8.9];

/// Flesh beyond the tip joint along the digit's axis.
pub(super) const TIP_FLESH: f32 = 3.0;

/// Dorso-palmar thickness over width of the fingers' cross-sections.
pub(super) const FINGER_FLATTEN: f32 = 0.88;

/// The same for the thumb.
pub(super) const THUMB_FLATTEN: f32 = 0.85;

/// A digit's straight axis and the direction its pad faces.
#[derive(Clone, Copy)]
pub(super) struct DigitFrame {
    /// Unit vector from the base toward the tip.
    pub(super) axis: Vec3,
    /// Unit vector, perpendicular to `axis`, out of the palmar pad.
    pub(super) pad: Vec3,
}

/// The rest-pose skeleton the geometry is built from (millimetres).
pub(super) struct Layout {
    pub(super) joints: [Vec3; JOINT_COUNT],
    pub(super) frames: [DigitFrame; 5],
}

impl Layout {
    pub(super) fn new() -> Self {
        let mut joints = [Vec3::ZERO; JOINT_COUNT];
        let mut frames = [DigitFrame {
            axis: Vec3::Y,
            pad: Vec3::Z,
        }; 5];
        for (f, spec) in FINGERS.iter().enumerate() {
            let a = spec.spread_deg.to_radians();
            let axis = Vec3::new(a.sin(), a.cos(), 0.0);
            let mcp = Vec3::from_array(spec.mcp);
            let [meta, prox, inter, dist] = spec.lengths;
            let base = 5 + 5 * f;
            joints[base] = mcp - axis * meta;
            joints[base + 1] = mcp;
            joints[base + 2] = mcp + axis * prox;
            joints[base + 3] = mcp + axis * (prox + inter);
            joints[base + 4] = mcp + axis * (prox + inter + dist);
            frames[f + 1] = DigitFrame { axis, pad: Vec3::Z };
        }
        let theta = (FINGERS[0].spread_deg + THUMB_RADIAL_ABDUCTION_DEG).to_radians();
        let phi = THUMB_PALMAR_ABDUCTION_DEG.to_radians();
        let axis = Vec3::new(theta.sin() * phi.cos(), theta.cos() * phi.cos(), phi.sin());
        let cmc = Vec3::from_array(THUMB_CMC);
        let [meta, prox, dist] = THUMB_LENGTHS;
        joints[1] = cmc;
        joints[2] = cmc + axis * meta;
        joints[3] = cmc + axis * (meta + prox);
        joints[4] = cmc + axis * (meta + prox + dist);
        // Unpronated, the pad would face the palm's normal; pronation turns
        // it about the axis toward the palm's centre line (−X).
        let n0 = (Vec3::Z - axis * axis.z).normalize();
        let side = n0.cross(axis);
        let pr = THUMB_PRONATION_DEG.to_radians();
        frames[0] = DigitFrame {
            axis,
            pad: (n0 * pr.cos() + side * pr.sin()).normalize(),
        };
        Self { joints, frames }
    }

    pub(super) fn joint(&self, j: JointId) -> Vec3 {
        self.joints[j.index()]
    }

    pub(super) fn rest_joints(&self) -> RestJoints {
        RestJoints {
            positions: self.joints.map(|p| p * MM),
        }
    }

    /// A point well inside the palm from which the surface is searched.
    pub(super) fn seed(&self) -> Vec3 {
        let m = self.joint(JointId::MiddleMcp);
        Vec3::new(m.x - 3.0, m.y * 0.6, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_pose_angles() {
        let j = Layout::new().rest_joints();
        use JointId::*;
        let dir = |a: JointId, b: JointId| (j.get(b) - j.get(a)).normalize();
        for d in crate::hand::model::skeleton::Digit::FINGERS {
            let js = d.joints();
            for w in js.windows(3) {
                let bend = dir(w[0], w[1]).angle_between(dir(w[1], w[2])).to_degrees();
                assert!(bend < 3.0, "{d:?} bends {bend}°");
            }
        }
        let index = dir(IndexCmc, IndexMcp);
        let thumb = dir(ThumbCmc, ThumbMcp);
        let flat = |v: Vec3| Vec3::new(v.x, v.y, 0.0).normalize();
        let radial = flat(index).angle_between(flat(thumb)).to_degrees();
        let palmar = thumb.z.asin().to_degrees();
        assert!((35.0..=40.0).contains(&radial), "radial abduction {radial}");
        assert!((15.0..=20.0).contains(&palmar), "palmar abduction {palmar}");
        assert!(j.get(Wrist) == Vec3::ZERO);
    }
}

//! Degrees of freedom, their anatomical limits, and named presets.
//!
//! A DOF is named `<digit>.<joint>.<axis>`: digit in `thumb index middle ring
//! little`, joint in `cmc mcp ip pip dip`, axis in `flex abd twist`. Angles are
//! radians measured from the anatomical zero of a flat hand (fingers straight
//! in line with their metacarpals; the thumb metacarpal alongside the index
//! metacarpal in the palm plane), so the same angles give the same pose on any
//! hand. Positive `flex` closes the hand; positive `abd` spreads a finger away
//! from the middle finger (the middle finger itself toward the thumb) and
//! moves the thumb metacarpal out of the palm plane toward the palm side
//! (palmar abduction); positive `twist` pronates the thumb (turns its pad
//! toward the fingers, as in opposition).
//!
//! ## Limits and their sources
//!
//! | DOF | range (°) | source |
//! |---|---|---|
//! | finger `mcp.flex` | −30 … 90 | Eaton, *Electronic Textbook of Hand Surgery*, normal ROM (flexion 90, hyperextension 0–45); AAOS agrees |
//! | finger `pip.flex` | 0 … 100 | Eaton; AAOS 100 |
//! | finger `dip.flex` | −10 … 80 | Eaton (80, hyperextension 0–10); AAOS gives 90 |
//! | finger `mcp.abd` | index −10 … 20, middle −15 … 15, ring −10 … 20, little −10 … 30 | "about ±20" (AAOS-derived tables, which vary); neighbour spreads of Chatzioglou et al., Anat Cell Biol 2024;57(2):172: index–middle 17°, middle–ring 14°, ring–little 32° |
//! | thumb `cmc.flex` | −60 … 15 | Eaton: radial abduction 60 (extension in the palm plane is negative flexion); 15 of flexion across the palm is an estimate |
//! | thumb `cmc.abd` | 0 … 45 | Eaton: palmar abduction 45 |
//! | thumb `cmc.twist` | −15 … 45 | estimate of the metacarpal's axial rotation in opposition (not from a verified source) |
//! | thumb `mcp.flex` | −10 … 55 | Eaton (55, hyperextension 10); AAOS 50 |
//! | thumb `mcp.abd` | −10 … 10 | estimate (the thumb MCP is mostly a hinge) |
//! | thumb `ip.flex` | −15 … 80 | Eaton (80, hyperextension 15); AAOS hyperextension 20 |
//! | ring `cmc.flex` | 0 … 15 | estimate of 4th CMC flexion for palm cupping (commonly 10–15°, not verified here) |
//! | little `cmc.flex` | 0 … 25 | estimate of 5th CMC flexion (commonly 20–30°, not verified here) |
//!
//! A hand whose modelled rest pose lies outside a limit gets that limit
//! widened to include it, so that the `rest` preset is always reachable.

use crate::hand::model::skeleton::{Digit, BONE_COUNT, BONE_START};

/// The joint a DOF belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Carpometacarpal.
    Cmc,
    /// Metacarpophalangeal.
    Mcp,
    /// Interphalangeal (thumb).
    Ip,
    /// Proximal interphalangeal.
    Pip,
    /// Distal interphalangeal.
    Dip,
}

/// The axis of a DOF.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Flexion (positive closes the hand).
    Flex,
    /// Abduction (positive spreads).
    Abd,
    /// Axial rotation.
    Twist,
}

/// One degree of freedom and its anatomical limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofSpec {
    /// `<digit>.<joint>.<axis>`.
    pub name: &'static str,
    /// The digit it moves.
    pub digit: Digit,
    /// The joint.
    pub joint: Joint,
    /// The axis.
    pub axis: Axis,
    /// Lower limit, degrees.
    pub min_deg: f32,
    /// Upper limit, degrees.
    pub max_deg: f32,
}

const fn d(
    name: &'static str,
    digit: Digit,
    joint: Joint,
    axis: Axis,
    min_deg: f32,
    max_deg: f32,
) -> DofSpec {
    DofSpec {
        name,
        digit,
        joint,
        axis,
        min_deg,
        max_deg,
    }
}

/// Number of DOFs.
pub const DOF_COUNT: usize = 24;

/// Every DOF, in a fixed order (the order of [`Pose`] angles).
pub const DOFS: [DofSpec; DOF_COUNT] = {
    use Axis::*;
    use Digit::*;
    use Joint::*;
    [
        d("thumb.cmc.flex", Thumb, Cmc, Flex, -60.0, 15.0),
        d("thumb.cmc.abd", Thumb, Cmc, Abd, 0.0, 45.0),
        d("thumb.cmc.twist", Thumb, Cmc, Twist, -15.0, 45.0),
        d("thumb.mcp.flex", Thumb, Mcp, Flex, -10.0, 55.0),
        d("thumb.mcp.abd", Thumb, Mcp, Abd, -10.0, 10.0),
        d("thumb.ip.flex", Thumb, Ip, Flex, -15.0, 80.0),
        d("index.mcp.flex", Index, Mcp, Flex, -30.0, 90.0),
        d("index.mcp.abd", Index, Mcp, Abd, -10.0, 20.0),
        d("index.pip.flex", Index, Pip, Flex, 0.0, 100.0),
        d("index.dip.flex", Index, Dip, Flex, -10.0, 80.0),
        d("middle.mcp.flex", Middle, Mcp, Flex, -30.0, 90.0),
        d("middle.mcp.abd", Middle, Mcp, Abd, -15.0, 15.0),
        d("middle.pip.flex", Middle, Pip, Flex, 0.0, 100.0),
        d("middle.dip.flex", Middle, Dip, Flex, -10.0, 80.0),
        d("ring.cmc.flex", Ring, Cmc, Flex, 0.0, 15.0),
        d("ring.mcp.flex", Ring, Mcp, Flex, -30.0, 90.0),
        d("ring.mcp.abd", Ring, Mcp, Abd, -10.0, 20.0),
        d("ring.pip.flex", Ring, Pip, Flex, 0.0, 100.0),
        d("ring.dip.flex", Ring, Dip, Flex, -10.0, 80.0),
        d("little.cmc.flex", Little, Cmc, Flex, 0.0, 25.0),
        d("little.mcp.flex", Little, Mcp, Flex, -30.0, 90.0),
        d("little.mcp.abd", Little, Mcp, Abd, -10.0, 30.0),
        d("little.pip.flex", Little, Pip, Flex, 0.0, 100.0),
        d("little.dip.flex", Little, Dip, Flex, -10.0, 80.0),
    ]
};

/// Index of a DOF by name.
#[must_use]
pub fn dof_index(name: &str) -> Option<usize> {
    DOFS.iter().position(|s| s.name == name)
}

/// Index of the DOF of `digit`, `joint`, `axis`, if that DOF exists.
#[must_use]
pub fn find(digit: Digit, joint: Joint, axis: Axis) -> Option<usize> {
    DOFS.iter()
        .position(|s| s.digit == digit && s.joint == joint && s.axis == axis)
}

/// Joint angles in radians, one per entry of [`DOFS`].
pub type Pose = [f32; DOF_COUNT];

/// The DOF that closes joint `k` of `digit` (an index into
/// [`Digit::joints`]): its flexion, or at the thumb's CMC its palmar
/// abduction (the paper's `Ang(ThumbCMC)`). `None` where the joint has no
/// such DOF (the index and middle fingers' CMC).
#[must_use]
pub fn closing_dof(digit: Digit, k: usize) -> Option<usize> {
    let joints: &[Joint] = if digit == Digit::Thumb {
        &[Joint::Cmc, Joint::Mcp, Joint::Ip]
    } else {
        &[Joint::Cmc, Joint::Mcp, Joint::Pip, Joint::Dip]
    };
    let joint = *joints.get(k)?;
    let axis = if digit == Digit::Thumb && joint == Joint::Cmc {
        Axis::Abd
    } else {
        Axis::Flex
    };
    find(digit, joint, axis)
}

/// How bent every joint is: the angle of its closing DOF ([`closing_dof`])
/// from the joint's anatomical zero, radians, and the same at the rest
/// pose, one value a bone (for the joint where the bone starts, in the
/// order of [`crate::hand::model::skeleton::BONE_START`]). The palm
/// surface (the paper's `Ang(joint) / joint_max`) and the collision culling
/// read it; folding measures the angle between the bones instead
/// ([`crate::hand::stages::fold`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bends {
    now: [f32; BONE_COUNT],
    rest: [f32; BONE_COUNT],
}

impl Bends {
    /// The bends of `pose`, with `rest` as the rest pose.
    #[must_use]
    pub fn new(pose: &Pose, rest: &Pose) -> Bends {
        let mut out = Bends {
            now: [0.0; BONE_COUNT],
            rest: [0.0; BONE_COUNT],
        };
        for d in Digit::ALL {
            for k in 0..d.joints().len() - 1 {
                if let Some(i) = closing_dof(d, k) {
                    let b = BONE_START[d.index()] + k;
                    out.now[b] = pose[i];
                    out.rest[b] = rest[i];
                }
            }
        }
        out
    }

    /// The bend of joint `k` of `digit` (an index into [`Digit::joints`]).
    #[must_use]
    pub fn at(&self, digit: Digit, k: usize) -> f32 {
        self.now[BONE_START[digit.index()] + k]
    }

    /// How much more joint `k` of `digit` is bent than at rest.
    #[must_use]
    pub fn past_rest(&self, digit: Digit, k: usize) -> f32 {
        let b = BONE_START[digit.index()] + k;
        self.now[b] - self.rest[b]
    }
}

/// Names of the presets, `rest` first. `rest` is the pose the mesh was
/// modelled in; the others are the same angles on every hand.
pub const PRESET_NAMES: [&str; 9] = [
    "rest",
    "flat",
    "relaxed",
    "fist",
    "victory",
    "point",
    "ok",
    "pinch",
    "thumbs-up",
];

/// Angles (degrees) of a preset other than `rest`, as `(dof name, degrees)`;
/// DOFs not listed are 0. `None` for `rest` and unknown names.
#[must_use]
pub fn preset_degrees(name: &str) -> Option<&'static [(&'static str, f32)]> {
    // Curled fingers: a fist-like closure; DIP ≈ ⅔ PIP except where the
    // fingertips press into the palm.
    const FIST: &[(&str, f32)] = &[
        ("thumb.cmc.flex", 5.0),
        ("thumb.cmc.abd", 30.0),
        ("thumb.cmc.twist", 35.0),
        ("thumb.mcp.flex", 45.0),
        ("thumb.ip.flex", 35.0),
        ("index.mcp.flex", 85.0),
        ("index.pip.flex", 100.0),
        ("index.dip.flex", 60.0),
        ("middle.mcp.flex", 88.0),
        ("middle.pip.flex", 100.0),
        ("middle.dip.flex", 60.0),
        ("ring.cmc.flex", 10.0),
        ("ring.mcp.flex", 90.0),
        ("ring.pip.flex", 100.0),
        ("ring.dip.flex", 60.0),
        ("little.cmc.flex", 18.0),
        ("little.mcp.flex", 90.0),
        ("little.pip.flex", 95.0),
        ("little.dip.flex", 60.0),
    ];
    Some(match name {
        // A hand laid flat: the thumb radially abducted, a little in front
        // of the palm plane.
        "flat" => &[("thumb.cmc.flex", -35.0), ("thumb.cmc.abd", 10.0)],
        // Hume et al. 1990 functional ranges, eased: a hand at rest, hanging.
        "relaxed" => &[
            ("thumb.cmc.flex", -20.0),
            ("thumb.cmc.abd", 25.0),
            ("thumb.cmc.twist", 10.0),
            ("thumb.mcp.flex", 15.0),
            ("thumb.ip.flex", 15.0),
            ("index.mcp.flex", 20.0),
            ("index.pip.flex", 30.0),
            ("index.dip.flex", 15.0),
            ("middle.mcp.flex", 25.0),
            ("middle.pip.flex", 35.0),
            ("middle.dip.flex", 20.0),
            ("ring.cmc.flex", 3.0),
            ("ring.mcp.flex", 30.0),
            ("ring.pip.flex", 40.0),
            ("ring.dip.flex", 25.0),
            ("little.cmc.flex", 6.0),
            ("little.mcp.flex", 35.0),
            ("little.pip.flex", 45.0),
            ("little.dip.flex", 25.0),
        ],
        "fist" => FIST,
        "victory" => &[
            ("thumb.cmc.flex", 5.0),
            ("thumb.cmc.abd", 35.0),
            ("thumb.cmc.twist", 40.0),
            ("thumb.mcp.flex", 45.0),
            ("thumb.ip.flex", 30.0),
            ("index.mcp.abd", 12.0),
            ("middle.mcp.abd", -10.0),
            ("ring.cmc.flex", 10.0),
            ("ring.mcp.flex", 90.0),
            ("ring.pip.flex", 100.0),
            ("ring.dip.flex", 60.0),
            ("little.cmc.flex", 18.0),
            ("little.mcp.flex", 90.0),
            ("little.pip.flex", 95.0),
            ("little.dip.flex", 60.0),
        ],
        "point" => &[
            ("thumb.cmc.flex", 5.0),
            ("thumb.cmc.abd", 30.0),
            ("thumb.cmc.twist", 35.0),
            ("thumb.mcp.flex", 45.0),
            ("thumb.ip.flex", 30.0),
            ("middle.mcp.flex", 88.0),
            ("middle.pip.flex", 100.0),
            ("middle.dip.flex", 60.0),
            ("ring.cmc.flex", 10.0),
            ("ring.mcp.flex", 90.0),
            ("ring.pip.flex", 100.0),
            ("ring.dip.flex", 60.0),
            ("little.cmc.flex", 18.0),
            ("little.mcp.flex", 90.0),
            ("little.pip.flex", 95.0),
            ("little.dip.flex", 60.0),
        ],
        "ok" => &[
            ("thumb.cmc.flex", -5.0),
            ("thumb.cmc.abd", 40.0),
            ("thumb.cmc.twist", 35.0),
            ("thumb.mcp.flex", 20.0),
            ("thumb.ip.flex", 20.0),
            ("index.mcp.flex", 50.0),
            ("index.pip.flex", 60.0),
            ("index.dip.flex", 35.0),
            ("middle.mcp.flex", 15.0),
            ("middle.pip.flex", 15.0),
            ("middle.dip.flex", 10.0),
            ("ring.mcp.flex", 20.0),
            ("ring.mcp.abd", 5.0),
            ("ring.pip.flex", 20.0),
            ("ring.dip.flex", 10.0),
            ("little.mcp.flex", 25.0),
            ("little.mcp.abd", 12.0),
            ("little.pip.flex", 25.0),
            ("little.dip.flex", 15.0),
        ],
        "pinch" => &[
            ("thumb.cmc.flex", -10.0),
            ("thumb.cmc.abd", 40.0),
            ("thumb.cmc.twist", 30.0),
            ("thumb.mcp.flex", 15.0),
            ("thumb.ip.flex", 10.0),
            ("index.mcp.flex", 40.0),
            ("index.pip.flex", 45.0),
            ("index.dip.flex", 20.0),
            ("middle.mcp.flex", 35.0),
            ("middle.pip.flex", 45.0),
            ("middle.dip.flex", 25.0),
            ("ring.mcp.flex", 40.0),
            ("ring.pip.flex", 50.0),
            ("ring.dip.flex", 30.0),
            ("little.mcp.flex", 45.0),
            ("little.pip.flex", 55.0),
            ("little.dip.flex", 30.0),
        ],
        "thumbs-up" => &[
            ("thumb.cmc.flex", -25.0),
            ("thumb.cmc.abd", 20.0),
            ("index.mcp.flex", 85.0),
            ("index.pip.flex", 100.0),
            ("index.dip.flex", 60.0),
            ("middle.mcp.flex", 88.0),
            ("middle.pip.flex", 100.0),
            ("middle.dip.flex", 60.0),
            ("ring.cmc.flex", 10.0),
            ("ring.mcp.flex", 90.0),
            ("ring.pip.flex", 100.0),
            ("ring.dip.flex", 60.0),
            ("little.cmc.flex", 18.0),
            ("little.mcp.flex", 90.0),
            ("little.pip.flex", 95.0),
            ("little.dip.flex", 60.0),
        ],
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_convention_and_are_unique() {
        let digits = ["thumb", "index", "middle", "ring", "little"];
        let joints = ["cmc", "mcp", "ip", "pip", "dip"];
        let axes = ["flex", "abd", "twist"];
        for (i, s) in DOFS.iter().enumerate() {
            let parts: Vec<&str> = s.name.split('.').collect();
            assert_eq!(parts.len(), 3, "{}", s.name);
            assert!(
                digits.contains(&parts[0])
                    && joints.contains(&parts[1])
                    && axes.contains(&parts[2]),
                "{}",
                s.name
            );
            assert_eq!(parts[0], s.digit.name());
            assert!(s.min_deg < s.max_deg, "{}", s.name);
            assert_eq!(dof_index(s.name), Some(i));
        }
    }

    #[test]
    fn presets_name_real_dofs_within_limits() {
        for name in PRESET_NAMES.iter().skip(1) {
            let table = preset_degrees(name).unwrap_or_else(|| panic!("{name} has no table"));
            for (dof, deg) in table {
                let i = dof_index(dof).unwrap_or_else(|| panic!("{name}: unknown {dof}"));
                assert!(
                    (DOFS[i].min_deg..=DOFS[i].max_deg).contains(deg),
                    "{name}: {dof} = {deg} outside its limits"
                );
            }
        }
        assert!(preset_degrees("rest").is_none());
        assert!(preset_degrees("nope").is_none());
    }
}

//! Bone names: the words of a name, and the joint and side they say.
//!
//! A name is split into lowercase words at the separators `. _ - :`, spaces,
//! camelCase and letter/number boundaries, after dropping a `namespace:` (or
//! `path|`) prefix, a `mixamorig`/`mixamorig1`/`mixamorig_` prefix and
//! Blender's `.001` duplicate suffix. The words are matched ignoring case:
//!
//! - WebXR (`wrist`, `thumb-metacarpal`, `index-finger-phalanx-proximal`,
//!   `pinky-finger-tip`, ...) and OpenXR (`XR_HAND_JOINT_INDEX_PROXIMAL_EXT`,
//!   `index_proximal`, ...); a `palm` joint is not canonical.
//! - Mixamo (`mixamorig:RightHand`, `RightHandThumb1..4` = CMC, MCP, IP,
//!   tip; `RightHandIndex1..4` = MCP, PIP, DIP, tip; `Middle`, `Ring`,
//!   `Pinky`). Other numbered rigs (`J_Bip_R_Index1`, Unreal `index_01_r`,
//!   Rigify `f_index.01.R`) read the same way: thumb 1 is the metacarpal,
//!   finger 1 the proximal phalanx.
//! - VRM 1.0 (`RightHand`, `RightThumbMetacarpal/Proximal/Distal`,
//!   `RightIndexProximal/Intermediate/Distal`, `RightLittle...`) and VRM 0.x
//!   (`RightThumbProximal/Intermediate/Distal`, where the thumb's `Proximal`
//!   is its metacarpal: the caller chooses that when a thumb `Intermediate`
//!   exists and no thumb `Metacarpal` does).
//! - Side words: `Left`/`Right`, `L`/`R` (`hand_l`, `J_Bip_R_Hand`, `Hand.L`).
//!
//! A wrist is a joint whose words are only `hand` or `wrist` (plus side and
//! filler words such as `joint`, `xr`, `ext`, `bip`, `def`). Bones with
//! `end`, `nub`, `ik`, `twist`, `ctrl`, ... in their name are never
//! canonical.

use crate::hand::model::skeleton::{Digit, JointId, Side};

/// Which bone of a digit a name says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Segment {
    Metacarpal,
    Proximal,
    Intermediate,
    Distal,
    Tip,
    Number(u32),
}

/// The joint a name says, before the rig's conventions are known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Kind {
    Wrist,
    Digit(Digit, Segment),
    Other,
}

/// Words that say nothing about which joint a name is.
const FILLER: [&str; 24] = [
    "finger",
    "fingers",
    "phalanx",
    "phalange",
    "phalanges",
    "joint",
    "jnt",
    "xr",
    "ext",
    "j",
    "bip",
    "def",
    "org",
    "b",
    "bn",
    "bone",
    "c",
    "sk",
    "skin",
    "deform",
    "rig",
    "armature",
    "f",
    "digit",
];
/// Words that make a bone non-canonical (helpers, ends, controls).
const DISQUALIFY: [&str; 16] = [
    "end", "nub", "leaf", "ik", "fk", "twist", "ctrl", "control", "pole", "target", "helper",
    "roll", "mch", "null", "socket", "ref",
];

/// Splits a bone name into lowercase words (see the module documentation).
fn name_words(name: &str) -> Vec<String> {
    let mut s = name;
    if let Some(i) = s.rfind([':', '|']) {
        s = s.get(i + 1..).unwrap_or("");
    }
    if s.len() >= 9
        && s.get(..9)
            .is_some_and(|p| p.eq_ignore_ascii_case("mixamorig"))
    {
        s = s.get(9..).unwrap_or("");
        s = s.trim_start_matches(|c: char| c.is_ascii_digit());
        s = s.trim_start_matches(['_', '-', '.', ' ']);
    }
    // Blender's duplicate suffix `.001`.
    if let Some(i) = s.rfind('.') {
        let suffix = s.get(i + 1..).unwrap_or("");
        if suffix.len() == 3 && suffix.bytes().all(|b| b.is_ascii_digit()) {
            s = s.get(..i).unwrap_or(s);
        }
    }
    let chars: Vec<char> = s.chars().collect();
    let mut words = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            if !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
            continue;
        }
        if let Some(&prev) = i.checked_sub(1).and_then(|j| chars.get(j)) {
            let next = chars.get(i + 1).copied();
            let boundary = (prev.is_lowercase() && c.is_uppercase())
                || (prev.is_alphabetic() && c.is_numeric())
                || (prev.is_numeric() && c.is_alphabetic())
                || (prev.is_uppercase()
                    && c.is_uppercase()
                    && next.is_some_and(char::is_lowercase));
            if boundary && !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
        }
        cur.extend(c.to_lowercase());
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

/// The side and joint kind a bone name says.
pub(super) fn parse_name(name: &str) -> (Option<Side>, Kind) {
    let mut side = None;
    let mut conflicting = false;
    let mut digit = None;
    let mut segment = None;
    let mut number = None;
    let mut hand = false;
    let mut other = false;
    let mut disqualified = false;
    let mut set_side = |s: Side| {
        if side.is_some_and(|old| old != s) {
            conflicting = true;
        }
        side = Some(s);
    };
    for w in name_words(name) {
        match w.as_str() {
            "left" | "l" | "lt" => set_side(Side::Left),
            "right" | "r" | "rt" => set_side(Side::Right),
            "thumb" | "pollex" if digit.is_none() => digit = Some(Digit::Thumb),
            "index" | "pointer" | "forefinger" if digit.is_none() => digit = Some(Digit::Index),
            "middle" if digit.is_none() => digit = Some(Digit::Middle),
            "middle" => segment = segment.or(Some(Segment::Intermediate)),
            "ring" if digit.is_none() => digit = Some(Digit::Ring),
            "little" | "pinky" | "pinkie" | "small" if digit.is_none() => {
                digit = Some(Digit::Little)
            }
            "metacarpal" | "metacarpus" | "meta" => segment = Some(Segment::Metacarpal),
            "proximal" | "prox" => segment = Some(Segment::Proximal),
            "intermediate" | "medial" | "inter" | "mid" => segment = Some(Segment::Intermediate),
            "distal" | "dist" => segment = Some(Segment::Distal),
            "tip" | "tips" => segment = Some(Segment::Tip),
            "hand" | "wrist" => hand = true,
            w if DISQUALIFY.contains(&w) => disqualified = true,
            w if w.chars().all(|c| c.is_ascii_digit()) => {
                if digit.is_some() && number.is_none() {
                    number = w.parse().ok();
                }
            }
            w if FILLER.contains(&w) => {}
            _ => other = true,
        }
    }
    let side = if conflicting { None } else { side };
    let kind = if disqualified {
        Kind::Other
    } else if let Some(d) = digit {
        match segment.or(number.map(Segment::Number)) {
            Some(s) => Kind::Digit(d, s),
            None => Kind::Other,
        }
    } else if hand && !other {
        Kind::Wrist
    } else {
        Kind::Other
    };
    (side, kind)
}

/// The canonical joint of a parsed name. `vrm0_thumb`: the thumb's
/// `Proximal` is its metacarpal.
pub(super) fn joint_of(kind: Kind, vrm0_thumb: bool) -> Option<JointId> {
    match kind {
        Kind::Wrist => Some(JointId::Wrist),
        Kind::Other => None,
        Kind::Digit(d, seg) => {
            let k = if d == Digit::Thumb {
                match seg {
                    Segment::Metacarpal => 0,
                    Segment::Proximal => usize::from(!vrm0_thumb),
                    Segment::Intermediate => 1,
                    Segment::Distal => 2,
                    Segment::Tip => 3,
                    Segment::Number(n @ 1..=4) => n as usize - 1,
                    Segment::Number(_) => return None,
                }
            } else {
                match seg {
                    Segment::Metacarpal => 0,
                    Segment::Proximal => 1,
                    Segment::Intermediate => 2,
                    Segment::Distal => 3,
                    Segment::Tip => 4,
                    Segment::Number(n @ 0..=4) => n as usize,
                    Segment::Number(_) => return None,
                }
            };
            d.joints().get(k).copied()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(name: &str) -> (Option<Side>, Option<JointId>) {
        let (side, kind) = parse_name(name);
        (side, joint_of(kind, false))
    }

    #[test]
    fn names_of_the_common_conventions() {
        use JointId::*;
        let cases: &[(&str, Option<Side>, Option<JointId>)] = &[
            ("wrist", None, Some(Wrist)),
            ("thumb-metacarpal", None, Some(ThumbCmc)),
            ("thumb-phalanx-proximal", None, Some(ThumbMcp)),
            ("index-finger-phalanx-intermediate", None, Some(IndexPip)),
            ("pinky-finger-tip", None, Some(LittleTip)),
            ("palm", None, None),
            ("XR_HAND_JOINT_WRIST_EXT", None, Some(Wrist)),
            ("XR_HAND_JOINT_PALM_EXT", None, None),
            ("XR_HAND_JOINT_LITTLE_DISTAL_EXT", None, Some(LittleDip)),
            ("index_proximal", None, Some(IndexMcp)),
            ("mixamorig:RightHand", Some(Side::Right), Some(Wrist)),
            (
                "mixamorig1:LeftHandThumb1",
                Some(Side::Left),
                Some(ThumbCmc),
            ),
            (
                "mixamorig_RightHandIndex1",
                Some(Side::Right),
                Some(IndexMcp),
            ),
            ("RightHandPinky4", Some(Side::Right), Some(LittleTip)),
            ("mixamorig:RightHandIndex4_End", Some(Side::Right), None),
            ("mixamorig:RightForeArm", Some(Side::Right), None),
            ("mixamorig:Hips", None, None),
            ("RightThumbMetacarpal", Some(Side::Right), Some(ThumbCmc)),
            ("leftMiddleIntermediate", Some(Side::Left), Some(MiddlePip)),
            ("RightLittleDistal", Some(Side::Right), Some(LittleDip)),
            ("J_Bip_R_Index1", Some(Side::Right), Some(IndexMcp)),
            ("J_Bip_L_Hand", Some(Side::Left), Some(Wrist)),
            ("hand_r", Some(Side::Right), Some(Wrist)),
            ("Hand.L", Some(Side::Left), Some(Wrist)),
            ("index_01_l", Some(Side::Left), Some(IndexMcp)),
            ("thumb_01_l", Some(Side::Left), Some(ThumbCmc)),
            ("DEF-f_ring.02.R", Some(Side::Right), Some(RingPip)),
            ("hand_ik.R", Some(Side::Right), None),
            ("RHand", Some(Side::Right), Some(Wrist)),
        ];
        for &(name, side, joint) in cases {
            assert_eq!(
                kind(name),
                (side, joint),
                "{name}: words {:?}",
                name_words(name)
            );
        }
        let (_, k) = parse_name("RightThumbProximal");
        assert_eq!(joint_of(k, true), Some(JointId::ThumbCmc));
        assert_eq!(joint_of(k, false), Some(JointId::ThumbMcp));
    }
}

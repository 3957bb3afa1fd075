//! The parts of a hand that touch (digits, palm, objects) and the contacts
//! between them.

use glam::Vec3;

use crate::hand::model::skeleton::Digit;

/// Part codes: 0–4 the digits (thumb … little), 5 the palm, `6 + id` an
/// object.
pub const PALM_CODE: u32 = 5;
/// See [`PALM_CODE`].
pub const OBJECT_CODE: u32 = 6;

/// A part of the hand, or an object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// A digit.
    Digit(Digit),
    /// The palm.
    Palm,
    /// An object, by id.
    Object(u32),
}

impl Part {
    /// Its numeric code (see [`PALM_CODE`]).
    #[must_use]
    pub fn code(self) -> u32 {
        match self {
            Part::Digit(d) => d.index() as u32,
            Part::Palm => PALM_CODE,
            Part::Object(id) => OBJECT_CODE + id,
        }
    }

    /// The part of a code.
    #[must_use]
    pub fn from_code(code: u32) -> Part {
        match code {
            0..=4 => Part::Digit(Digit::ALL[code as usize]),
            PALM_CODE => Part::Palm,
            _ => Part::Object(code - OBJECT_CODE),
        }
    }

    /// Its name: `thumb` … `little`, `palm`, `object:<id>`.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Part::Digit(d) => d.name().to_string(),
            Part::Palm => "palm".to_string(),
            Part::Object(id) => format!("object:{id}"),
        }
    }
}

/// A point where two parts touch or overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The middle of the overlap.
    pub position: Vec3,
    /// Unit normal pointing out of `a` toward `b`.
    pub normal: Vec3,
    /// How far the primitives overlap along the normal, metres (> 0).
    pub depth: f32,
    /// One part.
    pub a: Part,
    /// The other.
    pub b: Part,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn part_codes_round_trip() {
        for code in [0, 1, 2, 3, 4, 5, 6, 7, 100] {
            assert_eq!(Part::from_code(code).code(), code);
        }
        assert_eq!(Part::from_code(8).name(), "object:2");
        assert_eq!(Part::from_code(5).name(), "palm");
        assert_eq!(Part::from_code(1).name(), "index");
    }
}

//! The pose-sharing codec: a hand's pose and palm lines as a short URL-safe
//! string (base64url, no padding). The format is in `docs/state-format.md`.
//!
//! Version 1, byte by byte:
//! - `0`: the version, 1;
//! - `1`: flags: bit 0, lines follow; bit 1, the default creases are among
//!   the lines (they are not spelled out); other bits are zero;
//! - `2..38`: the 24 DOFs in the order of [`crate::hand::model::dof::DOFS`], 12 bits each,
//!   big-endian bit order: `q / 4095` across the DOF's limits widened by
//!   [`WIDEN_DEG`] on each side;
//! - if bit 0: a line count (one byte), then per line its width and depth
//!   (one byte each, `q / 255` of [`MAX_LINE_WIDTH`] and [`MAX_LINE_DEPTH`]),
//!   its point count (two bytes, big-endian) and its points, `u` and `v` 12
//!   bits each (three bytes a point, `q / 4095`);
//! - last two bytes: CRC-16/CCITT-FALSE, big-endian, of the number of
//!   bytes before it (two bytes, big-endian) followed by those bytes (so a
//!   string with bytes added after it does not pass).

use glam::Vec2;

use crate::hand::error::HandError;
use crate::hand::model::dof::{Pose, DOFS, DOF_COUNT};
use crate::hand::stages::palm::{MAX_LINE_DEPTH, MAX_LINE_WIDTH};

/// The version this build writes (and the newest it reads).
pub const VERSION: u8 = 1;

/// Longest state string accepted, in characters.
pub const MAX_CHARS: usize = 16_384;

/// The quantisation range of each DOF is its anatomical limits widened by
/// this much on each side (degrees), so hands whose rest pose lies outside a
/// limit still round-trip.
pub const WIDEN_DEG: f32 = 30.0;

const FLAG_LINES: u8 = 1;
const FLAG_CREASES: u8 = 2;

/// A palm line as the codec carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct LineState {
    /// Stroke points in `(u, v)`.
    pub points: Vec<Vec2>,
    /// Half-width, metres.
    pub width: f32,
    /// Depth, metres.
    pub depth: f32,
}

/// What a state string holds.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Every DOF, radians.
    pub pose: Pose,
    /// Whether the default creases are among the palm lines.
    pub creases: bool,
    /// The other palm lines.
    pub lines: Vec<LineState>,
}

fn range(i: usize) -> (f32, f32) {
    let s = &DOFS[i];
    (
        (s.min_deg - WIDEN_DEG).to_radians(),
        (s.max_deg + WIDEN_DEG).to_radians(),
    )
}

/// The quantisation step of DOF `i`, radians: decoding gives an angle back
/// within half of it.
#[must_use]
pub fn step(i: usize) -> f32 {
    let (lo, hi) = range(i);
    (hi - lo) / 4095.0
}

/// The checksum of a body: CRC-16/CCITT-FALSE over its length (two bytes,
/// big-endian) and then its bytes.
fn checksum(body: &[u8]) -> u16 {
    let len = (body.len() as u16).to_be_bytes();
    crc16_from(crc16_from(0xffff, &len), body)
}

#[cfg(test)]
fn crc16(data: &[u8]) -> u16 {
    crc16_from(0xffff, data)
}

fn crc16_from(mut crc: u16, data: &[u8]) -> u16 {
    for &b in data {
        crc ^= (b as u16) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x1021
            } else {
                crc << 1
            };
        }
    }
    crc
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

fn base64url(data: &[u8]) -> String {
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..chunk.len() + 1 {
            out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
        }
    }
    out
}

fn unbase64url(s: &str) -> Result<Vec<u8>, HandError> {
    let mut bits = 0u32;
    let mut count = 0;
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    for (i, c) in s.chars().enumerate() {
        let v = match c {
            'A'..='Z' => c as u32 - 'A' as u32,
            'a'..='z' => c as u32 - 'a' as u32 + 26,
            '0'..='9' => c as u32 - '0' as u32 + 52,
            '-' => 62,
            '_' => 63,
            _ => {
                return Err(HandError::InvalidArgument(format!(
                "not a sweephand state string: {c:?} at position {i} is not a base64url character"
            )))
            }
        };
        bits = (bits << 6) | v;
        count += 6;
        if count >= 8 {
            count -= 8;
            out.push((bits >> count) as u8);
        }
    }
    if count >= 6 {
        return Err(HandError::InvalidArgument(
            "the state string is truncated or has a stray character: its length is not that of whole bytes".into(),
        ));
    }
    // The last character's unused bits are zero in any string we write.
    if bits & ((1 << count) - 1) != 0 {
        return Err(HandError::InvalidArgument(
            "the state string's last character is not one this format writes: it is damaged or mistyped".into(),
        ));
    }
    Ok(out)
}

struct Bits {
    bytes: Vec<u8>,
    acc: u32,
    n: u32,
}

impl Bits {
    fn push(&mut self, value: u32, width: u32) {
        self.acc = (self.acc << width) | (value & ((1 << width) - 1));
        self.n += width;
        while self.n >= 8 {
            self.n -= 8;
            self.bytes.push((self.acc >> self.n) as u8);
        }
    }
    fn finish(mut self) -> Vec<u8> {
        if self.n > 0 {
            self.bytes.push((self.acc << (8 - self.n)) as u8);
        }
        self.bytes
    }
}

struct Reader<'a> {
    data: &'a [u8],
    bit: usize,
}

impl Reader<'_> {
    fn take(&mut self, width: usize) -> Result<u32, HandError> {
        if self.bit + width > self.data.len() * 8 {
            return Err(HandError::InvalidArgument(format!(
                "the state string is truncated: it ends after {} bytes",
                self.data.len() + 2
            )));
        }
        let mut v = 0u32;
        for _ in 0..width {
            let byte = self.data[self.bit / 8];
            v = (v << 1) | u32::from((byte >> (7 - self.bit % 8)) & 1);
            self.bit += 1;
        }
        Ok(v)
    }
}

fn quantise(x: f32, lo: f32, hi: f32, levels: u32) -> u32 {
    (((x - lo) / (hi - lo)).clamp(0.0, 1.0) * levels as f32).round() as u32
}

/// Encodes a state. Angles outside their quantisation range are clamped to
/// it; widths and depths to their limits.
#[must_use]
pub fn encode(state: &State) -> String {
    let mut bits = Bits {
        bytes: vec![VERSION],
        acc: 0,
        n: 0,
    };
    let mut flags = 0;
    if !state.lines.is_empty() {
        flags |= FLAG_LINES;
    }
    if state.creases {
        flags |= FLAG_CREASES;
    }
    bits.push(u32::from(flags), 8);
    for (i, &a) in state.pose.iter().enumerate() {
        let (lo, hi) = range(i);
        bits.push(quantise(a, lo, hi, 4095), 12);
    }
    if !state.lines.is_empty() {
        let lines = &state.lines[..state.lines.len().min(255)];
        bits.push(lines.len() as u32, 8);
        for l in lines {
            bits.push(quantise(l.width, 0.0, MAX_LINE_WIDTH, 255).max(1), 8);
            bits.push(quantise(l.depth, 0.0, MAX_LINE_DEPTH, 255).max(1), 8);
            let pts = &l.points[..l.points.len().min(65_535)];
            bits.push(pts.len() as u32, 16);
            for p in pts {
                bits.push(quantise(p.x, 0.0, 1.0, 4095), 12);
                bits.push(quantise(p.y, 0.0, 1.0, 4095), 12);
            }
        }
    }
    let mut bytes = bits.finish();
    let crc = checksum(&bytes);
    bytes.extend_from_slice(&crc.to_be_bytes());
    base64url(&bytes)
}

/// Decodes a state string; every problem is an error naming it.
pub fn decode(s: &str) -> Result<State, HandError> {
    // A URL fragment's `#` and surrounding blanks do not count.
    let s = s.trim().trim_start_matches('#');
    let chars = s.chars().count();
    if chars > MAX_CHARS {
        return Err(HandError::InvalidArgument(format!(
            "the state string is {chars} characters long; the limit is {MAX_CHARS}"
        )));
    }
    if s.is_empty() {
        return Err(HandError::InvalidArgument(
            "the state string is empty".into(),
        ));
    }
    let bytes = unbase64url(s)?;
    if bytes.len() < 4 {
        return Err(HandError::InvalidArgument(format!(
            "not a valid sweephand state string: {} byte(s) is too short for any state",
            bytes.len()
        )));
    }
    let (body, crc) = bytes.split_at(bytes.len() - 2);
    if checksum(body) != u16::from_be_bytes([crc[0], crc[1]]) {
        return Err(HandError::InvalidArgument(
            "not a valid sweephand state string: its checksum does not match (it is damaged, truncated, mistyped or not a state string)"
                .into(),
        ));
    }
    let version = bytes[0];
    if version == 0 || version > VERSION {
        return Err(HandError::InvalidArgument(format!(
            "the state string is version {version}; this sweephand reads versions 1 to {VERSION}"
        )));
    }
    let mut r = Reader {
        data: &body[1..],
        bit: 0,
    };
    let flags = r.take(8)? as u8;
    if flags & !(FLAG_LINES | FLAG_CREASES) != 0 {
        return Err(HandError::InvalidArgument(format!(
            "the state string has unknown flags {flags:#04x}"
        )));
    }
    let mut pose = [0.0; DOF_COUNT];
    for (i, a) in pose.iter_mut().enumerate() {
        let (lo, hi) = range(i);
        *a = lo + (hi - lo) * r.take(12)? as f32 / 4095.0;
    }
    let mut lines = Vec::new();
    if flags & FLAG_LINES != 0 {
        let count = r.take(8)?;
        for _ in 0..count {
            let width = r.take(8)? as f32 / 255.0 * MAX_LINE_WIDTH;
            let depth = r.take(8)? as f32 / 255.0 * MAX_LINE_DEPTH;
            let n = r.take(16)? as usize;
            if n < 2 {
                return Err(HandError::InvalidArgument(format!(
                    "the state string has a palm line of {n} point(s); a line needs 2"
                )));
            }
            let mut points = Vec::with_capacity(n.min(4096));
            for _ in 0..n {
                let u = r.take(12)? as f32 / 4095.0;
                let v = r.take(12)? as f32 / 4095.0;
                points.push(Vec2::new(u, v));
            }
            lines.push(LineState {
                points,
                width,
                depth,
            });
        }
    }
    // Only the last byte's padding bits may be left over.
    if r.data.len() * 8 - r.bit >= 8 {
        return Err(HandError::InvalidArgument(format!(
            "the state string has {} bytes past its end",
            (r.data.len() * 8 - r.bit) / 8
        )));
    }
    Ok(State {
        pose,
        creases: flags & FLAG_CREASES != 0,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64url_round_trips_every_length() {
        for n in 0..40u8 {
            let data: Vec<u8> = (0..n).map(|k| k.wrapping_mul(37).wrapping_add(n)).collect();
            let s = base64url(&data);
            assert!(!s.contains('=') && !s.contains('+') && !s.contains('/'));
            assert_eq!(unbase64url(&s).unwrap(), data);
        }
    }

    #[test]
    fn crc_matches_the_standard_check_value() {
        // CRC-16/CCITT-FALSE of "123456789".
        assert_eq!(crc16(b"123456789"), 0x29b1);
    }
}

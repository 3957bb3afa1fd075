//! A synthetic test hand for unit tests: a skeleton of plausible proportions
//! and skin vertices on tubes around its bones and a slab for the palm. Not
//! a closed mesh; enough to exercise binding and posing.

use glam::Vec3;

use crate::hand::model::mesh::Mesh;
use crate::hand::model::skeleton::{JointId, RestJoints, JOINT_COUNT};

/// A right hand: wrist at the origin, fingers +Y, palm toward +Z, thumb +X.
pub fn joints() -> RestJoints {
    use JointId::*;
    let mut p = [Vec3::ZERO; JOINT_COUNT];
    // (cmc x, mcp x, lengths: metacarpal, proximal, middle, distal)
    let fingers = [
        (IndexCmc, 0.012, 0.026, [0.065, 0.043, 0.025, 0.020]),
        (MiddleCmc, 0.004, 0.006, [0.066, 0.047, 0.028, 0.021]),
        (RingCmc, -0.005, -0.013, [0.061, 0.044, 0.027, 0.020]),
        (LittleCmc, -0.013, -0.031, [0.055, 0.035, 0.020, 0.019]),
    ];
    for (cmc, x0, x1, len) in fingers {
        let i = cmc.index();
        p[i] = Vec3::new(x0, 0.02, 0.0);
        let dir = (Vec3::new(x1, 0.02 + len[0], 0.0) - p[i]).normalize();
        let mut at = p[i];
        for (k, l) in len.iter().enumerate() {
            let d = if k == 0 {
                dir
            } else {
                (dir + Vec3::new(0.0, 0.0, 0.0)).normalize()
            };
            at += d * *l;
            p[i + k + 1] = at;
        }
    }
    p[ThumbCmc.index()] = Vec3::new(0.022, 0.012, 0.008);
    let tdir = Vec3::new(0.6, 0.75, 0.28).normalize();
    p[ThumbMcp.index()] = p[ThumbCmc.index()] + tdir * 0.045;
    p[ThumbIp.index()] = p[ThumbMcp.index()] + tdir * 0.032;
    p[ThumbTip.index()] = p[ThumbIp.index()] + tdir * 0.027;
    RestJoints { positions: p }
}

/// Skin: a triangulated tube around every phalanx and a two-faced slab for
/// the palm. Not closed; enough to exercise binding, posing and the palm.
pub fn mesh(j: &RestJoints) -> Mesh {
    use JointId::*;
    let mut pos = Vec::new();
    let mut indices = Vec::new();
    let digits: [&[JointId]; 5] = [
        &[ThumbMcp, ThumbIp, ThumbTip],
        &[IndexMcp, IndexPip, IndexDip, IndexTip],
        &[MiddleMcp, MiddlePip, MiddleDip, MiddleTip],
        &[RingMcp, RingPip, RingDip, RingTip],
        &[LittleMcp, LittlePip, LittleDip, LittleTip],
    ];
    const RING: u32 = 12;
    for chain in digits {
        for w in chain.windows(2) {
            let (a, b) = (j.get(w[0]), j.get(w[1]));
            let axis = (b - a).normalize();
            let u = axis.cross(Vec3::Z).normalize();
            let v = axis.cross(u);
            let base = pos.len() as u32;
            for s in 0..8 {
                let c = a.lerp(b, s as f32 / 8.0);
                for k in 0..RING {
                    let th = k as f32 / RING as f32 * std::f32::consts::TAU;
                    pos.push(c + (u * th.cos() + v * th.sin()) * 0.0075);
                }
            }
            for s in 0..7 {
                for k in 0..RING {
                    let (a0, a1) = (base + s * RING + k, base + s * RING + (k + 1) % RING);
                    let (b0, b1) = (a0 + RING, a1 + RING);
                    // Counter-clockwise seen from outside the tube.
                    indices.extend_from_slice(&[a0, a1, b0, a1, b1, b0]);
                }
            }
        }
    }
    // Palm slab faces from the wrist to the MCP line.
    const N: u32 = 12;
    let base = pos.len() as u32;
    for iy in 0..N {
        for ix in 0..N {
            let fx = ix as f32 / (N - 1) as f32;
            let fy = iy as f32 / (N - 1) as f32;
            let x = 0.032 - 0.07 * fx;
            let y = -0.005 + 0.092 * fy;
            pos.push(Vec3::new(x, y, 0.013));
            pos.push(Vec3::new(x, y, -0.011));
        }
    }
    for iy in 0..N - 1 {
        for ix in 0..N - 1 {
            // Side 0 faces the palm (+z), side 1 the back: wound oppositely
            // (x falls as ix grows, so counter-clockwise seen from +z runs
            // p00 → p11 → p10).
            for side in 0..2 {
                let at = |x: u32, y: u32| base + 2 * (y * N + x) + side;
                let (p00, p10, p01, p11) = (
                    at(ix, iy),
                    at(ix + 1, iy),
                    at(ix, iy + 1),
                    at(ix + 1, iy + 1),
                );
                if side == 0 {
                    indices.extend_from_slice(&[p00, p11, p10, p00, p01, p11]);
                } else {
                    indices.extend_from_slice(&[p00, p10, p11, p00, p11, p01]);
                }
            }
        }
    }
    Mesh {
        positions: pos,
        indices,
        uvs: None,
        skin: None,
    }
}

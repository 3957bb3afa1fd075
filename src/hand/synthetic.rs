//! A synthetic test hand for unit tests: a skeleton of plausible proportions
//! and skin vertices on tubes around its bones and a slab for the palm. Not
//! a closed mesh; enough to exercise binding and posing.

use glam::Vec3;

use super::mesh::Mesh;
use super::skeleton::{JointId, RestJoints, JOINT_COUNT};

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

/// Skin vertices: rings around every bone and a grid over the palm's faces.
pub fn mesh(j: &RestJoints) -> Mesh {
    use JointId::*;
    let mut pos = Vec::new();
    let digits: [&[JointId]; 5] = [
        &[ThumbMcp, ThumbIp, ThumbTip],
        &[IndexMcp, IndexPip, IndexDip, IndexTip],
        &[MiddleMcp, MiddlePip, MiddleDip, MiddleTip],
        &[RingMcp, RingPip, RingDip, RingTip],
        &[LittleMcp, LittlePip, LittleDip, LittleTip],
    ];
    for chain in digits {
        for w in chain.windows(2) {
            let (a, b) = (j.get(w[0]), j.get(w[1]));
            let axis = (b - a).normalize();
            let u = axis.cross(Vec3::Z).normalize();
            let v = axis.cross(u);
            for s in 0..8 {
                let c = a.lerp(b, s as f32 / 8.0);
                for k in 0..12 {
                    let th = k as f32 / 12.0 * std::f32::consts::TAU;
                    pos.push(c + (u * th.cos() + v * th.sin()) * 0.0075);
                }
            }
        }
    }
    // Palm slab faces between the CMC line and the MCP line.
    for iy in 0..12 {
        for ix in 0..12 {
            let fx = ix as f32 / 11.0;
            let fy = iy as f32 / 11.0;
            let x = 0.03 - 0.065 * fx;
            let y = 0.015 + 0.07 * fy;
            pos.push(Vec3::new(x, y, 0.013));
            pos.push(Vec3::new(x, y, -0.011));
        }
    }
    let n = pos.len() as u32;
    // Triangles are irrelevant to binding; a fan keeps the mesh valid.
    let indices = (1..n - 1).flat_map(|i| [0, i, i + 1]).collect();
    Mesh {
        positions: pos,
        indices,
        uvs: None,
        skin: None,
    }
}

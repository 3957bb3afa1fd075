//! Poses from hand trackers: MediaPipe Hands' 21 landmarks and the 25 WebXR
//! joints.
//!
//! The tracker's points are first turned into this hand's frame: the palm
//! frame of the points (wrist to middle MCP as `y`, the palm's normal from
//! the index and middle MCPs, signed by handedness; no DOF moves these three
//! relative to each other) is put on the same frame of the rig's rest
//! joints, and points of the other hand are mirrored. Then the
//! DOFs are fitted, within their limits, so that every bone of the rig
//! points the way the tracker's bone does: a coordinate descent on the sum
//! of `1 − cos` of the angles between them. Directions, not positions, so a
//! tracked hand of another size gives the same angles.

use glam::{Mat3, Vec3};

use crate::geom::Frame;
use crate::hand::error::HandError;
use crate::hand::model::dof::{Pose, DOF_COUNT};
use crate::hand::model::skeleton::{JointId, Rig, Side, BONE_COUNT, JOINT_COUNT};

/// MediaPipe Hands' landmark order, as this rig's joints.
pub const MEDIAPIPE: [JointId; 21] = {
    use JointId::*;
    [
        Wrist, ThumbCmc, ThumbMcp, ThumbIp, ThumbTip, IndexMcp, IndexPip, IndexDip, IndexTip,
        MiddleMcp, MiddlePip, MiddleDip, MiddleTip, RingMcp, RingPip, RingDip, RingTip, LittleMcp,
        LittlePip, LittleDip, LittleTip,
    ]
};

/// Tracked joint positions, by [`JointId`] (`None` where the tracker has
/// none).
pub type Tracked = [Option<Vec3>; JOINT_COUNT];

/// The bones whose directions are fitted: every pair (parent, child) of the
/// rig's joints that both are tracked, plus wrist → MCP where the finger's
/// CMC is not tracked (it carries the CMC's cupping).
fn bones(tracked: &Tracked) -> Vec<(JointId, JointId)> {
    use crate::hand::model::skeleton::Digit;
    let mut out = Vec::new();
    for d in Digit::ALL {
        let js = d.joints();
        let mut prev = if tracked[JointId::Wrist.index()].is_some() {
            Some(JointId::Wrist)
        } else {
            None
        };
        for &j in js {
            if tracked[j.index()].is_none() {
                continue;
            }
            if let Some(p) = prev {
                out.push((p, j));
            }
            prev = Some(j);
        }
    }
    out
}

fn point(t: &Tracked, j: JointId) -> Result<Vec3, HandError> {
    t[j.index()].ok_or_else(|| {
        HandError::InvalidArgument(format!("the tracker gives no {} joint", j.webxr_name()))
    })
}

/// A palm frame from the wrist and the index and middle MCPs, which no DOF
/// moves relative to each other (the index and middle have no CMC DOF):
/// `y` toward the middle MCP, `z` out of the palm (signed for a `right`
/// hand or not), `x = y × z`.
fn palm_frame(w: Vec3, i: Vec3, m: Vec3, right: bool) -> Option<Mat3> {
    let sign = if right { 1.0 } else { -1.0 };
    let y = (m - w).normalize_or_zero();
    let z = ((i - w).cross(m - w) * sign).normalize_or_zero();
    if y == Vec3::ZERO || z == Vec3::ZERO {
        return None;
    }
    let z = (z - y * z.dot(y)).normalize_or_zero();
    Some(Mat3::from_cols(y.cross(z), y, z))
}

/// Turns tracked points into this rig's frame (see the module docs): the
/// tracked palm frame is put on the rig's, built the same way from its rest
/// joints.
fn align(rig: &Rig, tracked: &Tracked, side: Side) -> Result<Tracked, HandError> {
    let mirror = side != rig.side;
    let flip = |p: Vec3| if mirror { Vec3::new(-p.x, p.y, p.z) } else { p };
    let w = flip(point(tracked, JointId::Wrist)?);
    let i = flip(point(tracked, JointId::IndexMcp)?);
    let m = flip(point(tracked, JointId::MiddleMcp)?);
    let right = rig.side == Side::Right;
    let collinear = || {
        HandError::InvalidArgument(
            "the tracked wrist, index MCP and middle MCP are collinear or coincide: no palm to align"
                .into(),
        )
    };
    let from = palm_frame(w, i, m, right).ok_or_else(collinear)?;
    let r = &rig.rest_joints;
    let to = palm_frame(
        r.get(JointId::Wrist),
        r.get(JointId::IndexMcp),
        r.get(JointId::MiddleMcp),
        right,
    )
    .ok_or_else(collinear)?;
    let rot = to * from.transpose();
    let origin = r.get(JointId::Wrist);
    let mut out = [None; JOINT_COUNT];
    for (k, p) in tracked.iter().enumerate() {
        if let Some(p) = p {
            out[k] = Some(origin + rot * (flip(*p) - w));
        }
    }
    Ok(out)
}

/// Fits the DOFs to tracked joints (see the module docs). `limits` clamps
/// each DOF; `start` is where the descent begins.
pub fn fit(
    rig: &Rig,
    limits: &[(f32, f32); DOF_COUNT],
    tracked: &Tracked,
    side: Side,
    start: &Pose,
) -> Result<Pose, HandError> {
    if tracked.iter().flatten().any(|p| !p.is_finite()) {
        return Err(HandError::NotFinite("a tracked joint position".into()));
    }
    let t = align(rig, tracked, side)?;
    let pairs = bones(&t);
    let targets: Vec<(JointId, JointId, Vec3)> = pairs
        .iter()
        .filter_map(|&(a, b)| {
            let d = (t[b.index()]? - t[a.index()]?).normalize_or_zero();
            (d != Vec3::ZERO).then_some((a, b, d))
        })
        .collect();
    let mut frames = [Frame::IDENTITY; BONE_COUNT];
    let mut joints = [Vec3::ZERO; JOINT_COUNT];
    let mut cost = |pose: &Pose| {
        rig.pose(pose, &mut frames, &mut joints);
        targets
            .iter()
            .map(|&(a, b, d)| {
                let m = (joints[b.index()] - joints[a.index()]).normalize_or_zero();
                1.0 - m.dot(d)
            })
            .sum::<f32>()
    };
    // Coordinate descent from `start`, then (unless that already fits)
    // from zero (flat) and from the middle of every range (half closed),
    // three times each with a fresh step (coupled DOFs such as the thumb CMC's creep along a
    // valley), keeping the better.
    let mut best_pose = *start;
    let mut best_cost = f32::INFINITY;
    let mut middle = [0.0; DOF_COUNT];
    for (i, m) in middle.iter_mut().enumerate() {
        *m = 0.5 * (limits[i].0 + limits[i].1);
    }
    for from in [*start, [0.0; DOF_COUNT], middle] {
        let mut pose = from;
        for (i, a) in pose.iter_mut().enumerate() {
            *a = a.clamp(limits[i].0, limits[i].1);
        }
        let mut best = cost(&pose);
        for first in [16.0f32, 4.0, 1.0] {
            let mut step = first.to_radians();
            while step > 0.01f32.to_radians() {
                let mut improved = false;
                for i in 0..DOF_COUNT {
                    for dir in [1.0, -1.0] {
                        let mut trial = pose;
                        trial[i] = (pose[i] + dir * step).clamp(limits[i].0, limits[i].1);
                        if trial[i] == pose[i] {
                            continue;
                        }
                        let c = cost(&trial);
                        if c < best {
                            best = c;
                            pose = trial;
                            improved = true;
                        }
                    }
                }
                if !improved {
                    step *= 0.5;
                }
            }
        }
        if best < best_cost {
            best_cost = best;
            best_pose = pose;
        }
        // Every bone within about a degree: no need for another start.
        if best_cost < 2e-4 * targets.len() as f32 {
            break;
        }
    }
    Ok(best_pose)
}

/// MediaPipe's 21 landmarks (x, y, z each) as tracked joints.
pub fn from_landmarks(points: &[f32]) -> Result<Tracked, HandError> {
    if points.len() != 63 {
        return Err(HandError::InvalidArgument(format!(
            "MediaPipe Hands gives 21 landmarks, 63 numbers; got {} numbers",
            points.len()
        )));
    }
    let mut out = [None; JOINT_COUNT];
    for (k, j) in MEDIAPIPE.iter().enumerate() {
        out[j.index()] = Some(Vec3::from_slice(&points[3 * k..3 * k + 3]));
    }
    Ok(out)
}

/// The 25 WebXR joints as tracked joints: 75 numbers (positions) or 400
/// (column-major 4 × 4 poses, as `XRFrame.fillPoses` writes them).
pub fn from_xr_joints(data: &[f32]) -> Result<Tracked, HandError> {
    let stride = match data.len() {
        75 => 3,
        400 => 16,
        n => {
            return Err(HandError::InvalidArgument(format!(
            "WebXR hands have 25 joints: give 75 numbers (positions) or 400 (4×4 poses); got {n}"
        )))
        }
    };
    let mut out = [None; JOINT_COUNT];
    for j in JointId::ALL {
        let o = j.index() * stride + if stride == 16 { 12 } else { 0 };
        out[j.index()] = Some(Vec3::from_slice(&data[o..o + 3]));
    }
    Ok(out)
}

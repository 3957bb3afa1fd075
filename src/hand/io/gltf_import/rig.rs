//! The file's rig on the canonical skeleton: joints by name, the bind pose
//! in world space, synthesised joints, skin weights, and the hand check.
//!
//! # Space
//!
//! For skin joint `j`, the bind transform is `B_j = inverse(IBM_j)` and the
//! joint node's global transform is `G_j`. The mesh vertices are in the
//! skin's bind space; `M = G_wrist · IBM_wrist` takes bind space to world
//! space (it carries an armature's rotation and a root scale such as 0.01
//! for centimetre rigs). Vertices become `M · v` and joints `M · B_j · 0`. A
//! canonical name on a node below the skin's joints but not in the skin
//! (leaf tip bones often are not) is placed through its nearest skin
//! ancestor `a`: `M · B_a · G_a⁻¹ · G_node · 0`. Without inverse bind
//! matrices (all identity, so `B_j` says nothing) each joint is at the
//! origin of `G_j` and `M` is the mesh node's global transform, as for an
//! unskinned mesh, so that mesh and joints share world space. If a skin
//! holds both hands, the side with more canonical joints is used (on a tie,
//! the one carrying more skin weight).
//!
//! # Synthesised joints
//!
//! - A finger's CMC (Mixamo, VRM, Unreal have no finger metacarpals) is put
//!   on the segment from the wrist to that finger's MCP, at the fraction
//!   measured on the WebXR generic hand: 0.34 (index), 0.32 (middle), 0.33
//!   (ring), 0.50 (little), so that the metacarpal bases fan out.
//! - A missing tip (VRM has none) extends the last bone: from the DIP
//!   (thumb: IP) along PIP→DIP (thumb: MCP→IP) to the farthest vertex of
//!   that phalanx near the axis (within 1.5 × its median radius `r`), minus
//!   1.5 `r`; vertices belong to the phalanx whose bone is nearest. The 1.5
//!   is measured on the WebXR generic hand (tips 1.2–1.7 `r` inside the
//!   skin), whose synthesised tips land within 4 mm of its real ones. With
//!   no such vertices (or an implausible result) the tip is 0.5 × the middle
//!   phalanx's length beyond the DIP (that hand: 0.43–0.58).
//!
//! # Plausibility
//!
//! The wrist-to-middle-tip length must be 0.03–1 m, no bone may be shorter
//! than 1% of that, each digit's joints must lead away from the wrist, the
//! mesh's bounding box diagonal must be 0.5–4 × the hand length, and each
//! digit's phalanx bones must be the nearest bones of at least 4% of the
//! vertices, within 0.15 × the hand length (a cube with a hand skeleton
//! fails that).

use glam::{Mat4, Vec3};
use gltf::json;

use super::bad;
use super::mesh::{Influences, RawMesh};
use super::names::{joint_of, parse_name, Kind, Segment};
use super::nodes::NodeTree;
use super::read::GlbFile;
use crate::hand::error::HandError;
use crate::hand::model::mesh::SkinWeights;
use crate::hand::model::skeleton::{Digit, JointId, Side, JOINT_COUNT};

/// Where a synthesised finger CMC lies on the wrist→MCP segment (index,
/// middle, ring, little), measured on the WebXR generic hand.
const CMC_FRACTIONS: [f32; 4] = [0.34, 0.32, 0.33, 0.50];
/// A synthesised tip stops this many finger radii short of the farthest
/// vertex (measured on the WebXR generic hand: 1.2–1.7).
const TIP_RADIUS_FRACTION: f32 = 1.5;
/// A synthesised tip without usable vertices lies this many middle-phalanx
/// lengths beyond the DIP (WebXR generic hand: 0.43–0.58).
const TIP_FALLBACK_FRACTION: f32 = 0.5;
/// Each digit's bones must be nearest to at least this fraction of vertices.
const MIN_DIGIT_VERTEX_FRACTION: f32 = 0.04;

/// The file's rig as the canonical skeleton sees it.
pub(super) struct FileRig {
    /// Canonical joints found in the file, in world space (file units).
    pub(super) joints: [Option<Vec3>; JOINT_COUNT],
    /// The canonical joint each skin joint slot's weights go to.
    pub(super) slot_joint: Vec<JointId>,
    /// Bind space to world space.
    pub(super) bind_to_world: Mat4,
    /// The side the canonical joints' names say.
    pub(super) side: Option<Side>,
}

/// A node whose name is a canonical joint.
struct Named {
    node: usize,
    /// Skin joint slot, or `None` for a node below the skin's joints.
    slot: Option<usize>,
    side: Option<Side>,
    kind: Kind,
}

/// Maps the skin's joints (and named nodes below them) onto canonical
/// joints and puts them in world space (see the module documentation).
pub(super) fn map_joints(
    file: &GlbFile<'_>,
    skin: &json::Skin,
    joint_nodes: &[usize],
    tree: &NodeTree,
    mesh_node: usize,
    raw: &RawMesh,
) -> Result<FileRig, HandError> {
    let n = tree.count();
    // Skin joints first, then named nodes below them that are not in the skin.
    let mut in_skin = vec![None; n];
    for (slot, &node) in joint_nodes.iter().enumerate() {
        if in_skin[node].is_none() {
            in_skin[node] = Some(slot);
        }
    }
    let mut named: Vec<Named> = joint_nodes
        .iter()
        .enumerate()
        .map(|(slot, &node)| {
            let (side, kind) = parse_name(tree.name(node));
            Named {
                node,
                slot: Some(slot),
                side,
                kind,
            }
        })
        .collect();
    let mut seen = vec![false; n];
    let mut stack: Vec<usize> = joint_nodes.to_vec();
    while let Some(node) = stack.pop() {
        if std::mem::replace(&mut seen[node], true) {
            continue;
        }
        for &c in tree.children(node) {
            if !seen[c] {
                stack.push(c);
                if in_skin[c].is_none() && c != mesh_node {
                    let (side, kind) = parse_name(tree.name(c));
                    if kind != Kind::Other {
                        named.push(Named {
                            node: c,
                            slot: None,
                            side,
                            kind,
                        });
                    }
                }
            }
        }
    }

    // Which hand.
    let mut mass = vec![0f64; joint_nodes.len()];
    if let Some(inf) = &raw.influences {
        for &(slot, w) in inf.iter().flatten() {
            if let Some(m) = mass.get_mut(slot as usize) {
                *m += f64::from(w);
            }
        }
    }
    let tally = |s: Side| {
        named
            .iter()
            .filter(|x| x.side == Some(s) && x.kind != Kind::Other)
            .fold((0usize, 0f64), |(c, m), x| {
                (
                    c + 1,
                    m + x.slot.and_then(|k| mass.get(k)).copied().unwrap_or(0.0),
                )
            })
    };
    let (left, right) = (tally(Side::Left), tally(Side::Right));
    let side = match (left.0, right.0) {
        (0, 0) => None,
        (l, r) if l > r => Some(Side::Left),
        (l, r) if r > l => Some(Side::Right),
        _ if left.1 > right.1 => Some(Side::Left),
        _ => Some(Side::Right),
    };
    named.retain(|x| x.kind != Kind::Other && (x.side.is_none() || x.side == side));
    let thumb_has = |seg: Segment| {
        named
            .iter()
            .any(|x| x.kind == Kind::Digit(Digit::Thumb, seg))
    };
    let vrm0_thumb = thumb_has(Segment::Intermediate) && !thumb_has(Segment::Metacarpal);

    // Canonical joint of each named node; the first source of each joint.
    let mut node_joint: Vec<Option<JointId>> = vec![None; n];
    let mut source: [Option<&Named>; JOINT_COUNT] = [None; JOINT_COUNT];
    for x in &named {
        if let Some(j) = joint_of(x.kind, vrm0_thumb) {
            node_joint[x.node] = Some(j);
            if source[j.index()].is_none() {
                source[j.index()] = Some(x);
            }
        }
    }

    // Bind pose.
    let ibms = match skin.inverse_bind_matrices {
        Some(a) => {
            let m = file.mat4s(a.value(), "inverse bind matrices")?;
            if m.len() < joint_nodes.len() {
                return Err(bad(format!(
                    "the skin has {} joints but only {} inverse bind matrices",
                    joint_nodes.len(),
                    m.len()
                )));
            }
            Some(m)
        }
        None => None,
    };
    let bind = |slot: usize| -> Result<Mat4, HandError> {
        let Some(ibms) = &ibms else {
            return Ok(Mat4::IDENTITY);
        };
        let label = || {
            format!(
                "the inverse bind matrix of joint {slot} {:?}",
                tree.name(joint_nodes[slot])
            )
        };
        let ibm = ibms.get(slot).copied().unwrap_or(Mat4::IDENTITY);
        if !ibm.is_finite() {
            return Err(HandError::NotFinite(format!("{} is not finite", label())));
        }
        let b = ibm.inverse();
        if ibm.determinant() == 0.0 || !b.is_finite() {
            return Err(bad(format!("{} is singular", label())));
        }
        Ok(b)
    };
    let ibm_of = |slot: usize| {
        ibms.as_ref()
            .and_then(|m| m.get(slot))
            .copied()
            .unwrap_or(Mat4::IDENTITY)
    };
    let anchor = source[JointId::Wrist.index()]
        .and_then(|x| x.slot)
        .or_else(|| source.iter().flatten().find_map(|x| x.slot))
        .unwrap_or(0);
    let anchor_node = joint_nodes.get(anchor).copied();
    let (m, from) = match (anchor_node, &ibms) {
        (Some(node), Some(_)) => (tree.global(node) * ibm_of(anchor), node),
        _ => (tree.global(mesh_node), mesh_node),
    };
    if !m.is_finite() || m.determinant() == 0.0 || !m.inverse().is_finite() {
        return Err(HandError::NotAHand(format!(
            "the transform from bind space to world space (at node {from} {:?}) is degenerate (a zero, infinite or NaN scale)",
            tree.name(from)
        )));
    }

    let mut joints = [None; JOINT_COUNT];
    for (j, src) in source.iter().enumerate() {
        let Some(x) = src else { continue };
        let p = match (x.slot, &ibms) {
            (Some(slot), Some(_)) => m.transform_point3(bind(slot)?.w_axis.truncate()),
            (Some(_), None) => tree.global(x.node).w_axis.truncate(),
            (None, _) => {
                let ancestor = tree
                    .ancestry(x.node)
                    .skip(1)
                    .find_map(|a| in_skin[a].map(|s| (a, s)));
                match (ancestor, &ibms) {
                    (Some((a, slot)), Some(_)) => {
                        let rel = tree.global(a).inverse() * tree.global(x.node);
                        m.transform_point3((bind(slot)? * rel).w_axis.truncate())
                    }
                    _ => tree.global(x.node).w_axis.truncate(),
                }
            }
        };
        joints[j] = Some(p);
    }

    // Skin slots to canonical joints: the slot's own joint, else its nearest
    // canonical ancestor, else the wrist.
    let slot_joint = joint_nodes
        .iter()
        .map(|&node| {
            tree.ancestry(node)
                .find_map(|a| node_joint[a])
                .unwrap_or(JointId::Wrist)
        })
        .collect();
    Ok(FileRig {
        joints,
        slot_joint,
        bind_to_world: m,
        side,
    })
}

/// Each vertex's influences moved from skin slots onto canonical joints:
/// merged per joint, the four largest kept, normalised.
pub(super) fn canonical_weights(influences: &[Influences], slot_joint: &[JointId]) -> SkinWeights {
    let mut joints = Vec::with_capacity(influences.len());
    let mut weights = Vec::with_capacity(influences.len());
    for inf in influences {
        let mut acc: Vec<(u8, f32)> = Vec::with_capacity(inf.len());
        for &(slot, w) in inf {
            if w <= 0.0 {
                continue;
            }
            let j = slot_joint
                .get(slot as usize)
                .copied()
                .unwrap_or(JointId::Wrist)
                .index() as u8;
            match acc.iter_mut().find(|(k, _)| *k == j) {
                Some((_, total)) => *total += w,
                None => acc.push((j, w)),
            }
        }
        acc.sort_by(|a, b| b.1.total_cmp(&a.1));
        acc.truncate(4);
        let sum: f32 = acc.iter().map(|(_, w)| w).sum();
        let mut js = [0u8; 4];
        let mut ws = [0f32; 4];
        if sum > 0.0 && sum.is_finite() {
            for (k, &(j, w)) in acc.iter().enumerate() {
                js[k] = j;
                ws[k] = w / sum;
            }
        } else {
            ws[0] = 1.0;
        }
        joints.push(js);
        weights.push(ws);
    }
    SkinWeights { joints, weights }
}

// ---------------------------------------------------------------------------
/// The bones of the canonical skeleton whose two ends are known: per digit,
/// wrist → first joint, then joint to joint.
fn bones(joints: &[Option<Vec3>; JOINT_COUNT]) -> Vec<(JointId, JointId, Vec3, Vec3)> {
    let mut out = Vec::new();
    for d in Digit::ALL {
        let mut prev = JointId::Wrist;
        for &j in d.joints() {
            if let (Some(a), Some(b)) = (joints[prev.index()], joints[j.index()]) {
                out.push((prev, j, a, b));
            }
            prev = j;
        }
    }
    out
}

fn segment_distance_squared(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    (p - (a + ab * t)).length_squared()
}

/// For each vertex, the index in `bones` of the nearest bone and the squared
/// distance to it.
fn nearest_bones(
    positions: &[Vec3],
    bones: &[(JointId, JointId, Vec3, Vec3)],
) -> Vec<(usize, f32)> {
    positions
        .iter()
        .map(|&p| {
            bones.iter().enumerate().fold(
                (usize::MAX, f32::INFINITY),
                |best, (k, &(_, _, a, b))| {
                    let d = segment_distance_squared(p, a, b);
                    if d < best.1 {
                        (k, d)
                    } else {
                        best
                    }
                },
            )
        })
        .collect()
}

/// Fills in missing finger CMCs and tips (see the module documentation).
pub(super) fn synthesise_joints(joints: &mut [Option<Vec3>; JOINT_COUNT], positions: &[Vec3]) {
    // Finger CMCs on the wrist → MCP segment.
    for (d, fraction) in Digit::FINGERS.into_iter().zip(CMC_FRACTIONS) {
        let j = d.joints();
        let (Some(&cmc), Some(&mcp)) = (j.first(), j.get(1)) else {
            continue;
        };
        if joints[cmc.index()].is_none() {
            if let (Some(w), Some(m)) = (joints[JointId::Wrist.index()], joints[mcp.index()]) {
                joints[cmc.index()] = Some(w.lerp(m, fraction));
            }
        }
    }
    // Tips: extend the last bone, first provisionally by its predecessor's
    // length, then to the mesh.
    let mut pending = Vec::new();
    for d in Digit::ALL {
        let j = d.joints();
        let k = j.len();
        let (Some(&tip), Some(&last), Some(&before)) = (j.get(k - 1), j.get(k - 2), j.get(k - 3))
        else {
            continue;
        };
        if joints[tip.index()].is_some() {
            continue;
        }
        let (Some(a), Some(b)) = (joints[before.index()], joints[last.index()]) else {
            continue;
        };
        let length = a.distance(b);
        let Some(dir) = (b - a).try_normalize() else {
            continue;
        };
        joints[tip.index()] = Some(b + dir * length);
        pending.push((tip, last, b, dir, length));
    }
    if pending.is_empty() {
        return;
    }
    let bone_list = bones(joints);
    let nearest = nearest_bones(positions, &bone_list);
    for (tip, last, base, dir, length) in pending {
        let Some(bone) = bone_list
            .iter()
            .position(|&(a, b, _, _)| a == last && b == tip)
        else {
            continue;
        };
        let mut samples: Vec<(f32, f32)> = positions
            .iter()
            .zip(&nearest)
            .filter(|(_, &(k, _))| k == bone)
            .filter_map(|(&p, _)| {
                let v = p - base;
                let t = v.dot(dir);
                (t > 0.0).then(|| (t, (v - dir * t).length()))
            })
            .collect();
        let mut extent = TIP_FALLBACK_FRACTION * length;
        if samples.len() >= 3 {
            let mut radii: Vec<f32> = samples.iter().map(|&(_, r)| r).collect();
            radii.sort_by(f32::total_cmp);
            let radius = radii[radii.len() / 2];
            samples.retain(|&(_, r)| r <= 1.5 * radius);
            let farthest = samples.iter().map(|&(t, _)| t).fold(0.0f32, f32::max);
            let e = farthest - TIP_RADIUS_FRACTION * radius;
            if e.is_finite() && e > 0.25 * length && e < 2.0 * length {
                extent = e;
            }
        }
        joints[tip.index()] = Some(base + dir * extent);
    }
}

/// The distance from the wrist to the middle fingertip.
pub(super) fn hand_length(joints: &[Vec3; JOINT_COUNT]) -> f32 {
    joints[JointId::Wrist.index()].distance(joints[JointId::MiddleTip.index()])
}

fn digit_label(d: Digit) -> &'static str {
    [
        "thumb",
        "index finger",
        "middle finger",
        "ring finger",
        "little finger",
    ][d.index()]
}

/// Whether the skeleton and mesh look like a hand (see the module
/// documentation); `NotAHand` saying why not.
pub(super) fn check_hand(
    joints: &[Vec3; JOINT_COUNT],
    positions: &[Vec3],
) -> Result<(), HandError> {
    let length = hand_length(joints);
    if !(0.03..=1.0).contains(&length) {
        return Err(HandError::NotAHand(format!(
            "the skeleton measures {length:.4} m from the wrist to the middle fingertip; a hand measures about 0.12–0.30 m"
        )));
    }
    for d in Digit::ALL {
        let mut prev = JointId::Wrist;
        let mut prev_dir: Option<Vec3> = None;
        for &j in d.joints() {
            let (a, b) = (joints[prev.index()], joints[j.index()]);
            let bone = a.distance(b);
            if bone < 0.01 * length {
                return Err(HandError::NotAHand(format!(
                    "the bone {} → {} is degenerate ({bone:.5} m long)",
                    prev.webxr_name(),
                    j.webxr_name()
                )));
            }
            // A bind pose may be curled (a fist), but no joint of a hand
            // turns its chain back on itself.
            let dir = (b - a) / bone;
            if let Some(p) = prev_dir {
                let turn = p.angle_between(dir).to_degrees();
                if turn > 150.0 {
                    return Err(HandError::NotAHand(format!(
                        "the {} joints fold back on themselves: at {} the chain turns {turn:.0}° (a finger joint bends at most about 120°)",
                        digit_label(d),
                        prev.webxr_name()
                    )));
                }
            }
            prev_dir = Some(dir);
            prev = j;
        }
    }
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let diagonal = lo.distance(hi);
    let ratio = diagonal / length;
    if !(0.5..=4.0).contains(&ratio) {
        let size = if ratio < 0.5 { "smaller" } else { "larger" };
        return Err(HandError::NotAHand(format!(
            "the mesh (bounding box diagonal {diagonal:.4} m) is much {size} than the skeleton ({length:.4} m from wrist to middle fingertip)"
        )));
    }
    let all: [Option<Vec3>; JOINT_COUNT] = joints.map(Some);
    let bone_list = bones(&all);
    let nearest = nearest_bones(positions, &bone_list);
    let near = (0.15 * length).powi(2);
    for d in Digit::ALL {
        // The digit's phalanges (the thumb's metacarpal too: it is not in the palm).
        let first = if d == Digit::Thumb { 1 } else { 2 };
        let own = &d.joints()[first..];
        let count = nearest
            .iter()
            .filter(|&&(k, dist)| {
                dist <= near
                    && bone_list
                        .get(k)
                        .is_some_and(|&(_, b, _, _)| own.contains(&b))
            })
            .count();
        let fraction = count as f32 / positions.len().max(1) as f32;
        if fraction < MIN_DIGIT_VERTEX_FRACTION {
            return Err(HandError::NotAHand(format!(
                "only {count} of {} vertices ({:.1}%) lie along the {} bones; a hand mesh has at least {:.0}% on each digit",
                positions.len(),
                fraction * 100.0,
                digit_label(d),
                MIN_DIGIT_VERTEX_FRACTION * 100.0
            )));
        }
    }
    Ok(())
}

//! Binding skin vertices to sweeps and blending them (paper §Binding the
//! Mesh Vertices, §Blending Sweeps).
//!
//! A vertex `V` is bound to a sweep by the `t` at which it lies in the
//! sweep's cross-sectional plane and its polar coordinates `(θ, d)` in that
//! plane, and rebuilt by Eq. (1):
//! `V = R(t) [d cos θ, d sin θ, 0]ᵀ + T(t)`.
//! We store the in-plane point `(d cos θ, d sin θ)` directly, plus a third
//! component `h` along the sweep: it is zero (to rounding) for vertices that
//! do lie in a cross-sectional plane, and carries the offset of the few that
//! lie beyond the sweep's ends (the fingertip's cap, a forearm stub), which a
//! plane never reaches.
//!
//! **Finding `t`.** The signed distance of `V` from the plane at `t` is
//! sampled along the whole sweep (coarsely, then refined), and every sign
//! change is a candidate. A curled sweep has several; we keep the candidate
//! with the smallest in-plane distance `d`, which is the branch the vertex
//! belongs to. Every vertex gets a binding to every sweep, so none is left
//! unbound.
//!
//! **Weights.** The paper gives a vertex weight 1 inside a cylinder around a
//! digit and 0 outside a cone, normalised over the five sweeps. We make the
//! cylinder the region where a sweep is the *closest* one (its `d` is the
//! smallest: weight 1) and the cone a margin over that closest distance that
//! is zero along a digit past [`OWN_FROM`] of its first phalanx (so a
//! finger's skin follows its own sweep only), opens over the web between
//! digits ([`WEB_MARGIN`] radii up to [`WEB_TO`] of the first phalanx; the
//! thumb's web, palm skin, starts from the palm's margin) and
//! widens from the MCP joint toward the wrist (twice the radius), where palm
//! and back vertices blend several sweeps. The weight falls smoothly from 1
//! to 0 across the margin, so weights are continuous over the mesh, and every
//! vertex has at least one sweep of weight 1. Weights are normalised to a
//! convex combination.
//!
//! **The thumb's weights over the palm are smoothed over the skin**
//! ([`smooth_thumb_weights`], not in the paper). The thumb turns about its
//! CMC joint further than any other bone turns against its neighbour, and
//! the thenar skin between its metacarpal and the index's is about as far
//! from both: the distance margin ramps its weight from 1 to ½ over a
//! single edge of a coarse mesh. A blend of points folds where the weight's
//! gradient times the two sweeps' displacement apart passes 1, and there
//! the thenar pleated over itself as the thumb opposed (the WebXR hand at
//! `pinch`, unsmoothed: 18 intersecting pairs from the sweeps alone, where its
//! artist-painted weights, nearly all on the thumb's metacarpal, have
//! none). The same ramp runs up the web side of the thumb's first
//! phalanx, which blends the index's sweep too up to [`OWN_FROM`], and
//! folded it over itself at the fist. Diffusing the weights of that skin
//! (the palm and the thumb short of [`OWN_FROM`]) over about [`THUMB_SMOOTH`] of the mesh bounds
//! the gradient whatever the resolution; every binding still gives its
//! vertex back at rest, so the rest pose is unchanged.

use glam::{Mat3, Quat, Vec3, Vec3A};

use crate::geom::weld::WeldedMesh;
use crate::hand::model::skeleton::Digit;
use crate::hand::pipeline::Posed;
use crate::hand::stages::sweep::{Sweep, SweepPoint, SweepTable, SAMPLES};

/// Coarse step of the plane search, in samples.
const COARSE: usize = 8;

/// The blending margin over the web between two fingers, in digit radii:
/// the crotch of the web blends over about this width, so that fingers posed
/// differently stretch the web instead of folding it.
pub const WEB_MARGIN: f32 = 0.5;

/// The web keeps its full margin up to this fraction of the first phalanx
/// (past the crotch of every hand we have seen: about a third).
pub const WEB_TO: f32 = 0.3;

/// Beyond this fraction of the first phalanx a digit's skin follows its own
/// sweep alone.
pub const OWN_FROM: f32 = 0.6;

/// Weights below this are dropped (and the rest renormalised).
const MIN_WEIGHT: f32 = 1e-3;

/// How far over the skin (about one standard deviation, metres) the
/// thumb's palm weights are diffused ([`smooth_thumb_weights`]). Measured
/// at 10, 13 and 16 mm (intersecting pairs over eight poses, every feature
/// on): default hand 130 / 112 / 112 (373 unsmoothed), WebXR 24 / 21 / 22
/// (22). With the palm alone smoothed (the thumb's first phalanx held),
/// at 8, 10, 13 and 16 mm: default 246 / 232 / 226 / 234, WebXR
/// 26 / 24 / 21 / 22, an 8k-vertex third hand 369 / 371 / 373 / 369 (341),
/// an 810-vertex one 43 at each (71).
pub const THUMB_SMOOTH: f32 = 0.013;

/// The most diffusion steps [`smooth_thumb_weights`] takes (a mesh finer
/// than about 1.3 mm an edge is smoothed over less than [`THUMB_SMOOTH`]).
const MAX_SMOOTH_STEPS: usize = 200;

/// Relative twist between two sweeps' frames (radians) that blending leaves
/// as it is (see [`reconstruct`]).
pub const TWIST_SLACK: f32 = 0.7;

/// One vertex-to-sweep binding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binding {
    /// Which sweep.
    pub sweep: u8,
    /// Where on the sweep: the `t` of Eq. (1).
    pub at: SweepPoint,
    /// `(d cos θ, d sin θ, h)` in the sweep frame at `t`.
    pub local: Vec3,
    /// Blending weight (the weights of a vertex sum to 1).
    pub weight: f32,
}

impl Binding {
    /// The sweep parameter `t`.
    #[must_use]
    pub fn t(&self) -> f32 {
        self.at.t()
    }

    /// `(θ, d)`: the polar coordinates of Eq. (1).
    #[must_use]
    pub fn polar(&self) -> (f32, f32) {
        (
            self.local.y.atan2(self.local.x),
            self.local.truncate().length(),
        )
    }
}

/// The bindings of every vertex, stored vertex by vertex.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bindings {
    /// Vertex `v`'s bindings are `items[offsets[v]..offsets[v + 1]]`.
    pub offsets: Vec<u32>,
    /// All bindings.
    pub items: Vec<Binding>,
    /// The digit of each vertex's largest weight.
    pub primary: Vec<Digit>,
    /// The vertices on a digit that blend a neighbour's sweep, with how
    /// fully the neighbour's point follows the digit's twist (see
    /// [`reconstruct`]).
    pub twist_follow: Vec<(u32, f32)>,
}

impl Bindings {
    /// The bindings of vertex `v`.
    #[must_use]
    pub fn of(&self, v: usize) -> &[Binding] {
        &self.items[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }

    /// Vertex `v`'s binding to sweep `sweep` (an index into the five), if
    /// its weight there was kept.
    #[must_use]
    pub fn to(&self, v: usize, sweep: usize) -> Option<&Binding> {
        self.of(v).iter().find(|b| b.sweep as usize == sweep)
    }
}

/// Where a vertex sits relative to one sweep.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    at: SweepPoint,
    local: Vec3,
    /// In-plane distance (plus the axial offset beyond the ends).
    dist: f32,
}

fn signed(table: &SweepTable, i: usize, v: Vec3) -> f32 {
    (v - table.origin[i]).dot(table.rotation[i].z_axis)
}

fn candidate(table: &SweepTable, i: usize, f: f32, v: Vec3) -> Candidate {
    let at = SweepPoint::new(i, f);
    let (m, o): (Mat3, Vec3) = table.frame(at);
    let local = m.inverse() * (v - o);
    let dist = local.truncate().length() + local.z.abs();
    Candidate { at, local, dist }
}

/// Binds `v` to the sweep tabulated in `table`: the plane crossing with the
/// smallest in-plane distance, or an end of the sweep when no plane holds it.
fn bind_one(table: &SweepTable, v: Vec3) -> Candidate {
    let mut best: Option<Candidate> = None;
    let keep = |best: &mut Option<Candidate>, c: Candidate| {
        if best.is_none_or(|b| c.dist < b.dist) {
            *best = Some(c);
        }
    };
    let last = SAMPLES - 1;
    let mut i0 = 0;
    let mut f0 = signed(table, 0, v);
    if f0 < 0.0 {
        keep(&mut best, candidate(table, 0, 0.0, v));
    }
    while i0 < last {
        let i1 = (i0 + COARSE).min(last);
        let f1 = signed(table, i1, v);
        if (f0 >= 0.0) != (f1 >= 0.0) {
            // Refine inside the coarse interval.
            let mut fa = f0;
            for a in i0..i1 {
                let fb = if a + 1 == i1 {
                    f1
                } else {
                    signed(table, a + 1, v)
                };
                if (fa >= 0.0) != (fb >= 0.0) {
                    let f = (fa / (fa - fb)).clamp(0.0, 1.0);
                    keep(&mut best, candidate(table, a, f, v));
                }
                fa = fb;
            }
        }
        i0 = i1;
        f0 = f1;
    }
    if f0 > 0.0 || best.is_none() {
        keep(&mut best, candidate(table, last - 1, 1.0, v));
    }
    best.expect("at least one candidate")
}

/// Per-sweep quantities the weights need.
#[derive(Debug, Clone, Copy)]
struct Profile {
    t_cmc: f32,
    t_mcp: f32,
    /// Beyond this `t` the digit's skin follows its own sweep alone.
    t_own: f32,
    /// Up to this `t` the web keeps its full margin, [`WEB_MARGIN`].
    t_full: f32,
    /// Margin at the MCP joint, in radii.
    at_mcp: f32,
    radius: f32,
}

impl Profile {
    /// Width of the blending margin at `t`: narrow along the digit, wide over
    /// the palm (the paper's cone).
    fn margin(&self, t: f32) -> f32 {
        let half = 0.5 * (self.t_cmc + self.t_mcp);
        let k = if t >= self.t_own {
            0.0
        } else if t >= self.t_full {
            WEB_MARGIN * (self.t_own - t) / (self.t_own - self.t_full).max(1e-6)
        } else if t >= self.t_mcp {
            WEB_MARGIN
                + (self.at_mcp - WEB_MARGIN) * (self.t_full - t)
                    / (self.t_full - self.t_mcp).max(1e-6)
        } else if t >= half {
            self.at_mcp + (1.2 - self.at_mcp) * (self.t_mcp - t) / (self.t_mcp - half).max(1e-6)
        } else if t >= self.t_cmc {
            1.2 + (2.0 - 1.2) * (half - t) / (half - self.t_cmc).max(1e-6)
        } else {
            2.0
        };
        k * self.radius
    }
}

fn falloff(s: f32) -> f32 {
    if s.is_nan() || s <= 0.0 {
        1.0
    } else if s >= 1.0 {
        0.0
    } else {
        1.0 - s * s * (3.0 - 2.0 * s)
    }
}

/// Binds every vertex to the five sweeps (at their current, rest, pose) and
/// computes the blending weights.
#[must_use]
pub fn bind(positions: &[Vec3], sweeps: &[Sweep; 5]) -> Bindings {
    let n = positions.len();
    let mut cands = vec![
        [Candidate {
            at: SweepPoint::new(0, 0.0),
            local: Vec3::ZERO,
            dist: 0.0
        }; 5];
        n
    ];
    for (v, &p) in positions.iter().enumerate() {
        for (k, s) in sweeps.iter().enumerate() {
            cands[v][k] = bind_one(&s.table, p);
        }
    }
    // Each digit's radius: the median distance of the vertices closest to
    // its sweep along its middle stretch (PIP to DIP; the thumb: MCP to IP).
    let mut profiles = [Profile {
        t_cmc: 0.0,
        t_mcp: 0.0,
        t_own: 0.0,
        t_full: 0.0,
        at_mcp: 0.0,
        radius: 0.0,
    }; 5];
    for (k, s) in sweeps.iter().enumerate() {
        let (a, b) = if s.digit == Digit::Thumb {
            (1, 2)
        } else {
            (2, 3)
        };
        let (ta, tb) = (s.joint_param(a), s.joint_param(b));
        let mut ds: Vec<f32> = cands
            .iter()
            .filter(|c| {
                let t = c[k].at.t();
                let closest = (0..5).all(|j| c[j].dist >= c[k].dist);
                closest && t > ta && t < tb
            })
            .map(|c| c[k].dist)
            .collect();
        ds.sort_by(f32::total_cmp);
        let bone = (s.key_origins()[s.joint_keys[b]] - s.key_origins()[s.joint_keys[a]]).length();
        let radius = if ds.is_empty() {
            0.3 * bone
        } else {
            ds[ds.len() / 2]
        };
        let (t_mcp, t_next) = (s.joint_param(1), s.joint_param(2));
        profiles[k] = Profile {
            t_cmc: s.joint_param(0),
            t_mcp,
            t_own: t_own(s),
            t_full: t_mcp + WEB_TO * (t_next - t_mcp),
            // The web between thumb and index is palm skin: it blends as
            // widely at the thumb's MCP as the palm does.
            at_mcp: if s.digit == Digit::Thumb {
                1.2
            } else {
                WEB_MARGIN
            },
            radius: radius.max(1e-4),
        };
    }
    let mut out = Bindings {
        offsets: Vec::with_capacity(n + 1),
        items: Vec::with_capacity(n * 2),
        primary: Vec::with_capacity(n),
        twist_follow: Vec::new(),
    };
    out.offsets.push(0);
    for c in &cands {
        let t = |k: usize| c[k].at.t();
        let closest = (0..5)
            .min_by(|&a, &b| c[a].dist.total_cmp(&c[b].dist))
            .expect("five sweeps");
        let dmin = c[closest].dist;
        // Skin that is well onto its closest digit follows that digit alone,
        // whatever the other sweeps' margins are where they meet it.
        let cap = profiles[closest].margin(t(closest));
        let mut w = [0.0f32; 5];
        for k in 0..5 {
            // A zero margin makes the closest sweep the only one (0 / 0 → 1).
            w[k] = falloff((c[k].dist - dmin) / profiles[k].margin(t(k)).min(cap));
        }
        let primary = out.push_vertex(w, |k| (c[k].at, c[k].local));
        out.primary.push(primary);
    }
    out.twist_follow = twist_follow_list(&out, sweeps);
    out
}

impl Bindings {
    /// Appends a vertex's bindings from its raw weights `w` (normalised,
    /// those under [`MIN_WEIGHT`] dropped, normalised again), `at(k)` giving
    /// its `(at, local)` on sweep `k`. Returns the digit of its largest
    /// weight.
    fn push_vertex(
        &mut self,
        mut w: [f32; 5],
        mut at: impl FnMut(usize) -> (SweepPoint, Vec3),
    ) -> Digit {
        let sum: f32 = w.iter().sum();
        for x in &mut w {
            *x /= sum;
            if *x < MIN_WEIGHT {
                *x = 0.0;
            }
        }
        let sum: f32 = w.iter().sum();
        let mut primary = 0;
        for k in 0..5 {
            if w[k] > 0.0 {
                let (at, local) = at(k);
                self.items.push(Binding {
                    sweep: k as u8,
                    at,
                    local,
                    weight: w[k] / sum,
                });
            }
            if w[k] > w[primary] {
                primary = k;
            }
        }
        self.offsets.push(self.items.len() as u32);
        Digit::ALL[primary]
    }
}

/// Where along its first phalanx a digit's skin starts following its own
/// sweep alone ([`OWN_FROM`] of it).
fn t_own(sweep: &Sweep) -> f32 {
    let (t_mcp, t_next) = (sweep.joint_param(1), sweep.joint_param(2));
    t_mcp + OWN_FROM * (t_next - t_mcp)
}

/// The blended vertices whose skin follows its primary digit's twist, and
/// how fully (see [`twist_follow`]).
fn twist_follow_list(b: &Bindings, sweeps: &[Sweep; 5]) -> Vec<(u32, f32)> {
    (0..b.primary.len())
        .filter_map(|v| {
            let items = b.of(v);
            let p = b.primary[v].index();
            let own = items.iter().find(|x| x.sweep as usize == p)?;
            let f = twist_follow(&sweeps[p], own.t());
            (items.len() > 1 && f > 0.0).then_some((v as u32, f))
        })
        .collect()
}

/// How fully skin bound to `sweep` at `t` follows its twist: fully from
/// the MCP on, not at all over the palm; from halfway up the metacarpal,
/// more and more.
fn twist_follow(sweep: &Sweep, t: f32) -> f32 {
    let (t_cmc, t_mcp) = (sweep.joint_param(0), sweep.joint_param(1));
    let half = 0.5 * (t_cmc + t_mcp);
    ((t - half) / (t_mcp - half).max(1e-6)).clamp(0.0, 1.0)
}

/// Diffuses the thumb's blending weights over the palm skin (see the
/// module docs): the skin short of every finger's MCP and of
/// [`OWN_FROM`] of the thumb's first phalanx that the thumb's sweep
/// reaches (or a neighbour of it does).
/// Takes `2 (THUMB_SMOOTH / mean edge)²` Jacobi steps of
/// `w ← ½ w + ½ mean(neighbours' w)` over the mesh's welded edges
/// (`welded`; `canon`: each vertex's welded representative), the skin around held as
/// it is; the weights are then pruned and normalised as [`bind`] does, and
/// a sweep newly reached is bound as [`bind`] binds. Rest is unchanged.
pub fn smooth_thumb_weights(
    bindings: &mut Bindings,
    positions: &[Vec3],
    welded: &WeldedMesh,
    canon: &[u32],
    sweeps: &[Sweep; 5],
) {
    let n = positions.len();
    let Some(edge) = welded.mean_edge else {
        return;
    };
    let thumb = Digit::Thumb.index();
    let mut w = vec![[0.0f32; 5]; n];
    for (v, wv) in w.iter_mut().enumerate() {
        for b in bindings.of(v) {
            wv[b.sweep as usize] = b.weight;
        }
    }
    let steps = ((2.0 * (THUMB_SMOOTH / edge.max(1e-6)).powi(2)).round() as usize)
        .clamp(1, MAX_SMOOTH_STEPS);
    // The palm short of every finger's MCP, and the thumb's skin short of
    // where it follows its own sweep alone: the web side of its first
    // phalanx blends the index's sweep too.
    let t_thumb_own = t_own(&sweeps[thumb]);
    let palm_skin = |v: usize| {
        let d = bindings.primary[v].index();
        let limit = if d == thumb {
            t_thumb_own
        } else {
            sweeps[d].joint_param(1)
        };
        bindings.to(v, d).is_some_and(|b| b.t() < limit)
    };
    let mut in_zone = vec![false; n];
    let zone: Vec<u32> = (0..n)
        .filter(|&v| {
            let nbrs = welded.neighbours(v);
            let reached = w[v][thumb] > 0.0 || nbrs.iter().any(|&u| w[u as usize][thumb] > 0.0);
            let short = bindings.to(v, thumb).is_none_or(|b| b.t() < t_thumb_own);
            canon[v] as usize == v && !nbrs.is_empty() && palm_skin(v) && reached && short
        })
        .map(|v| v as u32)
        .collect();
    if zone.is_empty() {
        return;
    }
    for &v in &zone {
        in_zone[v as usize] = true;
    }
    let mut prev = w.clone();
    for _ in 0..steps {
        for &v in &zone {
            prev[v as usize] = w[v as usize];
        }
        for &v in &zone {
            let v = v as usize;
            let nbrs = welded.neighbours(v);
            let mut mean = [0.0f32; 5];
            for &u in nbrs {
                for (m, x) in mean.iter_mut().zip(prev[u as usize]) {
                    *m += x;
                }
            }
            let k = 0.5 / nbrs.len() as f32;
            for (x, m) in w[v].iter_mut().zip(mean) {
                *x = 0.5 * *x + k * m;
            }
        }
    }
    // Rebuilt vertex by vertex; welded copies take their representative's
    // weights, and a sweep newly reached is bound as `bind` binds.
    let old = std::mem::take(bindings);
    bindings.offsets.reserve(n + 1);
    bindings.offsets.push(0);
    bindings.primary.reserve(n);
    for v in 0..n {
        let c = canon[v] as usize;
        if in_zone[c] {
            let mine = old.of(v);
            let primary = bindings.push_vertex(w[c], |k| {
                match mine.iter().find(|b| b.sweep as usize == k) {
                    Some(b) => (b.at, b.local),
                    None => {
                        let cand = bind_one(&sweeps[k].table, positions[v]);
                        (cand.at, cand.local)
                    }
                }
            });
            bindings.primary.push(primary);
        } else {
            bindings.items.extend_from_slice(old.of(v));
            bindings.offsets.push(bindings.items.len() as u32);
            bindings.primary.push(old.primary[v]);
        }
    }
    bindings.twist_follow = twist_follow_list(bindings, sweeps);
}

/// How far a neighbour's point turns for a relative twist `phi` (radians,
/// in `(−π, π]`) on skin that follows the twist by `follow` (see
/// [`reconstruct`]). Not at all up to [`TWIST_SLACK`]: bending a digit
/// against an abducted neighbour makes a small twist of its own, and webs
/// that blend then stay as plain sums. Beyond it, faster, so that a half
/// turn is followed whole. Close to a half turn every vertex follows fully,
/// so that `±π`, one and the same turn, agree.
fn twist_turn(phi: f32, follow: f32) -> f32 {
    use std::f32::consts::PI;
    let a = phi.abs();
    if a <= TWIST_SLACK {
        return 0.0;
    }
    let whole = 1.0 - falloff((a - 5.0 * PI / 6.0) / (PI / 6.0));
    let follow = follow + (1.0 - follow) * whole;
    follow * phi.signum() * (a - TWIST_SLACK) * PI / (PI - TWIST_SLACK)
}

/// Rebuilds every vertex from the posed sweeps by Eq. (1) and blends:
/// `V' = Σ wₖ (R(tₖ) localₖ + T(tₖ))`.
///
/// A weighted sum of points pulls a twisted digit's skin through its axis
/// where it still blends a neighbour's sweep (the "candy wrapper" of linear
/// blend skinning). So on a digit's own skin ([`Bindings::twist_follow`])
/// each neighbour's point is first turned about the digit's sweep axis
/// (the line through `T(t)` along it) by the twist the digit's frame has
/// made about that axis relative to the neighbour's frame since rest. A
/// bend has no twist about the axis and leaves the sum as it is.
/// Allocates nothing.
pub fn reconstruct(bindings: &Bindings, posed: &Posed, out: &mut [Vec3]) {
    let tables = [0, 1, 2, 3, 4].map(|k| &posed.sweeps[k].table);
    for (o, w) in out.iter_mut().zip(bindings.offsets.windows(2)) {
        let mut acc = Vec3A::ZERO;
        for b in &bindings.items[w[0] as usize..w[1] as usize] {
            acc += tables[b.sweep as usize].point(b.at, b.local.into()) * b.weight;
        }
        *o = acc.into();
    }
    let least = (0.5 * TWIST_SLACK).sin();
    for &(v, follow) in &bindings.twist_follow {
        let v = v as usize;
        let own = bindings.primary[v].index();
        let items = bindings.of(v);
        let Some(main) = items.iter().find(|b| b.sweep as usize == own) else {
            continue;
        };
        let table = tables[own];
        let axis = table.direction(main.at, Vec3A::Z).normalize();
        let turn = table.turn_at(main.at);
        for b in items.iter().filter(|b| b.sweep as usize != own) {
            let other = tables[b.sweep as usize];
            // The twist part of `turn · turnₖ⁻¹` about `axis`: its half
            // angle's sine and cosine, up to a common scale.
            let rel = turn * other.turn_at(b.at).conjugate();
            let k = rel.w.signum();
            let (along, w) = (Vec3A::new(rel.x, rel.y, rel.z).dot(axis) * k, rel.w * k);
            if along.abs() <= least * (along * along + w * w).sqrt() {
                continue;
            }
            let psi = twist_turn(2.0 * along.atan2(w), follow);
            let (sin, cos) = (0.5 * psi).sin_cos();
            let q = Quat::from_xyzw(axis.x * sin, axis.y * sin, axis.z * sin, cos);
            let centre = table.point(main.at, Vec3A::ZERO);
            let p = other.point(b.at, b.local.into());
            out[v] += Vec3::from((centre + q.mul_vec3a(p - centre) - p) * b.weight);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::model::skeleton::{JointId, RestJoints, Rig, Side};
    use crate::hand::model::synthetic;
    use crate::hand::Hand;
    use glam::Quat;

    /// Lengths along a straight middle finger from the wrist: wrist → CMC,
    /// the metacarpal, the proximal, middle and distal phalanges.
    const STRAIGHT: [f32; 5] = [0.02, 0.066, 0.047, 0.028, 0.021];

    /// The synthetic hand with its middle finger on the `y` axis through the
    /// wrist. Every key frame of that sweep lies on the line with the hand's
    /// orientation, so `T(t) = t L ŷ` (an interpolating cubic B-spline
    /// reproduces linear data, and on a straight sweep the chord-length
    /// parameter of a point is its arc length over the length `L`) and
    /// `R(t)` is constant.
    fn straight_joints() -> RestJoints {
        let mut j = synthetic::joints();
        let mut y = 0.0;
        for (id, l) in Digit::Middle.joints().iter().zip(STRAIGHT) {
            y += l;
            j.positions[id.index()] = Vec3::new(0.0, y, 0.0);
        }
        j
    }

    fn straight_length() -> f32 {
        STRAIGHT.iter().sum()
    }

    /// The point at height `z` along the straight middle finger, at radius
    /// `r` and angle `θ` in its cross-section. The sweep's `x` (palm side)
    /// is the hand's `z` and its `y` the hand's `x`, so Eq. (1)'s
    /// `[r cos θ, r sin θ, 0]` is `(r sin θ, z, r cos θ)` in the world.
    fn on_cylinder(z: f32, r: f32, theta: f32) -> Vec3 {
        Vec3::new(r * theta.sin(), z, r * theta.cos())
    }

    /// `(z, r, θ)` over the straight finger, short of its ends.
    fn cylinder_samples() -> Vec<(f32, f32, f32)> {
        let mut out = Vec::new();
        for i in 0..24 {
            let z = 0.003 + 0.0075 * i as f32;
            for r in [0.003, 0.006, 0.011] {
                for k in 0..7 {
                    out.push((z, r, -3.0 + 0.9 * k as f32));
                }
            }
        }
        out
    }

    /// A rigid motion: a turn about a skew axis, then a translation.
    fn motion(p: Vec3) -> Vec3 {
        let q = Quat::from_axis_angle(Vec3::new(0.3, -0.5, 0.8).normalize(), 1.1);
        q * p + Vec3::new(0.04, -0.02, 0.07)
    }

    fn max_error(a: &[Vec3], b: &[Vec3]) -> f32 {
        a.iter()
            .zip(b)
            .map(|(p, q)| (*p - *q).length())
            .fold(0.0, f32::max)
    }

    fn rebuilt(bindings: &Bindings, posed: &Posed, n: usize) -> Vec<Vec3> {
        let mut out = vec![Vec3::ZERO; n];
        reconstruct(bindings, posed, &mut out);
        out
    }

    /// Vertex `v`'s weights, thumb … little.
    fn dense(bindings: &Bindings, v: usize) -> [f32; 5] {
        let mut w = [0.0; 5];
        for b in bindings.of(v) {
            w[b.sweep as usize] = b.weight;
        }
        w
    }

    fn largest_difference(a: [f32; 5], b: [f32; 5]) -> f32 {
        (0..5).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max)
    }

    fn default_hand() -> Hand {
        Hand::default_hand(Side::Right, 2000).unwrap()
    }

    /// `(name, skin points, rig)`: the synthetic hand, the straight-finger
    /// hand with the cylinder's points as its skin, and the default hand.
    fn hands() -> Vec<(&'static str, Vec<Vec3>, Rig)> {
        let j = synthetic::joints();
        let cylinder = cylinder_samples()
            .into_iter()
            .map(|(z, r, th)| on_cylinder(z, r, th))
            .collect();
        let h = default_hand();
        vec![
            (
                "synthetic",
                synthetic::mesh(&j).positions,
                Rig::new(&j, Some(Side::Right)).unwrap(),
            ),
            (
                "straight",
                cylinder,
                Rig::new(&straight_joints(), Some(Side::Right)).unwrap(),
            ),
            ("default", h.rest_mesh().positions.clone(), h.rig().clone()),
        ]
    }

    #[test]
    fn a_straight_sweep_binds_a_point_at_its_height_radius_and_angle() {
        let rig = Rig::new(&straight_joints(), Some(Side::Right)).unwrap();
        let posed = Posed::rest(&rig);
        let sweep = &posed.sweeps[Digit::Middle.index()];
        let l = straight_length();
        // The sweep is the line: T(t) = t L ŷ, R(t) = (ẑ, x̂, ŷ). Measured
        // 4.5e-8 m off the line and exactly on the axes.
        let axes = Mat3::from_cols(Vec3::Z, Vec3::X, Vec3::Y);
        for i in 0..SAMPLES {
            let t = SweepPoint::t_of_sample(i);
            let (m, o) = sweep.table.frame(SweepPoint::at(t));
            assert!((o - Vec3::Y * (t * l)).length() < 1e-6, "T({t}) = {o}");
            assert!(m.abs_diff_eq(axes, 1e-6), "R({t}) = {m}");
        }
        // Measured: t within 1.8e-7 of z / L, d within 1e-9 m of r, θ exact,
        // h within 1.5e-8 m of 0.
        for (z, r, theta) in cylinder_samples() {
            let c = bind_one(&sweep.table, on_cylinder(z, r, theta));
            let b = Binding {
                sweep: Digit::Middle as u8,
                at: c.at,
                local: c.local,
                weight: 1.0,
            };
            let (th, d) = b.polar();
            let dth = (th - theta).sin().atan2((th - theta).cos());
            let what = format!("z {z} r {r} θ {theta}: t {} d {d} θ {th}", b.t());
            assert!((b.t() - z / l).abs() < 1e-6, "{what}");
            assert!((d - r).abs() < 1e-6, "{what}");
            assert!(dth.abs() < 1e-5, "{what}");
            assert!(b.local.z.abs() < 1e-6, "{what}: h {}", b.local.z);
        }
        // Close to the finger past its first phalanx's OWN_FROM, the skin
        // follows the middle sweep alone (the paper's weight-1 cylinder).
        let t_own = sweep.joint_param(1) + OWN_FROM * (sweep.joint_param(2) - sweep.joint_param(1));
        let near: Vec<Vec3> = cylinder_samples()
            .into_iter()
            .filter(|&(z, r, _)| z / l > t_own + 0.01 && r < 0.007)
            .map(|(z, r, th)| on_cylinder(z, r, th))
            .collect();
        assert!(near.len() > 100, "{} points", near.len());
        let bindings = bind(&near, &posed.sweeps);
        for (v, p) in near.iter().enumerate() {
            let b = bindings.of(v);
            assert!(
                b.len() == 1 && b[0].sweep == Digit::Middle as u8 && b[0].weight == 1.0,
                "{p}: {b:?}"
            );
        }
    }

    /// Measured: 1.5e-8 m on every hand.
    #[test]
    fn reconstruct_gives_every_point_back_at_rest() {
        for (name, points, rig) in hands() {
            let posed = Posed::rest(&rig);
            let b = bind(&points, &posed.sweeps);
            let e = max_error(&rebuilt(&b, &posed, points.len()), &points);
            assert!(e < 1e-6, "{name}: rest rebuilt to {e} m");
        }
    }

    /// The skeleton moved rigidly as a whole (a rig built from the moved
    /// joints) moves every sweep rigidly; points bound at rest follow.
    /// Measured: 1e-7 m on every hand.
    #[test]
    fn rebuilt_points_move_rigidly_with_the_sweeps() {
        for (name, points, rig) in hands() {
            let b = bind(&points, &Posed::rest(&rig).sweeps);
            let moved = RestJoints {
                positions: rig.rest_joints.positions.map(motion),
            };
            let moved = Posed::rest(&Rig::new(&moved, Some(rig.side)).unwrap());
            let want: Vec<Vec3> = points.iter().map(|p| motion(*p)).collect();
            let e = max_error(&rebuilt(&b, &moved, points.len()), &want);
            assert!(e < 1e-6, "{name}: moved rigidly, rebuilt to {e} m");
        }
    }

    /// Non-negative weights summing to 1 (measured: within 1.2e-7), the
    /// closest sweep's the largest (its weight is 1 before normalisation).
    #[test]
    fn weights_are_a_partition_of_unity_led_by_the_closest_sweep() {
        for (name, points, rig) in hands() {
            let posed = Posed::rest(&rig);
            let b = bind(&points, &posed.sweeps);
            for (v, p) in points.iter().enumerate() {
                let w = dense(&b, v);
                assert!(w.iter().all(|x| *x >= 0.0), "{name} {v}: {w:?}");
                let sum: f32 = w.iter().sum();
                assert!((sum - 1.0).abs() < 1e-6, "{name} {v}: Σ {w:?} = {sum}");
                let dist = posed.sweeps.each_ref().map(|s| bind_one(&s.table, *p).dist);
                let closest = (0..5).min_by(|&a, &c| dist[a].total_cmp(&dist[c])).unwrap();
                let most = w.iter().copied().fold(0.0, f32::max);
                assert!(
                    w[closest] >= most - 1e-6,
                    "{name} {v}: the closest sweep {closest} ({dist:?}) weighs {w:?}"
                );
                let primary = b.primary[v].index();
                assert_eq!(w[primary], most, "{name} {v}: primary {primary} of {w:?}");
            }
        }
    }

    /// Across the default hand's mesh edges under 2 mm (34 of them; the
    /// median edge is 5.4 mm) the weights differ by at most 0.4995: an edge
    /// of 1.9 mm over the ring–little web, where the little finger's margin
    /// narrows toward `OWN_FROM`, goes from (little 1) to (ring 0.5, little
    /// 0.5). The bound is that measured value with a small margin.
    #[test]
    fn weights_differ_little_across_short_edges() {
        let h = default_hand();
        let mesh = h.rest_mesh();
        let b = bind(&mesh.positions, &Posed::rest(h.rig()).sweeps);
        let p = &mesh.positions;
        let (mut worst, mut count) = (0.0f32, 0);
        for tri in mesh.indices.chunks_exact(3) {
            for k in 0..3 {
                let (a, c) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
                if (p[a] - p[c]).length() < 0.002 {
                    count += 1;
                    worst = worst.max(largest_difference(dense(&b, a), dense(&b, c)));
                }
            }
        }
        assert!(count > 20, "{count} short edges");
        assert!(
            worst < 0.52,
            "weights differ by {worst} across a short edge"
        );
    }

    /// A point moved along straight paths across the web between two
    /// fingers (200 samples, 0.11–0.12 mm apart, from one finger's axis to
    /// the next's, at a tenth to three tenths of the first phalanx, through
    /// the middle of the web and 5 mm to the palm and back sides): the
    /// weights change by at most 0.104 between neighbours (measured; the
    /// bound adds a small margin), and ten times finer sampling makes
    /// the steps about ten times smaller (measured 0.100–0.103 of them),
    /// as a continuous function does.
    #[test]
    fn weights_change_continuously_across_the_web() {
        use JointId::*;
        let h = default_hand();
        let rig = h.rig();
        let posed = Posed::rest(rig);
        let j = |id: JointId| rig.rest_joints.get(id);
        let z = rig.hand.z_axis();
        let jump = |from: Vec3, to: Vec3, n: usize| {
            let path: Vec<Vec3> = (0..n)
                .map(|i| from.lerp(to, i as f32 / (n - 1) as f32))
                .collect();
            let b = bind(&path, &posed.sweeps);
            (1..n)
                .map(|i| largest_difference(dense(&b, i - 1), dense(&b, i)))
                .fold(0.0, f32::max)
        };
        for (a, b) in [
            ((IndexMcp, IndexPip), (MiddleMcp, MiddlePip)),
            ((MiddleMcp, MiddlePip), (RingMcp, RingPip)),
            ((RingMcp, RingPip), (LittleMcp, LittlePip)),
        ] {
            for f in [0.1, 0.2, 0.3] {
                for side in [-0.005, 0.0, 0.005] {
                    let from = j(a.0).lerp(j(a.1), f) + z * side;
                    let to = j(b.0).lerp(j(b.1), f) + z * side;
                    let (coarse, fine) = (jump(from, to, 200), jump(from, to, 2000));
                    let what = format!("{a:?} to {b:?} at {f}, {side} m: {coarse}, finer {fine}");
                    assert!(coarse < 0.12, "{what}");
                    assert!(fine < 0.15 * coarse, "{what}");
                }
            }
        }
    }
}

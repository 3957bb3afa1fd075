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

use glam::{Mat3, Vec3};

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
}

impl Bindings {
    /// The bindings of vertex `v`.
    #[must_use]
    pub fn of(&self, v: usize) -> &[Binding] {
        &self.items[self.offsets[v] as usize..self.offsets[v + 1] as usize]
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
            t_own: t_mcp + OWN_FROM * (t_next - t_mcp),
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
                out.items.push(Binding {
                    sweep: k as u8,
                    at: c[k].at,
                    local: c[k].local,
                    weight: w[k] / sum,
                });
            }
            if w[k] > w[primary] {
                primary = k;
            }
        }
        out.primary.push(Digit::ALL[primary]);
        out.offsets.push(out.items.len() as u32);
    }
    out
}

/// Rebuilds every vertex from the posed sweeps by Eq. (1) and blends:
/// `V' = Σ wₖ (R(tₖ) localₖ + T(tₖ))`. Allocates nothing.
pub fn reconstruct(bindings: &Bindings, posed: &Posed, out: &mut [Vec3]) {
    let tables = [0, 1, 2, 3, 4].map(|k| &posed.sweeps[k].table);
    for (o, w) in out.iter_mut().zip(bindings.offsets.windows(2)) {
        let mut acc = glam::Vec3A::ZERO;
        for b in &bindings.items[w[0] as usize..w[1] as usize] {
            let p = tables[b.sweep as usize].point(b.at, b.local.into());
            acc += p * b.weight;
        }
        *o = acc.into();
    }
}

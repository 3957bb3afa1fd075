//! Contact between the thumb and the fingers judged on the skin, not on
//! spheres: each digit is the generalised cylinder its sweep makes, with
//! the radius its own skin has at rest, `R(s, θ)`. A vertex of the other
//! digit at `(s, θ, d)` in that digit's sweep frame is inside it by
//! `R(s, θ) − d`. Both skins give way to one interface halfway between
//! them: each vertex inside the other digit moves out (radially from that
//! digit's axis) by half its depth, plus [`CLEAR`], so the pads of a pinch
//! meet instead of both standing off the spheres' separating plane, and the
//! flesh stage gives the pressed volume back beside the patch.
//!
//! The thumb's contacts are the ones the skin can judge: pad against pad or
//! against a finger's side, where both maps are known. Neighbouring
//! fingers touch along their webs, where neither map is (the web's skin
//! belongs to both), so their contacts stay with the spheres' response.
//!
//! The palm's own skin (what the palm-control surface rebuilds, Eq. (2),
//! and no digit owns) is kept out of the thumb's map too, by all of its
//! depth: as the thumb opposes, its thenar skin folds over the palm, and
//! the two would pass through each other along the thenar crease. The
//! palm has no map of its own, so the thumb's skin does not give way.
//!
//! **Map.** `R(s, θ)` is tabulated at rest from the vertices the digit owns
//! (its largest weight, above one half; on a finger's metacarpal, where the
//! web is bound to both it and the thumb, [`BASE_OWN`]) from halfway along
//! a finger's metacarpal (the thumb's: a third of the way up) to the tip,
//! binned by `s` (the sweep's `t`, continued past the tip by the axial
//! offset over the sweep's length) and `θ`, and between them from the
//! triangles they span (laid out in `(s, θ)`; a bin's radius is where the
//! ray out from the axis meets the flat face), so that a mesh coarser than
//! the bins fills its map as a fine one does, with the faces the other
//! skin can cross rather than a surface bulging through the vertices; bins
//! no owned skin covers stay unknown, and a lookup there fades out.
//!
//! **Allowance.** Where the rest mesh already lies inside (or within the
//! soft zone of) another digit's map (the map's bins, the thenar against
//! the index's base), that depth is the map's, not a contact. It is
//! forgiven while the vertex stays where it was relative to that digit, and
//! fades as it slides away from there.
//!
//! Continuous in the pose: each stretch of a sweep between joints places a
//! point on its own (a point near a bent joint can lie in two stretches'
//! cross-sections), and their pushes are averaged with the pushes as
//! weights; unknown bins, the stretches' end planes, the allowance and the
//! push near the other digit's axis ([`CORE`]) all fade; the push is the
//! soft floor of folding. Allocates nothing per
//! update.

use glam::{Mat3, Vec3, Vec3A};

use crate::hand::model::skeleton::Digit;
use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::fold::soft_push_within;
use crate::hand::stages::sweep::{Sweep, SweepPoint, SweepTable};
use crate::hand::stages::{max_f, min_f, smoothstep};

/// Length of a map bin along the sweep, metres.
const BIN: f32 = 0.0015;

/// Map bins around the sweep.
const SECTORS: usize = 24;

/// Soft zone of the push, metres: skin clear of the interface by more than
/// this is not moved.
pub const SKIN_SOFT: f32 = 0.0005;

/// Soft zone (metres) of the thumb–finger push in the pass after the flesh
/// stage ([`SkinContact::apply_within`]). A soft floor pushes skin within
/// its zone a little each time it is applied; with the first pass's zone
/// the second left the WebXR hand's pinch pads 0.72 mm apart (0.46 now).
pub const SKIN_SOFT_AGAIN: f32 = 0.0001;

/// Rest overlap is forgiven within this distance (metres, along the skin)
/// of where the vertex was at rest relative to the other digit, and fades
/// out over as much again.
const STAY: f32 = 0.002;

/// Projection steps onto a sweep.
const STEPS: usize = 3;

/// How far (metres) each skin stops short of the interface, beyond the
/// soft floor's gap: the faces between the vertices stay apart too.
pub const CLEAR: f32 = 0.0002;

/// Within this fraction of the other digit's radius from its axis, a
/// point's push eases out (to none on the axis): its angle `θ` round the
/// axis, the radius looked up there and the way out all turn as fast as
/// `1 / d` with its move. Digits only get more than half a radius into
/// each other in poses past a hand's reach (a thumb drawn through a
/// finger's bone); the presets' contacts stay well short of it.
pub const CORE: f32 = 0.5;

/// A finger's map (and the skin it owns) starts this fraction of its
/// metacarpal short of its MCP: the thumb's proximal phalanx lies against
/// the index's metacarpal in a fist, and the response needs both skins
/// there.
const MAP_FROM: f32 = 0.5;

/// Before a finger's MCP ([`JUDGE_FROM`]) it owns only skin bound to it by
/// at least this weight: the web between it and the thumb belongs to both
/// sweeps, and a map that held it would push the thumb's own skin out of
/// its web.
const BASE_OWN: f32 = 0.7;

/// Fitting poses ([`SkinContact::depth_with_thumb`]) judges a finger's
/// contact with the thumb from this fraction of its metacarpal short of its
/// MCP on: the skin before it (the web and the palm's edge) folds against
/// the thumb in every opposition, which the response resolves, and is no
/// reason for a digit to stop closing.
const JUDGE_FROM: f32 = 0.15;

/// How far past its depth (in soft zones) rest overlap is forgiven, so
/// that the rest pose moves nothing.
const SLACK: f32 = 3.0;

/// A vertex farther than this (metres) from every capsule of a digit is
/// not placed on its map: the push is zero from `2 (GAP + SKIN_SOFT +
/// CLEAR)` = 1.7 mm clear of the skin on, and a capsule's chord strays
/// from the curved axis by less than the rest.
const REACH: f32 = 0.003;

/// Whether the skin contact, rather than the spheres' response, resolves
/// digits `a` and `b` (indices): the thumb against a finger.
pub(super) fn judged(a: usize, b: usize) -> bool {
    a != b && a < PALM && b < PALM && (a == 0 || b == 0)
}

/// The group of the palm's own skin (the vertices the palm-control surface
/// rebuilds, Eq. (2), that no digit owns): it has no map, and is pushed out
/// of the thumb's, where the thenar folds over the palm as the thumb
/// opposes.
const PALM: usize = 5;

/// How much of its depth inside digit `b`'s map group `a`'s skin takes:
/// half when both skins give way (the thumb and a finger), all of it for
/// the palm's skin against the thumb (no palm map gives way); `None` when
/// `a` is not judged against `b`.
fn share(a: usize, b: usize) -> Option<f32> {
    if judged(a, b) {
        Some(0.5)
    } else if a == PALM && b == Digit::Thumb.index() {
        Some(1.0)
    } else {
        None
    }
}

/// The sweep parameter `t` continued past the tip (`t = 1`) by the axial
/// offset `z` over the sweep's `length`.
fn extended(t: f32, z: f32, length: f32) -> f32 {
    if t >= 1.0 - 1e-6 && z > 0.0 {
        1.0 + z / length
    } else {
        t
    }
}

/// Adds the skin triangle with corners `(s, θ, d)` to the map bins of
/// `grid = (s0, s1, rows)` whose centres it covers (in `(s, θ)`, `θ`
/// unwrapped round the first corner): the face's distance from the axis
/// there (`s` unrolled to `length` metres), summed into `sum` and counted
/// in `count`. A triangle round the axis (past its tip) or reaching across
/// half a turn is left to its vertices.
fn raster(
    corners: [(f32, f32, f32); 3],
    grid: (f32, f32, usize),
    length: f32,
    sum: &mut [f32],
    count: &mut [f32],
) {
    use std::f32::consts::{PI, TAU};
    let (s0, s1, rows) = grid;
    let th0 = corners[0].1;
    // The face itself, in the sweep's cylinder unrolled to its rest
    // length: a bin's radius is where the ray out from the axis at its
    // `(s, θ)` meets the face's plane (a flat face between vertices lies
    // inside the circle through them; interpolating `d` would bulge it).
    let xyz = corners.map(|(sv, th, d)| {
        let th = th0 + (th - th0 + PI).rem_euclid(TAU) - PI;
        Vec3::new(d * th.cos(), d * th.sin(), sv * length)
    });
    let normal = (xyz[1] - xyz[0]).cross(xyz[2] - xyz[0]);
    let offset = normal.dot(xyz[0]);
    let p = corners.map(|(sv, th, d)| {
        let th = th0 + (th - th0 + PI).rem_euclid(TAU) - PI;
        (
            (sv - s0) / (s1 - s0) * (rows - 1) as f32,
            th / TAU * SECTORS as f32,
            d,
        )
    });
    let (ylo, yhi) = (
        p.iter().map(|c| c.0).fold(f32::INFINITY, f32::min),
        p.iter().map(|c| c.0).fold(f32::NEG_INFINITY, f32::max),
    );
    let (xlo, xhi) = (
        p.iter().map(|c| c.1).fold(f32::INFINITY, f32::min),
        p.iter().map(|c| c.1).fold(f32::NEG_INFINITY, f32::max),
    );
    if xhi - xlo > 0.5 * SECTORS as f32 || yhi - ylo > rows as f32 {
        return;
    }
    let det = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[2].0 - p[0].0) * (p[1].1 - p[0].1);
    if det.abs() < 1e-9 {
        return;
    }
    let (i0, i1) = (
        ylo.ceil().max(0.0) as usize,
        (yhi.floor().max(-1.0) + 1.0) as usize,
    );
    for i in i0..i1.min(rows) {
        let y = i as f32;
        for jx in (xlo.ceil() as i32)..=(xhi.floor() as i32) {
            let x = jx as f32;
            let a = ((p[1].0 - y) * (p[2].1 - x) - (p[2].0 - y) * (p[1].1 - x)) / det;
            let b = ((p[2].0 - y) * (p[0].1 - x) - (p[0].0 - y) * (p[2].1 - x)) / det;
            let c = 1.0 - a - b;
            if a < -1e-4 || b < -1e-4 || c < -1e-4 {
                continue;
            }
            let k = i * SECTORS + jx.rem_euclid(SECTORS as i32) as usize;
            let lerp = a * p[0].2 + b * p[1].2 + c * p[2].2;
            let th = x / SECTORS as f32 * TAU;
            let z = (s0 + (s1 - s0) * y / (rows - 1) as f32) * length;
            let towards = normal.x * th.cos() + normal.y * th.sin();
            let flat = (offset - normal.z * z) / towards;
            // Faces seen edge-on from the axis keep the interpolation.
            sum[k] += if towards.abs() > 1e-3 * normal.length() && flat > 0.0 {
                flat.min(lerp)
            } else {
                lerp
            };
            count[k] += 1.0;
        }
    }
}

/// One digit's rest radius `R(s, θ)` and its current capsules.
#[derive(Debug, Clone, PartialEq)]
struct Map {
    s0: f32,
    /// Where fitting starts judging this digit's contact ([`JUDGE_FROM`]).
    judge: f32,
    s1: f32,
    rows: usize,
    /// `rows × SECTORS` radii and whether each is known (1) or not (0).
    radius: Vec<f32>,
    known: Vec<f32>,
    /// The rest sweep's length, metres.
    length: f32,
    /// Capsules along the axis: `(t from, t to, radius)`.
    spans: Vec<(f32, f32, f32)>,
    /// Their current end points.
    ends: Vec<(Vec3, Vec3)>,
    /// A sphere around every capsule, [`REACH`] included: centre, squared
    /// radius.
    bound: (Vec3, f32),
    /// The same around each capsule.
    span_bounds: Vec<(Vec3, f32)>,
    /// The cross-sectional planes where each stretch starts and ends
    /// (point, the sweep's direction there).
    span_planes: Vec<[(Vec3, Vec3); 2]>,
}

/// Vertices in a chunk of a group: the chunk's bounding sphere culls the
/// maps' stretches its vertices cannot reach.
const CHUNK: usize = 32;

/// The Morton code of `p` within the box `(lo, size)`, 10 bits an axis.
fn morton(p: Vec3, lo: Vec3, size: Vec3) -> u32 {
    let q =
        ((p - lo) / size.max(Vec3::splat(1e-9)) * 1023.0).clamp(Vec3::ZERO, Vec3::splat(1023.0));
    let spread = |x: f32| {
        let mut v = x as u32;
        v = (v | (v << 16)) & 0x0300_00ff;
        v = (v | (v << 8)) & 0x0300_f00f;
        v = (v | (v << 4)) & 0x030c_30c3;
        (v | (v << 2)) & 0x0924_9249
    };
    spread(q.x) | (spread(q.y) << 1) | (spread(q.z) << 2)
}

/// Where a point is relative to a digit's sweep.
#[derive(Debug, Clone, Copy)]
struct Place {
    s: f32,
    theta: f32,
    d: f32,
    /// World direction out from the axis.
    out: Vec3,
    /// 1, fading to 0 as the point lies past either end plane of the
    /// stretch it was placed in (it belongs to the next one there).
    fade: f32,
}

impl Map {
    /// `(R, known)` at `(s, θ)`, bilinear, wrapping in `θ`.
    fn lookup(&self, s: f32, theta: f32) -> (f32, f32) {
        if s < self.s0 || s > self.s1 {
            return (0.0, 0.0);
        }
        let y = (s - self.s0) / (self.s1 - self.s0) * (self.rows - 1) as f32;
        let i = (y.floor() as usize).min(self.rows - 2);
        let fy = y - i as f32;
        let x = theta.rem_euclid(std::f32::consts::TAU) / std::f32::consts::TAU * SECTORS as f32;
        let j = (x.floor() as usize) % SECTORS;
        let fx = x - x.floor();
        let j1 = (j + 1) % SECTORS;
        let mut sum = 0.0;
        let mut w = 0.0;
        for (r, wr) in [(i, 1.0 - fy), (i + 1, fy)] {
            for (c, wc) in [(j, 1.0 - fx), (j1, fx)] {
                let k = r * SECTORS + c;
                let ww = wr * wc * self.known[k];
                sum += ww * self.radius[k];
                w += ww;
            }
        }
        if w <= 1e-6 {
            (0.0, 0.0)
        } else {
            (sum / w, w)
        }
    }

    /// Where `p` is relative to this digit's sweep `table` within capsule
    /// `k`'s stretch of it (starting from the closest point of its chord),
    /// or `None` when `p` is more than [`REACH`] clear of the capsule.
    /// Each stretch gives its own answer, continuous in `p`: where two
    /// stretches meet at a bent joint, a point can lie in both their
    /// cross-sections, and choosing one would jump.
    fn place_in(&self, table: &SweepTable, p: Vec3, k: usize) -> Option<Place> {
        let (a, b) = self.ends[k];
        let (t0, t1, r) = self.spans[k];
        let ab = b - a;
        let f = ((p - a).dot(ab) / max_f(ab.length_squared(), 1e-12)).clamp(0.0, 1.0);
        if (a + ab * f - p).length() - r > REACH {
            return None;
        }
        let (lo, hi) = (min_f(max_f(t0, self.s0), 1.0), min_f(t1, 1.0));
        let mut t = (t0 + (t1 - t0) * f).clamp(lo, hi);
        for _ in 0..STEPS {
            // Only the sweep's direction and origin: the frame's other
            // columns are needed once, at the end.
            let at = SweepPoint::at(t);
            let (axis, o) = (table.direction(at, Vec3A::Z), table.point(at, Vec3A::ZERO));
            t = (t + axis.dot(Vec3A::from(p) - o) / self.length).clamp(lo, hi);
        }
        let (m, o): (Mat3, Vec3) = table.frame(SweepPoint::at(t));
        let q = p - o;
        let (x, y, z) = (m.x_axis.dot(q), m.y_axis.dot(q), m.z_axis.dot(q));
        let d = (x * x + y * y).sqrt();
        if d < 1e-6 {
            return None;
        }
        // Past either end of the stretch (not past the tip, which the map
        // goes on to close), the point belongs to the next one: how far,
        // from the end planes themselves (continuous in `p`).
        let [(o0, z0), (o1, z1)] = self.span_planes[k];
        let mut past = max_f(-(p - o0).dot(z0), 0.0);
        if hi < 1.0 {
            past = max_f(past, (p - o1).dot(z1));
        }
        Some(Place {
            s: extended(t, z, self.length),
            theta: y.atan2(x),
            d,
            out: (m.x_axis * x + m.y_axis * y) / d,
            fade: 1.0 - smoothstep(past / BIN),
        })
    }

    /// The rest overlap forgiven at `pl` for a vertex that lay at
    /// `(s_rest, θ_rest)` at rest with `allow` of overlap there: all of it
    /// within [`STAY`] of that place, fading out over as much again.
    fn forgiven(&self, pl: &Place, s_rest: f32, th_rest: f32, allow: f32) -> f32 {
        if allow <= 0.0 {
            return 0.0;
        }
        let ds = (pl.s - s_rest) * self.length;
        let dth = (pl.theta - th_rest + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU)
            - std::f32::consts::PI;
        let slide = (ds * ds + (dth * pl.d).powi(2)).sqrt();
        allow * (1.0 - smoothstep((slide - STAY) / STAY))
    }

    /// Calls `each(place, R, known, depth)` for every stretch of this map,
    /// posed on `table`, that places `p` where the map is known at all:
    /// `depth` is how far `p` lies inside the skin there, the rest overlap
    /// of `rest = (s, θ, allowance)` forgiven. Only the stretches in
    /// `spans` (a bit each) are tried.
    fn depths(
        &self,
        table: &SweepTable,
        p: Vec3,
        rest: (f32, f32, f32),
        spans: u32,
        mut each: impl FnMut(&Place, f32, f32, f32),
    ) {
        if (p - self.bound.0).length_squared() > self.bound.1 {
            return;
        }
        let (s_rest, th_rest, allow) = rest;
        for (k, &(c, r2)) in self.span_bounds.iter().enumerate() {
            if spans & (1 << k) == 0 || (p - c).length_squared() > r2 {
                continue;
            }
            let Some(pl) = self.place_in(table, p, k) else {
                continue;
            };
            let (r, known) = self.lookup(pl.s, pl.theta);
            if known <= 0.0 {
                continue;
            }
            each(
                &pl,
                r,
                known,
                r - pl.d - self.forgiven(&pl, s_rest, th_rest, allow),
            );
        }
    }

    /// The stretches (a bit each) whose bounds meet the sphere `(c, r)`.
    fn spans_near(&self, (c, r): (Vec3, f32)) -> u32 {
        let near = |(o, r2): (Vec3, f32)| {
            let reach = r2.sqrt() + r;
            (c - o).length_squared() <= reach * reach
        };
        if !near(self.bound) {
            return 0;
        }
        self.span_bounds
            .iter()
            .enumerate()
            .filter(|&(_, &b)| near(b))
            .fold(0, |m, (j, _)| m | 1 << j)
    }

    fn move_to(&mut self, table: &SweepTable) {
        for (k, &(t0, t1, _)) in self.spans.iter().enumerate() {
            let end = |t: f32| {
                if t > 1.0 {
                    let (m, o) = table.frame(SweepPoint::at(1.0));
                    o + m.z_axis * ((t - 1.0) * self.length)
                } else {
                    table.frame(SweepPoint::at(t)).1
                }
            };
            self.ends[k] = (end(t0), end(t1));
            let plane = |t: f32| {
                let (m, o) = table.frame(SweepPoint::at(t));
                (o, m.z_axis)
            };
            let (lo, hi) = (t0.max(self.s0).min(1.0), t1.min(1.0));
            self.span_planes[k] = [plane(lo), plane(hi)];
        }
        for (k, (a, b)) in self.ends.iter().enumerate() {
            let r = 0.5 * (*b - *a).length() + self.spans[k].2 + REACH;
            self.span_bounds[k] = ((*a + *b) * 0.5, r * r);
        }
        let c = self.ends.iter().map(|(a, b)| *a + *b).sum::<Vec3>() / (2 * self.ends.len()) as f32;
        let r = self
            .ends
            .iter()
            .zip(&self.spans)
            .map(|((a, b), sp)| (*a - c).length().max((*b - c).length()) + sp.2)
            .fold(0.0f32, f32::max)
            + REACH;
        self.bound = (c, r * r);
    }
}

/// Skin-to-skin contact between the digits.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinContact {
    maps: Vec<Map>,
    /// The vertices each digit owns.
    owned: [Vec<u32>; 6],
    /// Each digit's owned vertex's `t` on its own sweep (in the order of
    /// `owned`; the palm's group, last, has no sweep of its own).
    own_s: Vec<f32>,
    /// For each owned vertex (in the order of `owned`, digit by digit) and
    /// each digit: where it was at rest relative to that digit `(s, θ)`
    /// and the depth forgiven there.
    rest: Vec<[(f32, f32, f32); 5]>,
    /// Scratch: the bounding sphere now (centre, radius) of each chunk of
    /// [`CHUNK`] vertices of `owned` (each group is in Morton order of its
    /// rest positions, so a chunk's vertices lie close together), group by
    /// group.
    chunk_bounds: Vec<(Vec3, f32)>,
    /// Scratch: each vertex's push.
    push: Vec<Vec3>,
    moved: u32,
}

impl SkinContact {
    /// The maps and allowances of a hand at rest, its skin `rest` with
    /// triangles `indices`; `palm`: the vertices the palm-control surface
    /// rebuilds.
    #[must_use]
    pub fn new(
        rest: &[Vec3],
        indices: &[u32],
        sweeps: &[Sweep; 5],
        bindings: &Bindings,
        palm: impl IntoIterator<Item = usize>,
    ) -> SkinContact {
        let n = rest.len();
        let mut owned: [Vec<u32>; 6] = Default::default();
        let mut own_s = Vec::new();
        let mut maps = Vec::with_capacity(5);
        for s in sweeps {
            let k = s.digit.index();
            let (c, m) = (s.joint_param(0), s.joint_param(1));
            let (s0, judge) = if s.digit == Digit::Thumb {
                (c + (m - c) / 3.0, c + (m - c) / 3.0)
            } else {
                (m - MAP_FROM * (m - c), m - JUDGE_FROM * (m - c))
            };
            let length = s.key_length();
            let mut samples = Vec::new();
            for v in 0..n {
                if bindings.primary[v] != s.digit {
                    continue;
                }
                let Some(b) = bindings.to(v, k) else {
                    continue;
                };
                if b.weight <= 0.5 || b.t() < s0 || (b.t() < judge && b.weight < BASE_OWN) {
                    continue;
                }
                owned[k].push(v as u32);
                own_s.push(b.t());
                let (theta, d) = b.polar();
                samples.push((extended(b.t(), b.local.z, length), theta, d));
            }
            let mut s1 = samples.iter().map(|x| x.0).fold(s0 + 1e-3, f32::max);
            let mut rows = (((s1 - s0) * length / BIN).ceil() as usize + 1).max(2);
            let mut sum = vec![0.0f32; rows * SECTORS];
            let mut count = vec![0.0f32; rows * SECTORS];
            for &(sv, theta, d) in &samples {
                let i = (((sv - s0) / (s1 - s0)) * (rows - 1) as f32).round() as usize;
                let x = theta.rem_euclid(std::f32::consts::TAU) / std::f32::consts::TAU;
                let j = ((x * SECTORS as f32).round() as usize) % SECTORS;
                sum[i.min(rows - 1) * SECTORS + j] += d;
                count[i.min(rows - 1) * SECTORS + j] += 1.0;
            }
            // Each owned vertex's place in `samples`.
            let mut sample_of = vec![u32::MAX; n];
            for (i, &v) in owned[k].iter().enumerate() {
                sample_of[v as usize] = i as u32;
            }
            // The skin between the vertices: each triangle the digit owns
            // whole, laid out in `(s, θ)`, gives the bin centres it covers
            // their `d` interpolated across it, so a mesh coarser than the
            // map leaves no holes in it.
            let (mut tri_sum, mut tri_count) =
                (vec![0.0f32; rows * SECTORS], vec![0.0f32; rows * SECTORS]);
            for tri in indices.chunks_exact(3) {
                let q = [0, 1, 2].map(|c| sample_of[tri[c] as usize]);
                if q.contains(&u32::MAX) {
                    continue;
                }
                raster(
                    q.map(|i| samples[i as usize]),
                    (s0, s1, rows),
                    length,
                    &mut tri_sum,
                    &mut tri_count,
                );
            }
            for b in 0..rows * SECTORS {
                if count[b] == 0.0 && tri_count[b] > 0.0 {
                    sum[b] = tri_sum[b];
                    count[b] = tri_count[b];
                }
            }
            let mut radius: Vec<f32> = sum
                .iter()
                .zip(&count)
                .map(|(s, c)| if *c > 0.0 { s / c } else { 0.0 })
                .collect();
            let mut known: Vec<f32> = count.iter().map(|c| f32::from(*c > 0.0)).collect();
            // Bins between known ones (the mesh is coarser than the map):
            // the mean of their known neighbours.
            let (r0, k0) = (radius.clone(), known.clone());
            for i in 0..rows {
                for j in 0..SECTORS {
                    if k0[i * SECTORS + j] > 0.0 {
                        continue;
                    }
                    let mut acc = (0.0, 0.0);
                    for (di, dj) in [(-1i32, 0i32), (1, 0), (0, -1), (0, 1)] {
                        let a = i as i32 + di;
                        if !(0..rows as i32).contains(&a) {
                            continue;
                        }
                        let b = (j as i32 + dj).rem_euclid(SECTORS as i32) as usize;
                        let q = a as usize * SECTORS + b;
                        if k0[q] > 0.0 {
                            acc = (acc.0 + r0[q], acc.1 + 1.0);
                        }
                    }
                    if acc.1 >= 2.0 {
                        radius[i * SECTORS + j] = acc.0 / acc.1;
                        known[i * SECTORS + j] = 1.0;
                    }
                }
            }
            // Closed past the tip: one more row of radius 0.
            s1 += (s1 - s0) / (rows - 1) as f32;
            rows += 1;
            radius.extend([0.0; SECTORS]);
            known.extend([1.0; SECTORS]);
            // Capsules: between the joints from the map's start, and the
            // tip's cap.
            let mut cuts = vec![s0];
            for j in 1..s.digit.joints().len() {
                let t = s.joint_param(j);
                if t > s0 + 1e-4 {
                    cuts.push(t);
                }
            }
            if s1 > 1.0 {
                cuts.push(s1);
            }
            let spans: Vec<(f32, f32, f32)> = cuts
                .windows(2)
                .map(|w| {
                    let r = samples
                        .iter()
                        .filter(|x| x.0 >= w[0] - 0.02 && x.0 <= w[1] + 0.02)
                        .map(|x| x.2)
                        .fold(0.0f32, f32::max);
                    (w[0], w[1], r)
                })
                .collect();
            // A digit has a stretch a joint and the tip's cap: a bit each.
            debug_assert!(spans.len() <= 32);
            let mut map = Map {
                s0,
                judge,
                s1,
                rows,
                radius,
                known,
                length,
                ends: vec![(Vec3::ZERO, Vec3::ZERO); spans.len()],
                bound: (Vec3::ZERO, 0.0),
                span_bounds: vec![(Vec3::ZERO, 0.0); spans.len()],
                span_planes: vec![[(Vec3::ZERO, Vec3::Z); 2]; spans.len()],
                spans,
            };
            map.move_to(&s.table);
            maps.push(map);
        }
        let mut mine = vec![false; n];
        for &v in owned[..PALM].iter().flatten() {
            mine[v as usize] = true;
        }
        for v in palm {
            if !mine[v] {
                owned[PALM].push(v as u32);
            }
        }
        // Each group in Morton order of its rest positions, cut into chunks
        // of neighbours (the skin a chunk covers stays small as the hand
        // bends).
        let lo = rest
            .iter()
            .copied()
            .fold(Vec3::splat(f32::INFINITY), Vec3::min);
        let hi = rest
            .iter()
            .copied()
            .fold(Vec3::splat(f32::NEG_INFINITY), Vec3::max);
        let key = |v: u32| morton(rest[v as usize], lo, hi - lo);
        let mut row0 = 0;
        for list in owned.iter_mut().take(PALM) {
            let mut pairs: Vec<(u32, f32)> = list
                .iter()
                .copied()
                .zip(own_s[row0..row0 + list.len()].iter().copied())
                .collect();
            pairs.sort_by_key(|&(v, _)| key(v));
            for (i, (v, t)) in pairs.into_iter().enumerate() {
                list[i] = v;
                own_s[row0 + i] = t;
            }
            row0 += list.len();
        }
        owned[PALM].sort_by_key(|&v| key(v));
        let chunk_count = owned.iter().map(|list| list.len().div_ceil(CHUNK)).sum();
        let mut rest_at = Vec::new();
        for (a, list) in owned.iter().enumerate() {
            for &v in list {
                let mut row = [(f32::NAN, 0.0, 0.0); 5];
                for (b, map) in maps.iter().enumerate() {
                    if share(a, b).is_none() {
                        continue;
                    }
                    // The deepest of the stretches it lies in.
                    for k in 0..map.spans.len() {
                        if let Some(pl) = map.place_in(&sweeps[b].table, rest[v as usize], k) {
                            let (r, known) = map.lookup(pl.s, pl.theta);
                            if known * pl.fade <= 0.0 {
                                continue;
                            }
                            let allow = (r - pl.d + SLACK * SKIN_SOFT).max(0.0);
                            if allow > row[b].2 || row[b].0.is_nan() {
                                row[b] = (pl.s, pl.theta, allow);
                            }
                        }
                    }
                }
                rest_at.push(row);
            }
        }
        SkinContact {
            maps,
            owned,
            own_s,
            rest: rest_at,
            chunk_bounds: vec![(Vec3::ZERO, 0.0); chunk_count],
            push: vec![Vec3::ZERO; n],
            moved: 0,
        }
    }

    /// The vertices `digit` owns: bound mainly to it (weight above one
    /// half, [`BASE_OWN`] before a finger's MCP) from halfway along a
    /// finger's metacarpal (the thumb's: a third of the way up) to the tip.
    #[must_use]
    pub fn owned(&self, digit: Digit) -> &[u32] {
        &self.owned[digit.index()]
    }

    /// How deep (metres) the skins of the thumb and finger `finger` lie
    /// in each other, judged on the skin as [`SkinContact::apply`] judges
    /// it (rest overlap forgiven): the deepest of either's `positions`
    /// inside the other's map, the finger's skin and map from
    /// [`JUDGE_FROM`] on, negative for the narrowest gap. `None` when no
    /// skin of either is within [`REACH`] of the other's capsules. For
    /// fitting poses, on the sweeps of `posed`.
    pub fn depth_with_thumb(
        &mut self,
        finger: Digit,
        posed: &Posed,
        positions: &[Vec3],
    ) -> Option<f32> {
        let (t, f) = (Digit::Thumb.index(), finger.index());
        if !judged(t, f) {
            return None;
        }
        let mut deepest = None::<f32>;
        for (a, b) in [(t, f), (f, t)] {
            let map = &mut self.maps[b];
            map.move_to(&posed.sweeps[b].table);
            let table = &posed.sweeps[b].table;
            let row0: usize = self.owned[..a].iter().map(Vec::len).sum();
            let judge_a = self.maps[a].judge;
            let map = &self.maps[b];
            for (i, &v) in self.owned[a].iter().enumerate() {
                if self.own_s[row0 + i] < judge_a {
                    continue;
                }
                let p = positions[v as usize];
                map.depths(
                    table,
                    p,
                    self.rest[row0 + i][b],
                    u32::MAX,
                    |pl, _, known, depth| {
                        if known >= 0.5 && pl.fade >= 0.5 && pl.s >= map.judge {
                            deepest = Some(deepest.map_or(depth, |x| x.max(depth)));
                        }
                    },
                );
            }
        }
        deepest
    }

    /// Each chunk's bounding sphere at `positions`.
    fn bound_chunks(&mut self, positions: &[Vec3]) {
        let chunks = self.owned.iter().flat_map(|list| list.chunks(CHUNK));
        for (vs, bound) in chunks.zip(&mut self.chunk_bounds) {
            // Vec3A: its min and max are single instructions in wasm.
            let (lo, hi) = vs.iter().map(|&v| Vec3A::from(positions[v as usize])).fold(
                (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                |(lo, hi), p| (lo.min(p), hi.max(p)),
            );
            let c = Vec3::from((lo + hi) * 0.5);
            let r2 = vs
                .iter()
                .map(|&v| (positions[v as usize] - c).length_squared())
                .fold(0.0f32, max_f);
            *bound = (c, r2.sqrt());
        }
    }

    /// Vertices the last [`SkinContact::apply`] moved.
    #[must_use]
    pub fn moved(&self) -> u32 {
        self.moved
    }

    /// Moves both skins of the thumb and each finger it touches to the
    /// interface between them. Allocates nothing.
    pub fn apply(&mut self, posed: &Posed, positions: &mut [Vec3]) {
        self.apply_within(posed, positions, SKIN_SOFT);
    }

    /// [`SkinContact::apply`] with a soft zone of `soft` metres between the
    /// thumb and the fingers (the palm's skin keeps [`SKIN_SOFT`]): the
    /// pass after the flesh stage uses [`SKIN_SOFT_AGAIN`], so that skins
    /// the first pass already parted are not pushed apart once more.
    pub fn apply_within(&mut self, posed: &Posed, positions: &mut [Vec3], soft: f32) {
        for (k, map) in self.maps.iter_mut().enumerate() {
            map.move_to(&posed.sweeps[k].table);
        }
        self.bound_chunks(positions);
        let mut moved = 0;
        let mut row0 = 0;
        let mut c0 = 0;
        for a in 0..self.owned.len() {
            for b in 0..PALM {
                let Some(part) = share(a, b) else {
                    continue;
                };
                let soft = if a == PALM { SKIN_SOFT } else { soft };
                let map = &self.maps[b];
                let table = &posed.sweeps[b].table;
                for (k, vs) in self.owned[a].chunks(CHUNK).enumerate() {
                    let spans = map.spans_near(self.chunk_bounds[c0 + k]);
                    if spans == 0 {
                        continue;
                    }
                    for (j, &v) in vs.iter().enumerate() {
                        let i = k * CHUNK + j;
                        // Each stretch's push, averaged with the pushes as
                        // weights (continuous where two stretches meet).
                        let (mut sum, mut weight) = (Vec3::ZERO, 0.0f32);
                        let p = positions[v as usize];
                        map.depths(
                            table,
                            p,
                            self.rest[row0 + i][b],
                            spans,
                            |pl, r, known, depth| {
                                // Out to halfway: its height over the interface is
                                // `−depth / 2`. Eased out where the map is not known,
                                // past the stretch's ends and near the axis (inside
                                // [`CORE`] of the radius), where `θ` and the way out
                                // swing round for the least move of the point.
                                let amount = soft_push_within(-part * depth - CLEAR, soft)
                                    * min_f(known, 1.0)
                                    * pl.fade
                                    * smoothstep(pl.d / (CORE * r));
                                if amount > 0.0 {
                                    let w = amount * amount;
                                    sum += pl.out * (amount * w);
                                    weight += w;
                                }
                            },
                        );
                        if weight > 0.0 {
                            self.push[v as usize] += sum / weight;
                        }
                    }
                }
            }
            row0 += self.owned[a].len();
            c0 += self.owned[a].len().div_ceil(CHUNK);
        }
        for owned in &self.owned {
            for &v in owned {
                let q = &mut self.push[v as usize];
                if *q != Vec3::ZERO {
                    positions[v as usize] += *q;
                    *q = Vec3::ZERO;
                    moved += 1;
                }
            }
        }
        self.moved = moved;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::{Hand, Side};

    fn contact_of(h: &Hand) -> SkinContact {
        let rest = &h.rest_mesh().positions;
        let palm = h.palm().vertex_indices();
        SkinContact::new(rest, h.indices(), h.sweeps(), h.bindings(), palm)
    }

    /// How far (metres) the rest radius `map` tabulates where `p` lies is
    /// from `p`'s own distance to the axis (`table`: the map's sweep), the
    /// least over the stretches that place it where the map is known;
    /// `None` where none does.
    fn map_error(map: &Map, table: &SweepTable, p: Vec3) -> Option<f32> {
        (0..map.spans.len())
            .filter_map(|s| map.place_in(table, p, s))
            .filter(|pl| pl.fade >= 0.5)
            .map(|pl| (map.lookup(pl.s, pl.theta), pl.d))
            .filter(|((_, known), _)| *known >= 0.5)
            .map(|((r, _), d)| (r - d).abs())
            .reduce(f32::min)
    }

    /// Each digit's map gives its own skin back at rest: the radius it
    /// tabulates where each of its vertices lies is that vertex's distance
    /// from the axis (four in five are placed where the map is known;
    /// half of those within 0.1 mm, nine in ten within
    /// 0.8 mm: the bins average a few vertices each).
    #[test]
    fn a_digits_map_holds_its_own_rest_skin() {
        for side in [Side::Right, Side::Left] {
            let h = Hand::default_hand(side, 3000).unwrap();
            let rest = &h.rest_mesh().positions;
            let c = contact_of(&h);
            for (k, map) in c.maps.iter().enumerate() {
                let table = &h.sweeps()[k].table;
                let mut err: Vec<f32> = c.owned[k]
                    .iter()
                    .filter_map(|&v| map_error(map, table, rest[v as usize]))
                    .collect();
                assert!(
                    err.len() * 5 >= c.owned[k].len() * 4,
                    "{side:?} digit {k}: {} of {} placed",
                    err.len(),
                    c.owned[k].len()
                );
                err.sort_by(f32::total_cmp);
                let q = |f: f32| err[((err.len() - 1) as f32 * f) as usize];
                assert!(
                    q(0.5) < 1e-4 && q(0.9) < 8e-4,
                    "{side:?} digit {k}: median {} m, 90% {} m",
                    q(0.5),
                    q(0.9)
                );
            }
        }
    }

    /// On a mesh much coarser than the map (the WebXR hand: 1,360
    /// vertices, a few millimetres apart) the map is known between the
    /// vertices too, from the triangles they span: measured, 0.84–0.91 of
    /// each map's bins where the digit's skin goes all round it (from its
    /// [`JUDGE_FROM`] on; from its vertices and their neighbours alone,
    /// 0.10–0.22). It holds the faces themselves, not a surface bulging
    /// through the vertices: at each owned triangle's centre the median
    /// error is 0.05–0.08 mm (interpolating `d` across the triangles gave
    /// 0.24–0.54 mm, the faces' sagitta), and 0.11–0.14 mm at the
    /// vertices (their bins blend with the faces' around them).
    #[test]
    fn a_coarse_meshs_map_is_known_between_its_vertices() {
        let h = Hand::from_glb(include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/fixtures/webxr-generic-hand-right.glb"
        )))
        .unwrap();
        let rest = &h.rest_mesh().positions;
        let c = contact_of(&h);
        for (k, map) in c.maps.iter().enumerate() {
            let table = &h.sweeps()[k].table;
            let row_s = |i: usize| map.s0 + (map.s1 - map.s0) * i as f32 / (map.rows - 1) as f32;
            let round: Vec<f32> = (0..map.rows)
                .filter(|&i| row_s(i) >= map.judge)
                .flat_map(|i| map.known[i * SECTORS..(i + 1) * SECTORS].iter().copied())
                .collect();
            let known = round.iter().sum::<f32>() / round.len() as f32;
            let mut err: Vec<f32> = c.owned[k]
                .iter()
                .filter_map(|&v| map_error(map, table, rest[v as usize]))
                .collect();
            err.sort_by(f32::total_cmp);
            // The faces between them: each owned triangle's centroid.
            let mine: std::collections::HashSet<u32> = c.owned[k].iter().copied().collect();
            let mut face: Vec<f32> = h
                .indices()
                .chunks_exact(3)
                .filter(|t| t.iter().all(|v| mine.contains(v)))
                .filter_map(|t| {
                    let centre = t.iter().map(|&v| rest[v as usize]).sum::<Vec3>() / 3.0;
                    map_error(map, table, centre)
                })
                .collect();
            face.sort_by(f32::total_cmp);
            let (at_v, at_f) = (err[err.len() / 2], face[face.len() / 2]);
            println!(
                "digit {k}: {known:.2} of the bins known, median error {at_v} m at the vertices, {at_f} m at the faces' centres"
            );
            assert!(known >= 0.75, "digit {k}: {known} of the map known");
            assert!(at_v < 2e-4, "digit {k}: median {at_v} m at the vertices");
            assert!(at_f < 1.5e-4, "digit {k}: median {at_f} m at the faces");
        }
    }

    /// At rest nothing is pushed: every overlap the rest mesh has with
    /// another digit's map is forgiven.
    #[test]
    fn the_rest_pose_moves_nothing() {
        let mut h = Hand::default_hand(Side::Right, 3000).unwrap();
        h.set_preset("rest").unwrap();
        h.update();
        let rest = h.rest_mesh().positions.clone();
        let mut c = contact_of(&h);
        let mut p = rest.clone();
        c.apply(h.posed(), &mut p);
        assert_eq!(c.moved(), 0);
        assert_eq!(p, rest);
    }
}

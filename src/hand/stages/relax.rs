//! Smoothing out crumpled skin (not in the paper).
//!
//! Where the stages before this one leave the skin crumpled, its triangles
//! cross each other: blended skin between two sweeps that turn apart (the
//! thumb's web as the thumb opposes: skin bound to the thumb slides over
//! the web's), rows of a crease piled up on a fold plane, a bulge pushed
//! against the next piece. A crumple shows as a sharp fold between two
//! triangles that were nearly flat at rest: skin bends smoothly, a pleat
//! folds back on itself.
//!
//! **Crumple.** An edge whose two triangles' normals turn apart so that
//! their dot product falls below [`TURN_FROM`] (or below its rest value,
//! where that is lower: a sharp edge of the model) is crumpled, smoothly
//! from 0 to 1 over [`TURN_SPAN`] more; an edge of a sliver counts for less
//! ([`SLIVER`]: its normal turns round for the least move). A vertex takes
//! the most of its edges', and the weight spreads over [`RINGS`] rings
//! around it (falling by [`SPREAD`] a ring, a max filter, so it does not
//! depend on the order of the vertices), so the correction has no edge.
//!
//! **Correction.** The crumpled skin is rebuilt the way delta mush rebuilds
//! a skinned mesh (Mancewicz et al. 2014, *Delta Mush: smoothing
//! deformations while preserving detail*): the posed skin smoothed over
//! about [`REACH`] of the mesh (as many Laplacian steps as that takes at
//! its mean edge, whatever its resolution) has no crumples; the detail the
//! same smoothing takes off the rest skin, carried by the vertex's sweep
//! frame, is added back. A vertex moves that way by its crumple weight,
//! along the skin and out but never in (its rest normal, carried by its
//! sweep frame, says which way is out), and never more than [`THIN`] of its
//! distance nearer its sweep's axis: smoothing shrinks what it smooths,
//! and a twisted phalanx would lose its girth. At rest nothing is crumpled
//! and nothing moves; the weights, the smoothing and the frames are
//! continuous in the pose.
//!
//! Only the crumpled skin and the rings the smoothing reads around it are
//! smoothed, so the cost follows the crumples, not the mesh. Allocates
//! nothing per update.

use glam::{Vec3, Vec3A};

use crate::geom::weld::WeldedMesh;

use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::sweep::SweepPoint;
use crate::hand::stages::{max_f, min_f, smoothstep};

/// Dot product of an edge's two triangle normals where its crumple weight
/// starts to rise (a fold of about 72°).
pub const TURN_FROM: f32 = 0.3;

/// How far below where it starts the dot product falls for a weight of 1
/// (to a fold of about 107° from a flat edge).
pub const TURN_SPAN: f32 = 0.6;

/// A triangle whose height over its longest side is less than this
/// fraction of the mesh's mean edge (a sliver, or one squeezed flat) has
/// a normal that a small move turns round: its edges count for less, down
/// to nothing for a degenerate one.
pub const SLIVER: f32 = 0.2;

/// Rings of vertices the crumple weight spreads over.
pub const RINGS: usize = 2;

/// The weight a ring keeps of the ring inside it.
pub const SPREAD: f32 = 0.6;

/// How far (metres along the mesh) the smoothing reaches: about the
/// width of a crumple.
pub const REACH: f32 = 0.005;

/// The most Laplacian steps the smoothing takes: a mesh finer than
/// `REACH / √MAX_STEPS` (1.8 mm) an edge is smoothed over less than
/// [`REACH`]. The steps, and the rings the region spans, grow as the
/// square of the resolution: at 32 the 116k-vertex default hand's fist
/// spent 50 of its 70 ms here. At 8, 30 ms, and fewer pairs left at fist,
/// victory, pinch and the grasp (29k vertices: 343 against 369; 116k:
/// 2,666 against 3,027; 4 steps: 365 and 2,689). The 7.5k default and the
/// WebXR hands take 3 steps or fewer either way.
pub const MAX_STEPS: usize = 8;

/// The most of its distance from its sweep's axis the smoothing takes off
/// a vertex: a pleat standing out comes in a little, a twisted digit does
/// not thin.
pub const THIN: f32 = 0.1;

/// An edge between two triangles, and where its crumple weight starts.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    a: u32,
    b: u32,
    left: u32,
    right: u32,
    from: f32,
}

/// The crumple smoothing of one hand.
#[derive(Debug, Clone, PartialEq)]
pub struct Relax {
    /// Triangles over welded vertices.
    tris: Vec<[u32; 3]>,
    edges: Vec<Edge>,
    /// A triangle's height (metres, over its longest side) below which its
    /// normal counts for less.
    low: f32,
    /// Welded neighbours of each vertex: `nbr[nbr_start[v]..nbr_start[v + 1]]`.
    nbr_start: Vec<u32>,
    nbr: Vec<u32>,
    /// The vertices that are not their own welded representative, with it.
    copies: Vec<(u32, u32)>,
    /// Each welded vertex's sweep, where on it, and the detail the
    /// smoothing takes off it at rest, in that sweep's frame.
    frame: Vec<(u8, SweepPoint)>,
    detail: Vec<Vec3A>,
    /// Each welded vertex's rest normal, in the same frame.
    normal_at: Vec<Vec3A>,
    steps: usize,
    // Scratch.
    /// Each vertex's crumple weight, spread (zero outside the region).
    spread: Vec<f32>,
    before: Vec<f32>,
    normal: Vec<Vec3A>,
    /// Vertices the smoothing updates (the crumpled ones and `RINGS +
    /// steps` rings around them), and a mark per vertex.
    region: Vec<u32>,
    /// Where each ring of `region` ends (ring 0: the crumpled vertices).
    ring_end: Vec<usize>,
    mark: Vec<bool>,
    smooth: Vec<Vec3>,
    prev: Vec<Vec3>,
}

impl Relax {
    /// Prepares the smoothing for a rest mesh (`welded`: its triangles and
    /// neighbours over welded vertices; `canon`: each vertex's welded
    /// representative).
    #[must_use]
    pub fn new(rest: &[Vec3], welded: WeldedMesh, canon: &[u32], bindings: &Bindings) -> Relax {
        let n = rest.len();
        let WeldedMesh {
            tris,
            nbr_start,
            nbr,
            mean_edge,
        } = welded;
        // A Laplacian step spreads a vertex over about one edge; `k` steps
        // over about √k edges.
        let edge = mean_edge.unwrap_or(REACH);
        let steps = ((REACH / edge.max(1e-6)).powi(2).round() as usize).clamp(1, MAX_STEPS);
        let frame: Vec<(u8, SweepPoint)> = (0..n)
            .map(|v| {
                let k = bindings.primary[v].index();
                let at = bindings.to(v, k).map_or(SweepPoint::new(0, 0.0), |b| b.at);
                (k as u8, at)
            })
            .collect();
        // Edges with two triangles, each triangle's side of it.
        let mut sides: std::collections::HashMap<(u32, u32), Vec<u32>> = Default::default();
        for (i, t) in tris.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                sides
                    .entry((a.min(b), a.max(b)))
                    .or_default()
                    .push(i as u32);
            }
        }
        let areas: Vec<Vec3A> = tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| Vec3A::from(rest[v as usize]));
                (b - a).cross(c - a)
            })
            .collect();
        let mut edges: Vec<Edge> = sides
            .into_iter()
            .filter(|(_, f)| f.len() == 2)
            .map(|((a, b), f)| Edge {
                a,
                b,
                left: f[0],
                right: f[1],
                from: TURN_FROM.min(
                    areas[f[0] as usize]
                        .normalize_or_zero()
                        .dot(areas[f[1] as usize].normalize_or_zero()),
                ),
            })
            .collect();
        // In triangle order, so that the scan reads the normals in turn
        // (nothing depends on the order: see `apply`).
        edges.sort_unstable_by_key(|e| (e.left.min(e.right), e.a, e.b));
        let mut out = Relax {
            low: SLIVER * edge,
            normal: vec![Vec3A::ZERO; tris.len()],
            edges,
            tris,
            nbr_start,
            nbr,
            copies: (0..n as u32)
                .filter(|&v| canon[v as usize] != v)
                .map(|v| (v, canon[v as usize]))
                .collect(),
            frame,
            detail: vec![Vec3A::ZERO; n],
            normal_at: vec![Vec3A::ZERO; n],
            steps,
            spread: vec![0.0; n],
            before: vec![0.0; n],
            region: Vec::with_capacity(n),
            ring_end: Vec::with_capacity(RINGS + steps + 1),
            mark: vec![false; n],
            smooth: vec![Vec3::ZERO; n],
            prev: vec![Vec3::ZERO; n],
        };
        // The detail at rest: every welded vertex, smoothed over the whole
        // mesh (the region of an update reads the same rings).
        out.region.clear();
        for (v, &c) in canon.iter().enumerate() {
            if c as usize == v && out.nbr_start[v + 1] > out.nbr_start[v] {
                out.region.push(v as u32);
                out.mark[v] = true;
            }
        }
        out.smooth_region(rest, None);
        for i in 0..out.region.len() {
            let v = out.region[i] as usize;
            out.detail[v] = Vec3A::from(rest[v] - out.smooth[v]);
            out.mark[v] = false;
        }
        out.region.clear();
        for (t, area) in out.tris.iter().zip(&areas) {
            for &v in t {
                out.normal_at[v as usize] += *area;
            }
        }
        for nrm in &mut out.normal_at {
            *nrm = nrm.normalize_or_zero();
        }
        out
    }

    /// The rest details and normals go into the sweep frames at rest. Call
    /// once with the rest pose after [`Relax::new`].
    pub fn bind(&mut self, rest_pose: &Posed) {
        for v in 0..self.detail.len() {
            let (k, at) = self.frame[v];
            let m = rest_pose.sweeps[k as usize].table.frame(at).0;
            self.detail[v] = Vec3A::from(m.transpose() * Vec3::from(self.detail[v]));
            self.normal_at[v] = Vec3A::from(m.transpose() * Vec3::from(self.normal_at[v]));
        }
    }

    /// Smooths `self.steps` Laplacian steps over `self.region` (the rest of
    /// the mesh held), from `p` into `self.smooth`. With `keep`, the region
    /// was built ring by ring (`self.ring_end`) and only the smoothed
    /// values of its rings up to `keep` are wanted: step `j` of `S` updates
    /// the rings up to `keep + S − j` alone, all those values read, and
    /// they come out the same as smoothing the whole region would make
    /// them (a step reads one ring further out).
    fn smooth_region(&mut self, p: &[Vec3], keep: Option<usize>) {
        for &v in &self.region {
            self.smooth[v as usize] = p[v as usize];
        }
        let all = self.region.len();
        // Neighbours outside the region are read from `p`.
        for j in 1..=self.steps {
            let (read, write) = keep.map_or((all, all), |k| {
                let r = k + self.steps - j;
                (self.ring_end[r + 1], self.ring_end[r])
            });
            for &v in &self.region[..read] {
                self.prev[v as usize] = self.smooth[v as usize];
            }
            for &v in &self.region[..write] {
                let v = v as usize;
                let (a, b) = (self.nbr_start[v] as usize, self.nbr_start[v + 1] as usize);
                let mut sum = Vec3::ZERO;
                for &u in &self.nbr[a..b] {
                    let u = u as usize;
                    sum += if self.mark[u] { self.prev[u] } else { p[u] };
                }
                self.smooth[v] = 0.5 * self.prev[v] + 0.5 * sum / (b - a) as f32;
            }
        }
    }

    /// Smooths the crumpled skin of `positions` (see the module docs).
    /// Allocates nothing.
    pub fn apply(&mut self, posed: &Posed, positions: &mut [Vec3]) {
        // Each triangle's area vector (twice its area long); the heights only
        // for the edges that fold.
        for (n, t) in self.normal.iter_mut().zip(&self.tris) {
            let (a, b, c) = (
                Vec3A::from(positions[t[0] as usize]),
                Vec3A::from(positions[t[1] as usize]),
                Vec3A::from(positions[t[2] as usize]),
            );
            *n = (b - a).cross(c - a);
        }
        let height = |t: u32, n: Vec3A| {
            let [a, b, c] = self.tris[t as usize].map(|v| Vec3A::from(positions[v as usize]));
            let longest = max_f(
                max_f((b - a).length_squared(), (c - b).length_squared()),
                (a - c).length_squared(),
            );
            n.length() / max_f(longest.sqrt(), 1e-12)
        };
        // The crumpled vertices start the region.
        self.region.clear();
        for e in &self.edges {
            let (l, r) = (self.normal[e.left as usize], self.normal[e.right as usize]);
            // Most edges are far from folding: told from the squares,
            // without a square root.
            let dot = l.dot(r);
            let squares = l.length_squared() * r.length_squared();
            if squares <= 0.0 || (dot >= 0.0 && dot * dot >= e.from * e.from.abs() * squares) {
                continue;
            }
            let lengths = squares.sqrt();
            if dot >= e.from * lengths {
                continue;
            }
            let trust = smoothstep(min_f(height(e.left, l), height(e.right, r)) / self.low);
            let w = smoothstep((e.from - dot / lengths) / TURN_SPAN) * trust;
            if w > 0.0 {
                for v in [e.a, e.b] {
                    let v = v as usize;
                    if !self.mark[v] {
                        self.mark[v] = true;
                        self.region.push(v as u32);
                    }
                    self.spread[v] = max_f(self.spread[v], w);
                }
            }
        }
        if self.region.is_empty() {
            return;
        }
        // The rings around that the weight spreads over and the smoothing
        // reads.
        let mut ring = 0..self.region.len();
        self.ring_end.clear();
        self.ring_end.push(self.region.len());
        for _ in 0..RINGS + self.steps {
            let end = self.region.len();
            for i in ring.clone() {
                let v = self.region[i] as usize;
                let (a, b) = (self.nbr_start[v] as usize, self.nbr_start[v + 1] as usize);
                for j in a..b {
                    let u = self.nbr[j] as usize;
                    if !self.mark[u] {
                        self.mark[u] = true;
                        self.region.push(u as u32);
                    }
                }
            }
            ring = end..self.region.len();
            self.ring_end.push(self.region.len());
        }
        // The weight spread: `SPREAD` to the power of the distance in rings
        // times the weight, the most over the crumpled vertices within
        // `RINGS` (a max filter, each ring read from the one before: the
        // result does not depend on the order of the vertices).
        // Only the rings within `RINGS` take any; they read one ring
        // further out.
        let (read, write) = (self.ring_end[RINGS + 1], self.ring_end[RINGS]);
        for _ in 0..RINGS {
            for &v in &self.region[..read] {
                self.before[v as usize] = self.spread[v as usize];
            }
            for &v in &self.region[..write] {
                let v = v as usize;
                let (a, b) = (self.nbr_start[v] as usize, self.nbr_start[v + 1] as usize);
                let near = self.nbr[a..b]
                    .iter()
                    .filter(|&&u| self.mark[u as usize])
                    .map(|&u| self.before[u as usize])
                    .fold(0.0f32, max_f);
                self.spread[v] = max_f(self.before[v], SPREAD * near);
            }
        }
        self.smooth_region(positions, Some(RINGS));
        for &v in &self.region {
            let v = v as usize;
            let w = self.spread[v];
            self.mark[v] = false;
            self.spread[v] = 0.0;
            if w <= 0.0 {
                continue;
            }
            // The vertex's sweep frame carries its rest detail and normal.
            let (k, at) = self.frame[v];
            let (m, o) = posed.sweeps[k as usize].table.frame(at);
            let target = self.smooth[v] + m * Vec3::from(self.detail[v]);
            // Along the skin and out, never in: smoothing shrinks what it
            // smooths, and a twisted phalanx would lose its girth.
            let out = (m * Vec3::from(self.normal_at[v])).normalize_or_zero();
            let d = target - positions[v];
            let moved = positions[v] + (d - out * min_f(out.dot(d), 0.0)) * w;
            // Nor much nearer the sweep's axis: where the rest normal leans
            // along the digit (its base, a joint's flare), moving along the
            // skin can still take a twisted digit in.
            let (was, now) = (
                m.transpose() * (positions[v] - o),
                m.transpose() * (moved - o),
            );
            let (r0, r1) = (
                was.truncate().length() * (1.0 - THIN),
                now.truncate().length(),
            );
            positions[v] = if r1 < r0 && r1 > 1e-9 {
                moved + m * (Vec3::new(now.x, now.y, 0.0) * (r0 / r1 - 1.0))
            } else {
                moved
            };
        }
        // Welded copies follow their representative.
        for &(v, c) in &self.copies {
            positions[v as usize] = positions[c as usize];
        }
    }
}

//! Deformation-quality metrics: how much a method keeps a hand's volume and
//! shape, computed the same way for the sweeps and the LBS and DQS
//! baselines (`docs/quality.md`, `npm run evaluate`).
//!
//! - **Volume ratio**, posed over rest, of closed regions. A region is a
//!   set of skin triangles chosen once, at rest, by the binding: a finger
//!   segment holds the triangles whose three vertices are bound mainly to
//!   that digit with a sweep parameter `t` between two of its joints (P1:
//!   MCP → PIP, P2: PIP → DIP, P3: DIP → the tip; the thumb's P1: MCP → IP,
//!   P2: IP → tip); the palm is the rest of the hand (palm and back, from
//!   the wrist to the knuckles, with the thumb's metacarpal); `hand` is the
//!   whole skin.
//!   Each open boundary loop of a region is closed by a fan of triangles to
//!   the loop's centroid, and the volume of the closed polyhedron is summed
//!   by the divergence theorem (signed tetrahedra). The same triangles and
//!   caps are used at rest and posed, so a ratio of 1 means the region kept
//!   its volume exactly; a rigid motion of the hand keeps every ratio 1.
//! - **Palm crush**: how much thinner the flesh between a finger's
//!   metacarpal axis and the palmar skin just short of its MCP joint gets
//!   than at rest (the thinnest over the four fingers; palm vertices within
//!   10 mm of the metacarpal's line, 5 to 20 mm short of the MCP).
//! - **Contact**: the signed gap between two regions of the skin (a pinch's
//!   pads) and between each digit and a held object ([`contact`]).
//! - **Self-intersections**: pairs of skin triangles that cross
//!   ([`intersect`], exact).
//! - **Edge stretch**: the largest and smallest ratio of an edge's length
//!   posed over rest.
//! - **Twist**: a phalanx turned about its own axis
//!   ([`Hand::update_twisted`]); the smallest cross-section radius (mean
//!   distance of the skin to the bone's axis, in 2 mm slices around the
//!   joint) relative to rest: linear blend skinning collapses there (the
//!   "candy wrapper").

pub mod contact;
pub mod intersect;

use glam::{DVec3, Vec3};

use crate::geom::weld::boundary_loops;
use crate::geom::Frame;
use crate::hand::model::skeleton::{BONE_COUNT, BONE_START};
use crate::hand::{Digit, Hand};

/// A closed region of the skin (see the module docs).
#[derive(Debug, Clone)]
pub struct Region {
    /// `index.P1`, `thumb.P2`, `palm`, …
    pub name: String,
    /// Its triangles (vertex indices into the mesh).
    tris: Vec<[u32; 3]>,
    /// Its boundary loops: directed boundary edges of each.
    loops: Vec<Vec<(u32, u32)>>,
}

impl Region {
    /// The enclosed volume for these positions, m³.
    #[must_use]
    pub fn volume(&self, p: &[Vec3]) -> f64 {
        let at = |i: u32| p[i as usize].as_dvec3();
        let tet = |a: DVec3, b: DVec3, c: DVec3| a.dot(b.cross(c)) / 6.0;
        let mut v = 0.0;
        for t in &self.tris {
            v += tet(at(t[0]), at(t[1]), at(t[2]));
        }
        for lp in &self.loops {
            let c = lp.iter().map(|(a, _)| at(*a)).sum::<DVec3>() / lp.len() as f64;
            for &(a, b) in lp {
                // The cap runs against the region's own boundary edge.
                v += tet(c, at(b), at(a));
            }
        }
        v
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Number of boundary loops closed by caps.
    #[must_use]
    pub fn loop_count(&self) -> usize {
        self.loops.len()
    }
}

/// The closed regions of one hand, chosen at rest.
#[derive(Debug, Clone)]
pub struct Regions {
    /// Finger and thumb segments, then the palm, then the whole hand.
    pub regions: Vec<Region>,
    rest_volumes: Vec<f64>,
}

/// Segment names and the joint index range (into [`Digit::joints`]) each
/// spans, per digit.
fn segments(d: Digit) -> &'static [(&'static str, usize)] {
    match d {
        Digit::Thumb => &[("P1", 1), ("P2", 2)],
        _ => &[("P1", 1), ("P2", 2), ("P3", 3)],
    }
}

impl Regions {
    /// The regions of `hand`, from its rest mesh and binding.
    #[must_use]
    pub fn new(hand: &Hand) -> Regions {
        let rest = &hand.rest_mesh().positions;
        let canon = intersect::weld(rest);
        let n = rest.len();
        let b = hand.bindings();
        // Label every vertex with its region, through the weld so seams
        // (split UVs) do not open a region.
        let mut label: Vec<Option<usize>> = vec![None; n];
        let mut names = Vec::new();
        for d in Digit::ALL {
            let s = &hand.sweeps()[d.index()];
            let last = d.joints().len() - 1;
            for &(seg, k) in segments(d) {
                let id = names.len();
                names.push(format!("{}.{seg}", d.name()));
                let lo = s.joint_param(k);
                let hi = if k + 1 >= last {
                    f32::INFINITY
                } else {
                    s.joint_param(k + 1)
                };
                for v in 0..n {
                    if b.primary[v] != d {
                        continue;
                    }
                    let Some(item) = b.to(v, d.index()) else {
                        continue;
                    };
                    if item.t() >= lo && item.t() < hi {
                        label[v] = Some(id);
                    }
                }
            }
        }
        let palm_id = names.len();
        names.push("palm".to_string());
        for l in &mut label {
            l.get_or_insert(palm_id);
        }
        let label_of = |v: u32| label[canon[v as usize] as usize].or(label[v as usize]);
        // A vertex takes the label of its weld representative.
        let mut regions: Vec<Region> = names
            .into_iter()
            .map(|name| Region {
                name,
                tris: Vec::new(),
                loops: Vec::new(),
            })
            .collect();
        for t in hand.indices().chunks_exact(3) {
            let l = [label_of(t[0]), label_of(t[1]), label_of(t[2])];
            if let Some(r) = l[0] {
                if l[1] == Some(r) && l[2] == Some(r) {
                    regions[r].tris.push([t[0], t[1], t[2]]);
                }
            }
        }
        regions.push(Region {
            name: "hand".to_string(),
            tris: hand
                .indices()
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
            loops: Vec::new(),
        });
        for r in &mut regions {
            r.loops = boundary_loops(&r.tris, &canon);
        }
        let rest_volumes = regions.iter().map(|r| r.volume(rest)).collect();
        Regions {
            regions,
            rest_volumes,
        }
    }

    /// Volume ratio, posed over rest, of every region for these positions.
    #[must_use]
    pub fn ratios(&self, p: &[Vec3]) -> Vec<f64> {
        self.regions
            .iter()
            .zip(&self.rest_volumes)
            .map(|(r, v0)| r.volume(p) / v0)
            .collect()
    }

    /// The rest volumes, m³.
    #[must_use]
    pub fn rest_volumes(&self) -> &[f64] {
        &self.rest_volumes
    }
}

/// The metacarpal–skin flesh of the palm (see the module docs).
#[derive(Debug, Clone)]
pub struct PalmFlesh {
    /// (finger 0–3, vertex) pairs measured.
    near: Vec<(usize, usize)>,
    rest: f32,
}

impl PalmFlesh {
    /// The measured vertices of `hand`, and their rest depth.
    #[must_use]
    pub fn new(hand: &Hand) -> PalmFlesh {
        let rest = &hand.rest_mesh().positions;
        let z = hand.rig().hand.z_axis();
        let j = hand.rig().rest_joints;
        let mut near = Vec::new();
        for (k, d) in Digit::FINGERS.into_iter().enumerate() {
            let (c, m) = (d.joints()[0], d.joints()[1]);
            let (a, b) = (j.get(c), j.get(m));
            let axis = (b - a).normalize();
            for v in hand.palm().vertex_indices() {
                let s = (rest[v] - b).dot(axis);
                let off = rest[v] - b - axis * s;
                let lateral = (off - z * off.dot(z)).length();
                if s < -0.005 && s > -0.02 && lateral < 0.01 {
                    near.push((k, v));
                }
            }
        }
        let mut me = PalmFlesh { near, rest: 0.0 };
        me.rest = me.depth(rest, &hand.rig().rest_frames);
        me
    }

    /// The thinnest flesh, metres, for these positions and bone frames.
    #[must_use]
    pub fn depth(&self, p: &[Vec3], frames: &[Frame; BONE_COUNT]) -> f32 {
        self.near
            .iter()
            .map(|&(k, v)| {
                let f = frames[BONE_START[k + 1]];
                let local = f.to_local(p[v]);
                (local.x * local.x + local.z * local.z).sqrt()
            })
            .fold(f32::INFINITY, f32::min)
    }

    /// How much thinner than at rest, metres (0 when not thinner).
    #[must_use]
    pub fn crush(&self, p: &[Vec3], frames: &[Frame; BONE_COUNT]) -> f32 {
        (self.rest - self.depth(p, frames)).max(0.0)
    }

    /// The rest depth, metres.
    #[must_use]
    pub fn rest_depth(&self) -> f32 {
        self.rest
    }
}

/// Edge length ratios, posed over rest: the largest, the 99th percentile
/// and the smallest (edges through the weld map, each once; edges shorter
/// than a third of the median at rest, slivers whose ratio means little,
/// are left out).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Largest ratio.
    pub max: f32,
    /// 99th percentile.
    pub p99: f32,
    /// Smallest ratio.
    pub min: f32,
}

/// See [`Stretch`].
#[must_use]
pub fn edge_stretch(rest: &[Vec3], posed: &[Vec3], indices: &[u32]) -> Stretch {
    let canon = intersect::weld(rest);
    let mut seen = std::collections::HashSet::new();
    let mut edges = Vec::new();
    for t in indices.chunks_exact(3) {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let key = (canon[a].min(canon[b]), canon[a].max(canon[b]));
            if seen.insert(key) {
                edges.push((a, b, (rest[a] - rest[b]).length()));
            }
        }
    }
    let mut lengths: Vec<f32> = edges.iter().map(|e| e.2).collect();
    lengths.sort_by(f32::total_cmp);
    let floor = lengths.get(lengths.len() / 2).copied().unwrap_or(0.0) / 3.0;
    let mut ratios: Vec<f32> = edges
        .iter()
        .filter(|e| e.2 >= floor.max(1e-7))
        .map(|&(a, b, l0)| (posed[a] - posed[b]).length() / l0)
        .collect();
    ratios.sort_by(f32::total_cmp);
    let at = |q: f32| {
        ratios
            .get(((ratios.len() as f32 - 1.0) * q) as usize)
            .copied()
            .unwrap_or(1.0)
    };
    Stretch {
        max: at(1.0),
        p99: at(0.99),
        min: at(0.0),
    }
}

/// The two twist tests: (name, bone turned).
#[must_use]
pub fn twist_tests() -> [(&'static str, usize); 2] {
    [
        // The thumb's proximal phalanx, turned at the MCP.
        ("thumb", BONE_START[Digit::Thumb.index()] + 1),
        // The index finger's proximal phalanx at the MCP: a limb twisted at
        // its root, as a forearm at the wrist.
        ("index (wrist-like)", BONE_START[Digit::Index.index()] + 1),
    ]
}

/// Slices of the skin around a joint for the twist test.
#[derive(Debug, Clone)]
pub struct TwistGauge {
    bone: usize,
    /// Per slice, its vertices.
    slices: Vec<Vec<usize>>,
    rest: Vec<f32>,
}

/// Width of a twist-test slice along the bone, metres.
const SLICE: f32 = 0.002;

impl TwistGauge {
    /// The slices of `hand` around the start of `bone`: its digit's skin
    /// from 40 % of the parent bone before the joint to 40 % of `bone`
    /// after it.
    #[must_use]
    pub fn new(hand: &Hand, bone: usize) -> TwistGauge {
        let rig = hand.rig();
        let spec = rig.bones[bone];
        let parent = rig.bones[bone - 1].length;
        let frame = rig.rest_frames[bone];
        let rest = &hand.rest_mesh().positions;
        let (from, to) = (-0.4 * parent, 0.4 * spec.length);
        let count = ((to - from) / SLICE).ceil() as usize;
        let mut slices = vec![Vec::new(); count];
        for (v, p) in rest.iter().enumerate() {
            if hand.bindings().primary[v] != spec.digit {
                continue;
            }
            let s = frame.to_local(*p).y;
            if s >= from && s < to {
                slices[((s - from) / SLICE) as usize].push(v);
            }
        }
        slices.retain(|s| s.len() >= 6);
        let mut g = TwistGauge {
            bone,
            slices,
            rest: Vec::new(),
        };
        g.rest = g.radii(rest, &rig.rest_frames[bone]);
        g
    }

    fn radii(&self, p: &[Vec3], frame: &Frame) -> Vec<f32> {
        self.slices
            .iter()
            .map(|s| {
                s.iter()
                    .map(|&v| {
                        let l = frame.to_local(p[v]);
                        (l.x * l.x + l.z * l.z).sqrt()
                    })
                    .sum::<f32>()
                    / s.len() as f32
            })
            .collect()
    }

    /// The smallest slice radius relative to rest, for positions posed with
    /// `frames` (the bone's axis is taken from them).
    #[must_use]
    pub fn ratio(&self, p: &[Vec3], frames: &[Frame; BONE_COUNT]) -> f32 {
        self.radii(p, &frames[self.bone])
            .iter()
            .zip(&self.rest)
            .map(|(a, b)| a / b)
            .fold(f32::INFINITY, f32::min)
    }

    /// Number of slices measured.
    #[must_use]
    pub fn slice_count(&self) -> usize {
        self.slices.len()
    }
}

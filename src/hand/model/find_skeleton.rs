//! The simplified skeleton determined from the hand mesh itself, as the
//! paper does (its Figure 1(b)), for meshes that come without a rig: a
//! scan, an OBJ or STL file, an unskinned glTF.
//!
//! **Surface graph.** Vertices are welded by position (a file may split
//! them at seams, an STL repeats them per triangle), and the mesh's edges
//! make a graph whose shortest paths measure distances along the skin
//! (geodesics, a little long where edges zigzag). Its largest connected
//! piece is the hand; a second one nearly as large is refused (two hands).
//!
//! **Extremities.** From the vertex nearest the skin's centre, the farthest
//! vertex is an extremity; every vertex whose detour through it is short
//! (`D₀(u) + D_e(u) ≤ D₀(e) + δ`) belongs to its branch, and the farthest
//! vertex outside every branch found so far is the next extremity. Six are
//! taken: the five digit tips and the wrist's end, which is the one whose
//! cross-section a short way in is widest (a finger's is narrow).
//!
//! **Digits.** Seen from the wrist's end, the digits' bases fan out in
//! one plane; the thumb sits at the end of the fan with the larger gap to
//! its neighbour, and the fingers follow it in order. Nothing here depends
//! on the side: the mesh and its mirror image are fitted alike, and the
//! side is decided from the joints (the thumb and curled fingers lie on the
//! palm's side; [`crate::hand::model::skeleton::Rig::new`]).
//!
//! **Centrelines.** The level sets of the geodesic distance from a tip are
//! rings round the digit; the centre of the circle that fits each (the
//! centroid of a whole ring, and still the axis where a hole leaves only an
//! arc) traces the digit's axis, the ring's mean radius its thickness.
//! Where a ring grows 1.4 times as wide as the digit, it has reached the palm:
//! that is the digit's base.
//!
//! **Joints.** The joints lie along the centreline, continued straight past
//! the base in the proximal phalanx's direction, at the spacing of a
//! standard digit (the bones of the WebXR generic hand, the skin past the
//! tip joint and where the web lies on the proximal phalanx) scaled to the
//! digit: the fingers share one scale (their tip-to-base lengths against
//! the standard's, averaged), the thumb has its own. The wrist is the
//! centre of the hand's cross-section a standard metacarpal's length short
//! of the middle MCP (or short of the mesh's end); the finger metacarpals'
//! bases lie a standard distance up the hand from it, spread out toward
//! their MCPs; the thumb's lies a metacarpal's length from its MCP on along
//! its proximal phalanx (the MCP straight at rest, as in a flat hand: a
//! thumb whose MCP is bent at rest would keep that bend through every
//! pose).
//!
//! **Accuracy.** On the WebXR generic hand and the default hand (stripped of
//! their rigs; also mirrored, turned, moved, in millimetres and
//! centimetres) every MCP, PIP, DIP, IP and tip joint is within 4.6 mm of
//! the rig's, the wrist and metacarpal bases within 10 mm
//! (`tests/find_skeleton.rs`). Most of what is left is where a rig puts its
//! tip joint: the default hand 3 mm inside the fingertip, the WebXR hand
//! 10–12 mm; the standard digit puts it between.

use glam::Vec3;

use crate::geom::weld::boundary_loops;
use crate::hand::error::HandError;
use crate::hand::model::mesh::Mesh;
use crate::hand::model::skeleton::{Digit, JointId, RestJoints, JOINT_COUNT};

/// The mesh's surface as a graph of welded vertices.
#[derive(Debug, Clone)]
struct Surface {
    /// Welded vertices' positions.
    points: Vec<Vec3>,
    /// Triangles on welded vertices (degenerate ones dropped).
    triangles: Vec<[u32; 3]>,
    /// Adjacency (CSR): neighbours of `v` are `adj[start[v]..start[v + 1]]`.
    start: Vec<u32>,
    adj: Vec<(u32, f32)>,
}

impl Surface {
    /// Welds `mesh`'s vertices (within a millionth of its size) and links
    /// those of its triangles. `mesh` has passed [`Mesh::validate`].
    fn new(mesh: &Mesh) -> Result<Surface, HandError> {
        use std::collections::HashMap;
        let (positions, indices) = (&mesh.positions, &mesh.indices);
        let (lo, hi) = mesh.bounds();
        let cell = ((hi - lo).length() * 1e-6).max(f32::MIN_POSITIVE);
        let mut ids: HashMap<(i64, i64, i64), u32> = HashMap::new();
        let mut points = Vec::new();
        let weld: Vec<u32> = positions
            .iter()
            .map(|p| {
                let q = ((*p - lo) / cell).round();
                *ids.entry((q.x as i64, q.y as i64, q.z as i64))
                    .or_insert_with(|| {
                        points.push(*p);
                        (points.len() - 1) as u32
                    })
            })
            .collect();
        let mut triangles = Vec::with_capacity(indices.len() / 3);
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(indices.len() * 2);
        for t in indices.chunks_exact(3) {
            let w = [
                weld[t[0] as usize],
                weld[t[1] as usize],
                weld[t[2] as usize],
            ];
            if w[0] == w[1] || w[1] == w[2] || w[0] == w[2] {
                continue;
            }
            triangles.push(w);
            for (a, b) in [(w[0], w[1]), (w[1], w[2]), (w[2], w[0])] {
                edges.push((a, b));
                edges.push((b, a));
            }
        }
        if triangles.is_empty() {
            return Err(HandError::NotAHand(
                "every triangle of the mesh is degenerate".into(),
            ));
        }
        // Each hole in the skin (an open wrist, a gap in a scan) is capped,
        // for distances, by a vertex at its centre joined to its border, so
        // that going round the hole is no longer than going across it.
        let same: Vec<u32> = (0..points.len() as u32).collect();
        for rim in boundary_loops(&triangles, &same) {
            let mut rim: Vec<u32> = rim.into_iter().map(|(a, _)| a).collect();
            rim.sort_unstable();
            rim.dedup();
            if rim.len() < 3 {
                continue;
            }
            let c = points.len() as u32;
            points.push(rim.iter().map(|&v| points[v as usize]).sum::<Vec3>() / rim.len() as f32);
            for v in rim {
                edges.push((v, c));
                edges.push((c, v));
            }
        }
        edges.sort_unstable();
        edges.dedup();
        let n = points.len();
        let mut start = vec![0u32; n + 1];
        for &(a, _) in &edges {
            start[a as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let adj = edges
            .iter()
            .map(|&(a, b)| (b, (points[a as usize] - points[b as usize]).length()))
            .collect();
        Ok(Surface {
            points,
            triangles,
            start,
            adj,
        })
    }

    /// The centre (weighted by length) of the cross-section of the surface
    /// by the plane through `at` normal to `normal`, counting only the
    /// curve within `radius` of `at`; `None` where the plane misses it.
    fn section_centre(&self, at: Vec3, normal: Vec3, radius: f32) -> Option<Vec3> {
        let (mut sum, mut total) = (Vec3::ZERO, 0.0f32);
        for t in &self.triangles {
            let p = t.map(|v| self.points[v as usize]);
            if let Some([a, b]) = crossing(p, p.map(|q| (q - at).dot(normal))) {
                let mid = (a + b) * 0.5;
                if (mid - at).length() <= radius {
                    let len = (b - a).length();
                    sum += mid * len;
                    total += len;
                }
            }
        }
        (total > 0.0).then(|| sum / total)
    }

    fn neighbours(&self, v: u32) -> &[(u32, f32)] {
        &self.adj[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }

    /// Connected pieces, largest first: each a list of welded vertices.
    fn pieces(&self) -> Vec<Vec<u32>> {
        let n = self.points.len();
        let mut seen = vec![false; n];
        let mut used = vec![false; n];
        for t in &self.triangles {
            for &v in t {
                used[v as usize] = true;
            }
        }
        let mut out = Vec::new();
        for s in 0..n {
            if seen[s] || !used[s] {
                continue;
            }
            let mut piece = vec![s as u32];
            seen[s] = true;
            let mut i = 0;
            while i < piece.len() {
                let v = piece[i];
                i += 1;
                for &(u, _) in self.neighbours(v) {
                    if !seen[u as usize] {
                        seen[u as usize] = true;
                        piece.push(u);
                    }
                }
            }
            out.push(piece);
        }
        out.sort_by_key(|p| std::cmp::Reverse(p.len()));
        out
    }

    /// Distances along the surface from `source` (infinite where it does
    /// not reach).
    fn geodesic(&self, source: u32) -> Vec<f32> {
        use std::collections::BinaryHeap;
        let mut dist = vec![f32::INFINITY; self.points.len()];
        let mut heap = BinaryHeap::new();
        dist[source as usize] = 0.0;
        // Non-negative floats order as their bits do.
        heap.push(std::cmp::Reverse((0u32, source)));
        while let Some(std::cmp::Reverse((bits, v))) = heap.pop() {
            let d = f32::from_bits(bits);
            if d > dist[v as usize] {
                continue;
            }
            for &(u, w) in self.neighbours(v) {
                let nd = d + w;
                if nd < dist[u as usize] {
                    dist[u as usize] = nd;
                    heap.push(std::cmp::Reverse((nd.to_bits(), u)));
                }
            }
        }
        dist
    }

    /// The level sets of `dist` at `levels` (ascending, evenly spaced from
    /// `levels.0` by `levels.1`, `levels.2` of them), each as its centre
    /// (weighted by length), mean distance of the curve from that centre,
    /// and total length. A level no triangle crosses has length 0.
    fn rings(&self, dist: &[f32], levels: (f32, f32, usize)) -> Vec<Ring> {
        let (l0, step, count) = levels;
        let mut segs: Vec<Vec<(Vec3, f32)>> = vec![Vec::new(); count];
        for t in &self.triangles {
            let d = t.map(|v| dist[v as usize]);
            if d.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let (lo, hi) = (d[0].min(d[1]).min(d[2]), d[0].max(d[1]).max(d[2]));
            let k0 = ((lo - l0) / step).ceil().max(0.0) as usize;
            let k1 = (((hi - l0) / step).floor() + 1.0).max(0.0) as usize;
            let p = t.map(|v| self.points[v as usize]);
            for (k, seg) in segs.iter_mut().enumerate().take(k1).skip(k0) {
                let l = l0 + step * k as f32;
                if let Some([a, b]) = crossing(p, d.map(|x| x - l)) {
                    seg.push(((a + b) * 0.5, (b - a).length()));
                }
            }
        }
        segs.iter()
            .enumerate()
            .map(|(k, seg)| {
                let level = l0 + step * k as f32;
                let len: f32 = seg.iter().map(|(_, w)| w).sum();
                if len <= 0.0 {
                    return Ring {
                        level,
                        centre: Vec3::ZERO,
                        radius: 0.0,
                        length: 0.0,
                    };
                }
                let centroid = seg.iter().map(|(p, w)| *p * *w).sum::<Vec3>() / len;
                let centre = circle_centre(seg, centroid);
                let radius = seg
                    .iter()
                    .map(|(p, w)| (*p - centre).length() * w)
                    .sum::<f32>()
                    / len;
                Ring {
                    level,
                    centre,
                    radius,
                    length: len,
                }
            })
            .collect()
    }
}

/// Where the zero set of a function linear over the triangle `p` (`h`: its
/// values at the corners) crosses it: the segment's ends, or `None`.
fn crossing(p: [Vec3; 3], h: [f32; 3]) -> Option<[Vec3; 2]> {
    let mut ends = [Vec3::ZERO; 2];
    let mut m = 0;
    for (a, b) in [(0, 1), (1, 2), (2, 0)] {
        if (h[a] < 0.0) != (h[b] < 0.0) && m < 2 {
            ends[m] = p[a] + (p[b] - p[a]) * (h[a] / (h[a] - h[b]));
            m += 1;
        }
    }
    (m == 2).then_some(ends)
}

/// The centre of the circle that best fits a curve (its pieces' midpoints
/// and lengths, `centroid` their mean) in its own plane: the centroid of a
/// closed ring round a digit, and still the digit's axis where a hole in
/// the skin leaves only an arc. The centroid where the fit fails.
fn circle_centre(seg: &[(Vec3, f32)], centroid: Vec3) -> Vec3 {
    let mut cov = glam::Mat3::ZERO;
    for (p, w) in seg {
        let q = *p - centroid;
        cov += glam::Mat3::from_cols(q * (q.x * w), q * (q.y * w), q * (q.z * w));
    }
    let (_, axes) = eigen(cov);
    let (e1, e2) = (axes[2], axes[1]);
    // Kåsa's fit: x² + y² + D x + E y + F = 0, least squares.
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (p, w) in seg {
        let q = *p - centroid;
        let (x, y, w) = (f64::from(q.dot(e1)), f64::from(q.dot(e2)), f64::from(*w));
        let row = [x, y, 1.0];
        let rhs = -(x * x + y * y);
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += w * row[i] * row[j];
            }
            r[i] += w * row[i] * rhs;
        }
    }
    let m = glam::DMat3::from_cols_array_2d(&m);
    if m.determinant().abs() < 1e-30 {
        return centroid;
    }
    let sol = m.inverse() * glam::DVec3::from_array(r);
    let (dx, ey) = (sol.x, sol.y);
    let centre = centroid + e1 * (-0.5 * dx) as f32 + e2 * (-0.5 * ey) as f32;
    if centre.is_finite() {
        centre
    } else {
        centroid
    }
}

/// One level set of a geodesic distance: its level, centre (weighted by
/// length), mean distance from that centre and length.
#[derive(Debug, Clone, Copy)]
struct Ring {
    level: f32,
    centre: Vec3,
    radius: f32,
    length: f32,
}

/// The (up to) six extremities of a hand's surface `piece` (welded
/// vertices), traced, and the geodesic distance from the vertex nearest
/// the piece's centroid, from which they are found.
fn extremities(s: &Surface, piece: &[u32]) -> (Vec<DigitTrace>, Vec<f32>) {
    let centroid = piece.iter().map(|&v| s.points[v as usize]).sum::<Vec3>() / piece.len() as f32;
    let c = *piece
        .iter()
        .min_by(|&&a, &&b| {
            (s.points[a as usize] - centroid)
                .length_squared()
                .total_cmp(&(s.points[b as usize] - centroid).length_squared())
        })
        .unwrap();
    let d0 = s.geodesic(c);
    let mut claimed = vec![false; s.points.len()];
    let mut traces = Vec::new();
    for _ in 0..6 {
        let Some(&e) = piece
            .iter()
            .filter(|&&v| !claimed[v as usize])
            .max_by(|&&a, &&b| d0[a as usize].total_cmp(&d0[b as usize]))
        else {
            break;
        };
        let t = trace(s, e, s.geodesic(e), d0[e as usize]);
        // A wide end (the wrist's, cut flat) claims the breadth of its
        // cut, so that its far rim is not taken for another end.
        let delta = (0.25 * d0[e as usize]).max(2.5 * t.radius);
        for &v in piece {
            if d0[v as usize] + t.dist[v as usize] <= d0[e as usize] + delta {
                claimed[v as usize] = true;
            }
        }
        traces.push(t);
    }
    (traces, d0)
}

/// Eigenvalues (ascending) and unit eigenvectors of a symmetric 3×3 matrix
/// (Jacobi rotations).
fn eigen(m: glam::Mat3) -> ([f32; 3], [Vec3; 3]) {
    let mut a = [
        [m.x_axis.x as f64, m.y_axis.x as f64, m.z_axis.x as f64],
        [m.x_axis.y as f64, m.y_axis.y as f64, m.z_axis.y as f64],
        [m.x_axis.z as f64, m.y_axis.z as f64, m.z_axis.z as f64],
    ];
    let mut v = [[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off < 1e-15 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = order.map(|i| a[i][i] as f32);
    let vecs = order.map(|i| Vec3::new(v[0][i] as f32, v[1][i] as f32, v[2][i] as f32).normalize());
    (vals, vecs)
}

/// A digit found on the surface: its tip (welded vertex), the geodesic
/// distance from it, its rings out to its base, and its thickness.
#[derive(Debug, Clone)]
struct DigitTrace {
    tip: u32,
    dist: Vec<f32>,
    rings: Vec<Ring>,
    /// The index in `rings` of the base (where the ring outgrows the digit).
    base: usize,
    radius: f32,
}

/// Ring spacing, as a fraction of the tip's distance from the centre.
const STEP: f32 = 0.01;

/// A ring this many times a digit's thickness has reached the palm.
const WIDER: f32 = 1.4;

/// The rings from `tip` (`dist`: the geodesic distance from it; `reach`: its
/// distance from the skin's centre), the digit's thickness (the median ring
/// radius from a tenth to three tenths of `reach`) and its base (the first
/// ring past a fifth of `reach` that is [`WIDER`] times as wide).
fn trace(s: &Surface, tip: u32, dist: Vec<f32>, reach: f32) -> DigitTrace {
    let step = STEP * reach;
    let count = (1.2 / STEP) as usize;
    let rings = s.rings(&dist, (step, step, count));
    // Ring `k` lies at `(k + 1) STEP` of the reach; the bounds below are
    // taken half a step off those levels, so that rounding never decides
    // whether a ring is in (it did: the fitted joints jumped by a
    // millimetre for a change of the mesh of 3.5e-8 m).
    let half = 0.5 * STEP * reach;
    let mut thick: Vec<f32> = rings
        .iter()
        .filter(|r| {
            r.level >= 0.1 * reach - half && r.level <= 0.3 * reach + half && r.length > 0.0
        })
        .map(|r| r.radius)
        .collect();
    thick.sort_by(f32::total_cmp);
    let radius = thick.get(thick.len() / 2).copied().unwrap_or(0.0);
    let base = rings
        .iter()
        .position(|r| r.level > 0.2 * reach + half && r.radius > WIDER * radius)
        .unwrap_or(rings.len() - 1);
    DigitTrace {
        tip,
        dist,
        rings,
        base,
        radius,
    }
}

/// The factor that brings a hand mesh to metres: 1, 0.01 or 0.001 for one
/// measured in metres, centimetres or millimetres (the one that makes its
/// bounding box's diagonal nearest a hand's, about 0.25 m); a mesh that
/// none of those makes hand-sized (its diagonal 0.08–0.8 m: a model
/// normalised to unit size, say) is scaled to that diagonal.
#[must_use]
pub(crate) fn to_metres(mesh: &Mesh) -> f32 {
    const HAND: f32 = 0.25;
    let (lo, hi) = mesh.bounds();
    let size = (hi - lo).length();
    if !size.is_finite() || size <= 0.0 {
        return 1.0;
    }
    let unit = [1.0f32, 0.01, 0.001]
        .into_iter()
        .min_by(|a, b| {
            (size * a / HAND)
                .ln()
                .abs()
                .total_cmp(&(size * b / HAND).ln().abs())
        })
        .unwrap_or(1.0);
    if (0.08..=0.8).contains(&(size * unit)) {
        unit
    } else {
        HAND / size
    }
}

/// The standard digit, tip to base (millimetres; only the proportions
/// count): the bones from the tip joint down to the metacarpal (the WebXR
/// generic hand's joint spacing, see the crate's anatomy notes), and how
/// far along the proximal phalanx (from its base) the skin leaves the
/// palm.
struct Standard {
    bones: &'static [f32],
    web: f32,
}

/// The standard skin past a digit's tip joint, millimetres (the default
/// hand's rig puts the joint 3 mm inside the tip, the WebXR hand's
/// 10–12 mm).
const PAD: f32 = 7.5;

impl Standard {
    /// The bones from the tip joint to the MCP (all but the metacarpal).
    fn to_mcp(&self) -> &'static [f32] {
        &self.bones[..self.bones.len() - 1]
    }
}

fn standard(d: Digit) -> Standard {
    let (bones, web): (&'static [f32], f32) = match d {
        Digit::Thumb => (&[14.9, 33.8, 32.5], 0.91),
        Digit::Index => (&[11.6, 24.3, 45.3, 60.8], 0.62),
        Digit::Middle => (&[12.2, 27.5, 46.9, 62.7], 0.62),
        Digit::Ring => (&[11.9, 26.6, 42.9, 58.5], 0.62),
        Digit::Little => (&[11.9, 20.3, 34.6, 41.8], 0.62),
    };
    Standard { bones, web }
}

/// The standard hand's wrist to its middle MCP, and to the finger
/// metacarpals' bases along the hand (millimetres); how far out to the
/// side the bases are, as a fraction of the MCPs'.
const WRIST_TO_MIDDLE_MCP: f32 = 92.0;
const WRIST_TO_CMC: f32 = 31.0;
const CMC_SPREAD: f32 = 0.62;

/// The point at arc length `s` along `line` (a polyline), continued
/// straight past its end along `beyond`.
fn along(line: &[Vec3], s: f32, beyond: Vec3) -> Vec3 {
    let mut acc = 0.0;
    for w in line.windows(2) {
        let l = (w[1] - w[0]).length();
        if acc + l >= s && l > 0.0 {
            return w[0] + (w[1] - w[0]) * ((s - acc) / l);
        }
        acc += l;
    }
    *line.last().unwrap() + beyond * (s - acc)
}

/// The 25 joint centres of the hand `mesh` is (any placement, metres; it
/// has passed [`Mesh::validate`]), found from its surface alone. Fails with
/// [`HandError::NotAHand`] saying why when the surface is not one hand.
pub(crate) fn find_joints(mesh: &Mesh) -> Result<RestJoints, HandError> {
    let s = Surface::new(mesh)?;
    let pieces = s.pieces();
    let piece = &pieces[0];
    if let Some(second) = pieces.get(1) {
        if second.len() * 3 > piece.len() {
            return Err(HandError::NotAHand(format!(
                "it is in separate pieces of similar size ({} and {} vertices): one hand at a time",
                piece.len(),
                second.len()
            )));
        }
    }
    let (mut traces, d0) = extremities(&s, piece);
    if traces.len() < 6 {
        return Err(HandError::NotAHand(format!(
            "its surface has {} ends, and a hand has six (five digits and the wrist)",
            traces.len()
        )));
    }
    let wi = (0..traces.len())
        .max_by(|&a, &b| traces[a].radius.total_cmp(&traces[b].radius))
        .unwrap();
    let wrist_trace = traces.remove(wi);
    for t in &traces {
        let arc = t.rings[t.base].level;
        if t.radius <= 0.0 || t.radius > 0.6 * wrist_trace.radius || arc < 3.0 * t.radius {
            return Err(HandError::NotAHand(format!(
                "of its six ends, five must be digits (long and thin beside the wrist's end); \
                 one is {:.0} % as thick as the widest and {:.1} times as long as it is thick",
                100.0 * t.radius / wrist_trace.radius.max(f32::MIN_POSITIVE),
                arc / t.radius.max(f32::MIN_POSITIVE)
            )));
        }
    }
    // The wrist's end: the skin near that extremity.
    let reach_w = 0.2 * d0[wrist_trace.tip as usize];
    let (mut sum, mut n) = (Vec3::ZERO, 0.0);
    for &v in piece {
        if wrist_trace.dist[v as usize] <= reach_w {
            sum += s.points[v as usize];
            n += 1.0;
        }
    }
    let wrist_end = sum / n;
    // Each digit's centreline out to its base, and the straight way on.
    let lines: Vec<(Vec<Vec3>, Vec3, f32)> = traces
        .iter()
        .map(|t| {
            let mut line = vec![s.points[t.tip as usize]];
            line.extend(
                t.rings[..=t.base]
                    .iter()
                    .filter(|r| r.length > 0.0)
                    .map(|r| r.centre),
            );
            let arc: f32 = line.windows(2).map(|w| (w[1] - w[0]).length()).sum();
            // The way on past the base: the proximal phalanx's, from the
            // stretch of the centreline along it short of the web (the
            // rings there lean toward the lower web beside it).
            let dir = (along(&line, 0.85 * arc, Vec3::ZERO) - along(&line, 0.55 * arc, Vec3::ZERO))
                .normalize_or_zero();
            (line, dir, arc)
        })
        .collect();
    // The fan seen from the wrist: each digit's base.
    let bases: Vec<Vec3> = lines.iter().map(|(l, _, _)| *l.last().unwrap()).collect();
    let dirs: Vec<Vec3> = bases
        .iter()
        .map(|b| (*b - wrist_end).normalize_or_zero())
        .collect();
    let mean = dirs.iter().copied().sum::<Vec3>().normalize_or_zero();
    let mut cov = glam::Mat3::ZERO;
    for u in &dirs {
        let q = *u - mean * u.dot(mean);
        cov += glam::Mat3::from_cols(q * q.x, q * q.y, q * q.z);
    }
    let (_, vecs) = eigen(cov);
    let e1 = vecs[2];
    let angle: Vec<f32> = dirs.iter().map(|u| u.dot(e1).atan2(u.dot(mean))).collect();
    let mut order: Vec<usize> = (0..5).collect();
    order.sort_by(|&a, &b| angle[a].total_cmp(&angle[b]));
    let gap_first = angle[order[1]] - angle[order[0]];
    let gap_last = angle[order[4]] - angle[order[3]];
    if gap_last > gap_first {
        order.reverse();
    }
    // order: thumb, index, middle, ring, little. Each digit's length
    // from its tip to its base against the standard digit's gives its
    // scale; the fingers share theirs (the mean), which a single finger's
    // web (higher or lower on the bones from one mesh to another) moves
    // less. The thumb keeps its own.
    let scale_of = |k: usize| {
        let st = standard(Digit::ALL[k]);
        let (last, rest) = st.to_mcp().split_last().expect("a digit has bones");
        lines[order[k]].2 / (PAD + rest.iter().sum::<f32>() + st.web * last)
    };
    let k_hand = (1..5).map(scale_of).sum::<f32>() / 4.0;
    let mut joints = [Vec3::ZERO; JOINT_COUNT];
    let mut mcp_to_tip = [0.0f32; 5];
    for (k, &i) in order.iter().enumerate() {
        let digit = Digit::ALL[k];
        let st = standard(digit);
        let (line, dir, _) = &lines[i];
        let js = digit.joints();
        let bones = st.to_mcp();
        let scale = if digit == Digit::Thumb {
            scale_of(0)
        } else {
            k_hand
        };
        let mut at = PAD;
        joints[js[js.len() - 1].index()] = along(line, scale * at, *dir);
        for (b, len) in bones.iter().enumerate() {
            at += len;
            joints[js[js.len() - 2 - b].index()] = along(line, scale * at, *dir);
        }
        mcp_to_tip[k] = scale * bones.iter().sum::<f32>();
    }
    let mcps = joints;
    let mcp = |d: Digit| mcps[d.joints()[1].index()];
    let thumb_mcp = joints[JointId::ThumbMcp.index()];
    // The wrist: the centre of the cross-section the length of a
    // metacarpal short of the middle MCP (or just short of the mesh's end,
    // if it ends sooner).
    let axis = (mcp(Digit::Middle) - wrist_end).normalize_or_zero();
    let scale = mcp_to_tip[2];
    let extent = piece
        .iter()
        .map(|&v| (mcp(Digit::Middle) - s.points[v as usize]).dot(axis))
        .fold(0.0f32, f32::max);
    let back = (k_hand * WRIST_TO_MIDDLE_MCP).min(extent - 0.06 * scale);
    let at = mcp(Digit::Middle) - axis * back;
    let wrist = s.section_centre(at, axis, 0.5 * scale).unwrap_or(at);
    joints[JointId::Wrist.index()] = wrist;
    let y = (mcp(Digit::Middle) - wrist).normalize_or_zero();
    for d in Digit::FINGERS {
        let q = mcp(d) - wrist;
        let axial = y * q.dot(y);
        joints[d.joints()[0].index()] =
            wrist + y * (k_hand * WRIST_TO_CMC) + (q - axial) * CMC_SPREAD;
    }
    // The thumb's metacarpal goes on from its proximal phalanx (the MCP
    // straight at rest, as in a flat hand), toward the wrist if that
    // direction is unknown.
    let st = standard(Digit::Thumb);
    let thumb_dir = match lines[order[0]].1 {
        Vec3::ZERO => (wrist - thumb_mcp).normalize_or_zero(),
        dir => dir,
    };
    joints[JointId::ThumbCmc.index()] =
        thumb_mcp + thumb_dir * (mcp_to_tip[0] / (st.bones[0] + st.bones[1]) * st.bones[2]);
    Ok(RestJoints { positions: joints })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_finds_the_axes_of_a_turned_diagonal_matrix() {
        let r = glam::Mat3::from_quat(glam::Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 2.0));
        let m = r * glam::Mat3::from_diagonal(Vec3::new(3.0, 1.0, 2.0)) * r.transpose();
        let (vals, vecs) = eigen(m);
        assert!(
            (vals[0] - 1.0).abs() < 1e-5
                && (vals[1] - 2.0).abs() < 1e-5
                && (vals[2] - 3.0).abs() < 1e-5
        );
        for (v, col) in vecs.iter().zip([r.y_axis, r.z_axis, r.x_axis]) {
            assert!(v.dot(col).abs() > 1.0 - 1e-5, "{v} against {col}");
        }
    }

    #[test]
    fn an_arc_of_a_ring_gives_the_ring_s_centre() {
        let centre = Vec3::new(0.1, -0.2, 0.05);
        let (u, w) = (Vec3::new(1.0, 1.0, 0.0).normalize(), Vec3::Z);
        // A third of a circle of radius 8 mm, in pieces of equal length.
        let seg: Vec<(Vec3, f32)> = (0..20)
            .map(|i| {
                let a = 2.0 * i as f32 / 20.0;
                (centre + (u * a.cos() + w * a.sin()) * 0.008, 0.0008)
            })
            .collect();
        let centroid = seg.iter().map(|(p, _)| *p).sum::<Vec3>() / seg.len() as f32;
        assert!((centroid - centre).length() > 0.002);
        assert!((circle_centre(&seg, centroid) - centre).length() < 1e-5);
    }
}

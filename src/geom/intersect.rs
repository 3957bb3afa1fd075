//! Triangle-mesh self-intersection: exact triangle–triangle predicates and
//! a broad phase that finds every intersecting pair of a mesh.
//!
//! [`intersecting_pairs`] reports every pair of triangles of a mesh that
//! share at least one point, except pairs that share a vertex (adjacent
//! triangles touch by construction). Vertices are compared through a
//! welding map ([`weld::canonical`](crate::geom::weld::canonical)), because
//! meshes from files split vertices at UV seams.
//!
//! Broad phase: a dense uniform grid over triangle bounding boxes (cell size
//! twice the mean bounding-box extent); a candidate pair is tested only in
//! the first cell both boxes share, so each pair is tested once.
//!
//! Narrow phase: an exact-in-structure triangle–triangle test in `f64`
//! built from orientation determinants (no divisions, no tolerances). Two
//! non-coplanar closed triangles intersect iff an edge of one meets the
//! other (an endpoint of the intersection segment lies on an edge of one of
//! them); each segment–triangle test uses the signs of the endpoints against
//! the triangle's plane and the Plücker-style signs of the segment's line
//! against the triangle's edges. Coplanar configurations (all determinants
//! zero) are decided in 2D after dropping the dominant axis of the normal:
//! edge–edge crossings plus point-in-triangle. Touching counts as
//! intersecting everywhere.

use glam::Vec3;

type P3 = [f64; 3];
type P2 = [f64; 2];

/// Pairs `(i, j)`, `i < j`, of triangle indices (triangle `k` is
/// `indices[3k..3k+3]`) whose triangles intersect (share at least one
/// point), excluding pairs that share a vertex. Two vertices count as the
/// same when `canon[a] == canon[b]` (pass
/// [`weld::canonical`](crate::geom::weld::canonical)`(positions)` to treat
/// bit-identical positions as shared, or the identity map to compare
/// indices only). Degenerate (zero-area) triangles and triangles with
/// non-finite coordinates are skipped. The result is sorted.
///
/// # Panics
/// If `indices.len()` is not a multiple of 3, an index is out of range, or
/// `canon.len() != positions.len()`.
pub fn intersecting_pairs(positions: &[Vec3], indices: &[u32], canon: &[u32]) -> Vec<(u32, u32)> {
    assert_eq!(indices.len() % 3, 0, "indices must come in threes");
    assert_eq!(
        canon.len(),
        positions.len(),
        "canon must have one entry per vertex"
    );
    let tris = collect_triangles(positions, indices, canon);
    if tris.len() < 2 {
        return Vec::new();
    }
    let grid = TriangleGrid::new(&tris);
    let mut out = Vec::new();
    grid.for_each_candidate(&tris, |a, b| {
        if tris[a].shares_vertex(&tris[b]) {
            return;
        }
        if tri_tri(&tris[a].p, &tris[b].p) {
            out.push((tris[a].id, tris[b].id));
        }
    });
    out.sort_unstable();
    out
}

/// Reference O(n²) version of [`intersecting_pairs`] (same filtering, no
/// broad phase beyond a bounding-box check). For cross-checking only.
pub fn intersecting_pairs_brute_force(
    positions: &[Vec3],
    indices: &[u32],
    canon: &[u32],
) -> Vec<(u32, u32)> {
    assert_eq!(indices.len() % 3, 0, "indices must come in threes");
    assert_eq!(canon.len(), positions.len());
    let tris = collect_triangles(positions, indices, canon);
    let mut out = Vec::new();
    for a in 0..tris.len() {
        for b in a + 1..tris.len() {
            if boxes_overlap(&tris[a], &tris[b])
                && !tris[a].shares_vertex(&tris[b])
                && tri_tri(&tris[a].p, &tris[b].p)
            {
                out.push((tris[a].id, tris[b].id));
            }
        }
    }
    out.sort_unstable();
    out
}

/// Whether two closed triangles share at least one point (exact predicate
/// structure, evaluated in `f64`). Degenerate triangles are not supported:
/// the answer for a zero-area triangle is unspecified.
pub fn triangles_intersect(t1: [Vec3; 3], t2: [Vec3; 3]) -> bool {
    tri_tri(&t1.map(to64), &t2.map(to64))
}

/// Whether a triangle has zero area (its edge cross product is exactly zero
/// in `f64`, which is exact for `f32` inputs of similar magnitude).
pub fn is_degenerate(t: [Vec3; 3]) -> bool {
    let p = t.map(to64);
    cross(sub(p[1], p[0]), sub(p[2], p[0])) == [0.0; 3]
}

// ---------------------------------------------------------------------------
// Triangle records

struct Tri {
    /// Index of the triangle in the caller's index buffer.
    id: u32,
    p: [P3; 3],
    canon: [u32; 3],
    lo: P3,
    hi: P3,
}

impl Tri {
    fn shares_vertex(&self, o: &Tri) -> bool {
        self.canon.iter().any(|c| o.canon.contains(c))
    }
}

fn collect_triangles(positions: &[Vec3], indices: &[u32], canon: &[u32]) -> Vec<Tri> {
    let mut tris = Vec::with_capacity(indices.len() / 3);
    for (k, t) in indices.chunks_exact(3).enumerate() {
        let v = [t[0] as usize, t[1] as usize, t[2] as usize];
        let q = v.map(|i| positions[i]);
        if !q.iter().all(|p| p.is_finite()) {
            continue;
        }
        let p = q.map(to64);
        if cross(sub(p[1], p[0]), sub(p[2], p[0])) == [0.0; 3] {
            continue;
        }
        let mut lo = p[0];
        let mut hi = p[0];
        for x in &p[1..] {
            for a in 0..3 {
                lo[a] = lo[a].min(x[a]);
                hi[a] = hi[a].max(x[a]);
            }
        }
        tris.push(Tri {
            id: k as u32,
            p,
            canon: v.map(|i| canon[i]),
            lo,
            hi,
        });
    }
    tris
}

fn boxes_overlap(a: &Tri, b: &Tri) -> bool {
    (0..3).all(|k| a.lo[k] <= b.hi[k] && b.lo[k] <= a.hi[k])
}

// ---------------------------------------------------------------------------
// Broad phase: dense uniform grid, cells stored in CSR form.

struct TriangleGrid {
    dims: [usize; 3],
    /// `start[c]..start[c + 1]` is the range of `items` in cell `c`.
    start: Vec<usize>,
    /// Triangle numbers (positions in the triangle list), ascending per cell.
    items: Vec<u32>,
    /// Per triangle, the cell coordinates of its box's low and high corners.
    ranges: Vec<([usize; 3], [usize; 3])>,
}

impl TriangleGrid {
    fn new(tris: &[Tri]) -> TriangleGrid {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut extent_sum = 0.0;
        for t in tris {
            for a in 0..3 {
                lo[a] = lo[a].min(t.lo[a]);
                hi[a] = hi[a].max(t.hi[a]);
            }
            extent_sum += (0..3).map(|a| t.hi[a] - t.lo[a]).fold(0.0, f64::max);
        }
        let mean_extent = extent_sum / tris.len() as f64;
        let mut cell = 2.0 * mean_extent;
        if !(cell > 0.0 && cell.is_finite()) {
            cell = 1.0;
        }
        // Keep the cell count proportional to the triangle count (a few
        // huge or far-apart triangles would otherwise blow up the grid).
        let max_cells = (8 * tris.len()).max(4096) as f64;
        let dims = loop {
            let d = [0, 1, 2].map(|a| ((hi[a] - lo[a]) / cell).floor() + 1.0);
            if d[0] * d[1] * d[2] <= max_cells {
                break d.map(|x| x as usize);
            }
            cell *= 1.5;
        };
        let coord = |v: f64, a: usize| -> usize {
            let c = ((v - lo[a]) / cell).floor();
            if c <= 0.0 {
                0
            } else {
                (c as usize).min(dims[a] - 1)
            }
        };
        let ranges: Vec<([usize; 3], [usize; 3])> = tris
            .iter()
            .map(|t| {
                (
                    [0, 1, 2].map(|a| coord(t.lo[a], a)),
                    [0, 1, 2].map(|a| coord(t.hi[a], a)),
                )
            })
            .collect();
        let n_cells = dims[0] * dims[1] * dims[2];
        let index = |x: usize, y: usize, z: usize| (z * dims[1] + y) * dims[0] + x;
        let for_cells = |r: &([usize; 3], [usize; 3]), f: &mut dyn FnMut(usize)| {
            for z in r.0[2]..=r.1[2] {
                for y in r.0[1]..=r.1[1] {
                    for x in r.0[0]..=r.1[0] {
                        f(index(x, y, z));
                    }
                }
            }
        };
        let mut count = vec![0usize; n_cells + 1];
        for r in &ranges {
            for_cells(r, &mut |c| count[c + 1] += 1);
        }
        for c in 0..n_cells {
            count[c + 1] += count[c];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; start[n_cells]];
        for (t, r) in ranges.iter().enumerate() {
            for_cells(r, &mut |c| {
                items[fill[c]] = t as u32;
                fill[c] += 1;
            });
        }
        TriangleGrid {
            dims,
            start,
            items,
            ranges,
        }
    }

    /// Calls `f(a, b)` (triangle numbers, `a < b`) once for every pair whose
    /// bounding boxes overlap (touching included).
    fn for_each_candidate(&self, tris: &[Tri], mut f: impl FnMut(usize, usize)) {
        let [nx, ny, nz] = self.dims;
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    let c = (z * ny + y) * nx + x;
                    let list = &self.items[self.start[c]..self.start[c + 1]];
                    let here = [x, y, z];
                    for (k, &a) in list.iter().enumerate() {
                        let (a, ra) = (a as usize, &self.ranges[a as usize]);
                        for &b in &list[k + 1..] {
                            let (b, rb) = (b as usize, &self.ranges[b as usize]);
                            // Test the pair only in the first cell both
                            // boxes cover (the max of their low corners).
                            if (0..3).any(|i| ra.0[i].max(rb.0[i]) != here[i]) {
                                continue;
                            }
                            if boxes_overlap(&tris[a], &tris[b]) {
                                f(a, b);
                            }
                        }
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Narrow phase

fn to64(v: Vec3) -> P3 {
    [v.x as f64, v.y as f64, v.z as f64]
}

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Six times the signed volume of tetrahedron `abcd`: positive when `d` is
/// on the side of plane `abc` that `(b - a) × (c - a)` points to.
fn orient3d(a: P3, b: P3, c: P3, d: P3) -> f64 {
    dot(cross(sub(b, a), sub(c, a)), sub(d, a))
}

/// Twice the signed area of triangle `abc` (positive when counter-clockwise).
fn orient2d(a: P2, b: P2, c: P2) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// All values of `s` are `>= 0`, or all are `<= 0`.
fn same_side_or_zero(s: &[f64]) -> bool {
    !(s.iter().any(|&x| x > 0.0) && s.iter().any(|&x| x < 0.0))
}

/// All values of `s` are `> 0`, or all are `< 0`.
fn strictly_one_side(s: &[f64]) -> bool {
    s.iter().all(|&x| x > 0.0) || s.iter().all(|&x| x < 0.0)
}

/// Closed triangle–triangle intersection. Both triangles non-degenerate.
fn tri_tri(a: &[P3; 3], b: &[P3; 3]) -> bool {
    // Signs of b's vertices against a's plane, and of a's against b's.
    let db = [0, 1, 2].map(|i| orient3d(a[0], a[1], a[2], b[i]));
    if strictly_one_side(&db) {
        return false;
    }
    let da = [0, 1, 2].map(|i| orient3d(b[0], b[1], b[2], a[i]));
    if strictly_one_side(&da) {
        return false;
    }
    if db == [0.0; 3] || da == [0.0; 3] {
        let k = dominant_axis(cross(sub(a[1], a[0]), sub(a[2], a[0])));
        return tri_tri_2d(&a.map(|p| drop_axis(p, k)), &b.map(|p| drop_axis(p, k)));
    }
    // Not coplanar: the intersection (if any) is a segment or point of the
    // planes' common line whose endpoints lie on edges of a or b, so the
    // triangles meet iff some edge of one meets the other triangle.
    const EDGES: [(usize, usize); 3] = [(0, 1), (1, 2), (2, 0)];
    EDGES
        .iter()
        .any(|&(i, j)| seg_tri(a[i], a[j], da[i], da[j], b))
        || EDGES
            .iter()
            .any(|&(i, j)| seg_tri(b[i], b[j], db[i], db[j], a))
}

/// Closed segment `s0 s1` against closed triangle `t`, given the signed
/// volumes `d0`, `d1` of the endpoints against `t`'s plane.
fn seg_tri(s0: P3, s1: P3, d0: f64, d1: f64, t: &[P3; 3]) -> bool {
    if (d0 > 0.0 && d1 > 0.0) || (d0 < 0.0 && d1 < 0.0) {
        return false;
    }
    if d0 == 0.0 && d1 == 0.0 {
        // The segment lies in the triangle's plane. (Within `tri_tri` this
        // is redundant in exact arithmetic: each endpoint's other edge
        // leaves the plane and is tested there; kept so that `seg_tri` is
        // correct on its own.)
        let k = dominant_axis(cross(sub(t[1], t[0]), sub(t[2], t[0])));
        return seg_tri_2d(
            drop_axis(s0, k),
            drop_axis(s1, k),
            &t.map(|p| drop_axis(p, k)),
        );
    }
    // The segment reaches the plane (at an endpoint or by crossing it) at
    // the point where its line does; that line meets the closed triangle iff
    // it passes on the same side of (or through) all three edges.
    let s = [
        orient3d(s0, s1, t[0], t[1]),
        orient3d(s0, s1, t[1], t[2]),
        orient3d(s0, s1, t[2], t[0]),
    ];
    same_side_or_zero(&s)
}

fn dominant_axis(n: P3) -> usize {
    let m = n.map(f64::abs);
    if m[0] >= m[1] && m[0] >= m[2] {
        0
    } else if m[1] >= m[2] {
        1
    } else {
        2
    }
}

/// Projection along axis `k` (an affine bijection of any plane whose normal
/// has a non-zero `k` component).
fn drop_axis(p: P3, k: usize) -> P2 {
    match k {
        0 => [p[1], p[2]],
        1 => [p[2], p[0]],
        _ => [p[0], p[1]],
    }
}

fn point_in_tri_2d(p: P2, t: &[P2; 3]) -> bool {
    same_side_or_zero(&[
        orient2d(t[0], t[1], p),
        orient2d(t[1], t[2], p),
        orient2d(t[2], t[0], p),
    ])
}

/// Closed segments `ab` and `cd` share a point.
fn seg_seg_2d(a: P2, b: P2, c: P2, d: P2) -> bool {
    let o1 = orient2d(a, b, c);
    let o2 = orient2d(a, b, d);
    let o3 = orient2d(c, d, a);
    let o4 = orient2d(c, d, b);
    if strictly_one_side(&[o1, o2]) || strictly_one_side(&[o3, o4]) {
        return false;
    }
    if o1 == 0.0 && o2 == 0.0 && o3 == 0.0 && o4 == 0.0 {
        // Collinear: overlap iff the bounding intervals overlap. (Between
        // triangle edges, a collinear overlap also shows as a vertex on a
        // neighbouring edge; kept so that `seg_seg_2d` is correct alone.)
        return (0..2)
            .all(|k| a[k].min(b[k]) <= c[k].max(d[k]) && c[k].min(d[k]) <= a[k].max(b[k]));
    }
    true
}

fn seg_tri_2d(s0: P2, s1: P2, t: &[P2; 3]) -> bool {
    point_in_tri_2d(s0, t) || (0..3).any(|i| seg_seg_2d(s0, s1, t[i], t[(i + 1) % 3]))
}

fn tri_tri_2d(a: &[P2; 3], b: &[P2; 3]) -> bool {
    for i in 0..3 {
        for j in 0..3 {
            if seg_seg_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) {
                return true;
            }
        }
    }
    // No boundary crossings: disjoint, or one contains the other.
    point_in_tri_2d(a[0], b) || point_in_tri_2d(b[0], a)
}

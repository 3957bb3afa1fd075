//! Self-tests of the triangle-mesh intersection helper in
//! `tests/common/intersect.rs`: the narrow phase on hand-made pairs (every
//! case also with its vertices permuted and the triangles swapped), the
//! shared-vertex rule with and without welding, closed and overlapping
//! spheres, a folded strip, and the grid broad phase against brute force.

#[path = "common/intersect.rs"]
mod intersect;

use std::time::Instant;

use glam::Vec3;
use intersect::{
    intersecting_pairs, intersecting_pairs_brute_force, is_degenerate, triangles_intersect, weld,
};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

fn shift(t: [Vec3; 3], d: Vec3) -> [Vec3; 3] {
    t.map(|p| p + d)
}

/// The six vertex orders of a triangle (3 rotations × 2 orientations).
fn orders(t: [Vec3; 3]) -> [[Vec3; 3]; 6] {
    let [a, b, c] = t;
    [
        [a, b, c],
        [b, c, a],
        [c, a, b],
        [a, c, b],
        [c, b, a],
        [b, a, c],
    ]
}

/// Whether `a` and `b` intersect, checking that the answer does not depend
/// on vertex order or argument order, and that the mesh-level function
/// agrees.
fn meets(a: [Vec3; 3], b: [Vec3; 3]) -> bool {
    assert!(!is_degenerate(a) && !is_degenerate(b));
    let expect = triangles_intersect(a, b);
    for pa in orders(a) {
        for pb in orders(b) {
            assert_eq!(triangles_intersect(pa, pb), expect, "{pa:?} vs {pb:?}");
            assert_eq!(triangles_intersect(pb, pa), expect, "{pb:?} vs {pa:?}");
        }
    }
    let positions: Vec<Vec3> = a.iter().chain(b.iter()).copied().collect();
    let identity: Vec<u32> = (0..6).collect();
    let pairs = intersecting_pairs(&positions, &[0, 1, 2, 3, 4, 5], &identity);
    assert_eq!(pairs, if expect { vec![(0, 1)] } else { vec![] });
    expect
}

const T1: [Vec3; 3] = [
    Vec3::new(0.0, 0.0, 0.0),
    Vec3::new(1.0, 0.0, 0.0),
    Vec3::new(0.0, 1.0, 0.0),
];

#[test]
fn crossing_triangles_and_moved_apart() {
    // A vertical triangle in the plane y = 0.25 crossing T1.
    let t2 = [v(-0.5, 0.25, -0.5), v(1.5, 0.25, -0.5), v(0.5, 0.25, 0.5)];
    assert!(meets(T1, t2));
    // Lowered onto T1's plane: its bottom edge lies across T1 (touching).
    assert!(meets(T1, shift(t2, v(0.0, 0.0, 0.5))));
    // Moved up until its lowest point is 1e-4 above T1's plane.
    assert!(!meets(T1, shift(t2, v(0.0, 0.0, 0.5 + 1e-4))));
    // Or moved sideways 1e-4 past T1's far corner along y.
    assert!(!meets(T1, shift(t2, v(0.0, 0.75 + 1e-4, 0.0))));
}

#[test]
fn triangle_piercing_the_interior() {
    // A thin triangle through T1's interior: no edge of T1 touches it, two
    // of its edges pierce T1.
    let t2 = [v(0.2, 0.2, -1.0), v(0.3, 0.2, 1.0), v(0.25, 0.3, 1.0)];
    assert!(meets(T1, t2));
    assert!(!meets(T1, shift(t2, v(1.0, 0.0, 0.0))));
    assert!(!meets(T1, shift(t2, v(0.0, 0.0, 1.0 + 1e-4))));
}

#[test]
fn edge_edge_crossing() {
    // T2 lies in the plane x = y; its vertical edge crosses T1's hypotenuse
    // at (0.5, 0.5, 0) and it extends away from T1: a single common point.
    let t2 = [v(0.5, 0.5, -1.0), v(0.5, 0.5, 1.0), v(1.0, 1.0, 0.0)];
    assert!(meets(T1, t2));
    assert!(!meets(T1, shift(t2, v(1e-4, 1e-4, 0.0))));
    // Skew edges crossing in an X (each triangle on the far side of the
    // other's edge).
    let t3 = [v(0.5, 0.5, 0.0), v(0.5, 0.5, 1.0), v(1.0, 1.0, 1.0)];
    assert!(meets(T1, shift(t3, v(0.0, 0.0, -0.5))));
}

#[test]
fn vertex_touching_a_face_interior() {
    let t2 = [v(0.25, 0.25, 0.0), v(0.0, 0.0, 1.0), v(1.0, 0.0, 1.0)];
    assert!(meets(T1, t2));
    assert!(!meets(T1, shift(t2, v(0.0, 0.0, 1e-4))));
    assert!(meets(T1, shift(t2, v(0.0, 0.0, -1e-4))));
    // A vertex touching the interior of an edge.
    let t3 = [v(0.5, 0.0, 0.0), v(0.5, -1.0, 1.0), v(0.6, -1.0, -1.0)];
    assert!(meets(T1, t3));
    assert!(!meets(T1, shift(t3, v(0.0, -1e-4, 0.0))));
}

#[test]
fn coplanar_cases() {
    // Overlapping, with edges crossing.
    assert!(meets(
        T1,
        [v(0.5, -0.5, 0.0), v(0.5, 1.0, 0.0), v(-0.5, 0.25, 0.0)]
    ));
    // Disjoint although the bounding boxes overlap.
    assert!(!meets(
        T1,
        [v(0.6, 0.6, 0.0), v(1.5, 0.6, 0.0), v(0.6, 1.5, 0.0)]
    ));
    // One strictly inside the other (no edge crossings at all).
    assert!(meets(
        T1,
        [v(0.1, 0.1, 0.0), v(0.3, 0.1, 0.0), v(0.1, 0.3, 0.0)]
    ));
    // Collinear overlapping edges, then the same 1e-4 apart.
    let t2 = [v(0.5, 0.0, 0.0), v(1.5, 0.0, 0.0), v(1.0, -1.0, 0.0)];
    assert!(meets(T1, t2));
    assert!(!meets(T1, shift(t2, v(0.0, -1e-4, 0.0))));
    // A vertex on an edge.
    assert!(meets(
        T1,
        [v(0.5, 0.0, 0.0), v(1.0, -1.0, 0.0), v(0.0, -1.0, 0.0)]
    ));
    // In a tilted plane x + y + z = 1 (all values exact): inside, outside.
    let tilted = [v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)];
    assert!(meets(
        tilted,
        [v(0.5, 0.5, 0.0), v(0.5, 0.0, 0.5), v(0.0, 0.5, 0.5)]
    ));
    assert!(!meets(
        tilted,
        [v(1.0, 1.0, -1.0), v(2.0, 0.0, -1.0), v(1.0, 0.5, -0.5)]
    ));
}

#[test]
fn parallel_planes_close_together() {
    assert!(!meets(T1, shift(T1, v(0.0, 0.0, 1e-6))));
    assert!(!meets(T1, shift(T1, v(0.1, 0.1, -1e-6))));
    // Control: the same offset in-plane does overlap.
    assert!(meets(T1, shift(T1, v(0.1, 0.1, 0.0))));
}

#[test]
fn pairs_sharing_a_vertex_are_skipped() {
    // T2 shares vertex 0 with T1 and crosses it along a whole segment from
    // that vertex to (0.4, 0.4, 0).
    let mut positions = vec![
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(0.6, 0.2, -0.5),
        v(0.2, 0.6, 0.5),
    ];
    let identity: Vec<u32> = (0..6).collect();
    assert_eq!(
        intersecting_pairs(&positions, &[0, 1, 2, 0, 3, 4], &identity[..5]),
        vec![]
    );
    // The same geometry with the shared vertex duplicated (as at a UV
    // seam): reported when compared by index, skipped once welded.
    positions.push(positions[0]);
    let idx = [0, 1, 2, 5, 3, 4];
    assert_eq!(
        intersecting_pairs(&positions, &idx, &identity),
        vec![(0, 1)]
    );
    let canon = weld(&positions);
    assert_eq!(canon, vec![0, 1, 2, 3, 4, 0]);
    assert_eq!(intersecting_pairs(&positions, &idx, &canon), vec![]);
}

#[test]
fn weld_maps_to_the_smallest_bit_identical_index() {
    let p = [
        v(1.0, 2.0, 3.0),
        v(0.0, 0.0, 0.0),
        v(1.0, 2.0, 3.0),
        v(-0.0, 0.0, 0.0),
        v(0.0, 0.0, 0.0),
        v(1.0, 2.0, 3.0000002),
    ];
    assert_eq!(weld(&p), vec![0, 1, 0, 3, 1, 5]);
}

#[test]
fn degenerate_triangles_are_skipped() {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(0.0, 1.0, 0.0),
        v(-1.0, 0.2, 0.0),
        v(2.0, 0.2, 0.0),
        v(0.5, 0.2, 0.0),
    ];
    let canon: Vec<u32> = (0..6).collect();
    // A zero-area "triangle" lying across T1.
    assert!(is_degenerate([positions[3], positions[4], positions[5]]));
    assert_eq!(
        intersecting_pairs(&positions, &[0, 1, 2, 3, 4, 5], &canon),
        vec![]
    );
    assert_eq!(
        intersecting_pairs(&positions, &[0, 1, 2, 3, 3, 4], &canon),
        vec![]
    );
}

// ---------------------------------------------------------------------------
// Meshes

struct Mesh {
    positions: Vec<Vec3>,
    indices: Vec<u32>,
}

impl Mesh {
    fn tri_count(&self) -> usize {
        self.indices.len() / 3
    }

    fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    fn pairs(&self) -> Vec<(u32, u32)> {
        intersecting_pairs(&self.positions, &self.indices, &weld(&self.positions))
    }
}

/// A UV sphere laid out as glTF exporters do: the seam column and the poles
/// are split into separate vertices with bit-identical positions.
/// `2 * slices * (stacks - 1)` triangles.
fn uv_sphere(center: Vec3, radius: f32, slices: u32, stacks: u32) -> Mesh {
    let mut positions = Vec::new();
    for i in 0..=stacks {
        let theta = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let phi = std::f32::consts::TAU * (j % slices) as f32 / slices as f32;
            let p = if i == 0 {
                v(0.0, radius, 0.0)
            } else if i == stacks {
                v(0.0, -radius, 0.0)
            } else {
                radius
                    * v(
                        theta.sin() * phi.cos(),
                        theta.cos(),
                        theta.sin() * phi.sin(),
                    )
            };
            positions.push(center + p);
        }
    }
    let at = |i: u32, j: u32| i * (slices + 1) + j;
    let mut indices = Vec::new();
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i == 0 {
                indices.extend([a, b, c]);
            } else if i == stacks - 1 {
                indices.extend([a, b, d]);
            } else {
                indices.extend([a, b, c, a, c, d]);
            }
        }
    }
    Mesh { positions, indices }
}

#[test]
fn closed_sphere_has_no_pairs() {
    let s = uv_sphere(Vec3::ZERO, 1.0, 32, 32);
    assert_eq!(s.tri_count(), 1984);
    assert_eq!(s.pairs(), vec![]);
    // Without welding, the triangles across the seam and around the poles
    // touch without sharing an index.
    let identity: Vec<u32> = (0..s.positions.len() as u32).collect();
    let unwelded = intersecting_pairs(&s.positions, &s.indices, &identity);
    assert!(!unwelded.is_empty());
}

#[test]
fn overlapping_spheres() {
    let mut m = uv_sphere(Vec3::ZERO, 1.0, 32, 32);
    let first = m.tri_count() as u32;
    m.append(&uv_sphere(v(0.7, 0.13, 0.05), 0.9, 32, 32));
    let pairs = m.pairs();
    assert!(pairs.len() > 32, "{} pairs", pairs.len());
    for &(i, j) in &pairs {
        assert!(i < first && j >= first, "pair ({i}, {j}) within one sphere");
    }
    // The intersection curve is a closed loop: every triangle it passes
    // through on one sphere meets at least one on the other.
    assert_eq!(
        pairs,
        brute_force(&m.positions, &m.indices, &weld(&m.positions))
    );
}

#[test]
fn spheres_far_apart() {
    let mut m = uv_sphere(Vec3::ZERO, 1.0, 32, 32);
    m.append(&uv_sphere(v(5.0, 0.3, -0.2), 1.0, 32, 32));
    assert_eq!(m.pairs(), vec![]);
    // Nested without touching.
    let mut m = uv_sphere(Vec3::ZERO, 1.0, 32, 32);
    m.append(&uv_sphere(v(0.1, 0.0, 0.0), 0.5, 24, 24));
    assert_eq!(m.pairs(), vec![]);
}

/// A triangulated rectangle `[0, 2] × [0, 1]` whose half `x > 1` is mapped
/// by `fold(u)` (`u = x - 1`).
fn strip(fold: impl Fn(f32, f32) -> Vec3) -> (Mesh, u32) {
    let (nx, ny) = (40u32, 10u32);
    let mut positions = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let x = 2.0 * i as f32 / nx as f32;
            let y = j as f32 / ny as f32;
            positions.push(if x <= 1.0 {
                v(x, y, 0.0)
            } else {
                fold(x - 1.0, y)
            });
        }
    }
    let at = |i: u32, j: u32| j * (nx + 1) + i;
    // Triangles of the first half first, so that their ids are below `split`.
    let mut first = Vec::new();
    let mut second = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            let out = if i < nx / 2 { &mut first } else { &mut second };
            out.extend([q[0], q[1], q[2], q[0], q[2], q[3]]);
        }
    }
    let split = (first.len() / 3) as u32;
    first.extend(second);
    (
        Mesh {
            positions,
            indices: first,
        },
        split,
    )
}

#[test]
fn folded_strip_reports_intersections() {
    // Flat: nothing.
    let (flat, _) = strip(|u, y| v(1.0 + u, y, 0.0));
    assert_eq!(flat.pairs(), vec![]);
    // Folded back over the first half, staying above it: nothing.
    let (over, _) = strip(|u, y| v(1.0 - u, y, 0.3 * u));
    assert_eq!(over.pairs(), vec![]);
    // Folded back and passing down through the first half near x = 0.47.
    let (through, split) = strip(|u, y| v(1.0 - u, y, 0.4 * u * (0.53 - u)));
    let pairs = through.pairs();
    assert!(pairs.len() >= 10, "{} pairs", pairs.len());
    for &(i, j) in &pairs {
        assert!(i < split && j >= split, "pair ({i}, {j})");
    }
    assert_eq!(
        pairs,
        brute_force(
            &through.positions,
            &through.indices,
            &weld(&through.positions)
        )
    );
}

// ---------------------------------------------------------------------------
// Broad phase against brute force

/// Independent O(n²) reference: every pair not sharing a welded vertex,
/// neither degenerate, with overlapping boxes, through the narrow phase.
fn brute_force(positions: &[Vec3], indices: &[u32], canon: &[u32]) -> Vec<(u32, u32)> {
    let tris: Vec<([Vec3; 3], [u32; 3], Vec3, Vec3)> = indices
        .chunks_exact(3)
        .map(|t| {
            let p = [0, 1, 2].map(|k| positions[t[k] as usize]);
            let c = [0, 1, 2].map(|k| canon[t[k] as usize]);
            (p, c, p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
        })
        .collect();
    let mut out = Vec::new();
    for (i, a) in tris.iter().enumerate() {
        if is_degenerate(a.0) {
            continue;
        }
        for (j, b) in tris.iter().enumerate().skip(i + 1) {
            if a.2.cmpgt(b.3).any() || b.2.cmpgt(a.3).any() {
                continue;
            }
            if a.1.iter().any(|c| b.1.contains(c)) || is_degenerate(b.0) {
                continue;
            }
            if triangles_intersect(a.0, b.0) {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

struct Lcg(u64);

impl Lcg {
    /// Uniform in `[0, 1)`.
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn vec(&mut self) -> Vec3 {
        v(self.next(), self.next(), self.next())
    }
}

/// `n` small triangles in the unit box. With `grid > 0`, coordinates are
/// snapped to multiples of `1 / grid` (many exactly touching, coplanar and
/// degenerate configurations); some triangles reuse earlier vertices, and
/// some lie in the plane z = 0.5.
fn soup(seed: u64, n: usize, size: f32, grid: f32) -> Mesh {
    let mut rng = Lcg(seed);
    let snap = |p: Vec3| {
        if grid > 0.0 {
            (p * grid).round() / grid
        } else {
            p
        }
    };
    let mut positions: Vec<Vec3> = Vec::new();
    let mut indices = Vec::new();
    for k in 0..n {
        let c = rng.vec();
        let flat = k % 7 == 0;
        for corner in 0..3 {
            if corner == 0 && k % 5 == 0 && !positions.is_empty() {
                let reuse = (rng.next() * positions.len() as f32) as u32;
                indices.push(reuse.min(positions.len() as u32 - 1));
                continue;
            }
            let mut p = c + (rng.vec() - 0.5) * size;
            if flat {
                p.z = 0.5;
            }
            indices.push(positions.len() as u32);
            positions.push(snap(p));
        }
    }
    Mesh { positions, indices }
}

#[test]
fn grid_matches_brute_force_on_random_soups() {
    for (seed, size, grid) in [
        (1u64, 0.15f32, 0.0f32),
        (2, 0.15, 64.0),
        (3, 0.3, 16.0),
        (4, 0.08, 0.0),
    ] {
        let m = soup(seed, 400, size, grid);
        let canon = weld(&m.positions);
        let grid_pairs = intersecting_pairs(&m.positions, &m.indices, &canon);
        let brute = brute_force(&m.positions, &m.indices, &canon);
        assert!(!brute.is_empty(), "seed {seed}: no intersections at all");
        assert_eq!(grid_pairs, brute, "seed {seed}");
        assert_eq!(
            intersecting_pairs_brute_force(&m.positions, &m.indices, &canon),
            brute,
            "seed {seed}"
        );
        println!("seed {seed}: {} pairs", brute.len());
    }
}

#[test]
fn grid_matches_brute_force_with_huge_and_far_triangles() {
    // Tiny triangles plus a few spanning the whole box, plus a far-away
    // cluster: exercises the cell-count cap and triangles in many cells.
    let mut m = soup(9, 300, 0.02, 0.0);
    m.append(&Mesh {
        positions: vec![
            v(-0.1, -0.1, 0.3),
            v(1.1, -0.1, 0.7),
            v(0.5, 1.1, 0.5),
            v(0.4, -0.1, -0.1),
            v(0.6, 1.1, 1.1),
            v(0.5, -0.1, 1.1),
        ],
        indices: vec![0, 1, 2, 3, 4, 5],
    });
    let mut far = soup(10, 50, 0.02, 0.0);
    for p in &mut far.positions {
        *p += v(1000.0, -500.0, 20.0);
    }
    m.append(&far);
    let canon = weld(&m.positions);
    let pairs = intersecting_pairs(&m.positions, &m.indices, &canon);
    let brute = brute_force(&m.positions, &m.indices, &canon);
    assert!(brute.len() > 5, "{} pairs", brute.len());
    assert_eq!(pairs, brute);
}

#[test]
fn fifteen_thousand_triangles() {
    // Prints the time for information only: speed is a benchmark's business.
    let one = uv_sphere(Vec3::ZERO, 1.0, 87, 87);
    let mut two = uv_sphere(Vec3::ZERO, 1.0, 62, 62);
    two.append(&uv_sphere(v(0.7, 0.13, 0.05), 0.9, 62, 62));
    for (name, m, expect_pairs) in [("one sphere", &one, false), ("two spheres", &two, true)] {
        let canon = weld(&m.positions);
        let t0 = Instant::now();
        let pairs = intersecting_pairs(&m.positions, &m.indices, &canon);
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "{name}: {} triangles, {} pairs, {:.1} ms",
            m.tri_count(),
            pairs.len(),
            dt * 1e3
        );
        assert!(m.tri_count() >= 14_900);
        assert_eq!(!pairs.is_empty(), expect_pairs);
    }
}

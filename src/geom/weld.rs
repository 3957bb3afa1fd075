//! Vertex welding: which vertices of a mesh share a position.
//!
//! Exported meshes split a vertex wherever its attributes differ (a UV
//! seam), duplicating its position bit for bit. Welding maps every vertex to
//! one representative of its position, so that seams can be ignored where
//! only the shape matters (smooth normals, adjacency, regions).
//!
//! Positions are compared by their bits: `0.0` and `-0.0` are different
//! positions, and a NaN coordinate matches only a NaN with the same bits.

use std::collections::HashMap;

use glam::Vec3;

/// For each vertex, the smallest index of a vertex whose position is
/// bit-identical to its own (see the module docs).
#[must_use]
pub fn canonical(positions: &[Vec3]) -> Vec<u32> {
    let key = |i: u32| {
        let p = positions[i as usize];
        (p.x.to_bits(), p.y.to_bits(), p.z.to_bits())
    };
    // Equal keys end up adjacent, each run in ascending index order.
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    order.sort_unstable_by_key(|&i| (key(i), i));
    let mut canonical = vec![0u32; positions.len()];
    for run in order.chunk_by(|&a, &b| key(a) == key(b)) {
        for &i in run {
            canonical[i as usize] = run[0];
        }
    }
    canonical
}

/// The welding of a mesh's vertices: for each vertex, the representative of
/// its position ([`canonical`]), and whether every vertex is its own.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WeldMap {
    /// For each vertex, the index of the first vertex with the same position.
    pub canonical: Vec<u32>,
    /// No two vertices share a position (`canonical[i] == i` everywhere).
    identity: bool,
}

impl WeldMap {
    /// Welds `positions` by exact (bitwise) position equality.
    #[must_use]
    pub fn new(positions: &[Vec3]) -> Self {
        let canonical = canonical(positions);
        let identity = canonical.iter().enumerate().all(|(i, &c)| c as usize == i);
        Self {
            canonical,
            identity,
        }
    }

    /// True when no two vertices share a position.
    #[must_use]
    pub fn is_identity(&self) -> bool {
        self.identity
    }
}

/// A mesh's triangles over its welded vertices, and each welded vertex's
/// neighbours: what smoothing over the skin reads (crumples' smoothing,
/// blend-weight diffusion), built once per mesh.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WeldedMesh {
    /// Triangles over welded representatives; degenerate ones dropped and a
    /// face given twice counted once.
    pub tris: Vec<[u32; 3]>,
    /// Where each vertex's welded neighbours start in [`WeldedMesh::nbr`]:
    /// `nbr[nbr_start[v]..nbr_start[v + 1]]` (none for a vertex that is
    /// not its own representative).
    pub nbr_start: Vec<u32>,
    /// The welded neighbours, vertex after vertex.
    pub nbr: Vec<u32>,
    /// The mean length of the welded edges (metres), `None` with no edge.
    pub mean_edge: Option<f32>,
}

impl WeldedMesh {
    /// Welds `indices` through `canon` ([`canonical`]) over `positions`.
    #[must_use]
    pub fn new(positions: &[Vec3], indices: &[u32], canon: &[u32]) -> WeldedMesh {
        let n = positions.len();
        let mut seen = std::collections::HashSet::new();
        let tris: Vec<[u32; 3]> = indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]].map(|v| canon[v as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .filter(|t| {
                let mut key = *t;
                key.sort_unstable();
                seen.insert(key)
            })
            .collect();
        let mut adj: Vec<Vec<u32>> = vec![Vec::new(); n];
        let (mut length, mut count) = (0.0f64, 0usize);
        for t in &tris {
            for i in 0..3 {
                let (a, b) = (t[i], t[(i + 1) % 3]);
                if !adj[a as usize].contains(&b) {
                    adj[a as usize].push(b);
                    adj[b as usize].push(a);
                    length += f64::from((positions[a as usize] - positions[b as usize]).length());
                    count += 1;
                }
            }
        }
        let mut nbr_start = Vec::with_capacity(n + 1);
        let mut nbr = Vec::new();
        nbr_start.push(0);
        for list in &adj {
            nbr.extend_from_slice(list);
            nbr_start.push(nbr.len() as u32);
        }
        WeldedMesh {
            tris,
            nbr_start,
            nbr,
            mean_edge: (count > 0).then(|| (length / count as f64) as f32),
        }
    }

    /// The welded neighbours of vertex `v`.
    #[must_use]
    pub fn neighbours(&self, v: usize) -> &[u32] {
        &self.nbr[self.nbr_start[v] as usize..self.nbr_start[v + 1] as usize]
    }
}

/// The open boundary of a set of triangles, as loops of directed edges
/// (edges compared through the weld map `canon`, from [`canonical`]).
#[must_use]
pub fn boundary_loops(tris: &[[u32; 3]], canon: &[u32]) -> Vec<Vec<(u32, u32)>> {
    let c = |v: u32| canon[v as usize];
    let mut count: HashMap<(u32, u32), i32> = HashMap::new();
    for t in tris {
        for k in 0..3 {
            let (a, b) = (c(t[k]), c(t[(k + 1) % 3]));
            *count.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let mut edges = Vec::new();
    for t in tris {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (ca, cb) = (c(a), c(b));
            if count[&(ca.min(cb), ca.max(cb))] == 1 {
                edges.push((a, b));
            }
        }
    }
    // Loops: walk the edges end to start until back where a walk began.
    // Rings that touch at a vertex come out as separate cycles.
    let mut from: HashMap<u32, Vec<usize>> = HashMap::new();
    for (i, &(a, _)) in edges.iter().enumerate() {
        from.entry(c(a)).or_default().push(i);
    }
    let mut used = vec![false; edges.len()];
    let mut out = Vec::new();
    for first in 0..edges.len() {
        if used[first] {
            continue;
        }
        let mut cycle = Vec::new();
        let mut e = first;
        loop {
            used[e] = true;
            cycle.push(edges[e]);
            let end = c(edges[e].1);
            let next = from
                .get(&end)
                .and_then(|list| list.iter().copied().find(|&k| !used[k]));
            match next {
                Some(k) => e = k,
                None => break,
            }
        }
        out.push(cycle);
    }
    out.sort_by_key(|l| std::cmp::Reverse(l.len()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weld_groups_equal_positions() {
        let w = WeldMap::new(&[Vec3::ONE, Vec3::ZERO, Vec3::ONE, Vec3::ZERO]);
        assert_eq!(w.canonical, vec![0, 1, 0, 1]);
        assert!(!w.is_identity());
        assert!(WeldMap::new(&[Vec3::ONE, Vec3::ZERO]).is_identity());
        assert!(WeldMap::new(&[]).is_identity());
    }

    #[test]
    fn positions_compare_by_their_bits() {
        let nan = Vec3::splat(f32::NAN);
        let other_nan = Vec3::splat(f32::from_bits(f32::NAN.to_bits() ^ 1));
        let p = [
            Vec3::ZERO,
            Vec3::new(-0.0, 0.0, 0.0),
            Vec3::ONE,
            Vec3::ZERO,
            nan,
            nan,
            other_nan,
            Vec3::new(0.0, -0.0, 0.0),
            Vec3::new(-0.0, 0.0, 0.0),
        ];
        assert_eq!(canonical(&p), vec![0, 1, 2, 0, 4, 4, 6, 7, 1]);
    }

    #[test]
    fn the_representative_is_the_smallest_index() {
        // A few positions repeated in a scrambled order, against the
        // quadratic definition.
        let p: Vec<Vec3> = (0..200u32)
            .map(|k| Vec3::new(((k * 37) % 11) as f32, ((k * 13) % 3) as f32, 0.5))
            .collect();
        let c = canonical(&p);
        for (i, &ci) in c.iter().enumerate() {
            let first = p.iter().position(|q| *q == p[i]).unwrap();
            assert_eq!(ci as usize, first, "vertex {i}");
        }
    }
}

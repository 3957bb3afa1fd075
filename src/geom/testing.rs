//! Helpers shared by the geometry tests.

use glam::Vec3;

/// Asserts `|a − b| ≤ tol`, naming `what`.
#[track_caller]
pub fn assert_close(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!(
        (a - b).length() <= tol,
        "{what}: {a:?} vs {b:?} (|Δ| = {:e})",
        (a - b).length()
    );
}

/// Checks the mesh is a closed, oriented, connected 2-manifold with
/// disc-like vertex neighbourhoods, and returns its Euler characteristic
/// (2 − 2 × genus).
#[track_caller]
pub fn check_closed_manifold(positions: &[Vec3], indices: &[u32]) -> i64 {
    let nv = positions.len();
    let nf = indices.len() / 3;
    let mut directed: Vec<(u32, u32)> = Vec::with_capacity(nf * 3);
    for t in indices.chunks_exact(3) {
        for k in 0..3 {
            directed.push((t[k], t[(k + 1) % 3]));
        }
    }
    directed.sort_unstable();
    for w in directed.windows(2) {
        assert_ne!(w[0], w[1], "directed edge {:?} used twice", w[0]);
    }
    for &(a, b) in &directed {
        assert_ne!(a, b, "degenerate edge");
        assert!(
            directed.binary_search(&(b, a)).is_ok(),
            "edge {a}-{b} has no opposite"
        );
    }
    let ne = directed.len() / 2;
    // Vertex fans: the triangles around each vertex form one cycle.
    let mut link: Vec<Vec<(u32, u32)>> = vec![Vec::new(); nv];
    for t in indices.chunks_exact(3) {
        for k in 0..3 {
            link[t[k] as usize].push((t[(k + 1) % 3], t[(k + 2) % 3]));
        }
    }
    for (v, l) in link.iter().enumerate() {
        assert!(l.len() >= 3, "vertex {v} has {} triangles", l.len());
        let mut cur = l[0].1;
        let mut steps = 1;
        while cur != l[0].0 {
            let next = l
                .iter()
                .find(|e| e.0 == cur)
                .unwrap_or_else(|| panic!("vertex {v}: open fan"));
            cur = next.1;
            steps += 1;
            assert!(steps <= l.len(), "vertex {v}: fan is not one cycle");
        }
        assert_eq!(steps, l.len(), "vertex {v}: fan is several cycles");
    }
    // One connected component.
    let mut parent: Vec<u32> = (0..nv as u32).collect();
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    for &(a, b) in &directed {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra as usize] = rb;
        }
    }
    let root = find(&mut parent, 0);
    assert!(
        (0..nv as u32).all(|v| find(&mut parent, v) == root),
        "several components"
    );
    nv as i64 - ne as i64 + nf as i64
}

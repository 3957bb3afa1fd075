//! Meshing the zero set of a signed distance field (negative inside) with
//! *surface nets*, at a requested vertex count ([`polygonize`]).
//!
//! The field is sampled on a uniform grid whose spacing is chosen from the
//! requested vertex count: one vertex per sign-changing cell, one quad per
//! sign-changing grid edge, oriented by the edge's sign. Only cells on the
//! surface are visited: the surface is followed from a seed cell across cell
//! faces that change sign, so the result is one connected component and the
//! field is sampled at about two grid points per output vertex. The grid is
//! stored sparsely in blocks of 4³ cells, and each block asks the [`Field`]
//! for an evaluator of its own ([`Field::add_block`]), which may be cheaper
//! there than the whole field.
//!
//! Surface nets is combinatorially the boundary of the union of voxels
//! centred on the inside samples, so its mesh is a closed 2-manifold exactly
//! when the inside samples form a *well-composed* set: no 2×2 face whose
//! inside samples sit on one diagonal only, no 2×2×2 cube with only two
//! opposite corners of one kind (Latecki, "3D well-composed pictures",
//! Graphical Models and Image Processing 59(3), 1997). The rare critical
//! configurations (near saddles) are repaired while the surface is
//! followed, by moving the outside sample nearest the surface inside; the
//! repair only adds samples, so it terminates.
//!
//! Each vertex is then projected onto the zero set by a Newton step along
//! the gradient of the trilinear interpolant of its cell, smoothed twice by a
//! Laplacian step followed by re-projection (reusing that gradient), and kept
//! within a cell of its own; each quad is split along its shorter diagonal.
//! Where that leaves triangles crossing each other (two sheets within a
//! cell), their vertices go back to their plain surface-nets places
//! (`untangle`; a few rounds, then it gives up), so the mesh does not
//! intersect itself.
//! The spacing is calibrated on a quick coarse pass ([`Target`]); vertex
//! counts land within a few percent of the request.

use glam::Vec3;

/// A signed distance field: negative inside, positive outside, about the
/// distance to the surface near it, sampled block by block.
///
/// The extraction numbers its blocks 0, 1, 2, … in the order it meets them,
/// and calls [`add_block`](Field::add_block) once for each before sampling
/// in it; [`eval`](Field::eval) then gets the block a point lies in. A
/// field with nothing to prepare uses `()` as [`Blocks`](Field::Blocks) and
/// ignores both arguments.
pub trait Field {
    /// The field's per-extraction state: its evaluators of the blocks met so
    /// far, and any scratch space.
    type Blocks: Default;

    /// A box `(lo, hi)` holding the whole inside.
    fn bounds(&self) -> (Vec3, Vec3);

    /// Prepares the next block, whose points all lie in the ball of
    /// `radius` around `centre`.
    fn add_block(&self, blocks: &mut Self::Blocks, centre: Vec3, radius: f32);

    /// The field at `p`, a point in the ball of block `block`.
    fn eval(&self, blocks: &mut Self::Blocks, block: usize, p: Vec3) -> f32;
}

/// How fine to mesh: the vertex count to aim for, and what the calibration
/// of the grid spacing needs to know of the surface beforehand.
///
/// The number of surface cells at spacing `h` is modelled as
/// `C (1/h² − 1/H²)`: `C` is 3/2 of the area, and `C/H²` the detail a coarse
/// grid misses, with `H` = [`coarse_falloff`](Target::coarse_falloff).
/// `C` is calibrated on a pass at the spacing that would give about 800
/// cells for [`area_guess`](Target::area_guess).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The vertex count to aim for.
    pub vertices: usize,
    /// A first guess of the surface's area, in the field's units squared.
    pub area_guess: f32,
    /// `H` of the model above, in the field's units (`f32::INFINITY`: a
    /// coarse grid misses nothing).
    pub coarse_falloff: f32,
}

// ---------------------------------------------------------------------------
// Sparse sampling grid and surface following.

/// Block edge, in samples and in cells: `1 << BS_SHIFT`.
const BS_SHIFT: i32 = 2;
const BS: i32 = 1 << BS_SHIFT;
/// Samples (and cells) per block.
const BV: usize = (BS * BS * BS) as usize;
const NONE: u32 = u32::MAX;

/// Corner offsets of a cell; bit 0 is x, bit 1 y, bit 2 z.
const CORNERS: [[i32; 3]; 8] = [
    [0, 0, 0],
    [1, 0, 0],
    [0, 1, 0],
    [1, 1, 0],
    [0, 0, 1],
    [1, 0, 1],
    [0, 1, 1],
    [1, 1, 1],
];
/// The six faces of a cell as corner indices in cyclic order, with the
/// direction of the neighbouring cell across each.
const FACES: [([usize; 4], [i32; 3]); 6] = [
    ([0, 2, 6, 4], [-1, 0, 0]),
    ([1, 3, 7, 5], [1, 0, 0]),
    ([0, 1, 5, 4], [0, -1, 0]),
    ([2, 3, 7, 6], [0, 1, 0]),
    ([0, 1, 3, 2], [0, 0, -1]),
    ([4, 5, 7, 6], [0, 0, 1]),
];
/// The twelve edges of a cell as corner pairs.
const EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// Cell states.
const QUEUED: u8 = 1;
const SURFACE: u8 = 2;
const EMPTY: u8 = 3;

/// The sampling grid of spacing `h` over the field's bounds (with a margin
/// of three cells), stored in blocks of `BV` cells created on first use.
struct CellGrid<'a, F: Field> {
    field: &'a F,
    origin: Vec3,
    h: f32,
    /// Samples per axis.
    n: [i32; 3],
    /// Blocks per axis.
    nb: [i32; 3],
    /// Per block of the grid, its number in creation order (`NONE`: not
    /// created yet).
    block_of: Vec<u32>,
    /// The field's evaluators, one per block.
    blocks: F::Blocks,
    /// Per block, `BV` sample values (NaN until evaluated).
    values: Vec<f32>,
    /// Per block, `BV` cell states (cells named by their lowest corner).
    states: Vec<u8>,
    /// Per block, `BV` cell vertex indices.
    verts: Vec<u32>,
    /// Cells that were ever found on the surface.
    touched: Vec<[i32; 3]>,
}

impl<'a, F: Field> CellGrid<'a, F> {
    fn new(field: &'a F, h: f32) -> Self {
        let margin = 3.0 * h;
        let (lo, hi) = field.bounds();
        let origin = lo - Vec3::splat(margin);
        let size = hi - lo + Vec3::splat(2.0 * margin);
        let n = [0, 1, 2].map(|a| (size[a] / h).ceil() as i32 + 1);
        let nb = n.map(|v| (v + BS - 1) / BS);
        Self {
            field,
            origin,
            h,
            n,
            nb,
            block_of: vec![NONE; (nb[0] * nb[1] * nb[2]) as usize],
            blocks: F::Blocks::default(),
            values: Vec::new(),
            states: Vec::new(),
            verts: Vec::new(),
            touched: Vec::new(),
        }
    }

    fn point(&self, c: [i32; 3]) -> Vec3 {
        self.origin + Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) * self.h
    }

    /// The block holding sample (or cell) `c`, created on first use, and the
    /// slot within it.
    #[inline]
    fn slot(&mut self, c: [i32; 3]) -> (usize, usize) {
        debug_assert!(c.iter().all(|&v| v >= 0));
        let b = c.map(|v| v >> BS_SHIFT);
        let bi = (b[0] + self.nb[0] * (b[1] + self.nb[1] * b[2])) as usize;
        let mut id = self.block_of[bi];
        if id == NONE {
            id = self.new_block(bi, b);
        }
        let m = BS - 1;
        let local = ((c[0] & m) | (c[1] & m) << BS_SHIFT | (c[2] & m) << (2 * BS_SHIFT)) as usize;
        (id as usize, id as usize * BV + local)
    }

    #[cold]
    fn new_block(&mut self, bi: usize, b: [i32; 3]) -> u32 {
        let id = (self.values.len() / BV) as u32;
        self.block_of[bi] = id;
        // The evaluator serves every point in the block's cube (queries use
        // the block they fall in), with a little slack.
        let centre = self.point(b.map(|v| v * BS)) + Vec3::splat(0.5 * BS as f32 * self.h);
        let radius = (0.5 * BS as f32 + 0.1) * self.h * 3f32.sqrt();
        self.field.add_block(&mut self.blocks, centre, radius);
        self.values.extend(std::iter::repeat_n(f32::NAN, BV));
        self.states.extend(std::iter::repeat_n(0u8, BV));
        self.verts.extend(std::iter::repeat_n(NONE, BV));
        id
    }

    fn value(&mut self, c: [i32; 3]) -> f32 {
        let (block, s) = self.slot(c);
        let v = self.values[s];
        if !v.is_nan() {
            return v;
        }
        let p = self.point(c);
        let v = self.field.eval(&mut self.blocks, block, p);
        // Exact zeros would make a sample neither inside nor outside.
        let v = if v == 0.0 { 1e-6 } else { v };
        self.values[s] = v;
        v
    }

    /// The field at any point, through the evaluator of the block there.
    fn field(&mut self, p: Vec3) -> f32 {
        let g = (p - self.origin) / self.h;
        // Truncation is the floor here, negative values being clamped.
        let c = [0, 1, 2].map(|a| (g[a] as i32).clamp(0, self.n[a] - 1));
        let (block, _) = self.slot(c);
        self.field.eval(&mut self.blocks, block, p)
    }

    fn state(&mut self, c: [i32; 3]) -> &mut u8 {
        let (_, s) = self.slot(c);
        &mut self.states[s]
    }

    fn corner_values(&mut self, c: [i32; 3]) -> [f32; 8] {
        CORNERS.map(|o| self.value([c[0] + o[0], c[1] + o[1], c[2] + o[2]]))
    }

    fn in_range(&self, c: [i32; 3]) -> bool {
        (0..3).all(|a| c[a] >= 1 && c[a] < self.n[a] - 2)
    }

    /// Follows the surface from the cell `seed`, repairing critical
    /// configurations, and records its cells in `touched`.
    fn follow(&mut self, seed: [i32; 3]) {
        let mut queue = std::collections::VecDeque::new();
        *self.state(seed) = QUEUED;
        queue.push_back(seed);
        while let Some(c) = queue.pop_front() {
            if *self.state(c) != QUEUED {
                continue;
            }
            let v = self.corner_values(c);
            let mask = (0..8).fold(0u32, |m, i| m | (u32::from(v[i] < 0.0) << i));
            if mask == 0 || mask == 255 {
                *self.state(c) = EMPTY;
                continue;
            }
            if let Some(flip) = critical_flip(mask, &v) {
                let o = CORNERS[flip];
                let p = [c[0] + o[0], c[1] + o[1], c[2] + o[2]];
                let (_, s) = self.slot(p);
                self.values[s] = -0.02 * self.h;
                for d in CORNERS {
                    let cell = [p[0] - d[0], p[1] - d[1], p[2] - d[2]];
                    if self.in_range(cell) {
                        *self.state(cell) = QUEUED;
                        queue.push_back(cell);
                    }
                }
                continue;
            }
            if *self.state(c) != SURFACE {
                self.touched.push(c);
            }
            *self.state(c) = SURFACE;
            for (face, dir) in FACES {
                let inside = face.iter().filter(|&&i| v[i] < 0.0).count();
                if inside == 0 || inside == 4 {
                    continue;
                }
                let nc = [c[0] + dir[0], c[1] + dir[1], c[2] + dir[2]];
                if !self.in_range(nc) {
                    continue;
                }
                let st = self.state(nc);
                if *st == 0 {
                    *st = QUEUED;
                    queue.push_back(nc);
                }
            }
        }
    }

    /// The cell where the grid line through `p` along −Z leaves the inside.
    fn seed_cell(&mut self, p: Vec3) -> [i32; 3] {
        let g = (p - self.origin) / self.h;
        let mut c = [0, 1, 2].map(|a| g[a].round() as i32);
        assert!(self.value(c) < 0.0, "the seed point is outside the surface");
        while self.value([c[0], c[1], c[2] - 1]) < 0.0 {
            c[2] -= 1;
        }
        [c[0], c[1], c[2] - 1]
    }

    /// The cells on the surface, in a fixed order.
    fn surface_cells(&mut self) -> Vec<[i32; 3]> {
        let mut cells = self.touched.clone();
        cells.retain(|&c| *self.state(c) == SURFACE);
        cells.sort_unstable_by_key(|c| (c[2], c[1], c[0]));
        // A cell re-examined after a repair is recorded again.
        cells.dedup();
        cells
    }
}

/// For a cell whose inside corners are `mask`, the outside corner to move
/// inside to remove a critical configuration, if there is one.
fn critical_flip(mask: u32, v: &[f32; 8]) -> Option<usize> {
    let inside = |i: usize| mask & (1 << i) != 0;
    let nearest_outside = |cands: &mut dyn Iterator<Item = usize>| {
        cands
            .filter(|&i| !inside(i))
            .min_by(|&a, &b| v[a].total_cmp(&v[b]).then(a.cmp(&b)))
    };
    for (f, _) in FACES {
        let s = f.map(inside);
        if s[0] == s[2] && s[1] == s[3] && s[0] != s[1] {
            return nearest_outside(&mut f.into_iter());
        }
    }
    let count = mask.count_ones();
    if count == 2 || count == 6 {
        let m = if count == 2 { mask } else { !mask & 255 };
        if [0x81, 0x42, 0x24, 0x18].contains(&m) {
            return nearest_outside(&mut (0..8));
        }
    }
    None
}

// ---------------------------------------------------------------------------
// Mesh extraction.

/// Surface cells per unit area: the mean of |nx| + |ny| + |nz| over
/// directions is 3/2.
const CELLS_PER_AREA: f32 = 1.5;

/// Meshes the zero set of `field` with about `target.vertices` vertices,
/// following the surface from the cell where the grid line through `seed`
/// (a point inside) along −Z leaves the inside. Returns positions and
/// triangle indices (counter-clockwise seen from outside).
///
/// # Panics
///
/// If the field is not negative at the grid point nearest `seed`.
#[must_use]
pub fn polygonize<F: Field>(field: &F, seed: Vec3, target: &Target) -> (Vec<Vec3>, Vec<u32>) {
    let count_at = |h: f32| {
        let mut g = CellGrid::new(field, h);
        let s = g.seed_cell(seed);
        g.follow(s);
        let n = g.surface_cells().len();
        (g, n)
    };
    // The count is about C / h² (C: 3/2 of the area) less the detail a
    // coarse grid misses, modelled as C / H² with H = `coarse_falloff`;
    // calibrate C on a quick coarse pass.
    let t = target.vertices as f32;
    let falloff2 = target.coarse_falloff * target.coarse_falloff;
    let h0 = (CELLS_PER_AREA * target.area_guess / 800.0).sqrt();
    let (_, n0) = count_at(h0);
    let c = n0 as f32 / (1.0 / (h0 * h0) - 1.0 / falloff2);
    let mut h = (c / (t + c / falloff2)).sqrt();
    let (mut grid, n) = count_at(h);
    if (n as f32 / t - 1.0).abs() > 0.08 {
        h *= (n as f32 / t).sqrt();
        (grid, _) = count_at(h);
    }
    extract(&mut grid)
}

fn extract<F: Field>(grid: &mut CellGrid<F>) -> (Vec<Vec3>, Vec<u32>) {
    let h = grid.h;
    let cells = grid.surface_cells();
    let mut positions = Vec::with_capacity(cells.len());
    let mut steps = Vec::with_capacity(cells.len());
    for (i, &c) in cells.iter().enumerate() {
        let (_, s) = grid.slot(c);
        grid.verts[s] = i as u32;
        // Surface nets: the mean of the edge crossings.
        let v = grid.corner_values(c);
        let mut sum = Vec3::ZERO;
        let mut count = 0.0;
        for (a, b) in EDGES {
            if (v[a] < 0.0) != (v[b] < 0.0) {
                let t = v[a] / (v[a] - v[b]);
                let pa = Vec3::from_array(CORNERS[a].map(|x| x as f32));
                let pb = Vec3::from_array(CORNERS[b].map(|x| x as f32));
                sum += pa.lerp(pb, t);
                count += 1.0;
            }
        }
        let local = sum / count;
        positions.push(grid.point(c) + local * h);
        // The gradient of the trilinear interpolant there, for projecting.
        let [x, y, z] = local.to_array();
        let lerp2 = |a: f32, b: f32, c: f32, d: f32, s: f32, t: f32| {
            (a * (1.0 - s) + b * s) * (1.0 - t) + (c * (1.0 - s) + d * s) * t
        };
        let g = Vec3::new(
            lerp2(v[1] - v[0], v[3] - v[2], v[5] - v[4], v[7] - v[6], y, z),
            lerp2(v[2] - v[0], v[3] - v[1], v[6] - v[4], v[7] - v[5], x, z),
            lerp2(v[4] - v[0], v[5] - v[1], v[6] - v[2], v[7] - v[3], x, y),
        ) / h;
        let g2 = g.length_squared();
        steps.push(if g2 > 1e-8 { g / g2 } else { Vec3::ZERO });
    }

    // One quad per sign-changing edge, counter-clockwise seen from outside.
    let mut quads: Vec<[u32; 4]> = Vec::with_capacity(cells.len());
    for &c in &cells {
        let v0 = grid.value(c);
        for a in 0..3 {
            let mut q = c;
            q[a] += 1;
            let v1 = grid.value(q);
            if (v0 < 0.0) == (v1 < 0.0) {
                continue;
            }
            let (b, d) = ((a + 1) % 3, (a + 2) % 3);
            let mut cb = c;
            cb[b] -= 1;
            let mut cbd = cb;
            cbd[d] -= 1;
            let mut cd = c;
            cd[d] -= 1;
            let ids = [c, cb, cbd, cd].map(|cell| {
                let (_, s) = grid.slot(cell);
                grid.verts[s]
            });
            if ids.contains(&NONE) {
                debug_assert!(
                    false,
                    "a cell around a sign-changing edge is not on the surface"
                );
                continue;
            }
            quads.push(if v0 < 0.0 {
                ids
            } else {
                [ids[0], ids[3], ids[2], ids[1]]
            });
        }
    }

    // Neighbours along quad edges (each directed edge occurs once).
    let nv = positions.len();
    let mut offsets = vec![0u32; nv + 1];
    for q in &quads {
        for &a in q {
            offsets[a as usize + 1] += 1;
        }
    }
    for i in 0..nv {
        offsets[i + 1] += offsets[i];
    }
    let mut fill = offsets.clone();
    let mut nbrs = vec![0u32; offsets[nv] as usize];
    for q in &quads {
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            nbrs[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
        }
    }

    // Project, then smooth and re-project, keeping each vertex near its cell.
    let boxes: Vec<(Vec3, Vec3)> = cells
        .iter()
        .map(|&c| {
            let p = grid.point(c);
            (p - Vec3::splat(h), p + Vec3::splat(2.0 * h))
        })
        .collect();
    // Newton steps along the interpolated gradient: the smoothing moves
    // vertices little and mostly along the surface, so its re-projections
    // reuse it.
    let project = |grid: &mut CellGrid<F>, positions: &mut [Vec3]| {
        for ((p, &(lo, hi)), &step) in positions.iter_mut().zip(&boxes).zip(&steps) {
            *p = (*p - step * grid.field(*p)).clamp(lo, hi);
        }
    };
    let raw = positions.clone();
    project(grid, &mut positions);
    let mut next = positions.clone();
    for _ in 0..2 {
        for i in 0..nv {
            let ns = &nbrs[offsets[i] as usize..offsets[i + 1] as usize];
            let mean = ns
                .iter()
                .fold(Vec3::ZERO, |s, &j| s + positions[j as usize])
                / ns.len() as f32;
            next[i] = positions[i].lerp(mean, 0.6);
        }
        std::mem::swap(&mut positions, &mut next);
        project(grid, &mut positions);
    }

    // Split each quad along its shorter diagonal.
    let mut indices = Vec::with_capacity(quads.len() * 6);
    for q in &quads {
        let [a, b, c, d] = q.map(|i| positions[i as usize]);
        if a.distance_squared(c) <= b.distance_squared(d) {
            indices.extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
        } else {
            indices.extend_from_slice(&[q[0], q[1], q[3], q[1], q[2], q[3]]);
        }
    }
    untangle(&mut positions, &indices, &raw);
    (positions, indices)
}

/// Rounds of [`untangle`] before it gives up.
const UNTANGLE_ROUNDS: usize = 4;

/// Where two sheets of the surface pass within a cell of each other (the
/// narrow slot at the bottom of a web between two fingers), projecting and
/// smoothing can pull a vertex through the other sheet. Every vertex of a
/// triangle that meets another (sharing no vertex) goes back to its plain
/// surface-nets position (`raw`: the mean of its cell's edge crossings,
/// inside its own cell); while pairs remain, so do the vertices around
/// those, a ring wider each round.
fn untangle(positions: &mut [Vec3], indices: &[u32], raw: &[Vec3]) {
    let ids: Vec<u32> = (0..positions.len() as u32).collect();
    let mut back = vec![false; positions.len()];
    for round in 0..UNTANGLE_ROUNDS {
        let pairs = crate::geom::intersect::intersecting_pairs(positions, indices, &ids);
        if pairs.is_empty() {
            return;
        }
        for &(a, b) in &pairs {
            for t in [a, b] {
                for k in 0..3 {
                    back[indices[3 * t as usize + k] as usize] = true;
                }
            }
        }
        for _ in 0..round {
            let mut grow = back.clone();
            for t in indices.chunks_exact(3) {
                if t.iter().any(|&v| back[v as usize]) {
                    for &v in t {
                        grow[v as usize] = true;
                    }
                }
            }
            back = grow;
        }
        for (i, p) in positions.iter_mut().enumerate() {
            if back[i] {
                *p = raw[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::testing::check_closed_manifold;

    /// A torus about the z axis (radii `big`, `small`), or with `big = 0`
    /// a ball of radius `small`; nothing prepared per block.
    struct Torus {
        big: f32,
        small: f32,
    }

    impl Field for Torus {
        type Blocks = ();

        fn bounds(&self) -> (Vec3, Vec3) {
            let r = self.big + self.small;
            (Vec3::new(-r, -r, -self.small), Vec3::new(r, r, self.small))
        }

        fn add_block(&self, _: &mut (), _: Vec3, _: f32) {}

        fn eval(&self, _: &mut (), _: usize, p: Vec3) -> f32 {
            let q = glam::Vec2::new(p.truncate().length() - self.big, p.z);
            q.length() - self.small
        }
    }

    fn target(vertices: usize, area: f32) -> Target {
        Target {
            vertices,
            area_guess: area,
            coarse_falloff: f32::INFINITY,
        }
    }

    fn volume(p: &[Vec3], indices: &[u32]) -> f32 {
        indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| p[t[k] as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn a_ball_is_a_closed_sphere_on_its_surface() {
        let ball = Torus {
            big: 0.0,
            small: 10.0,
        };
        let (p, indices) = polygonize(&ball, Vec3::ZERO, &target(3000, 1000.0));
        let ratio = p.len() as f32 / 3000.0;
        assert!((0.85..=1.15).contains(&ratio), "{} vertices", p.len());
        assert_eq!(check_closed_manifold(&p, &indices), 2);
        for q in &p {
            assert!(
                (q.length() - 10.0).abs() < 0.05,
                "vertex at radius {}",
                q.length()
            );
        }
        // Outward orientation: the enclosed volume is positive.
        let v = volume(&p, &indices);
        let exact = 4.0 / 3.0 * std::f32::consts::PI * 1000.0;
        assert!((v / exact - 1.0).abs() < 0.02, "volume {v} vs {exact}");
    }

    #[test]
    fn a_torus_has_genus_one() {
        let torus = Torus {
            big: 10.0,
            small: 3.0,
        };
        let area = 4.0 * std::f32::consts::PI * std::f32::consts::PI * 30.0;
        let (p, indices) = polygonize(&torus, Vec3::new(10.0, 0.0, 0.0), &target(4000, area));
        assert_eq!(check_closed_manifold(&p, &indices), 0);
        let ratio = p.len() as f32 / 4000.0;
        assert!((0.85..=1.15).contains(&ratio), "{} vertices", p.len());
    }

    /// A ball whose blocks record their balls, checking that every sample
    /// lies in the ball of the block it is asked for.
    struct Checked;

    impl Field for Checked {
        type Blocks = Vec<(Vec3, f32)>;

        fn bounds(&self) -> (Vec3, Vec3) {
            (Vec3::splat(-5.0), Vec3::splat(5.0))
        }

        fn add_block(&self, blocks: &mut Self::Blocks, centre: Vec3, radius: f32) {
            blocks.push((centre, radius));
        }

        fn eval(&self, blocks: &mut Self::Blocks, block: usize, p: Vec3) -> f32 {
            let (c, r) = blocks[block];
            assert!(p.distance(c) <= r, "{p} is outside block {block}");
            p.length() - 5.0
        }
    }

    #[test]
    fn samples_lie_in_the_ball_of_their_block() {
        let (p, indices) = polygonize(&Checked, Vec3::ZERO, &target(1500, 300.0));
        assert_eq!(check_closed_manifold(&p, &indices), 2);
    }

    #[test]
    #[should_panic(expected = "outside the surface")]
    fn a_seed_outside_is_refused() {
        let ball = Torus {
            big: 0.0,
            small: 10.0,
        };
        let _ = polygonize(&ball, Vec3::splat(9.0), &target(1000, 1000.0));
    }
}

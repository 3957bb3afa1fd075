//! Keeping the flesh: every phalanx, and the palm, gets back the volume it
//! had at rest after folding and the collision response (the paper has no
//! such stage).
//!
//! A bent sweep turns its cross-sections about the joint; where it turns
//! tighter than the palmar skin lies from the axis, the inner side folds
//! into the flesh and folding removes it; pressed pads are pushed flat by
//! the response. Each takes volume away that a real finger keeps: flesh is
//! nearly incompressible, so what a crease or a contact pushes in bulges
//! out beside it.
//!
//! **Pieces.** A vertex belongs to a phalanx by its main digit and its `t`
//! on that digit's sweep (between the joints at either end; through the
//! weld, so a seam does not split one), or else to the palm (with the back
//! of the hand, the thumb's metacarpal and the wrist). A triangle belongs to
//! a piece when its three vertices do. Each piece's open boundary (its
//! loops, where it meets the next piece) is closed by a fan from each loop's
//! current centroid, so a piece's volume (signed tetrahedra) is kept by a
//! rigid motion of it, and at rest it is the piece's flesh.
//!
//! **Weights.** Each vertex takes a share of the two pieces around its `t`:
//! the weight moves linearly from one phalanx to the next between their
//! middles, and from the palm to the first phalanx over half that
//! phalanx's length either side of the knuckle. The shares are a partition
//! of unity along the digit, so the correction is continuous.
//!
//! **Restoring.** Each update, the pieces' volumes are measured and the
//! deficit (or surplus) of each is given back along the sweep's radial
//! directions (out from the axis, in the cross-sectional plane; out of the
//! tip beyond it). Piece `j` moves its vertices by `s_j` times their share
//! of it; the volume's gradient at each vertex (a third of the area vectors
//! around it) says how much that changes each piece's volume, a small
//! linear system (as many unknowns as pieces) solved for the `s` that
//! gives every piece its rest volume, in the damped least-squares sense
//! ([`DAMP`]): a piece whose skin is nearly all pressed gives back what it
//! can, smoothly, instead of swinging between the bounds of its move.
//! Skin that folding or the response moved is where the flesh is pressed:
//! it stays put (its share fades out over [`PRESSED`] of push, or over
//! [`WIDEN`] of its move where that is more), so the volume comes back as
//! a bulge beside the crease or the contact patch. A Newton step (the linear model
//! built from the volume's gradient) brings every piece close to its rest
//! volume. The pipeline then runs folding and the response once more, the
//! response with a narrow soft zone ([`BULGE_SOFT`]); they take a few
//! percent back where a bulge crosses a crease's plane again, so a second
//! step with the same model follows ([`Flesh::settle`]): every
//! segment ends within two percent of its rest volume.

use glam::{Vec3, Vec3A};

use crate::geom::weld::{boundary_loops, canonical};
use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::sweep::{Sweep, SweepPoint};
use crate::hand::stages::{max_f, smoothstep};

/// Push (by folding or the response) at which a vertex no longer takes a
/// share of its piece's correction, metres.
pub const PRESSED: f32 = 0.0008;

/// Where a vertex's share of a large move fades out: over this fraction of
/// its move in push, when that is more than [`PRESSED`]. A larger one
/// would bulge skin closer to the contacts (more of it crosses them).
pub const WIDEN: f32 = 0.75;

/// The soft zone (metres) of the collision response when it runs again
/// after this stage: narrower than its first pass's
/// ([`crate::hand::stages::fold::SOFT`]), so it moves the skin that crossed
/// into a contact and not the bulge beside it.
pub const BULGE_SOFT: f32 = 0.0005;

/// Damping of the volume solve, as a fraction of how much each piece's
/// own skin, all of it free, changes its volume at rest.
pub const DAMP: f32 = 0.1;

/// The largest correction of one piece in one step, metres along the
/// radial direction.
const MAX_STEP: f32 = 0.002;

/// A boundary edge of a piece, closed by a fan to its loop's centroid.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cap {
    lp: u32,
    a: u32,
    b: u32,
}

/// A vertex's share of the correction: `wa` of piece `a`, `wb` of `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Share {
    vertex: u32,
    /// The piece whose volume the vertex's triangles make.
    own: u32,
    a: u32,
    b: u32,
    wa: f32,
    wb: f32,
    /// Its sweep and where on it, with the unit direction of its offset in
    /// the sweep frame.
    sweep: u8,
    at: SweepPoint,
    radial: Vec3A,
}

impl Share {
    /// Adds this share to the linear model `model` (`m × m`, row-major):
    /// moving pieces `a` and `b` changes its own piece's volume by `g`
    /// (the gradient along its direction, times how free it is) times
    /// their weights.
    fn add_to(&self, model: &mut [f32], m: usize, g: f32) {
        let row = self.own as usize * m;
        model[row + self.a as usize] += self.wa * g;
        model[row + self.b as usize] += self.wb * g;
    }
}

/// The pieces of a hand and the scratch one update uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flesh {
    /// Rest volume of each piece: the phalanges digit by digit, base to
    /// tip, then the palm.
    rest: Vec<f32>,
    /// Triangles piece by piece: piece `k`'s are
    /// `tris[tri_start[k]..tri_start[k + 1]]`.
    tris: Vec<[u32; 3]>,
    tri_start: Vec<u32>,
    caps: Vec<Cap>,
    /// Each boundary loop's piece and number of edges.
    loops: Vec<(u32, u32)>,
    shares: Vec<Share>,
    // Scratch.
    centroid: Vec<Vec3A>,
    volume: Vec<f32>,
    /// Each piece's damping (see [`DAMP`]), square metres.
    damp: Vec<f32>,
    /// The linear model's matrix `M` (pieces × pieces, row-major), and
    /// `MᵀM` plus the damping squared, factored, with its row swaps.
    model: Vec<f32>,
    lu: Vec<f32>,
    pivot: Vec<usize>,
    scale: Vec<f32>,
    before: Vec<Vec3>,
    grad: Vec<Vec3A>,
    dir: Vec<Vec3A>,
    free: Vec<f32>,
    /// Each vertex's push by folding and the response (metres).
    pushed: Vec<f32>,
}

impl Flesh {
    /// Cuts the hand into pieces at rest and measures them.
    #[must_use]
    pub fn new(rest: &[Vec3], indices: &[u32], sweeps: &[Sweep; 5], bindings: &Bindings) -> Flesh {
        let n = rest.len();
        // Joint parameters from the MCP to the tip, and each digit's first
        // phalanx piece.
        let cuts: [Vec<f32>; 5] = std::array::from_fn(|k| {
            let s = &sweeps[k];
            (1..s.digit.joints().len())
                .map(|j| s.joint_param(j))
                .collect()
        });
        let mut first = [0usize; 6];
        for k in 0..5 {
            first[k + 1] = first[k] + cuts[k].len() - 1;
        }
        let palm = first[5];
        let pieces = palm + 1;
        let t_on = |v: usize, k: usize| bindings.to(v, k).map_or(0.0, |b| b.t());
        // Place along digit k: the phalanx index plus the fraction of it
        // (negative before the MCP, in units of the first phalanx).
        let place = |k: usize, t: f32| {
            let c = &cuts[k];
            if t < c[0] {
                return (t - c[0]) / (c[1] - c[0]);
            }
            let i = c.partition_point(|&e| e <= t).clamp(1, c.len() - 1) - 1;
            i as f32 + ((t - c[i]) / (c[i + 1] - c[i])).min(1.0)
        };
        let canon = canonical(rest);
        let piece_of = |v: usize| {
            let v = canon[v] as usize;
            let k = bindings.primary[v].index();
            let x = place(k, t_on(v, k));
            if x < 0.0 {
                palm as u32
            } else {
                (first[k] + (x as usize).min(cuts[k].len() - 2)) as u32
            }
        };
        let mut shares = Vec::with_capacity(n);
        for v in 0..n {
            let k = bindings.primary[v].index();
            let Some(b) = bindings.to(v, k) else {
                continue;
            };
            let last = cuts[k].len() - 2;
            let x = place(k, b.t());
            let (a, bb, wb) = if x < 0.5 {
                // Palm to the first phalanx, across the knuckle.
                let s = smoothstep(x + 0.5);
                (palm, first[k], s)
            } else {
                let y = (x - 0.5).min(last as f32);
                let i = (y.floor() as usize).min(last.saturating_sub(1));
                (
                    first[k] + i,
                    first[k] + (i + 1).min(last),
                    (y - i as f32).clamp(0.0, 1.0),
                )
            };
            shares.push(Share {
                vertex: v as u32,
                own: piece_of(v),
                a: a as u32,
                b: bb as u32,
                wa: 1.0 - wb,
                wb,
                sweep: k as u8,
                at: b.at,
                radial: Vec3A::from(b.local).normalize_or_zero(),
            });
        }
        let mut by_piece: Vec<Vec<[u32; 3]>> = vec![Vec::new(); pieces];
        // A face given twice (through the weld) counts once.
        let mut seen = std::collections::HashSet::new();
        for t in indices.chunks_exact(3) {
            let mut key = [t[0], t[1], t[2]].map(|v| canon[v as usize]);
            key.sort_unstable();
            if !seen.insert(key) {
                continue;
            }
            let p = piece_of(t[0] as usize);
            if t[1..].iter().all(|&v| piece_of(v as usize) == p) {
                by_piece[p as usize].push([t[0], t[1], t[2]]);
            }
        }
        let mut tris = Vec::new();
        let mut tri_start = vec![0u32];
        let mut caps = Vec::new();
        let mut loops = Vec::new();
        for (p, list) in by_piece.iter().enumerate() {
            tris.extend_from_slice(list);
            tri_start.push(tris.len() as u32);
            for lp in boundary_loops(list, &canon) {
                let id = loops.len() as u32;
                loops.push((p as u32, lp.len() as u32));
                caps.extend(lp.into_iter().map(|(a, b)| Cap { lp: id, a, b }));
            }
        }
        let mut out = Flesh {
            rest: vec![0.0; pieces],
            tris,
            tri_start,
            caps,
            centroid: vec![Vec3A::ZERO; loops.len()],
            loops,
            shares,
            volume: vec![0.0; pieces],
            damp: vec![0.0; pieces],
            model: vec![0.0; pieces * pieces],
            lu: vec![0.0; pieces * pieces],
            pivot: vec![0; pieces],
            scale: vec![0.0; pieces],
            before: vec![Vec3::ZERO; n],
            grad: vec![Vec3A::ZERO; n],
            dir: vec![Vec3A::ZERO; n],
            free: vec![0.0; n],
            pushed: vec![0.0; n],
        };
        out.measure(rest, true);
        out.rest.copy_from_slice(&out.volume);
        // How much moving its own skin out changes a piece's volume at rest
        // (the model's diagonal with all skin free), scaled.
        for sh in &out.shares {
            let v = sh.vertex as usize;
            let dir = sweeps[sh.sweep as usize].table.direction(sh.at, sh.radial);
            let g = out.grad[v].dot(dir).max(0.0);
            let own = sh.own;
            let w = if sh.a == own { sh.wa } else { 0.0 } + if sh.b == own { sh.wb } else { 0.0 };
            out.damp[own as usize] += w * g;
        }
        for d in &mut out.damp {
            *d *= DAMP;
        }
        out
    }

    /// Remembers the skin before folding and the response, to tell later
    /// which skin they pressed.
    pub fn mark(&mut self, positions: &[Vec3]) {
        self.before[..positions.len()].copy_from_slice(positions);
    }

    /// Each piece's volume for these positions (into `self.volume`) and,
    /// with `grad`, the volume's gradient at each vertex (into `self.grad`).
    fn measure(&mut self, p: &[Vec3], grad: bool) {
        if grad {
            self.grad.iter_mut().for_each(|g| *g = Vec3A::ZERO);
        }
        let tet = |a: Vec3A, b: Vec3A, c: Vec3A| a.dot(b.cross(c)) / 6.0;
        for (k, w) in self.tri_start.windows(2).enumerate() {
            let mut vol = 0.0;
            for t in &self.tris[w[0] as usize..w[1] as usize] {
                let [ia, ib, ic] = t.map(|i| i as usize);
                let (a, b, c) = (Vec3A::from(p[ia]), Vec3A::from(p[ib]), Vec3A::from(p[ic]));
                vol += tet(a, b, c);
                if grad {
                    let g = (b - a).cross(c - a) / 6.0;
                    self.grad[ia] += g;
                    self.grad[ib] += g;
                    self.grad[ic] += g;
                }
            }
            self.volume[k] = vol;
        }
        self.centroid.iter_mut().for_each(|c| *c = Vec3A::ZERO);
        for cap in &self.caps {
            self.centroid[cap.lp as usize] += Vec3A::from(p[cap.a as usize]);
        }
        for (c, &(_, n)) in self.centroid.iter_mut().zip(&self.loops) {
            *c /= n as f32;
        }
        for cap in &self.caps {
            let o = self.centroid[cap.lp as usize];
            let piece = self.loops[cap.lp as usize].0 as usize;
            let (a, b) = (
                Vec3A::from(p[cap.a as usize]),
                Vec3A::from(p[cap.b as usize]),
            );
            // The fan runs against the piece's own boundary edge.
            self.volume[piece] += tet(o, b, a);
        }
    }

    /// Gives each piece its rest volume back (see the module docs).
    /// Allocates nothing.
    #[inline(never)]
    pub fn apply(&mut self, posed: &Posed, positions: &mut [Vec3]) {
        let sweeps = &posed.sweeps;
        for sh in &self.shares {
            let v = sh.vertex as usize;
            self.dir[v] = sweeps[sh.sweep as usize].table.direction(sh.at, sh.radial);
            // Eased by the push itself: eased by its square (which saved a
            // square root), the share's slope was steeper, and a small
            // change of push moved the bulge up to 2.2 / 1.5 as much (the
            // continuity example's largest move: 1.21 → 1.08 mm; pairs
            // over the presets: default 112 → 103, WebXR 21 → 21).
            let pushed = (positions[v] - self.before[v]).length();
            self.pushed[v] = pushed;
            self.free[v] = 1.0 - smoothstep(pushed / PRESSED);
        }
        self.measure(positions, true);
        self.build();
        self.factor_model();
        self.solve_scale();
        // Where a piece gives back more than [`PRESSED`], a vertex's share
        // fades out over [`WIDEN`] of its move in push: over `PRESSED`
        // alone, a little more push on skin at the edge of a contact would
        // take several times as much bulge off it.
        // The model is linear in the shares: only the pushed skin whose
        // share changes updates it.
        let m = self.rest.len();
        let mut changed = false;
        for sh in &self.shares {
            let v = sh.vertex as usize;
            let pushed = self.pushed[v];
            if pushed == 0.0 {
                continue;
            }
            let bulge = sh.wa * self.scale[sh.a as usize] + sh.wb * self.scale[sh.b as usize];
            let width = WIDEN * bulge.abs();
            if width <= PRESSED {
                continue;
            }
            let free = 1.0 - smoothstep(pushed / width);
            let more = free - self.free[v];
            if more != 0.0 {
                let g = max_f(self.grad[v].dot(self.dir[v]), 0.0) * more;
                sh.add_to(&mut self.model, m, g);
                self.free[v] = free;
                changed = true;
            }
        }
        if changed {
            self.factor_model();
            self.solve_scale();
        }
        self.shift(positions);
    }

    /// One more Newton step with the model of the last [`Flesh::apply`],
    /// after folding and the response have run again. Allocates nothing.
    pub fn settle(&mut self, positions: &mut [Vec3]) {
        self.measure(positions, false);
        self.solve_scale();
        self.shift(positions);
    }

    /// The linear model of the last measure's gradient and the current
    /// free shares: a move `s_j` of piece j's shares changes piece k's
    /// volume by `M_kj s_j`. The gradient changes little over a step or
    /// two: [`Flesh::settle`] keeps the model.
    fn build(&mut self) {
        let m = self.rest.len();
        self.model.iter_mut().for_each(|x| *x = 0.0);
        for sh in &self.shares {
            let v = sh.vertex as usize;
            let g = max_f(self.grad[v].dot(self.dir[v]), 0.0) * self.free[v];
            sh.add_to(&mut self.model, m, g);
        }
    }

    /// Factors the damped normal equations of the model.
    fn factor_model(&mut self) {
        let m = self.rest.len();
        // Damped least squares: `(MᵀM + D²) s = Mᵀ Δ`. Where a piece's free
        // skin can hardly change its volume (nearly all of it pressed), `M`
        // is close to singular and a plain solve would swing its move from
        // one bound to the other for the least change of pose; damped, the
        // move eases to nothing there instead.
        for i in 0..m {
            for j in 0..m {
                let mut x = 0.0;
                for k in 0..m {
                    x += self.model[k * m + i] * self.model[k * m + j];
                }
                self.lu[i * m + j] = x;
            }
            self.lu[i * m + i] += self.damp[i] * self.damp[i];
        }
        factor(&mut self.lu, &mut self.pivot, m);
    }

    /// Each piece's move (into `self.scale`) for the last measured volumes.
    fn solve_scale(&mut self) {
        let m = self.rest.len();
        for i in 0..m {
            self.scale[i] = (0..m)
                .map(|k| self.model[k * m + i] * (self.rest[k] - self.volume[k]))
                .sum();
        }
        solve(&self.lu, &self.pivot, &mut self.scale);
        for x in &mut self.scale {
            *x = x.clamp(-MAX_STEP, MAX_STEP);
        }
    }

    /// Moves every free vertex by its share of the pieces' moves.
    fn shift(&self, positions: &mut [Vec3]) {
        for sh in &self.shares {
            let v = sh.vertex as usize;
            let step = (sh.wa * self.scale[sh.a as usize] + sh.wb * self.scale[sh.b as usize])
                * self.free[v];
            positions[v] += Vec3::from(self.dir[v] * step);
        }
    }
}

/// LU-factors the `m × m` matrix `a` (row-major) in place, with partial
/// pivoting (the row swaps into `pivot`). A piece with no free skin of its
/// own has a zero row: its equation becomes `s_k = 0`.
fn factor(a: &mut [f32], pivot: &mut [usize], m: usize) {
    let scale = (0..m).map(|k| a[k * m + k].abs()).fold(0.0f32, f32::max);
    for k in 0..m {
        if a[k * m + k].abs() <= 1e-6 * scale {
            a[k * m..(k + 1) * m].iter_mut().for_each(|x| *x = 0.0);
            a[k * m + k] = 1.0;
        }
    }
    for k in 0..m {
        let p = (k..m)
            .max_by(|&i, &j| a[i * m + k].abs().total_cmp(&a[j * m + k].abs()))
            .unwrap_or(k);
        pivot[k] = p;
        if p != k {
            for c in 0..m {
                a.swap(k * m + c, p * m + c);
            }
        }
        let d = a[k * m + k];
        if d.abs() < 1e-30 {
            continue;
        }
        for i in k + 1..m {
            let f = a[i * m + k] / d;
            a[i * m + k] = f;
            for c in k + 1..m {
                a[i * m + c] -= f * a[k * m + c];
            }
        }
    }
}

/// Solves `A x = b` in place (`b` becomes `x`) with [`factor`]'s result.
fn solve(lu: &[f32], pivot: &[usize], b: &mut [f32]) {
    let m = b.len();
    for (k, &p) in pivot.iter().enumerate() {
        b.swap(k, p);
    }
    for i in 0..m {
        let mut x = b[i];
        for c in 0..i {
            x -= lu[i * m + c] * b[c];
        }
        b[i] = x;
    }
    for i in (0..m).rev() {
        let mut x = b[i];
        for c in i + 1..m {
            x -= lu[i * m + c] * b[c];
        }
        let d = lu[i * m + i];
        b[i] = if d.abs() < 1e-30 { 0.0 } else { x / d };
    }
}

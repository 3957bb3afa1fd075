//! The palm-control surface (paper §Palm Deformation): a bicubic B-spline
//! surface through 54 palm points that makes the palm bulge instead of
//! crushing when the MCP joints and the thumb's CMC bend, and the palm lines
//! drawn on it (§Palm Lines).
//!
//! **The 54 interpolation points** form a 6 × 9 grid over the palmar skin,
//! chosen from the skeleton: rows from the wrist (`u = 0`) to the MCP line
//! (`u = 1`), columns from the thumb side (`v = 0`) to the little-finger
//! side (`v = 1`). Each is where a ray from the bone plane toward the palm
//! leaves the skin, kept as a point of a skin triangle, so it follows the
//! deformed skin exactly.
//!
//! **The 8 moving points** (Fig. 3(c)) sit in the crush area under the MCP
//! line: two per finger short of its MCP ride with their metacarpal and
//! rise along the palm's normal as the MCP bends. The paper has two more
//! over the thenar, rising as the thumb opposes; on the default hand they sit
//! on the thenar crease (the grid's second column) and lift it, up to
//! 4.4 mm at a grasp, into the thenar skin folding over it (measured on
//! the default hand, with the skin contact judging the thumb against the
//! fingers only: `ok`, `pinch` and a grasp 124 → 102, 139 → 116 and
//! 97 → 58 intersecting pairs without them, and no more crush; moved to
//! the eminence's own column, the grid's border, they still add pairs), so
//! the thenar is carried by the sweeps alone. The other 46 take their
//! sweep-deformed positions; the surface is re-interpolated every update.
//!
//! **Binding, Eq. (2).** Every palm vertex (facing the palm side, projecting
//! inside the domain) is projected once onto the rest surface, `(u, v, d)`,
//! and rebuilt as `V = S(u, v) + d N(u, v)` from precomputed bases, plus a
//! residual: how far the sweeps' own palm is from Eq. (2) on the surface
//! through the sweep-deformed points. With it a palm none of whose joints
//! bend is exactly the sweeps' palm; the surface's change also fades in
//! over a band at the region's border, so the border shows no step.
//!
//! **Palm lines** are strokes in `(u, v)` with a width and a maximum depth,
//! displacing along `−N` by the paper's PalmLineDepth,
//! `Depth_max × Σ (bend / largest bend) × Wgt(V, S)` over the thumb's CMC
//! and the four MCPs ([`Bends`], counted from the rest pose so that rest
//! gives the modelled mesh back), times a smooth profile across the width.
//! The moving points' paths are parametrised the same way.

use glam::{Vec2, Vec3};

use crate::geom::surface::SurfaceBasis;
use crate::geom::{BSplineSurface, SurfaceInterpolation};
use crate::hand::error::HandError;
use crate::hand::model::dof::{self, Bends};
use crate::hand::model::mesh::Mesh;
use crate::hand::model::skeleton::{Digit, JointId, Rig, BONE_START};
use crate::hand::pipeline::Posed;
use crate::hand::stages::binding::Bindings;

/// Rows of the interpolation grid (wrist → MCP line).
pub const ROWS: usize = 6;
/// Columns of the interpolation grid (thumb side → little-finger side).
pub const COLS: usize = 9;
/// Row positions along the palm, denser near the fingers.
const ROW_AT: [f32; ROWS] = [0.0, 0.3, 0.55, 0.72, 0.86, 1.0];
/// How far the last row reaches onto a finger's proximal phalanx.
const BEYOND: f32 = 0.15;

/// Height of the bulge at the end of a moving point's path, as a fraction of
/// the palm's thickness there: the fat pads under the MCP joints rise about
/// a fifth of the palm's thickness in a fist (estimated from photographs of
/// fists, as the paper's authors did from anatomy; not a measured figure).
const RISE: [f32; 2] = [0.12, 0.2];

/// Width (in `u`, `v`) of the band along the palm region's border over which
/// the surface's result fades in; narrower along the MCP line, where the
/// crush the surface removes is.
const BAND: f32 = 0.2;
/// See [`BAND`].
const BAND_MCP: f32 = 0.3;

/// The largest accepted line width and depth (metres).
pub const MAX_LINE_WIDTH: f32 = 0.01;
/// See [`MAX_LINE_WIDTH`].
pub const MAX_LINE_DEPTH: f32 = 0.005;
/// Spacing (in `(u, v)`) a stroke is resampled to.
const STROKE_STEP: f32 = 0.01;
/// The most points a line keeps: a stroke longer than
/// `MAX_LINE_POINTS × STROKE_STEP` (2.5 palm widths; a wiggly one) is
/// resampled more coarsely.
pub const MAX_LINE_POINTS: usize = 256;
/// How many default creases a palm has ([`default_creases`]).
pub const CREASES: usize = 3;
/// The most palm lines a hand holds (its default creases included), so that
/// every state string [`crate::hand::io::state::encode`] writes fits its limit.
pub const MAX_LINES: usize = 15;

/// A point on the skin: a triangle's corners and barycentric weights.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SkinPoint {
    corners: [u32; 3],
    weights: [f32; 3],
}

impl SkinPoint {
    fn at(&self, p: &[Vec3]) -> Vec3 {
        p[self.corners[0] as usize] * self.weights[0]
            + p[self.corners[1] as usize] * self.weights[1]
            + p[self.corners[2] as usize] * self.weights[2]
    }
}

/// A moving interpolation point and its path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPoint {
    /// Grid index (`row * COLS + col`).
    pub node: usize,
    /// The finger whose MCP's bending raises it.
    pub digit: Digit,
    /// Rest position in the frame of the bone it rides with.
    local: Vec3,
    /// Rise at the end of the path, in that frame.
    rise: Vec3,
    /// The bone it rides with: its finger's metacarpal.
    bone: usize,
    /// How much of its skin point its own digit's sweep carries: where
    /// another digit (the thumb, at the web) also moves it, only this share
    /// of the sweeps' displacement is the crush to correct.
    own: f32,
}

/// A palm vertex bound by Eq. (2).
#[derive(Debug, Clone, Copy)]
struct PalmVertex {
    vertex: u32,
    basis: SurfaceBasis,
    d: f32,
    /// Its sweep weights (thumb … little), for PalmLineDepth.
    weights: [f32; 5],
    /// Σ over lines of depth × profile: the depth at full activation.
    line: f32,
    /// `(u, v)`.
    uv: Vec2,
    /// How much of the surface's result it takes (1 inside, fading to 0 at
    /// the palm region's border and where the thumb carries the skin).
    blend: f32,
}

/// A palm line: a stroke on the palm surface.
#[derive(Debug, Clone, PartialEq)]
pub struct PalmLine {
    /// Its id.
    pub id: u32,
    /// Points in `(u, v)`, resampled evenly.
    pub points: Vec<Vec2>,
    /// Half-width of the valley, metres.
    pub width: f32,
    /// Maximum depth (`Depth_max`), metres.
    pub depth: f32,
}

/// The palm-control surface of one hand.
#[derive(Debug, Clone)]
pub struct Palm {
    nodes: Vec<SkinPoint>,
    moving: Vec<MovingPoint>,
    is_moving: [bool; ROWS * COLS],
    interp: SurfaceInterpolation,
    surface: BSplineSurface,
    /// The same surface through all 54 points at their sweep-deformed
    /// positions: what Eq. (2) would give for the sweeps' own palm.
    sweep_surface: BSplineSurface,
    rest_surface: BSplineSurface,
    grid: Vec<Vec3>,
    sweep_grid: Vec<Vec3>,
    vertices: Vec<PalmVertex>,
    /// Orientation of `S_u × S_v` relative to the palm's outward normal.
    sign: f32,
    lines: Vec<PalmLine>,
    next_id: u32,
    /// For PalmLineDepth and the moving paths, thumb first: the joint (an
    /// index into [`Digit::joints`]) and its largest bend.
    activation: [(usize, f32); 5],
}

fn first_hit(mesh: &Mesh, origin: Vec3, dir: Vec3) -> Option<(f32, SkinPoint)> {
    let mut best: Option<(f32, SkinPoint)> = None;
    let p = &mesh.positions;
    for tri in mesh.indices.chunks_exact(3) {
        let (a, b, c) = (p[tri[0] as usize], p[tri[1] as usize], p[tri[2] as usize]);
        // Möller–Trumbore.
        let (e1, e2) = (b - a, c - a);
        let h = dir.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-14 {
            continue;
        }
        let s = origin - a;
        let w1 = s.dot(h) / det;
        if !(0.0..=1.0).contains(&w1) {
            continue;
        }
        let q = s.cross(e1);
        let w2 = dir.dot(q) / det;
        if w2 < 0.0 || w1 + w2 > 1.0 {
            continue;
        }
        let t = e2.dot(q) / det;
        if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((
                t,
                SkinPoint {
                    corners: [tri[0], tri[1], tri[2]],
                    weights: [1.0 - w1 - w2, w1, w2],
                },
            ));
        }
    }
    best
}

fn smooth(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Smooth valley profile across a line: 1 on the line, 0 at `width`.
fn profile(dist: f32, width: f32) -> f32 {
    let s = (dist / width).clamp(0.0, 1.0);
    let a = 1.0 - s * s;
    a * a
}

impl Palm {
    /// Builds the palm surface of a hand at rest: chooses the grid, binds the
    /// palm vertices. `weights` gives each vertex's sweep weights.
    pub fn new(
        mesh: &Mesh,
        rig: &Rig,
        bindings: &Bindings,
        normals: &[f32],
    ) -> Result<Palm, HandError> {
        let rest = &rig.rest_pose;
        use JointId::*;
        let j = |id: JointId| rig.rest_joints.get(id);
        let hand = rig.hand;
        let z = hand.z_axis();
        let wrist = hand.origin;
        let (i, m, r, l) = (j(IndexMcp), j(MiddleMcp), j(RingMcp), j(LittleMcp));
        // The last row reaches onto the fingers' bases (a quarter of the
        // proximal phalanx past each MCP; the webs between them a tenth), so
        // that the crush the surface removes, which is worst right at the
        // MCP line, lies inside the surface and not on its border.
        let on = |mcp: JointId, pip: JointId, f: f32| j(mcp) + (j(pip) - j(mcp)) * f;
        let web = |a: JointId, ap: JointId, b: JointId, bp: JointId| {
            (on(a, ap, 0.1) + on(b, bp, 0.1)) * 0.5
        };
        let distal = [
            on(IndexMcp, IndexPip, 0.1) + (i - m) * 0.45,
            on(IndexMcp, IndexPip, BEYOND),
            web(IndexMcp, IndexPip, MiddleMcp, MiddlePip),
            on(MiddleMcp, MiddlePip, BEYOND),
            web(MiddleMcp, MiddlePip, RingMcp, RingPip),
            on(RingMcp, RingPip, BEYOND),
            web(RingMcp, RingPip, LittleMcp, LittlePip),
            on(LittleMcp, LittlePip, BEYOND),
            on(LittleMcp, LittlePip, 0.1) + (l - r) * 0.45,
        ];
        let y = hand.y_axis();
        let reach = (m - wrist).dot(y);
        let mut nodes = Vec::with_capacity(ROWS * COLS);
        let mut rest_grid = Vec::with_capacity(ROWS * COLS);
        let mut thickness = [0.0f32; ROWS * COLS];
        for (row, &f) in ROW_AT.iter().enumerate() {
            for (col, &d) in distal.iter().enumerate() {
                // The palm narrows toward the wrist.
                let lateral = (d - wrist) - y * (d - wrist).dot(y);
                let proximal = wrist + y * (0.1 * reach) + lateral * 0.8;
                let mut mid = proximal.lerp(d, f);
                let centre = (wrist + y * (0.1 * reach)).lerp(m, f);
                // An edge column may start just outside a slim palm: step in
                // toward the centre line until the point is under the skin.
                let mut hits = None;
                for _ in 0..8 {
                    if let (Some(up), Some(down)) =
                        (first_hit(mesh, mid, z), first_hit(mesh, mid, -z))
                    {
                        hits = Some((up, down));
                        break;
                    }
                    mid = mid.lerp(centre, 0.15);
                }
                let Some(((t_up, sp), (t_down, _))) = hits else {
                    return Err(HandError::NotAHand(format!(
                        "no palm skin in front of the palm's point {row},{col}: the mesh does not cover the palm"
                    )));
                };
                thickness[row * COLS + col] = t_up + t_down;
                rest_grid.push(sp.at(&mesh.positions));
                nodes.push(sp);
            }
        }
        let interp = SurfaceInterpolation::chord_length(&rest_grid, ROWS, COLS);
        let surface = BSplineSurface::interpolate(&interp, &rest_grid);
        let sign = if surface.normal(0.5, 0.5).dot(z) >= 0.0 {
            1.0
        } else {
            -1.0
        };

        // Moving points: two per finger short of its MCP.
        let mut moving = Vec::with_capacity(8);
        let mut is_moving = [false; ROWS * COLS];
        for (k, digit) in Digit::FINGERS.iter().enumerate() {
            let col = 1 + 2 * k;
            for (n, row) in [3usize, 4].into_iter().enumerate() {
                let node = row * COLS + col;
                let bone = BONE_START[digit.index()];
                let frame = rig.rest_frames[bone];
                let rise = surface.normal(interp.u_params()[row], interp.v_params()[col])
                    * sign
                    * RISE[n]
                    * thickness[node];
                let sp = nodes[node];
                let own: f32 = (0..3)
                    .map(|c| {
                        let w = bindings
                            .to(sp.corners[c] as usize, digit.index())
                            .map_or(0.0, |b| b.weight);
                        sp.weights[c] * w
                    })
                    .sum();
                moving.push(MovingPoint {
                    node,
                    digit: *digit,
                    local: frame.to_local(rest_grid[node]),
                    rise: frame.dir_to_local(rise),
                    bone,
                    own,
                });
                is_moving[node] = true;
            }
        }
        // Palm vertices: facing the palm side, projecting inside the domain,
        // within the palm's half thickness of the surface.
        let mut sorted = thickness;
        sorted.sort_by(f32::total_cmp);
        let half = 0.5 * sorted[ROWS * COLS / 2];
        let mut vertices = Vec::new();
        // Only skin near the grid can project inside it within `half`.
        let (lo, hi) = rest_grid.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let (lo, hi) = (lo - Vec3::splat(half), hi + Vec3::splat(half));
        for (v, &p) in mesh.positions.iter().enumerate() {
            let n = Vec3::from_slice(&normals[3 * v..3 * v + 3]);
            let facing = n.dot(z);
            if facing < 0.2 || p.cmplt(lo).any() || p.cmpgt(hi).any() {
                continue;
            }
            let (u, w, d) = surface.project(p);
            let inside = u > 1e-4 && u < 1.0 - 1e-4 && w > 1e-4 && w < 1.0 - 1e-4;
            if !inside || d.abs() > half {
                continue;
            }
            let basis = surface.basis_at(u, w);
            let mut weights = [0.0; 5];
            for b in bindings.of(v) {
                weights[b.sweep as usize] = b.weight;
            }
            let d = d * sign;
            // Fade in from the border (a band of BAND in u, v).
            let edge = (u / BAND)
                .min((1.0 - u) / BAND_MCP)
                .min(w / BAND)
                .min((1.0 - w) / BAND);

            // The fade depends on (u, v) only, smooth over the skin, so
            // neighbours take nearly the same share.
            let blend = smooth(edge);
            if blend <= 0.0 {
                continue;
            }
            vertices.push(PalmVertex {
                vertex: v as u32,
                basis,
                d,
                weights,
                line: 0.0,
                uv: Vec2::new(u, w),
                blend,
            });
        }
        // The paper's joints: the thumb's CMC and the fingers' MCPs.
        let activation = Digit::ALL.map(|d| {
            let k = if d == Digit::Thumb { 0 } else { 1 };
            let i = dof::closing_dof(d, k).expect("a DOF of the paper's formula");
            (k, dof::DOFS[i].max_deg.to_radians() - rest[i])
        });
        Ok(Palm {
            nodes,
            moving,
            is_moving,
            rest_surface: surface.clone(),
            sweep_surface: surface.clone(),
            surface,
            interp,
            sweep_grid: rest_grid.clone(),
            grid: rest_grid,
            vertices,
            sign,
            lines: Vec::new(),
            next_id: 1,
            activation,
        })
    }

    /// Number of vertices bound to the palm surface.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// Indices of the palm vertices.
    pub fn vertex_indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.vertices.iter().map(|v| v.vertex as usize)
    }

    /// The moving points.
    #[must_use]
    pub fn moving(&self) -> &[MovingPoint] {
        &self.moving
    }

    /// Whether grid point `i` moves on its own path.
    #[must_use]
    pub fn is_moving(&self, i: usize) -> bool {
        self.is_moving[i]
    }

    /// The current interpolation points, row by row.
    #[must_use]
    pub fn grid(&self) -> &[Vec3] {
        &self.grid
    }

    /// The current surface.
    #[must_use]
    pub fn surface(&self) -> &BSplineSurface {
        &self.surface
    }

    /// The point and outward (palmar) unit normal of the current surface at
    /// a precomputed basis.
    #[must_use]
    pub fn point_normal(&self, basis: &SurfaceBasis) -> (Vec3, Vec3) {
        let (s, n, _) = self.point_normal_area(basis);
        (s, n)
    }

    /// [`Palm::point_normal`] and the surface's area element there
    /// (`|∂S/∂u × ∂S/∂v|`, square metres per unit of `(u, v)`): where it is
    /// small the surface is crumpled and its normal turns fast.
    #[must_use]
    pub fn point_normal_area(&self, basis: &SurfaceBasis) -> (Vec3, Vec3, f32) {
        self.oriented(self.surface.eval_basis(basis))
    }

    /// A surface point and its partial derivatives as the point, the
    /// outward unit normal and the area element.
    fn oriented(&self, (s, su, sv): (Vec3, Vec3, Vec3)) -> (Vec3, Vec3, f32) {
        let c = su.cross(sv);
        (s, c.normalize_or_zero() * self.sign, c.length())
    }

    /// The point and outward unit normal of the rest surface at a basis.
    #[must_use]
    pub fn rest_point_normal(&self, basis: &SurfaceBasis) -> (Vec3, Vec3) {
        let (s, n, _) = self.rest_point_normal_area(basis);
        (s, n)
    }

    /// [`Palm::point_normal_area`] on the rest surface.
    #[must_use]
    pub fn rest_point_normal_area(&self, basis: &SurfaceBasis) -> (Vec3, Vec3, f32) {
        self.oriented(self.rest_surface.eval_basis(basis))
    }

    /// The palm vertices with their `(u, v)` on the surface.
    pub fn vertex_uvs(&self) -> impl Iterator<Item = (usize, Vec2)> + '_ {
        self.vertices.iter().map(|v| (v.vertex as usize, v.uv))
    }

    /// Re-interpolates the surface through its 54 skin points where they are
    /// now, without moving any point on its own path: the surface of a palm
    /// deformed by the sweeps alone. Allocates nothing.
    pub fn track(&mut self, positions: &[Vec3]) {
        for (i, node) in self.nodes.iter().enumerate() {
            self.grid[i] = node.at(positions);
        }
        self.surface.update(&self.interp, &self.grid);
    }

    /// The lines.
    #[must_use]
    pub fn lines(&self) -> &[PalmLine] {
        &self.lines
    }

    /// How far each joint of PalmLineDepth is bent, in `[0, 1]` of its
    /// largest bend: the thumb's CMC, then the index … little MCPs.
    #[must_use]
    pub fn joint_activation(&self, bends: &Bends) -> [f32; 5] {
        let mut out = [0.0; 5];
        for (o, (d, &(k, most))) in out.iter_mut().zip(Digit::ALL.iter().zip(&self.activation)) {
            if most > 0.0 {
                *o = (bends.past_rest(*d, k) / most).clamp(0.0, 1.0);
            }
        }
        out
    }

    /// The sweep weights of the palm vertices, with their mesh indices and
    /// their line depth at full activation.
    pub fn line_weights(&self) -> impl Iterator<Item = (usize, [f32; 5], f32)> + '_ {
        self.vertices
            .iter()
            .map(|v| (v.vertex as usize, v.weights, v.line))
    }

    /// Deforms the palm: moves the interpolation points (46 from the skin,
    /// 8 on their paths), re-interpolates the surface and rebuilds every
    /// palm vertex by Eq. (2), minus its palm-line depth. Allocates nothing.
    pub fn update(&mut self, posed: &Posed, positions: &mut [Vec3]) {
        let frames = &posed.frames;
        for (i, node) in self.nodes.iter().enumerate() {
            self.sweep_grid[i] = node.at(positions);
        }
        self.grid.copy_from_slice(&self.sweep_grid);
        let activation = self.joint_activation(&posed.bends);
        for m in &self.moving {
            let s = smooth(activation[m.digit.index()]);
            let swept = self.sweep_grid[m.node];
            // From the sweep-deformed point toward the predefined end of the
            // path as the joint bends. The sweeps crush the palm inward:
            // correct the depth along the palm's normal only, and leave the
            // skin's sideways motion (the thumb pulls on the web) to the
            // sweeps.
            let frame = &frames[m.bone];
            let normal = frame.dir_to_world(m.rise).normalize_or_zero();
            let end =
                swept + normal * ((frame.to_world(m.local + m.rise) - swept).dot(normal) * m.own);
            self.grid[m.node] = swept.lerp(end, s);
        }
        self.rebuild(&activation, positions);
    }

    /// Re-interpolates the surface through `grid` and the sweeps' surface
    /// through `sweep_grid`, and rebuilds every palm vertex by Eq. (2) on
    /// them, minus its palm-line depth at `activation`.
    fn rebuild(&mut self, activation: &[f32; 5], positions: &mut [Vec3]) {
        self.surface.update(&self.interp, &self.grid);
        self.sweep_surface.update(&self.interp, &self.sweep_grid);
        for pv in &self.vertices {
            let (s1, su1, sv1) = self.surface.eval_basis(&pv.basis);
            let (s0, su0, sv0) = self.sweep_surface.eval_basis(&pv.basis);
            let n1 = su1.cross(sv1).normalize_or_zero() * self.sign;
            let n0 = su0.cross(sv0).normalize_or_zero() * self.sign;
            let mut depth = 0.0;
            if pv.line > 0.0 {
                let a: f32 = (0..5).map(|k| activation[k] * pv.weights[k]).sum();
                depth = pv.line * a;
            }
            // Eq. (2) on the posed surface, plus what the sweeps' palm differs
            // from Eq. (2) on the surface through its own points: zero where
            // the surface follows the sweeps, and all of the sweeps' palm
            // when no palm joint bends.
            let p = &mut positions[pv.vertex as usize];
            *p += ((s1 + n1 * pv.d) - (s0 + n0 * pv.d)) * pv.blend - n1 * depth;
        }
    }

    /// Adds a line: `uv` are stroke points in `[0, 1]²` (points outside are
    /// clipped into it), `width` the valley's half-width and `depth` its
    /// maximum depth, in metres. Returns its id.
    pub fn add_line(&mut self, uv: &[Vec2], width: f32, depth: f32) -> Result<u32, HandError> {
        self.check_line(uv, width, depth)?;
        Ok(self.push_line(resample(uv), width, depth))
    }

    /// Adds a line whose points are already resampled (a decoded state):
    /// kept as they are, clipped into `[0, 1]²`, so encoding the hand again
    /// gives the same string.
    pub fn add_line_as_is(
        &mut self,
        points: &[Vec2],
        width: f32,
        depth: f32,
    ) -> Result<u32, HandError> {
        self.check_line(points, width, depth)?;
        // Longer lines (from a string an older build wrote) are resampled.
        let points = if points.len() > MAX_LINE_POINTS {
            resample(points)
        } else {
            points
                .iter()
                .map(|p| p.clamp(Vec2::ZERO, Vec2::ONE))
                .collect()
        };
        Ok(self.push_line(points, width, depth))
    }

    fn check_line(&self, uv: &[Vec2], width: f32, depth: f32) -> Result<(), HandError> {
        if self.lines.len() >= MAX_LINES {
            return Err(HandError::InvalidArgument(format!(
                "the palm holds at most {MAX_LINES} lines (its creases included); remove one first"
            )));
        }
        if uv.len() < 2 {
            return Err(HandError::InvalidArgument(format!(
                "a palm line needs at least 2 points, got {}",
                uv.len()
            )));
        }
        if let Some(i) = uv.iter().position(|p| !p.is_finite()) {
            return Err(HandError::NotFinite(format!(
                "palm line point {i} is {}",
                uv[i]
            )));
        }
        if !(width.is_finite() && width > 0.0 && width <= MAX_LINE_WIDTH) {
            return Err(HandError::InvalidArgument(format!(
                "palm line width {width} m is outside (0, {MAX_LINE_WIDTH}] m"
            )));
        }
        if !(depth.is_finite() && depth > 0.0 && depth <= MAX_LINE_DEPTH) {
            return Err(HandError::InvalidArgument(format!(
                "palm line depth {depth} m is outside (0, {MAX_LINE_DEPTH}] m"
            )));
        }
        Ok(())
    }

    fn push_line(&mut self, points: Vec<Vec2>, width: f32, depth: f32) -> u32 {
        let id = self.next_id;
        self.next_id += 1;
        self.lines.push(PalmLine {
            id,
            points,
            width,
            depth,
        });
        self.refresh_lines();
        id
    }

    /// Removes a line by id.
    pub fn remove_line(&mut self, id: u32) -> Result<(), HandError> {
        let i = self.lines.iter().position(|l| l.id == id).ok_or_else(|| {
            HandError::InvalidArgument(format!("there is no palm line with id {id}"))
        })?;
        self.lines.remove(i);
        self.refresh_lines();
        Ok(())
    }

    /// Removes every line.
    pub fn clear_lines(&mut self) {
        self.lines.clear();
        self.refresh_lines();
    }

    /// Recomputes each vertex's full-activation line depth, measuring the
    /// distance to each stroke on the rest surface, in metres.
    fn refresh_lines(&mut self) {
        let rest = &self.rest_surface;
        let strokes: Vec<(Vec<Vec3>, f32, f32)> = self
            .lines
            .iter()
            .map(|l| {
                (
                    l.points.iter().map(|p| rest.eval(p.x, p.y)).collect(),
                    l.width,
                    l.depth,
                )
            })
            .collect();
        for pv in &mut self.vertices {
            let p = rest.eval(pv.uv.x, pv.uv.y);
            let mut depth = 0.0f32;
            for (pts, width, d) in &strokes {
                let mut dist = f32::INFINITY;
                for w in pts.windows(2) {
                    let ab = w[1] - w[0];
                    let s = ((p - w[0]).dot(ab) / ab.length_squared().max(1e-20)).clamp(0.0, 1.0);
                    dist = dist.min((w[0] + ab * s - p).length());
                }
                depth = depth.max(d * profile(dist, *width));
            }
            pv.line = depth;
        }
    }

    /// The `(u, v)` where a ray first meets the current palm surface.
    #[must_use]
    pub fn pick(&self, origin: Vec3, dir: Vec3) -> Option<Vec2> {
        if !origin.is_finite() || !dir.is_finite() || dir.length_squared() == 0.0 {
            return None;
        }
        self.surface
            .raycast(origin, dir.normalize())
            .map(|(u, v, _)| Vec2::new(u, v))
    }
}

/// Clips a stroke into `[0, 1]²` and resamples it at even spacing along its
/// length, so a line drawn fast (few points) or slow (many) is the same.
fn resample(uv: &[Vec2]) -> Vec<Vec2> {
    let pts: Vec<Vec2> = uv.iter().map(|p| p.clamp(Vec2::ZERO, Vec2::ONE)).collect();
    let length: f32 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    if length < 1e-6 {
        return vec![pts[0], pts[0]];
    }
    let n = ((length / STROKE_STEP).ceil() as usize).clamp(1, MAX_LINE_POINTS - 1);
    let mut out = Vec::with_capacity(n + 1);
    let mut seg = 0;
    let mut walked = 0.0;
    for k in 0..=n {
        let target = length * k as f32 / n as f32;
        while seg + 1 < pts.len() - 1 && walked + (pts[seg + 1] - pts[seg]).length() < target {
            walked += (pts[seg + 1] - pts[seg]).length();
            seg += 1;
        }
        let l = (pts[seg + 1] - pts[seg]).length();
        let f = if l > 0.0 {
            ((target - walked) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(pts[seg].lerp(pts[seg + 1], f));
    }
    out
}

/// The three major creases of a palm, as strokes in `(u, v)` of the grid
/// (`u` wrist → MCP line, `v` thumb side → little-finger side): the thenar
/// crease curving around the thumb's base, and the proximal and distal
/// transverse creases.
#[must_use]
pub fn default_creases() -> [Vec<Vec2>; CREASES] {
    let v = |pts: &[(f32, f32)]| {
        pts.iter()
            .map(|&(u, v)| Vec2::new(u, v))
            .collect::<Vec<_>>()
    };
    [
        v(&[
            (0.86, 0.14),
            (0.7, 0.24),
            (0.5, 0.3),
            (0.3, 0.34),
            (0.1, 0.4),
        ]),
        v(&[(0.84, 0.1), (0.78, 0.3), (0.7, 0.5), (0.62, 0.7)]),
        v(&[(0.8, 0.95), (0.86, 0.75), (0.9, 0.55), (0.93, 0.38)]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::model::mesh::{compute_normals, WeldMap};
    use crate::hand::model::skeleton::Side;
    use crate::hand::model::synthetic;
    use crate::hand::stages::binding;
    use crate::hand::Hand;
    use glam::{Quat, Vec3A};

    /// Height of the planar palm of [`plane_hand`].
    const PLANE: f32 = 0.012;

    /// Appends an `n × n` sheet over `[x0, x1] × [y0, y1]` at height
    /// `z(x, y)`, with the normal `normal` at every vertex.
    fn sheet(
        mesh: &mut Mesh,
        normals: &mut Vec<f32>,
        (x0, x1, y0, y1): (f32, f32, f32, f32),
        n: u32,
        z: impl Fn(f32, f32) -> f32,
        normal: Vec3,
    ) {
        let base = mesh.positions.len() as u32;
        for iy in 0..n {
            for ix in 0..n {
                let x = x0 + (x1 - x0) * ix as f32 / (n - 1) as f32;
                let y = y0 + (y1 - y0) * iy as f32 / (n - 1) as f32;
                mesh.positions.push(Vec3::new(x, y, z(x, y)));
                normals.extend_from_slice(&normal.to_array());
            }
        }
        let at = |x: u32, y: u32| base + y * n + x;
        for iy in 0..n - 1 {
            for ix in 0..n - 1 {
                let (p00, p10, p01, p11) = (
                    at(ix, iy),
                    at(ix + 1, iy),
                    at(ix, iy + 1),
                    at(ix + 1, iy + 1),
                );
                mesh.indices
                    .extend_from_slice(&[p00, p10, p11, p00, p11, p01]);
            }
        }
    }

    /// The synthetic skeleton with a planar palm: the plane `z = PLANE`
    /// (normal `+z`, the hand's palm side) under the whole grid, a bumpy
    /// patch of skin 1–4 mm above it (bound at `d > 0`), and a back plane
    /// behind the bones. Returns the mesh, its rig and its normals.
    fn plane_hand() -> (Mesh, Rig, Vec<f32>) {
        let j = synthetic::joints();
        let rig = Rig::new(&j, Some(Side::Right)).unwrap();
        let mut mesh = Mesh {
            positions: Vec::new(),
            indices: Vec::new(),
            uvs: None,
            skin: None,
        };
        let mut normals = Vec::new();
        let (wide, patch) = ((-0.06, 0.06, -0.03, 0.13), (-0.02, 0.02, 0.02, 0.08));
        sheet(&mut mesh, &mut normals, wide, 31, |_, _| PLANE, Vec3::Z);
        let bump = |x: f32, y: f32| {
            PLANE + 0.001 + 0.003 * ((60.0 * x).cos() * (40.0 * (y - 0.05)).cos()).abs()
        };
        sheet(&mut mesh, &mut normals, patch, 13, bump, Vec3::Z);
        sheet(&mut mesh, &mut normals, wide, 11, |_, _| -0.011, -Vec3::Z);
        (mesh, rig, normals)
    }

    fn palm_of(mesh: &Mesh, rig: &Rig, normals: &[f32]) -> Palm {
        let b = binding::bind(&mesh.positions, &Posed::rest(rig).sweeps);
        Palm::new(mesh, rig, &b, normals).unwrap()
    }

    /// `(name, rest mesh, rig, palm without lines)`: the plane hand, the
    /// synthetic hand and the default hand.
    fn hands() -> Vec<(&'static str, Mesh, Rig, Palm)> {
        let (pm, pr, pn) = plane_hand();
        let plane = palm_of(&pm, &pr, &pn);
        let j = synthetic::joints();
        let (sm, sr) = (
            synthetic::mesh(&j),
            Rig::new(&j, Some(Side::Right)).unwrap(),
        );
        let n = sm.positions.len();
        let mut sn = vec![0.0; 3 * n];
        let weld = WeldMap::new(&sm.positions);
        compute_normals(
            &sm.positions,
            &sm.indices,
            &weld,
            &mut vec![Vec3A::ZERO; n],
            &mut sn,
        );
        let synthetic = palm_of(&sm, &sr, &sn);
        let h = Hand::default_hand(Side::Right, 2000).unwrap();
        let mut default = h.pipeline().palm.clone();
        default.clear_lines();
        let out = vec![
            ("plane", pm, pr, plane),
            ("synthetic", sm, sr, synthetic),
            ("default", h.rest_mesh().clone(), h.rig().clone(), default),
        ];
        for (name, _, _, palm) in &out {
            assert!(
                palm.vertex_count() > 50,
                "{name}: {} palm vertices",
                palm.vertex_count()
            );
        }
        out
    }

    /// Every palm vertex of the plane hand projects to its foot on the
    /// plane, with the plane's normal and its height above the plane as
    /// `d`. Measured: the foot within 1.5e-8 m, the normal within 7.8e-7,
    /// `d` within 2.7e-9 m (up to 4 mm).
    #[test]
    fn on_a_plane_eq2_is_the_plane_plus_d_along_its_normal() {
        let (mesh, rig, normals) = plane_hand();
        let palm = palm_of(&mesh, &rig, &normals);
        assert!(
            palm.vertex_count() > 300,
            "{} palm vertices",
            palm.vertex_count()
        );
        let mut above = 0;
        for pv in &palm.vertices {
            let v = mesh.positions[pv.vertex as usize];
            let (s, n) = palm.rest_point_normal(&pv.basis);
            let what = format!("{v}: uv {} d {}, S {s} N {n}", pv.uv, pv.d);
            assert!(
                pv.uv.cmpge(Vec2::ZERO).all() && pv.uv.cmple(Vec2::ONE).all(),
                "{what}"
            );
            assert!((s - Vec3::new(v.x, v.y, PLANE)).length() < 1e-6, "{what}");
            assert!((n - Vec3::Z).length() < 1e-5, "{what}");
            assert!((pv.d - (v.z - PLANE)).abs() < 1e-6, "{what}");
            assert!((s + n * pv.d - v).length() < 1e-6, "{what}");
            above += usize::from(pv.d > 5e-4);
        }
        assert!(above > 50, "{above} vertices above the plane");
    }

    /// At rest Eq. (2) on the rest surface gives every palm vertex back,
    /// `(u, v)` lies in `[0, 1]²`, the precomputed basis is the surface at
    /// `(u, v)`, and `d` is the signed distance along the outward normal.
    /// Measured: 1.5e-8 m on the plane and the default hand, 2.5e-7 m on
    /// the synthetic hand; the basis exactly; `d` within 8.4e-9 m.
    #[test]
    fn at_rest_eq2_rebuilds_every_palm_vertex() {
        for (name, mesh, rig, mut palm) in hands() {
            for pv in &palm.vertices {
                let v = mesh.positions[pv.vertex as usize];
                let (s, n) = palm.rest_point_normal(&pv.basis);
                let what = format!("{name} {}: uv {} d {}", pv.vertex, pv.uv, pv.d);
                assert!(
                    pv.uv.cmpge(Vec2::ZERO).all() && pv.uv.cmple(Vec2::ONE).all(),
                    "{what}"
                );
                assert!(
                    (s + n * pv.d - v).length() < 1e-6,
                    "{what}: {}",
                    s + n * pv.d - v
                );
                let e = (s - palm.rest_surface.eval(pv.uv.x, pv.uv.y)).length();
                assert!(e < 1e-6, "{what}: basis off by {e}");
                assert!((pv.d - (v - s).dot(n)).abs() < 1e-6, "{what}");
                assert!(
                    n.dot(rig.hand.z_axis()) > 0.0,
                    "{what}: N {n} faces the back"
                );
            }
            // The whole update at rest leaves the sweeps' palm as it is.
            let mut p = mesh.positions.clone();
            palm.update(&Posed::rest(&rig), &mut p);
            assert_eq!(p, mesh.positions, "{name}");
        }
    }

    /// Sets the joints of PalmLineDepth of `digits` (the thumb's CMC
    /// palmar abduction, a finger's MCP flexion) to their maximum, and the
    /// bends with them (the bone frames stay at rest).
    fn bend_fully(posed: &mut Posed, rig: &Rig, digits: &[Digit]) {
        for &d in digits {
            let k = if d == Digit::Thumb { 0 } else { 1 };
            let i = dof::closing_dof(d, k).unwrap();
            posed.angles[i] = dof::DOFS[i].max_deg.to_radians();
        }
        posed.bends = Bends::new(&posed.angles, &rig.rest_pose);
    }

    /// Moves every interpolation point of the surface (not the sweeps') to
    /// where `motion` takes its rest place, rebuilds the palm of `mesh` on
    /// it, and returns the skin: the surface it interpolates is the rest
    /// surface moved by `motion`.
    fn move_whole_grid(palm: &mut Palm, mesh: &Mesh, motion: impl Fn(Vec3) -> Vec3) -> Vec<Vec3> {
        let mut p = mesh.positions.clone();
        for (i, node) in palm.nodes.iter().enumerate() {
            palm.sweep_grid[i] = node.at(&p);
            palm.grid[i] = motion(palm.sweep_grid[i]);
        }
        palm.rebuild(&[0.0; 5], &mut p);
        p
    }

    /// With its interpolation points moved rigidly, the surface moves
    /// rigidly, and Eq. (2) moves each palm vertex with it, by its blend:
    /// `V + blend (M V − V)`. Measured: 3.1e-8 m at most.
    #[test]
    fn palm_vertices_move_rigidly_with_their_surface() {
        let q = Quat::from_axis_angle(Vec3::new(0.6, 0.2, -0.7).normalize(), 0.5);
        let motion = |p: Vec3| q * p + Vec3::new(0.01, -0.02, 0.015);
        for (name, mesh, _, mut palm) in hands() {
            let p = move_whole_grid(&mut palm, &mesh, motion);
            let mut whole = 0;
            for pv in &palm.vertices {
                let v = mesh.positions[pv.vertex as usize];
                let want = v + (motion(v) - v) * pv.blend;
                let e = (p[pv.vertex as usize] - want).length();
                assert!(
                    e < 1e-6,
                    "{name} {}: blend {}, off by {e}",
                    pv.vertex,
                    pv.blend
                );
                whole += usize::from(pv.blend == 1.0);
            }
            assert!(
                whole > 20,
                "{name}: {whole} vertices take all of the surface"
            );
        }
    }

    /// A line through a palm vertex, at full activation (every joint of
    /// PalmLineDepth at its maximum, so `Σ activation × weight = 1`): that
    /// vertex sinks by the line's depth along `−N`, vertices farther than
    /// the width from the stroke stay where they are, and those in between
    /// follow the profile `(1 − (s / width)²)²`. Measured: the sink within
    /// 6.4e-9 m of the depth, exactly nothing beyond, the profile within
    /// 3.4e-6 m (the stroke is a polyline through the resampled points),
    /// 2.4e-9 m off `−N`.
    #[test]
    fn a_palm_line_sinks_by_its_depth_on_the_stroke_and_not_beyond_its_width() {
        let (name, mesh, rig, palm) = hands().pop().unwrap();
        assert_eq!(name, "default");
        let (width, depth) = (0.004, 0.002);
        let mid = |pv: &PalmVertex| (pv.uv - Vec2::splat(0.5)).length();
        let centre = *palm
            .vertices
            .iter()
            .min_by(|a, b| mid(a).total_cmp(&mid(b)))
            .unwrap();
        let (u0, v0) = (centre.uv.x, centre.uv.y);
        let mut lined = palm.clone();
        lined
            .add_line(
                &[Vec2::new(u0, v0 - 0.3), Vec2::new(u0, v0 + 0.3)],
                width,
                depth,
            )
            .unwrap();
        let mut posed = Posed::rest(&rig);
        bend_fully(&mut posed, &rig, &Digit::ALL);
        assert_eq!(palm.joint_activation(&posed.bends), [1.0; 5]);
        let (mut plain, mut a, mut b) =
            (palm.clone(), mesh.positions.clone(), mesh.positions.clone());
        plain.update(&posed, &mut a);
        lined.update(&posed, &mut b);
        // The stroke on the rest surface, finely.
        let rest = &palm.rest_surface;
        let stroke: Vec<Vec3> = (0..=2000)
            .map(|i| rest.eval(u0, (v0 - 0.3 + 0.6 * i as f32 / 2000.0).clamp(0.0, 1.0)))
            .collect();
        let (mut beyond, mut within) = (0, 0);
        for pv in &lined.vertices {
            let i = pv.vertex as usize;
            let sink = b[i] - a[i];
            let (_, n) = lined.point_normal(&pv.basis);
            let p = rest.eval(pv.uv.x, pv.uv.y);
            let dist = stroke
                .iter()
                .map(|c| (*c - p).length())
                .fold(f32::INFINITY, f32::min);
            let what = format!("{i} at {dist} m from the stroke: sinks {sink}");
            assert!(
                (sink - n * sink.dot(n)).length() < 1e-7,
                "{what}: not along N {n}"
            );
            if pv.vertex == centre.vertex {
                assert!((-sink.dot(n) - depth).abs() < 1e-6, "{what}");
            }
            if dist > 1.01 * width {
                assert_eq!(sink, Vec3::ZERO, "{what}");
                beyond += 1;
            } else {
                let s = dist / width;
                let want = depth * (1.0 - s * s) * (1.0 - s * s);
                assert!((-sink.dot(n) - want).abs() < 2e-5, "{what}: want {want}");
                within += 1;
            }
        }
        assert!(
            beyond > 100 && within > 5,
            "{beyond} beyond, {within} within"
        );
    }
}

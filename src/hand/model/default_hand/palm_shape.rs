//! The palm with the wrist stub, as a field: a *pillow*, a planar outline
//! (a polygon, rounded by 10 mm in its plane) squeezed between a dorsal and
//! a palmar height field. The outline gives the palm's taper to the wrist,
//! the thin first web space and the interdigital webs a third of the way up
//! the proximal phalanges; its rounded end closes the wrist stub. The height
//! fields give a flatter, transversely convex back of the hand, a slightly
//! hollow palm centre, the thenar and hypothenar eminences (smooth mounds)
//! and thin webs.

use glam::{Vec2, Vec3};

/// The palm: a planar outline rounded by `r` in the plane, between the
/// dorsal and palmar height fields of [`palm_surfaces`].
#[derive(Clone, Debug)]
pub(super) struct PalmShape {
    /// Outline (counter-clockwise seen from +Z), inset by `r`.
    poly: Vec<Vec2>,
    /// For each vertex `i`, the edge vector to vertex `i - 1` and the inverse
    /// of its squared length.
    edges: Vec<(Vec2, f32)>,
    r: f32,
    /// A grid of square tiles over the outline: per tile, the sign of the
    /// distance when the tile does not straddle the outline (else 0), and
    /// the range of `tile_edges` listing the edges that can be nearest there.
    tiles: Vec<(i8, u16, u16)>,
    tile_edges: Vec<u8>,
    tile_origin: Vec2,
    tile_n: [i32; 2],
}

/// The hand's palm outline (mm), before rounding.
const OUTLINE: [(f32, f32); 20] = [
    (14.0, -18.0),
    (14.0, -6.0),
    (16.0, 3.0),
    (21.0, 12.0),
    (30.0, 26.0),
    (41.0, 45.0),
    (28.5, 57.0),
    (22.0, 77.0),
    (21.0, 88.0),
    (11.0, 98.0),
    (-10.0, 98.0),
    (-30.0, 89.0),
    (-38.0, 78.0),
    (-37.0, 45.0),
    (-35.5, 30.0),
    (-32.0, 16.0),
    (-27.0, 6.0),
    (-23.0, 0.0),
    (-21.0, -6.0),
    (-20.0, -18.0),
];
/// How much the outline is rounded in its plane, mm.
const ROUNDING: f32 = 10.0;

/// Extra palmar soft tissue over the palm, mm (see [`palm_surfaces`]).
const PALMAR_EXTRA: f32 = 11.0;

/// How much closer to the metacarpals the back of the hand is, mm.
const DORSAL_LESS: f32 = 4.0;

/// Smallest half-thickness of the palm, mm.
const PALM_MIN_HALF_THICKNESS: f32 = 3.0;

/// Edge of the palm's tiles, mm.
const TILE: f32 = 6.0;

impl PalmShape {
    /// The default hand's palm.
    pub(super) fn hand() -> Self {
        Self::new(
            OUTLINE.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
            ROUNDING,
        )
    }

    fn new(poly: Vec<Vec2>, r: f32) -> Self {
        let n = poly.len();
        let edges = (0..n)
            .map(|i| {
                let e = poly[(i + n - 1) % n] - poly[i];
                (e, 1.0 / e.length_squared())
            })
            .collect();
        let mut palm = Self {
            poly,
            edges,
            r,
            tiles: Vec::new(),
            tile_edges: Vec::new(),
            tile_origin: Vec2::ZERO,
            tile_n: [0, 0],
        };
        let (lo, hi) = palm.extent();
        let margin = Vec2::splat(2.0 * r + 20.0);
        palm.tile_origin = lo - margin;
        let size = hi - lo + 2.0 * margin;
        palm.tile_n = [(size.x / TILE).ceil() as i32, (size.y / TILE).ceil() as i32];
        let rho = TILE * std::f32::consts::FRAC_1_SQRT_2;
        for j in 0..palm.tile_n[1] {
            for i in 0..palm.tile_n[0] {
                let c = palm.tile_origin + (Vec2::new(i as f32, j as f32) + 0.5) * TILE;
                let d: Vec<f32> = (0..n).map(|e| palm.edge_distance2(e, c).sqrt()).collect();
                let best = d.iter().fold(f32::MAX, |m, &v| m.min(v + rho));
                let start = palm.tile_edges.len();
                palm.tile_edges
                    .extend((0..n).filter(|&e| d[e] - rho <= best).map(|e| e as u8));
                let sd = palm.polygon_distance_full(c);
                let sign = if sd < -rho {
                    -1
                } else if sd > rho {
                    1
                } else {
                    0
                };
                palm.tiles
                    .push((sign, start as u16, (palm.tile_edges.len() - start) as u16));
            }
        }
        palm
    }

    fn extent(&self) -> (Vec2, Vec2) {
        self.poly.iter().fold(
            (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        )
    }

    /// Squared distance from `p` to edge `i` (from vertex `i` to `i - 1`).
    #[inline]
    fn edge_distance2(&self, i: usize, p: Vec2) -> f32 {
        let (e, inv) = self.edges[i];
        let w = p - self.poly[i];
        (w - e * (w.dot(e) * inv).clamp(0.0, 1.0)).length_squared()
    }

    /// −1 inside the outline, 1 outside (crossing parity, after Quilez's
    /// `sdPolygon`).
    fn sign(&self, p: Vec2) -> f32 {
        let n = self.poly.len();
        let mut s = 1.0f32;
        for i in 0..n {
            let vi = self.poly[i];
            let vj = self.poly[(i + n - 1) % n];
            let e = self.edges[i].0;
            let w = p - vi;
            let c0 = p.y >= vi.y;
            let c1 = p.y < vj.y;
            let c2 = e.x * w.y > e.y * w.x;
            if (c0 && c1 && c2) || (!c0 && !c1 && !c2) {
                s = -s;
            }
        }
        s
    }

    fn polygon_distance_full(&self, p: Vec2) -> f32 {
        let d = (0..self.poly.len()).fold(f32::MAX, |m, i| m.min(self.edge_distance2(i, p)));
        self.sign(p) * d.sqrt()
    }

    /// Signed distance to the outline polygon (negative inside).
    fn polygon_distance(&self, p: Vec2) -> f32 {
        let g = (p - self.tile_origin) / TILE;
        // Truncation is the floor for the coordinates kept.
        let (i, j) = (g.x as i32, g.y as i32);
        if g.x < 0.0 || g.y < 0.0 || i >= self.tile_n[0] || j >= self.tile_n[1] {
            return self.polygon_distance_full(p);
        }
        let (sign, start, len) = self.tiles[(i + self.tile_n[0] * j) as usize];
        let edges = &self.tile_edges[start as usize..(start + len) as usize];
        let d = edges
            .iter()
            .fold(f32::MAX, |m, &e| m.min(self.edge_distance2(e as usize, p)));
        let s = if sign == 0 {
            self.sign(p)
        } else {
            f32::from(sign)
        };
        s * d.sqrt()
    }

    pub(super) fn eval(&self, p: Vec3) -> f32 {
        let d2 = self.polygon_distance(Vec2::new(p.x, p.y));
        let (zd, zp) = palm_surfaces(p.x, p.y);
        let zc = 0.5 * (zd + zp);
        let t = (0.5 * (zp - zd)).max(PALM_MIN_HALF_THICKNESS);
        let zl = (p.z - zc).abs();
        let r = self.r;
        // Squeeze the rounded outline to the thickness: its edge is then a
        // half ellipse. The distance is exact in the plane (thick) or
        // across it (thin) and a lower bound in the other direction.
        let (e, scale) = (zl * r / t, (t / r).min(1.0));
        let d = d2.max(e).min(0.0) + Vec2::new(d2.max(0.0), e.max(0.0)).length() - r;
        d * scale
    }

    /// A ball `(centre, radius)` holding the palm, and a factor `f` such
    /// that the field is at least `f` times the distance to the ball.
    pub(super) fn bound(&self) -> (Vec3, f32, f32) {
        let (lo, hi) = self.extent();
        let c = 0.5 * (lo + hi);
        let half = 0.5 * (hi - lo).length() + self.r;
        (
            Vec3::new(c.x, c.y, 0.0),
            (half * half + 25.0 * 25.0).sqrt(),
            0.95 * PALM_MIN_HALF_THICKNESS / self.r,
        )
    }
}

/// Catmull–Rom interpolation of `table`, knots every `step` from `start`.
fn spline(table: &[f32], start: f32, step: f32, x: f32) -> f32 {
    let n = table.len();
    let s = ((x - start) / step).clamp(0.0, (n - 1) as f32);
    // `s` is not negative: truncation is the floor.
    let i = (s as usize).min(n - 2);
    let t = s - i as f32;
    let p0 = table[i.saturating_sub(1)];
    let p1 = table[i];
    let p2 = table[i + 1];
    let p3 = table[(i + 2).min(n - 1)];
    let t2 = t * t;
    let t3 = t2 * t;
    0.5 * (2.0 * p1
        + (p2 - p0) * t
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2
        + (3.0 * (p1 - p2) + p3 - p0) * t3)
}

/// A smooth mound of height 1 at `c` with semi-axes `r` along the unit
/// vector `dir` and across it, with a soft skirt (C², cubic in the squared
/// distance).
fn mound(p: Vec2, c: Vec2, dir: Vec2, r: Vec2) -> f32 {
    let d = p - c;
    let s = Vec2::new(d.dot(dir) / r.x, d.perp_dot(dir) / r.y).length_squared();
    if s < 1.0 {
        let t = 1.0 - s;
        t * t * t
    } else {
        0.0
    }
}

/// A smooth bump of height 1 at `c`, falling to 0 at distance `r`.
fn bump(p: Vec2, c: Vec2, r: f32) -> f32 {
    let s = (p - c).length_squared() / (r * r);
    if s < 1.0 {
        let t = 1.0 - s;
        t * t
    } else {
        0.0
    }
}

/// Dorsal and palmar surface heights `(z_dorsal, z_palmar)` of the palm at
/// `(x, y)`.
fn palm_surfaces(x: f32, y: f32) -> (f32, f32) {
    const DORSAL: [f32; 16] = [
        -18.5, -18.5, -18.1, -17.4, -16.6, -15.9, -15.1, -14.3, -13.5, -12.8, -12.0, -11.3, -10.0,
        -8.3, -6.8, -6.0,
    ];
    const PALMAR: [f32; 16] = [
        17.5, 17.5, 17.2, 16.5, 15.3, 14.4, 13.8, 13.4, 13.4, 13.6, 13.8, 13.0, 9.6, 6.9, 5.5, 5.5,
    ];
    let p = Vec2::new(x, y);
    // Transverse curvature, kept bounded beyond the palm's sides.
    let xt = x.clamp(-52.0, 44.0) + 5.0;
    let mut zd = spline(&DORSAL, -30.0, 10.0, y) + 0.0034 * xt * xt;
    let mut zp = spline(&PALMAR, -30.0, 10.0, y) - 0.0008 * xt * xt;
    // The first web space, between the thumb and the index, is thin.
    let web = bump(p, Vec2::new(41.0, 67.0), 16.0);
    zd += 5.0 * web;
    zp -= 6.5 * web;
    // The thenar eminence.
    zp += 10.0
        * mound(
            p,
            Vec2::new(27.0, 29.0),
            Vec2::new(0.6, 0.8),
            Vec2::new(42.0, 28.0),
        );
    // The hypothenar eminence.
    zp += 6.0
        * mound(
            p,
            Vec2::new(-31.0, 40.0),
            Vec2::new(-0.05, 1.0),
            Vec2::new(40.0, 17.0),
        );
    // A slightly hollow palm centre.
    zp -= 1.0 * bump(p, Vec2::new(-4.0, 55.0), 28.0);
    // The flexor tendons and palmar fat put the palm's skin farther in front
    // of the metacarpals than behind them: PALMAR_EXTRA more over the palm
    // (and the back DORSAL_LESS closer), easing to nothing at the wrist and
    // at the MCP line, where the fingers' bases take over.
    let step = |x: f32| {
        let x = x.clamp(0.0, 1.0);
        x * x * (3.0 - 2.0 * x)
    };
    // From the heel of the palm to the MCP line; the wrist keeps its size.
    let ease = step((y + 20.0) / 30.0) * (1.0 - step((y - 55.0) / 35.0));
    zp += PALMAR_EXTRA * ease;
    zd += DORSAL_LESS * ease;
    (zd, zp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palm_tiles_give_the_polygon_distance() {
        let palm = PalmShape::hand();
        for i in 0..4000 {
            let f = i as f32;
            let p = Vec2::new((f * 0.731).sin() * 90.0, 40.0 + (f * 0.377).cos() * 110.0);
            let (fast, full) = (palm.polygon_distance(p), palm.polygon_distance_full(p));
            assert!((fast - full).abs() < 1e-4, "at {p}: {fast} vs {full}");
        }
    }
}

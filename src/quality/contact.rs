//! Whether touching surfaces meet: the signed gap (metres; negative where
//! one skin lies inside the other) between two regions of the skin, and
//! between each digit's skin and a held object.
//!
//! - **Pad gap**: the smallest signed distance from a vertex of region `a`
//!   to the surface of region `b` (its closest triangle; negative when the
//!   closest point is inside that triangle's face and the vertex lies
//!   behind it: a closest point on an edge, at the region's open border
//!   especially, says nothing about the side). A thumb that presses the
//!   index in a pinch should meet it within half a millimetre: neither a
//!   gap nor an overlap.
//! - **Object gaps**: for each digit, the smallest signed distance from its
//!   skin to the object's surface. A digit meant to hold the object
//!   touches it when that is within half a millimetre of zero.

use glam::Vec3;

use super::Regions;
use crate::geom::sdf::Shape;
use crate::hand::Digit;

/// The closest point to `p` on triangle `(a, b, c)`.
#[must_use]
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    closest_with_region(p, a, b, c).0
}

/// The closest point, and whether it lies inside the face (not on an edge
/// or a corner).
fn closest_with_region(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> (Vec3, bool) {
    // Voronoi regions of the vertices, then the edges, then the face.
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, false);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, false);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), false);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, false);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), false);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), false);
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), true)
}

/// The skin of each digit and region, for gap measures.
#[derive(Debug, Clone)]
pub struct ContactGauge {
    /// Vertices of each region of [`Regions`] (same order).
    vertices: Vec<Vec<u32>>,
    names: Vec<String>,
    tris: Vec<Vec<[u32; 3]>>,
}

impl ContactGauge {
    /// The gauge of the regions of a hand.
    #[must_use]
    pub fn new(regions: &Regions) -> ContactGauge {
        let tris: Vec<Vec<[u32; 3]>> = regions.regions.iter().map(|r| r.tris.clone()).collect();
        let vertices = tris
            .iter()
            .map(|t| {
                let mut v: Vec<u32> = t.iter().flatten().copied().collect();
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect();
        ContactGauge {
            vertices,
            names: regions.regions.iter().map(|r| r.name.clone()).collect(),
            tris,
        }
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The signed gap from region `a`'s skin to region `b`'s surface
    /// (metres, negative: overlap), or `None` for an unknown region name.
    #[must_use]
    pub fn pad_gap(&self, p: &[Vec3], a: &str, b: &str) -> Option<f32> {
        let (ia, ib) = (self.index(a)?, self.index(b)?);
        let mut best = (f32::INFINITY, 0.0f32);
        for &v in &self.vertices[ia] {
            let q = p[v as usize];
            for t in &self.tris[ib] {
                let (x, y, z) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                let (c, face) = closest_with_region(q, x, y, z);
                let dist = (q - c).length();
                if dist < best.0 {
                    let n = (y - x).cross(z - x);
                    let side = if face && n.dot(q - c) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    };
                    best = (dist, side * dist);
                }
            }
        }
        best.0.is_finite().then_some(best.1)
    }

    /// [`ContactGauge::pad_gap`] both ways, the smaller: how far apart two
    /// touching regions are (negative: one inside the other).
    #[must_use]
    pub fn gap_between(&self, p: &[Vec3], a: &str, b: &str) -> Option<f32> {
        Some(self.pad_gap(p, a, b)?.min(self.pad_gap(p, b, a)?))
    }

    /// Each digit's smallest signed distance to `shape` (metres, negative:
    /// inside), thumb first.
    #[must_use]
    pub fn object_gaps(&self, p: &[Vec3], shape: &Shape) -> [f32; 5] {
        Digit::ALL.map(|d| {
            let prefix = format!("{}.", d.name());
            self.names
                .iter()
                .zip(&self.vertices)
                .filter(|(n, _)| n.starts_with(&prefix))
                .flat_map(|(_, vs)| vs.iter())
                .map(|&v| shape.distance(p[v as usize]).0)
                .fold(f32::INFINITY, f32::min)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_on_a_triangle_match_a_dense_search() {
        let (a, b, c) = (
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.2, 0.8, 0.1),
        );
        let mut worst = 0.0f32;
        for i in 0..9 {
            for j in 0..9 {
                for k in 0..3 {
                    let p = Vec3::new(
                        i as f32 * 0.2 - 0.4,
                        j as f32 * 0.2 - 0.4,
                        k as f32 * 0.3 - 0.3,
                    );
                    let got = (closest_on_triangle(p, a, b, c) - p).length();
                    let mut best = f32::INFINITY;
                    for u in 0..=200 {
                        for v in 0..=(200 - u) {
                            let q = a + (b - a) * (u as f32 / 200.0) + (c - a) * (v as f32 / 200.0);
                            best = best.min((q - p).length());
                        }
                    }
                    // The dense search is never nearer, and at most its
                    // spacing farther.
                    assert!(got <= best + 1e-5, "{p}: {got} > {best}");
                    worst = worst.max(best - got);
                }
            }
        }
        assert!(worst < 6e-3, "the dense search is {worst} farther");
    }
}

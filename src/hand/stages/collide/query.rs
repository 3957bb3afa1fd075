//! Depths of the primitives on any posed sweeps, for fitting poses.

use glam::Vec3;

use super::Collisions;
use crate::hand::model::skeleton::Digit;
use crate::hand::stages::palm::Palm;
use crate::hand::stages::sweep::Sweep;

impl Collisions {
    /// the last update).
    #[must_use]
    pub fn centre_on(&self, i: usize, sweeps: &[Sweep; 5]) -> Vec3 {
        let sp = &self.spheres[i];
        let (m, o) = sweeps[sp.digit.index()].table.frame(sp.at);
        m * sp.local + o
    }

    /// The deepest overlap (allowance taken off; negative: the smallest
    /// gap) between the spheres of `a` and those of `others`, on the given
    /// sweeps.
    #[must_use]
    pub fn depth_between(&self, a: Digit, others: &[Digit], sweeps: &[Sweep; 5]) -> f32 {
        let ns = self.spheres.len();
        let mut deepest = f32::NEG_INFINITY;
        for i in self.digit_spheres(a) {
            let ci = self.centre_on(i, sweeps);
            for &b in others {
                for j in self.digit_spheres(b) {
                    let cj = self.centre_on(j, sweeps);
                    let d = self.spheres[i].radius + self.spheres[j].radius
                        - self.allow_ss[i * ns + j]
                        - (cj - ci).length();
                    deepest = deepest.max(d);
                }
            }
        }
        deepest
    }

    /// The deepest overlap (allowance taken off) of digit `a`'s spheres,
    /// on the given sweeps, with the palm planes where they are at rest: a
    /// quick estimate of palm contact for fitting poses (the palm moves
    /// little where the thumb meets it).
    #[must_use]
    pub fn depth_in_rest_palm(&self, a: Digit, sweeps: &[Sweep; 5]) -> f32 {
        let np = self.planes.len();
        let mut deepest = f32::NEG_INFINITY;
        for i in self.digit_spheres(a) {
            let (c, r) = (self.centre_on(i, sweeps), self.spheres[i].radius);
            for (k, &(s, n)) in self.rest_planes.iter().enumerate() {
                let h = (c - s).dot(n);
                if h < -r || (c - s - n * h).length() > self.planes[k].half {
                    continue;
                }
                deepest = deepest.max(r - self.allow_sp[i * np + k] - h);
            }
        }
        deepest
    }

    /// How deep digit `a`'s spheres from `t = from_t` on press into the palm
    /// planes, on the given sweeps and palm surface: the deepest overlap
    /// less how far its sphere lies outside the plane's disc, which is
    /// continuous as a sphere slides across the discs' edges (for fitting
    /// poses by bisection).
    #[must_use]
    pub fn palm_press(&self, a: Digit, from_t: f32, sweeps: &[Sweep; 5], palm: &Palm) -> f32 {
        let np = self.planes.len();
        let mut deepest = f32::NEG_INFINITY;
        for i in self
            .digit_spheres(a)
            .filter(|&i| self.spheres[i].t >= from_t)
        {
            let (c, r) = (self.centre_on(i, sweeps), self.spheres[i].radius);
            for k in 0..np {
                let (s, n) = palm.point_normal(&self.planes[k].basis);
                let h = (c - s).dot(n);
                let half = self.planes[k].half;
                let lateral = (c - s - n * h).length();
                // Beside a disc, only a sphere in front of its plane counts.
                if h < -r || lateral > 2.0 * half || (lateral > half && h < 0.0) {
                    continue;
                }
                let d = r - self.allow_sp[i * np + k] - h - (lateral - half).max(0.0);
                deepest = deepest.max(d);
            }
        }
        deepest
    }
}

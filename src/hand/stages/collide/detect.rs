//! Finding contacts: primitives moved to the pose, pairs culled by the
//! joint angles and by bounding spheres, then sphere–sphere, sphere–plane
//! and object tests.

use glam::Vec3;

use super::{
    skin, Collisions, Contact, Part, Response, CROSS_FLEX, CRUMPLED, EASE, MARGIN, MAX_CONTACTS,
    PALM_CODE, PALM_REACH_FLEX,
};
use crate::hand::model::dof::Bends;
use crate::hand::model::skeleton::Digit;
use crate::hand::pipeline::Posed;
use crate::hand::stages::palm::Palm;
use crate::hand::stages::smoothstep;
use crate::hand::stages::sweep::SweepTable;

impl Collisions {
    /// How curled a digit is: the bends of its MCP, PIP and DIP (the
    /// thumb's MCP and IP) added up, from their anatomical zeros.
    fn curl(bends: &Bends, d: Digit) -> f32 {
        (1..d.joints().len() - 1).map(|k| bends.at(d, k)).sum()
    }

    fn push_contact(&mut self, c: Contact) {
        if self.contacts.len() < MAX_CONTACTS {
            self.contacts.push(c);
        } else {
            self.dropped += 1;
        }
    }

    /// Moves the primitives to the posed sweeps and the palm surface and
    /// finds the contacts. With a `response`, also gathers every overlap
    /// into it, for [`Response::apply`]. Allocates nothing.
    pub fn detect(&mut self, posed: &Posed, palm: &Palm, mut response: Option<&mut Response>) {
        for (i, sp) in self.spheres.iter().enumerate() {
            let table: &SweepTable = &posed.sweeps[sp.digit.index()].table;
            let (m, o) = table.frame(sp.at);
            self.centres[i] = m * sp.local + o;
        }
        for (k, pl) in self.planes.iter().enumerate() {
            let (p, n, area) = palm.point_normal_area(&pl.basis);
            self.plane_points[k] = p;
            self.plane_normals[k] = n;
            let (full, none) = CRUMPLED;
            self.plane_trust[k] = smoothstep((area / pl.area - none) / (full - none));
        }
        self.contacts.clear();
        self.dropped = 0;
        if let Some(r) = response.as_deref_mut() {
            r.clear();
        }
        // Bounding sphere of each digit's spheres (its web spheres too).
        let mut bounds = [(Vec3::ZERO, 0.0f32); 5];
        for (k, &(_, hi)) in self.digit_range.iter().enumerate() {
            let lo = self.web_from[k];
            if lo == hi {
                continue;
            }
            let c = self.centres[lo..hi].iter().copied().sum::<Vec3>() / (hi - lo) as f32;
            let r = (lo..hi)
                .map(|i| (self.centres[i] - c).length() + self.spheres[i].radius)
                .fold(0.0f32, f32::max);
            bounds[k] = (c, r);
        }
        let flex = Digit::ALL.map(|d| Collisions::curl(&posed.bends, d));
        // Digit against digit.
        for a in 0..5 {
            for b in a + 1..5 {
                // Culled by the joint angles, eased in over EASE past the
                // threshold.
                let cull = if a > 0 && b - a > 1 {
                    smoothstep(((flex[a] - flex[b]).abs() - CROSS_FLEX) / EASE)
                } else {
                    1.0
                };
                if cull <= 0.0 {
                    continue;
                }
                let ((ca, ra), (cb, rb)) = (bounds[a], bounds[b]);
                if (ca - cb).length() > ra + rb + MARGIN {
                    continue;
                }
                let (pa, pb) = (Part::Digit(Digit::ALL[a]), Part::Digit(Digit::ALL[b]));
                // The skin contact resolves the thumb's contacts; the
                // spheres only report them.
                let spheres_push = !skin::judged(a, b);
                // The web spheres only between neighbouring fingers.
                let (ra, rb) = if a > 0 && b - a == 1 {
                    (self.web_from[a], self.web_from[b])
                } else {
                    (self.digit_range[a].0, self.digit_range[b].0)
                };
                for i in ra..self.digit_range[a].1 {
                    for j in rb..self.digit_range[b].1 {
                        let (ci, cj) = (self.centres[i], self.centres[j]);
                        let (ri, rj) = (self.spheres[i].radius, self.spheres[j].radius);
                        let d = cj - ci;
                        let dist = d.length();
                        let allow = self.allow_ss[i * self.spheres.len() + j];
                        let reach = ri + rj + MARGIN - allow - dist;
                        if reach <= 0.0 || dist < 1e-9 {
                            continue;
                        }
                        let n = d / dist;
                        let depth = ri + rj - allow - dist;
                        let point = ci + n * (ri - 0.5 * depth);
                        if depth > 0.0 {
                            self.push_contact(Contact {
                                position: point,
                                normal: n,
                                depth,
                                a: pa,
                                b: pb,
                            });
                        }
                        if let Some(r) = response.as_deref_mut().filter(|_| spheres_push) {
                            r.add(i, b, point, n, reach, cull);
                            r.add(j, a, point, -n, reach, cull);
                        }
                    }
                }
            }
        }
        // Digits against the palm planes.
        let base = self.spheres.len();
        for (a, &bent) in flex.iter().enumerate() {
            let cull = if a > 0 {
                smoothstep((bent - PALM_REACH_FLEX) / EASE)
            } else {
                1.0
            };
            if cull <= 0.0 {
                continue;
            }
            let pa = Part::Digit(Digit::ALL[a]);
            for i in self.digit_range[a].0..self.digit_range[a].1 {
                let (c, r) = (self.centres[i], self.spheres[i].radius);
                for k in 0..self.planes.len() {
                    let (s, n) = (self.plane_points[k], self.plane_normals[k]);
                    let h = (c - s).dot(n);
                    let allow = self.allow_sp[i * self.planes.len() + k];
                    let reach = r + MARGIN - allow - h;
                    if reach <= 0.0 || h < -2.0 * r {
                        continue;
                    }
                    let half = self.planes[k].half;
                    let lateral = (c - s - n * h).length();
                    if lateral > 2.0 * half {
                        continue;
                    }
                    // A disc of radius `half`, its edge eased over as much
                    // again. A centre behind the plane is eased out from
                    // half a radius in front to half a radius behind: a
                    // sphere sunk that deep lies among planes facing
                    // different ways, and their mean says little. A plane
                    // where the surface crumples eases out too.
                    let fade = cull
                        * self.plane_trust[k]
                        * (1.0 - smoothstep((lateral - half) / half))
                        * smoothstep((h + 0.5 * r) / r);
                    // Beside its disc, a plane reports a sphere in front of
                    // it by what overlap is left after the distance from the
                    // disc (so a contact does not appear at full depth as a
                    // sphere slides onto the disc).
                    let beside = (lateral - half).max(0.0);
                    let depth = r - allow - h - beside;
                    let point = c - n * (0.5 * (h + r));
                    let trusted = self.plane_trust[k] > 0.0;
                    if trusted && depth > 0.0 && h >= -r && (beside == 0.0 || h >= 0.0) {
                        self.push_contact(Contact {
                            position: point,
                            normal: n,
                            depth,
                            a: Part::Palm,
                            b: pa,
                        });
                    }
                    if let Some(r) = response.as_deref_mut() {
                        r.add(base + k, a, point, n, reach, fade);
                        r.add(i, PALM_CODE as usize, point, -n, reach, fade);
                    }
                }
            }
        }
        // Objects against the spheres and the palm planes.
        for oi in 0..self.objects.len() {
            let obj = self.objects[oi];
            let po = Part::Object(obj.id);
            let chains = self.digit_range;
            for i in chains.iter().flat_map(|&(lo, hi)| lo..hi) {
                let (c, r) = (self.centres[i], self.spheres[i].radius);
                let (dist, n) = obj.shape.distance(c);
                if dist < r {
                    let depth = r - dist;
                    self.push_contact(Contact {
                        position: c - n * (0.5 * (dist + r)),
                        normal: -n,
                        depth,
                        a: Part::Digit(self.spheres[i].digit),
                        b: po,
                    });
                }
            }
            for k in 0..self.planes.len() {
                let (s, pn) = (self.plane_points[k], self.plane_normals[k]);
                let (dist, n) = obj.shape.distance(s);
                // The palm skin meets the object where the object's surface
                // comes up to the plane's point, facing the palm side.
                if dist < 0.0 && n.dot(pn) < 0.0 {
                    self.push_contact(Contact {
                        position: s - n * (0.5 * dist),
                        normal: -n,
                        depth: -dist,
                        a: Part::Palm,
                        b: po,
                    });
                }
            }
        }
    }
}

//! The collision primitives of a hand at rest: spheres along the digits,
//! tangent planes on the palm surface, the skin each one carries, and the
//! overlap they already have at rest.

use glam::{Vec2, Vec3};

use super::{Collisions, Settings, MARGIN, MAX_CONTACTS, PALM_U};
use crate::geom::surface::SurfaceBasis;
use crate::hand::error::HandError;
use crate::hand::model::skeleton::Digit;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::palm::Palm;
use crate::hand::stages::sweep::{Sweep, SweepPoint, SAMPLES};

/// A collision sphere on a digit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereSpec {
    /// Its digit.
    pub digit: Digit,
    /// Its sweep parameter.
    pub t: f32,
    /// Radius, metres.
    pub radius: f32,
    /// Whether it is one of the extra spheres at an IP, PIP or DIP joint.
    pub joint: bool,
    /// Whether it is one of a finger's web spheres, from its MCP to where
    /// its chain starts (see [`super::Collisions`]): only a neighbouring
    /// finger's spheres meet it.
    pub web: bool,
    pub(super) at: SweepPoint,
    /// Offset in the sweep frame (the fingertip's sphere sits past `t = 1`).
    pub(super) local: Vec3,
}

/// A tangent plane of the palm-control surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PlaneSpec {
    pub(super) uv: Vec2,
    pub(super) basis: SurfaceBasis,
    /// Radius of the disc it stands for, metres.
    pub(super) half: f32,
    /// The surface's area element here at rest (see
    /// [`Palm::point_normal_area`]).
    pub(super) area: f32,
}

/// Compressed lists: `items[offsets[k]..offsets[k + 1]]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Lists {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Lists {
    pub(super) fn get(&self, k: usize) -> &[u32] {
        &self.items[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// Which digit, and how far along it, a vertex's skin is: `None` for the
/// palm (and back of the hand) short of `start` on its digit.
fn digit_of(bindings: &Bindings, v: usize, start: &[f32; 5]) -> Option<(Digit, f32)> {
    let d = bindings.primary[v];
    let b = bindings.to(v, d.index())?;
    (b.t() >= start[d.index()] && b.weight > 0.5).then(|| (d, b.t()))
}

fn percentile(v: &mut [f32], q: f32) -> Option<f32> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f32::total_cmp);
    Some(v[((v.len() - 1) as f32 * q).round() as usize])
}

impl Collisions {
    /// Builds the primitives of a hand at rest.
    pub fn new(
        rest: &[Vec3],
        sweeps: &[Sweep; 5],
        bindings: &Bindings,
        palm: &Palm,
        settings: Settings,
    ) -> Result<Collisions, HandError> {
        settings.validate()?;
        let n = rest.len();
        // Where each digit's chain starts: past the web; a finger's web
        // spheres from its MCP up to there.
        let mut start = [0.0f32; 5];
        let mut web = [0.0f32; 5];
        for s in sweeps {
            let (a, b) = (s.joint_param(1), s.joint_param(2));
            // The thumb has no web past its MCP; the fingers do.
            let past = if s.digit == Digit::Thumb { 0.2 } else { 0.35 };
            start[s.digit.index()] = a + past * (b - a);
            web[s.digit.index()] = if s.digit == Digit::Thumb {
                start[s.digit.index()]
            } else {
                a
            };
        }
        // The skin the web spheres and the chains carry, and the chains'
        // alone (the palm planes carry the rest).
        let web_owner: Vec<Option<(Digit, f32)>> =
            (0..n).map(|v| digit_of(bindings, v, &web)).collect();
        let owner: Vec<Option<(Digit, f32)>> = web_owner
            .iter()
            .map(|o| o.filter(|&(d, t)| t >= start[d.index()]))
            .collect();
        let mut spheres = Vec::new();
        let mut digit_range = [(0, 0); 5];
        let mut web_from = [0; 5];
        let mut centres = Vec::new();
        for s in sweeps {
            let k = s.digit.index();
            let first = spheres.len();
            let length = s.key_length();
            let t0 = start[k];
            let count = (((1.0 - t0) * length / settings.sphere_spacing).ceil() as usize).max(1);
            // (t, at a joint, over the web)
            let mut ts: Vec<(f32, bool, bool)> = (0..=count)
                .map(|i| (t0 + (1.0 - t0) * i as f32 / count as f32, false, false))
                .collect();
            let w0 = web[k];
            let webs = ((t0 - w0) * length / settings.sphere_spacing).ceil() as usize;
            ts.extend((0..webs).map(|i| (w0 + (t0 - w0) * i as f32 / webs as f32, false, true)));
            let last = s.digit.joints().len() - 1;
            for j in 2..last {
                ts.push((s.joint_param(j), true, false));
            }
            ts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let half = 0.5 * (1.0 - t0) / count as f32;
            // The digit's own vertices, with t and their offsets: the
            // chain's, and the web spheres' (from the MCP on).
            let own_of = |owner: &[Option<(Digit, f32)>]| -> Vec<(usize, f32, Vec3)> {
                (0..n)
                    .filter_map(|v| {
                        let (d, t) = owner[v]?;
                        if d != s.digit {
                            return None;
                        }
                        let b = bindings.to(v, k)?;
                        Some((v, t, b.local))
                    })
                    .collect()
            };
            let (own, own_web) = (own_of(&owner), own_of(&web_owner));
            // Each sphere's radius: the 90th percentile of the binding
            // distances of the digit's own skin around its `t` (a web
            // sphere: of their lateral parts, the way a neighbour meets it).
            let window = half.max(1.0 / (SAMPLES - 1) as f32);
            let radius_at = |t: f32, web: bool| {
                let mut ds: Vec<f32> = (if web { &own_web } else { &own })
                    .iter()
                    .filter(|(_, tv, _)| (tv - t).abs() <= window)
                    .map(|(_, _, l)| {
                        if web {
                            l.x.abs()
                        } else {
                            l.truncate().length()
                        }
                    })
                    .collect();
                percentile(&mut ds, 0.9)
            };
            for &(t, joint, web) in &ts {
                let Some(radius) = radius_at(t, web) else {
                    continue;
                };
                let at = SweepPoint::at(t);
                let mut local = Vec3::ZERO;
                if t >= 1.0 - 1e-6 {
                    // The tip: sit inside the cap, one radius short of its end.
                    let reach = own
                        .iter()
                        .filter(|(_, tv, _)| *tv >= 1.0 - 2.0 * half)
                        .map(|(_, _, l)| l.z)
                        .fold(0.0f32, f32::max);
                    local.z = reach - radius;
                }
                let (m, o) = s.table.frame(at);
                centres.push(m * local + o);
                spheres.push(SphereSpec {
                    digit: s.digit,
                    t,
                    radius,
                    joint,
                    web,
                    at,
                    local,
                });
            }
            let webs = spheres[first..].iter().take_while(|s| s.web).count();
            web_from[k] = first;
            digit_range[k] = (first + webs, spheres.len());
        }
        // Each sphere's skin: the digit's own vertices within 2.2 radii.
        let mut sphere_vertices = Lists {
            offsets: vec![0],
            items: Vec::new(),
        };
        for (i, sp) in spheres.iter().enumerate() {
            let c = centres[i];
            let owner = if sp.web { &web_owner } else { &owner };
            for v in 0..n {
                if owner[v].is_some_and(|(d, _)| d == sp.digit)
                    && (rest[v] - c).length() < 2.2 * sp.radius
                {
                    sphere_vertices.items.push(v as u32);
                }
            }
            sphere_vertices
                .offsets
                .push(sphere_vertices.items.len() as u32);
        }
        // Palm planes on a (u, v) grid.
        let steps = (1.0 / settings.plane_step).round().max(1.0) as usize;
        let mut planes = Vec::new();
        let mut plane_points = Vec::new();
        let mut plane_normals = Vec::new();
        let surface = palm.surface();
        for i in 0..=steps {
            for j in 0..=steps {
                // u up to the palm's last row short of the MCP line: beyond
                // it the surface lies on the fingers' bases, whose folds the
                // MCP planes handle.
                let uv = Vec2::new(PALM_U * i as f32, j as f32) / steps as f32;
                let basis = surface.basis_at(uv.x, uv.y);
                let (p, nrm, area) = palm.rest_point_normal_area(&basis);
                plane_points.push(p);
                plane_normals.push(nrm);
                planes.push(PlaneSpec {
                    uv,
                    basis,
                    half: 0.0,
                    area,
                });
            }
        }
        for i in 0..=steps {
            for j in 0..=steps {
                let k = i * (steps + 1) + j;
                let mut far = 0.0f32;
                for (di, dj) in [(0i32, 1i32), (1, 0), (0, -1), (-1, 0)] {
                    let (a, b) = (i as i32 + di, j as i32 + dj);
                    if (0..=steps as i32).contains(&a) && (0..=steps as i32).contains(&b) {
                        let q = a as usize * (steps + 1) + b as usize;
                        far = far.max((plane_points[q] - plane_points[k]).length());
                    }
                }
                planes[k].half = 0.6 * far;
            }
        }
        let palm_uv: Vec<(usize, Vec2)> = palm
            .vertex_uvs()
            .filter(|&(v, _)| owner[v].is_none())
            .collect();
        let mut plane_vertices = Lists {
            offsets: vec![0],
            items: Vec::new(),
        };
        for pl in &planes {
            for &(v, uv) in &palm_uv {
                let d = (uv - pl.uv).abs();
                if d.x <= 1.5 * PALM_U * settings.plane_step && d.y <= 1.5 * settings.plane_step {
                    plane_vertices.items.push(v as u32);
                }
            }
            plane_vertices
                .offsets
                .push(plane_vertices.items.len() as u32);
        }
        let ns = spheres.len();
        let mut allow_ss = vec![0.0; ns * ns];
        for i in 0..ns {
            for j in 0..ns {
                if spheres[i].digit != spheres[j].digit {
                    let gap = (centres[j] - centres[i]).length();
                    allow_ss[i * ns + j] =
                        (spheres[i].radius + spheres[j].radius + MARGIN - gap).max(0.0);
                }
            }
        }
        let np = planes.len();
        let mut allow_sp = vec![0.0; ns * np];
        for i in 0..ns {
            for k in 0..np {
                let (c, r) = (centres[i], spheres[i].radius);
                let (s, n) = (plane_points[k], plane_normals[k]);
                let h = (c - s).dot(n);
                // Over the whole region `detect` eases in (see there).
                if h >= -2.0 * r && (c - s - n * h).length() <= 2.0 * planes[k].half {
                    allow_sp[i * np + k] = (r + MARGIN - h).max(0.0);
                }
            }
        }
        let rest_planes = plane_points
            .iter()
            .copied()
            .zip(plane_normals.iter().copied())
            .collect();
        Ok(Collisions {
            rest_planes,
            allow_ss,
            allow_sp,
            settings,
            spheres,
            digit_range,
            web_from,
            centres,
            sphere_vertices,
            planes,
            plane_points,
            plane_trust: vec![1.0; plane_normals.len()],
            plane_normals,
            plane_vertices,
            objects: Vec::new(),
            next_id: 1,
            contacts: Vec::with_capacity(MAX_CONTACTS),
            dropped: 0,
        })
    }
}

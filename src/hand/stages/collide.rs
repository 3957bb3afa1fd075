//! Collisions among the fingers, thumb and palm, and with objects (paper
//! §Collision among Fingers, Thumb and Palm, §Collision Detection with Other
//! Objects), and a response the paper does not have.
//!
//! **Primitives.** Spheres along each digit at sampled values of its sweep's
//! `t` (every [`Settings::sphere_spacing`] metres of the rest sweep, from a
//! third of the way up a finger's first phalanx, where the web ends, and a
//! fifth of the way up the thumb's, to the tip), plus one at every IP, PIP
//! and DIP joint. A sphere's radius comes from the binding distances `d` of
//! the digit's own vertices around its `t` (the 90th percentile, so the
//! sphere holds the skin's widest extent); the last sphere sits inside the
//! fingertip's cap. Tangent planes sit at sampled `(u, v)` of the
//! palm-control surface (a grid of step [`Settings::plane_step`] over the
//! palm proper, `u` up to [`PALM_U`]), each standing for a disc of 0.6 of
//! the distance to its neighbours. All of them move with the sweeps and the
//! surface. Overlap the primitives already have at rest (the rest mesh does
//! not intersect itself) is the approximation's, and is not counted.
//!
//! **Detection.** Pairs that cannot touch in this pose are culled by the
//! joint angles first (a finger whose joints bend less than
//! [`PALM_REACH_FLEX`] in all cannot reach the palm; two fingers that are not
//! neighbours cannot touch unless their flexions differ by
//! [`CROSS_FLEX`]), then by a bounding sphere per digit; then sphere–sphere
//! and sphere–plane tests. Every overlap is a [`Contact`]: the middle of the
//! overlap, the normal from part `a` toward part `b`, the depth, the parts.
//!
//! **Response.** For each primitive and each other part it touches, the
//! overlaps are averaged (weighted by depth) into one separating plane, and
//! the primitive's skin that lies past that plane is pushed back along its
//! normal by the same soft floor as folding, fading out with distance from
//! the contact point. Both sides give way, so surfaces flatten against each
//! other. Objects are rigid: skin inside an object is pushed out to its
//! surface, vertex by vertex. Every step is continuous in the pose: a
//! contact fades in over [`MARGIN`] before the spheres touch, and pairs at
//! the edge of what is tested (culled by angles, beside a plane's disc) ease
//! in, so an animated pose does not snap.

use glam::{Vec2, Vec3};

use crate::geom::surface::SurfaceBasis;
use crate::hand::error::HandError;
use crate::hand::model::dof::{self, Axis, Joint, Pose};
use crate::hand::model::skeleton::Digit;
use crate::hand::stages::binding::Bindings;
use crate::hand::stages::fold::{soft_push, SOFT};
use crate::hand::stages::palm::Palm;
use crate::hand::stages::sweep::{Sweep, SweepTable, SAMPLES};

/// A finger whose MCP, PIP and DIP flexions add up to less than this cannot
/// reach its palm (radians).
pub const PALM_REACH_FLEX: f32 = 30.0 * std::f32::consts::PI / 180.0;

/// Two fingers that are not neighbours touch only when one is curled this
/// much more than the other (radians).
pub const CROSS_FLEX: f32 = 40.0 * std::f32::consts::PI / 180.0;

/// The angle over which a pair culled by the joint angles eases back in
/// (radians).
const EASE: f32 = 10.0 * std::f32::consts::PI / 180.0;

/// A contact starts to push this far (metres) before its primitives touch.
pub const MARGIN: f32 = 0.003;

/// The palm planes cover `u` in `[0, PALM_U]` (see [`crate::hand::stages::palm`]'s rows).
pub const PALM_U: f32 = 0.8;

/// Most contacts reported by one update; the rest are counted but dropped.
pub const MAX_CONTACTS: usize = 4096;

/// Part codes: 0–4 the digits (thumb … little), 5 the palm, `6 + id` an
/// object.
pub const PALM_CODE: u32 = 5;
/// See [`PALM_CODE`].
pub const OBJECT_CODE: u32 = 6;

/// A part of the hand, or an object.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// A digit.
    Digit(Digit),
    /// The palm.
    Palm,
    /// An object, by id.
    Object(u32),
}

impl Part {
    /// Its numeric code (see [`PALM_CODE`]).
    #[must_use]
    pub fn code(self) -> u32 {
        match self {
            Part::Digit(d) => d.index() as u32,
            Part::Palm => PALM_CODE,
            Part::Object(id) => OBJECT_CODE + id,
        }
    }

    /// The part of a code.
    #[must_use]
    pub fn from_code(code: u32) -> Part {
        match code {
            0..=4 => Part::Digit(Digit::ALL[code as usize]),
            PALM_CODE => Part::Palm,
            _ => Part::Object(code - OBJECT_CODE),
        }
    }

    /// Its name: `thumb` … `little`, `palm`, `object:<id>`.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Part::Digit(d) => d.name().to_string(),
            Part::Palm => "palm".to_string(),
            Part::Object(id) => format!("object:{id}"),
        }
    }
}

/// A point where two parts touch or overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The middle of the overlap.
    pub position: Vec3,
    /// Unit normal pointing out of `a` toward `b`.
    pub normal: Vec3,
    /// How far the primitives overlap along the normal, metres (> 0).
    pub depth: f32,
    /// One part.
    pub a: Part,
    /// The other.
    pub b: Part,
}

/// A simple object the hand can touch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A ball.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
    /// A half-space (a table): solid below the plane.
    Plane {
        /// A point on it.
        point: Vec3,
        /// Unit normal, out of the solid.
        normal: Vec3,
    },
    /// A segment swept by a sphere.
    Capsule {
        /// One end of the axis.
        a: Vec3,
        /// The other.
        b: Vec3,
        /// Radius.
        radius: f32,
    },
}

impl Shape {
    /// Signed distance of `p` from the surface (negative inside) and the
    /// outward unit normal of the closest surface point.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> (f32, Vec3) {
        match *self {
            Shape::Sphere { center, radius } => {
                let d = p - center;
                let l = d.length();
                let n = if l > 1e-12 { d / l } else { Vec3::Y };
                (l - radius, n)
            }
            Shape::Plane { point, normal } => ((p - point).dot(normal), normal),
            Shape::Capsule { a, b, radius } => {
                let ab = b - a;
                let s = ((p - a).dot(ab) / ab.length_squared().max(1e-20)).clamp(0.0, 1.0);
                Shape::Sphere {
                    center: a + ab * s,
                    radius,
                }
                .distance(p)
            }
        }
    }

    fn validate(&self) -> Result<Shape, HandError> {
        let finite = |v: Vec3, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(HandError::NotFinite(format!("{what} {v}")))
            }
        };
        let radius_ok = |r: f32| {
            if !r.is_finite() {
                Err(HandError::NotFinite(format!("radius {r}")))
            } else if !(r > 0.0 && r <= 100.0) {
                Err(HandError::InvalidArgument(format!(
                    "radius {r} m: it must be in (0, 100]"
                )))
            } else {
                Ok(())
            }
        };
        match *self {
            Shape::Sphere { center, radius } => {
                finite(center, "sphere centre")?;
                radius_ok(radius)?;
                Ok(*self)
            }
            Shape::Plane { point, normal } => {
                finite(point, "plane point")?;
                finite(normal, "plane normal")?;
                let l = normal.length();
                if l < 1e-9 {
                    return Err(HandError::InvalidArgument(
                        "plane normal has zero length".into(),
                    ));
                }
                Ok(Shape::Plane {
                    point,
                    normal: normal / l,
                })
            }
            Shape::Capsule { a, b, radius } => {
                finite(a, "capsule end")?;
                finite(b, "capsule end")?;
                radius_ok(radius)?;
                Ok(*self)
            }
        }
    }

    fn translated(&self, to: Vec3) -> Shape {
        match *self {
            Shape::Sphere { radius, .. } => Shape::Sphere { center: to, radius },
            Shape::Plane { normal, .. } => Shape::Plane { point: to, normal },
            Shape::Capsule { a, b, radius } => {
                let half = (b - a) * 0.5;
                Shape::Capsule {
                    a: to - half,
                    b: to + half,
                    radius,
                }
            }
        }
    }
}

/// An object with its id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Object {
    /// Its id (unique in its hand, never reused).
    pub id: u32,
    /// Its shape and place.
    pub shape: Shape,
}

/// Sampling intervals of the primitives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Distance between spheres along a digit's rest sweep, metres.
    pub sphere_spacing: f32,
    /// Step of the palm planes' grid in `(u, v)`.
    pub plane_step: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            sphere_spacing: 0.004,
            plane_step: 0.1,
        }
    }
}

impl Settings {
    /// Checks the ranges: spacing in [0.5 mm, 5 cm], step in [0.02, 0.5].
    pub fn validate(&self) -> Result<(), HandError> {
        if !(0.0005..=0.05).contains(&self.sphere_spacing) {
            return Err(HandError::InvalidArgument(format!(
                "sphereSpacing {} m is outside [0.0005, 0.05]",
                self.sphere_spacing
            )));
        }
        if !(0.02..=0.5).contains(&self.plane_step) {
            return Err(HandError::InvalidArgument(format!(
                "planeStep {} is outside [0.02, 0.5]",
                self.plane_step
            )));
        }
        Ok(())
    }
}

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
    sample: u16,
    frac: f32,
    /// Offset in the sweep frame (the fingertip's sphere sits past `t = 1`).
    local: Vec3,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct PlaneSpec {
    uv: Vec2,
    basis: SurfaceBasis,
    /// Radius of the disc it stands for, metres.
    half: f32,
}

/// Accumulated overlaps of one primitive with one other part.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Accum {
    weight: f32,
    point: Vec3,
    normal: Vec3,
    /// Largest fade-in of the overlaps (0 … 1).
    strength: f32,
    /// Deepest overlap, margin included (metres): `reach − MARGIN` is how
    /// far the primitives overlap.
    reach: f32,
}

impl Accum {
    fn add(&mut self, point: Vec3, normal: Vec3, reach: f32, fade: f32) {
        // `reach`: how far into the margin the overlap is (0 … ∞); `fade`
        // (0 … 1) eases in overlaps at the edges of what is tested, so that
        // none switches on at full strength.
        let s = smoothstep(reach / MARGIN) * fade;
        let w = reach * reach * fade;
        self.weight += w;
        self.point += point * w;
        self.normal += normal * w;
        self.strength = self.strength.max(s);
        // Eased like the strength, or an overlap at the edge of what is
        // tested would raise the limit of the push all at once.
        self.reach = self.reach.max(reach * fade);
    }
}

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Compressed lists: `items[offsets[k]..offsets[k + 1]]`.
#[derive(Debug, Clone, PartialEq, Default)]
struct Lists {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Lists {
    fn get(&self, k: usize) -> &[u32] {
        &self.items[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// Number of parts the response tracks (five digits and the palm).
const PARTS: usize = 6;

/// The collision model of a hand, its objects and the last update's
/// contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct Collisions {
    settings: Settings,
    spheres: Vec<SphereSpec>,
    /// Spheres of digit `k` are `digit_range[k].0 .. digit_range[k].1`.
    digit_range: [(usize, usize); 5],
    centres: Vec<Vec3>,
    sphere_vertices: Lists,
    planes: Vec<PlaneSpec>,
    plane_points: Vec<Vec3>,
    plane_normals: Vec<Vec3>,
    plane_vertices: Lists,
    /// The planes at rest (point, normal).
    rest_planes: Vec<(Vec3, Vec3)>,
    /// Per primitive (spheres, then planes) and part.
    accum: Vec<[Accum; PARTS]>,
    objects: Vec<Object>,
    next_id: u32,
    contacts: Vec<Contact>,
    dropped: usize,
    /// How much each sphere pair (row-major, `i * spheres + j`) overlaps
    /// at rest, plus the margin: the rest mesh does not intersect itself, so
    /// that much overlap is the spheres' approximation, not a contact.
    allow_ss: Vec<f32>,
    /// The same for sphere `i` and plane `k` (`i * planes + k`).
    allow_sp: Vec<f32>,
    /// Flexion DOFs per digit, for culling.
    flex: [[Option<usize>; 3]; 5],
    moved: u32,
    /// The skin as it was before the response (scratch, one per vertex).
    before: Vec<Vec3>,
}

/// Which digit, and how far along it, a vertex's skin is: `None` for the
/// palm (and back of the hand) short of the digit's sphere chain.
fn digit_of(bindings: &Bindings, v: usize, start: &[f32; 5]) -> Option<(Digit, f32)> {
    let d = bindings.primary[v];
    let b = bindings
        .of(v)
        .iter()
        .find(|b| b.sweep as usize == d.index())?;
    (b.t() >= start[d.index()] && b.weight > 0.5).then(|| (d, b.t()))
}

fn locate(t: f32) -> (u16, f32) {
    let pos = t.clamp(0.0, 1.0) * (SAMPLES - 1) as f32;
    let i = (pos.floor() as usize).min(SAMPLES - 2);
    (i as u16, pos - i as f32)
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
        // Where each digit's chain starts: past the web.
        let mut start = [0.0f32; 5];
        for s in sweeps {
            let (a, b) = (s.joint_param(1), s.joint_param(2));
            // The thumb has no web past its MCP; the fingers do.
            let past = if s.digit == Digit::Thumb { 0.2 } else { 0.35 };
            start[s.digit.index()] = a + past * (b - a);
        }
        let owner: Vec<Option<(Digit, f32)>> =
            (0..n).map(|v| digit_of(bindings, v, &start)).collect();
        let mut spheres = Vec::new();
        let mut digit_range = [(0, 0); 5];
        let mut centres = Vec::new();
        for s in sweeps {
            let k = s.digit.index();
            let first = spheres.len();
            let o = s.key_origins();
            let length: f32 = o.windows(2).map(|w| (w[1] - w[0]).length()).sum();
            let t0 = start[k];
            let count = (((1.0 - t0) * length / settings.sphere_spacing).ceil() as usize).max(1);
            let mut ts: Vec<(f32, bool)> = (0..=count)
                .map(|i| (t0 + (1.0 - t0) * i as f32 / count as f32, false))
                .collect();
            let last = s.digit.joints().len() - 1;
            for j in 2..last {
                ts.push((s.joint_param(j), true));
            }
            ts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let half = 0.5 * (1.0 - t0) / count as f32;
            // The digit's own vertices, with t and in-plane distance.
            let own: Vec<(usize, f32, Vec3)> = (0..n)
                .filter_map(|v| {
                    let (d, t) = owner[v]?;
                    if d != s.digit {
                        return None;
                    }
                    let b = bindings.of(v).iter().find(|b| b.sweep as usize == k)?;
                    Some((v, t, b.local))
                })
                .collect();
            for &(t, joint) in &ts {
                let mut ds: Vec<f32> = own
                    .iter()
                    .filter(|(_, tv, _)| (tv - t).abs() <= half.max(1.0 / (SAMPLES - 1) as f32))
                    .map(|(_, _, l)| l.truncate().length())
                    .collect();
                let Some(radius) = percentile(&mut ds, 0.9) else {
                    continue;
                };
                let (sample, frac) = locate(t);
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
                let (m, o) = s.table.frame(sample as usize, frac);
                centres.push(m * local + o);
                spheres.push(SphereSpec {
                    digit: s.digit,
                    t,
                    radius,
                    joint,
                    sample,
                    frac,
                    local,
                });
            }
            digit_range[k] = (first, spheres.len());
        }
        // Each sphere's skin: the digit's own vertices within 2.2 radii.
        let mut sphere_vertices = Lists {
            offsets: vec![0],
            items: Vec::new(),
        };
        for (i, sp) in spheres.iter().enumerate() {
            let c = centres[i];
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
                let (p, nrm) = palm.rest_point_normal(&basis);
                plane_points.push(p);
                plane_normals.push(nrm);
                planes.push(PlaneSpec {
                    uv,
                    basis,
                    half: 0.0,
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
        let flex = Digit::ALL.map(|d| {
            let joints: [Joint; 3] = if d == Digit::Thumb {
                [Joint::Mcp, Joint::Ip, Joint::Ip]
            } else {
                [Joint::Mcp, Joint::Pip, Joint::Dip]
            };
            let mut out = [None; 3];
            for (k, j) in joints.iter().enumerate() {
                if d == Digit::Thumb && k == 2 {
                    continue;
                }
                out[k] = dof::find(d, *j, Axis::Flex);
            }
            out
        });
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
        let prims = spheres.len() + planes.len();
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
            accum: vec![[Accum::default(); PARTS]; prims],
            spheres,
            digit_range,
            centres,
            sphere_vertices,
            planes,
            plane_points,
            plane_normals,
            plane_vertices,
            objects: Vec::new(),
            next_id: 1,
            contacts: Vec::with_capacity(MAX_CONTACTS),
            dropped: 0,
            flex,
            moved: 0,
            before: vec![Vec3::ZERO; n],
        })
    }

    /// The sampling intervals.
    #[must_use]
    pub fn settings(&self) -> Settings {
        self.settings
    }

    /// The spheres (their current centres are [`Collisions::centres`]).
    #[must_use]
    pub fn spheres(&self) -> &[SphereSpec] {
        &self.spheres
    }

    /// The indices of a digit's spheres, base to tip.
    #[must_use]
    pub fn digit_spheres(&self, d: Digit) -> std::ops::Range<usize> {
        let (lo, hi) = self.digit_range[d.index()];
        lo..hi
    }

    /// Where sphere `i` is on the given sweeps (not necessarily the ones of
    /// the last update).
    #[must_use]
    pub fn centre_on(&self, i: usize, sweeps: &[Sweep; 5]) -> Vec3 {
        let sp = &self.spheres[i];
        let (m, o) = sweeps[sp.digit.index()]
            .table
            .frame(sp.sample as usize, sp.frac);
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
    /// planes as of the last detection: the deepest overlap less how far its sphere lies outside
    /// the plane's disc, which is continuous as a sphere slides across the
    /// discs' edges (for fitting poses by bisection).
    #[must_use]
    pub fn palm_press(&self, a: Digit, from_t: f32) -> f32 {
        let np = self.planes.len();
        let mut deepest = f32::NEG_INFINITY;
        for i in self
            .digit_spheres(a)
            .filter(|&i| self.spheres[i].t >= from_t)
        {
            let (c, r) = (self.centres[i], self.spheres[i].radius);
            for k in 0..np {
                let (s, n) = (self.plane_points[k], self.plane_normals[k]);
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

    /// Current sphere centres.
    #[must_use]
    pub fn centres(&self) -> &[Vec3] {
        &self.centres
    }

    /// Current palm planes: point, unit normal (palmar), disc radius.
    pub fn planes(&self) -> impl Iterator<Item = (Vec3, Vec3, f32)> + '_ {
        self.planes
            .iter()
            .enumerate()
            .map(|(k, p)| (self.plane_points[k], self.plane_normals[k], p.half))
    }

    /// The contacts of the last update.
    #[must_use]
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// Contacts the last update found beyond [`MAX_CONTACTS`].
    #[must_use]
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// Vertices the last response moved (counting a vertex once per push).
    #[must_use]
    pub fn moved(&self) -> u32 {
        self.moved
    }

    /// The objects.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// Adds an object; returns its id.
    pub fn add_object(&mut self, shape: Shape) -> Result<u32, HandError> {
        let shape = shape.validate()?;
        let id = self.next_id;
        self.next_id += 1;
        self.objects.push(Object { id, shape });
        Ok(id)
    }

    /// The object with this id.
    pub fn object(&self, id: u32) -> Result<&Object, HandError> {
        self.objects
            .iter()
            .find(|o| o.id == id)
            .ok_or_else(|| self.no_object(id))
    }

    fn object_mut(&mut self, id: u32) -> Result<&mut Object, HandError> {
        match self.objects.iter().position(|o| o.id == id) {
            Some(k) => Ok(&mut self.objects[k]),
            None => Err(self.no_object(id)),
        }
    }

    /// The error for an id that is not there, listing those that are.
    fn no_object(&self, id: u32) -> HandError {
        let known: Vec<String> = self.objects.iter().map(|o| o.id.to_string()).collect();
        HandError::InvalidArgument(if known.is_empty() {
            format!("no object has id {id}: there are no objects")
        } else {
            format!(
                "no object has id {id}; the objects are {}",
                known.join(", ")
            )
        })
    }

    /// Replaces an object's shape (keeping its id).
    pub fn set_object(&mut self, id: u32, shape: Shape) -> Result<(), HandError> {
        let shape = shape.validate()?;
        self.object_mut(id)?.shape = shape;
        Ok(())
    }

    /// Moves an object: a sphere's centre, a plane's point or a capsule's
    /// midpoint goes to `to`.
    pub fn move_object(&mut self, id: u32, to: Vec3) -> Result<(), HandError> {
        if !to.is_finite() {
            return Err(HandError::NotFinite(format!("object position {to}")));
        }
        let o = self.object_mut(id)?;
        o.shape = o.shape.translated(to);
        Ok(())
    }

    /// Removes every object.
    pub fn clear_objects(&mut self) {
        self.objects.clear();
    }

    /// Moves `other`'s objects into this model (after a rebuild).
    pub fn take_objects(&mut self, other: &mut Collisions) {
        self.objects = std::mem::take(&mut other.objects);
        self.next_id = other.next_id;
    }

    /// Removes an object.
    pub fn remove_object(&mut self, id: u32) -> Result<(), HandError> {
        self.object_mut(id)?;
        self.objects.retain(|o| o.id != id);
        Ok(())
    }

    fn flex_sum(&self, pose: &Pose, d: Digit) -> f32 {
        self.flex[d.index()]
            .iter()
            .flatten()
            .map(|&i| pose[i])
            .sum()
    }

    fn push_contact(&mut self, c: Contact) {
        if self.contacts.len() < MAX_CONTACTS {
            self.contacts.push(c);
        } else {
            self.dropped += 1;
        }
    }

    /// Moves the primitives to the current sweeps and palm surface and finds
    /// the contacts. Allocates nothing.
    pub fn detect(&mut self, pose: &Pose, sweeps: &[Sweep; 5], palm: &Palm, respond: bool) {
        for (i, sp) in self.spheres.iter().enumerate() {
            let table: &SweepTable = &sweeps[sp.digit.index()].table;
            let (m, o) = table.frame(sp.sample as usize, sp.frac);
            self.centres[i] = m * sp.local + o;
        }
        for (k, pl) in self.planes.iter().enumerate() {
            let (p, n) = palm.point_normal(&pl.basis);
            self.plane_points[k] = p;
            self.plane_normals[k] = n;
        }
        self.contacts.clear();
        self.dropped = 0;
        if respond {
            for a in &mut self.accum {
                *a = [Accum::default(); PARTS];
            }
        }
        // Bounding sphere of each digit's chain.
        let mut bounds = [(Vec3::ZERO, 0.0f32); 5];
        for (k, &(lo, hi)) in self.digit_range.iter().enumerate() {
            if lo == hi {
                continue;
            }
            let c = self.centres[lo..hi].iter().copied().sum::<Vec3>() / (hi - lo) as f32;
            let r = (lo..hi)
                .map(|i| (self.centres[i] - c).length() + self.spheres[i].radius)
                .fold(0.0f32, f32::max);
            bounds[k] = (c, r);
        }
        let flex = Digit::ALL.map(|d| self.flex_sum(pose, d));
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
                for i in self.digit_range[a].0..self.digit_range[a].1 {
                    for j in self.digit_range[b].0..self.digit_range[b].1 {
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
                        if respond {
                            self.accum[i][b].add(point, n, reach, cull);
                            self.accum[j][a].add(point, -n, reach, cull);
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
                    // different ways, and their mean says little.
                    let fade = cull
                        * (1.0 - smoothstep((lateral - half) / half))
                        * smoothstep((h + 0.5 * r) / r);
                    // Beside its disc, a plane reports a sphere in front of
                    // it by what overlap is left after the distance from the
                    // disc (so a contact does not appear at full depth as a
                    // sphere slides onto the disc).
                    let beside = (lateral - half).max(0.0);
                    let depth = r - allow - h - beside;
                    let point = c - n * (0.5 * (h + r));
                    if depth > 0.0 && h >= -r && (beside == 0.0 || h >= 0.0) {
                        self.push_contact(Contact {
                            position: point,
                            normal: n,
                            depth,
                            a: Part::Palm,
                            b: pa,
                        });
                    }
                    if respond {
                        self.accum[base + k][a].add(point, n, reach, fade);
                        self.accum[i][PALM_CODE as usize].add(point, -n, reach, fade);
                    }
                }
            }
        }
        // Objects against the spheres and the palm planes.
        for oi in 0..self.objects.len() {
            let obj = self.objects[oi];
            let po = Part::Object(obj.id);
            for i in 0..self.spheres.len() {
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

    /// Pushes skin out of the contacts found by [`Collisions::detect`]
    /// (called with `respond`), then out of the objects. Allocates nothing.
    pub fn respond(&mut self, positions: &mut [Vec3]) {
        let mut moved = 0;
        // How far a push fades with distance from its contact is judged
        // where the skin was before any push: judged after earlier pushes,
        // each fade's slope would multiply the next, and overlapping
        // primitives would turn a small change of pose into a large one.
        let before = &mut self.before[..positions.len()];
        before.copy_from_slice(positions);
        let base = self.spheres.len();
        for (prim, acc) in self.accum.iter().enumerate() {
            // The separating planes of this primitive, one per part it
            // touches: `(n, n·point, point, most it may push, strength)`.
            let mut active = [(Vec3::ZERO, 0.0f32, Vec3::ZERO, 0.0f32, 0.0f32); PARTS];
            let mut count = 0;
            for a in acc {
                if a.weight <= 0.0 || a.strength <= 0.0 {
                    continue;
                }
                let point = a.point / a.weight;
                // Where the overlaps' normals disagree (a sphere sunk among
                // planes that face different ways) their mean turns fast
                // with the pose and says little: the push fades out as the
                // normals' agreement (the length of their weighted mean)
                // drops from 0.6 to 0.3.
                let agree = a.normal.length() / a.weight;
                let strength = a.strength * smoothstep((agree - 0.3) / 0.3);
                if strength <= 0.0 {
                    continue;
                }
                let n = a.normal / (agree * a.weight);
                // Never farther than the primitives overlap (plus the soft
                // zone): skin far past the plane lies there for another
                // reason (the plane stands for a small disc or sphere, or the
                // primitives only near each other), and pushing it all the
                // way would flatten the part.
                let limit = (a.reach - MARGIN).max(0.0) + SOFT;
                active[count] = (n, n.dot(point), point, limit, strength);
                count += 1;
            }
            if count == 0 {
                continue;
            }
            let (list, reach) = if prim < base {
                (self.sphere_vertices.get(prim), self.spheres[prim].radius)
            } else {
                (
                    self.plane_vertices.get(prim - base),
                    self.planes[prim - base].half,
                )
            };
            // One pass over the primitive's skin for all its planes; each
            // vertex meets them in the same order as plane by plane.
            for &v in list {
                let p = &mut positions[v as usize];
                for &(n, d0, point, limit, strength) in &active[..count] {
                    // The primitive's skin belongs on the side `n` points
                    // away from: its height there is `n·point − n·p`.
                    let push = soft_push(d0 - n.dot(*p)).min(limit);
                    if push <= 0.0 {
                        continue;
                    }
                    let fade =
                        1.0 - smoothstep(((before[v as usize] - point).length() - reach) / reach);
                    if fade > 0.0 {
                        *p -= n * (push * fade * strength);
                        moved += 1;
                    }
                }
            }
        }
        for obj in &self.objects {
            for p in positions.iter_mut() {
                let (dist, n) = obj.shape.distance(*p);
                let push = soft_push(dist);
                if push > 0.0 {
                    *p += n * push;
                    moved += 1;
                }
            }
        }
        self.moved = moved;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn part_codes_round_trip() {
        for code in [0, 1, 2, 3, 4, 5, 6, 7, 100] {
            assert_eq!(Part::from_code(code).code(), code);
        }
        assert_eq!(Part::from_code(8).name(), "object:2");
        assert_eq!(Part::from_code(5).name(), "palm");
        assert_eq!(Part::from_code(1).name(), "index");
    }

    #[test]
    fn shape_distances() {
        let s = Shape::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let (d, n) = s.distance(Vec3::new(0.0, 2.0, 0.0));
        assert!((d - 1.0).abs() < 1e-6 && (n - Vec3::Y).length() < 1e-6);
        let p = Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
        };
        assert!((p.distance(Vec3::new(3.0, -0.5, 1.0)).0 + 0.5).abs() < 1e-6);
        let c = Shape::Capsule {
            a: Vec3::ZERO,
            b: Vec3::X,
            radius: 0.5,
        };
        assert!((c.distance(Vec3::new(0.5, 1.0, 0.0)).0 - 0.5).abs() < 1e-6);
        assert!((c.distance(Vec3::new(2.0, 0.0, 0.0)).0 - 0.5).abs() < 1e-6);
    }

    #[test]
    fn bad_shapes_are_refused() {
        assert!(Shape::Sphere {
            center: Vec3::NAN,
            radius: 1.0
        }
        .validate()
        .is_err());
        assert!(Shape::Sphere {
            center: Vec3::ZERO,
            radius: -1.0
        }
        .validate()
        .is_err());
        assert!(Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::ZERO
        }
        .validate()
        .is_err());
        let p = Shape::Plane {
            point: Vec3::ZERO,
            normal: Vec3::new(0.0, 2.0, 0.0),
        }
        .validate()
        .unwrap();
        assert_eq!(
            p,
            Shape::Plane {
                point: Vec3::ZERO,
                normal: Vec3::Y
            }
        );
    }
}

//! What the viewer draws besides the skin: overlay primitives built from a
//! hand, as flat instance arrays the renderer uploads as they are. Pure
//! Rust, no browser. Buffers are cleared and refilled, so after the first
//! frames building them allocates nothing.

use glam::{Mat3, Vec2, Vec3};

use super::pose::Handle;
use crate::hand::{Digit, Hand, JointId};

/// Floats per instance: sphere `x y z r  r g b a`.
pub const SPHERE_STRIDE: usize = 8;
/// Disc `x y z  nx ny nz  radius  r g b a`.
pub const DISC_STRIDE: usize = 11;
/// Line `ax ay az  bx by bz  r g b a  width(CSS px)`.
pub const LINE_STRIDE: usize = 11;
/// Point `x y z  r g b a  size(CSS px)`.
pub const POINT_STRIDE: usize = 8;

type Rgba = [f32; 4];

const PALM_GRID: Rgba = [0.45, 0.3, 0.85, 0.8];
const PALM_POINT: Rgba = [0.45, 0.3, 0.85, 1.0];
const PALM_MOVING: Rgba = [0.92, 0.12, 0.1, 1.0];
const SPHERE: Rgba = [0.3, 0.72, 0.86, 1.0];
const JOINT_SPHERE: Rgba = [1.0, 0.74, 0.18, 1.0];
const WEB_SPHERE: Rgba = [0.62, 0.5, 0.95, 1.0];
const PLANE: Rgba = [0.3, 0.78, 0.42, 0.22];
const PLANE_NORMAL: Rgba = [0.08, 0.4, 0.16, 0.9];
const CONTACT: Rgba = [1.0, 0.1, 0.08, 1.0];
const CONTACT_NORMAL: Rgba = [1.0, 0.9, 0.1, 1.0];
const BONE: Rgba = [0.95, 0.95, 0.98, 0.95];
const JOINT: Rgba = [0.2, 0.22, 0.3, 1.0];
const SWEEP: Rgba = [0.1, 0.55, 0.95, 0.95];
const KEY: Rgba = [0.1, 0.35, 0.75, 1.0];
const AXES: [Rgba; 3] = [
    [0.9, 0.2, 0.2, 0.95],
    [0.2, 0.75, 0.25, 0.95],
    [0.2, 0.4, 0.95, 0.95],
];
const LINE: Rgba = [0.62, 0.16, 0.42, 0.95];
const STROKE: Rgba = [0.95, 0.25, 0.55, 1.0];
const HANDLE: Rgba = [0.97, 0.97, 1.0, 0.92];
const HANDLE_HOVER: Rgba = [1.0, 0.6, 0.12, 1.0];
const HANDLE_ACTIVE: Rgba = [1.0, 0.42, 0.05, 1.0];

/// The overlays one can switch on, by name.
pub const OVERLAY_NAMES: [&str; 8] = [
    "handles", "skeleton", "sweeps", "palm", "spheres", "planes", "contacts", "lines",
];

/// Which overlays are on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shown([bool; OVERLAY_NAMES.len()]);

impl Default for Shown {
    /// Joint handles only.
    fn default() -> Self {
        let mut s = Shown([false; OVERLAY_NAMES.len()]);
        s.0[0] = true;
        s
    }
}

impl Shown {
    /// Whether an overlay is on; `None` for an unknown name.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<bool> {
        OVERLAY_NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| self.0[i])
    }

    /// Switches an overlay; `false` for an unknown name.
    pub fn set(&mut self, name: &str, on: bool) -> bool {
        match OVERLAY_NAMES.iter().position(|n| *n == name) {
            Some(i) => {
                self.0[i] = on;
                true
            }
            None => false,
        }
    }

    fn on(&self, name: &str) -> bool {
        self.get(name).unwrap_or(false)
    }
}

/// Instances of each primitive kind, flat.
#[derive(Debug, Clone, Default)]
pub struct Layer {
    /// See [`SPHERE_STRIDE`].
    pub spheres: Vec<f32>,
    /// See [`DISC_STRIDE`].
    pub discs: Vec<f32>,
    /// See [`LINE_STRIDE`].
    pub lines: Vec<f32>,
    /// See [`POINT_STRIDE`].
    pub points: Vec<f32>,
}

impl Layer {
    fn clear(&mut self) {
        self.spheres.clear();
        self.discs.clear();
        self.lines.clear();
        self.points.clear();
    }

    fn sphere(&mut self, c: Vec3, r: f32, col: Rgba) {
        self.spheres.extend_from_slice(&[c.x, c.y, c.z, r]);
        self.spheres.extend_from_slice(&col);
    }

    fn disc(&mut self, p: Vec3, n: Vec3, r: f32, col: Rgba) {
        self.discs
            .extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z, r]);
        self.discs.extend_from_slice(&col);
    }

    fn line(&mut self, a: Vec3, b: Vec3, col: Rgba, width: f32) {
        self.lines
            .extend_from_slice(&[a.x, a.y, a.z, b.x, b.y, b.z]);
        self.lines.extend_from_slice(&col);
        self.lines.push(width);
    }

    fn point(&mut self, p: Vec3, col: Rgba, size: f32) {
        self.points.extend_from_slice(&[p.x, p.y, p.z]);
        self.points.extend_from_slice(&col);
        self.points.push(size);
    }

    /// Instances of each kind: spheres, discs, lines, points.
    #[must_use]
    pub fn counts(&self) -> [usize; 4] {
        [
            self.spheres.len() / SPHERE_STRIDE,
            self.discs.len() / DISC_STRIDE,
            self.lines.len() / LINE_STRIDE,
            self.points.len() / POINT_STRIDE,
        ]
    }
}

/// Everything over the skin: `under` is drawn with depth before the skin
/// (through it when `xray`), `top` over everything. Hand coordinates.
#[derive(Debug, Clone, Default)]
pub struct Overlays {
    /// Inside the hand or lying on it.
    pub under: Layer,
    /// Over everything.
    pub top: Layer,
    /// Whether the skin is drawn see-through so the inside shows.
    pub xray: bool,
}

/// What the pointer is doing, for drawing handles and strokes.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pointer<'a> {
    /// The handle under the pointer.
    pub hover: Option<usize>,
    /// The handle being dragged.
    pub active: Option<usize>,
    /// The stroke being drawn, `(u, v)`.
    pub stroke: &'a [Vec2],
    /// Always show the palm lines (sketch mode).
    pub sketching: bool,
}

/// Lifts points on the palm surface a little off the skin, so lines on it
/// show over it.
const LIFT: f32 = 0.0007;

fn palm_point(hand: &Hand, uv: Vec2) -> Vec3 {
    let palm = hand.palm();
    let (p, n) = palm.point_normal(&palm.surface().basis_at(uv.x, uv.y));
    p + outward(hand, n) * LIFT
}

/// The palm surface's normal turned to point out of the palm (its sign
/// depends on the side and the file's conventions; the tangent planes of the
/// collision stage face out).
fn outward(hand: &Hand, n: Vec3) -> Vec3 {
    let facing: f32 = hand.collisions().planes().map(|(_, pn, _)| pn.dot(n)).sum();
    if facing < 0.0 {
        -n
    } else {
        n
    }
}

/// Refills `out` from the hand as last updated.
pub fn build(
    hand: &Hand,
    shown: &Shown,
    handles: &[Handle],
    ptr: &Pointer<'_>,
    out: &mut Overlays,
) {
    out.under.clear();
    out.top.clear();
    let j = hand.joint_positions();
    let joint = |id: JointId| Vec3::from_slice(&j[3 * id.index()..3 * id.index() + 3]);
    if shown.on("skeleton") {
        for d in Digit::ALL {
            let mut prev = joint(JointId::Wrist);
            for &id in d.joints() {
                let p = joint(id);
                out.under.line(prev, p, BONE, 3.0);
                out.under.point(p, JOINT, 7.0);
                prev = p;
            }
        }
        out.under.point(joint(JointId::Wrist), JOINT, 9.0);
    }
    if shown.on("sweeps") {
        const N: usize = 48;
        for s in hand.sweeps() {
            let mut prev = s.eval(0.0).origin;
            for i in 1..=N {
                let p = s.eval(i as f32 / N as f32).origin;
                out.under.line(prev, p, SWEEP, 2.5);
                prev = p;
            }
            for (o, q) in s.key_origins().iter().zip(s.key_rotations()) {
                let m = Mat3::from_quat(*q);
                for (axis, col) in [m.x_axis, m.y_axis, m.z_axis].into_iter().zip(AXES) {
                    out.under.line(*o, *o + axis * 0.006, col, 1.5);
                }
                out.under.point(*o, KEY, 6.0);
            }
        }
    }
    if shown.on("palm") {
        let palm = hand.palm();
        const S: usize = 13;
        let at = |i: usize, k: usize| {
            palm.point_normal(
                &palm
                    .surface()
                    .basis_at(i as f32 / (S - 1) as f32, k as f32 / (S - 1) as f32),
            )
            .0
        };
        for i in 0..S {
            for k in 0..S - 1 {
                out.under.line(at(i, k), at(i, k + 1), PALM_GRID, 1.5);
                out.under.line(at(k, i), at(k + 1, i), PALM_GRID, 1.5);
            }
        }
        for (i, p) in palm.grid().iter().enumerate() {
            let moving = palm.is_moving(i);
            out.under.point(
                *p,
                if moving { PALM_MOVING } else { PALM_POINT },
                if moving { 10.0 } else { 6.0 },
            );
        }
    }
    let c = hand.collisions();
    if shown.on("spheres") {
        for (sp, p) in c.spheres().iter().zip(c.centres()) {
            let colour = if sp.joint {
                JOINT_SPHERE
            } else if sp.web {
                WEB_SPHERE
            } else {
                SPHERE
            };
            out.under.sphere(*p, sp.radius, colour);
        }
    }
    if shown.on("planes") {
        for (p, n, r) in c.planes() {
            // On top: they lie on the skin and would show through it in patches.
            out.top.disc(p, n, r, PLANE);
            out.top.line(p, p + n * 0.008, PLANE_NORMAL, 1.5);
        }
    }
    if shown.on("contacts") {
        for k in hand.contacts() {
            out.top.line(
                k.position,
                k.position + k.normal * 0.01,
                CONTACT_NORMAL,
                2.5,
            );
            out.top.point(k.position, CONTACT, 9.0);
        }
    }
    if shown.on("lines") || ptr.sketching {
        for l in hand.palm_lines() {
            let mut prev = palm_point(hand, l.points[0]);
            for uv in &l.points[1..] {
                let p = palm_point(hand, *uv);
                out.under.line(prev, p, LINE, 3.0);
                prev = p;
            }
        }
    }
    if ptr.stroke.len() >= 2 {
        let mut prev = palm_point(hand, ptr.stroke[0]);
        for uv in &ptr.stroke[1..] {
            let p = palm_point(hand, *uv);
            out.top.line(prev, p, STROKE, 3.5);
            prev = p;
        }
    }
    if shown.on("handles") && !ptr.sketching {
        for (i, h) in handles.iter().enumerate() {
            let (col, size) = if ptr.active == Some(i) {
                (HANDLE_ACTIVE, 17.0)
            } else if ptr.hover == Some(i) {
                (HANDLE_HOVER, 16.0)
            } else {
                (HANDLE, 11.0)
            };
            out.top.point(joint(h.joint), col, size);
        }
    }
    out.xray = ["skeleton", "sweeps", "palm", "spheres"]
        .iter()
        .any(|n| shown.on(n));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::Side;
    use crate::viewer::pose::handles;

    #[test]
    fn overlays_build_what_is_switched_on() {
        let mut hand = Hand::default_hand(Side::Left, 2000).unwrap();
        hand.set_preset("fist").unwrap();
        hand.update();
        let hs = handles();
        let mut out = Overlays::default();
        let mut shown = Shown::default();
        build(&hand, &shown, &hs, &Pointer::default(), &mut out);
        assert_eq!(out.top.counts(), [0, 0, 0, 17]);
        assert_eq!(out.under.counts(), [0, 0, 0, 0]);
        assert!(!out.xray);
        for n in OVERLAY_NAMES {
            assert!(shown.set(n, true));
        }
        assert!(!shown.set("nonsense", true));
        assert_eq!(shown.get("nonsense"), None);
        build(
            &hand,
            &shown,
            &hs,
            &Pointer {
                hover: Some(2),
                ..Pointer::default()
            },
            &mut out,
        );
        let [spheres, _, lines, points] = out.under.counts();
        assert_eq!(spheres, hand.collisions().spheres().len());
        assert!(lines > 300 && points > 54 + 25, "{lines} {points}");
        let [_, discs, _, top_points] = out.top.counts();
        assert_eq!(discs, hand.collisions().planes().count());
        assert_eq!(top_points, 17 + hand.contacts().len());
        assert!(!hand.contacts().is_empty());
        assert!(out.xray);
        // Every number is finite: the renderer uploads them as they are.
        for v in out
            .under
            .lines
            .iter()
            .chain(&out.top.points)
            .chain(&out.under.spheres)
        {
            assert!(v.is_finite());
        }
        // The moving interpolation points are red and larger.
        let red = out
            .under
            .points
            .chunks(POINT_STRIDE)
            .filter(|p| p[3] > 0.9 && p[4] < 0.2)
            .count();
        assert_eq!(red, 8);
    }

    #[test]
    fn palm_lines_lie_on_the_palm_side_of_the_skin() {
        let mut hand = Hand::default_hand(Side::Right, 2000).unwrap();
        hand.update();
        let mut shown = Shown([false; OVERLAY_NAMES.len()]);
        shown.set("lines", true);
        let mut out = Overlays::default();
        build(&hand, &shown, &[], &Pointer::default(), &mut out);
        assert!(out.under.counts()[2] > 10);
        // The default hand's palm faces +Z: lifted points sit in front of it.
        let palm = hand.palm();
        let (p, _) = palm.point_normal(&palm.surface().basis_at(0.5, 0.5));
        let lifted = palm_point(&hand, Vec2::new(0.5, 0.5));
        assert!(lifted.z > p.z, "{p} → {lifted}");
    }
}

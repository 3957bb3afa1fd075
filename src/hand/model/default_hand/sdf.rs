//! The default hand's shape: a signed distance field (millimetres)
//! assembled from simple pieces placed on the joints of the [`Layout`], so
//! the geometry follows the skeleton:
//!
//! - each finger and the thumb is a chain of *round cones* (tapered capsules)
//!   from joint to joint, with an elliptic cross-section flattened
//!   dorso-palmarly (also at the rounded tip), plus small ellipsoids for the
//!   palmar pad of the distal phalanx and the slight dorsal bump of the PIP
//!   (thumb: IP) joint;
//! - the palm, with the wrist stub, is a *pillow* ([`PalmShape`]): a
//!   rounded planar outline squeezed between a dorsal and a palmar height
//!   field;
//! - ellipsoids add the dorsal knuckle bumps of the MCP joints and the first
//!   dorsal interosseous between the thumb and index metacarpals.
//!
//! The pieces are joined with the quadratic polynomial smooth minimum
//! `min(a, b) - h²/4k`, `h = max(k - |a - b|, 0)` (Quilez, "smooth minimum"),
//! with radius `k` from 3 mm (pads, bumps) to 14 mm (first interosseous):
//! 7 mm between fingers and palm, 12 mm for the thumb.
//!
//! The field is a small program (op `i` writes slot `i`; operands are
//! earlier slots); each block of the extraction runs the program pruned, by
//! interval bounds over the block, to the few pieces that can matter there
//! (the [`Field`] implementation).

use glam::Vec3;

use super::layout::{
    DigitFrame, Layout, FINGERS, FINGER_FLATTEN, THUMB_FLATTEN, THUMB_LENGTHS, THUMB_RADII,
    TIP_FLESH,
};
use super::palm_shape::PalmShape;
use crate::geom::isosurface::Field;
use crate::geom::sdf::{Ellipsoid, RoundCone};
use crate::hand::model::skeleton::JointId;

/// One piece of the hand's field.
#[derive(Clone, Debug)]
enum Prim {
    Cone(RoundCone),
    Ellipsoid(Ellipsoid),
    Palm(Box<PalmShape>),
}

impl Prim {
    #[inline]
    fn eval(&self, p: Vec3) -> f32 {
        match self {
            Prim::Cone(c) => c.eval(p),
            Prim::Ellipsoid(e) => e.eval(p),
            Prim::Palm(m) => m.eval(p),
        }
    }

    /// A ball holding the primitive, and a factor `f` such that the value
    /// is at least `f` times the distance to the ball.
    fn bound(&self) -> (Vec3, f32, f32) {
        match self {
            Prim::Cone(c) => c.bound(),
            Prim::Ellipsoid(e) => e.bound(),
            Prim::Palm(m) => m.bound(),
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Op {
    Prim(u16),
    /// Smooth minimum of two slots with radius `k` (0: plain minimum).
    Min(u16, u16, f32),
}

/// One smooth minimum of a compiled program: slots `a` and `b` with radius
/// `k`, and `q = 1 / 4k`.
#[derive(Clone, Copy, Debug)]
struct Combine {
    a: u16,
    b: u16,
    k: f32,
    q: f32,
}

/// A compiled program: its primitives fill the first slots, then each
/// combine fills the next; the last slot is the value.
#[derive(Default)]
struct Programs {
    prims: Vec<u16>,
    mins: Vec<Combine>,
    /// Per program: start and length in `prims`, start and length in `mins`.
    ranges: Vec<[u32; 4]>,
}

/// Largest program length.
const MAX_OPS: usize = 128;

/// Bound on how much faster than distance the primitives can change.
const LIPSCHITZ: f32 = 1.2;

/// The hand's field (millimetres): its primitives and the program joining
/// them.
pub(super) struct HandSdf {
    prims: Vec<Prim>,
    bounds: Vec<(Vec3, f32, f32)>,
    ops: Vec<Op>,
    lo: Vec3,
    hi: Vec3,
}

/// Builds the program.
struct Builder {
    prims: Vec<Prim>,
    ops: Vec<Op>,
}

impl Builder {
    fn prim(&mut self, p: Prim) -> u16 {
        self.prims.push(p);
        self.ops.push(Op::Prim((self.prims.len() - 1) as u16));
        (self.ops.len() - 1) as u16
    }

    fn min(&mut self, a: u16, b: u16, k: f32) -> u16 {
        self.ops.push(Op::Min(a, b, k));
        (self.ops.len() - 1) as u16
    }

    fn min_all(&mut self, items: &[u16], k: f32) -> u16 {
        let mut acc = items[0];
        for &b in &items[1..] {
            acc = self.min(acc, b, k);
        }
        acc
    }

    /// A digit through `joints` (base, two knuckles, tip joint): three
    /// tapered round cones out to the skin beyond the tip, a pad on the
    /// distal phalanx, and a dorsal bump over the joint `bump.0` (the PIP, or
    /// the thumb's IP), inset `bump.1` and `bump.2` high (mm).
    fn digit(
        &mut self,
        fr: DigitFrame,
        joints: [Vec3; 4],
        radii: [f32; 4],
        flat: f32,
        distal: f32,
        bump: (usize, f32, f32),
    ) -> u16 {
        let [a, b, c, tip] = joints;
        let [r0, r1, r2, r3] = radii;
        let end = tip + fr.axis * (TIP_FLESH - r3);
        let s1 = self.prim(Prim::Cone(RoundCone::new(a, b, r0, r1, fr.pad, flat)));
        let s2 = self.prim(Prim::Cone(RoundCone::new(b, c, r1, r2, fr.pad, flat)));
        let s3 = self.prim(Prim::Cone(RoundCone::new(c, end, r2, r3, fr.pad, flat)));
        let mut digit = self.min_all(&[s1, s2, s3], 0.0);
        let dlen = distal + TIP_FLESH;
        let pad = self.prim(Prim::Ellipsoid(Ellipsoid::oriented(
            c + fr.axis * (0.45 * dlen) + fr.pad * (0.33 * r2),
            fr.axis,
            fr.pad,
            Vec3::new(0.45 * dlen, 0.62 * r2, 0.78 * r2),
        )));
        digit = self.min(digit, pad, 3.0);
        let (k, inset, height) = bump;
        let r = radii[k];
        let knuckle = self.prim(Prim::Ellipsoid(Ellipsoid::oriented(
            joints[k] - fr.pad * (r * flat - inset),
            fr.axis,
            fr.pad,
            Vec3::new(6.5, height, 0.72 * r),
        )));
        self.min(digit, knuckle, 3.0)
    }
}

impl HandSdf {
    pub(super) fn new(layout: &Layout) -> Self {
        let mut b = Builder {
            prims: Vec::new(),
            ops: Vec::new(),
        };
        let j = |id: JointId| layout.joint(id);

        // Palm, wrist and eminences.
        let palm = b.prim(Prim::Palm(Box::new(PalmShape::hand())));
        let mut body = palm;
        let thumb = layout.frames[0];
        let t_cmc = j(JointId::ThumbCmc);
        let t_mcp = j(JointId::ThumbMcp);
        // The first dorsal interosseous, between the thumb and index
        // metacarpals on the back of the hand.
        let interosseous = b.prim(Prim::Ellipsoid(Ellipsoid::oriented(
            Vec3::new(30.0, 45.0, -2.0),
            Vec3::new(-0.45, 1.0, 0.0),
            Vec3::Z,
            Vec3::new(22.0, 7.0, 11.0),
        )));
        body = b.min(body, interosseous, 14.0);

        // Fingers.
        let mut fingers = Vec::new();
        let mut knuckles = Vec::new();
        for (f, spec) in FINGERS.iter().enumerate() {
            let fr = layout.frames[f + 1];
            let base = 5 + 5 * f;
            let [mcp, pip, dip, tip] = [1, 2, 3, 4].map(|k| layout.joints[base + k]);
            let r0 = spec.radii[0];
            let finger = b.digit(
                fr,
                [mcp, pip, dip, tip],
                spec.radii,
                FINGER_FLATTEN,
                spec.lengths[3],
                (1, 3.4, 3.2),
            );
            fingers.push(finger);
            knuckles.push(b.prim(Prim::Ellipsoid(Ellipsoid::oriented(
                mcp - fr.pad * 5.0,
                fr.axis,
                fr.pad,
                Vec3::new(9.0, 5.0, 0.75 * r0),
            ))));
        }
        let fingers = b.min_all(&fingers, 0.0);
        let mut hand = b.min(body, fingers, 7.0);
        for &k in &knuckles {
            hand = b.min(hand, k, 4.0);
        }

        // Thumb.
        let (t_ip, t_tip) = (j(JointId::ThumbIp), j(JointId::ThumbTip));
        let th = b.digit(
            thumb,
            [t_cmc, t_mcp, t_ip, t_tip],
            THUMB_RADII,
            THUMB_FLATTEN,
            THUMB_LENGTHS[2],
            (2, 3.2, 3.4),
        );
        b.min(hand, th, 12.0);

        assert!(b.ops.len() <= MAX_OPS);
        let bounds: Vec<(Vec3, f32, f32)> = b.prims.iter().map(Prim::bound).collect();
        let (lo, hi) = bounds.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), &(c, r, _)| (lo.min(c - Vec3::splat(r)), hi.max(c + Vec3::splat(r))),
        );
        Self {
            prims: b.prims,
            bounds,
            ops: b.ops,
            lo,
            hi,
        }
    }

    /// Runs program `id` of `progs` at `p`.
    #[inline]
    fn run(&self, progs: &Programs, id: usize, p: Vec3, slots: &mut [f32; MAX_OPS]) -> f32 {
        let [ps, pl, ms, ml] = progs.ranges[id].map(|v| v as usize);
        for (slot, &j) in slots.iter_mut().zip(&progs.prims[ps..ps + pl]) {
            *slot = self.prims[j as usize].eval(p);
        }
        for (i, c) in progs.mins[ms..ms + ml].iter().enumerate() {
            let (a, b) = (slots[c.a as usize], slots[c.b as usize]);
            let h = (c.k - (a - b).abs()).max(0.0);
            slots[pl + i] = a.min(b) - h * h * c.q;
        }
        slots[pl + ml - 1]
    }

    /// The full field at `p` (slow path; for tests).
    #[cfg(test)]
    fn eval(&self, p: Vec3) -> f32 {
        let mut progs = Programs::default();
        self.prune(Vec3::ZERO, f32::INFINITY, &mut progs);
        self.run(&progs, 0, p, &mut [0.0; MAX_OPS])
    }

    /// Appends to `out` the program pruned for the ball around `c` of radius
    /// `radius`: smooth minima whose operands cannot come within their blend
    /// radius of each other there are replaced by the smaller operand.
    fn prune(&self, c: Vec3, radius: f32, out: &mut Programs) {
        let n = self.ops.len();
        let mut iv = [(0.0f32, 0.0f32); MAX_OPS];
        let mut alias = [0u16; MAX_OPS];
        let far_cut = 2.0 * LIPSCHITZ * radius + 20.0;
        for (i, op) in self.ops.iter().enumerate() {
            match *op {
                Op::Prim(j) => {
                    let (bc, br, f) = self.bounds[j as usize];
                    let lower = f * (c.distance(bc) - br) - radius;
                    iv[i] = if lower > far_cut {
                        (lower, f32::INFINITY)
                    } else {
                        let d = self.prims[j as usize].eval(c);
                        (d - LIPSCHITZ * radius, d + LIPSCHITZ * radius)
                    };
                    alias[i] = i as u16;
                }
                Op::Min(a, b, k) => {
                    let (a, b) = (alias[a as usize], alias[b as usize]);
                    let ((la, ha), (lb, hb)) = (iv[a as usize], iv[b as usize]);
                    if lb >= ha + k {
                        alias[i] = a;
                        iv[i] = iv[a as usize];
                    } else if la >= hb + k {
                        alias[i] = b;
                        iv[i] = iv[b as usize];
                    } else {
                        alias[i] = i as u16;
                        iv[i] = (la.min(lb) - 0.25 * k, ha.min(hb));
                    }
                }
            }
        }
        let mut live = [false; MAX_OPS];
        live[alias[n - 1] as usize] = true;
        for i in (0..n).rev() {
            if let (true, Op::Min(a, b, _)) = (live[i], self.ops[i]) {
                if alias[i] as usize == i {
                    live[alias[a as usize] as usize] = true;
                    live[alias[b as usize] as usize] = true;
                }
            }
        }
        // Primitives first, then the combines in their (topological) order.
        let mut remap = [0u16; MAX_OPS];
        let (ps, ms) = (out.prims.len(), out.mins.len());
        for i in 0..n {
            if let (true, Op::Prim(j)) = (live[i], self.ops[i]) {
                remap[i] = (out.prims.len() - ps) as u16;
                out.prims.push(j);
            }
        }
        let np = out.prims.len() - ps;
        for i in 0..n {
            if let (true, Op::Min(a, b, k), true) = (live[i], self.ops[i], alias[i] as usize == i) {
                remap[i] = (np + out.mins.len() - ms) as u16;
                // A plain minimum is a smooth one with a negligible radius.
                let k = k.max(1e-4);
                out.mins.push(Combine {
                    a: remap[alias[a as usize] as usize],
                    b: remap[alias[b as usize] as usize],
                    k,
                    q: 0.25 / k,
                });
            }
        }
        out.ranges
            .push([ps, np, ms, out.mins.len() - ms].map(|v| v as u32));
    }
}

/// Per extraction: the programs of the blocks, and the slots to run them in.
pub(super) struct BlockPrograms {
    progs: Programs,
    slots: [f32; MAX_OPS],
}

impl Default for BlockPrograms {
    fn default() -> Self {
        Self {
            progs: Programs::default(),
            slots: [0.0; MAX_OPS],
        }
    }
}

/// Each block gets the program pruned for its ball.
impl Field for HandSdf {
    type Blocks = BlockPrograms;

    fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    fn add_block(&self, blocks: &mut BlockPrograms, centre: Vec3, radius: f32) {
        self.prune(centre, radius, &mut blocks.progs);
    }

    #[inline]
    fn eval(&self, blocks: &mut BlockPrograms, block: usize, p: Vec3) -> f32 {
        self.run(&blocks.progs, block, p, &mut blocks.slots)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pruned_programs_match_the_full_field() {
        // Balls the size of the extraction's blocks at a 2 mm spacing, on a
        // lattice over the hand, each probed at points inside it.
        let sdf = HandSdf::new(&Layout::new());
        let radius = 2.1 * 2.0 * 3f32.sqrt();
        let mut blocks = BlockPrograms::default();
        let mut id = 0;
        let mut worst = 0.0f32;
        let mut k = 0u32;
        let n = ((sdf.hi - sdf.lo) / 8.0).ceil().as_ivec3();
        for i in 0..=n.x {
            for j in 0..=n.y {
                for l in 0..=n.z {
                    let centre = sdf.lo + Vec3::new(i as f32, j as f32, l as f32) * 8.0;
                    if sdf.eval(centre).abs() > 15.0 + radius {
                        continue;
                    }
                    sdf.add_block(&mut blocks, centre, radius);
                    for _ in 0..4 {
                        k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                        let jitter = Vec3::new(
                            (k & 255) as f32,
                            ((k >> 8) & 255) as f32,
                            ((k >> 16) & 255) as f32,
                        ) / 127.5
                            - 1.0;
                        let p = centre + jitter * (radius / 3f32.sqrt());
                        let full = sdf.eval(p);
                        if full.abs() < 15.0 {
                            let pruned = Field::eval(&sdf, &mut blocks, id, p);
                            worst = worst.max((pruned - full).abs());
                        }
                    }
                    id += 1;
                }
            }
        }
        assert!(id > 1000, "{id} blocks");
        assert!(worst < 1e-4, "pruned field differs by {worst} mm");
    }
}

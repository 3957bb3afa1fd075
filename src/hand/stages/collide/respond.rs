//! The response the paper leaves open: for each primitive and each other
//! part it touches, the overlaps are averaged (weighted by depth) into one
//! separating plane, and the primitive's skin past that plane is pushed
//! back along its normal by the same soft floor as folding, fading out with
//! distance from the contact. Both sides give way. The thumb's contacts
//! with the fingers are left to [`super::skin`]. Objects are rigid: skin
//! inside one is pushed out to its surface, vertex by vertex, with a soft
//! zone of only [`OBJECT_SOFT`], so skin that touches an object stays on
//! it.

use glam::Vec3;

use super::{Collisions, MARGIN};
use crate::hand::stages::fold::{soft_push_within, SOFT};
use crate::hand::stages::{min_f, smoothstep};

/// Soft zone (metres) of the push out of a held object: narrow, so that
/// skin that touches the object stays on its surface instead of standing
/// off it.
pub const OBJECT_SOFT: f32 = 0.00025;

/// Number of parts the response tracks (five digits and the palm).
const PARTS: usize = 6;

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

/// The overlaps of one detection, per primitive (spheres, then planes) and
/// part, and what the last response moved.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    accum: Vec<[Accum; PARTS]>,
    /// The skin as it was before the response (scratch, one per vertex).
    before: Vec<Vec3>,
    moved: u32,
}

impl Response {
    /// Room for every primitive of `collisions` and `vertices` skin
    /// vertices.
    #[must_use]
    pub fn new(collisions: &Collisions, vertices: usize) -> Response {
        Response {
            accum: vec![
                [Accum::default(); PARTS];
                collisions.spheres.len() + collisions.planes.len()
            ],
            before: vec![Vec3::ZERO; vertices],
            moved: 0,
        }
    }

    /// Forgets the overlaps.
    pub(super) fn clear(&mut self) {
        for a in &mut self.accum {
            *a = [Accum::default(); PARTS];
        }
    }

    /// One overlap of primitive `prim` with `part`.
    pub(super) fn add(
        &mut self,
        prim: usize,
        part: usize,
        point: Vec3,
        normal: Vec3,
        reach: f32,
        fade: f32,
    ) {
        self.accum[prim][part].add(point, normal, reach, fade);
    }

    /// Vertices the last response moved (counting a vertex once per push).
    #[must_use]
    pub fn moved(&self) -> u32 {
        self.moved
    }

    /// Pushes skin out of the overlaps [`Collisions::detect`] gathered,
    /// then out of `collisions`' objects. Allocates nothing.
    pub fn apply(&mut self, collisions: &Collisions, positions: &mut [Vec3]) {
        self.moved = 0;
        self.apply_within(collisions, positions, SOFT);
    }

    /// [`Response::apply`] once more, with a soft zone of `soft` metres
    /// before each separating plane; [`Response::moved`] counts both.
    pub fn apply_within(&mut self, collisions: &Collisions, positions: &mut [Vec3], soft: f32) {
        let mut moved = 0;
        // How far a push fades with distance from its contact is judged
        // where the skin was before any push: judged after earlier pushes,
        // each fade's slope would multiply the next, and overlapping
        // primitives would turn a small change of pose into a large one.
        let before = &mut self.before[..positions.len()];
        before.copy_from_slice(positions);
        let base = collisions.spheres.len();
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
                let limit = (a.reach - MARGIN).max(0.0) + soft;
                active[count] = (n, n.dot(point), point, limit, strength);
                count += 1;
            }
            if count == 0 {
                continue;
            }
            let (list, reach) = if prim < base {
                (
                    collisions.sphere_vertices.get(prim),
                    collisions.spheres[prim].radius,
                )
            } else {
                (
                    collisions.plane_vertices.get(prim - base),
                    collisions.planes[prim - base].half,
                )
            };
            // One pass over the primitive's skin for all its planes; each
            // vertex meets them in the same order as plane by plane.
            for &v in list {
                let p = &mut positions[v as usize];
                for &(n, d0, point, limit, strength) in &active[..count] {
                    // The primitive's skin belongs on the side `n` points
                    // away from: its height there is `n·point − n·p`.
                    let push = min_f(soft_push_within(d0 - n.dot(*p), soft), limit);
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
        self.moved += moved + Response::push_out_of_objects(collisions, positions);
    }

    /// Pushes skin inside `collisions`' objects out to their surfaces
    /// once more (after stages that move skin on their own); counted in
    /// [`Response::moved`]. Allocates nothing.
    pub fn keep_out_of_objects(&mut self, collisions: &Collisions, positions: &mut [Vec3]) {
        self.moved += Response::push_out_of_objects(collisions, positions);
    }

    /// Pushes skin inside `collisions`' objects out to their surfaces (they
    /// are rigid), softly. Returns how many vertices moved. Allocates
    /// nothing.
    fn push_out_of_objects(collisions: &Collisions, positions: &mut [Vec3]) -> u32 {
        let mut moved = 0;
        for obj in &collisions.objects {
            for p in positions.iter_mut() {
                let (dist, n) = obj.shape.distance(*p);
                let push = soft_push_within(dist, OBJECT_SOFT);
                if push > 0.0 {
                    *p += n * push;
                    moved += 1;
                }
            }
        }
        moved
    }
}

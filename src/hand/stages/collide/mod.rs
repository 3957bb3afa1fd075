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
//! fingertip's cap. A finger also has web spheres from its MCP up to where
//! its chain starts, as wide as the skin it owns there reaches sideways
//! (the 90th percentile of its lateral offsets): only a neighbouring
//! finger's spheres meet them, since the thumb's contacts are judged on the
//! skin and the palm planes and objects meet the chain. A finger curled
//! past a straight neighbour (pointing, a victory sign) swings its first
//! phalanx's base through the other's side, where the chains do not reach.
//! Tangent planes sit at sampled `(u, v)` of the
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
//! other. The thumb's contacts with the fingers are resolved on the skin
//! instead ([`skin`]): both skins move to one interface between them, so a
//! pinch's pads meet; the palm's skin is kept out of the thumb's there
//! too. Objects are rigid: skin inside an object is pushed out to its
//! surface, vertex by vertex. Every step is continuous in the pose: a
//! contact fades in over [`MARGIN`] before the spheres touch, and pairs at
//! the edge of what is tested (culled by angles, beside a plane's disc) ease
//! in, so an animated pose does not snap. With the flesh stage on, the
//! pipeline runs the response (and the skin contact) once more after it,
//! with the narrower soft zones
//! [`crate::hand::stages::flesh::BULGE_SOFT`] (and
//! [`skin::SKIN_SOFT_AGAIN`] between the thumb and the fingers), so the
//! bulges stay out of the contacts and parted skins are not pushed apart
//! again.
//!
//! Files: [`part`] (what touches), [`settings`] (sampling), `build`
//! (primitives at rest), [`objects`], `detect`, [`respond`], [`skin`] and
//! `query` (depths for fitting poses).

mod build;
mod detect;
pub mod objects;
pub mod part;
mod query;
pub mod respond;
pub mod settings;
pub mod skin;

use glam::Vec3;

pub use crate::geom::sdf::Shape;
use crate::hand::model::skeleton::Digit;
pub use build::SphereSpec;
use build::{Lists, PlaneSpec};
pub use objects::Object;
pub use part::{Contact, Part, OBJECT_CODE, PALM_CODE};
pub use respond::Response;
pub use settings::Settings;
pub use skin::SkinContact;

/// A finger whose MCP, PIP and DIP bends add up to less than this cannot
/// reach its palm (radians).
pub const PALM_REACH_FLEX: f32 = 30.0 * std::f32::consts::PI / 180.0;

/// Two fingers that are not neighbours touch only when one is curled (its
/// bends added up) this much more than the other (radians).
pub const CROSS_FLEX: f32 = 40.0 * std::f32::consts::PI / 180.0;

/// Where the palm surface's area element has shrunk to this fraction of
/// its rest value (from the first number down to the second) its tangent
/// plane eases out of the response: the surface is crumpling there (the
/// thumb's base drawn deep across the palm folds it), its partial
/// derivatives turn nearly parallel and the normal swings by tens of
/// degrees for a tenth of a degree of pose.
pub const CRUMPLED: (f32, f32) = (0.2, 0.05);

/// The angle over which a pair culled by the joint angles eases back in
/// (radians).
const EASE: f32 = 10.0 * std::f32::consts::PI / 180.0;

/// A contact starts to push this far (metres) before its primitives touch.
pub const MARGIN: f32 = 0.003;

/// The palm planes cover `u` in `[0, PALM_U]` (see [`crate::hand::stages::palm`]'s rows).
pub const PALM_U: f32 = 0.8;

/// Most contacts reported by one update; the rest are counted but dropped.
pub const MAX_CONTACTS: usize = 4096;

/// The collision model of a hand (its primitives at rest and where they
/// are now), its objects and the last update's contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct Collisions {
    settings: Settings,
    spheres: Vec<SphereSpec>,
    /// The chain of digit `k` is `digit_range[k].0 .. digit_range[k].1`;
    /// its web spheres come just before it, from `web_from[k]` (sorted by
    /// `t`, so the digit's spheres are `web_from[k] .. digit_range[k].1`).
    digit_range: [(usize, usize); 5],
    web_from: [usize; 5],
    centres: Vec<Vec3>,
    sphere_vertices: Lists,
    planes: Vec<PlaneSpec>,
    plane_points: Vec<Vec3>,
    plane_normals: Vec<Vec3>,
    /// How far each plane's normal can be trusted now (0 … 1): it eases out
    /// as the surface there crumples (see [`CRUMPLED`]).
    plane_trust: Vec<f32>,
    plane_vertices: Lists,
    /// The planes at rest (point, normal).
    rest_planes: Vec<(Vec3, Vec3)>,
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
}

impl Collisions {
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

    /// The indices of a digit's chain of spheres, base to tip (its web
    /// spheres, which only a neighbouring finger's spheres meet, are
    /// [`Collisions::web_spheres`]).
    #[must_use]
    pub fn digit_spheres(&self, d: Digit) -> std::ops::Range<usize> {
        let (lo, hi) = self.digit_range[d.index()];
        lo..hi
    }

    /// The indices of a finger's web spheres, from its MCP to where its
    /// chain starts (none for the thumb).
    #[must_use]
    pub fn web_spheres(&self, d: Digit) -> std::ops::Range<usize> {
        self.web_from[d.index()]..self.digit_range[d.index()].0
    }

    /// Where sphere `i` is on the given sweeps (not necessarily the ones of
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

    /// The objects.
    #[must_use]
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }
}

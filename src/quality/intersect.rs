//! Self-intersections of a skin, for the quality metrics, the tests and the
//! examples: the pairs of triangles that cross, found exactly by
//! [`crate::geom::intersect`], with vertices welded by position
//! ([`weld`], from [`crate::geom::weld`]) so that UV seams do not count as
//! separate vertices.

pub use crate::geom::intersect::{
    intersecting_pairs, intersecting_pairs_brute_force, is_degenerate, triangles_intersect,
};
pub use crate::geom::weld::canonical as weld;

//! What a hand is, before it moves: the skeleton, its degrees of freedom and
//! presets, the skin mesh, and the project's own generated hand.
//!
//! - [`skeleton`]: digits, joints, the simplified skeleton (CMC, MCP, IP,
//!   PIP, DIP) and its rest pose.
//! - [`dof`]: degrees of freedom, anatomical limits and preset tables.
//! - [`mesh`]: triangle meshes, their materials, skin weights and normals.
//! - [`default_hand`]: the procedurally generated default hand.
//! - [`find_skeleton`]: the skeleton determined from a mesh that has none.

pub mod default_hand;
pub mod dof;
pub mod find_skeleton;
pub mod mesh;
pub mod skeleton;
#[cfg(test)]
pub(crate) mod synthetic;

//! The paper's hand, as a pipeline: model → stages → io.
//!
//! - [`model`]: what a hand is at rest: skeleton, DOFs and presets, mesh,
//!   the generated default hand.
//! - [`stages`]: the paper's stages, run in order by every update: sweeps →
//!   binding (Eq. 1) → palm surface (Eq. 2) → folding → collisions.
//! - [`pipeline`]: one update: the posed skeleton and the stages applied to
//!   it, writing into buffers allocated once.
//! - [`facade`]: the [`Hand`] a caller holds: constructors, angles,
//!   presets, options, objects, palm lines, state.
//! - [`io`]: glTF import and export, the pose-sharing codec, trackers.
//! - [`fit`]: presets fitted to a hand's proportions.
//! - [`baseline`]: linear blend and dual quaternion skinning, to compare.

pub mod baseline;
pub mod error;
pub mod facade;
pub mod fit;
pub mod io;
pub mod model;
pub mod pipeline;
pub mod stages;

pub use error::HandError;
pub use facade::Hand;
pub use model::mesh::Mesh;
pub use model::skeleton::{Digit, JointId, RestJoints, Side};

//! The paper, one module per section.
//!
//! - [`mesh`]: triangle meshes, welding and normals.
//! - [`skeleton`]: the simplified hand skeleton (CMC, MCP, IP, PIP, DIP) and
//!   its rest pose.
//! - [`dof`]: degrees of freedom, anatomical limits and presets.
//! - [`sweep`]: the five control sweeps (§Control Sweeps).
//! - [`binding`]: binding vertices to sweeps and blending weights
//!   (§Binding the Mesh Vertices, §Blending Sweeps).
//! - [`palm`]: the palm-control surface and palm lines (§Palm Deformation,
//!   §Palm Lines).
//! - [`fold`]: removing self-intersections at bending joints (§Folding at
//!   Joints).
//! - [`collide`]: collision primitives, contacts, objects and the response
//!   (§Collision among Fingers, Thumb and Palm).
//! - [`state`]: the pose-sharing codec; [`track`]: poses from MediaPipe
//!   landmarks and WebXR joints.
//! - [`deform`]: the [`Hand`] that ties it together and deforms every update.
//! - [`default_hand`]: the project's own procedurally generated hand.
//! - [`gltf_import`]: rigged glTF 2.0 hands; [`gltf_export`]: writing the
//!   posed hand as `.glb`.

pub mod binding;
pub mod collide;
pub mod default_hand;
pub mod deform;
pub mod dof;
pub mod error;
pub mod fold;
pub mod gltf_export;
pub mod gltf_import;
pub mod mesh;
pub mod palm;
pub mod skeleton;
pub mod skinning;
pub mod state;
pub mod sweep;
#[cfg(test)]
pub(crate) mod synthetic;
pub mod track;

pub use deform::Hand;
pub use error::HandError;
pub use mesh::Mesh;
pub use skeleton::{Digit, JointId, RestJoints, Side};

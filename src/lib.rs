//! # sweephand
//!
//! Realistic, real-time deformation of a human hand mesh after
//! *Realistic human hand deformation* (Lee, Yoon, Kim 2006): five control
//! sweeps follow a simplified skeleton, every skin vertex is bound to the
//! sweeps by `(t, θ, d)` and rebuilt by the paper's Eq. (1), and palm and back
//! vertices blend several sweeps.
//!
//! Layers, arrows pointing one way:
//!
//! ```text
//! api (wasm-bindgen)  ──►  hand (the paper)  ──►  geom (general geometry)
//! ```
//!
//! - [`geom`]: B-spline curves and surfaces, quaternion curves, rigid
//!   frames, signed distances, isosurfaces, triangle intersection, welding.
//!   Knows nothing about hands.
//! - [`hand`]: the paper, as a pipeline: the model (skeleton, DOFs, mesh,
//!   the default hand) → the stages (sweeps, binding, palm surface, folding,
//!   collisions) run on the posed skeleton → io (glTF, state strings,
//!   trackers). Plain Rust, tested and benchmarked natively.
//! - [`quality`]: the metrics that compare the sweeps with skinning.
//! - [`viewer`]: the interactive WebGL2 viewer (its math natively, the
//!   renderer on wasm32).
//! - `api`: the thin wasm-bindgen layer used from JavaScript (wasm32 only).
//!
//! Units are metres and radians; coordinates are right-handed with +Y up.

pub mod geom;
pub mod hand;
pub mod quality;
pub mod viewer;

#[cfg(target_arch = "wasm32")]
mod api;

/// The JS API types, for the wasm test suite in `tests/wasm.rs`.
#[cfg(target_arch = "wasm32")]
#[doc(hidden)]
pub mod api_for_tests {
    pub use crate::api::JsHand;
}

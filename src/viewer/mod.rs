//! The interactive viewer: an orbit camera, joint handles that bend the
//! hand when dragged, palm-line sketching, overlays, undo and redo.
//!
//! The parts that are plain math ([`camera`], [`pose`], [`scene`]) build and
//! are tested natively; the WebGL2 renderer and the browser glue that
//! export `Viewer` to JavaScript are wasm32 only.

pub mod camera;
pub mod pose;
pub mod scene;

#[cfg(target_arch = "wasm32")]
pub(crate) mod gl;
#[cfg(target_arch = "wasm32")]
mod shaders;
#[cfg(target_arch = "wasm32")]
pub(crate) mod web;

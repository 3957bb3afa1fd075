//! Getting hands and poses in and out.
//!
//! - [`gltf_import`]: rigged glTF 2.0 hands; [`gltf_export`]: the posed
//!   hand as `.glb`.
//! - [`state`]: the pose-sharing codec behind URLs.
//! - [`track`]: poses from MediaPipe landmarks and WebXR joints.

pub mod gltf_export;
pub mod gltf_import;
pub mod plain;
pub mod state;
pub mod track;

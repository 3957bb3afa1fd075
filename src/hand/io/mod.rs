//! Getting hands and poses in and out.
//!
//! - [`gltf_import`]: rigged glTF 2.0 hands (and an unskinned file's
//!   mesh); [`gltf_export`]: the posed hand as `.glb`.
//! - [`plain`]: OBJ and STL meshes, which have no rig.
//! - [`state`]: the pose-sharing codec behind URLs.
//! - [`track`]: poses from MediaPipe landmarks and WebXR joints.

pub mod gltf_export;
pub mod gltf_import;
pub mod plain;
pub mod state;
pub mod track;

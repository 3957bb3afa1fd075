//! The paper's stages, in the order an update runs them. Each reads the
//! posed skeleton ([`crate::hand::pipeline::Posed`]) and writes into
//! buffers its caller owns.
//!
//! - [`sweep`]: the five control sweeps (§Control Sweeps).
//! - [`binding`]: binding vertices to sweeps, Eq. (1), and blending
//!   (§Binding the Mesh Vertices, §Blending Sweeps).
//! - [`palm`]: the palm-control surface, Eq. (2), and palm lines (§Palm
//!   Deformation, §Palm Lines).
//! - [`fold`]: removing self-intersections at bending joints (§Folding at
//!   Joints).
//! - [`collide`]: collision primitives, contacts, objects and the response
//!   (§Collision among Fingers, Thumb and Palm).
//! - [`flesh`]: every phalanx and the palm keep their rest volume (not in the
//!   paper).
//! - [`relax`]: crumpled skin smoothed out (not in the paper).

pub mod binding;
pub mod collide;
pub mod flesh;
pub mod fold;
pub mod palm;
pub mod relax;
pub mod sweep;

/// The larger of `a` and `b`, neither NaN: `f32::max` where it runs per
/// vertex. In WebAssembly `f32::max` is a call (its NaN rule is not that
/// of wasm's own `max`); this is a compare and a select.
#[inline]
#[must_use]
pub(crate) fn max_f(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b`, neither NaN (see [`max_f`]).
#[inline]
#[must_use]
pub(crate) fn min_f(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `3x² − 2x³` of `x` clamped to `[0, 1]`: a C¹ ease from 0 to 1.
#[inline]
#[must_use]
pub(crate) fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

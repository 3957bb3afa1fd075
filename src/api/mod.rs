//! The JavaScript API: thin wasm-bindgen newtypes over [`crate::hand`].
//! No geometry here. Errors become JS `Error`s with the core's message.
//!
//! Bulk data (positions, normals, indices, joints) is returned as typed-array
//! *views* of wasm memory: no copy, no allocation in wasm. A view stays valid
//! until wasm memory grows (creating or loading a hand can grow it; `update()`
//! never does); after that its buffer is detached and its length reads 0, so
//! take fresh views after creating hands.

use js_sys::{Array, Float32Array, Reflect, Uint32Array, WebAssembly};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::hand::{default_hand, Hand, HandError, Side};

#[wasm_bindgen(typescript_custom_section)]
const TS_OPTIONS: &str = r#"
/** Options for {@link Hand.default}. */
export interface HandOptions {
  /** `'right'` (default) or `'left'`; a left hand is the mirror image of a right one. */
  side?: 'left' | 'right';
  /** Approximate vertex count, 1,000 to 200,000 (default 7,500: the paper's resolution). */
  resolution?: number;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.default`.
    #[wasm_bindgen(typescript_type = "HandOptions")]
    pub type HandOptions;
}

fn js_err(e: HandError) -> JsError {
    JsError::new(&e.to_string())
}

fn memory_buffer() -> JsValue {
    wasm_bindgen::memory()
        .unchecked_into::<WebAssembly::Memory>()
        .buffer()
}

fn f32_view(data: &[f32]) -> Float32Array {
    Float32Array::new_with_byte_offset_and_length(
        &memory_buffer(),
        data.as_ptr() as u32,
        data.len() as u32,
    )
}

fn u32_view(data: &[u32]) -> Uint32Array {
    Uint32Array::new_with_byte_offset_and_length(
        &memory_buffer(),
        data.as_ptr() as u32,
        data.len() as u32,
    )
}

fn string_array<'a>(names: impl Iterator<Item = &'a str>) -> Array {
    names.map(JsValue::from_str).collect()
}

/// A posable human hand: a skin mesh deformed by five control sweeps.
///
/// Angles are radians, positions metres (+Y up). Call `update()` once a frame
/// after changing angles, then read `positions()` and `normals()`.
/// Call `free()` when done: the hand owns wasm memory.
#[wasm_bindgen(js_name = Hand)]
pub struct JsHand {
    inner: Hand,
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// The built-in procedurally generated hand, in its rest pose.
    /// Throws on a bad `side` or a `resolution` out of range.
    #[wasm_bindgen(js_name = default)]
    pub fn default_hand(options: Option<HandOptions>) -> Result<JsHand, JsError> {
        let mut side = Side::Right;
        let mut resolution = default_hand::DEFAULT_RESOLUTION;
        if let Some(o) = options.filter(|o| o.is_object()) {
            let s = Reflect::get(&o, &"side".into()).unwrap_or(JsValue::UNDEFINED);
            if !s.is_undefined() {
                let name = s
                    .as_string()
                    .ok_or_else(|| JsError::new("side must be 'left' or 'right'"))?;
                side = Side::parse(&name).ok_or_else(|| {
                    JsError::new(&format!("side must be 'left' or 'right', not {name:?}"))
                })?;
            }
            let r = Reflect::get(&o, &"resolution".into()).unwrap_or(JsValue::UNDEFINED);
            if !r.is_undefined() {
                let v = r
                    .as_f64()
                    .ok_or_else(|| JsError::new("resolution must be a number of vertices"))?;
                if !v.is_finite() || v < 0.0 || v > u32::MAX as f64 {
                    return Err(JsError::new(&format!(
                        "resolution {v} is not a vertex count"
                    )));
                }
                resolution = v.round() as u32;
            }
        }
        Hand::default_hand(side, resolution)
            .map(|inner| JsHand { inner })
            .map_err(js_err)
    }

    /// A rigged glTF 2.0 hand from the bytes of a `.glb` file. Joints may be
    /// named as WebXR/OpenXR, Mixamo or VRM name them. Throws with a message
    /// naming what is wrong for anything that is not a usable hand.
    #[wasm_bindgen(js_name = fromGlb)]
    pub fn from_glb(bytes: &[u8]) -> Result<JsHand, JsError> {
        Hand::from_glb(bytes)
            .map(|inner| JsHand { inner })
            .map_err(js_err)
    }

    /// `'left'` or `'right'`.
    #[wasm_bindgen(getter)]
    pub fn side(&self) -> String {
        self.inner.side().name().to_string()
    }

    /// Number of vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> usize {
        self.inner.vertex_count()
    }

    /// Number of triangles.
    #[wasm_bindgen(getter, js_name = triangleCount)]
    pub fn triangle_count(&self) -> usize {
        self.inner.triangle_count()
    }

    /// Triangle indices, three a triangle, counter-clockwise from outside.
    /// A view of wasm memory (see the module docs on views).
    pub fn indices(&self) -> Uint32Array {
        u32_view(self.inner.indices())
    }

    /// Deformed positions after the last `update()`: x, y, z a vertex, in
    /// the input's vertex order. A view of wasm memory.
    pub fn positions(&self) -> Float32Array {
        f32_view(self.inner.positions())
    }

    /// Unit vertex normals after the last `update()`: x, y, z a vertex.
    /// A view of wasm memory.
    pub fn normals(&self) -> Float32Array {
        f32_view(self.inner.normals())
    }

    /// Posed joint centres after the last `update()`: 25 joints × x, y, z,
    /// in WebXR order (wrist, thumb-metacarpal, …, pinky-finger-tip).
    /// A view of wasm memory.
    #[wasm_bindgen(js_name = jointPositions)]
    pub fn joint_positions(&self) -> Float32Array {
        f32_view(self.inner.joint_positions())
    }

    /// Names of the 25 joints of `jointPositions()`, in order.
    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Array {
        string_array(crate::hand::JointId::ALL.iter().map(|j| j.webxr_name()))
    }

    /// Every DOF name (`thumb.cmc.flex`, `index.mcp.abd`, …).
    #[wasm_bindgen(js_name = dofNames)]
    pub fn dof_names(&self) -> Array {
        string_array(Hand::dof_names())
    }

    /// The current angle of a DOF, radians. Throws for an unknown name.
    pub fn angle(&self, name: &str) -> Result<f32, JsError> {
        self.inner.angle(name).map_err(js_err)
    }

    /// Sets a DOF (radians), clamped to its limits; returns the value set.
    /// Takes effect at the next `update()`. Throws for an unknown name or a
    /// value that is NaN or infinite, leaving the hand unchanged.
    #[wasm_bindgen(js_name = setAngle)]
    pub fn set_angle(&mut self, name: &str, radians: f64) -> Result<f32, JsError> {
        if !radians.is_finite() {
            return Err(JsError::new(&format!(
                "not a finite number: angle {radians} for {name}"
            )));
        }
        self.inner.set_angle(name, radians as f32).map_err(js_err)
    }

    /// `[min, max]` of a DOF, radians. Throws for an unknown name.
    pub fn limits(&self, name: &str) -> Result<Float32Array, JsError> {
        let (lo, hi) = self.inner.limits(name).map_err(js_err)?;
        Ok(Float32Array::from(&[lo, hi][..]))
    }

    /// Preset names: `rest` (the pose the mesh was modelled in), `flat`,
    /// `relaxed`, `fist`, `victory`, `point`, `ok`, `pinch`, `thumbs-up`.
    #[wasm_bindgen(js_name = presetNames)]
    pub fn preset_names(&self) -> Array {
        string_array(Hand::preset_names().iter().copied())
    }

    /// Sets every DOF to a preset's angles (takes effect at the next
    /// `update()`). Throws for an unknown name.
    #[wasm_bindgen(js_name = setPreset)]
    pub fn set_preset(&mut self, name: &str) -> Result<(), JsError> {
        self.inner.set_preset(name).map_err(js_err)
    }

    /// Deforms the mesh to the current angles. Call once a frame; allocates
    /// nothing.
    pub fn update(&mut self) {
        self.inner.update();
    }
}

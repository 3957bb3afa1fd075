//! `Hand`: creating the built-in hand, its mesh as typed-array views, and
//! how its skin is made (the skinning method, weights and material).

use js_sys::{Array, Float32Array, Uint32Array};
use wasm_bindgen::prelude::*;

use super::args::{self, check_options, get, show, string_arg};
use super::{f32_view, js_err, set, string_array, u32_view, JsHand};
use crate::hand::model::default_hand;
use crate::hand::{Hand, Side};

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

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// The built-in procedurally generated hand, in its rest pose.
    /// Throws on a bad `side` or a `resolution` out of range.
    #[wasm_bindgen(js_name = default)]
    pub fn default_hand(options: Option<HandOptions>) -> Result<JsHand, JsError> {
        let mut side = Side::Right;
        let mut resolution = default_hand::DEFAULT_RESOLUTION;
        if let Some(o) = &options {
            check_options(
                o.as_ref(),
                "Hand.default",
                &["side", "resolution"],
                "{ side: 'left', resolution: 7500 }",
            )?;
        }
        if let Some(o) = options.filter(|o| o.is_object()) {
            if let Some(s) = args::side_field(o.as_ref(), "Hand.default")? {
                side = s;
            }
            let r = get(&o, &"resolution".into(), "Hand.default's option resolution")?;
            if !r.is_undefined() {
                let v = r
                    .as_f64()
                    .ok_or_else(|| JsError::new("resolution must be a number of vertices"))?;
                if !v.is_finite() || v < 0.0 || v > u32::MAX as f64 {
                    return Err(JsError::new(&format!(
                        "resolution {} is not a vertex count",
                        show(v)
                    )));
                }
                resolution = v.round() as u32;
            }
        }
        Hand::default_hand(side, resolution)
            .map(JsHand::new)
            .map_err(js_err)
    }

    /// `'left'` or `'right'`.
    #[wasm_bindgen(getter)]
    pub fn side(&self) -> String {
        self.hand().side().name().to_string()
    }

    /// Number of vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> usize {
        self.hand().vertex_count()
    }

    /// Number of triangles.
    #[wasm_bindgen(getter, js_name = triangleCount)]
    pub fn triangle_count(&self) -> usize {
        self.hand().triangle_count()
    }

    /// Triangle indices, three a triangle, counter-clockwise from outside.
    /// A view of wasm memory (see the module docs on views).
    pub fn indices(&self) -> Uint32Array {
        u32_view(self.hand().indices())
    }

    /// Deformed positions after the last `update()`: x, y, z a vertex, in
    /// the input's vertex order. A view of wasm memory.
    pub fn positions(&self) -> Float32Array {
        f32_view(self.hand().positions())
    }

    /// Unit vertex normals after the last `update()`: x, y, z a vertex.
    /// A view of wasm memory.
    pub fn normals(&self) -> Float32Array {
        f32_view(self.hand().normals())
    }

    /// Posed joint centres after the last `update()`: 25 joints × x, y, z,
    /// in WebXR order (wrist, thumb-metacarpal, …, pinky-finger-tip).
    /// A view of wasm memory.
    #[wasm_bindgen(js_name = jointPositions)]
    pub fn joint_positions(&self) -> Float32Array {
        f32_view(self.hand().joint_positions())
    }

    /// Names of the 25 joints of `jointPositions()`, in order.
    #[wasm_bindgen(js_name = jointNames)]
    pub fn joint_names(&self) -> Array {
        string_array(crate::hand::JointId::ALL.iter().map(|j| j.webxr_name()))
    }

    /// Deforms the mesh to the current angles. Call once a frame; allocates
    /// nothing.
    pub fn update(&mut self) {
        self.hand_mut().update();
    }

    /// Switches how the skin follows the skeleton: `'sweep'` (the paper:
    /// control sweeps, the palm surface, folding and collisions; the
    /// default), or the baselines `'lbs'` (linear blend skinning) and
    /// `'dqs'` (dual quaternion skinning), driven by the same skeleton and
    /// pose, with the file's skin weights for an imported hand that has
    /// them and weights derived from the sweep binding otherwise. The
    /// baselines still report contacts but move no skin out of them. Takes
    /// effect at the next `update()`. Throws for another name.
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "'sweep' | 'lbs' | 'dqs'")] name: JsValue,
    ) -> Result<(), JsError> {
        let name = &string_arg(&name, "the method")?;
        let m = crate::hand::baseline::skinning::Method::parse(name).ok_or_else(|| {
            JsError::new(&format!(
                "method must be 'sweep', 'lbs' or 'dqs', not {name:?}"
            ))
        })?;
        self.hand_mut().set_method(m);
        Ok(())
    }

    /// `'sweep'`, `'lbs'` or `'dqs'` (see `setMethod`).
    #[wasm_bindgen(getter, unchecked_return_type = "'sweep' | 'lbs' | 'dqs'")]
    pub fn method(&self) -> String {
        self.hand().method().name().to_string()
    }

    /// The LBS/DQS skin weights (see `setMethod`): `joints`, four joint
    /// indices a vertex (into `jointNames()`), and `weights`, four weights a
    /// vertex summing to 1 — the file's own for an imported hand that has
    /// them, else derived from the sweep binding. Copies. For driving the
    /// same mesh with another skinning (three.js's `SkinnedMesh`).
    #[wasm_bindgen(js_name = skinWeights, unchecked_return_type = "{ joints: Uint8Array; weights: Float32Array }")]
    pub fn skin_weights(&self) -> JsValue {
        let hand = self.hand();
        let w = hand.skinning().weights();
        let joints: Vec<u8> = w.joints.iter().flatten().copied().collect();
        let weights: Vec<f32> = w.weights.iter().flatten().copied().collect();
        let o = js_sys::Object::new();
        set(&o, "joints", &js_sys::Uint8Array::from(&joints[..]).into());
        set(&o, "weights", &Float32Array::from(&weights[..]).into());
        o.into()
    }

    /// How the skin looks: the loaded file's material (its factors;
    /// textures are not carried), or the built-in skin. `baseColor` is
    /// linear RGBA, as glTF's `baseColorFactor`; `toGlb()` writes it. A
    /// copy.
    #[wasm_bindgen(
        getter,
        unchecked_return_type = "{ name: string; baseColor: [number, number, number, number]; metallic: number; roughness: number; doubleSided: boolean }"
    )]
    pub fn material(&self) -> JsValue {
        let hand = self.hand();
        let m = hand.material();
        let o = js_sys::Object::new();
        set(&o, "name", &m.name.as_str().into());
        let color = js_sys::Array::new();
        for c in m.base_color {
            color.push(&c.into());
        }
        set(&o, "baseColor", &color.into());
        set(&o, "metallic", &m.metallic.into());
        set(&o, "roughness", &m.roughness.into());
        set(&o, "doubleSided", &m.double_sided.into());
        o.into()
    }
}

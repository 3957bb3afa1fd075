//! `Hand`: glTF binaries in and out, and the state string that carries a
//! pose and palm lines in a URL.

use wasm_bindgen::prelude::*;

use super::args::{self, check_options, get, string_arg};
use super::{js_err, JsHand};
use crate::hand::Hand;

#[wasm_bindgen(typescript_custom_section)]
const TS_GLB: &str = r#"
/** Options for {@link Hand.toGlb}. */
export interface GlbOptions {
  /** Also write the skeleton and skin weights (default false). */
  skinned?: boolean;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.toGlb`.
    #[wasm_bindgen(typescript_type = "GlbOptions")]
    pub type GlbOptions;
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// A rigged glTF 2.0 hand from the bytes of a `.glb` file. Joints may be
    /// named as WebXR/OpenXR, Mixamo or VRM name them. Throws with a message
    /// naming what is wrong for anything that is not a usable hand.
    #[wasm_bindgen(js_name = fromGlb)]
    pub fn from_glb(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] bytes: JsValue,
    ) -> Result<JsHand, JsError> {
        let data = if bytes.is_instance_of::<js_sys::ArrayBuffer>()
            || js_sys::ArrayBuffer::is_view(&bytes)
            || args::is_array(&bytes)?
        {
            args::bytes(&bytes, "the file's bytes")?
        } else if bytes.is_string() {
            return Err(JsError::new(
                "fromGlb takes the file's bytes (a Uint8Array or ArrayBuffer), not a path or URL: read or fetch the file first",
            ));
        } else {
            return Err(JsError::new(
                "fromGlb takes the file's bytes: a Uint8Array or an ArrayBuffer",
            ));
        };
        Hand::from_glb(&data).map(JsHand::new).map_err(js_err)
    }

    /// The posed hand (as of the last `update()`) as a glTF 2.0 binary:
    /// positions, normals, indices and the input's UVs where it had them.
    /// With `{ skinned: true }` it also holds the 25-joint skeleton (WebXR
    /// joint names, this pose as the bind pose) and four weights a vertex,
    /// so Blender or three.js can keep posing it.
    #[wasm_bindgen(js_name = toGlb)]
    pub fn to_glb(&self, options: Option<GlbOptions>) -> Result<Vec<u8>, JsError> {
        let o: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
        check_options(&o, "toGlb", &["skinned"], "{ skinned: true }")?;
        let skinned = if o.is_object() {
            let v = get(&o, &"skinned".into(), "toGlb's option skinned")?;
            if v.is_undefined() {
                false
            } else {
                v.as_bool()
                    .ok_or_else(|| JsError::new("skinned must be a boolean"))?
            }
        } else {
            false
        };
        Ok(self.hand().to_glb(skinned))
    }

    /// The pose and palm lines as a short URL-safe string (base64url, no
    /// padding; a pose with the default creases is 54 characters), for
    /// sharing a pose in a URL. `decodeState` restores it. The format is in
    /// `docs/state-format.md` of the repository.
    #[wasm_bindgen(js_name = encodeState)]
    pub fn encode_state(&self) -> String {
        self.hand().encode_state()
    }

    /// Restores a pose and palm lines from `encodeState`'s string (angles
    /// within their quantisation step, about 0.05°; strokes within 1/4095).
    /// Throws, leaving the hand as it was, for garbage, a truncated or
    /// damaged string (it carries a checksum), a newer version or more than
    /// 16,384 characters. A leading `#` is ignored, so `location.hash` can be
    /// passed as it is. Call `update()` after.
    #[wasm_bindgen(js_name = decodeState)]
    pub fn decode_state(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] s: JsValue,
    ) -> Result<(), JsError> {
        let s = &string_arg(&s, "the state string")?;
        self.hand_mut().decode_state(s).map_err(js_err)
    }
}

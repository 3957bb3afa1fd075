//! `Hand`: glTF binaries in and out, and the state string that carries a
//! pose and palm lines in a URL.

use wasm_bindgen::prelude::*;

use super::args::{self, check_options, string_arg};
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

#[wasm_bindgen(typescript_custom_section)]
const TS_IMPORT: &str = r#"
/** Options for {@link Hand.fromGlb}. */
export interface GlbImportOptions {
  /**
   * Find the skeleton from the mesh even when the file has a rig of its
   * own (default false: a rigged file keeps its rig; a file without a skin
   * is always fitted).
   */
  fitSkeleton?: boolean;
}

/** Options for {@link Hand.fromMesh}, {@link Hand.fromObj} and {@link Hand.fromStl}. */
export interface MeshOptions {
  /** `'left'` or `'right'`; found from the mesh when absent. */
  side?: 'left' | 'right';
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.toGlb`.
    #[wasm_bindgen(typescript_type = "GlbOptions")]
    pub type GlbOptions;
    /// Options object for `Hand.fromGlb`.
    #[wasm_bindgen(typescript_type = "GlbImportOptions")]
    pub type GlbImportOptions;
    /// Options object for `Hand.fromMesh`, `Hand.fromObj` and `Hand.fromStl`.
    #[wasm_bindgen(typescript_type = "MeshOptions")]
    pub type MeshOptions;
}

/// A file's bytes: a `Uint8Array` (or other view), an `ArrayBuffer` or an
/// array of numbers; `call` names the function in the errors.
fn file_bytes(bytes: &JsValue, call: &str) -> Result<Vec<u8>, JsError> {
    if bytes.is_instance_of::<js_sys::ArrayBuffer>()
        || js_sys::ArrayBuffer::is_view(bytes)
        || args::is_array(bytes)?
    {
        args::bytes(bytes, "the file's bytes")
    } else if bytes.is_string() {
        Err(JsError::new(&format!(
            "{call} takes the file's bytes (a Uint8Array or ArrayBuffer), not a path or URL: read or fetch the file first"
        )))
    } else {
        Err(JsError::new(&format!(
            "{call} takes the file's bytes: a Uint8Array or an ArrayBuffer"
        )))
    }
}

/// The `side` of a mesh's options, checked.
fn mesh_side(
    options: Option<MeshOptions>,
    call: &str,
) -> Result<Option<crate::hand::Side>, JsError> {
    let o: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
    check_options(&o, call, &["side"], "{ side: 'left' }")?;
    args::side_field(&o, call)
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// A glTF 2.0 hand from the bytes of a `.glb` file. A rigged file keeps
    /// its rig (joints named as WebXR/OpenXR, Mixamo or VRM name them)
    /// unless `{ fitSkeleton: true }`; a file whose mesh has no skin gets
    /// the skeleton found from the mesh, as {@link Hand.fromMesh} finds it.
    /// Throws with a message naming what is wrong for anything that is not
    /// a usable hand.
    #[wasm_bindgen(js_name = fromGlb)]
    pub fn from_glb(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] bytes: JsValue,
        options: Option<GlbImportOptions>,
    ) -> Result<JsHand, JsError> {
        let o: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
        check_options(&o, "fromGlb", &["fitSkeleton"], "{ fitSkeleton: true }")?;
        let fit = args::flag(&o, "fitSkeleton", "fromGlb")?;
        let data = file_bytes(&bytes, "fromGlb")?;
        Hand::from_glb_with(&data, fit)
            .map(JsHand::new)
            .map_err(js_err)
    }

    /// A hand from a triangle mesh alone: `positions` (x, y, z per vertex)
    /// and `indices` (three per triangle, counter-clockwise seen from
    /// outside), one hand in any position and orientation, in metres,
    /// centimetres or millimetres (judged by its size; a model of no unit
    /// is scaled to a hand's size), fingers open or
    /// slightly curled. The skeleton (the 25 WebXR joints) is found from
    /// the surface, and the side too unless `{ side }` is given. Duplicate
    /// vertices and small holes are fine; a mesh that is not one hand (a
    /// sphere, a cube, two hands, no triangles) throws saying why.
    #[wasm_bindgen(js_name = fromMesh)]
    pub fn from_mesh(
        #[wasm_bindgen(unchecked_param_type = "Float32Array | ArrayLike<number>")]
        positions: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Uint32Array | ArrayLike<number>")] indices: JsValue,
        options: Option<MeshOptions>,
    ) -> Result<JsHand, JsError> {
        let side = mesh_side(options, "fromMesh")?;
        let flat = args::numbers(&positions, "positions")?;
        if flat.len() % 3 != 0 {
            return Err(JsError::new(&format!(
                "positions has {} numbers, not three a vertex",
                flat.len()
            )));
        }
        let points: Vec<glam::Vec3> = flat.chunks_exact(3).map(glam::Vec3::from_slice).collect();
        let indices = args::whole_numbers(&indices, "indices")?;
        if indices.len() % 3 != 0 {
            return Err(JsError::new(&format!(
                "indices has {} numbers, not three a triangle",
                indices.len()
            )));
        }
        Hand::from_mesh(&points, &indices, side)
            .map(JsHand::new)
            .map_err(js_err)
    }

    /// A hand from a Wavefront OBJ file's text (every object and group;
    /// polygons are split into triangles), fitted as {@link Hand.fromMesh}
    /// fits a mesh.
    #[wasm_bindgen(js_name = fromObj)]
    pub fn from_obj(
        #[wasm_bindgen(unchecked_param_type = "string")] text: JsValue,
        options: Option<MeshOptions>,
    ) -> Result<JsHand, JsError> {
        let side = mesh_side(options, "fromObj")?;
        let text = string_arg(&text, "fromObj's text (the file's contents)")?;
        Hand::from_obj(&text, side).map(JsHand::new).map_err(js_err)
    }

    /// A hand from an STL file's bytes, binary or ASCII (its vertices,
    /// repeated per triangle, are shared by position), fitted as
    /// {@link Hand.fromMesh} fits a mesh.
    #[wasm_bindgen(js_name = fromStl)]
    pub fn from_stl(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] bytes: JsValue,
        options: Option<MeshOptions>,
    ) -> Result<JsHand, JsError> {
        let side = mesh_side(options, "fromStl")?;
        let data = file_bytes(&bytes, "fromStl")?;
        Hand::from_stl(&data, side).map(JsHand::new).map_err(js_err)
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
        let skinned = args::flag(&o, "skinned", "toGlb")?;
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

//! `Hand`: the angles of the degrees of freedom, presets, and poses fitted
//! to hand trackers (MediaPipe landmarks, WebXR joints).

use js_sys::{Array, Float32Array};
use wasm_bindgen::prelude::*;

use super::args::{self, check_options, get, numbers, show, string_arg, type_name};
use super::{js_err, string_array, JsHand};
use crate::hand::{Hand, Side};

#[wasm_bindgen(typescript_custom_section)]
const TS_TRACKER: &str = r#"
/** Options for {@link Hand.setFromLandmarks} and {@link Hand.setFromXRJoints}. */
export interface TrackerOptions {
  /** Which hand the tracked points are of: `'left'` or `'right'` (any case); default: this hand's side. */
  handedness?: string;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.setFromLandmarks` and `setFromXRJoints`.
    #[wasm_bindgen(typescript_type = "TrackerOptions")]
    pub type TrackerOptions;
}

fn handedness(options: Option<TrackerOptions>, call: &str) -> Result<Option<Side>, JsError> {
    let o: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
    check_options(&o, call, &["handedness"], "{ handedness: 'left' }")?;
    if !o.is_object() {
        return Ok(None);
    }
    let v = get(
        &o,
        &"handedness".into(),
        &format!("{call}'s option handedness"),
    )?;
    if v.is_undefined() {
        return Ok(None);
    }
    let s = v.as_string().ok_or_else(|| {
        JsError::new(&format!(
            "handedness must be 'left' or 'right', not {}",
            type_name(&v)
        ))
    })?;
    Side::parse(&s.to_lowercase()).map(Some).ok_or_else(|| {
        JsError::new(&format!(
            "handedness {:?} is neither 'left' nor 'right'",
            args::clip(&s)
        ))
    })
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// Every DOF name (`thumb.cmc.flex`, `index.mcp.abd`, …).
    #[wasm_bindgen(js_name = dofNames)]
    pub fn dof_names(&self) -> Array {
        string_array(Hand::dof_names())
    }

    /// The current angle of a DOF, radians. Throws for an unknown name.
    pub fn angle(
        &self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
    ) -> Result<f32, JsError> {
        let name = &string_arg(&name, "the DOF name")?;
        self.hand().angle(name).map_err(js_err)
    }

    /// Sets a DOF (radians), clamped to its limits; returns the value set.
    /// Takes effect at the next `update()`. Throws for an unknown name or a
    /// value that is NaN or infinite, leaving the hand unchanged.
    #[wasm_bindgen(js_name = setAngle)]
    pub fn set_angle(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        radians: f64,
    ) -> Result<f32, JsError> {
        let name = &string_arg(&name, "the DOF name")?;
        if !radians.is_finite() {
            return Err(JsError::new(&format!(
                "not a finite number: angle {} for {name}",
                show(radians)
            )));
        }
        let before = self.hand().angle(name).map_err(js_err)?;
        let set = self
            .shared
            .get_mut_quiet()
            // Saturated first: a finite f64 beyond f32's range (1e39) is
            // still a number to clamp, not infinity.
            .set_angle(name, radians.clamp(-1e9, 1e9) as f32)
            .map_err(js_err)?;
        // Setting what is already there changes nothing: no redraw, no
        // onChange (a viewer's onChange that writes a slider's value back
        // would otherwise loop).
        if set != before {
            self.shared.touch();
        }
        Ok(set)
    }

    /// `[min, max]` of a DOF, radians. Throws for an unknown name.
    pub fn limits(
        &self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
    ) -> Result<Float32Array, JsError> {
        let name = &string_arg(&name, "the DOF name")?;
        let (lo, hi) = self.hand().limits(name).map_err(js_err)?;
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
    pub fn set_preset(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
    ) -> Result<(), JsError> {
        let name = &string_arg(&name, "the preset name")?;
        self.hand_mut().set_preset(name).map_err(js_err)
    }

    /// Fits the angles (within their limits) to MediaPipe Hands' 21 world
    /// landmarks: wrist; thumb CMC, MCP, IP, tip; then MCP, PIP, DIP, tip of
    /// each finger; x, y, z each (63 numbers, any units and placement: only
    /// directions count). `handedness` (`'left'` / `'right'`, any case, as
    /// MediaPipe labels it) is the hand the landmarks are of; another side's
    /// are mirrored onto this hand. Call `update()` after. Throws, changing
    /// nothing, for a wrong count, NaN or a degenerate palm.
    #[wasm_bindgen(js_name = setFromLandmarks)]
    pub fn set_from_landmarks(
        &mut self,
        #[wasm_bindgen(
            unchecked_param_type = "Float32Array | number[] | { x: number; y: number; z: number }[]"
        )]
        points: JsValue,
        options: Option<TrackerOptions>,
    ) -> Result<(), JsError> {
        let side = handedness(options, "setFromLandmarks")?;
        let points = args::points(&points, "points", 3)?;
        self.hand_mut()
            .set_from_landmarks(&points, side)
            .map_err(js_err)
    }

    /// Fits the angles to the 25 WebXR hand joints, in `XRHand` order: 75
    /// numbers (positions) or 400 (the 4 × 4 poses `XRFrame.fillPoses`
    /// writes). `handedness` as for `setFromLandmarks` (an `XRInputSource`'s
    /// `handedness`).
    #[wasm_bindgen(js_name = setFromXRJoints)]
    pub fn set_from_xr_joints(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] poses: JsValue,
        options: Option<TrackerOptions>,
    ) -> Result<(), JsError> {
        let side = handedness(options, "setFromXRJoints")?;
        let poses = numbers(&poses, "poses")?;
        self.hand_mut()
            .set_from_xr_joints(&poses, side)
            .map_err(js_err)
    }
}

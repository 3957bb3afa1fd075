//! What a viewer shows and from where: the overlays, the camera, and where
//! joint handles and palm points show on the canvas.

use wasm_bindgen::prelude::*;

use super::{bool_arg, js_error, unknown_overlay, Viewer};
use crate::api::string_arg;
use crate::hand::JointId;
use crate::viewer::pose::handles;
use crate::viewer::scene::OVERLAY_NAMES;

#[wasm_bindgen]
impl Viewer {
    /// The names of the overlays: `handles` (joint handles to drag, on by
    /// default), `skeleton`, `sweeps` (the control sweeps and their key
    /// frames), `palm` (the palm-control surface; moving interpolation
    /// points in red), `spheres` and `planes` (collision primitives),
    /// `contacts`, `lines` (the palm lines, always shown in sketch mode).
    #[wasm_bindgen(js_name = overlayNames)]
    #[wasm_bindgen(unchecked_return_type = "OverlayName[]")]
    pub fn overlay_names() -> Vec<String> {
        OVERLAY_NAMES.iter().map(|s| s.to_string()).collect()
    }

    /// Shows or hides an overlay. Throws for an unknown name.
    #[wasm_bindgen(js_name = setOverlay)]
    pub fn set_overlay(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "OverlayName")] name: JsValue,
        #[wasm_bindgen(unchecked_param_type = "boolean")] on: JsValue,
    ) -> Result<(), JsValue> {
        let name = &string_arg(&name, "the overlay name")?;
        let on = bool_arg(&on, "setOverlay's second argument")?;
        self.with(|s| {
            if !s.shown.set(name, on) {
                return Err(unknown_overlay(name));
            }
            s.overlays_dirty = true;
            Ok(())
        })
    }

    /// Whether an overlay is shown. Throws for an unknown name.
    pub fn overlay(
        &self,
        #[wasm_bindgen(unchecked_param_type = "OverlayName")] name: JsValue,
    ) -> Result<bool, JsValue> {
        let name = &string_arg(&name, "the overlay name")?;
        self.state
            .borrow()
            .shown
            .get(name)
            .ok_or_else(|| unknown_overlay(name))
    }

    /// Back to the framed view.
    #[wasm_bindgen(js_name = resetView)]
    pub fn reset_view(&mut self) {
        self.with(|s| {
            s.camera.reset();
            s.draw_dirty = true;
        });
    }

    /// Puts the camera: `yaw` around the vertical (radians; 0 looks at the
    /// palm of an upright hand), `pitch` above the horizon (radians, −80° to
    /// 85°), `zoom` the distance as a factor of the one that frames the hand
    /// (0.2 to 3). Throws for a number that is not finite, changing nothing.
    #[wasm_bindgen(js_name = setView)]
    pub fn set_view(&mut self, yaw: f64, pitch: f64, zoom: f64) -> Result<(), JsValue> {
        if !(yaw.is_finite() && pitch.is_finite() && zoom.is_finite() && zoom > 0.0) {
            return Err(js_error(&format!(
                "setView needs finite yaw and pitch (radians) and a zoom > 0, not {yaw}, {pitch}, {zoom}"
            )));
        }
        self.with(|s| {
            s.camera.yaw = yaw as f32;
            s.camera.pitch = 0.0;
            s.camera.orbit(0.0, pitch as f32);
            s.camera.zoom = 1.0;
            s.camera.zoom_by(zoom as f32);
            s.draw_dirty = true;
        });
        Ok(())
    }

    /// Centres the view on the joints named (WebXR names, as
    /// `Hand.jointNames()` gives them: `['thumb-tip', 'index-finger-tip']`
    /// looks at a pinch), where they are now; an empty list goes back to
    /// the framed centre. Keeps the turn and the zoom (see `setView`).
    /// Throws for an unknown name, changing nothing.
    pub fn focus(&mut self, joints: Vec<String>) -> Result<(), JsValue> {
        let mut ids = Vec::with_capacity(joints.len());
        for name in &joints {
            let id = JointId::ALL
                .into_iter()
                .find(|j| j.webxr_name() == name)
                .ok_or_else(|| {
                    js_error(&format!("unknown joint {name:?}; see Hand.jointNames()"))
                })?;
            ids.push(id);
        }
        self.with(|s| {
            if ids.is_empty() {
                s.camera.pan = glam::Vec3::ZERO;
            } else {
                let hand = s.hand();
                let at = |j: JointId| {
                    let k = j.index();
                    glam::Vec3::from_slice(&hand.joint_positions()[3 * k..3 * k + 3])
                };
                let sum: glam::Vec3 = ids.iter().map(|&j| at(j)).sum();
                let point = s.model.transform_point3(sum / ids.len() as f32);
                drop(hand);
                s.camera.look_at_point(point);
            }
            s.draw_dirty = true;
        });
        Ok(())
    }

    /// The camera: `{ yaw, pitch, zoom }` (see `setView`).
    #[wasm_bindgen(
        getter,
        unchecked_return_type = "{ yaw: number; pitch: number; zoom: number }"
    )]
    pub fn view(&self) -> JsValue {
        let s = self.state.borrow();
        let o = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&o, &"yaw".into(), &s.camera.yaw.into());
        let _ = js_sys::Reflect::set(&o, &"pitch".into(), &s.camera.pitch.into());
        let _ = js_sys::Reflect::set(&o, &"zoom".into(), &s.camera.zoom.into());
        o.into()
    }

    /// Turns the camera to face the palm (for sketching).
    #[wasm_bindgen(js_name = facePalm)]
    pub fn face_palm(&mut self) {
        self.with(|s| {
            s.camera.reset();
            // The display frame has the palm facing +Z.
            s.camera.yaw = 0.0;
            s.camera.pitch = 0.12;
            s.camera.zoom = 0.85;
            s.draw_dirty = true;
        });
    }

    /// The handle under the pointer (`'index.mcp'`, …), if any.
    #[wasm_bindgen(getter)]
    pub fn hovered(&self) -> Option<String> {
        let s = self.state.borrow();
        s.hover.map(|i| s.handles[i].name.to_string())
    }

    /// The names of the joint handles, `thumb.cmc` … `little.dip`.
    #[wasm_bindgen(js_name = handleNames)]
    #[wasm_bindgen(unchecked_return_type = "HandleName[]")]
    pub fn handle_names() -> Vec<String> {
        handles().iter().map(|h| h.name.to_string()).collect()
    }

    /// Where a joint handle shows on the canvas, `[x, y]` in CSS pixels
    /// from its top-left corner, as last drawn. Throws for an unknown name.
    #[wasm_bindgen(js_name = handlePosition)]
    pub fn handle_position(
        &self,
        #[wasm_bindgen(unchecked_param_type = "HandleName")] name: JsValue,
    ) -> Result<Option<Vec<f32>>, JsValue> {
        let name = &string_arg(&name, "the handle name")?;
        let s = self.state.borrow();
        let i = s
            .handles
            .iter()
            .position(|h| h.name == name)
            .ok_or_else(|| {
                js_error(&format!(
                    "unknown handle {name:?}; see Viewer.handleNames()"
                ))
            })?;
        Ok(s.handle_px(i, &s.view())
            .filter(|p| p.x >= 0.0 && p.y >= 0.0 && p.x <= s.size.x && p.y <= s.size.y)
            .map(|p| vec![p.x, p.y]))
    }

    /// Where a point `(u, v)` of the palm surface shows on the canvas,
    /// `[x, y]` in CSS pixels, or `undefined` when it is off screen.
    #[wasm_bindgen(js_name = palmPosition)]
    pub fn palm_position(&self, u: f32, v: f32) -> Option<Vec<f32>> {
        if !((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)) {
            return None;
        }
        let s = self.state.borrow();
        let hand = s.hand();
        let palm = hand.palm();
        let (p, _) = palm.point_normal(
            &palm
                .surface()
                .basis_at(u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)),
        );
        let (px, _) = s.view().project(s.model.transform_point3(p))?;
        (px.x >= 0.0 && px.y >= 0.0 && px.x <= s.size.x && px.y <= s.size.y)
            .then(|| vec![px.x, px.y])
    }
}

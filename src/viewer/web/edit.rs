//! A viewer's edits, each an undo step: angles (a slider's run is one
//! step), presets and their animation, state strings, palm lines, the
//! ball; and undo and redo.

use wasm_bindgen::prelude::*;

use super::{bool_arg, js_error, now_ms, Viewer, ViewerState};
use crate::api::string_arg;
use crate::hand::model::dof::{Pose, DOFS};
use crate::viewer::gl::Ball;
use crate::viewer::pose::Tween;

/// Radius, metres, of the ball `setBall(true)` puts on the palm.
const BALL_RADIUS: f32 = 0.035;
/// Gap between the ball and the open palm before the grasp.
const BALL_GAP: f32 = 0.004;
/// A pause (ms) after which the next `setAngle` of the same DOF starts a
/// new undo step.
const SLIDER_PAUSE_MS: f64 = 1000.0;

/// Seconds a preset takes to animate.
const PRESET_SECONDS: f64 = 0.45;

/// The ball `setBall(true)` put on the palm, and the pose it gives back.
pub(super) struct BallState {
    pub(super) id: u32,
    pub(super) ball: Ball,
    saved: Pose,
}

impl ViewerState {
    /// Takes the ball away, keeping the pose (an edit lets go of it).
    pub(super) fn drop_ball(&mut self) {
        if let Some(b) = self.ball.take() {
            let _ = self.shared.get_mut().remove_object(b.id);
        }
    }

    pub(super) fn record(&mut self, key: Option<usize>) {
        let hand = self.shared.get();
        self.history.record(&hand, key);
        drop(hand);
        self.recorded = self.shared.revision();
        self.notify = true;
    }
}

#[wasm_bindgen]
impl Viewer {
    /// Sets a DOF (radians, clamped; see `Hand.setAngle`) and returns the
    /// value set. Successive calls for the same DOF make one undo step, as
    /// a slider drag should, until `commit()` or a pause of a second. Throws for an unknown name or a non-finite
    /// value, changing nothing.
    #[wasm_bindgen(js_name = setAngle)]
    pub fn set_angle(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        radians: f64,
    ) -> Result<f32, JsValue> {
        let name = &string_arg(&name, "the DOF name")?;
        let i = DOFS.iter().position(|d| d.name == name).ok_or_else(|| {
            js_error(&format!(
                "unknown DOF {name:?}; names look like \"index.mcp.flex\""
            ))
        })?;
        if !radians.is_finite() {
            return Err(js_error(&format!(
                "not a finite number: angle {radians} for {name}"
            )));
        }
        self.with(|s| {
            s.tween = None;
            let now = now_ms();
            if now - s.last_slider > SLIDER_PAUSE_MS {
                s.history.seal();
            }
            s.last_slider = now;
            let v = s
                .shared
                .get_mut()
                // Saturated first, as `Hand.setAngle` does: 1e39 clamps.
                .set_angle(name, radians.clamp(-1e9, 1e9) as f32)
                .unwrap_or(0.0);
            s.record(Some(i));
            Ok(v)
        })
    }

    /// Ends a run of `setAngle` calls: the next one starts a new undo step
    /// (call it when a slider is let go; a pause of a second does it too).
    pub fn commit(&mut self) {
        self.with(|s| s.history.seal());
    }

    /// Moves to a preset, animated over `seconds` (default 0.45; 0 jumps).
    /// One undo step. Throws for an unknown name.
    #[wasm_bindgen(js_name = setPreset)]
    pub fn set_preset(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        seconds: Option<f64>,
    ) -> Result<(), JsValue> {
        let name = &string_arg(&name, "the preset name")?;
        let seconds = seconds.unwrap_or(PRESET_SECONDS);
        if !seconds.is_finite() || seconds < 0.0 {
            return Err(js_error(&format!(
                "seconds must be a number ≥ 0, not {seconds}"
            )));
        }
        // Refused before anything changes (the ball, a running animation).
        crate::hand::Hand::check_preset(name).map_err(|e| js_error(&e.to_string()))?;
        self.with(|s| {
            s.finish_gesture(false);
            s.drop_ball();
            let from = *s.shared.get().angles();
            s.shared
                .get_mut()
                .set_preset(name)
                .map_err(|e| js_error(&e.to_string()))?;
            let to = *s.shared.get().angles();
            s.history.seal();
            s.record(None);
            if seconds > 0.0 {
                let _ = s.shared.get_mut().set_angles(&from);
                s.tween = Some(Tween::new(from, to, now_ms() / 1000.0, seconds));
            } else {
                s.tween = None;
            }
            Ok(())
        })
    }

    /// Whether a preset animation is running.
    #[wasm_bindgen(getter)]
    pub fn animating(&self) -> bool {
        self.state.borrow().tween.is_some()
    }

    /// Restores a state string from `Hand.encodeState` (pose and palm
    /// lines) as one undo step. Throws, changing nothing, for a bad string.
    #[wasm_bindgen(js_name = setState)]
    pub fn set_state(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] state: JsValue,
    ) -> Result<(), JsValue> {
        let state = &string_arg(&state, "the state string")?;
        // Refused before anything changes (the ball, a running animation).
        self.state
            .borrow()
            .shared
            .get()
            .check_state(state)
            .map_err(|e| js_error(&e.to_string()))?;
        self.with(|s| {
            s.tween = None;
            s.drop_ball();
            s.shared
                .get_mut()
                .decode_state(state)
                .map_err(|e| js_error(&e.to_string()))?;
            s.history.seal();
            s.record(None);
            Ok(())
        })
    }

    /// Undoes the last pose or line edit; false when there is none.
    pub fn undo(&mut self) -> bool {
        self.with(|s| {
            s.finish_gesture(false);
            s.tween = None;
            s.drop_ball();
            let shared = s.shared.clone();
            let done = s.history.undo(&mut shared.get_mut());
            done
        })
    }

    /// Redoes what `undo` undid; false when there is nothing.
    pub fn redo(&mut self) -> bool {
        self.with(|s| {
            s.finish_gesture(false);
            s.tween = None;
            s.drop_ball();
            let shared = s.shared.clone();
            let done = s.history.redo(&mut shared.get_mut());
            done
        })
    }

    /// Whether `undo()` would do something.
    #[wasm_bindgen(getter, js_name = canUndo)]
    pub fn can_undo(&self) -> bool {
        self.state.borrow().history.can_undo()
    }

    /// Whether `redo()` would do something.
    #[wasm_bindgen(getter, js_name = canRedo)]
    pub fn can_redo(&self) -> bool {
        self.state.borrow().history.can_redo()
    }

    /// Removes every palm line, as one undo step.
    #[wasm_bindgen(js_name = clearLines)]
    pub fn clear_lines(&mut self) {
        self.with(|s| {
            s.shared.get_mut().clear_palm_lines();
            s.history.seal();
            s.record(None);
        });
    }

    /// Puts a ball (35 mm radius) on the open palm and closes the hand on
    /// it, or takes it away and gives the previous pose back.
    #[wasm_bindgen(js_name = setBall)]
    pub fn set_ball(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "boolean")] on: JsValue,
    ) -> Result<(), JsValue> {
        let on = bool_arg(&on, "setBall's argument")?;
        self.with(|s| {
            if on == s.ball.is_some() {
                return Ok(());
            }
            s.finish_gesture(false);
            s.tween = None;
            let shared = s.shared.clone();
            let mut hand = shared.get_mut();
            if let Some(b) = s.ball.take() {
                let _ = hand.remove_object(b.id);
                let _ = hand.set_angles(&b.saved);
            } else {
                let saved = *hand.angles();
                // Set on the open palm, as one puts a ball in a hand.
                hand.set_preset("flat")
                    .map_err(|e| js_error(&e.to_string()))?;
                hand.update();
                let palm = hand.palm();
                let (p, n) = palm.point_normal(&palm.surface().basis_at(0.5, 0.5));
                let facing: f32 = hand.collisions().planes().map(|(_, pn, _)| pn.dot(n)).sum();
                let n = if facing < 0.0 { -n } else { n };
                let center = p + n * (BALL_RADIUS + BALL_GAP);
                let id = hand
                    .add_object(crate::hand::stages::collide::Shape::Sphere {
                        center,
                        radius: BALL_RADIUS,
                    })
                    .map_err(|e| js_error(&e.to_string()))?;
                if let Err(e) = hand.grasp(id) {
                    let _ = hand.remove_object(id);
                    let _ = hand.set_angles(&saved);
                    return Err(js_error(&e.to_string()));
                }
                s.ball = Some(BallState {
                    id,
                    ball: Ball {
                        center,
                        radius: BALL_RADIUS,
                    },
                    saved,
                });
            }
            drop(hand);
            s.history.seal();
            s.record(None);
            Ok(())
        })
    }

    /// The ball, `{ id, center: [x, y, z], radius }` in the hand's
    /// coordinates, or `undefined` when there is none.
    #[wasm_bindgen(
        getter,
        unchecked_return_type = "{ id: number; center: number[]; radius: number } | undefined"
    )]
    pub fn ball(&self) -> JsValue {
        let s = self.state.borrow();
        let Some(b) = &s.ball else {
            return JsValue::UNDEFINED;
        };
        let o = js_sys::Object::new();
        let c: js_sys::Array = b
            .ball
            .center
            .to_array()
            .iter()
            .map(|x| JsValue::from(*x))
            .collect();
        let _ = js_sys::Reflect::set(&o, &"id".into(), &b.id.into());
        let _ = js_sys::Reflect::set(&o, &"center".into(), &c);
        let _ = js_sys::Reflect::set(&o, &"radius".into(), &b.ball.radius.into());
        o.into()
    }
}

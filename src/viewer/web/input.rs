//! A viewer's input: pointer events become orbits, pans, pinches, joint
//! drags and palm strokes; the wheel zooms, a double click resets the
//! view. Also the mode, which decides what a drag on the palm does.

use std::rc::Rc;

use glam::{Vec2, Vec3};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Event, EventTarget, HtmlCanvasElement, MouseEvent, PointerEvent, WheelEvent};

use super::{js_error, Viewer, ViewerState};
use crate::api::string_arg;
use crate::viewer::camera::View;
use crate::viewer::gl::Renderer;
use crate::viewer::pose;

/// How near (CSS px) a mouse or pen must come to a handle to take it.
const HANDLE_REACH: f32 = 14.0;
/// The same for a finger, which covers what it points at.
const HANDLE_REACH_TOUCH: f32 = 26.0;
/// A stroke shorter than this in `(u, v)` is a click (erase).
const MIN_STROKE: f32 = 0.03;
/// Erasing: how near (in `(u, v)`) a click must fall to a line.
const ERASE_REACH: f32 = 0.035;

/// What a drag does: in `Pose`, one from a joint handle bends the joint;
/// in `Sketch`, one on the palm draws a palm line; any other orbits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mode {
    Pose,
    Sketch,
}

/// The gesture in progress, with the pointer that makes it.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Gesture {
    None,
    Orbit {
        id: i32,
        last: Vec2,
    },
    Pan {
        id: i32,
        last: Vec2,
    },
    Joint {
        id: i32,
        handle: usize,
        start: Vec2,
        frame: pose::DragFrame,
    },
    Stroke {
        id: i32,
        start: Vec2,
        moved: bool,
    },
    Pinch {
        dist: f32,
        mid: Vec2,
    },
}

impl ViewerState {
    /// A pointer's position in the content box, CSS px.
    fn local(&self, ev: &MouseEvent) -> Vec2 {
        let r = self.canvas.get_bounding_client_rect();
        let border = Vec2::new(
            self.canvas.client_left() as f32,
            self.canvas.client_top() as f32,
        );
        Vec2::new(
            ev.client_x() as f32 - r.left() as f32,
            ev.client_y() as f32 - r.top() as f32,
        ) - border
            - self.pad
    }

    pub(super) fn handle_px(&self, i: usize, view: &View) -> Option<Vec2> {
        let hand = self.hand();
        let j = self.handles[i].joint.index();
        let p = Vec3::from_slice(&hand.joint_positions()[3 * j..3 * j + 3]);
        view.project(self.model.transform_point3(p))
            .map(|(px, _)| px)
    }

    /// The handle under a point, nearest to the eye among those in reach.
    fn pick_handle(&self, at: Vec2, reach: f32) -> Option<usize> {
        if !self.shown.get("handles").unwrap_or(false) || self.mode != Mode::Pose {
            return None;
        }
        let view = self.view();
        let mut best: Option<(f32, usize)> = None;
        for i in 0..self.handles.len() {
            if let Some(px) = self.handle_px(i, &view) {
                let d = (px - at).length();
                if d <= reach && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, i));
                }
            }
        }
        best.map(|(_, i)| i)
    }

    /// The `(u, v)` of the palm under a point.
    fn pick_palm(&self, at: Vec2) -> Option<Vec2> {
        let (o, d) = self.view().ray(at);
        let inv = self.model.inverse();
        self.hand()
            .pick_palm(inv.transform_point3(o), inv.transform_vector3(d))
    }

    fn set_hover(&mut self, h: Option<usize>) {
        if self.hover != h {
            self.hover = h;
            self.overlays_dirty = true;
        }
    }

    fn cursor(&self) -> &'static str {
        match self.gesture {
            Gesture::Orbit { .. } | Gesture::Pan { .. } | Gesture::Pinch { .. } => "grabbing",
            Gesture::Joint { .. } => "grabbing",
            Gesture::Stroke { .. } => "crosshair",
            Gesture::None if self.hover.is_some() => "pointer",
            Gesture::None if self.mode == Mode::Sketch => "crosshair",
            Gesture::None => "grab",
        }
    }

    fn pinch(&self) -> Option<(f32, Vec2)> {
        if self.pointers.len() < 2 {
            return None;
        }
        let (a, b) = (self.pointers[0].1, self.pointers[1].1);
        Some(((a - b).length().max(1.0), (a + b) * 0.5))
    }

    fn pointer_down(&mut self, ev: &PointerEvent) {
        let at = self.local(ev);
        let id = ev.pointer_id();
        self.pointers.retain(|(p, _)| *p != id);
        self.pointers.push((id, at));
        let _ = self.canvas.set_pointer_capture(id);
        if self.pointers.len() >= 2 {
            // A second finger: whatever the first began becomes a pinch.
            self.finish_gesture(false);
            if let Some((dist, mid)) = self.pinch() {
                self.gesture = Gesture::Pinch { dist, mid };
            }
            return;
        }
        let button = ev.button();
        if button == 1 || button == 2 || ev.shift_key() {
            self.gesture = Gesture::Pan { id, last: at };
            return;
        }
        if button != 0 {
            return;
        }
        let reach = if ev.pointer_type() == "touch" {
            HANDLE_REACH_TOUCH
        } else {
            HANDLE_REACH
        };
        if let Some(h) = self.pick_handle(at, reach) {
            self.tween = None;
            let view = self.view();
            let frame = {
                let hand = self.shared.get();
                pose::begin_drag(
                    hand.rig(),
                    &self.limits,
                    hand.angles(),
                    &self.handles[h],
                    self.model,
                    &view,
                    &mut self.kin,
                )
            };
            if let Some(frame) = frame {
                self.gesture = Gesture::Joint {
                    id,
                    handle: h,
                    start: at,
                    frame,
                };
                self.overlays_dirty = true;
                return;
            }
        }
        if self.mode == Mode::Sketch {
            if let Some(uv) = self.pick_palm(at) {
                self.stroke.clear();
                self.stroke.push(uv);
                self.gesture = Gesture::Stroke {
                    id,
                    start: at,
                    moved: false,
                };
                return;
            }
        }
        self.gesture = Gesture::Orbit { id, last: at };
    }

    fn pointer_move(&mut self, ev: &PointerEvent) {
        let at = self.local(ev);
        let id = ev.pointer_id();
        if let Some(p) = self.pointers.iter_mut().find(|(p, _)| *p == id) {
            p.1 = at;
        }
        match self.gesture.clone() {
            // Only a mouse or a pen hovers.
            Gesture::None if ev.pointer_type() != "touch" => {
                let h = self.pick_handle(at, HANDLE_REACH);
                self.set_hover(h);
            }
            Gesture::Orbit { id: gid, last } if gid == id => {
                let d = at - last;
                let s = std::f32::consts::TAU / self.size.x.max(400.0);
                self.camera.orbit(-d.x * s, d.y * s);
                self.gesture = Gesture::Orbit { id, last: at };
                self.draw_dirty = true;
            }
            Gesture::Pan { id: gid, last } if gid == id => {
                let view = self.view();
                self.camera.pan_by(at - last, &view);
                self.gesture = Gesture::Pan { id, last: at };
                self.draw_dirty = true;
            }
            Gesture::Joint {
                id: gid,
                handle,
                start,
                frame,
            } if gid == id => {
                let mut pose = *self.shared.get().angles();
                if pose::drag_pose(
                    &frame,
                    &self.handles[handle],
                    &self.limits,
                    at - start,
                    &mut pose,
                ) {
                    // Drag poses are finite and within the limits.
                    let _ = self.shared.get_mut().set_angles(&pose);
                }
            }
            Gesture::Stroke { id: gid, start, .. } if gid == id => {
                if let Some(uv) = self.pick_palm(at) {
                    if self
                        .stroke
                        .last()
                        .is_none_or(|l| (*l - uv).length() > 0.004)
                    {
                        self.stroke.push(uv);
                        self.overlays_dirty = true;
                    }
                }
                if (at - start).length() > 4.0 {
                    self.gesture = Gesture::Stroke {
                        id,
                        start,
                        moved: true,
                    };
                }
            }
            Gesture::Pinch { dist, mid } => {
                if let Some((d, m)) = self.pinch() {
                    self.camera.zoom_by(dist / d);
                    let view = self.view();
                    self.camera.pan_by(m - mid, &view);
                    self.gesture = Gesture::Pinch { dist: d, mid: m };
                    self.draw_dirty = true;
                }
            }
            _ => {}
        }
    }

    fn pointer_up(&mut self, ev: &PointerEvent, cancelled: bool) {
        let id = ev.pointer_id();
        let was_pinch = matches!(self.gesture, Gesture::Pinch { .. });
        let ours = match self.gesture {
            Gesture::Orbit { id: g, .. }
            | Gesture::Pan { id: g, .. }
            | Gesture::Joint { id: g, .. }
            | Gesture::Stroke { id: g, .. } => g == id,
            Gesture::Pinch { .. } | Gesture::None => false,
        };
        self.pointers.retain(|(p, _)| *p != id);
        if ours {
            self.finish_gesture(!cancelled);
        } else if was_pinch && self.pointers.len() < 2 {
            self.gesture = Gesture::None;
        }
    }

    /// Ends the gesture in progress: a joint drag or a stroke becomes an
    /// undo step (`commit`), or is dropped.
    pub(super) fn finish_gesture(&mut self, commit: bool) {
        match std::mem::replace(&mut self.gesture, Gesture::None) {
            Gesture::Joint { .. } => {
                self.record(None);
                self.overlays_dirty = true;
            }
            Gesture::Stroke { moved, .. } => {
                let length: f32 = self.stroke.windows(2).map(|w| (w[1] - w[0]).length()).sum();
                if commit && moved && length >= MIN_STROKE {
                    let uv: Vec<f32> = self.stroke.iter().flat_map(|p| [p.x, p.y]).collect();
                    let added = self.shared.get_mut().add_palm_line(
                        &uv,
                        crate::hand::facade::CREASE_WIDTH,
                        crate::hand::facade::CREASE_DEPTH,
                    );
                    match added {
                        Ok(_) => self.record(None),
                        // A full palm (15 lines): say so, as a drawn stroke
                        // that does nothing would puzzle.
                        Err(e) => web_sys::console::warn_1(&format!("sweephand: {e}").into()),
                    }
                } else if commit && !moved {
                    let near = pose::line_near(&self.hand(), self.stroke[0], ERASE_REACH);
                    if let Some(line) = near {
                        if self.shared.get_mut().remove_palm_line(line).is_ok() {
                            self.record(None);
                        }
                    }
                }
                self.stroke.clear();
                self.overlays_dirty = true;
            }
            _ => {}
        }
    }
}

impl Viewer {
    /// Listens for `name` on `target`: `f` handles the event, and a frame
    /// is asked for if it changed anything.
    fn on<F: FnMut(&mut ViewerState, &Event) + 'static>(
        &mut self,
        target: &EventTarget,
        name: &'static str,
        passive: bool,
        mut f: F,
    ) -> Result<(), JsValue> {
        let (st, sc) = (Rc::downgrade(&self.state), Rc::downgrade(&self.sched));
        let cb = Closure::<dyn FnMut(Event)>::new(move |ev: Event| {
            let (Some(st), Some(sc)) = (st.upgrade(), sc.upgrade()) else {
                return;
            };
            // Never re-entered: events come from the browser, not from us.
            let Ok(mut s) = st.try_borrow_mut() else {
                return;
            };
            f(&mut s, &ev);
            let dirty =
                s.draw_dirty || s.overlays_dirty || s.notify || s.seen != Some(s.shared.revision());
            let _ = s.canvas.style().set_property("cursor", s.cursor());
            drop(s);
            if dirty {
                sc.request();
            }
        });
        let opts = web_sys::AddEventListenerOptions::new();
        opts.set_passive(passive);
        target.add_event_listener_with_callback_and_add_event_listener_options(
            name,
            cb.as_ref().unchecked_ref(),
            &opts,
        )?;
        self.listeners.push((target.clone(), name, cb));
        Ok(())
    }

    /// Listens to the canvas' pointer, wheel, menu and WebGL context
    /// events, the window's resizes and the canvas' size.
    pub(super) fn listen(&mut self, canvas: &HtmlCanvasElement) -> Result<(), JsValue> {
        let t: &EventTarget = canvas.as_ref();
        // Events are checked for their kind before they are read: a page
        // may dispatch a plain MouseEvent named "pointermove", whose missing
        // fields would throw inside wasm and leave the viewer borrowed.
        self.on(t, "pointerdown", true, |s, e| {
            if let Some(p) = e.dyn_ref::<PointerEvent>() {
                s.pointer_down(p);
            }
        })?;
        self.on(t, "pointermove", true, |s, e| {
            if let Some(p) = e.dyn_ref::<PointerEvent>() {
                s.pointer_move(p);
            }
        })?;
        self.on(t, "pointerup", true, |s, e| {
            if let Some(p) = e.dyn_ref::<PointerEvent>() {
                s.pointer_up(p, false);
            }
        })?;
        self.on(t, "pointercancel", true, |s, e| {
            if let Some(p) = e.dyn_ref::<PointerEvent>() {
                s.pointer_up(p, true);
            }
        })?;
        // A pointer whose capture is lost (the canvas moved in the document
        // mid-touch) is gone: otherwise it stays a phantom finger, and every
        // later one-finger drag pinches.
        self.on(t, "lostpointercapture", true, |s, e| {
            if let Some(p) = e.dyn_ref::<PointerEvent>() {
                s.pointer_up(p, true);
            }
        })?;
        self.on(t, "pointerleave", true, |s, _| s.set_hover(None))?;
        self.on(t, "wheel", false, |s, e| {
            e.prevent_default();
            let Some(w) = e.dyn_ref::<WheelEvent>() else {
                return;
            };
            // Lines or pages count as 40 px.
            let k = if w.delta_mode() == 0 { 1.0 } else { 40.0 };
            s.camera
                .zoom_by((w.delta_y() as f32 * k * 0.0012).clamp(-1.0, 1.0).exp());
            s.draw_dirty = true;
        })?;
        self.on(t, "dblclick", true, |s, _| {
            s.camera.reset();
            s.draw_dirty = true;
        })?;
        self.on(t, "contextmenu", false, |_, e| e.prevent_default())?;
        self.on(t, "webglcontextlost", false, |_, e| e.prevent_default())?;
        self.on(t, "webglcontextrestored", true, |s, _| {
            if let Ok(r) = Renderer::new(&s.canvas) {
                s.renderer = r;
                s.mesh_dirty = true;
                s.overlays_dirty = true;
            }
        })?;
        if let Some(w) = web_sys::window() {
            // Zooming the page changes devicePixelRatio and fires resize.
            self.on(w.as_ref(), "resize", true, |s, _| {
                s.restyle = true;
                s.draw_dirty = true;
            })?;
        }
        let sc = Rc::downgrade(&self.sched);
        let st = Rc::downgrade(&self.state);
        let cb = Closure::<dyn FnMut(JsValue)>::new(move |_: JsValue| {
            if let (Some(sc), Some(st)) = (sc.upgrade(), st.upgrade()) {
                if let Ok(mut s) = st.try_borrow_mut() {
                    s.restyle = true;
                    s.draw_dirty = true;
                }
                sc.request();
            }
        });
        let obs = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref())?;
        obs.observe(canvas);
        self.observer = Some(obs);
        self._observer_cb = Some(cb);
        Ok(())
    }
}

#[wasm_bindgen]
impl Viewer {
    /// `'pose'` (drag joints; the default) or `'sketch'` (draw palm lines
    /// on the palm; click a line to erase it).
    #[wasm_bindgen(getter, unchecked_return_type = "'pose' | 'sketch'")]
    pub fn mode(&self) -> String {
        match self.state.borrow().mode {
            Mode::Pose => "pose".into(),
            Mode::Sketch => "sketch".into(),
        }
    }

    /// Sets the mode. Throws for anything but `'pose'` or `'sketch'`.
    #[wasm_bindgen(setter)]
    pub fn set_mode(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "'pose' | 'sketch'")] mode: JsValue,
    ) -> Result<(), JsValue> {
        let mode = &string_arg(&mode, "the mode")?;
        let m = match mode.as_str() {
            "pose" => Mode::Pose,
            "sketch" => Mode::Sketch,
            _ => {
                return Err(js_error(&format!(
                    "mode must be 'pose' or 'sketch', not {mode:?}"
                )))
            }
        };
        self.with(|s| {
            s.finish_gesture(false);
            s.mode = m;
            s.hover = None;
            s.overlays_dirty = true;
        });
        Ok(())
    }
}

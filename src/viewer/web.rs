//! `Viewer`: the interactive hand on a canvas, for JavaScript.
//!
//! It draws the hand it shares with a `Hand` JS object, redraws only when
//! something changed (the hand, the camera, an overlay, the canvas size),
//! and handles the pointer itself: drag a joint handle to bend it, drag
//! elsewhere to orbit (right button, Shift or two fingers: pan), wheel or
//! pinch to zoom, double-click to reset; in sketch mode, draw on the palm
//! to add a palm line and click a line to erase it.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use glam::{Mat4, Vec2, Vec3};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Event, EventTarget, HtmlCanvasElement, MouseEvent, PointerEvent, WheelEvent};

use super::camera::{bounds, upright_frame, Camera, View};
use super::gl::{Ball, Frame, Renderer};
use super::pose::{self, all_limits, handles, History, Kinematics, Tween};
use super::scene::{self, Overlays, Pointer, Shown, OVERLAY_NAMES};
use crate::api::{string_arg, JsHand, SharedHand};
use crate::hand::model::dof::{Pose, DOFS, DOF_COUNT};
use crate::hand::Hand;

#[wasm_bindgen(typescript_custom_section)]
const TS_VIEWER: &str = r#"
/** Options for {@link Viewer}'s constructor. */
export interface ViewerOptions {
  /** Overlays shown at first, by name (see {@link Viewer.overlayNames}); default `['handles']`. */
  overlays?: OverlayName[];
}
/** What changed, as {@link Viewer.onChange} reports it. */
export type ViewerChange = 'hand';
/** The overlays of {@link Viewer.setOverlay}. */
export type OverlayName = 'handles' | 'skeleton' | 'sweeps' | 'palm' | 'spheres' | 'planes' | 'contacts' | 'lines';
/** The joint handles of {@link Viewer.handlePosition}. */
export type HandleName =
  | 'thumb.cmc' | 'thumb.mcp' | 'thumb.ip'
  | 'index.mcp' | 'index.pip' | 'index.dip'
  | 'middle.mcp' | 'middle.pip' | 'middle.dip'
  | 'ring.cmc' | 'ring.mcp' | 'ring.pip' | 'ring.dip'
  | 'little.cmc' | 'little.mcp' | 'little.pip' | 'little.dip';
"#;

#[wasm_bindgen]
extern "C" {
    /// Options for `new Viewer`.
    #[wasm_bindgen(typescript_type = "ViewerOptions")]
    pub type ViewerOptions;
}

/// Radius, metres, of the ball `setBall(true)` puts on the palm.
const BALL_RADIUS: f32 = 0.035;
/// Gap between the ball and the open palm before the grasp.
const BALL_GAP: f32 = 0.004;
/// How near (CSS px) a mouse or pen must come to a handle to take it.
const HANDLE_REACH: f32 = 14.0;
/// The same for a finger, which covers what it points at.
const HANDLE_REACH_TOUCH: f32 = 26.0;
/// A stroke shorter than this in `(u, v)` is a click (erase).
const MIN_STROKE: f32 = 0.03;
/// Erasing: how near (in `(u, v)`) a click must fall to a line.
const ERASE_REACH: f32 = 0.035;
/// Set on a canvas while a viewer is attached to it.
const CANVAS_MARK: &str = "data-sweephand-viewer";
/// A pause (ms) after which the next `setAngle` of the same DOF starts a
/// new undo step.
const SLIDER_PAUSE_MS: f64 = 1000.0;

/// A canvas that CSS does not size shows at its attribute size; the viewer
/// changes the attributes (the drawing buffer), so it first fixes that size
/// in the canvas' style, or the canvas would grow with every frame on a
/// high-density screen.
fn lock_attribute_size(canvas: &HtmlCanvasElement) {
    let Some(style) = web_sys::window().and_then(|w| w.get_computed_style(canvas).ok().flatten())
    else {
        return;
    };
    let px = |name: &str| {
        style
            .get_property_value(name)
            .ok()
            .and_then(|v| v.trim_end_matches("px").parse::<f32>().ok())
    };
    let (Some(w), Some(h)) = (px("width"), px("height")) else {
        return;
    };
    let inline = canvas.style();
    let unset = |name: &str| {
        inline
            .get_property_value(name)
            .map_or(true, |v| v.is_empty())
    };
    if (w - canvas.width() as f32).abs() < 0.5 && unset("width") {
        let _ = inline.set_property("width", &format!("{w}px"));
    }
    if (h - canvas.height() as f32).abs() < 0.5 && unset("height") {
        let _ = inline.set_property("height", &format!("{h}px"));
    }
}

/// Seconds a preset takes to animate.
const PRESET_SECONDS: f64 = 0.45;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Pose,
    Sketch,
}

#[derive(Debug, Clone, PartialEq)]
enum Gesture {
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

struct BallState {
    id: u32,
    ball: Ball,
    saved: Pose,
}

/// Frames are requested here; a request while one is pending is free.
struct Scheduler {
    pending: Cell<bool>,
    callback: RefCell<Option<Closure<dyn FnMut(f64)>>>,
    raf_id: Cell<i32>,
}

impl Scheduler {
    fn request(&self) {
        if self.pending.get() {
            return;
        }
        let Some(w) = web_sys::window() else { return };
        if let Some(cb) = self.callback.borrow().as_ref() {
            if let Ok(id) = w.request_animation_frame(cb.as_ref().unchecked_ref()) {
                self.pending.set(true);
                self.raf_id.set(id);
            }
        }
    }
}

struct State {
    canvas: HtmlCanvasElement,
    renderer: Renderer,
    shared: Rc<SharedHand>,
    /// The hand revision last drawn; `None` forces an update.
    seen: Option<u64>,
    mesh_dirty: bool,
    overlays_dirty: bool,
    draw_dirty: bool,
    camera: Camera,
    model: Mat4,
    bounds: (Vec3, Vec3),
    framed: bool,
    shown: Shown,
    overlays: Overlays,
    handles: Vec<pose::Handle>,
    hover: Option<usize>,
    gesture: Gesture,
    pointers: Vec<(i32, Vec2)>,
    mode: Mode,
    history: History,
    tween: Option<Tween>,
    kin: Kinematics,
    limits: [(f32, f32); DOF_COUNT],
    ball: Option<BallState>,
    stroke: Vec<Vec2>,
    update_ms: f64,
    frames: u32,
    on_change: Option<js_sys::Function>,
    /// Tell `onChange` at the next frame even if the hand did not change
    /// (an undo step was recorded).
    notify: bool,
    size: Vec2,
    /// Left and top padding of the canvas, CSS px.
    pad: Vec2,
    /// The canvas' padding (left, top, right, bottom), read from its
    /// computed style only when it may have changed (`restyle`), not every
    /// frame.
    padding: [f32; 4],
    restyle: bool,
    pixel_ratio: f32,
    /// The hand's revision when the history last saw it.
    recorded: u64,
    /// When `setAngle` last recorded (ms), to end a slider run after a pause.
    last_slider: f64,
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

fn js_error(msg: &str) -> JsValue {
    js_sys::Error::new(msg).into()
}

impl State {
    fn hand(&self) -> std::cell::Ref<'_, Hand> {
        self.shared.get()
    }

    fn view(&self) -> View {
        self.camera.view(self.size)
    }

    /// The hand's display transform, from its current joints.
    fn reframe(&mut self) {
        let hand = self.shared.get();
        self.model = upright_frame(hand.joint_positions(), hand.side()).unwrap_or(Mat4::IDENTITY);
        self.limits = all_limits(&hand);
        drop(hand);
        self.framed = false;
    }

    /// The canvas' padding (left, top, right, bottom), CSS px.
    fn read_padding(&self) -> [f32; 4] {
        let Some(style) =
            web_sys::window().and_then(|w| w.get_computed_style(&self.canvas).ok().flatten())
        else {
            return [0.0; 4];
        };
        let px = |side: &str| {
            style
                .get_property_value(&format!("padding-{side}"))
                .ok()
                .and_then(|v| v.trim_end_matches("px").parse::<f32>().ok())
                .unwrap_or(0.0)
        };
        [px("left"), px("top"), px("right"), px("bottom")]
    }

    /// The drawing buffer follows the canvas' content box (CSS size less
    /// padding) times the device pixel ratio.
    fn measure(&mut self) {
        if self.restyle {
            self.padding = self.read_padding();
            self.restyle = false;
        }
        let pad = self.padding;
        self.pad = Vec2::new(pad[0], pad[1]);
        let w = (self.canvas.client_width() as f32 - pad[0] - pad[2]).max(1.0);
        let h = (self.canvas.client_height() as f32 - pad[1] - pad[3]).max(1.0);
        let dpr = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .clamp(0.5, 3.0) as f32;
        let (bw, bh) = ((w * dpr).round() as u32, (h * dpr).round() as u32);
        if self.canvas.width() != bw || self.canvas.height() != bh {
            self.canvas.set_width(bw);
            self.canvas.set_height(bh);
            self.draw_dirty = true;
        }
        if self.size != Vec2::new(w, h) || self.pixel_ratio != dpr {
            self.size = Vec2::new(w, h);
            self.pixel_ratio = dpr;
            self.draw_dirty = true;
        }
    }

    /// One animation frame. Returns whether another is needed and whether
    /// the hand changed (for `onChange`).
    fn frame(&mut self, now: f64) -> (bool, bool) {
        let mut again = false;
        if let Some(t) = self.tween {
            let (pose, done) = t.at(now / 1000.0);
            // Tween poses are within the limits and finite.
            let _ = self.shared.get_mut_quiet().set_angles(&pose);
            // Other viewers of the hand draw every step; the last one is an
            // ordinary change, which they may record.
            if done {
                self.shared.touch();
            } else {
                self.shared.touch_tween();
            }
            self.seen = None;
            if done {
                self.tween = None;
            } else {
                again = true;
            }
        }
        self.measure();
        let mut changed = false;
        if self.seen != Some(self.shared.revision()) || self.mesh_dirty {
            let t0 = now_ms();
            self.shared.get_mut_quiet().update();
            self.update_ms = now_ms() - t0;
            self.seen = Some(self.shared.revision());
            let hand = self.shared.get();
            if self.mesh_dirty {
                self.renderer
                    .set_mesh(hand.indices(), hand.positions(), hand.normals());
            } else {
                self.renderer.set_vertices(hand.positions(), hand.normals());
            }
            let model = self.model;
            self.bounds = bounds(hand.deformed().iter().map(|p| model.transform_point3(*p)))
                .unwrap_or((Vec3::splat(-0.1), Vec3::splat(0.1)));
            drop(hand);
            if !self.framed {
                self.camera.frame(self.bounds.0, self.bounds.1);
                self.framed = true;
            }
            self.mesh_dirty = false;
            self.overlays_dirty = true;
            changed = true;
            // A change made through the Hand, not the viewer, is an undo
            // step of its own (nothing is recorded if the state is the same).
            let editing = self.tween.is_some()
                || matches!(self.gesture, Gesture::Joint { .. })
                || self.shared.tweening();
            if !editing && self.recorded != self.shared.revision() {
                self.history.seal();
                self.record(None);
            }
        }
        if self.overlays_dirty {
            let hand = self.shared.get();
            let (hover, active) = match self.gesture {
                Gesture::Joint { handle, .. } => (None, Some(handle)),
                _ => (self.hover, None),
            };
            let ptr = Pointer {
                hover,
                active,
                stroke: &self.stroke,
                sketching: self.mode == Mode::Sketch,
            };
            scene::build(&hand, &self.shown, &self.handles, &ptr, &mut self.overlays);
            drop(hand);
            self.renderer.set_overlays(&self.overlays);
            self.overlays_dirty = false;
            self.draw_dirty = true;
        }
        if self.draw_dirty && !self.renderer.is_lost() {
            let view = self.view();
            let f = Frame {
                view: &view,
                model: self.model,
                bounds: self.bounds,
                ball: self.ball.as_ref().map(|b| b.ball),
                pixel_ratio: self.pixel_ratio,
            };
            self.renderer.draw(
                &f,
                self.overlays.xray,
                self.canvas.width() as i32,
                self.canvas.height() as i32,
            );
            self.frames += 1;
            self.draw_dirty = false;
        }
        (again, changed || std::mem::take(&mut self.notify))
    }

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

    fn handle_px(&self, i: usize, view: &View) -> Option<Vec2> {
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

    /// Takes the ball away, keeping the pose (an edit lets go of it).
    fn drop_ball(&mut self) {
        if let Some(b) = self.ball.take() {
            let _ = self.shared.get_mut().remove_object(b.id);
        }
    }

    fn record(&mut self, key: Option<usize>) {
        let hand = self.shared.get();
        self.history.record(&hand, key);
        drop(hand);
        self.recorded = self.shared.revision();
        self.notify = true;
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
            Gesture::None => {
                if ev.pointer_type() != "touch" {
                    let h = self.pick_handle(at, HANDLE_REACH);
                    self.set_hover(h);
                }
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
    fn finish_gesture(&mut self, commit: bool) {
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

/// The interactive hand on a `<canvas>`: WebGL2 rendering, orbit camera,
/// joint handles to drag, palm-line sketching, overlays, undo and redo.
///
/// ```js
/// const hand = Hand.default();
/// const viewer = new Viewer(document.querySelector('canvas'), hand);
/// hand.setAngle('index.mcp.flex', 1.2); // the viewer redraws by itself
/// ```
///
/// The viewer shares the hand with the `Hand` object it was given: changes
/// made through either show at the next frame, and freeing one leaves the
/// other working. Call `free()` to detach it from the canvas.
#[wasm_bindgen]
pub struct Viewer {
    state: Rc<RefCell<State>>,
    sched: Rc<Scheduler>,
    waker: Rc<dyn Fn()>,
    listeners: Vec<(EventTarget, &'static str, Closure<dyn FnMut(Event)>)>,
    observer: Option<web_sys::ResizeObserver>,
    _observer_cb: Option<Closure<dyn FnMut(JsValue)>>,
}

impl Drop for Viewer {
    fn drop(&mut self) {
        for (t, name, cb) in &self.listeners {
            let _ = t.remove_event_listener_with_callback(name, cb.as_ref().unchecked_ref());
        }
        if let Some(o) = &self.observer {
            o.disconnect();
        }
        if self.sched.pending.get() {
            if let Some(w) = web_sys::window() {
                let _ = w.cancel_animation_frame(self.sched.raf_id.get());
            }
        }
        self.sched.callback.borrow_mut().take();
        // Freed mid-animation, the hand still ends where it was going.
        let tween = self.state.borrow_mut().tween.take();
        if let Some(t) = tween {
            let (to, _) = t.at(f64::INFINITY);
            let _ = self.state.borrow().shared.get_mut().set_angles(&to);
        }
        let st = self.state.borrow();
        let _ = st.canvas.style().remove_property("cursor");
        let _ = st.canvas.remove_attribute(CANVAS_MARK);
        st.renderer.blank();
    }
}

/// Whether `v` is a canvas element of any document (see [`Viewer::new`]).
fn is_canvas(v: &JsValue) -> bool {
    let getter = js_sys::Reflect::get(&js_sys::global(), &"HTMLCanvasElement".into())
        .and_then(|c| js_sys::Reflect::get(&c, &"prototype".into()))
        .and_then(|p| {
            js_sys::Reflect::get_own_property_descriptor(
                p.unchecked_ref::<js_sys::Object>(),
                &"width".into(),
            )
        })
        .and_then(|d| js_sys::Reflect::get(&d, &"get".into()))
        .ok()
        .and_then(|g| g.dyn_into::<js_sys::Function>().ok());
    getter.is_some_and(|g| js_sys::Reflect::apply(&g, v, &js_sys::Array::new()).is_ok())
}

fn overlay_names_of(options: &JsValue) -> Result<Option<Vec<String>>, JsValue> {
    use crate::api::args;
    args::check_options(
        options,
        "Viewer",
        &["overlays"],
        "{ overlays: ['handles'] }",
    )?;
    if options.is_undefined() || options.is_null() {
        return Ok(None);
    }
    let v = args::get(options, &"overlays".into(), "Viewer's option overlays")?;
    if v.is_undefined() {
        return Ok(None);
    }
    if !args::is_array(&v)? {
        return Err(js_error("overlays must be an array of overlay names"));
    }
    let n = args::get(&v, &"length".into(), "overlays.length")?
        .as_f64()
        .unwrap_or(0.0) as u32;
    let mut out = Vec::new();
    for i in 0..n.min(1024) {
        out.push(
            args::get(&v, &i.into(), "overlays")?
                .as_string()
                .ok_or_else(|| js_error("overlay names must be strings"))?,
        );
    }
    Ok(Some(out))
}

/// A boolean argument, or an error naming what was given instead.
fn bool_arg(v: &JsValue, what: &str) -> Result<bool, JsValue> {
    v.as_bool().ok_or_else(|| {
        js_error(&format!(
            "{what} must be true or false, not {}",
            v.js_typeof().as_string().unwrap_or_default()
        ))
    })
}

fn unknown_overlay(name: &str) -> JsValue {
    js_error(&format!(
        "unknown overlay {name:?}; overlays are {}",
        OVERLAY_NAMES.join(", ")
    ))
}

#[wasm_bindgen]
impl Viewer {
    /// Attaches to a canvas and shows `hand` (shared, not copied). Throws
    /// when the browser has no WebGL2 or an option is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "HTMLCanvasElement")] canvas: JsValue,
        hand: &JsHand,
        options: Option<ViewerOptions>,
    ) -> Result<Viewer, JsValue> {
        // One brand-checked read decides: the `width` getter of
        // HTMLCanvasElement accepts a canvas of any document (an iframe's
        // too) and throws, caught here, for anything else, a Proxy of a
        // canvas or a look-alike included. Any later DOM call on those would
        // throw inside wasm and leave the hand borrowed for good.
        if !is_canvas(&canvas) {
            let what = if canvas.is_null() {
                "null".to_string()
            } else if canvas.is_undefined() {
                "undefined".to_string()
            } else {
                js_sys::Reflect::get(&canvas, &"constructor".into())
                    .ok()
                    .and_then(|c| js_sys::Reflect::get(&c, &"name".into()).ok())
                    .and_then(|n| n.as_string())
                    .unwrap_or_else(|| canvas.js_typeof().as_string().unwrap_or_default())
            };
            return Err(js_error(&if what == "HTMLCanvasElement" {
                "new Viewer needs a <canvas> element itself, not a Proxy or other wrapper of one"
                    .to_string()
            } else {
                format!("new Viewer needs a <canvas> element, not {what}")
            }));
        }
        let canvas: HtmlCanvasElement = canvas.unchecked_into();
        // The options first (their getters may run code), then the check
        // that the canvas has no Viewer yet.
        let options: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
        let mut shown = Shown::default();
        if let Some(names) = overlay_names_of(&options)? {
            shown = Shown::default();
            shown.set("handles", false);
            for n in names {
                if !shown.set(&n, true) {
                    return Err(unknown_overlay(&n));
                }
            }
        }
        if canvas.get_attribute(CANVAS_MARK).is_some() {
            return Err(js_error(
                "this canvas already has a Viewer: free() that one first",
            ));
        }
        let renderer = Renderer::new(&canvas)?;
        let _ = canvas.set_attribute(CANVAS_MARK, "");
        lock_attribute_size(&canvas);
        let shared = hand.shared().clone();
        let mut history = History::default();
        history.reset(&shared.get());
        let mut state = State {
            canvas: canvas.clone(),
            renderer,
            shared: shared.clone(),
            seen: None,
            mesh_dirty: true,
            overlays_dirty: true,
            draw_dirty: true,
            camera: Camera::default(),
            model: Mat4::IDENTITY,
            bounds: (Vec3::splat(-0.1), Vec3::splat(0.1)),
            framed: false,
            shown,
            overlays: Overlays::default(),
            handles: handles(),
            hover: None,
            gesture: Gesture::None,
            pointers: Vec::new(),
            mode: Mode::Pose,
            history,
            tween: None,
            kin: Kinematics::default(),
            limits: [(0.0, 0.0); DOF_COUNT],
            ball: None,
            stroke: Vec::new(),
            update_ms: 0.0,
            frames: 0,
            on_change: None,
            notify: false,
            size: Vec2::ONE,
            pad: Vec2::ZERO,
            padding: [0.0; 4],
            restyle: true,
            pixel_ratio: 1.0,
            recorded: 0,
            last_slider: f64::NEG_INFINITY,
        };
        // The display frame comes from the posed joints, so pose first.
        shared.get_mut_quiet().update();
        state.reframe();
        let state = Rc::new(RefCell::new(state));
        let sched = Rc::new(Scheduler {
            pending: Cell::new(false),
            callback: RefCell::new(None),
            raf_id: Cell::new(0),
        });
        {
            let (st, sc) = (Rc::downgrade(&state), Rc::downgrade(&sched));
            *sched.callback.borrow_mut() = Some(Closure::new(move |now: f64| {
                let (Some(st), Some(sc)) = (st.upgrade(), sc.upgrade()) else {
                    return;
                };
                sc.pending.set(false);
                let (again, changed) = st.borrow_mut().frame(now);
                if again {
                    sc.request();
                }
                if changed {
                    // Called with nothing borrowed: it may use the hand.
                    let cb = st.borrow().on_change.clone();
                    if let Some(cb) = cb {
                        if let Err(e) = cb.call1(&JsValue::NULL, &JsValue::from_str("hand")) {
                            // Not lost: shown where the page's errors go.
                            web_sys::console::error_2(
                                &"sweephand Viewer: the onChange callback threw".into(),
                                &e,
                            );
                        }
                    }
                }
            }));
        }
        let waker: Rc<dyn Fn()> = {
            let sc = Rc::downgrade(&sched);
            Rc::new(move || {
                if let Some(sc) = sc.upgrade() {
                    sc.request();
                }
            })
        };
        shared.watch(&waker);
        let mut v = Viewer {
            state,
            sched,
            waker,
            listeners: Vec::new(),
            observer: None,
            _observer_cb: None,
        };
        v.listen(&canvas)?;
        let _ = canvas.style().set_property("touch-action", "none");
        let _ = canvas.style().set_property("cursor", "grab");
        v.sched.request();
        Ok(v)
    }

    fn on<F: FnMut(&mut State, &Event) + 'static>(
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

    fn listen(&mut self, canvas: &HtmlCanvasElement) -> Result<(), JsValue> {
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

    fn with<R>(&self, f: impl FnOnce(&mut State) -> R) -> R {
        let r = f(&mut self.state.borrow_mut());
        self.sched.request();
        r
    }

    /// The hand shown (the same hand, not a copy: changes show).
    #[wasm_bindgen(getter)]
    pub fn hand(&self) -> JsHand {
        JsHand::from_shared(self.state.borrow().shared.clone())
    }

    /// Shows another hand (a file just loaded, say): the camera frames it,
    /// the undo history starts afresh, the ball is let go.
    #[wasm_bindgen(js_name = setHand)]
    pub fn set_hand(&mut self, hand: &JsHand) {
        let shared = hand.shared().clone();
        if Rc::ptr_eq(&shared, &self.state.borrow().shared) {
            // The hand it shows already (a page that sets it on every
            // render): nothing to do.
            return;
        }
        self.state.borrow().shared.unwatch(&self.waker);
        shared.watch(&self.waker);
        self.with(|s| {
            s.finish_gesture(false);
            if let Some(b) = s.ball.take() {
                let _ = s.shared.get_mut().remove_object(b.id);
            }
            s.shared = shared;
            s.tween = None;
            s.shared.get_mut_quiet().update();
            s.reframe();
            s.history.reset(&s.shared.get());
            s.seen = None;
            s.mesh_dirty = true;
            s.hover = None;
        });
    }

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

    /// Calls `callback('hand')` after every frame in which the hand changed
    /// (an edit, an animation step, a change made through the `Hand`);
    /// `null` stops it. The callback may read and change the hand.
    #[wasm_bindgen(js_name = onChange)]
    pub fn on_change(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "((change: ViewerChange) => void) | null")] callback: JsValue,
    ) -> Result<(), JsValue> {
        let callback = if callback.is_null() || callback.is_undefined() {
            None
        } else {
            Some(
                callback
                    .dyn_into::<js_sys::Function>()
                    .map_err(|_| js_error("onChange takes a function, or null to stop"))?,
            )
        };
        self.state.borrow_mut().on_change = callback;
        Ok(())
    }

    /// Milliseconds the last `update()` of the hand took.
    #[wasm_bindgen(getter, js_name = updateMs)]
    pub fn update_ms(&self) -> f64 {
        self.state.borrow().update_ms
    }

    /// Frames drawn so far.
    #[wasm_bindgen(getter)]
    pub fn frames(&self) -> u32 {
        self.state.borrow().frames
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

    /// Asks for a frame (redraws happen by themselves after changes; this
    /// is for a canvas restyled from outside).
    pub fn redraw(&mut self) {
        self.with(|s| {
            s.restyle = true;
            s.draw_dirty = true;
        });
    }
}

//! `Viewer`: the interactive hand on a canvas, for JavaScript.
//!
//! It draws the hand it shares with a `Hand` JS object, redraws only when
//! something changed (the hand, the camera, an overlay, the canvas size),
//! and handles the pointer itself: drag a joint handle to bend it, drag
//! elsewhere to orbit (right button, Shift or two fingers: pan), wheel or
//! pinch to zoom, double-click to reset; in sketch mode, draw on the palm
//! to add a palm line and click a line to erase it.
//!
//! The viewer's state and its lifecycle are here; `frame` draws a frame,
//! `input` turns pointer and wheel events into camera moves, joint drags
//! and palm strokes, `edit` holds the edits that make undo steps (angles,
//! presets and their animation, state strings, the ball), and `view` the
//! overlays, the camera and where things show on the canvas.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use glam::{Mat4, Vec2, Vec3};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Event, EventTarget, HtmlCanvasElement};

use super::camera::Camera;
use super::gl::Renderer;
use super::pose::{self, handles, History, Kinematics, Tween};
use super::scene::{Overlays, Shown, OVERLAY_NAMES};
use crate::api::{JsHand, SharedHand};
use crate::hand::model::dof::DOF_COUNT;

mod edit;
mod frame;
mod input;
mod view;

use edit::BallState;
use frame::lock_attribute_size;
use input::{Gesture, Mode};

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

/// Set on a canvas while a viewer is attached to it.
const CANVAS_MARK: &str = "data-sweephand-viewer";

/// What `requestAnimationFrame` calls.
type FrameCallback = Closure<dyn FnMut(f64)>;
/// An event listener a viewer added: its target, event and callback.
type Listener = (EventTarget, &'static str, Closure<dyn FnMut(Event)>);

/// Frames are requested here; a request while one is pending is free.
struct Scheduler {
    pending: Cell<bool>,
    callback: RefCell<Option<FrameCallback>>,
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

/// Everything a viewer knows between frames. Its methods are in the files
/// of what they do (`frame`, `input`, `edit`).
struct ViewerState {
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
    state: Rc<RefCell<ViewerState>>,
    sched: Rc<Scheduler>,
    waker: Rc<dyn Fn()>,
    listeners: Vec<Listener>,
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

/// The overlay names of `new Viewer`'s options, if they give any.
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

/// The error for an overlay name that is none of [`OVERLAY_NAMES`].
fn unknown_overlay(name: &str) -> JsValue {
    js_error(&format!(
        "unknown overlay {name:?}; overlays are {}",
        OVERLAY_NAMES.join(", ")
    ))
}

impl Viewer {
    /// Runs `f` on the state, then asks for a frame.
    fn with<R>(&self, f: impl FnOnce(&mut ViewerState) -> R) -> R {
        let r = f(&mut self.state.borrow_mut());
        self.sched.request();
        r
    }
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
        let mut state = ViewerState {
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
            s.drop_ball();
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

    /// Asks for a frame (redraws happen by themselves after changes; this
    /// is for a canvas restyled from outside).
    pub fn redraw(&mut self) {
        self.with(|s| {
            s.restyle = true;
            s.draw_dirty = true;
        });
    }
}

//! The JavaScript API: thin wasm-bindgen newtypes over [`crate::hand`].
//! No geometry here. Errors become JS `Error`s with the core's message.
//!
//! Bulk data (positions, normals, indices, joints) is returned as typed-array
//! *views* of wasm memory: no copy, no allocation in wasm. A view stays valid
//! until wasm memory grows (creating or loading a hand can grow it; `update()`
//! never does); after that its buffer is detached and its length reads 0, so
//! take fresh views after creating hands.

use std::cell::{Cell, Ref, RefCell, RefMut};
use std::rc::{Rc, Weak};

use js_sys::{Array, Float32Array, Reflect, Uint32Array, WebAssembly};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::hand::model::default_hand;
use crate::hand::stages::collide::Shape;
use crate::hand::{Hand, HandError, Side};

pub(crate) mod args;
pub(crate) use args::string_arg;
use args::{check_options, get, number_field, numbers, object_id, show, type_name, vec3, whole_id};

/// Numbers per contact in `Hand.contacts()`.
const CONTACT_STRIDE: usize = 9;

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

#[wasm_bindgen(typescript_custom_section)]
const TS_PALM: &str = r#"
/** Options for {@link Hand.addPalmLine}. */
export interface PalmLineOptions {
  /** Half-width of the valley in metres, (0, 0.01]; default 0.004. */
  width?: number;
  /** Maximum depth (the paper's Depth_max) in metres, (0, 0.005]; default 0.0012. */
  depth?: number;
}
/** A palm line as returned by {@link Hand.palmLines}. */
export interface PalmLineInfo {
  id: number;
  /** Resampled stroke: u, v pairs in [0, 1]². */
  uv: Float32Array;
  width: number;
  depth: number;
}
/** The palm-control surface, for drawing overlays ({@link Hand.palmSurfaceDebug}). */
export interface PalmSurfaceDebug {
  /** Grid size of the interpolation points: 6 rows (wrist → fingers) × 9 columns (thumb side → little finger). */
  rows: number;
  cols: number;
  /** The 54 interpolation points, x, y, z each, row by row. */
  points: Float32Array;
  /** 1 for each of the 10 moving interpolation points, 0 for the others. */
  moving: Uint8Array;
  /** The surface sampled on a `samples` × `samples` grid of (u, v), x, y, z each (u major). */
  surface: Float32Array;
  /** The unit normal at each sample, pointing out of the palm (x, y, z each): where a ball rests. */
  normals: Float32Array;
  samples: number;
}
"#;

#[wasm_bindgen(typescript_custom_section)]
const TS_TRACKER: &str = r#"
/** Options for {@link Hand.setFromLandmarks} and {@link Hand.setFromXRJoints}. */
export interface TrackerOptions {
  /** Which hand the tracked points are of: `'left'` or `'right'` (any case); default: this hand's side. */
  handedness?: string;
}
"#;

#[wasm_bindgen(typescript_custom_section)]
const TS_GLB: &str = r#"
/** Options for {@link Hand.toGlb}. */
export interface GlbOptions {
  /** Also write the skeleton and skin weights (default false). */
  skinned?: boolean;
}
"#;

#[wasm_bindgen(typescript_custom_section)]
const TS_COLLISION: &str = r#"
/** Collision primitives, for drawing overlays ({@link Hand.collisionDebug}). */
export interface CollisionDebug {
  /** Spheres along the digits: x, y, z, radius each. */
  spheres: Float32Array;
  /** The part code (0 thumb … 4 little) of each sphere. */
  sphereParts: Uint8Array;
  /** 1 for the extra spheres at IP, PIP and DIP joints. */
  jointSpheres: Uint8Array;
  /** Tangent planes on the palm surface: point x, y, z, unit normal x, y, z, disc radius each. */
  planes: Float32Array;
  /** The joints' cross-sectional (fold) planes: point x, y, z, unit normal x, y, z each. */
  foldPlanes: Float32Array;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.default`.
    #[wasm_bindgen(typescript_type = "HandOptions")]
    pub type HandOptions;
    /// Options object for `Hand.addPalmLine`.
    #[wasm_bindgen(typescript_type = "PalmLineOptions")]
    pub type PalmLineOptions;
    /// The array `Hand.palmLines` returns.
    #[wasm_bindgen(typescript_type = "PalmLineInfo[]")]
    pub type PalmLineArray;
    /// Options object for `Hand.setFromLandmarks` and `setFromXRJoints`.
    #[wasm_bindgen(typescript_type = "TrackerOptions")]
    pub type TrackerOptions;
    /// Options object for `Hand.toGlb`.
    #[wasm_bindgen(typescript_type = "GlbOptions")]
    pub type GlbOptions;
    /// What `Hand.collisionDebug` returns.
    #[wasm_bindgen(typescript_type = "CollisionDebug")]
    pub type CollisionDebugInfo;
    /// What `Hand.palmSurfaceDebug` returns.
    #[wasm_bindgen(typescript_type = "PalmSurfaceDebug")]
    pub type PalmSurfaceDebugInfo;
}

fn set(o: &js_sys::Object, key: &str, value: &JsValue) {
    // Setting a property on a fresh plain object cannot fail.
    let _ = Reflect::set(o, &key.into(), value);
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

fn js_err(e: HandError) -> JsError {
    JsError::new(&e.to_string())
}

fn memory_buffer() -> JsValue {
    wasm_bindgen::memory()
        .unchecked_into::<WebAssembly::Memory>()
        .buffer()
}

pub(crate) fn f32_view(data: &[f32]) -> Float32Array {
    Float32Array::new_with_byte_offset_and_length(
        &memory_buffer(),
        data.as_ptr() as u32,
        data.len() as u32,
    )
}

pub(crate) fn u32_view(data: &[u32]) -> Uint32Array {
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
    shared: Rc<SharedHand>,
}

/// A hand as JS objects hold it: a `Hand` JS object and any `Viewer`
/// showing it share one, so a viewer sees every change made through the
/// hand (and redraws), and freeing one JS object leaves the others working.
pub(crate) struct SharedHand {
    hand: RefCell<Hand>,
    /// Bumped by every call that may change the hand.
    revision: Cell<u64>,
    /// Called after every such bump (viewers schedule a frame).
    watchers: RefCell<Vec<Weak<dyn Fn()>>>,
    /// The revision of the last step of a viewer's preset animation: other
    /// viewers draw it but do not make an undo step of every frame.
    tween_revision: Cell<u64>,
}

impl SharedHand {
    pub(crate) fn new(hand: Hand) -> Rc<SharedHand> {
        Rc::new(SharedHand {
            hand: RefCell::new(hand),
            revision: Cell::new(0),
            watchers: RefCell::new(Vec::new()),
            tween_revision: Cell::new(u64::MAX),
        })
    }

    /// The hand, for reading. Panics if it is being changed: no caller
    /// holds a borrow while calling out to JavaScript, so none is.
    pub(crate) fn get(&self) -> Ref<'_, Hand> {
        self.hand.borrow()
    }

    /// The hand, for changing, without telling the watchers (a viewer's
    /// own per-frame `update()`).
    pub(crate) fn get_mut_quiet(&self) -> RefMut<'_, Hand> {
        self.hand.borrow_mut()
    }

    /// The hand, for changing; the watchers hear of it.
    pub(crate) fn get_mut(&self) -> RefMut<'_, Hand> {
        self.touch();
        self.hand.borrow_mut()
    }

    pub(crate) fn revision(&self) -> u64 {
        self.revision.get()
    }

    /// Marks the hand changed and wakes the watchers.
    pub(crate) fn touch(&self) {
        self.revision.set(self.revision.get() + 1);
        // Called once a frame during an animation: no list is collected
        // (that allocated). Each watcher is called with nothing borrowed, as
        // it may watch or unwatch.
        self.watchers.borrow_mut().retain(|f| f.strong_count() > 0);
        for i in 0.. {
            let Some(f) = self.watchers.borrow().get(i).map(Weak::clone) else {
                break;
            };
            if let Some(f) = f.upgrade() {
                f();
            }
        }
    }

    /// Marks the hand changed by a step of a preset animation.
    pub(crate) fn touch_tween(&self) {
        self.touch();
        self.tween_revision.set(self.revision.get());
    }

    /// Whether the last change was a step of a preset animation.
    pub(crate) fn tweening(&self) -> bool {
        self.tween_revision.get() == self.revision.get()
    }

    /// Calls `f` after every change (once, however often it is asked).
    pub(crate) fn watch(&self, f: &Rc<dyn Fn()>) {
        let mut w = self.watchers.borrow_mut();
        let g = Rc::downgrade(f);
        if !w.iter().any(|x| Weak::ptr_eq(x, &g)) {
            w.push(g);
        }
    }

    /// Stops calling `f`.
    pub(crate) fn unwatch(&self, f: &Rc<dyn Fn()>) {
        let g = Rc::downgrade(f);
        self.watchers.borrow_mut().retain(|x| !Weak::ptr_eq(x, &g));
    }
}

impl JsHand {
    fn new(hand: Hand) -> JsHand {
        JsHand {
            shared: SharedHand::new(hand),
        }
    }

    pub(crate) fn from_shared(shared: Rc<SharedHand>) -> JsHand {
        JsHand { shared }
    }

    pub(crate) fn shared(&self) -> &Rc<SharedHand> {
        &self.shared
    }

    fn hand(&self) -> Ref<'_, Hand> {
        self.shared.get()
    }

    fn hand_mut(&mut self) -> RefMut<'_, Hand> {
        self.shared.get_mut()
    }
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
            let s = get(&o, &"side".into(), "Hand.default's option side")?;
            if !s.is_undefined() {
                let name = s
                    .as_string()
                    .ok_or_else(|| JsError::new("side must be 'left' or 'right'"))?;
                side = Side::parse(&name).ok_or_else(|| {
                    JsError::new(&format!(
                        "side must be 'left' or 'right', not {:?}",
                        args::clip(&name)
                    ))
                })?;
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

    /// Deforms the mesh to the current angles. Call once a frame; allocates
    /// nothing.
    pub fn update(&mut self) {
        self.hand_mut().update();
    }

    /// Sets a pipeline option. Takes effect at the next `update()`. Throws,
    /// changing nothing, for an unknown name or a value out of range.
    /// - `palmSurface` (boolean, default true): the palm-control surface;
    ///   false shows the sweeps alone, whose palm crushes.
    /// - `foldAtJoints` (boolean, default true): skin crossing a joint's
    ///   cross-sectional plane is projected back to its side.
    /// - `resolveCollisions` (boolean, default true): skin that penetrates
    ///   another part or an object is pushed out; off, contacts are still
    ///   reported.
    /// - `sphereSpacing` (metres, default 0.004, 0.0005 to 0.05): distance
    ///   between collision spheres along a digit.
    /// - `planeStep` (default 0.1, 0.02 to 0.5): step of the palm's tangent
    ///   planes in (u, v).
    #[wasm_bindgen(js_name = setOption)]
    pub fn set_option(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
        value: JsValue,
    ) -> Result<(), JsError> {
        let name = &string_arg(&name, "the option name")?;
        // An unknown name is the first thing to say.
        self.hand().option(name).map_err(js_err)?;
        let v = if let Some(b) = value.as_bool() {
            if b {
                1.0
            } else {
                0.0
            }
        } else {
            value.as_f64().ok_or_else(|| {
                JsError::new(&format!(
                    "option {name} needs a boolean or a number, not {}",
                    type_name(&value)
                ))
            })? as f32
        };
        self.hand_mut().set_option(name, v).map_err(js_err)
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

    /// `'sweep'`, `'lbs'` or `'dqs'` (see `setMethod`).
    #[wasm_bindgen(getter, unchecked_return_type = "'sweep' | 'lbs' | 'dqs'")]
    pub fn method(&self) -> String {
        self.hand().method().name().to_string()
    }

    /// The value of an option (see `setOption`); booleans read as 0 or 1.
    #[wasm_bindgen(js_name = getOption)]
    pub fn get_option(
        &self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
    ) -> Result<f32, JsError> {
        let name = &string_arg(&name, "the option name")?;
        self.hand().option(name).map_err(js_err)
    }

    /// The contacts found by the last `update()`, 9 numbers each:
    /// position x, y, z (the middle of the overlap, metres); unit normal
    /// x, y, z pointing out of part `a` toward part `b`; depth (metres,
    /// > 0); part `a`; part `b`. Part codes: 0 thumb, 1 index, 2 middle,
    /// 3 ring, 4 little, 5 palm, 6 + id an object (see `partName`). A copy:
    /// it stays valid.
    pub fn contacts(&self) -> Float32Array {
        let hand = self.hand();
        let c = hand.contacts();
        let mut out = Vec::with_capacity(c.len() * CONTACT_STRIDE);
        for k in c {
            out.extend_from_slice(&k.position.to_array());
            out.extend_from_slice(&k.normal.to_array());
            out.push(k.depth);
            out.push(k.a.code() as f32);
            out.push(k.b.code() as f32);
        }
        Float32Array::from(&out[..])
    }

    /// The name of a part code from `contacts()`: `thumb` … `little`,
    /// `palm`, or `object:<id>`.
    /// Throws for a number that is no part's code.
    #[wasm_bindgen(js_name = partName)]
    pub fn part_name(
        #[wasm_bindgen(unchecked_param_type = "number")] code: JsValue,
    ) -> Result<String, JsError> {
        // Taken as a value: as an f64, null and "3" would pass as numbers.
        let code = code.as_f64().ok_or_else(|| {
            JsError::new(&format!(
                "a part code is a number, not {}",
                if code.is_undefined() {
                    "undefined".into()
                } else {
                    type_name(&code)
                }
            ))
        })?;
        let first_object = crate::hand::stages::collide::OBJECT_CODE + 1;
        let ok = code.fract() == 0.0
            && (0.0..=f64::from(1u32 << 24)).contains(&code)
            && (code < f64::from(crate::hand::stages::collide::OBJECT_CODE)
                || code >= f64::from(first_object));
        if !ok {
            return Err(JsError::new(&format!(
                "{} is not a part code: 0–4 are the digits, 5 the palm, {first_object} and up objects",
                show(code)
            )));
        }
        Ok(crate::hand::stages::collide::Part::from_code(code as u32).name())
    }

    /// Adds a ball (centre: 3 numbers, radius in metres, (0, 100]) the hand
    /// can touch and hold; returns its id. Throws for NaN or a bad radius.
    #[wasm_bindgen(js_name = addSphere)]
    pub fn add_sphere(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] center: JsValue,
        radius: f32,
    ) -> Result<u32, JsError> {
        let center = vec3(&center, "center")?;
        self.hand_mut()
            .add_object(Shape::Sphere { center, radius })
            .map_err(js_err)
    }

    /// Adds a plane (a table: solid on the side opposite its normal), given
    /// a point on it and its normal (3 numbers each); returns its id.
    #[wasm_bindgen(js_name = addPlane)]
    pub fn add_plane(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] point: JsValue,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] normal: JsValue,
    ) -> Result<u32, JsError> {
        let (point, normal) = (vec3(&point, "point")?, vec3(&normal, "normal")?);
        self.hand_mut()
            .add_object(Shape::Plane { point, normal })
            .map_err(js_err)
    }

    /// Adds a capsule (a handle, a stick): the segment from `a` to `b`
    /// swept by a sphere of `radius`; returns its id.
    #[wasm_bindgen(js_name = addCapsule)]
    pub fn add_capsule(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] a: JsValue,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] b: JsValue,
        radius: f32,
    ) -> Result<u32, JsError> {
        let (a, b) = (vec3(&a, "a")?, vec3(&b, "b")?);
        self.hand_mut()
            .add_object(Shape::Capsule { a, b, radius })
            .map_err(js_err)
    }

    /// Moves an object: a sphere's centre, a plane's point or a capsule's
    /// midpoint goes to `position` (3 numbers). Throws for an unknown id.
    #[wasm_bindgen(js_name = moveObject)]
    pub fn move_object(
        &mut self,
        id: f64,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] position: JsValue,
    ) -> Result<(), JsError> {
        let id = object_id(id)?;
        let to = vec3(&position, "position")?;
        self.hand_mut().move_object(id, to).map_err(js_err)
    }

    /// Removes an object. Throws for an unknown id.
    #[wasm_bindgen(js_name = removeObject)]
    pub fn remove_object(&mut self, id: f64) -> Result<(), JsError> {
        let id = object_id(id)?;
        self.hand_mut().remove_object(id).map_err(js_err)
    }

    /// Closes every digit onto an object until it presses on it, as a hand
    /// grasps a ball; the other angles are kept. Call `update()` after.
    pub fn grasp(&mut self, id: f64) -> Result<(), JsError> {
        let id = object_id(id)?;
        self.hand_mut().grasp(id).map_err(js_err)
    }

    /// The collision primitives and fold planes as of the last `update()`,
    /// for overlays.
    #[wasm_bindgen(js_name = collisionDebug)]
    pub fn collision_debug(&self) -> CollisionDebugInfo {
        let hand = self.hand();
        let c = hand.collisions();
        let o = js_sys::Object::new();
        let mut spheres = Vec::new();
        for (sp, p) in c.spheres().iter().zip(c.centres()) {
            spheres.extend_from_slice(&p.to_array());
            spheres.push(sp.radius);
        }
        set(&o, "spheres", &Float32Array::from(&spheres[..]).into());
        let parts: Vec<u8> = c.spheres().iter().map(|s| s.digit.index() as u8).collect();
        set(
            &o,
            "sphereParts",
            &js_sys::Uint8Array::from(&parts[..]).into(),
        );
        let joints: Vec<u8> = c.spheres().iter().map(|s| u8::from(s.joint)).collect();
        set(
            &o,
            "jointSpheres",
            &js_sys::Uint8Array::from(&joints[..]).into(),
        );
        let mut planes = Vec::new();
        for (p, n, r) in c.planes() {
            planes.extend_from_slice(&p.to_array());
            planes.extend_from_slice(&n.to_array());
            planes.push(r);
        }
        set(&o, "planes", &Float32Array::from(&planes[..]).into());
        let mut folds = Vec::new();
        for j in hand.folding().joints() {
            let (p, n) = crate::hand::stages::fold::Folding::plane(j, hand.sweeps());
            folds.extend_from_slice(&p.to_array());
            folds.extend_from_slice(&n.to_array());
        }
        set(&o, "foldPlanes", &Float32Array::from(&folds[..]).into());
        o.unchecked_into()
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

    /// Adds a palm line: a stroke of `u, v` pairs on the palm surface
    /// (`u` from the wrist to the fingers, `v` from the thumb side to the
    /// little-finger side, both in [0, 1]; points outside are clipped into
    /// it), deepening as the thumb's CMC and the MCP joints bend (the paper's
    /// PalmLineDepth). The stroke is resampled evenly, so a line drawn fast
    /// or slow is the same. Returns its id. Throws, leaving the hand as it
    /// was, for fewer than two points, NaN, or a width or depth out of range.
    #[wasm_bindgen(js_name = addPalmLine)]
    pub fn add_palm_line(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number> | [number, number][]")]
        uv: JsValue,
        options: Option<PalmLineOptions>,
    ) -> Result<u32, JsError> {
        let o: JsValue = options.map_or(JsValue::UNDEFINED, Into::into);
        check_options(
            &o,
            "addPalmLine",
            &["width", "depth"],
            "{ width: 0.004, depth: 0.002 }",
        )?;
        let width = number_field(
            &o,
            "width",
            "addPalmLine",
            crate::hand::facade::CREASE_WIDTH,
        )?;
        let depth = number_field(
            &o,
            "depth",
            "addPalmLine",
            crate::hand::facade::CREASE_DEPTH,
        )?;
        let uv = args::points(&uv, "uv", 2)?;
        self.hand_mut()
            .add_palm_line(&uv, width, depth)
            .map_err(js_err)
    }

    /// Removes a palm line by id. Throws for an unknown id.
    #[wasm_bindgen(js_name = removePalmLine)]
    pub fn remove_palm_line(&mut self, id: f64) -> Result<(), JsError> {
        let id = whole_id(id, "palm line", "addPalmLine() and palmLines()")?;
        self.hand_mut().remove_palm_line(id).map_err(js_err)
    }

    /// Removes every palm line (the default hand's creases too).
    #[wasm_bindgen(js_name = clearPalmLines)]
    pub fn clear_palm_lines(&mut self) {
        self.hand_mut().clear_palm_lines();
    }

    /// The palm lines: `{ id, uv, width, depth }` each.
    #[wasm_bindgen(js_name = palmLines)]
    pub fn palm_lines(&self) -> PalmLineArray {
        let out = Array::new();
        let hand = self.hand();
        for l in hand.palm_lines() {
            let o = js_sys::Object::new();
            set(&o, "id", &l.id.into());
            let uv: Vec<f32> = l.points.iter().flat_map(|p| [p.x, p.y]).collect();
            set(&o, "uv", &Float32Array::from(&uv[..]).into());
            set(&o, "width", &l.width.into());
            set(&o, "depth", &l.depth.into());
            out.push(&o);
        }
        out.unchecked_into()
    }

    /// Where a ray (origin and direction, 3 numbers each, in the hand's
    /// coordinates) first meets the palm surface as of the last `update()`:
    /// `[u, v]`, or `undefined` when it misses. For sketching palm lines
    /// with a pointer.
    #[wasm_bindgen(js_name = pickPalm)]
    pub fn pick_palm(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] origin: JsValue,
        #[wasm_bindgen(unchecked_param_type = "ArrayLike<number>")] direction: JsValue,
    ) -> Result<Option<Float32Array>, JsError> {
        let (o, d) = (vec3(&origin, "origin")?, vec3(&direction, "direction")?);
        // Only the direction's way counts, not its length (scaled first, so
        // that [0, 0, -1e30] does not overflow to a zero direction).
        let d = (d / d.abs().max_element()).normalize_or_zero();
        if !o.is_finite() || d == glam::Vec3::ZERO {
            return Err(JsError::new(
                "pickPalm needs a finite origin and a finite, non-zero direction",
            ));
        }
        Ok(self
            .hand()
            .pick_palm(o, d)
            .map(|uv| Float32Array::from(&[uv.x, uv.y][..])))
    }

    /// The palm-control surface as of the last `update()`, for overlays:
    /// the 54 interpolation points (the 10 moving ones marked) and the
    /// surface sampled on a grid.
    #[wasm_bindgen(js_name = palmSurfaceDebug)]
    pub fn palm_surface_debug(&self) -> PalmSurfaceDebugInfo {
        let hand = self.hand();
        let palm = hand.palm();
        let o = js_sys::Object::new();
        set(&o, "rows", &(crate::hand::stages::palm::ROWS as u32).into());
        set(&o, "cols", &(crate::hand::stages::palm::COLS as u32).into());
        let pts: Vec<f32> = palm.grid().iter().flat_map(|p| p.to_array()).collect();
        set(&o, "points", &Float32Array::from(&pts[..]).into());
        let moving: Vec<u8> = (0..pts.len() / 3)
            .map(|i| u8::from(palm.is_moving(i)))
            .collect();
        set(&o, "moving", &js_sys::Uint8Array::from(&moving[..]).into());
        const SAMPLES: usize = 17;
        let mut surf = Vec::with_capacity(SAMPLES * SAMPLES * 3);
        let mut normals = Vec::with_capacity(SAMPLES * SAMPLES * 3);
        for i in 0..SAMPLES {
            for k in 0..SAMPLES {
                let (u, v) = (
                    i as f32 / (SAMPLES - 1) as f32,
                    k as f32 / (SAMPLES - 1) as f32,
                );
                let (p, n) = palm.point_normal(&palm.surface().basis_at(u, v));
                surf.extend_from_slice(&p.to_array());
                normals.extend_from_slice(&n.to_array());
            }
        }
        set(&o, "surface", &Float32Array::from(&surf[..]).into());
        set(&o, "normals", &Float32Array::from(&normals[..]).into());
        set(&o, "samples", &(SAMPLES as u32).into());
        o.unchecked_into()
    }
}

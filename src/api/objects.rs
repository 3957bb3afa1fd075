//! `Hand`: objects the hand can touch and hold (spheres, planes, capsules),
//! the contacts of the last update, and the collision primitives.

use js_sys::Float32Array;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::args::{object_id, show, type_name, vec3};
use super::{js_err, set, JsHand};
use crate::hand::stages::collide::Shape;

/// Numbers per contact in `Hand.contacts()`.
const CONTACT_STRIDE: usize = 9;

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
  /** 1 for a finger's web spheres (from its MCP to where its chain starts),
   * which only a neighbouring finger's spheres meet. */
  webSpheres: Uint8Array;
  /** Tangent planes on the palm surface: point x, y, z, unit normal x, y, z, disc radius each. */
  planes: Float32Array;
  /** The joints' cross-sectional (fold) planes: point x, y, z, unit normal x, y, z each. */
  foldPlanes: Float32Array;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// What `Hand.collisionDebug` returns.
    #[wasm_bindgen(typescript_type = "CollisionDebug")]
    pub type CollisionDebugInfo;
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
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
        let webs: Vec<u8> = c.spheres().iter().map(|s| u8::from(s.web)).collect();
        set(
            &o,
            "webSpheres",
            &js_sys::Uint8Array::from(&webs[..]).into(),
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
}

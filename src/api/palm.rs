//! `Hand`: palm lines (adding, removing, listing, picking a point of the
//! palm to draw them) and the palm-control surface for overlays.

use js_sys::{Array, Float32Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::args::{self, check_options, number_field, vec3, whole_id};
use super::{js_err, set, JsHand};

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
  /** 1 for each of the 8 moving interpolation points, 0 for the others. */
  moving: Uint8Array;
  /** The surface sampled on a `samples` × `samples` grid of (u, v), x, y, z each (u major). */
  surface: Float32Array;
  /** The unit normal at each sample, pointing out of the palm (x, y, z each): where a ball rests. */
  normals: Float32Array;
  samples: number;
}
"#;

#[wasm_bindgen]
extern "C" {
    /// Options object for `Hand.addPalmLine`.
    #[wasm_bindgen(typescript_type = "PalmLineOptions")]
    pub type PalmLineOptions;
    /// The array `Hand.palmLines` returns.
    #[wasm_bindgen(typescript_type = "PalmLineInfo[]")]
    pub type PalmLineArray;
    /// What `Hand.palmSurfaceDebug` returns.
    #[wasm_bindgen(typescript_type = "PalmSurfaceDebug")]
    pub type PalmSurfaceDebugInfo;
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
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
    /// the 54 interpolation points (the 8 moving ones marked) and the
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

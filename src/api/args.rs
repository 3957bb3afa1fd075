//! Reading the caller's arguments without letting a JS exception through.
//!
//! A JS exception thrown while Rust code runs (a getter that throws, a
//! revoked `Proxy`, a typed array that cannot be copied) unwinds through the
//! wasm frames without running their destructors. The borrow wasm-bindgen
//! holds on `self` is then never released, and the object is dead for
//! good: every later call says "recursive use of an object" and `free()`
//! cannot free it. So every read of a caller's value goes through a `catch`
//! binding here and comes back as an `Error` that names the argument.

use js_sys::{Float32Array, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

#[wasm_bindgen]
extern "C" {
    /// `Array.isArray`, which throws for a revoked `Proxy`.
    #[wasm_bindgen(catch, js_namespace = Array, js_name = isArray)]
    fn array_is_array(v: &JsValue) -> Result<bool, JsValue>;
}

/// The longest array of numbers any call takes (the longest real one is a
/// palm stroke; 4 M numbers is far past any).
const MAX_NUMBERS: f64 = 4_194_304.0;

/// What a thrown value says: an `Error`'s message, a thrown string, or
/// its type.
fn said(e: &JsValue) -> String {
    if let Some(s) = e.as_string() {
        return s;
    }
    Reflect::get(e, &"message".into())
        .ok()
        .and_then(|m| m.as_string())
        .unwrap_or_else(|| format!("a thrown {}", type_name(e)))
}

/// `typeof v`, with `null` and arrays told apart.
pub(crate) fn type_name(v: &JsValue) -> String {
    if v.is_null() {
        return "null".into();
    }
    if is_array(v).unwrap_or(false) {
        return "an array".into();
    }
    v.js_typeof().as_string().unwrap_or_default()
}

/// `o[key]`, or an error saying that reading `what` threw.
pub(crate) fn get(o: &JsValue, key: &JsValue, what: &str) -> Result<JsValue, JsError> {
    Reflect::get(o, key).map_err(|e| JsError::new(&format!("reading {what} threw: {}", said(&e))))
}

/// Whether `v` is an array.
pub(crate) fn is_array(v: &JsValue) -> Result<bool, JsError> {
    array_is_array(v)
        .map_err(|e| JsError::new(&format!("the argument cannot be inspected: {}", said(&e))))
}

/// Checks an options argument: absent, or an object whose own keys are all
/// in `keys` (a misspelt key would otherwise be ignored without a word).
pub(crate) fn check_options(
    o: &JsValue,
    call: &str,
    keys: &[&str],
    example: &str,
) -> Result<(), JsError> {
    if o.is_undefined() || o.is_null() {
        return Ok(());
    }
    if !o.is_object() || is_array(o)? {
        return Err(JsError::new(&format!(
            "{call} takes an options object, e.g. {example}"
        )));
    }
    let own = Reflect::own_keys(o.unchecked_ref())
        .map_err(|e| JsError::new(&format!("{call}'s options cannot be read: {}", said(&e))))?;
    for key in own.iter() {
        // Symbol keys are not options.
        let Some(k) = key.as_string() else { continue };
        if !keys.contains(&k.as_str()) {
            return Err(JsError::new(&format!(
                "unknown option {:?} for {call}; the options are {}",
                clip(&k),
                keys.join(" and ")
            )));
        }
    }
    Ok(())
}

/// A numeric option `name` of `o` (an options object or nothing), or
/// `default` when it is absent.
pub(crate) fn number_field(
    o: &JsValue,
    name: &str,
    call: &str,
    default: f32,
) -> Result<f32, JsError> {
    if !o.is_object() {
        return Ok(default);
    }
    let v = get(o, &name.into(), &format!("{call}'s option {name}"))?;
    if v.is_undefined() {
        return Ok(default);
    }
    v.as_f64()
        .map(|x| x as f32)
        .ok_or_else(|| JsError::new(&format!("{name} must be a number, not {}", type_name(&v))))
}

/// `s` cut to 60 characters for a message (a name can be anything).
pub(crate) fn clip(s: &str) -> String {
    if s.chars().count() <= 60 {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(60).collect::<String>())
    }
}

/// A string argument, or an error naming what was given instead (a
/// non-string passed where wasm-bindgen expects `&str` would trap).
pub(crate) fn string_arg(v: &JsValue, what: &str) -> Result<String, JsError> {
    v.as_string().ok_or_else(|| {
        let got = if v.is_undefined() {
            "undefined".to_string()
        } else {
            type_name(v)
        };
        JsError::new(&format!("{what} must be a string, not {got}"))
    })
}

/// Refuses `v` unless it is an array or a typed array (`kind` says what
/// is wanted) of at most [`MAX_NUMBERS`] entries. Errors name `what`.
fn check_list(v: &JsValue, what: &str, kind: &str) -> Result<(), JsError> {
    if !(is_array(v)? || js_sys::ArrayBuffer::is_view(v)) {
        return Err(JsError::new(&format!(
            "{what} must be {kind}, not {}",
            if v.is_undefined() {
                "undefined".into()
            } else {
                type_name(v)
            }
        )));
    }
    let n = get(v, &"length".into(), &format!("{what}.length"))?
        .as_f64()
        .unwrap_or(0.0);
    if n > MAX_NUMBERS {
        return Err(JsError::new(&format!(
            "{what} has {n} numbers; no call takes more than {MAX_NUMBERS}"
        )));
    }
    Ok(())
}

/// Numbers from a `Float32Array`, any other typed array, an array or an
/// array-like, as `f32` (entries that are not numbers read as NaN, which the
/// callers refuse). Errors name `what`.
pub(crate) fn numbers(v: &JsValue, what: &str) -> Result<Vec<f32>, JsError> {
    if let Some(a) = v.dyn_ref::<Float32Array>() {
        return Ok(a.to_vec());
    }
    check_list(v, what, "an array of numbers or a Float32Array")?;
    // `new Float32Array(v)` in JS: it throws for BigInt arrays and detached
    // buffers, which come back here as errors.
    let ctor = Float32Array::new_with_length(0).constructor();
    let args = js_sys::Array::of1(v);
    let copy = Reflect::construct(&ctor, &args)
        .map_err(|e| JsError::new(&format!("{what} cannot be read as numbers: {}", said(&e))))?;
    Ok(copy.unchecked_into::<Float32Array>().to_vec())
}

/// Points of `dims` numbers each: flat numbers as [`numbers`] reads them,
/// an array of `[..]` arrays, or (`dims` 3) of `{x, y, z}` objects.
pub(crate) fn points(v: &JsValue, what: &str, dims: usize) -> Result<Vec<f32>, JsError> {
    if is_array(v)? {
        let first = get(v, &0.into(), &format!("{what}[0]"))?;
        if first.is_object() {
            let n = get(v, &"length".into(), &format!("{what}.length"))?
                .as_f64()
                .unwrap_or(0.0);
            if n * dims as f64 > MAX_NUMBERS {
                return Err(JsError::new(&format!("{what} has {n} points, too many")));
            }
            let keys = ["x", "y", "z"];
            let mut out = Vec::with_capacity(n as usize * dims);
            for i in 0..n as u32 {
                let p = get(v, &i.into(), &format!("{what}[{i}]"))?;
                let nested = is_array(&p)?;
                for (k, key) in keys.iter().enumerate().take(dims) {
                    let at: JsValue = if nested {
                        (k as u32).into()
                    } else {
                        (*key).into()
                    };
                    let c = get(&p, &at, &format!("{what}[{i}]"))?;
                    let x = c.as_f64().ok_or_else(|| {
                        let name = if nested {
                            format!("[{k}]")
                        } else {
                            format!(".{key}")
                        };
                        JsError::new(&format!("{what}[{i}]{name} is not a number"))
                    })?;
                    out.push(x as f32);
                }
            }
            return Ok(out);
        }
    }
    numbers(v, what)
}

/// Three numbers.
pub(crate) fn vec3(v: &JsValue, what: &str) -> Result<glam::Vec3, JsError> {
    if let Some(a) = v.dyn_ref::<Float32Array>() {
        if a.length() == 3 {
            let mut out = [0.0f32; 3];
            a.copy_to(&mut out);
            return Ok(glam::Vec3::from_array(out));
        }
    }
    let a = numbers(v, what)?;
    if a.len() != 3 {
        return Err(JsError::new(&format!(
            "{what} must have 3 numbers, not {}",
            a.len()
        )));
    }
    Ok(glam::Vec3::from_slice(&a))
}

/// A number as JS writes it in messages (`Infinity`, not `inf`; `1e+300`,
/// not three hundred digits).
pub(crate) fn show(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "Infinity" } else { "-Infinity" }.into()
    } else if x != 0.0 && !(1e-6..1e21).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// An id passed from JS: a whole number in `u32` range (wasm-bindgen would
/// truncate 1.5 to 1 and wrap −1 to 4294967295). `from` names what
/// returns such ids.
pub(crate) fn whole_id(x: f64, what: &str, from: &str) -> Result<u32, JsError> {
    if x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x) {
        return Ok(x as u32);
    }
    Err(JsError::new(&format!(
        "{what} id {} is not an id: ids are the whole numbers {from} return",
        show(x)
    )))
}

/// An object id.
pub(crate) fn object_id(x: f64) -> Result<u32, JsError> {
    whole_id(x, "object", "addSphere(), addPlane() and addCapsule()")
}

/// The bytes of an `ArrayBuffer`, of any typed array or `DataView` (the
/// bytes it views), or of an array of numbers. A detached buffer is an
/// error saying so.
pub(crate) fn bytes(v: &JsValue, what: &str) -> Result<Vec<u8>, JsError> {
    let ctor = js_sys::Uint8Array::new_with_length(0).constructor();
    let args = if js_sys::ArrayBuffer::is_view(v) {
        let field = |k: &str| get(v, &k.into(), &format!("{what}.{k}"));
        js_sys::Array::of3(
            &field("buffer")?,
            &field("byteOffset")?,
            &field("byteLength")?,
        )
    } else {
        js_sys::Array::of1(v)
    };
    let copy = Reflect::construct(&ctor, &args).map_err(|e| {
        JsError::new(&format!(
            "{what} cannot be read (a transferred or detached buffer?): {}",
            said(&e)
        ))
    })?;
    Ok(copy.unchecked_into::<js_sys::Uint8Array>().to_vec())
}

/// Whole numbers from a `Uint32Array`, any other typed array or an array
/// (each a whole number in `0..2³²`), as `u32`. Errors name `what`.
pub(crate) fn whole_numbers(v: &JsValue, what: &str) -> Result<Vec<u32>, JsError> {
    if let Some(a) = v.dyn_ref::<js_sys::Uint32Array>() {
        return Ok(a.to_vec());
    }
    check_list(v, what, "an array of whole numbers or a Uint32Array")?;
    let ctor = js_sys::Float64Array::new_with_length(0).constructor();
    let copy = Reflect::construct(&ctor, &js_sys::Array::of1(v))
        .map_err(|e| JsError::new(&format!("{what} cannot be read as numbers: {}", said(&e))))?;
    copy.unchecked_into::<js_sys::Float64Array>()
        .to_vec()
        .into_iter()
        .enumerate()
        .map(|(i, x)| {
            if x.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&x) {
                Ok(x as u32)
            } else {
                Err(JsError::new(&format!(
                    "{what}[{i}] is {}, not a whole number from 0",
                    show(x)
                )))
            }
        })
        .collect()
}

/// The `side` option of `o` (an options object or nothing): `'left'`,
/// `'right'`, or `None` when absent.
pub(crate) fn side_field(o: &JsValue, call: &str) -> Result<Option<crate::hand::Side>, JsError> {
    if !o.is_object() {
        return Ok(None);
    }
    let s = get(o, &"side".into(), &format!("{call}'s option side"))?;
    if s.is_undefined() {
        return Ok(None);
    }
    let name = s
        .as_string()
        .ok_or_else(|| JsError::new("side must be 'left' or 'right'"))?;
    crate::hand::Side::parse(&name).map(Some).ok_or_else(|| {
        JsError::new(&format!(
            "side must be 'left' or 'right', not {:?}",
            clip(&name)
        ))
    })
}

/// The boolean option `key` of `o` (an options object or nothing): false
/// when absent. Errors name `call`'s option.
pub(crate) fn flag(o: &JsValue, key: &str, call: &str) -> Result<bool, JsError> {
    if !o.is_object() {
        return Ok(false);
    }
    let v = get(o, &key.into(), &format!("{call}'s option {key}"))?;
    if v.is_undefined() {
        return Ok(false);
    }
    v.as_bool().ok_or_else(|| {
        JsError::new(&format!(
            "{key} must be true or false, not {}",
            type_name(&v)
        ))
    })
}

//! The JavaScript API: thin wasm-bindgen newtypes over [`crate::hand`].
//! No geometry here. Errors become JS `Error`s with the core's message.
//!
//! Bulk data (positions, normals, indices, joints) is returned as typed-array
//! *views* of wasm memory: no copy, no allocation in wasm. A view stays valid
//! until wasm memory grows (creating or loading a hand can grow it; `update()`
//! never does); after that its buffer is detached and its length reads 0, so
//! take fresh views after creating hands.
//!
//! `Hand`'s methods are in one `#[wasm_bindgen] impl` block a file, by what
//! they are about: `hand` (creating a hand, its mesh, how its skin is made),
//! `pose` (angles, presets, tracking), `options` (the pipeline's options by
//! their JS names), `objects` (collision objects and contacts), `palm` (palm
//! lines and the palm surface), `io` (glTF files and state strings).
//! `shared` holds the hand a `Hand` and its viewers share; `args` reads the
//! caller's arguments.

use std::cell::{Ref, RefMut};
use std::rc::Rc;

use js_sys::{Array, Float32Array, Reflect, Uint32Array, WebAssembly};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::hand::{Hand, HandError};

pub(crate) mod args;
mod hand;
mod io;
mod objects;
mod options;
mod palm;
mod pose;
mod shared;

pub(crate) use args::string_arg;
pub(crate) use shared::SharedHand;

fn set(o: &js_sys::Object, key: &str, value: &JsValue) {
    // Setting a property on a fresh plain object cannot fail.
    let _ = Reflect::set(o, &key.into(), value);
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

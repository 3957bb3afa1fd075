//! `Hand`: the pipeline's options, by the names JavaScript knows them by.
//!
//! This file owns the names ([`NAMES`]) and maps each to a field of the
//! core's typed options: the switches are fields of [`crate::hand::pipeline::Options`], the
//! collision spacing and step fields of [`crate::hand::stages::collide::Settings`]. [`get`] reads them
//! with `Hand::options` and `Hand::collision_settings`; [`set`] changes one
//! field and hands the whole struct to `Hand::set_options` or
//! `Hand::set_collision_settings`.

use wasm_bindgen::prelude::*;

use super::args::{string_arg, type_name};
use super::{js_err, JsHand};
use crate::hand::{Hand, HandError};

/// The options' names, as `setOption` and `getOption` take them.
pub(crate) const NAMES: [&str; 7] = [
    "palmSurface",
    "foldAtJoints",
    "resolveCollisions",
    "keepVolume",
    "relaxCrumples",
    "sphereSpacing",
    "planeStep",
];

/// One option, in the order of [`NAMES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OptionName {
    PalmSurface,
    FoldAtJoints,
    ResolveCollisions,
    KeepVolume,
    RelaxCrumples,
    SphereSpacing,
    PlaneStep,
}

impl OptionName {
    const ALL: [OptionName; 7] = [
        OptionName::PalmSurface,
        OptionName::FoldAtJoints,
        OptionName::ResolveCollisions,
        OptionName::KeepVolume,
        OptionName::RelaxCrumples,
        OptionName::SphereSpacing,
        OptionName::PlaneStep,
    ];

    /// The option called `name`, or an error that lists the names.
    fn parse(name: &str) -> Result<OptionName, HandError> {
        NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| OptionName::ALL[i])
            .ok_or_else(|| HandError::UnknownName {
                kind: "option",
                name: name.to_string(),
                hint: format!("options are {}", NAMES.join(", ")),
            })
    }
}

/// The value of option `name`; a switch reads as 0 (off) or 1 (on).
pub(crate) fn get(hand: &Hand, name: &str) -> Result<f32, HandError> {
    let option = OptionName::parse(name)?;
    let (switches, settings) = (hand.options(), hand.collision_settings());
    let flag = |on: bool| if on { 1.0 } else { 0.0 };
    Ok(match option {
        OptionName::PalmSurface => flag(switches.palm_surface),
        OptionName::FoldAtJoints => flag(switches.fold_at_joints),
        OptionName::ResolveCollisions => flag(switches.resolve_collisions),
        OptionName::KeepVolume => flag(switches.keep_volume),
        OptionName::RelaxCrumples => flag(switches.relax_crumples),
        OptionName::SphereSpacing => settings.sphere_spacing,
        OptionName::PlaneStep => settings.plane_step,
    })
}

/// Sets option `name`. A switch is on for any number but 0. The spacing
/// and the step are checked by the core, and setting either rebuilds the
/// collision primitives (the objects are kept). A refused value changes
/// nothing. Takes effect at the next update.
pub(crate) fn set(hand: &mut Hand, name: &str, value: f32) -> Result<(), HandError> {
    if !value.is_finite() {
        return Err(HandError::NotFinite(format!("option {name} = {value}")));
    }
    let option = OptionName::parse(name)?;
    let (mut switches, mut settings) = (hand.options(), hand.collision_settings());
    let on = value != 0.0;
    match option {
        OptionName::PalmSurface => switches.palm_surface = on,
        OptionName::FoldAtJoints => switches.fold_at_joints = on,
        OptionName::ResolveCollisions => switches.resolve_collisions = on,
        OptionName::KeepVolume => switches.keep_volume = on,
        OptionName::RelaxCrumples => switches.relax_crumples = on,
        OptionName::SphereSpacing => settings.sphere_spacing = value,
        OptionName::PlaneStep => settings.plane_step = value,
    }
    match option {
        OptionName::SphereSpacing | OptionName::PlaneStep => {
            // Refused, named after the option it was given for.
            hand.set_collision_settings(settings).map_err(|e| match e {
                HandError::InvalidArgument(why) => {
                    HandError::InvalidArgument(format!("{name}: {why}"))
                }
                other => other,
            })
        }
        _ => {
            hand.set_options(switches);
            Ok(())
        }
    }
}

#[wasm_bindgen(js_class = Hand)]
impl JsHand {
    /// Sets a pipeline option. Takes effect at the next `update()`. Throws,
    /// changing nothing, for an unknown name or a value out of range.
    /// - `palmSurface` (boolean, default true): the palm-control surface;
    ///   false shows the sweeps alone, whose palm crushes.
    /// - `foldAtJoints` (boolean, default true): skin crossing a joint's
    ///   cross-sectional plane is projected back to its side.
    /// - `resolveCollisions` (boolean, default true): skin that penetrates
    ///   another part or an object is pushed out; off, contacts are still
    ///   reported.
    /// - `keepVolume` (boolean, default true): every phalanx and the palm
    ///   get their rest volume back after folding and the response, as a
    ///   bulge beside creases and contacts.
    /// - `relaxCrumples` (boolean, default true): skin the other stages
    ///   leave crumpled (folded sharply back on itself, so that its
    ///   triangles cross) is smoothed out, its rest detail kept.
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
        get(&self.hand(), name).map_err(js_err)?;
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
        set(&mut self.hand_mut(), name, v).map_err(js_err)
    }

    /// The value of an option (see `setOption`); booleans read as 0 or 1.
    #[wasm_bindgen(js_name = getOption)]
    pub fn get_option(
        &self,
        #[wasm_bindgen(unchecked_param_type = "string")] name: JsValue,
    ) -> Result<f32, JsError> {
        let name = &string_arg(&name, "the option name")?;
        get(&self.hand(), name).map_err(js_err)
    }
}

//! Fitting angles to goals: presets fitted to a hand's proportions
//! (`presets`: contact poses close until their collision primitives press
//! together).

pub(crate) mod presets;

//! Fitting angles to goals: presets fitted to a hand's proportions
//! (`presets`: contact poses close until the skin meets).

pub(crate) mod presets;

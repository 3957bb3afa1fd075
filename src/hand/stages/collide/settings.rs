//! How densely the collision primitives sample a hand.

use crate::hand::error::HandError;

/// Sampling intervals of the primitives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Distance between spheres along a digit's rest sweep, metres.
    pub sphere_spacing: f32,
    /// Step of the palm planes' grid in `(u, v)`.
    pub plane_step: f32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            sphere_spacing: 0.004,
            plane_step: 0.1,
        }
    }
}

impl Settings {
    /// Checks the ranges: spacing in [0.5 mm, 5 cm], step in [0.02, 0.5].
    pub fn validate(&self) -> Result<(), HandError> {
        if !(0.0005..=0.05).contains(&self.sphere_spacing) {
            return Err(HandError::InvalidArgument(format!(
                "sphere spacing {} m is outside [0.0005, 0.05] m",
                self.sphere_spacing
            )));
        }
        if !(0.02..=0.5).contains(&self.plane_step) {
            return Err(HandError::InvalidArgument(format!(
                "plane step {} is outside [0.02, 0.5]",
                self.plane_step
            )));
        }
        Ok(())
    }
}

//! The Platform environment's options.

use crate::variant::Variant;

/// Options of [`super::PlatformEnv`]; the defaults reproduce the gym port.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlatformParams {
    /// Which reference to follow (default: the gym port).
    ///
    /// * `GymPort`: parameters clipped to `[0, 30]`, `[0, 720]`, `[0, 430]`; the observation is
    ///   the scaled 9-vector.
    /// * `Original`: run uses `|p|`, hop and leap take their parameter as given; the
    ///   observation is the raw `[x, vx, enemy x, enemy dx]`.
    pub variant: Variant,
    /// The step limit after which an episode is truncated (default 200, the gym
    /// registration's `max_episode_steps`, applied to both variants in the golden files;
    /// `None` for the original code's unlimited episodes).
    pub max_steps: Option<u32>,
}

impl Default for PlatformParams {
    fn default() -> Self {
        Self { variant: Variant::GymPort, max_steps: Some(crate::PLATFORM_MAX_STEPS) }
    }
}

impl PlatformParams {
    /// The defaults for `variant`.
    pub fn for_variant(variant: Variant) -> Self {
        Self { variant, ..Self::default() }
    }
}

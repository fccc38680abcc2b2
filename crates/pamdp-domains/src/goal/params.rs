//! The Goal environment's options.

use serde::{Deserialize, Serialize};

use crate::variant::Variant;

/// Where a kick-to action sends the ball.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KickTarget {
    /// The reference behaviour (`docs/domains.md` §1.5, §1.15): the simulator receives only the
    /// first parameter and numpy broadcasting makes the target `(x, x)`; `y` is ignored. The
    /// default, and what the golden trajectories and the paper's results were produced with.
    #[default]
    Diagonal,
    /// The corrected target `(x, y)` that the paper describes.
    Point,
}

/// Options of [`super::GoalEnv`]; the defaults reproduce the gym port.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalParams {
    /// Which reference to follow (default: the gym port).
    ///
    /// * `GymPort`: parameters are clipped to the action space first; the ball starts at
    ///   `KICKABLE - 1e-12` from the player.
    /// * `Original`: kick-to is unbounded (shoot still clips `h` internally); the ball starts
    ///   at `KICKABLE`.
    pub variant: Variant,
    /// Where kick-to sends the ball (default: the reference's `(x, x)`).
    pub kick_target: KickTarget,
    /// A decision that runs this many frames without ending is cut off as truncated
    /// (default 100 000). The reference has no limit; its decisions last at most a few hundred
    /// frames, so the default never changes a reference trajectory and only guards against a
    /// hand-made state that would never settle.
    pub frame_limit: u32,
}

impl Default for GoalParams {
    fn default() -> Self {
        Self { variant: Variant::GymPort, kick_target: KickTarget::Diagonal, frame_limit: 100_000 }
    }
}

impl GoalParams {
    /// The defaults for `variant`.
    pub fn for_variant(variant: Variant) -> Self {
        Self { variant, ..Self::default() }
    }
}

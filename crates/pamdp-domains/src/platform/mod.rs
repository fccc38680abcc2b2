//! # Platform
//!
//! The paper's second domain (Masson et al. 2016, §Experiments; `docs/domains.md` §2): a
//! side-scroller with three platforms, two gaps and two patrolling enemies. Three
//! parameterized actions: run(dx), hop(dx), leap(dx). Reproduces `cycraig/gym-platform` (the
//! default [`crate::Variant::GymPort`]) and the paper author's `WarwickMasson/aaai-platformer`
//! ([`crate::Variant::Original`]) bit for bit.
//!
//! Rooms: [`constants`], `world` (platforms, enemies' ground, contact geometry), `physics`
//! (the player's moves, the enemies' patrol), `state` (the raw 8-value state), `observation`
//! (the 9-d scaled and 4-d raw observations) and `env` (one decision = 20 run frames, or a
//! jump until landing).

pub mod constants;
mod env;
mod observation;
mod params;
mod physics;
mod state;
mod world;

pub use env::{HOP, LEAP, PlatformEnv, PlatformOutcome, RUN, platform_action_space};
pub use observation::{GYM_OBS_DIM, OBS_SCALE, OBS_SHIFT, ORIGINAL_OBS_DIM, platform_features};
pub use params::PlatformParams;
pub use state::{Enemy, PlatformState, STATE_DIM, STATE_FIELDS};
pub use world::{PLATFORMS, Platform, RIGHT_BOUND};

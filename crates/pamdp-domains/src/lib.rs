//! # pamdp-domains — the paper's benchmark domains, exactly as the references run them
//!
//! [`goal`] (Robot Soccer Goal) and [`platform`] (Platform) implement
//! `docs/domains.md`: every constant as the reference's expression, the update order,
//! every noise draw in its order, clipping, termination and reward, in both [`Variant`]s — the
//! gym ports (default) and the paper author's original code. Both implement
//! [`pamdp_core::Env`], take their randomness from a [`pamdp_core::Noise`], and can start from
//! any complete raw state (`reset_to`).
//!
//! [`EnvSpec`] is the one environment factory (domain, variant, step limit, noise source,
//! start state); [`replay`] reads the golden trajectory format and replays recorded episodes
//! through the domains.
//!
//! Domains know nothing about learning: they depend only on `pamdp-core` (and `libm`, whose
//! portable `sin`/`cos`/`atan2` make results identical on every machine).

pub mod catch_point;
pub mod goal;
pub mod hard_goal;
pub mod hard_move;
pub mod moving;
pub mod particle;
pub mod platform;
mod recorder;
pub mod replay;
mod spec;
mod state_values;
mod variant;
mod vec2;

pub use spec::{BoxedEnv, EnvSpec, HARD_MOVE_ACTUATORS, NoiseSource, PLATFORM_MAX_STEPS};
pub use state_values::{MAX_STATE_MAGNITUDE, check_state_values};
pub use variant::{Domain, UnknownName, Variant};
pub use vec2::Vec2;

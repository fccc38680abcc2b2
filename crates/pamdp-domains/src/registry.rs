//! Environments by name: the one place that turns a (domain, variant) pair into an [`Env`].

use pamdp_core::Env;

use crate::goal::{GoalEnv, GoalParams};
use crate::platform::{PlatformEnv, PlatformParams};
use crate::variant::{Domain, Variant};

/// A `domain` environment in `variant`, with default options and live noise seeded by
/// `seed` (the seed also applies to the first `reset(None)`).
pub fn make_env(domain: Domain, variant: Variant, seed: u64) -> Box<dyn Env + Send> {
    match domain {
        Domain::Goal => Box::new(GoalEnv::from_seed(GoalParams::for_variant(variant), seed)),
        Domain::Platform => Box::new(PlatformEnv::from_seed(PlatformParams::for_variant(variant), seed)),
    }
}

//! The uniform-random policy: the baseline every domain is benchmarked with.

use crate::action::ParamAction;
use crate::seed::{Rng, rng_from_seed};
use crate::space::ParamActionSpace;

/// Picks a uniform discrete action and parameters uniform in that action's box.
#[derive(Debug, Clone)]
pub struct UniformPolicy {
    space: ParamActionSpace,
    rng: Rng,
}

impl UniformPolicy {
    /// A uniform policy over `space`, drawing from a generator seeded by `seed`.
    pub fn new(space: ParamActionSpace, seed: u64) -> Self {
        Self { space, rng: rng_from_seed(seed) }
    }

    /// Writes the next random decision into `action` (the observation is ignored).
    pub fn act(&mut self, _obs: &[f64], action: &mut ParamAction) {
        self.space.sample_into(&mut self.rng, action);
    }
}

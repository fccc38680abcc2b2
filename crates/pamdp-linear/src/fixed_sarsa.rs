//! The fixed-parameter Sarsa(λ) baseline: Q-LEARN alone, with θ held at θ0 for the whole
//! budget (`algorithms.md` §8).

use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::episode::{Ctx, Phase, sarsa_phase};
use crate::error::{LearnError, ParamError};
use crate::sarsa_lambda::{SarsaLambda, SarsaParams};
use crate::temperature::Temperature;

/// The baseline's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedSarsaParams {
    /// Sarsa(λ) (§4, §8).
    pub sarsa: SarsaParams,
    /// The temperature schedule over the whole run (§4.6).
    pub exploration: Temperature,
}

impl FixedSarsaParams {
    /// Checks every field once.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.sarsa.validate("algorithm.sarsa")?;
        self.exploration.validate("algorithm.exploration")
    }
}

/// The baseline's learner state.
#[derive(Debug, Clone)]
pub struct FixedSarsa {
    params: FixedSarsaParams,
    sarsa: SarsaLambda,
    sarsa_episodes: u64,
}

impl FixedSarsa {
    /// A learner for `agent`; `params` must have been validated.
    pub fn new(params: FixedSarsaParams, agent: &LinearAgent) -> Self {
        let sarsa = SarsaLambda::new(params.sarsa, agent.num_actions(), agent.basis.nu());
        Self { params, sarsa, sarsa_episodes: 0 }
    }

    /// The parameters.
    pub fn params(&self) -> &FixedSarsaParams {
        &self.params
    }

    /// Sarsa(λ) episodes until the budget in `ctx` is used up.
    pub fn train(&mut self, agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<(), LearnError> {
        let n = ctx.budget.episodes().saturating_sub(ctx.budget.used());
        let temperature = self.params.exploration;
        sarsa_phase(agent, &mut self.sarsa, &mut self.sarsa_episodes, n, temperature, Phase::Sarsa, ctx)?;
        Ok(())
    }
}

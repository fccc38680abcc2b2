//! The fixed-parameter Sarsa(λ) baseline: Q-LEARN alone, with θ held at θ0 for the whole
//! budget (`docs/algorithms.md` §8; bare § in this file are sections of that document).

use pamdp_core::seed::Rng;
use pamdp_core::{Env, EpisodeStats, ParamError};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::{BudgetRule, Position};
use crate::episode::EpisodeError;
use crate::phase::Phase;
use crate::q_learn::{QLearn, QLearnState};
use crate::sarsa_lambda::SarsaParams;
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

/// The baseline's learner state: Q-LEARN and the temperature of the next episode.
#[derive(Debug, Clone)]
pub struct FixedSarsa {
    params: FixedSarsaParams,
    q_learn: QLearn,
    tau: f64,
}

/// What of fixed-parameter Sarsa outlives an episode, as saved agents record it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedSarsaState {
    /// Q-LEARN's step size and episode count.
    #[serde(flatten)]
    pub q_learn: QLearnState,
    /// The temperature of the next episode.
    pub tau: f64,
}

impl FixedSarsa {
    /// A learner for `agent`; `params` must have been validated.
    pub fn new(params: FixedSarsaParams, agent: &LinearAgent) -> Self {
        Self { params, q_learn: QLearn::new(params.sarsa, agent), tau: params.exploration.start }
    }

    /// The parameters.
    pub fn params(&self) -> &FixedSarsaParams {
        &self.params
    }

    /// The budget rule: exactly the budget (the baseline has no batches to complete).
    pub(crate) fn budget_rule(&self) -> BudgetRule {
        BudgetRule::Exact
    }

    /// Always inside its one Sarsa phase.
    pub(crate) fn position(&self) -> Position {
        Position { in_sarsa_phase: true, just_updated: false }
    }

    /// Plays one Sarsa(λ) episode.
    pub(crate) fn play(
        &mut self,
        agent: &mut LinearAgent,
        env: &mut dyn Env,
        rng: &mut Rng,
    ) -> Result<(EpisodeStats, Phase), EpisodeError> {
        Ok((self.q_learn.episode(agent, self.tau, env, rng)?, Phase::FixedSarsa))
    }

    /// Cools the temperature.
    pub(crate) fn finish(&mut self) {
        self.tau *= self.params.exploration.cooling;
    }

    /// Starts the temperature and step-size schedules again (a new run on the current weights).
    pub(crate) fn restart(&mut self) {
        self.q_learn.restart();
        self.tau = self.params.exploration.start;
    }

    /// The state that outlives an episode.
    pub fn state(&self) -> FixedSarsaState {
        FixedSarsaState { q_learn: self.q_learn.state(), tau: self.tau }
    }

    /// Continues from `state`; fails, naming the field, if a value is out of range.
    pub fn restore(&mut self, state: &FixedSarsaState) -> Result<(), ParamError> {
        if !(state.tau.is_finite() && state.tau >= 0.0) {
            return Err(ParamError::new("tau", format!("must be finite and ≥ 0, got {}", state.tau)));
        }
        self.q_learn.restore(state.q_learn)?;
        self.tau = state.tau;
        Ok(())
    }
}

//! The direct policy-search baseline: eNAC on the joint vector (ω, θ), with the discrete
//! policy a softmax of linear preferences on the Q-function's Fourier features and no
//! Q-learning (`docs/algorithms.md` §7; bare § in this file are sections of that document).
//!
//! The joint vector is laid out `[ω_0, ω_1, ω_2, θ]` rather than ORIG's interleaved
//! `[ω_0, θ_0, ω_1, θ_1, …]`: a column permutation of Ψ, which permutes the minimum-norm
//! solution the same way, so the update is identical.

use pamdp_core::seed::Rng;
use pamdp_core::{Env, EpisodeStats, ParamError};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::{BudgetRule, Position};
use crate::enac::{BaselineFeatures, EnacBatchState, EnacParams, EnacUpdate, Gradient, apply_step};
use crate::episode::EpisodeError;
use crate::phase::Phase;
use crate::temperature::Temperature;

/// The baseline's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectEnacParams {
    /// eNAC (§5, §7).
    pub enac: EnacParams,
    /// The baseline features φ0.
    pub baseline: BaselineFeatures,
    /// The fixed softmax temperature τ of π^d and of its gradient (§7: Goal 1, Platform 0.01).
    pub temperature: f64,
    /// How the updates meet the budget.
    #[serde(default)]
    pub budget_rule: BudgetRule,
}

impl DirectEnacParams {
    /// Checks every field once.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.enac.validate().map_err(|e| e.within("algorithm.enac"))?;
        if !(self.temperature.is_finite() && self.temperature > 0.0) {
            return Err(ParamError::new(
                "algorithm.temperature",
                format!("must be finite and > 0 (the gradient divides by it), got {}", self.temperature),
            ));
        }
        Ok(())
    }
}

/// The baseline's learner state: the eNAC batch over the joint vector in progress.
#[derive(Debug, Clone)]
pub struct DirectEnac {
    params: DirectEnacParams,
    enac: EnacUpdate,
    joint: Vec<f64>,
    just_updated: bool,
}

/// What of direct eNAC outlives an episode, as saved agents record it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectEnacState {
    /// Whether the last episode completed an update.
    pub just_updated: bool,
    /// The batch in progress.
    pub batch: EnacBatchState,
}

impl DirectEnac {
    /// A learner for `agent`; `params` must have been validated.
    pub fn new(params: DirectEnacParams, agent: &LinearAgent) -> Self {
        let n = agent.omega().omega().len() + agent.policy().theta().len();
        let temperature = Temperature::constant(params.temperature);
        let enac = EnacUpdate::new(params.enac, params.baseline, Gradient::Joint, temperature, n, agent);
        Self { params, enac, joint: vec![0.0; n], just_updated: false }
    }

    /// The parameters.
    pub fn params(&self) -> &DirectEnacParams {
        &self.params
    }

    /// The budget rule of the run.
    pub(crate) fn budget_rule(&self) -> BudgetRule {
        self.params.budget_rule
    }

    /// What the budget rule needs to know.
    pub(crate) fn position(&self) -> Position {
        Position { in_sarsa_phase: false, just_updated: self.just_updated }
    }

    /// Plays the next rollout of the batch.
    pub(crate) fn play(
        &mut self,
        agent: &mut LinearAgent,
        env: &mut dyn Env,
        rng: &mut Rng,
    ) -> Result<(EpisodeStats, Phase), EpisodeError> {
        let played = self.enac.rollout(agent, env, rng)?;
        self.just_updated = false;
        Ok((played, Phase::Enac))
    }

    /// Applies the update a full batch calls for: `(ω, θ) ← (ω, θ) + β·w`.
    pub(crate) fn finish(&mut self, agent: &mut LinearAgent) -> Result<(), EpisodeError> {
        if !self.enac.is_full() {
            return Ok(());
        }
        let w = self.enac.natural_gradient().map_err(|e| EpisodeError::update("eNAC update", e))?;
        let n_omega = agent.omega().omega().len();
        self.joint[..n_omega].copy_from_slice(agent.omega().omega());
        self.joint[n_omega..].copy_from_slice(agent.policy().theta());
        apply_step(&mut self.joint, w, &self.params.enac);
        agent.omega_mut().omega_mut().copy_from_slice(&self.joint[..n_omega]);
        agent.policy_mut().theta_mut().copy_from_slice(&self.joint[n_omega..]);
        self.enac.start_batch();
        self.just_updated = true;
        Ok(())
    }

    /// Forgets the batch in progress (a new run on the current weights).
    pub(crate) fn restart(&mut self) {
        self.enac.start_batch();
        self.just_updated = false;
    }

    /// The state that outlives an episode.
    pub fn state(&self) -> DirectEnacState {
        DirectEnacState { just_updated: self.just_updated, batch: self.enac.state() }
    }

    /// Continues from `state`; fails, naming the field, if its batch does not fit.
    pub fn restore(&mut self, state: &DirectEnacState) -> Result<(), ParamError> {
        self.enac.restore(&state.batch).map_err(|e| e.within("batch"))?;
        self.just_updated = state.just_updated;
        Ok(())
    }
}

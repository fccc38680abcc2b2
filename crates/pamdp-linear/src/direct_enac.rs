//! The direct policy-search baseline: eNAC on the joint vector (ω, θ), with the discrete
//! policy a softmax of linear preferences on the Q-function's Fourier features and no
//! Q-learning (`algorithms.md` §7).
//!
//! The joint vector is laid out `[ω_0, ω_1, ω_2, θ]` rather than ORIG's interleaved
//! `[ω_0, θ_0, ω_1, θ_1, …]`: a column permutation of Ψ, which permutes the minimum-norm
//! solution the same way, so the update is identical.

use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::BudgetRule;
use crate::enac::{BaselineFeatures, EnacParams, apply_step};
use crate::episode::{Ctx, EnacBuffers, Gradient};
use crate::error::{LearnError, ParamError};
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
        self.enac.validate().map_err(|e| ParamError::new(format!("algorithm.enac.{}", e.field), e.message))?;
        if !(self.temperature.is_finite() && self.temperature > 0.0) {
            return Err(ParamError::new(
                "algorithm.temperature",
                format!("must be finite and > 0 (the gradient divides by it), got {}", self.temperature),
            ));
        }
        Ok(())
    }
}

/// The baseline's learner state: the eNAC buffers over the joint vector.
#[derive(Debug, Clone)]
pub struct DirectEnac {
    params: DirectEnacParams,
    enac: EnacBuffers,
    joint: Vec<f64>,
}

impl DirectEnac {
    /// A learner for `agent`; `params` must have been validated.
    pub fn new(params: DirectEnacParams, agent: &LinearAgent) -> Self {
        let n = agent.omega.omega().len() + agent.policy.theta().len();
        Self { params, enac: EnacBuffers::new(n, params.baseline, params.enac.rollouts, agent), joint: vec![0.0; n] }
    }

    /// The parameters.
    pub fn params(&self) -> &DirectEnacParams {
        &self.params
    }

    /// eNAC updates of (ω, θ) until the budget in `ctx` is used up.
    pub fn train(&mut self, agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<(), LearnError> {
        while self.update(agent, ctx)? && !ctx.budget.exhausted() {}
        Ok(())
    }

    fn update(&mut self, agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<bool, LearnError> {
        let temperature = Temperature::constant(self.params.temperature);
        if !self.enac.estimate(agent, temperature, Gradient::Joint, &self.params.enac, ctx)? {
            return Ok(false);
        }
        let n_omega = agent.omega.omega().len();
        self.joint[..n_omega].copy_from_slice(agent.omega.omega());
        self.joint[n_omega..].copy_from_slice(agent.policy.theta());
        apply_step(&mut self.joint, &self.enac.w, &self.params.enac);
        agent.omega.omega_mut().copy_from_slice(&self.joint[..n_omega]);
        agent.policy.theta_mut().copy_from_slice(&self.joint[n_omega..]);
        Ok(true)
    }
}

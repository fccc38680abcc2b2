//! Q-PAMDP(k) (the paper's Algorithm 1), as both reference code bases run it: fixed phase sizes
//! within an episode budget, never a convergence test (`algorithms.md` §2).
//!
//! ```text
//! INIT: N_init Sarsa(λ) episodes (θ = θ0, parameters sampled from π_θ)
//! LOOP: P-phase: N_upd eNAC updates of θ, each from N_roll fresh rollouts (ω frozen)
//!       Q-phase: N_relearn Sarsa(λ) episodes (θ frozen, ω continued, τ reset)
//! ```
//! Q-PAMDP(1) and Q-PAMDP(∞) are the same code with different schedules (presets).

use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::BudgetRule;
use crate::enac::{BaselineFeatures, EnacParams, apply_step};
use crate::episode::{Ctx, EnacBuffers, Gradient, Phase, sarsa_phase};
use crate::error::{LearnError, ParamError};
use crate::sarsa_lambda::{SarsaLambda, SarsaParams};
use crate::temperature::Temperature;

/// Phase sizes in episodes (§2 table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QPamdpSchedule {
    /// N_init: Sarsa(λ) episodes before the first P-phase.
    pub init_episodes: u64,
    /// N_upd: eNAC updates per P-phase (each from `enac.rollouts` rollouts).
    pub updates_per_cycle: u64,
    /// N_relearn: Sarsa(λ) episodes per Q-phase.
    pub relearn_episodes: u64,
}

/// The softmax temperature schedule of each phase (§4.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QPamdpExploration {
    /// The initial Sarsa(λ) phase.
    pub init: Temperature,
    /// eNAC rollouts (reset at each P-phase; τ = 0 is greedy).
    pub rollout: Temperature,
    /// Each re-learn Q-phase (reset at its start).
    pub relearn: Temperature,
}

/// Everything Q-PAMDP(k) needs besides the features and policies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QPamdpParams {
    /// Q-LEARN: Sarsa(λ) (§4).
    pub sarsa: SarsaParams,
    /// P-UPDATE: eNAC (§5).
    pub enac: EnacParams,
    /// The eNAC baseline features φ0 (§5).
    pub baseline: BaselineFeatures,
    /// The phase sizes (§2).
    pub schedule: QPamdpSchedule,
    /// The temperatures per phase (§4.6).
    pub exploration: QPamdpExploration,
    /// How the schedule meets the budget (§2 notes).
    #[serde(default)]
    pub budget_rule: BudgetRule,
}

impl QPamdpParams {
    /// Checks every field once.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.sarsa.validate("algorithm.sarsa")?;
        self.enac.validate().map_err(|e| ParamError::new(format!("algorithm.enac.{}", e.field), e.message))?;
        if self.schedule.updates_per_cycle == 0 {
            return Err(ParamError::new(
                "algorithm.schedule.updates_per_cycle",
                "must be at least 1 (without eNAC updates Q-PAMDP is fixed-parameter Sarsa)",
            ));
        }
        self.exploration.init.validate("algorithm.exploration.init")?;
        self.exploration.rollout.validate("algorithm.exploration.rollout")?;
        self.exploration.relearn.validate("algorithm.exploration.relearn")
    }

    /// The smallest budget in which one eNAC update happens: N_init + N_roll.
    pub fn min_episodes(&self) -> u64 {
        self.schedule.init_episodes + self.enac.rollouts as u64
    }
}

/// Q-PAMDP's learner state: Sarsa(λ) (α persists across phases) and the eNAC buffers.
#[derive(Debug, Clone)]
pub struct QPamdp {
    params: QPamdpParams,
    sarsa: SarsaLambda,
    sarsa_episodes: u64,
    enac: EnacBuffers,
}

impl QPamdp {
    /// A learner for `agent`; `params` must have been validated.
    pub fn new(params: QPamdpParams, agent: &LinearAgent) -> Self {
        let n_theta = agent.policy.theta().len();
        Self {
            params,
            sarsa: SarsaLambda::new(params.sarsa, agent.num_actions(), agent.basis.nu()),
            sarsa_episodes: 0,
            enac: EnacBuffers::new(n_theta, params.baseline, params.enac.rollouts, agent),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &QPamdpParams {
        &self.params
    }

    /// Runs the schedule until the budget in `ctx` is used up.
    pub fn train(&mut self, agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<(), LearnError> {
        let p = self.params;
        let exact = p.budget_rule == BudgetRule::Exact;
        let init = p.schedule.init_episodes;
        let completed = self.q_phase(agent, init, p.exploration.init, Phase::Init, ctx)?;
        if !completed && exact {
            return Ok(());
        }
        loop {
            for _ in 0..p.schedule.updates_per_cycle {
                if !self.p_update(agent, ctx)? || ctx.budget.exhausted() {
                    return Ok(());
                }
            }
            let relearn = p.schedule.relearn_episodes;
            let completed = self.q_phase(agent, relearn, p.exploration.relearn, Phase::Relearn, ctx)?;
            if !completed && exact {
                return Ok(());
            }
        }
    }

    fn q_phase(
        &mut self,
        agent: &mut LinearAgent,
        n: u64,
        temperature: Temperature,
        phase: Phase,
        ctx: &mut Ctx<'_>,
    ) -> Result<bool, LearnError> {
        sarsa_phase(agent, &mut self.sarsa, &mut self.sarsa_episodes, n, temperature, phase, ctx)
    }

    /// One eNAC update of θ from N_roll rollouts; `false` if the budget cut the batch short.
    fn p_update(&mut self, agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<bool, LearnError> {
        let p = &self.params;
        if !self.enac.estimate(agent, p.exploration.rollout, Gradient::Theta, &p.enac, ctx)? {
            return Ok(false);
        }
        apply_step(agent.policy.theta_mut(), &self.enac.w, &p.enac);
        Ok(true)
    }
}

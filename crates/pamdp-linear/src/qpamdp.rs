//! Q-PAMDP(k) (the paper's Algorithm 1), as both reference code bases run it: fixed phase sizes,
//! never a convergence test (`docs/algorithms.md` §2; bare § in this file are sections of that
//! document).
//!
//! ```text
//! INIT: N_init Sarsa(λ) episodes (θ = θ0, parameters sampled from π_θ)
//! LOOP: P-phase: N_upd eNAC updates of θ, each from N_roll fresh rollouts (ω frozen)
//!       Q-phase: N_relearn Sarsa(λ) episodes (θ frozen, ω continued, τ reset)
//! ```
//! Q-PAMDP(1) and Q-PAMDP(∞) are the same code with different schedules (presets). The loop is
//! a state machine ([`Stage`]) advanced one episode at a time, so that training can stop after
//! any episode and go on later exactly; where the run ends is the budget rule's business
//! ([`crate::budget`]).

use pamdp_core::seed::Rng;
use pamdp_core::{Env, EpisodeStats, ParamError};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::{BudgetRule, Position};
use crate::enac::{BaselineFeatures, EnacBatchState, EnacParams, EnacUpdate, Gradient, apply_step};
use crate::episode::EpisodeError;
use crate::phase::Phase;
use crate::q_learn::{QLearn, QLearnState};
use crate::sarsa_lambda::SarsaParams;
use crate::temperature::Temperature;

/// Phase sizes in episodes (§2.3).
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
    /// eNAC rollouts (reset for every eNAC update, §4.6; τ = 0 is greedy).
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
    /// The phase sizes (§2.3).
    pub schedule: QPamdpSchedule,
    /// The temperatures per phase (§4.6).
    pub exploration: QPamdpExploration,
    /// How the schedule meets the budget (§2.4).
    #[serde(default)]
    pub budget_rule: BudgetRule,
}

impl QPamdpParams {
    /// Checks every field once.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.sarsa.validate("algorithm.sarsa")?;
        self.enac.validate().map_err(|e| e.within("algorithm.enac"))?;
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

/// Where Q-PAMDP's schedule stands between two episodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "phase", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Stage {
    /// The initial Sarsa(λ) phase, `done` of N_init episodes played.
    Init {
        /// Episodes played in the phase.
        done: u64,
    },
    /// A P-phase, `updates` of N_upd eNAC updates applied (the batch in progress is apart).
    Enac {
        /// Updates applied in the phase.
        updates: u64,
    },
    /// A re-learn Q-phase, `done` of N_relearn episodes played.
    Relearn {
        /// Episodes played in the phase.
        done: u64,
    },
}

/// Q-PAMDP's learner state: Q-LEARN (α persists across phases), the eNAC batch in progress and
/// the position in the schedule.
#[derive(Debug, Clone)]
pub struct QPamdp {
    params: QPamdpParams,
    q_learn: QLearn,
    enac: EnacUpdate,
    stage: Stage,
    sarsa_tau: f64,
    just_updated: bool,
}

/// What of Q-PAMDP outlives an episode, as saved agents record it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QPamdpState {
    /// Q-LEARN's step size and episode count.
    #[serde(flatten)]
    pub q_learn: QLearnState,
    /// The position in the schedule.
    pub stage: Stage,
    /// The temperature of the next Sarsa(λ) episode of the current (or next) Q-phase.
    pub sarsa_tau: f64,
    /// Whether the last episode completed an eNAC update.
    pub just_updated: bool,
    /// The eNAC batch in progress.
    pub batch: EnacBatchState,
}

impl QPamdp {
    /// A learner for `agent`, at the start of its schedule; `params` must have been validated.
    pub fn new(params: QPamdpParams, agent: &LinearAgent) -> Self {
        let n_theta = agent.policy().theta().len();
        let enac =
            EnacUpdate::new(params.enac, params.baseline, Gradient::Theta, params.exploration.rollout, n_theta, agent);
        let mut learner = Self {
            params,
            q_learn: QLearn::new(params.sarsa, agent),
            enac,
            stage: Stage::Init { done: 0 },
            sarsa_tau: params.exploration.init.start,
            just_updated: false,
        };
        learner.settle();
        learner
    }

    /// The parameters.
    pub fn params(&self) -> &QPamdpParams {
        &self.params
    }

    /// The budget rule of the run.
    pub(crate) fn budget_rule(&self) -> BudgetRule {
        self.params.budget_rule
    }

    /// What the budget rule needs to know.
    pub(crate) fn position(&self) -> Position {
        Position {
            in_sarsa_phase: matches!(self.stage, Stage::Init { .. } | Stage::Relearn { .. }),
            just_updated: self.just_updated,
        }
    }

    /// Plays the next episode of the schedule: a Sarsa(λ) episode of the current Q-phase or a
    /// rollout of the current eNAC batch.
    pub(crate) fn play(
        &mut self,
        agent: &mut LinearAgent,
        env: &mut dyn Env,
        rng: &mut Rng,
    ) -> Result<(EpisodeStats, Phase), EpisodeError> {
        let played = match self.stage {
            Stage::Init { .. } => (self.q_learn.episode(agent, self.sarsa_tau, env, rng)?, Phase::Init),
            Stage::Relearn { .. } => (self.q_learn.episode(agent, self.sarsa_tau, env, rng)?, Phase::Relearn),
            Stage::Enac { .. } => (self.enac.rollout(agent, env, rng)?, Phase::Enac),
        };
        self.just_updated = false;
        Ok(played)
    }

    /// Completes the episode just played: cools the Q-phase's temperature, or applies the eNAC
    /// update its batch completes (θ ← θ + β·w), and moves the schedule on.
    pub(crate) fn finish(&mut self, agent: &mut LinearAgent) -> Result<(), EpisodeError> {
        let exploration = self.params.exploration;
        match &mut self.stage {
            Stage::Init { done } => {
                self.sarsa_tau *= exploration.init.cooling;
                *done += 1;
            }
            Stage::Relearn { done } => {
                self.sarsa_tau *= exploration.relearn.cooling;
                *done += 1;
            }
            Stage::Enac { updates } => {
                if self.enac.is_full() {
                    let w = self.enac.natural_gradient().map_err(|e| EpisodeError::update("eNAC update", e))?;
                    apply_step(agent.policy_mut().theta_mut(), w, &self.params.enac);
                    self.enac.start_batch();
                    self.just_updated = true;
                    *updates += 1;
                    if *updates == self.params.schedule.updates_per_cycle {
                        self.enter(Stage::Relearn { done: 0 });
                    }
                }
            }
        }
        self.settle();
        Ok(())
    }

    /// Ends the Q-phase in progress: the next episode starts a P-phase (MPDQN's budget rule).
    pub(crate) fn end_sarsa_phase(&mut self) {
        if matches!(self.stage, Stage::Init { .. } | Stage::Relearn { .. }) {
            self.enter(Stage::Enac { updates: 0 });
        }
    }

    /// Goes back to the start of the schedule (a new run on the current weights).
    pub(crate) fn restart(&mut self) {
        self.q_learn.restart();
        self.enter(Stage::Init { done: 0 });
        self.just_updated = false;
        self.settle();
    }

    /// Enters `stage` at its start: a Q-phase resets its temperature, a P-phase starts a batch.
    fn enter(&mut self, stage: Stage) {
        let exploration = self.params.exploration;
        match stage {
            Stage::Init { .. } => self.sarsa_tau = exploration.init.start,
            Stage::Relearn { .. } => self.sarsa_tau = exploration.relearn.start,
            Stage::Enac { .. } => self.enac.start_batch(),
        }
        self.stage = stage;
    }

    /// Leaves a Q-phase that has played all its episodes (or has none) for the P-phase.
    fn settle(&mut self) {
        let schedule = self.params.schedule;
        match self.stage {
            Stage::Init { done } if done >= schedule.init_episodes => self.enter(Stage::Enac { updates: 0 }),
            Stage::Relearn { done } if done >= schedule.relearn_episodes => self.enter(Stage::Enac { updates: 0 }),
            _ => {}
        }
    }

    /// The state that outlives an episode.
    pub fn state(&self) -> QPamdpState {
        QPamdpState {
            q_learn: self.q_learn.state(),
            stage: self.stage,
            sarsa_tau: self.sarsa_tau,
            just_updated: self.just_updated,
            batch: self.enac.state(),
        }
    }

    /// Continues from `state`; fails, naming the field, if it does not fit the schedule.
    pub fn restore(&mut self, state: &QPamdpState) -> Result<(), ParamError> {
        let schedule = self.params.schedule;
        let fits = match state.stage {
            Stage::Init { done } => done < schedule.init_episodes,
            Stage::Enac { updates } => updates < schedule.updates_per_cycle,
            Stage::Relearn { done } => done < schedule.relearn_episodes,
        };
        if !fits {
            return Err(ParamError::new("stage", format!("{:?} lies outside the schedule {schedule:?}", state.stage)));
        }
        if !(state.sarsa_tau.is_finite() && state.sarsa_tau >= 0.0) {
            return Err(ParamError::new("sarsa_tau", format!("must be finite and ≥ 0, got {}", state.sarsa_tau)));
        }
        self.enac.restore(&state.batch).map_err(|e| e.within("batch"))?;
        self.q_learn.restore(state.q_learn)?;
        self.stage = state.stage;
        self.sarsa_tau = state.sarsa_tau;
        self.just_updated = state.just_updated;
        Ok(())
    }
}

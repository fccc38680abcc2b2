//! Greedy evaluation: MP-DQN's protocol of judging a policy by its greedy actions on an
//! environment seeded apart from the training one (`docs/algorithms.md` §9.2).

use serde::{Deserialize, Serialize};

use crate::action::ParamAction;
use crate::env::Env;
use crate::error::EvalError;
use crate::policy::{ActMode, Policy};

/// Summary of greedy evaluation episodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EvalSummary {
    /// The number of episodes.
    pub episodes: u64,
    /// The mean undiscounted return.
    pub mean_return: f64,
    /// The fraction of episodes that ended in success (Goal: `P(goal)`).
    pub success_rate: f64,
    /// The mean number of decisions per episode.
    pub mean_decisions: f64,
}

/// `episodes` episodes of `policy`'s greedy actions on `env` (each started by `reset(None)`, so
/// the environment's stream continues). Learns nothing; the rewards of all episodes are summed in
/// order, step by step.
pub fn evaluate_greedy(policy: &mut dyn Policy, env: &mut dyn Env, episodes: u64) -> Result<EvalSummary, EvalError> {
    policy.check_env(env)?;
    let mut action = ParamAction { index: 0, params: Vec::with_capacity(env.action_space().max_param_dim()) };
    let (mut ret, mut successes, mut decisions) = (0.0, 0u64, 0u64);
    for episode in 0..episodes {
        let observe = |cause| EvalError::Observation { episode, cause };
        policy.act(env.reset(None), ActMode::Greedy, &mut action).map_err(observe)?;
        loop {
            let step = env.step(&action).map_err(|cause| EvalError::Env { episode, cause })?;
            ret += step.reward;
            decisions += 1;
            if step.done() {
                break;
            }
            policy.act(step.obs, ActMode::Greedy, &mut action).map_err(observe)?;
        }
        successes += u64::from(env.outcome().is_some_and(|o| o.success));
    }
    let n = episodes.max(1) as f64;
    Ok(EvalSummary {
        episodes,
        mean_return: ret / n,
        success_rate: successes as f64 / n,
        mean_decisions: decisions as f64 / n,
    })
}

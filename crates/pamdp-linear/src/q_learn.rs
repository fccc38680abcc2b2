//! Q-LEARN: Sarsa(λ) learning episodes with the parameter policy frozen (`docs/algorithms.md`
//! §4): parameters are still sampled from π^a_θ, and the next action is chosen in s' before the
//! update, also in a terminal s'.

use pamdp_core::seed::Rng;
use pamdp_core::{Env, EpisodeStats, ParamError, Policy};
use serde::{Deserialize, Serialize};

use crate::agent::{LinearAgent, SarsaStep};
use crate::episode::EpisodeError;
use crate::sarsa_lambda::{SarsaLambda, SarsaParams};

/// Sarsa(λ) with its count of learning episodes (the `t` of a decaying step size).
#[derive(Debug, Clone)]
pub(crate) struct QLearn {
    sarsa: SarsaLambda,
    episodes: u64,
}

/// What of Q-LEARN outlives an episode: the α in force and the episode count. (The traces are
/// zeroed at the start of every episode.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QLearnState {
    /// The step size α in force.
    pub alpha: f64,
    /// Sarsa episodes so far.
    pub episodes: u64,
}

impl QLearn {
    /// Sarsa(λ) for `agent`'s actions and features; `params` must have been validated.
    pub(crate) fn new(params: SarsaParams, agent: &LinearAgent) -> Self {
        Self { sarsa: SarsaLambda::new(params, agent.num_actions(), agent.basis().nu()), episodes: 0 }
    }

    /// One learning episode at softmax temperature τ.
    pub(crate) fn episode(
        &mut self,
        agent: &mut LinearAgent,
        tau: f64,
        env: &mut dyn Env,
        rng: &mut Rng,
    ) -> Result<EpisodeStats, EpisodeError> {
        self.sarsa.begin_episode(self.episodes);
        agent.observe(env.reset(None));
        let mut action = agent.choose(tau, rng);
        let mut stats = EpisodeStats { ret: 0.0, decisions: 0, frames: 0, truncated: false, outcome: None };
        loop {
            agent.sample_params(action, rng);
            let step = env.step(agent.action())?;
            let (reward, terminated, truncated, k) = (step.reward, step.terminated, step.truncated, step.frames);
            stats.ret += reward;
            stats.decisions += 1;
            stats.frames += u64::from(k);
            agent.observe_next(step.obs);
            let action_next = agent.choose(tau, rng);
            let sarsa_step = SarsaStep { action, reward, action_next, terminated, truncated, frames: k };
            agent.sarsa_update(&mut self.sarsa, sarsa_step).map_err(|e| EpisodeError::update("Sarsa(λ) update", e))?;
            if terminated || truncated {
                stats.truncated = truncated && !terminated;
                break;
            }
            agent.advance();
            action = action_next;
        }
        self.episodes += 1;
        stats.outcome = env.outcome();
        Ok(stats)
    }

    /// Sets the episode count back to 0 (a new run's step-size schedule); α stays.
    pub(crate) fn restart(&mut self) {
        self.episodes = 0;
    }

    /// The state that outlives an episode.
    pub(crate) fn state(&self) -> QLearnState {
        QLearnState { alpha: self.sarsa.alpha(), episodes: self.episodes }
    }

    /// Continues from `state`; fails, naming the field, if α is not finite and positive.
    pub(crate) fn restore(&mut self, state: QLearnState) -> Result<(), ParamError> {
        if !(state.alpha.is_finite() && state.alpha > 0.0) {
            return Err(ParamError::new("alpha", format!("must be finite and > 0, got {}", state.alpha)));
        }
        self.sarsa.set_alpha(state.alpha);
        self.episodes = state.episodes;
        Ok(())
    }
}

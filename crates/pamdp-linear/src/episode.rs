//! The episode loops every algorithm is built from — a Sarsa(λ) learning episode, an eNAC
//! rollout and a greedy evaluation episode — and the record each training episode leaves.

use std::mem;
use std::ops::ControlFlow;

use pamdp_core::Env;
use pamdp_core::seed::Rng;
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::Budget;
use crate::enac::{BaselineFeatures, EnacBatch, EnacParams};
use crate::error::LearnError;
use crate::sarsa_lambda::{SarsaLambda, Transition};
use crate::softmax;
use crate::temperature::Temperature;

/// Which part of an algorithm a training episode belonged to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Q-PAMDP's initial Sarsa(λ) episodes (N_init).
    Init,
    /// An eNAC rollout (Q-PAMDP's P-phase, or direct eNAC policy search).
    Enac,
    /// Q-PAMDP's re-learn Sarsa(λ) episodes (N_relearn).
    Relearn,
    /// A fixed-parameter Sarsa(λ) episode.
    Sarsa,
}

impl Phase {
    /// The phase's name in CSV files: `init`, `enac`, `relearn` or `sarsa`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Init => "init",
            Phase::Enac => "enac",
            Phase::Relearn => "relearn",
            Phase::Sarsa => "sarsa",
        }
    }
}

/// One finished training episode, as reported to the caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeRecord {
    /// The 0-based index of the training episode.
    pub episode: u64,
    /// The phase it belonged to.
    pub phase: Phase,
    /// The undiscounted return (Platform: the fraction of the level's distance covered).
    pub ret: f64,
    /// Whether it ended in the task's success (Goal: a goal; Platform: the end reached).
    pub success: bool,
    /// The number of decisions.
    pub decisions: u32,
    /// The number of simulator frames.
    pub frames: u64,
}

/// What a training loop needs besides the agent: the environment, the agent's random
/// generator, the episode budget and the caller's sink for episode records.
pub struct Ctx<'a> {
    /// The training environment (reset with `reset(None)`: its stream continues).
    pub env: &'a mut dyn Env,
    /// The agent's generator: softmax draws and Gaussian parameter noise.
    pub rng: &'a mut Rng,
    /// The episode budget and the count so far.
    pub budget: Budget,
    /// Receives every training episode, with the agent as it is after the episode (e.g. for
    /// greedy evaluations during training); [`ControlFlow::Break`] stops training there.
    pub sink: &'a mut dyn FnMut(&EpisodeRecord, &LinearAgent) -> ControlFlow<()>,
}

impl Ctx<'_> {
    fn finish(&mut self, agent: &LinearAgent, phase: Phase, ret: f64, decisions: u32, frames: u64) {
        let success = self.env.outcome().is_some_and(|o| o.success);
        let record = EpisodeRecord { episode: self.budget.used(), phase, ret, success, decisions, frames };
        let flow = (self.sink)(&record, agent);
        self.budget.count_one();
        if flow.is_break() {
            self.budget.stop();
        }
    }
}

/// The per-decision step result copied out of the environment.
struct StepOut {
    reward: f64,
    done: bool,
    frames: u32,
}

fn step(agent: &mut LinearAgent, ctx: &mut Ctx<'_>) -> Result<StepOut, LearnError> {
    let episode = ctx.budget.used();
    let s = ctx.env.step(&agent.buf.action).map_err(|cause| LearnError::Env { episode, cause })?;
    let n = agent.buf.obs_next.len();
    agent.buf.obs_next.copy_from_slice(&s.obs[..n]);
    Ok(StepOut { reward: s.reward, done: s.done(), frames: s.frames })
}

/// One Sarsa(λ) learning episode at softmax temperature τ with θ frozen (`algorithms.md` §4):
/// the next action is chosen in s' before the update, also in a terminal s'.
pub(crate) fn sarsa_episode(
    agent: &mut LinearAgent,
    sarsa: &mut SarsaLambda,
    sarsa_episode_index: u64,
    tau: f64,
    phase: Phase,
    ctx: &mut Ctx<'_>,
) -> Result<(), LearnError> {
    sarsa.begin_episode(sarsa_episode_index);
    let obs = ctx.env.reset(None);
    agent.load_obs(obs);
    agent.score_current();
    let mut a = agent.select(tau, ctx.rng);
    let (mut ret, mut decisions, mut frames) = (0.0, 0u32, 0u64);
    loop {
        agent.sample_params(a, ctx.rng);
        let out = step(agent, ctx)?;
        ret += out.reward;
        decisions += 1;
        frames += u64::from(out.frames);
        agent.score_next();
        let a_next = agent.select(tau, ctx.rng);
        let t = Transition {
            phi: &agent.buf.phi,
            action: a,
            reward: out.reward,
            phi_next: &agent.buf.phi_next,
            action_next: a_next,
            terminal: out.done,
            frames: out.frames,
        };
        let q_next = agent.buf.h[a_next];
        sarsa
            .update_with_next_value(&mut agent.omega, &t, q_next)
            .map_err(|_| LearnError::NonFinite { episode: ctx.budget.used(), what: "TD error" })?;
        if out.done {
            break;
        }
        mem::swap(&mut agent.buf.obs, &mut agent.buf.obs_next);
        mem::swap(&mut agent.buf.phi, &mut agent.buf.phi_next);
        a = a_next;
    }
    ctx.finish(agent, phase, ret, decisions, frames);
    Ok(())
}

/// What an eNAC rollout differentiates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Gradient {
    /// θ only (Q-PAMDP's P-UPDATE): `g` has θ's length.
    Theta,
    /// ω and θ jointly (direct eNAC, §7): `g = [ω-part (K·|φ|), θ-part]`, the softmax block
    /// `(1[a = b] − π^d(b|s)) φ(s) / τ` for every action b.
    Joint,
}

/// One eNAC rollout with ω frozen and no learning: accumulates `g = Σ_t ∇ log π` into `g`
/// (zeroed first), copies s0 into `s0` and returns the undiscounted return.
pub(crate) fn rollout_episode(
    agent: &mut LinearAgent,
    tau: f64,
    gradient: Gradient,
    g: &mut [f64],
    s0: &mut [f64],
    ctx: &mut Ctx<'_>,
) -> Result<f64, LearnError> {
    g.fill(0.0);
    let obs = ctx.env.reset(None);
    agent.load_obs(obs);
    s0.copy_from_slice(&agent.buf.obs[..s0.len()]);
    let omega_len = agent.omega.omega().len();
    let (mut ret, mut decisions, mut frames) = (0.0, 0u32, 0u64);
    loop {
        agent.score_current();
        let a = agent.select(tau, ctx.rng);
        agent.sample_params(a, ctx.rng);
        let theta_grad = match gradient {
            Gradient::Theta => &mut g[..],
            Gradient::Joint => {
                softmax::probabilities(&agent.buf.h, tau, &mut agent.buf.probs);
                let n = agent.buf.phi.len();
                for (b, block) in g[..omega_len].chunks_exact_mut(n).enumerate() {
                    let coef = (f64::from(u8::from(a == b)) - agent.buf.probs[b]) / tau;
                    for (gi, p) in block.iter_mut().zip(&agent.buf.phi) {
                        *gi += coef * p;
                    }
                }
                &mut g[omega_len..]
            }
        };
        agent.policy.add_grad_log(a, &agent.buf.obs, &agent.buf.action.params, theta_grad);
        let out = step(agent, ctx)?;
        ret += out.reward;
        decisions += 1;
        frames += u64::from(out.frames);
        if out.done {
            break;
        }
        mem::swap(&mut agent.buf.obs, &mut agent.buf.obs_next);
    }
    if !g.iter().all(|v| v.is_finite()) {
        return Err(LearnError::NonFinite { episode: ctx.budget.used(), what: "log-policy gradient" });
    }
    ctx.finish(agent, Phase::Enac, ret, decisions, frames);
    Ok(ret)
}

/// Summary of greedy evaluation episodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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

/// `episodes` episodes of the greedy policy (τ = 0, Σ = 0: MP-DQN's protocol, §9.2) on `env`,
/// which should be seeded apart from the training environment. Learns nothing.
pub fn evaluate_greedy(agent: &mut LinearAgent, env: &mut dyn Env, episodes: u64) -> Result<EvalSummary, LearnError> {
    agent.check_env(env)?;
    let (mut ret, mut successes, mut decisions) = (0.0, 0u64, 0u64);
    for episode in 0..episodes {
        let obs = env.reset(None);
        agent.load_obs(obs);
        loop {
            let action = agent.act_greedy_loaded();
            let s = env.step(action).map_err(|cause| LearnError::Env { episode, cause })?;
            ret += s.reward;
            decisions += 1;
            if s.done() {
                break;
            }
            let n = agent.buf.obs.len();
            agent.buf.obs.copy_from_slice(&s.obs[..n]);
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

/// Up to `n` Sarsa(λ) episodes with the temperature schedule `temperature` (reset at the start
/// of the phase, cooled after every episode). `sarsa_episodes` counts Sarsa episodes across
/// phases (the `t` of a decaying α). Returns whether the phase ran to its end with budget left.
pub(crate) fn sarsa_phase(
    agent: &mut LinearAgent,
    sarsa: &mut SarsaLambda,
    sarsa_episodes: &mut u64,
    n: u64,
    temperature: Temperature,
    phase: Phase,
    ctx: &mut Ctx<'_>,
) -> Result<bool, LearnError> {
    let mut tau = temperature.start;
    for _ in 0..n {
        if !ctx.budget.may_start() {
            return Ok(false);
        }
        sarsa_episode(agent, sarsa, *sarsa_episodes, tau, phase, ctx)?;
        *sarsa_episodes += 1;
        tau *= temperature.cooling;
        if ctx.budget.exhausted() {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The buffers of one eNAC update (§5): the batch of rollouts, one rollout's summed gradient and
/// start state, and the natural gradient `w`. Allocated once per learner.
#[derive(Debug, Clone)]
pub(crate) struct EnacBuffers {
    batch: EnacBatch,
    g: Vec<f64>,
    s0: Vec<f64>,
    pub(crate) w: Vec<f64>,
}

impl EnacBuffers {
    /// Buffers for a gradient of length `n`, with the agent's observation length for s0.
    pub(crate) fn new(n: usize, baseline: BaselineFeatures, rollouts: usize, agent: &LinearAgent) -> Self {
        Self {
            batch: EnacBatch::new(n, baseline, rollouts),
            g: vec![0.0; n],
            s0: vec![0.0; agent.buf.obs.len()],
            w: vec![0.0; n],
        }
    }

    /// Runs `params.rollouts` rollouts (τ from `temperature`, reset here and cooled after each)
    /// and solves for `w`. `Ok(false)`: the budget cut the batch short, `w` is not updated.
    pub(crate) fn estimate(
        &mut self,
        agent: &mut LinearAgent,
        temperature: Temperature,
        gradient: Gradient,
        params: &EnacParams,
        ctx: &mut Ctx<'_>,
    ) -> Result<bool, LearnError> {
        let mut tau = temperature.start;
        self.batch.clear();
        for _ in 0..params.rollouts {
            if !ctx.budget.may_start() {
                return Ok(false);
            }
            let ret = rollout_episode(agent, tau, gradient, &mut self.g, &mut self.s0, ctx)?;
            self.batch.push(&self.g, &self.s0, ret);
            tau *= temperature.cooling;
        }
        let episode = ctx.budget.used() - 1;
        self.batch
            .natural_gradient(params.rcond, &mut self.w)
            .map_err(|e| LearnError::LeastSquares { episode, message: e.to_string() })?;
        if self.w.iter().all(|v| v.is_finite()) {
            Ok(true)
        } else {
            Err(LearnError::NonFinite { episode, what: "eNAC natural gradient" })
        }
    }
}

//! [`LinearLearner`]: a preset turned into a running learner — the agent (φ, ω, θ), the
//! algorithm's schedule and its exploration generator — implementing the project's
//! [`Learner`] interface. The one place that matches an [`Algorithm`] to its implementation,
//! and the training loop that asks the budget rule before every episode.

use std::ops::ControlFlow;

use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_core::{Env, EpisodeRecord, EpisodeStats, LearnError, Learner, ParamError, Policy, TrainStop, Weights};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::budget::{BudgetRule, Decision, Position};
use crate::direct_enac::{DirectEnac, DirectEnacState};
use crate::episode::EpisodeError;
use crate::fixed_sarsa::{FixedSarsa, FixedSarsaState};
use crate::phase::Phase;
use crate::presets::{Algorithm, Preset};
use crate::qpamdp::{QPamdp, QPamdpState};

/// The schedule state of one of the paper's algorithms.
#[derive(Debug, Clone)]
enum Schedule {
    QPamdp(Box<QPamdp>),
    DirectEnac(DirectEnac),
    FixedSarsa(FixedSarsa),
}

/// One of the paper's learners, ready to train.
#[derive(Debug, Clone)]
pub struct LinearLearner {
    preset: Preset,
    agent: LinearAgent,
    schedule: Schedule,
    rng: Rng,
    episodes: u64,
}

/// A linear learner's complete state: the weights in the agent files' layout, the episode count
/// of the run, the exploration generator and the algorithm's progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearState {
    /// ω: for each discrete action, its weights on the Fourier features.
    pub omega: Vec<Vec<f64>>,
    /// θ: for each discrete action, its parameter-policy weights in the references' layout (one
    /// parameter dimension after another, the features inside).
    pub theta: Vec<Vec<f64>>,
    /// Training episodes of the current run.
    pub episodes: u64,
    /// The exploration generator (softmax draws, Gaussian parameter noise).
    pub rng: Rng,
    /// The algorithm's progress.
    pub progress: Progress,
}

/// Where an algorithm's schedule stands, tagged with the algorithm's kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Progress {
    /// Q-PAMDP(k).
    #[serde(rename = "qpamdp")]
    QPamdp(QPamdpState),
    /// Direct eNAC.
    DirectEnac(DirectEnacState),
    /// Fixed-parameter Sarsa(λ).
    FixedSarsa(FixedSarsaState),
}

impl LinearLearner {
    /// Validates `preset` and builds its agent (ω = 0, θ = θ0) and learner at the start of its
    /// schedule, exploring with a generator seeded by `seed`.
    pub fn new(preset: Preset, seed: u64) -> Result<Self, ParamError> {
        preset.validate()?;
        let agent = LinearAgent::new(preset.features.clone(), preset.policy.clone(), preset.softmax)?;
        Ok(Self::with_agent(preset, agent, rng_from_seed(seed)))
    }

    /// A learner of `preset` that starts its schedule from the weights ω and θ (one row per
    /// action, the agent files' layout), exploring with a generator seeded by `seed`.
    pub fn with_weights(preset: Preset, omega: &[Vec<f64>], theta: &[Vec<f64>], seed: u64) -> Result<Self, ParamError> {
        let mut learner = Self::new(preset, seed)?;
        learner.set_weights(omega, theta)?;
        Ok(learner)
    }

    /// A learner of `preset` continuing from `state` exactly.
    pub fn restore(preset: Preset, state: &LinearState) -> Result<Self, ParamError> {
        let mut learner = Self::new(preset, 0)?;
        learner.set_weights(&state.omega, &state.theta)?;
        learner.rng = state.rng.clone();
        learner.episodes = state.episodes;
        let mismatch = |kind: &str| {
            ParamError::new(
                "progress.kind",
                format!("`{kind}` progress does not fit a `{}` preset", learner.preset.algorithm.kind()),
            )
        };
        match (&mut learner.schedule, &state.progress) {
            (Schedule::QPamdp(s), Progress::QPamdp(p)) => s.restore(p),
            (Schedule::DirectEnac(s), Progress::DirectEnac(p)) => s.restore(p),
            (Schedule::FixedSarsa(s), Progress::FixedSarsa(p)) => s.restore(p),
            (_, Progress::QPamdp(_)) => return Err(mismatch("qpamdp")),
            (_, Progress::DirectEnac(_)) => return Err(mismatch("direct-enac")),
            (_, Progress::FixedSarsa(_)) => return Err(mismatch("fixed-sarsa")),
        }
        .map_err(|e| e.within("progress"))?;
        Ok(learner)
    }

    fn with_agent(preset: Preset, agent: LinearAgent, rng: Rng) -> Self {
        let schedule = match preset.algorithm {
            Algorithm::QPamdp(p) => Schedule::QPamdp(Box::new(QPamdp::new(p, &agent))),
            Algorithm::DirectEnac(p) => Schedule::DirectEnac(DirectEnac::new(p, &agent)),
            Algorithm::FixedSarsa(p) => Schedule::FixedSarsa(FixedSarsa::new(p, &agent)),
        };
        Self { preset, agent, schedule, rng, episodes: 0 }
    }

    /// Replaces ω and θ (one row per action); checks every row's length and finiteness.
    fn set_weights(&mut self, omega: &[Vec<f64>], theta: &[Vec<f64>]) -> Result<(), ParamError> {
        let (k, n) = (self.agent.num_actions(), self.agent.basis().len());
        check_rows("omega", omega, k, |_| n)?;
        let blocks: Vec<usize> = (0..k).map(|a| self.agent.policy().block(a).len()).collect();
        check_rows("theta", theta, k, |a| blocks[a])?;
        self.agent.omega_mut().omega_mut().copy_from_slice(&omega.concat());
        self.agent.policy_mut().set_theta(&theta.concat())
    }

    /// The preset.
    pub fn preset(&self) -> &Preset {
        &self.preset
    }

    /// The agent (φ, ω, θ).
    pub fn agent(&self) -> &LinearAgent {
        &self.agent
    }

    /// The agent, e.g. to act with it.
    pub fn agent_mut(&mut self) -> &mut LinearAgent {
        &mut self.agent
    }

    /// ω per action and θ per action, in the agent files' layout.
    pub fn weight_rows(&self) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let (agent, k) = (&self.agent, self.agent.num_actions());
        let omega = (0..k).map(|b| agent.omega().weights(b).to_vec()).collect();
        let theta = (0..k).map(|b| agent.policy().theta()[agent.policy().block(b)].to_vec()).collect();
        (omega, theta)
    }

    /// The complete state.
    pub fn linear_state(&self) -> LinearState {
        let (omega, theta) = self.weight_rows();
        let progress = match &self.schedule {
            Schedule::QPamdp(s) => Progress::QPamdp(s.state()),
            Schedule::DirectEnac(s) => Progress::DirectEnac(s.state()),
            Schedule::FixedSarsa(s) => Progress::FixedSarsa(s.state()),
        };
        LinearState { omega, theta, episodes: self.episodes, rng: self.rng.clone(), progress }
    }

    fn rule_and_position(&self) -> (BudgetRule, Position) {
        match &self.schedule {
            Schedule::QPamdp(s) => (s.budget_rule(), s.position()),
            Schedule::DirectEnac(s) => (s.budget_rule(), s.position()),
            Schedule::FixedSarsa(s) => (s.budget_rule(), s.position()),
        }
    }

    fn play(&mut self, env: &mut dyn Env) -> Result<(EpisodeStats, Phase), EpisodeError> {
        let Self { agent, schedule, rng, .. } = self;
        match schedule {
            Schedule::QPamdp(s) => s.play(agent, env, rng),
            Schedule::DirectEnac(s) => s.play(agent, env, rng),
            Schedule::FixedSarsa(s) => s.play(agent, env, rng),
        }
    }

    fn finish(&mut self) -> Result<(), EpisodeError> {
        match &mut self.schedule {
            Schedule::QPamdp(s) => s.finish(&mut self.agent),
            Schedule::DirectEnac(s) => s.finish(&mut self.agent),
            Schedule::FixedSarsa(s) => {
                s.finish();
                Ok(())
            }
        }
    }

    fn end_sarsa_phase(&mut self) {
        if let Schedule::QPamdp(s) = &mut self.schedule {
            s.end_sarsa_phase();
        }
    }
}

/// Checks `rows` has `k` rows, row `a` of length `len(a)`, all finite.
fn check_rows(name: &str, rows: &[Vec<f64>], k: usize, len: impl Fn(usize) -> usize) -> Result<(), ParamError> {
    if rows.len() != k {
        return Err(ParamError::new(name, format!("has {} rows, the agent has {k} actions", rows.len())));
    }
    for (a, row) in rows.iter().enumerate() {
        if row.len() != len(a) {
            return Err(ParamError::new(
                format!("{name}[{a}]"),
                format!("has {} weights, expected {}", row.len(), len(a)),
            ));
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(ParamError::new(format!("{name}[{a}][{j}]"), "is not finite"));
        }
    }
    Ok(())
}

impl Learner for LinearLearner {
    fn episodes(&self) -> u64 {
        self.episodes
    }

    /// Before every episode the budget rule decides ([`BudgetRule`]); the sink sees each
    /// episode's record with the policy as the episode left it, before the eNAC update that the
    /// episode's batch may complete (which is applied whatever the sink answers).
    fn train(
        &mut self,
        env: &mut dyn Env,
        budget: u64,
        sink: &mut dyn FnMut(&EpisodeRecord, &mut dyn Policy) -> ControlFlow<()>,
    ) -> Result<TrainStop, LearnError> {
        self.agent.check_env(env)?;
        loop {
            let (rule, position) = self.rule_and_position();
            match rule.decide(self.episodes, budget, position) {
                Decision::Stop => return Ok(TrainStop::Budget),
                Decision::EndSarsaPhase => self.end_sarsa_phase(),
                Decision::Continue => {}
            }
            let episode = self.episodes;
            let (played, phase) = self.play(env).map_err(|e| e.at(episode))?;
            let record = EpisodeRecord {
                episode,
                phase: phase.as_str(),
                ret: played.ret,
                success: played.outcome.is_some_and(|o| o.success),
                decisions: played.decisions,
                frames: played.frames,
            };
            let flow = sink(&record, &mut self.agent);
            self.episodes += 1;
            self.finish().map_err(|e| e.at(episode))?;
            if flow.is_break() {
                return Ok(TrainStop::Sink);
            }
        }
    }

    fn restart(&mut self) {
        self.episodes = 0;
        match &mut self.schedule {
            Schedule::QPamdp(s) => s.restart(),
            Schedule::DirectEnac(s) => s.restart(),
            Schedule::FixedSarsa(s) => s.restart(),
        }
    }

    fn reseed(&mut self, seed: u64) {
        self.rng = rng_from_seed(seed);
    }

    fn policy(&mut self) -> &mut dyn Policy {
        &mut self.agent
    }

    fn state(&self) -> Result<serde_json::Value, serde_json::Error> {
        serde_json::to_value(self.linear_state())
    }

    fn weights(&self) -> Vec<Weights> {
        let omega = self.agent.omega();
        let mut weights = vec![Weights {
            name: "omega".into(),
            shape: vec![omega.num_actions(), omega.num_features()],
            values: omega.omega().to_vec(),
        }];
        let policy = self.agent.policy();
        weights.extend((0..policy.num_actions()).map(|a| {
            let block = &policy.theta()[policy.block(a)];
            Weights { name: format!("theta[{a}]"), shape: vec![block.len()], values: block.to_vec() }
        }));
        weights
    }
}

//! A preset turned into a running learner: the one place that matches an [`Algorithm`] to its
//! implementation.

use std::ops::ControlFlow;

use pamdp_core::Env;
use pamdp_core::seed::Rng;

use crate::agent::LinearAgent;
use crate::budget::{Budget, BudgetRule};
use crate::direct_enac::DirectEnac;
use crate::episode::{Ctx, EpisodeRecord};
use crate::error::{LearnError, ParamError};
use crate::fixed_sarsa::FixedSarsa;
use crate::presets::{Algorithm, Preset};
use crate::qpamdp::QPamdp;
use crate::saved::SavedAgent;

/// The learner state of one of the paper's algorithms.
#[derive(Debug, Clone)]
pub enum Learner {
    /// Q-PAMDP(k).
    Qpamdp(Box<QPamdp>),
    /// Direct eNAC.
    DirectEnac(DirectEnac),
    /// Fixed-parameter Sarsa(λ).
    FixedSarsa(FixedSarsa),
}

/// A validated preset with its agent and learner, ready to train.
#[derive(Debug, Clone)]
pub struct Trainer {
    preset: Preset,
    agent: LinearAgent,
    learner: Learner,
}

impl Trainer {
    /// Validates `preset` and builds its agent (ω = 0, θ = θ0) and learner.
    pub fn new(preset: Preset) -> Result<Self, ParamError> {
        preset.validate()?;
        let agent = LinearAgent::new(preset.features.clone(), preset.policy.clone(), preset.softmax)?;
        Ok(Self::with_agent(preset, agent))
    }

    /// A trainer that goes on from a saved agent: its preset, with the saved ω and θ, and a
    /// fresh learner (traces, step sizes and schedule start anew).
    pub fn from_saved(saved: &SavedAgent) -> Result<Self, ParamError> {
        saved.preset.validate()?;
        Ok(Self::with_agent(saved.preset.clone(), saved.to_agent()?))
    }

    fn with_agent(preset: Preset, agent: LinearAgent) -> Self {
        let learner = match preset.algorithm {
            Algorithm::Qpamdp(p) => Learner::Qpamdp(Box::new(QPamdp::new(p, &agent))),
            Algorithm::DirectEnac(p) => Learner::DirectEnac(DirectEnac::new(p, &agent)),
            Algorithm::FixedSarsa(p) => Learner::FixedSarsa(FixedSarsa::new(p, &agent)),
        };
        Self { preset, agent, learner }
    }

    /// The preset.
    pub fn preset(&self) -> &Preset {
        &self.preset
    }

    /// The agent (φ, ω, θ).
    pub fn agent(&self) -> &LinearAgent {
        &self.agent
    }

    /// The agent, e.g. for greedy evaluation.
    pub fn agent_mut(&mut self) -> &mut LinearAgent {
        &mut self.agent
    }

    /// The learner state.
    pub fn learner(&self) -> &Learner {
        &self.learner
    }

    /// Runs the algorithm's schedule from its start for a budget of `episodes` training
    /// episodes on `env` (reset with `reset(None)`, so seed it beforehand), drawing exploration
    /// from `rng`, and hands every training episode to `sink`, with the agent as it is after
    /// that episode. Returns the number of training
    /// episodes run (more than `episodes` only under [`BudgetRule::Overshoot`]).
    ///
    /// A second call goes on from the agent's current ω and θ (and the learner's Sarsa episode
    /// count, which decaying step sizes read) with the schedule from its start.
    pub fn train(
        &mut self,
        env: &mut dyn Env,
        episodes: u64,
        rng: &mut Rng,
        sink: &mut dyn FnMut(&EpisodeRecord, &LinearAgent),
    ) -> Result<u64, LearnError> {
        self.train_until(env, episodes, rng, &mut |record, agent| {
            sink(record, agent);
            ControlFlow::Continue(())
        })
    }

    /// [`Trainer::train`], stopped early after the first episode for which `sink` returns
    /// [`ControlFlow::Break`] (an eNAC batch it cuts short updates nothing). Returns the
    /// number of training episodes run.
    pub fn train_until(
        &mut self,
        env: &mut dyn Env,
        episodes: u64,
        rng: &mut Rng,
        sink: &mut dyn FnMut(&EpisodeRecord, &LinearAgent) -> ControlFlow<()>,
    ) -> Result<u64, LearnError> {
        self.preset.validate_episodes(episodes)?;
        self.agent.check_env(env)?;
        let rule = match &self.preset.algorithm {
            Algorithm::Qpamdp(p) => p.budget_rule,
            Algorithm::DirectEnac(p) => p.budget_rule,
            Algorithm::FixedSarsa(_) => BudgetRule::Exact,
        };
        let mut ctx = Ctx { env, rng, budget: Budget::new(episodes, rule), sink };
        match &mut self.learner {
            Learner::Qpamdp(l) => l.train(&mut self.agent, &mut ctx)?,
            Learner::DirectEnac(l) => l.train(&mut self.agent, &mut ctx)?,
            Learner::FixedSarsa(l) => l.train(&mut self.agent, &mut ctx)?,
        }
        Ok(ctx.budget.used())
    }
}

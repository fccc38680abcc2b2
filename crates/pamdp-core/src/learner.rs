//! Learners: what every algorithm family implements so that experiments, training sessions,
//! saved agents, rendering and the Python bindings work for it unchanged.
//!
//! A learner owns its complete state — the weights, the step sizes, the position in its schedule
//! and its exploration generator — and trains episode by episode. [`Learner::train`] can stop
//! after any episode and a later call goes on exactly where it stopped, so training `a` episodes
//! and then `b` more gives the records of training `a + b` at once, and a learner rebuilt from
//! [`Learner::state`] continues identically.

use std::ops::ControlFlow;

use serde::Serialize;

use crate::env::Env;
use crate::error::LearnError;
use crate::policy::Policy;

/// One finished training episode, as the learner reports it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpisodeRecord {
    /// The 0-based index of the training episode in the learner's run.
    pub episode: u64,
    /// The part of the algorithm it belonged to (the family's label, e.g. `init` or `enac`).
    pub phase: &'static str,
    /// The undiscounted return (Platform: the fraction of the level's distance covered).
    #[serde(rename = "return")]
    pub ret: f64,
    /// Whether it ended in the task's success (Goal: a goal; Platform: the end reached).
    pub success: bool,
    /// The number of decisions.
    pub decisions: u32,
    /// The number of simulator frames.
    pub frames: u64,
}

/// Why [`Learner::train`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainStop {
    /// The run met its budget (as the learner's budget rule meets it).
    Budget,
    /// The sink asked to stop after an episode; training can go on from there.
    Sink,
}

/// A named array of learned weights, row-major, for inspection (e.g. `omega` of shape
/// `(actions, features)`).
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    /// The array's name.
    pub name: String,
    /// Its shape.
    pub shape: Vec<usize>,
    /// Its values, row-major.
    pub values: Vec<f64>,
}

/// A learning algorithm with its complete state.
pub trait Learner: Send + Sync {
    /// The training episodes of the current run so far: the `episode` of the next record.
    fn episodes(&self) -> u64;

    /// Trains on `env` until the run has met `budget` training episodes (counted from the start
    /// of the run, not of this call) or `sink` returns [`ControlFlow::Break`] after an episode.
    /// Every training episode is handed to `sink` with the policy as the episode left it (e.g.
    /// for greedy evaluations during training). The environment's episodes are started with
    /// `reset(None)`, so its stream continues; a later call goes on from where this one stopped.
    fn train(
        &mut self,
        env: &mut dyn Env,
        budget: u64,
        sink: &mut dyn FnMut(&EpisodeRecord, &mut dyn Policy) -> ControlFlow<()>,
    ) -> Result<TrainStop, LearnError>;

    /// Starts a new run on the learned weights: the schedule, its step-size and temperature
    /// schedules and the episode count start again; weights, learned step sizes and the
    /// generator go on.
    fn restart(&mut self);

    /// Restarts the exploration generator from `seed` (everything else stays).
    fn reseed(&mut self, seed: u64);

    /// The policy, for evaluation, rendering and prediction.
    fn policy(&mut self) -> &mut dyn Policy;

    /// The complete state (weights, step sizes, schedule position, pending updates, generator)
    /// as JSON: the family's `restore` rebuilds a learner that continues identically.
    fn state(&self) -> Result<serde_json::Value, serde_json::Error>;

    /// The learned weights by name, for inspection.
    fn weights(&self) -> Vec<Weights>;

    /// Bulk state too large for JSON (a replay memory), in the family's own versioned binary
    /// format, saved beside the agent file; `None` (the default) when [`Learner::state`] is
    /// complete on its own.
    fn sidecar(&self) -> Option<Vec<u8>> {
        None
    }
}

//! [`Session`]: one training run of any learner, as `pamdp train`, every run of an experiment and
//! every Python agent hold it — the seed tree, the training and evaluation environments, the
//! learner, greedy evaluation, and the complete state that an agent file saves.
//!
//! A session's results are a function of its preset and seed alone. Training can stop after any
//! episode (a sink, a budget) and go on, in this process or after saving and loading the session,
//! with exactly the results of training in one go: the learner, both environments' random streams
//! and the sampling generator all continue.

use std::ops::ControlFlow;
use std::path::Path;

use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_core::{
    ActMode, EpisodeRecord, EvalError, EvalSummary, LearnError, Learner, ObservationError, ParamAction, ParamError,
    Policy, TrainStop, Weights, evaluate_greedy,
};
use pamdp_domains::{BoxedEnv, EnvSpec};

use crate::agent_file::{AgentFile, AgentFileError, SavedLearner, SessionState};
use crate::preset::{AgentPreset, PresetError};
use crate::seeds::Seeds;

/// A learner with its environments and random streams.
pub struct Session {
    preset: AgentPreset,
    seeds: Seeds,
    learner: Box<dyn Learner>,
    env: BoxedEnv,
    eval_env: BoxedEnv,
    sampling: Rng,
    budget: u64,
    trained_episodes: u64,
}

/// Greedy evaluation during training: the policy as the episode left it, on the session's
/// evaluation environment. A training sink receives one with every record.
pub struct Evaluator<'a> {
    policy: &'a mut dyn Policy,
    env: &'a mut BoxedEnv,
}

impl Evaluator<'_> {
    /// `episodes` greedy episodes on the evaluation environment (its stream continues).
    pub fn evaluate(&mut self, episodes: u64) -> Result<EvalSummary, EvalError> {
        evaluate_greedy(self.policy, self.env.as_mut(), episodes)
    }
}

impl Session {
    /// A fresh session of `preset` (validated here) with the streams of `seed`: the training
    /// environment's from `derive_seed(seed, "env", 0)`, the learner's from
    /// `derive_seed(seed, "agent", 0)`, the evaluation environment's from
    /// `derive_seed(seed, "eval-env", 0)` (the [`Seeds`] tree).
    pub fn new(preset: AgentPreset, seed: u64) -> Result<Self, PresetError> {
        preset.validate()?;
        let seeds = Seeds::new(seed);
        let learner = preset.learner(seeds.agent)?;
        Ok(Self::assemble(preset, seeds, learner, 0))
    }

    fn assemble(preset: AgentPreset, seeds: Seeds, learner: Box<dyn Learner>, trained_episodes: u64) -> Self {
        let spec = preset.env();
        Self {
            env: spec.live(seeds.env),
            eval_env: spec.live(seeds.eval_env),
            sampling: rng_from_seed(seeds.sampling),
            preset,
            seeds,
            learner,
            budget: 0,
            trained_episodes,
        }
    }

    /// The session saved in the agent file `path`. A version-2 file continues exactly where it was
    /// saved, unless `seed` is given: then the learner's state is kept but every stream starts
    /// again from `seed`. A version-1 file holds only weights: its learner starts its schedule on
    /// them, with the streams of `seed` (default 0).
    pub fn load(path: &Path, seed: Option<u64>) -> Result<Self, AgentFileError> {
        let file = AgentFile::load(path)?;
        Self::from_file(file, seed).map_err(|e| AgentFileError::malformed(path, e))
    }

    /// The session an agent file holds (see [`Session::load`]).
    pub fn from_file(file: AgentFile, seed: Option<u64>) -> Result<Self, PresetError> {
        let preset = AgentPreset::from_definition(&file.preset).map_err(|e| e.within("preset"))?;
        preset.validate().map_err(|e| PresetError::from(e).within("preset"))?;
        let family = preset.family();
        let disagree = |field: &str, message: String| Err(PresetError::Malformed { field: field.to_owned(), message });
        if file.family != family.name() {
            return disagree("family", format!("is `{}`, but the preset is a {} one", file.family, family.name()));
        }
        if (file.domain, file.variant) != (preset.env().domain, preset.env().variant) {
            return disagree("domain", "the file's domain or variant differs from its preset's environment".to_owned());
        }
        match (file.learner, seed) {
            (SavedLearner::Weights(weights), seed) => {
                let seeds = Seeds::new(seed.unwrap_or(0));
                let learner = family.with_saved_weights(&file.preset, &weights, seeds.agent)?;
                Ok(Self::assemble(preset, seeds, learner, file.trained_episodes))
            }
            (SavedLearner::State { learner, .. }, Some(seed)) => {
                let mut restored = family.restore(preset.definition(), &learner, file.sidecar.as_deref())?;
                let seeds = Seeds::new(seed);
                restored.reseed(seeds.agent);
                Ok(Self::assemble(preset, seeds, restored, file.trained_episodes))
            }
            (SavedLearner::State { learner, session }, None) => {
                let restored = family.restore(preset.definition(), &learner, file.sidecar.as_deref())?;
                let mut this = Self::assemble(preset, Seeds::new(session.seed), restored, file.trained_episodes);
                this.restore_session(&session)?;
                Ok(this)
            }
        }
    }

    fn restore_session(&mut self, state: &SessionState) -> Result<(), PresetError> {
        let stream = |field: &str, e: pamdp_core::EnvError| PresetError::Malformed {
            field: format!("session.{field}"),
            message: e.to_string(),
        };
        self.env.restore_noise(&state.env).map_err(|e| stream("env", e))?;
        self.eval_env.restore_noise(&state.eval_env).map_err(|e| stream("eval_env", e))?;
        self.sampling = state.sampling.clone();
        self.budget = state.budget;
        Ok(())
    }

    /// The session as an agent file: the preset, the learner's complete state and the streams.
    pub fn to_file(&self) -> Result<AgentFile, serde_json::Error> {
        let noise =
            |env: &BoxedEnv| env.noise_state().ok_or_else(|| serde::ser::Error::custom("live noise has a state"));
        Ok(AgentFile::new(
            &self.preset,
            self.trained_episodes,
            SavedLearner::State {
                learner: self.learner.state()?,
                session: SessionState {
                    seed: self.seeds.seed,
                    budget: self.budget,
                    env: noise(&self.env)?,
                    eval_env: noise(&self.eval_env)?,
                    sampling: self.sampling.clone(),
                },
            },
        )
        .with_sidecar(self.learner.sidecar()))
    }

    /// Writes the session's agent file (atomically).
    pub fn save(&self, path: &Path) -> Result<(), AgentFileError> {
        let file = self.to_file().map_err(|e| AgentFileError::malformed(path, e))?;
        file.save(path)
    }

    /// Whether `episodes` more episodes bring the current run to the schedule's first update; if
    /// not, why (such a run is allowed: it can go on later).
    pub fn check_more_episodes(&self, episodes: u64) -> Result<(), ParamError> {
        self.preset.check_budget(self.budget.saturating_add(episodes))
    }

    /// Trains `episodes` more episodes of the current run (its budget grows by `episodes`: under a
    /// budget rule that overshoots, the run meets the grown budget as one run would), handing every
    /// episode's record to `sink`, which can stop training early. A budget may end before the
    /// schedule's first update ([`AgentPreset::check_budget`] tells); training on goes on from it.
    pub fn train(
        &mut self,
        episodes: u64,
        sink: &mut dyn FnMut(&EpisodeRecord, &mut Evaluator<'_>) -> ControlFlow<()>,
    ) -> Result<TrainStop, LearnError> {
        self.train_until(self.budget.saturating_add(episodes), sink)
    }

    /// Trains until the current run has met `budget` training episodes (counted from the run's
    /// start) or `sink` stops it. The run's budget is then `budget`, or, if the sink stopped
    /// training, the episodes trained so far (what [`Session::train`] and a saved session go on
    /// from).
    pub fn train_until(
        &mut self,
        budget: u64,
        sink: &mut dyn FnMut(&EpisodeRecord, &mut Evaluator<'_>) -> ControlFlow<()>,
    ) -> Result<TrainStop, LearnError> {
        let Self { learner, env, eval_env, trained_episodes, .. } = self;
        let stop = learner.train(env.as_mut(), budget, &mut |record, policy| {
            *trained_episodes += 1;
            sink(record, &mut Evaluator { policy, env: eval_env })
        })?;
        self.budget = match stop {
            TrainStop::Budget => budget,
            TrainStop::Sink => self.learner.episodes(),
        };
        Ok(stop)
    }

    /// Starts a new run on the learned weights: the learner's schedule and the run's budget start
    /// again (the streams go on).
    pub fn restart(&mut self) {
        self.learner.restart();
        self.budget = 0;
    }

    /// `episodes` greedy episodes on the evaluation environment (its stream continues).
    pub fn evaluate(&mut self, episodes: u64) -> Result<EvalSummary, EvalError> {
        evaluate_greedy(self.learner.policy(), self.eval_env.as_mut(), episodes)
    }

    /// The action for the observation `obs` (exactly as long as the environment's): greedy, or
    /// sampled from the session's sampling stream.
    pub fn act(&mut self, obs: &[f64], deterministic: bool, action: &mut ParamAction) -> Result<(), ObservationError> {
        let need = self.observation_dim();
        if obs.len() != need {
            return Err(ObservationError::Length { got: obs.len(), need });
        }
        let mode = if deterministic { ActMode::Greedy } else { ActMode::Sampled(&mut self.sampling) };
        self.learner.policy().act(obs, mode, action)
    }

    /// The learner's policy.
    pub fn policy(&mut self) -> &mut dyn Policy {
        self.learner.policy()
    }

    /// The preset.
    pub fn preset(&self) -> &AgentPreset {
        &self.preset
    }

    /// The environment the learner trains on.
    pub fn env_spec(&self) -> EnvSpec {
        self.preset.env()
    }

    /// The seed the streams were derived from.
    pub fn seed(&self) -> u64 {
        self.seeds.seed
    }

    /// Training episodes of the current run.
    pub fn episodes(&self) -> u64 {
        self.learner.episodes()
    }

    /// The budget the current run has met, which [`Session::train`] extends.
    pub fn budget(&self) -> u64 {
        self.budget
    }

    /// The training episodes that produced the weights, over every run (and, for a loaded agent,
    /// those recorded in its file).
    pub fn trained_episodes(&self) -> u64 {
        self.trained_episodes
    }

    /// The length of the environment's observations.
    pub fn observation_dim(&self) -> usize {
        self.env.observation_space().dim()
    }

    /// The parameter dimension of each discrete action.
    pub fn param_dims(&self) -> Vec<usize> {
        self.env.action_space().actions().iter().map(|a| a.params.dim()).collect()
    }

    /// The learned weights by name.
    pub fn weights(&self) -> Vec<Weights> {
        self.learner.weights()
    }

    /// The phase labels of the learner's records.
    pub fn phases(&self) -> &'static [&'static str] {
        self.preset.family().phases()
    }
}

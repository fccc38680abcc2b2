//! `pamdp._core.CoreAgent`: one of the paper's learners as Python sees it. The
//! stable-baselines3-style classes in `python/pamdp/agents.py` hold one.
//!
//! [`AgentCore`] is the learner itself, free of Python: a preset's [`Trainer`] with its own
//! training environment and exploration generator, seeded exactly as `pamdp train --seed S`
//! seeds them, so `CoreAgent(p, seed=S).learn(N)` runs the episodes of `pamdp train --preset p
//! --seed S --episodes N`. [`CoreAgent`] wraps it for Python: training with the GIL released,
//! a callback after every episode, Ctrl-C, numpy input and output.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use pamdp_core::seed::{Rng, derive_seed, rng_from_seed};
use pamdp_core::{Env, ParamAction};
use pamdp_linear::presets::{self, Preset};
use pamdp_linear::saved::AgentFileError;
use pamdp_linear::{EpisodeRecord, LearnError, LinearAgent, OverrideError, ParamError, SavedAgent, Trainer};

use pamdp_render::{RenderOptions, check_size, record_agent, render_episode};

use crate::errors::{agent_file_error, learn_error, render_error, value_error};
use crate::sink::{PySink, records_to_columns};

/// The most training records [`AgentCore::learn`] reserves room for up front: a huge budget
/// (stopped early by a callback or Ctrl-C) must not allocate its whole record table at once.
const MAX_RESERVED_RECORDS: u64 = 1 << 20;

/// An observation the agent cannot act on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservationError {
    /// Not as long as the environment's observations.
    #[error("the observation has {got} values, but the agent's environment's observations have {expected}")]
    Length {
        /// The observation's length.
        got: usize,
        /// The environment's observation length.
        expected: usize,
    },
    /// A NaN or infinite value.
    #[error("observation value {index} is {value}; observations must be finite")]
    NonFinite {
        /// The value's position.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// A learner with its training environment and random streams, as `pamdp train` builds them.
pub struct AgentCore {
    seed: u64,
    trainer: Trainer,
    env: Box<dyn Env + Send + Sync>,
    rng: Rng,
    predict_rng: Rng,
    trained_episodes: u64,
    observation_dim: usize,
}

impl AgentCore {
    /// A fresh agent of `preset` (validated here), seeded by `seed`.
    pub fn new(preset: Preset, seed: u64) -> Result<Self, ParamError> {
        Ok(Self::with_trainer(Trainer::new(preset)?, seed, 0))
    }

    /// The agent saved in `path`, to go on training and acting with the streams of `seed`.
    pub fn load(path: &Path, seed: u64) -> Result<Self, AgentFileError> {
        let saved = SavedAgent::load(path)?;
        let trainer = Trainer::from_saved(&saved)
            .map_err(|e| AgentFileError::Malformed { path: path.to_path_buf(), message: e.to_string() })?;
        Ok(Self::with_trainer(trainer, seed, saved.trained_episodes))
    }

    /// `pamdp train`'s streams: the environment from `derive_seed(seed, "env", 0)`, the
    /// exploration generator from `derive_seed(seed, "agent", 0)`; sampled predictions draw
    /// from `derive_seed(seed, "predict", 0)`.
    fn with_trainer(trainer: Trainer, seed: u64, trained_episodes: u64) -> Self {
        let env = trainer.preset().env.build(derive_seed(seed, "env", 0));
        let observation_dim = env.observation_space().dim();
        Self {
            seed,
            trainer,
            env,
            rng: rng_from_seed(derive_seed(seed, "agent", 0)),
            predict_rng: rng_from_seed(derive_seed(seed, "predict", 0)),
            trained_episodes,
            observation_dim,
        }
    }

    /// The seed the streams were derived from.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The resolved preset.
    pub fn preset(&self) -> &Preset {
        self.trainer.preset()
    }

    /// The learned state (φ, ω, θ).
    pub fn agent(&self) -> &LinearAgent {
        self.trainer.agent()
    }

    /// The training episodes that produced the weights, over every `learn` call (and, for a
    /// loaded agent, those recorded in its file).
    pub fn trained_episodes(&self) -> u64 {
        self.trained_episodes
    }

    /// The length of the environment's observations, which `act` takes.
    pub fn observation_dim(&self) -> usize {
        self.observation_dim
    }

    /// Trains for a budget of `episodes`, appending every episode's record to `records` (its
    /// `episode` counts within this call) and handing it to `sink`, which may stop training
    /// with [`ControlFlow::Break`]. The algorithm's schedule runs from its start on the current
    /// ω and θ, and the environment and generator streams go on from the previous call
    /// ([`Trainer::train`]). The episodes run count towards
    /// [`AgentCore::trained_episodes`] even when training fails.
    pub fn learn(
        &mut self,
        episodes: u64,
        records: &mut Vec<EpisodeRecord>,
        sink: &mut dyn FnMut(&EpisodeRecord) -> ControlFlow<()>,
    ) -> Result<(), LearnError> {
        let before = records.len();
        records.reserve(usize::try_from(episodes.min(MAX_RESERVED_RECORDS)).unwrap_or(0) + 64);
        let result = self.trainer.train_until(self.env.as_mut(), episodes, &mut self.rng, &mut |record, _| {
            records.push(*record);
            sink(record)
        });
        self.trained_episodes += (records.len() - before) as u64;
        result.map(|_| ())
    }

    /// The action for `obs`: the greedy one (τ = 0, mean parameters) if `deterministic`, else
    /// one sampled at τ = 1 from the prediction generator.
    pub fn act(&mut self, obs: &[f64], deterministic: bool) -> Result<&ParamAction, ObservationError> {
        self.check_observation(obs)?;
        let agent = self.trainer.agent_mut();
        Ok(if deterministic { agent.act_greedy(obs) } else { agent.act(obs, 1.0, &mut self.predict_rng) })
    }

    fn check_observation(&self, obs: &[f64]) -> Result<(), ObservationError> {
        if obs.len() != self.observation_dim {
            return Err(ObservationError::Length { got: obs.len(), expected: self.observation_dim });
        }
        match obs.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(ObservationError::NonFinite { index, value: obs[index] }),
            None => Ok(()),
        }
    }

    /// Writes the agent file (preset, ω, θ, trained episodes).
    pub fn save(&self, path: &Path) -> Result<(), AgentFileError> {
        SavedAgent::from_agent(self.preset(), self.agent(), self.trained_episodes).save(path)
    }

    /// The number of parameters of each discrete action.
    pub fn param_dims(&self) -> Vec<usize> {
        let policy = self.agent().policy();
        (0..policy.num_actions()).map(|a| policy.param_dim(a)).collect()
    }
}

/// The built-in preset `name` with `overrides_json` (a JSON object of preset fields) merged in.
pub fn resolve_preset(name: &str, overrides_json: Option<&str>) -> PyResult<Preset> {
    let preset = presets::by_name(name).map_err(value_error)?;
    let Some(text) = overrides_json else { return Ok(preset) };
    let patch: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| PyValueError::new_err(format!("the overrides are not valid JSON: {e}")))?;
    pamdp_linear::apply_overrides(&preset, &patch).map_err(override_error)
}

fn override_error(err: OverrideError) -> PyErr {
    if err.key.is_empty() {
        PyValueError::new_err(format!("invalid overrides: {}", err.message))
    } else {
        PyValueError::new_err(format!("invalid override {err}"))
    }
}

/// One of the paper's learners (no stable-baselines3 API: see `pamdp.agents`).
#[pyclass(module = "pamdp._core")]
pub struct CoreAgent {
    core: AgentCore,
}

#[pymethods]
impl CoreAgent {
    /// The built-in `preset` with `overrides_json` merged in, seeded by `seed` as
    /// `pamdp train --seed` seeds a run.
    #[new]
    #[pyo3(signature = (preset, seed = 0, overrides_json = None))]
    fn new(preset: &str, seed: u64, overrides_json: Option<&str>) -> PyResult<Self> {
        let preset = resolve_preset(preset, overrides_json)?;
        AgentCore::new(preset, seed).map(|core| Self { core }).map_err(value_error)
    }

    /// Trains for a budget of `episodes` with the GIL released and returns the episodes' record
    /// columns: `episode`, `phase` (a numpy array of str), `return`, `success`, `decisions`,
    /// `frames`. `callback(record)` runs after every episode; returning `False` stops
    /// training, an exception stops it and is raised here.
    #[pyo3(signature = (episodes, callback = None))]
    fn learn<'py>(
        &mut self,
        py: Python<'py>,
        episodes: u64,
        callback: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some(callback) = &callback
            && !callback.bind(py).is_callable()
        {
            return Err(PyTypeError::new_err("callback must be callable: callback(record: dict) -> bool | None"));
        }
        let first_episode = self.core.trained_episodes();
        let mut sink = PySink::new(callback, first_episode);
        let mut records = Vec::new();
        let core = &mut self.core;
        let result = py.detach(|| core.learn(episodes, &mut records, &mut |record| sink.after_episode(record)));
        sink.finish()?;
        result.map_err(learn_error)?;
        records_to_columns(py, &records, first_episode)
    }

    /// The action for one observation `(obs_dim,)` as `(index, params)`, or for a batch
    /// `(n, obs_dim)` as `(indices (n,), params (n, max_param_dim) zero-padded)`: greedy if
    /// `deterministic`, else sampled at τ = 1.
    #[pyo3(signature = (obs, deterministic = true))]
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
        deterministic: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let obs: PyArrayLikeDyn<'py, f64, AllowTypeChange> = obs.extract()?;
        let view = obs.as_array();
        match view.ndim() {
            1 => {
                let values: Vec<f64> = view.iter().copied().collect();
                let action = self.core.act(&values, deterministic).map_err(value_error)?;
                let params = PyArray1::from_slice(py, &action.params);
                Ok((action.index.into_pyobject(py)?.into_any(), params.into_any()))
            }
            2 => self.predict_batch(py, &view, deterministic),
            n => Err(PyValueError::new_err(format!(
                "an observation is 1-D (obs_dim,) or a 2-D batch (n, obs_dim), got {n} dimensions"
            ))),
        }
    }

    /// Draws one episode of the agent on its preset's environment, live noise seeded by `seed`,
    /// into `out_dir` as `pamdp render --agent` does: `episode.png`, `episode.svg`,
    /// `episode.gif` (every simulator frame) and `trajectory.csv`. Greedy if `deterministic`,
    /// else sampled at τ = 1. Returns the four paths and the episode's `decisions`, `frames`,
    /// `outcome` and `return`.
    #[pyo3(signature = (out_dir, seed = 0, deterministic = true, size = None))]
    fn render_episode<'py>(
        &self,
        py: Python<'py>,
        out_dir: PathBuf,
        seed: u64,
        deterministic: bool,
        size: Option<(u32, u32)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some((width, height)) = size {
            check_size(width, height).map_err(render_error)?;
        }
        let mut agent = self.core.agent().clone();
        let spec = self.core.preset().env;
        let options = RenderOptions { frame_size: size, ..RenderOptions::default() };
        let (trajectory, files) = py
            .detach(|| {
                let trajectory = record_agent(&mut agent, &spec, seed, !deterministic)?;
                let files = render_episode(&trajectory, &out_dir, &options)?;
                Ok((trajectory, files))
            })
            .map_err(render_error)?;
        let dict = PyDict::new(py);
        for (key, path) in ["png", "svg", "gif", "csv"].into_iter().zip(files.all()) {
            dict.set_item(key, path.display().to_string())?;
        }
        dict.set_item("decisions", trajectory.decisions.len())?;
        dict.set_item("frames", trajectory.frame_count())?;
        dict.set_item("outcome", trajectory.outcome.clone())?;
        dict.set_item("return", trajectory.total_return())?;
        Ok(dict)
    }

    /// Writes the agent file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.core.save(&path).map_err(agent_file_error)
    }

    /// The agent saved in `path`, to go on training and acting with the streams of `seed`.
    #[staticmethod]
    #[pyo3(signature = (path, seed = 0))]
    fn load(path: PathBuf, seed: u64) -> PyResult<Self> {
        AgentCore::load(&path, seed).map(|core| Self { core }).map_err(agent_file_error)
    }

    /// The preset's name.
    #[getter]
    fn preset_name(&self) -> String {
        self.core.preset().name.clone()
    }

    /// The complete resolved preset (overrides included) as JSON text.
    #[getter]
    fn preset_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(self.core.preset()).map_err(value_error)
    }

    /// The algorithm: `"qpamdp"`, `"direct-enac"` or `"fixed-sarsa"`.
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.core.preset().algorithm.kind()
    }

    /// The domain's name.
    #[getter]
    fn domain(&self) -> &'static str {
        self.core.preset().env.domain.as_str()
    }

    /// The variant's name.
    #[getter]
    fn variant(&self) -> &'static str {
        self.core.preset().env.variant.as_str()
    }

    /// The seed the agent's streams were derived from.
    #[getter]
    fn seed(&self) -> u64 {
        self.core.seed()
    }

    /// The training episodes that produced the weights.
    #[getter]
    fn trained_episodes(&self) -> u64 {
        self.core.trained_episodes()
    }

    /// The length of the observations `predict` takes.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.core.observation_dim()
    }

    /// The number of discrete actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.core.agent().num_actions()
    }

    /// The number of parameters of each discrete action.
    #[getter]
    fn param_dims(&self) -> Vec<usize> {
        self.core.param_dims()
    }

    /// A copy of ω, shape `(num_actions, num_features)`.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let omega = self.core.agent().omega();
        let flat = PyArray1::from_slice(py, omega.omega());
        Ok(flat.reshape([omega.num_actions(), omega.num_features()])?.into_any())
    }

    /// A copy of θ: one 1-D array per discrete action, in the agent file's layout (one
    /// parameter dimension after another, the features inside).
    #[getter]
    fn theta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let policy = self.core.agent().policy();
        let blocks = (0..policy.num_actions()).map(|a| PyArray1::from_slice(py, &policy.theta()[policy.block(a)]));
        PyList::new(py, blocks)
    }

    /// The preset, seed and trained episodes.
    fn __repr__(&self) -> String {
        format!(
            "CoreAgent(preset={:?}, seed={}, trained_episodes={})",
            self.core.preset().name,
            self.core.seed(),
            self.core.trained_episodes()
        )
    }
}

impl CoreAgent {
    /// Actions for the rows of a 2-D batch of observations.
    fn predict_batch<'py>(
        &mut self,
        py: Python<'py>,
        obs: &numpy::ndarray::ArrayViewD<'_, f64>,
        deterministic: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (rows, columns) = (obs.shape()[0], obs.shape()[1]);
        let expected = self.core.observation_dim();
        if columns != expected {
            return Err(PyValueError::new_err(format!(
                "the observations have {columns} columns, but the agent's environment's observations have {expected} \
                 values"
            )));
        }
        let width = self.core.param_dims().into_iter().max().unwrap_or(0);
        let mut indices = Vec::with_capacity(rows);
        let mut params = vec![0.0; rows * width];
        let mut values = vec![0.0; columns];
        for (row, observation) in obs.outer_iter().enumerate() {
            values.iter_mut().zip(observation.iter()).for_each(|(v, o)| *v = *o);
            let action = self
                .core
                .act(&values, deterministic)
                .map_err(|e| PyValueError::new_err(format!("observation row {row}: {e}")))?;
            indices.push(i64::try_from(action.index).unwrap_or(i64::MAX));
            params[row * width..][..action.params.len()].copy_from_slice(&action.params);
        }
        let params = PyArray1::from_vec(py, params).reshape([rows, width])?;
        Ok((PyArray1::from_vec(py, indices).into_any(), params.into_any()))
    }
}

#[cfg(test)]
mod tests {
    use pamdp_linear::Phase;

    use super::*;

    /// `pamdp train --preset <preset> --seed <seed> --episodes <episodes>`'s records, as its
    /// `run` computes them.
    fn cli_records(preset: &Preset, seed: u64, budgets: &[u64]) -> Vec<Vec<EpisodeRecord>> {
        let mut trainer = Trainer::new(preset.clone()).unwrap();
        let mut env = preset.env.build(derive_seed(seed, "env", 0));
        let mut rng = rng_from_seed(derive_seed(seed, "agent", 0));
        budgets
            .iter()
            .map(|&episodes| {
                let mut records = Vec::new();
                trainer.train(env.as_mut(), episodes, &mut rng, &mut |r, _| records.push(*r)).unwrap();
                records
            })
            .collect()
    }

    fn core_records(core: &mut AgentCore, episodes: u64) -> Vec<EpisodeRecord> {
        let mut records = Vec::new();
        core.learn(episodes, &mut records, &mut |_| ControlFlow::Continue(())).unwrap();
        records
    }

    /// A built-in preset with a shorter schedule, so that a test budget reaches every phase.
    fn short(name: &str) -> Preset {
        let patch = match name {
            n if n.contains("qpamdp") => {
                serde_json::json!({"algorithm": {"schedule": {"init_episodes": 60, "updates_per_cycle": 2, "relearn_episodes": 20}}})
            }
            _ => serde_json::json!({}),
        };
        pamdp_linear::apply_overrides(&presets::by_name(name).unwrap(), &patch).unwrap()
    }

    #[test]
    fn learning_runs_the_episodes_of_pamdp_train_with_the_same_seed() {
        for (name, episodes) in [
            ("goal-qpamdp1-orig", 250),
            ("platform-qpamdp-mpdqn", 200),
            ("goal-enac-orig", 120),
            ("platform-fixed-sarsa-orig", 300),
        ] {
            let preset = short(name);
            let mut core = AgentCore::new(preset.clone(), 7).unwrap();
            let records = core_records(&mut core, episodes);
            assert_eq!(records, cli_records(&preset, 7, &[episodes])[0], "{name}");
            assert_eq!(core.trained_episodes(), records.len() as u64);
            assert!(records.len() as u64 >= episodes);
            let last_phase = if name.contains("qpamdp") { Phase::Relearn } else { records[0].phase };
            assert!(records.iter().any(|r| r.phase == last_phase), "{name}: the budget reaches every phase");
        }
    }

    #[test]
    fn a_second_learn_call_continues_the_streams_and_the_agent() {
        let preset = short("platform-qpamdp1-orig");
        let mut core = AgentCore::new(preset.clone(), 3).unwrap();
        let calls = [core_records(&mut core, 150), core_records(&mut core, 130)];
        assert_eq!(calls.to_vec(), cli_records(&preset, 3, &[150, 130]));
        assert_eq!(core.trained_episodes(), 280);
        let other_seed = core_records(&mut AgentCore::new(preset, 4).unwrap(), 150);
        assert_ne!(other_seed, calls[0]);
    }

    #[test]
    fn the_sink_stops_training_and_the_episodes_run_still_count() {
        let mut core = AgentCore::new(short("goal-fixed-sarsa-orig"), 0).unwrap();
        let mut records = Vec::new();
        core.learn(1000, &mut records, &mut |r| {
            if r.episode == 9 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        })
        .unwrap();
        assert_eq!((records.len(), core.trained_episodes()), (10, 10));
    }

    #[test]
    fn a_budget_too_small_for_the_schedule_is_a_parameter_error() {
        let mut core = AgentCore::new(presets::by_name("goal-qpamdp1-orig").unwrap(), 0).unwrap();
        let err = core.learn(2049, &mut Vec::new(), &mut |_| ControlFlow::Continue(())).unwrap_err();
        assert!(matches!(err, LearnError::Param(ref e) if e.field == "episodes"), "{err}");
        assert_eq!(core.trained_episodes(), 0);
    }

    #[test]
    fn observations_of_the_wrong_length_or_not_finite_are_refused() {
        let mut core = AgentCore::new(presets::by_name("platform-qpamdp-mpdqn").unwrap(), 0).unwrap();
        assert_eq!(core.observation_dim(), 9);
        assert_eq!(core.act(&[0.5; 4], true).unwrap_err(), ObservationError::Length { got: 4, expected: 9 });
        let mut obs = [0.5; 9];
        obs[2] = f64::NAN;
        assert!(matches!(core.act(&obs, false), Err(ObservationError::NonFinite { index: 2, .. })));
        obs[2] = 0.5;
        let greedy = core.act(&obs, true).unwrap();
        assert_eq!((greedy.index, greedy.params.as_slice()), (0, &[3.0][..]), "ω = 0: action 0 with θ0's bias");
    }

    #[test]
    fn sampled_actions_repeat_for_a_seed() {
        let draws = |seed| {
            let mut core = AgentCore::new(presets::by_name("goal-qpamdp-mpdqn").unwrap(), seed).unwrap();
            let obs = core.env.reset(None).to_vec();
            (0..20).map(|_| core.act(&obs, false).unwrap().clone()).collect::<Vec<_>>()
        };
        assert_eq!(draws(1), draws(1));
        assert_ne!(draws(1), draws(2));
    }

    #[test]
    fn a_saved_agent_loads_with_its_weights_and_trained_episodes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("agent.json");
        let mut core = AgentCore::new(short("goal-qpamdp1-orig"), 5).unwrap();
        core_records(&mut core, 200);
        core.save(&path).unwrap();
        let mut loaded = AgentCore::load(&path, 5).unwrap();
        assert_eq!(loaded.trained_episodes(), core.trained_episodes());
        assert_eq!(loaded.preset(), core.preset());
        assert_eq!(loaded.agent().omega().omega(), core.agent().omega().omega());
        assert_eq!(loaded.agent().policy().theta(), core.agent().policy().theta());
        let obs = core.env.reset(None).to_vec();
        assert_eq!(loaded.act(&obs, true).unwrap(), core.act(&obs, true).unwrap());
        assert_eq!(core_records(&mut loaded, 200).len(), 200, "a loaded agent trains on");
    }

    #[test]
    fn a_missing_or_corrupt_agent_file_is_an_agent_file_error() {
        let dir = tempfile::tempdir().unwrap();
        let missing = AgentCore::load(&dir.path().join("none.json"), 0).err().unwrap();
        assert!(matches!(missing, AgentFileError::Io { .. }), "{missing}");
        let corrupt = dir.path().join("corrupt.json");
        std::fs::write(&corrupt, "{\"format\": \"pamdp-agent\", \"format_version\": 1").unwrap();
        assert!(matches!(AgentCore::load(&corrupt, 0), Err(AgentFileError::Malformed { .. })));
    }

    #[test]
    fn overrides_change_the_preset() {
        let preset =
            resolve_preset("goal-fixed-sarsa-orig", Some(r#"{"algorithm": {"sarsa": {"lambda": 0.5}}}"#)).unwrap();
        let pamdp_linear::Algorithm::FixedSarsa(p) = preset.algorithm else { unreachable!() };
        assert_eq!(p.sarsa.lambda, 0.5);
        assert_eq!(resolve_preset("goal-enac-orig", None).unwrap(), presets::by_name("goal-enac-orig").unwrap());
    }
}

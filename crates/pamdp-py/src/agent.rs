//! `pamdp._core.CoreAgent`: a training [`Session`] as Python sees it. The stable-baselines3-style
//! classes in `python/pamdp/agents.py` hold one.
//!
//! `CoreAgent(p, seed=S).learn(N)` runs the episodes of `pamdp train --preset p --seed S
//! --episodes N` (the same session); training runs with the GIL released, with a callback after
//! every episode, a progress line, Ctrl-C, and numpy input and output.

use std::path::PathBuf;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use pamdp_agents::{AgentPreset, Session, registry};
use pamdp_core::{EpisodeRecord, ObservationError, ParamAction, Weights, check_observation};
use pamdp_render::{RenderOptions, check_size, record_policy, render_episode};

use crate::actions::{NotReal, real_array};
use crate::core_env::env_spec;
use crate::env_agent::is_env_agent_file;
use crate::errors::{agent_file_error, chain, eval_error, learn_error, preset_error, render_error, value_error};
use crate::sink::{PySink, records_to_columns};

/// The most training records `learn` reserves room for up front: a huge budget (stopped early by
/// a callback or Ctrl-C) must not allocate its whole record table at once.
const MAX_RESERVED_RECORDS: u64 = 1 << 20;

/// The built-in preset `name` with `overrides_json` (a JSON object of preset fields) merged in.
pub fn resolve_preset(name: &str, overrides_json: Option<&str>) -> PyResult<AgentPreset> {
    let preset = AgentPreset::builtin(name).map_err(preset_error)?;
    let Some(text) = overrides_json else { return Ok(preset) };
    let patch: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| PyValueError::new_err(format!("the overrides are not valid JSON: {e}")))?;
    preset.with_overrides(&patch).map_err(|err| {
        if err.key.is_empty() {
            PyValueError::new_err(format!("invalid overrides: {}", err.message))
        } else {
            PyValueError::new_err(format!("invalid override {err}"))
        }
    })
}

/// Every built-in preset, in `pamdp presets` order, as a dict: `name`, `description`,
/// `family`, `algorithm`, `domain`, `variant`, `n_actuators` (Hard Move's, else `None`),
/// `episodes` (its default budget) and `min_episodes` (the shortest run that reaches the
/// algorithm's first update).
#[pyfunction]
pub fn presets(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    registry::preset_names()
        .map(|name| {
            let preset = AgentPreset::builtin(name).map_err(preset_error)?;
            let env = preset.env();
            let dict = PyDict::new(py);
            dict.set_item("name", preset.name())?;
            dict.set_item("description", preset.description())?;
            dict.set_item("family", preset.family().name())?;
            dict.set_item("algorithm", preset.algorithm())?;
            dict.set_item("domain", env.domain.as_str())?;
            dict.set_item("variant", env.variant.as_str())?;
            dict.set_item("n_actuators", env.n_actuators)?;
            dict.set_item("episodes", preset.episodes())?;
            dict.set_item("min_episodes", preset.min_episodes())?;
            Ok(dict)
        })
        .collect()
}

/// A learner with its environments and streams (no stable-baselines3 API: see `pamdp.agents`).
#[pyclass(module = "pamdp._core")]
pub struct CoreAgent {
    session: Session,
    /// The last observation `predict` read, as float64 (reused).
    obs: Vec<f64>,
    action: ParamAction,
}

impl CoreAgent {
    fn of(session: Session) -> Self {
        Self { session, obs: Vec::new(), action: ParamAction::default() }
    }
}

#[pymethods]
impl CoreAgent {
    /// The built-in `preset` with `overrides_json` merged in, seeded by `seed` as
    /// `pamdp train --seed` seeds a run.
    #[new]
    #[pyo3(signature = (preset, seed = 0, overrides_json = None))]
    fn new(preset: &str, seed: u64, overrides_json: Option<&str>) -> PyResult<Self> {
        let preset = resolve_preset(preset, overrides_json)?;
        Session::new(preset, seed).map(Self::of).map_err(preset_error)
    }

    /// The name of the built-in preset of `algorithm` on `domain` in `variant` with
    /// `n_actuators` (Hard Move only, as `CoreEnv` takes them); `schedule` picks Q-PAMDP's `"1"`
    /// or `"inf"`, or PA-DDPG's `"fixed"`.
    #[staticmethod]
    #[pyo3(signature = (algorithm, domain, variant, schedule = None, n_actuators = None))]
    fn preset_for(
        algorithm: &str,
        domain: &str,
        variant: &str,
        schedule: Option<&str>,
        n_actuators: Option<i64>,
    ) -> PyResult<&'static str> {
        let spec = env_spec(domain, variant, n_actuators)?;
        registry::preset_for(algorithm, &spec, schedule).map_err(value_error)
    }

    /// Trains `episodes` episodes with the GIL released and returns their record columns:
    /// `episode`, `phase` (a numpy array of str), `return`, `success`, `decisions`, `frames`.
    /// A run that ends before the algorithm's first update gets a `UserWarning`.
    /// With `reset`, a new run starts on the current weights (schedule and episode count from
    /// the start); without, the current run goes on as if trained in one call. `callback(record)`
    /// runs after every episode: returning `False` stops training, an exception stops it and is
    /// raised here. `progress` shows a progress line on standard error.
    #[pyo3(signature = (episodes, callback = None, reset = true, progress = false))]
    fn learn<'py>(
        &mut self,
        py: Python<'py>,
        episodes: u64,
        callback: Option<Py<PyAny>>,
        reset: bool,
        progress: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some(callback) = &callback
            && !callback.bind(py).is_callable()
        {
            return Err(PyTypeError::new_err("callback must be callable: callback(record: dict) -> bool | None"));
        }
        if reset {
            self.session.restart();
        }
        if let Err(short) = self.session.check_more_episodes(episodes) {
            let message = format!("{}; learn(…, reset_num_timesteps=False) continues the run", short.message);
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &std::ffi::CString::new(message)?, 1)?;
        }
        let mut sink = PySink::new(callback, progress, episodes);
        let mut records: Vec<EpisodeRecord> =
            Vec::with_capacity(usize::try_from(episodes.min(MAX_RESERVED_RECORDS)).unwrap_or(0) + 64);
        let session = &mut self.session;
        let result = py.detach(|| {
            session.train(episodes, &mut |record, _| {
                records.push(*record);
                sink.after_episode(record)
            })
        });
        sink.finish()?;
        result.map_err(learn_error)?;
        records_to_columns(py, &records, self.session.phases())
    }

    /// The action for one observation `(obs_dim,)` as `(index, params)`, or for a batch
    /// `(n, obs_dim)` as `(indices (n,), params (n, max_param_dim) zero-padded)`: greedy if
    /// `deterministic`, else sampled from the agent's sampling stream.
    #[pyo3(signature = (obs, deterministic = true))]
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
        deterministic: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let Self { session, obs: buffer, action } = self;
        let need = session.observation_dim();
        let width = session.param_dims().into_iter().max().unwrap_or(0);
        predict_observations(py, obs, need, width, buffer, action, &mut |values, action| {
            session.act(values, deterministic, action)
        })
    }

    /// `episodes` episodes of the greedy policy on the agent's evaluation environment (its stream
    /// goes on); returns `episodes`, `mean_return`, `success_rate` and `mean_decisions`.
    fn evaluate<'py>(&mut self, py: Python<'py>, episodes: u64) -> PyResult<Bound<'py, PyDict>> {
        let session = &mut self.session;
        let summary = py.detach(|| session.evaluate(episodes)).map_err(eval_error)?;
        let dict = PyDict::new(py);
        dict.set_item("episodes", summary.episodes)?;
        dict.set_item("mean_return", summary.mean_return)?;
        dict.set_item("success_rate", summary.success_rate)?;
        dict.set_item("mean_decisions", summary.mean_decisions)?;
        Ok(dict)
    }

    /// Draws one episode of the agent on its preset's environment, live noise seeded by `seed`,
    /// into `out_dir` as `pamdp render --agent` does: `episode.png`, `episode.svg`,
    /// `episode.gif` (every simulator frame) and `trajectory.csv`. Greedy if `deterministic`,
    /// else sampled. Returns the four paths and the episode's `decisions`, `frames`, `outcome` and
    /// `return`.
    #[pyo3(signature = (out_dir, seed = 0, deterministic = true, size = None))]
    fn render_episode<'py>(
        &mut self,
        py: Python<'py>,
        out_dir: PathBuf,
        seed: u64,
        deterministic: bool,
        size: Option<(u32, u32)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if let Some((width, height)) = size {
            check_size(width, height).map_err(render_error)?;
        }
        let options = RenderOptions { frame_size: size, ..RenderOptions::default() };
        let session = &mut self.session;
        let (trajectory, files) = py
            .detach(|| {
                let spec = session.env_spec();
                let trajectory = record_policy(session.policy(), spec, seed, !deterministic)?;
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

    /// Writes the agent file: the preset, the learner's complete state and the streams.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.session.save(&path).map_err(agent_file_error)
    }

    /// The agent saved in `path`: exactly where it was saved, or with every stream started again
    /// from `seed` if given (a version-1 file, which holds only weights, starts from `seed` or 0).
    #[staticmethod]
    #[pyo3(signature = (path, seed = None))]
    fn load(path: PathBuf, seed: Option<u64>) -> PyResult<Self> {
        Session::load(&path, seed).map(Self::of).map_err(|err| {
            if is_env_agent_file(&path) {
                PyValueError::new_err(format!(
                    "{} holds an agent of an environment of your own: load it with the environment, \
                     load(path, env=env)",
                    path.display()
                ))
            } else {
                agent_file_error(err)
            }
        })
    }

    /// The preset's name.
    #[getter]
    fn preset_name(&self) -> String {
        self.session.preset().name().to_owned()
    }

    /// The complete resolved preset (overrides included) as JSON text.
    #[getter]
    fn preset_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(self.session.preset()).map_err(|e| PyValueError::new_err(chain(&e)))
    }

    /// The algorithm: `"qpamdp"`, `"direct-enac"` or `"fixed-sarsa"`.
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.session.preset().algorithm()
    }

    /// The learner family, e.g. `"linear"`.
    #[getter]
    fn family(&self) -> &'static str {
        self.session.preset().family().name()
    }

    /// The domain's name.
    #[getter]
    fn domain(&self) -> &'static str {
        self.session.env_spec().domain.as_str()
    }

    /// The variant's name.
    #[getter]
    fn variant(&self) -> &'static str {
        self.session.env_spec().variant.as_str()
    }

    /// Hard Move's number of actuators (`None` for the other domains).
    #[getter]
    fn n_actuators(&self) -> Option<u32> {
        self.session.env_spec().n_actuators
    }

    /// The seed the agent's streams were derived from.
    #[getter]
    fn seed(&self) -> u64 {
        self.session.seed()
    }

    /// The training episodes that produced the weights, over every run.
    #[getter]
    fn trained_episodes(&self) -> u64 {
        self.session.trained_episodes()
    }

    /// The training episodes of the current run.
    #[getter]
    fn episodes(&self) -> u64 {
        self.session.episodes()
    }

    /// The length of the observations `predict` takes.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.session.observation_dim()
    }

    /// The number of discrete actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.session.param_dims().len()
    }

    /// The number of parameters of each discrete action.
    #[getter]
    fn param_dims(&self) -> Vec<usize> {
        self.session.param_dims()
    }

    /// Copies of the learned weights by name (linear agents: `omega`, shape `(num_actions,
    /// num_features)`, and `theta[a]`, one 1-D array per action).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        weights_dict(py, self.session.weights())
    }

    /// The preset, seed and trained episodes.
    fn __repr__(&self) -> String {
        format!(
            "CoreAgent(preset={:?}, seed={}, trained_episodes={})",
            self.session.preset().name(),
            self.session.seed(),
            self.session.trained_episodes()
        )
    }
}

/// Chooses the action for one observation (for [`predict_observations`]).
pub type ActFn<'a> = dyn FnMut(&[f64], &mut ParamAction) -> Result<(), ObservationError> + 'a;

/// What `predict` computes for `obs`, one observation `(need,)` or a 2-D batch `(n, need)`,
/// with `act(values, action)` choosing one action: `(index, params)` or `(indices (n,), params
/// (n, width) zero-padded)`. `buffer` and `action` are reused.
pub fn predict_observations<'py>(
    py: Python<'py>,
    obs: &Bound<'py, PyAny>,
    need: usize,
    width: usize,
    buffer: &mut Vec<f64>,
    action: &mut ParamAction,
    act: &mut ActFn<'_>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let obs = real_array(obs).map_err(NotReal::into_py)?;
    let view = obs.as_array();
    match view.ndim() {
        1 => {
            buffer.clear();
            buffer.extend(view.iter().copied());
            act(buffer, action).map_err(value_error)?;
            check_finite(action).map_err(PyValueError::new_err)?;
            let params = PyArray1::from_slice(py, &action.params);
            Ok((action.index.into_pyobject(py)?.into_any(), params.into_any()))
        }
        2 => {
            let (rows, columns) = (view.shape()[0], view.shape()[1]);
            if columns != need {
                return Err(PyValueError::new_err(format!(
                    "the observations have {columns} columns, but the agent's environment's observations have {need} \
                     values"
                )));
            }
            // Every row is checked before any is acted on: a refused batch draws nothing from the
            // sampling stream.
            for (row, observation) in view.outer_iter().enumerate() {
                buffer.clear();
                buffer.extend(observation.iter().copied());
                check_observation(buffer, need)
                    .map_err(|e| PyValueError::new_err(format!("observation row {row}: {e}")))?;
            }
            let mut indices = Vec::with_capacity(rows);
            let mut params = vec![0.0; rows * width];
            buffer.clear();
            buffer.resize(columns, 0.0);
            for (row, observation) in view.outer_iter().enumerate() {
                buffer.iter_mut().zip(observation.iter()).for_each(|(v, o)| *v = *o);
                act(buffer, action).map_err(|e| PyValueError::new_err(format!("observation row {row}: {e}")))?;
                check_finite(action).map_err(|e| PyValueError::new_err(format!("observation row {row}: {e}")))?;
                indices.push(i64::try_from(action.index).unwrap_or(i64::MAX));
                params[row * width..][..action.params.len()].copy_from_slice(&action.params);
            }
            let params = PyArray1::from_vec(py, params).reshape([rows, width])?;
            Ok((PyArray1::from_vec(py, indices).into_any(), params.into_any()))
        }
        n => Err(PyValueError::new_err(format!(
            "an observation is 1-D (obs_dim,) or a 2-D batch (n, obs_dim), got {n} dimensions"
        ))),
    }
}

/// Refuses an action whose parameters are not finite: the policy's output for an observation far
/// outside anything its environment produces (say `1e300`) overflows, and a NaN parameter is no
/// action any environment takes.
fn check_finite(action: &ParamAction) -> Result<(), String> {
    match action.params.iter().position(|p| !p.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!(
            "the policy's parameter {i} of action {} for this observation is {}, not a finite number: the \
             observation lies too far outside what the agent's environment produces",
            action.index, action.params[i]
        )),
    }
}

/// Copies of learned weights as a dict of numpy arrays of their shapes.
pub fn weights_dict(py: Python<'_>, weights: Vec<Weights>) -> PyResult<Bound<'_, PyDict>> {
    let dict = PyDict::new(py);
    for w in weights {
        dict.set_item(&w.name, PyArray1::from_vec(py, w.values).reshape(w.shape)?)?;
    }
    Ok(dict)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_change_the_preset_and_bad_ones_name_the_key() {
        let preset =
            resolve_preset("goal-fixed-sarsa-orig", Some(r#"{"algorithm": {"sarsa": {"lambda": 0.5}}}"#)).unwrap();
        assert_eq!(preset.definition()["algorithm"]["sarsa"]["lambda"], 0.5);
        assert_eq!(
            resolve_preset("goal-enac-orig", None).unwrap(),
            AgentPreset::builtin("goal-direct-enac-orig").unwrap()
        );
    }
}

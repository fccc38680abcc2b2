//! `pamdp._core.CoreEnvAgent`: a deep agent (P-DQN, MP-DQN, SP-DQN, PA-DDPG) that trains on a
//! user's own Gymnasium environment, stepped through Python.
//!
//! The environment is reached through a Python bridge object (`pamdp.custom.EnvBridge`, which
//! checks the spaces and converts actions and observations): [`PyEnv`] implements
//! [`pamdp_core::Env`] over it, taking the GIL for every `reset` and `step`, and the learner is
//! [`DeepLearner::with_view`] with the scaling derived from the environment's declared bounds
//! ([`DeepView::from_bounds`]). The rest follows [`pamdp_agents::Session`]: the same seed tree
//! (the environment's first reset is seeded by `derive_seed(seed, "env", 0)`, the learner by
//! `derive_seed(seed, "agent", 0)`, sampled predictions by `derive_seed(seed, "predict", 0)`),
//! the same budget rule, and an agent file with the replay memory beside it, in a format of its
//! own (`pamdp-env-agent`: the environment's spaces instead of a domain, no environment streams).

use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use pamdp_agents::files::{FileError, write_atomically};
use pamdp_agents::{AgentFile, AgentPreset, Seeds};
use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_core::{
    ActMode, BoxSpace, Env, EnvError, EpisodeRecord, Learner, ObservationError, Outcome, ParamAction, ParamActionSpace,
    Policy, Step, TrainStop, evaluate_greedy,
};
use pamdp_deep::learner::{DeepLearner, DeepState, PHASE};
use pamdp_deep::preset::DeepPreset;
use pamdp_deep::replay::ReplayMemory;
use pamdp_deep::wrappers::DeepView;

use crate::agent::{predict_observations, resolve_preset, weights_dict};
use crate::errors::{AgentFileError, chain, eval_error, learn_error, os_error, preset_error};
use crate::sink::{PySink, records_to_columns};

/// The `format` of an agent file of a user's environment.
pub const ENV_AGENT_FORMAT: &str = "pamdp-env-agent";
/// Its newest version.
pub const ENV_AGENT_FORMAT_VERSION: u32 = 1;

/// Whether `path` is an agent file of a user's environment (read only to explain an error).
pub fn is_env_agent_file(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|text| serde_json::from_str::<Value>(&text).ok())
        .is_some_and(|v| v.get("format").and_then(Value::as_str) == Some(ENV_AGENT_FORMAT))
}

/// A box's bounds as Python gives them: `(low, high)`.
type Bounds = (Vec<f64>, Vec<f64>);

/// A user's Gymnasium environment as a [`pamdp_core::Env`], stepped through its bridge.
///
/// An exception the environment (or the bridge's checks) raises is kept for the caller
/// ([`PyEnv::take_error`]); the step fails, and a failed `reset` returns zeros so that the next
/// `step` fails. The parameters are clipped into the action's box before they are passed on.
pub struct PyEnv {
    bridge: Py<PyAny>,
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
    max_steps: Option<u32>,
    obs: Vec<f64>,
    executed: Vec<f64>,
    /// The seed of the next reset, if it is to be seeded (the first reset of a fresh agent).
    pending_seed: Option<u64>,
    running: bool,
    outcome: Option<Outcome>,
    error: Option<PyErr>,
}

/// Why a step of a Python environment failed, when the cause is a Python exception (kept in the
/// [`PyEnv`]): the error value [`Env::step`] returns in its place.
const PYTHON_FAILED: EnvError = EnvError::External { env: "python" };

fn box_space(what: &str, (low, high): &Bounds) -> PyResult<BoxSpace> {
    BoxSpace::new(low.clone(), high.clone()).map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

impl PyEnv {
    fn new(
        bridge: Py<PyAny>,
        observation: &Bounds,
        params: &[Bounds],
        max_steps: Option<u32>,
        pending_seed: Option<u64>,
    ) -> PyResult<Self> {
        let observation_space = box_space("the observation space", observation)?;
        let boxes = params
            .iter()
            .enumerate()
            .map(|(k, b)| Ok((format!("action {k}"), box_space(&format!("the parameter space of action {k}"), b)?)))
            .collect::<PyResult<Vec<_>>>()?;
        let action_space = ParamActionSpace::new(boxes).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            bridge,
            obs: vec![0.0; observation_space.dim()],
            executed: Vec::with_capacity(action_space.max_param_dim()),
            observation_space,
            action_space,
            max_steps,
            pending_seed,
            running: false,
            outcome: None,
            error: None,
        })
    }

    /// The exception that made the last `reset` or `step` fail, if one did.
    pub fn take_error(&mut self) -> Option<PyErr> {
        self.error.take()
    }

    fn read_obs(&mut self, obs: &Bound<'_, PyAny>) -> PyResult<()> {
        let array: PyReadonlyArray1<'_, f64> = obs.extract()?;
        let values = array.as_slice()?;
        if values.len() != self.obs.len() {
            return Err(PyValueError::new_err(format!(
                "the environment's observation has {} values, its observation space {}",
                values.len(),
                self.obs.len()
            )));
        }
        self.obs.copy_from_slice(values);
        Ok(())
    }

    fn try_reset(&mut self, seed: Option<u64>) -> PyResult<()> {
        Python::attach(|py| {
            let obs = self.bridge.bind(py).call_method1("reset", (seed,))?;
            self.read_obs(&obs)
        })
    }

    fn try_step(&mut self, index: usize) -> PyResult<(f64, bool, bool, Option<bool>)> {
        Python::attach(|py| {
            let params = PyArray1::from_slice(py, &self.executed);
            let result = self.bridge.bind(py).call_method1("step", (index, params))?;
            let (obs, reward, terminated, truncated, success): (Bound<'_, PyAny>, f64, bool, bool, Option<bool>) =
                result.extract()?;
            self.read_obs(&obs)?;
            Ok((reward, terminated, truncated, success))
        })
    }
}

impl Env for PyEnv {
    fn name(&self) -> &'static str {
        "python"
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        self.max_steps
    }

    fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        let seed = seed.or(self.pending_seed.take());
        self.outcome = None;
        match self.try_reset(seed) {
            Ok(()) => self.running = true,
            Err(err) => {
                self.running = false;
                self.error = Some(err);
                self.obs.fill(0.0);
            }
        }
        &self.obs
    }

    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        if !self.running {
            return Err(if self.error.is_some() { PYTHON_FAILED } else { EnvError::NeedsReset });
        }
        let spec = self.action_space.check(action)?;
        self.executed.clear();
        self.executed.extend_from_slice(&action.params);
        spec.params.clip(&mut self.executed).expect("the action was checked");
        match self.try_step(action.index) {
            Ok((reward, terminated, truncated, success)) => {
                let done = terminated || truncated;
                self.running = !done;
                self.outcome = match success {
                    Some(success) if done => {
                        Some(Outcome { label: if success { "success" } else { "failure" }, success })
                    }
                    _ => None,
                };
                Ok(Step {
                    obs: &self.obs,
                    reward,
                    terminated,
                    truncated: truncated && !terminated,
                    frames: 1,
                    executed: &self.executed,
                })
            }
            Err(err) => {
                self.running = false;
                self.error = Some(err);
                Err(PYTHON_FAILED)
            }
        }
    }

    fn observation(&self) -> &[f64] {
        &self.obs
    }

    fn state(&self) -> &[f64] {
        &self.obs
    }

    fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }
}

/// The environment's spaces as an agent file records them (float32 values, widened).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedSpaces {
    observation: Bounds,
    params: Vec<Bounds>,
}

/// The session's part of an agent file of a user's environment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedSession {
    seed: u64,
    budget: u64,
    sampling: Rng,
    /// Whether the environment's first (seeded) reset had happened.
    env_started: bool,
}

/// How the file names the replay memory beside it (as [`AgentFile`] does).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SidecarRef {
    file: String,
    bytes: u64,
    fnv1a64: String,
}

/// An agent file of a user's environment on disk.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvAgentFile {
    format: String,
    format_version: u32,
    family: String,
    pamdp_version: String,
    trained_episodes: u64,
    preset: Value,
    spaces: SavedSpaces,
    learner: DeepState,
    session: SavedSession,
    sidecar: SidecarRef,
}

/// FNV-1a, 64 bits (the checksum [`AgentFile`] names its sidecar by).
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

fn malformed(path: &Path, message: impl std::fmt::Display) -> PyErr {
    AgentFileError::new_err(format!("{}: not a valid pamdp agent file: {message}", path.display()))
}

fn file_error(err: FileError) -> PyErr {
    os_error(&err.path, &err.cause)
}

/// The deep preset `preset` (a built-in name with overrides) and its definition, or a
/// `ValueError` if it is not a deep one.
fn deep_preset(preset: &AgentPreset) -> PyResult<DeepPreset> {
    if preset.family().name() != "deep" {
        return Err(PyValueError::new_err(format!(
            "preset {:?} is a {} preset; only the deep agents (PDQN, MPDQN, SPDQN, PADDPG) train on an environment \
             of your own",
            preset.name(),
            preset.family().name()
        )));
    }
    preset.validate().map_err(|e| preset_error(e.into()))?;
    serde_json::from_value(preset.definition().clone()).map_err(|e| PyValueError::new_err(chain(&e)))
}

fn view_of(observation: &Bounds, params: &[Bounds]) -> PyResult<DeepView> {
    let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
    DeepView::from_bounds(
        f32s(&observation.0),
        f32s(&observation.1),
        params.iter().map(|b| f32s(&b.0)).collect(),
        params.iter().map(|b| f32s(&b.1)).collect(),
    )
    .map_err(|e| PyValueError::new_err(format!("the environment's spaces cannot be scaled onto [-1, 1]: {e}")))
    .and_then(|view| {
        if view.param_dim() == 0 {
            Err(PyValueError::new_err("no action has parameters: the deep agents need at least one parameter"))
        } else {
            Ok(view)
        }
    })
}

/// The spaces as the view holds them (float32, widened), for the agent file.
fn saved_spaces(view: &DeepView) -> SavedSpaces {
    let widen = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
    let (state, params) = (view.state_scaler(), view.param_scaler());
    let offsets = params.offsets();
    SavedSpaces {
        // A view of a user's environment is always built from its bounds, so it scales the state.
        observation: state.map_or_else(Default::default, |s| (widen(s.low()), widen(s.high()))),
        params: offsets
            .windows(2)
            .map(|w| (widen(&params.low()[w[0]..w[1]]), widen(&params.high()[w[0]..w[1]])))
            .collect(),
    }
}

/// A deep agent on a user's own Gymnasium environment (no stable-baselines3 API: see
/// `pamdp.agents`).
#[pyclass(module = "pamdp._core")]
pub struct CoreEnvAgent {
    preset: AgentPreset,
    learner: DeepLearner,
    env: PyEnv,
    seeds: Seeds,
    sampling: Rng,
    budget: u64,
    trained_episodes: u64,
    obs: Vec<f64>,
    action: ParamAction,
}

#[pymethods]
impl CoreEnvAgent {
    /// A fresh agent of the deep `preset` (with `overrides_json` merged in) on the environment
    /// behind `bridge`, whose observations lie in `observation_bounds` and whose action `k` takes
    /// parameters in `param_bounds[k]`; seeded by `seed`.
    #[new]
    #[pyo3(signature = (bridge, preset, observation_bounds, param_bounds, max_episode_steps = None, seed = 0, overrides_json = None))]
    fn new(
        bridge: Py<PyAny>,
        preset: &str,
        observation_bounds: Bounds,
        param_bounds: Vec<Bounds>,
        max_episode_steps: Option<u32>,
        seed: u64,
        overrides_json: Option<&str>,
    ) -> PyResult<Self> {
        let preset = resolve_preset(preset, overrides_json)?;
        let deep = deep_preset(&preset)?;
        let view = view_of(&observation_bounds, &param_bounds)?;
        let seeds = Seeds::new(seed);
        let env = PyEnv::new(bridge, &observation_bounds, &param_bounds, max_episode_steps, Some(seeds.env))?;
        let learner = DeepLearner::with_view(deep, view, seeds.agent).map_err(|e| PyValueError::new_err(chain(&e)))?;
        Ok(Self::assemble(preset, learner, env, seeds, rng_from_seed(seeds.sampling), 0, 0))
    }

    /// Trains `episodes` episodes on the environment and returns their record columns (as
    /// `CoreAgent.learn`). An exception the environment raises stops training and is raised here.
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
            self.learner.restart();
            self.budget = 0;
        }
        let budget = self.budget.saturating_add(episodes);
        if let Err(short) = self.preset.check_budget(budget) {
            let message = format!("{}; learn(…, reset_num_timesteps=False) continues the run", short.message);
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &std::ffi::CString::new(message)?, 1)?;
        }
        let mut sink = PySink::new(callback, progress, episodes);
        let mut records: Vec<EpisodeRecord> = Vec::new();
        let Self { learner, env, trained_episodes, .. } = self;
        let result = py.detach(|| {
            learner.train(env, budget, &mut |record, _| {
                *trained_episodes += 1;
                records.push(*record);
                sink.after_episode(record)
            })
        });
        if let Some(err) = self.env.take_error() {
            return Err(err);
        }
        sink.finish()?;
        self.budget = match result.map_err(learn_error)? {
            TrainStop::Budget => budget,
            TrainStop::Sink => self.learner.episodes(),
        };
        records_to_columns(py, &records, &[PHASE])
    }

    /// The action for one observation or a batch (as `CoreAgent.predict`).
    #[pyo3(signature = (obs, deterministic = true))]
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
        deterministic: bool,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let Self { learner, sampling, obs: buffer, action, .. } = self;
        let need = learner.view().env_obs_dim();
        let width = (0..learner.num_actions()).map(|a| learner.param_dim(a)).max().unwrap_or(0);
        predict_observations(py, obs, need, width, buffer, action, &mut |values, action| {
            if values.len() != need {
                return Err(ObservationError::Length { got: values.len(), need });
            }
            let mode = if deterministic { ActMode::Greedy } else { ActMode::Sampled(&mut *sampling) };
            learner.act(values, mode, action)
        })
    }

    /// `episodes` greedy episodes on the environment (its stream goes on): `episodes`,
    /// `mean_return`, `success_rate` (the fraction of episodes whose last `info` said
    /// `is_success`) and `mean_decisions`.
    fn evaluate<'py>(&mut self, py: Python<'py>, episodes: u64) -> PyResult<Bound<'py, PyDict>> {
        let Self { learner, env, .. } = self;
        let summary = py.detach(|| evaluate_greedy(learner, env, episodes));
        if let Some(err) = self.env.take_error() {
            return Err(err);
        }
        let summary = summary.map_err(eval_error)?;
        let dict = PyDict::new(py);
        dict.set_item("episodes", summary.episodes)?;
        dict.set_item("mean_return", summary.mean_return)?;
        dict.set_item("success_rate", summary.success_rate)?;
        dict.set_item("mean_decisions", summary.mean_decisions)?;
        Ok(dict)
    }

    /// Writes the agent file (format `pamdp-env-agent`: the preset, the environment's spaces, the
    /// learner's complete state and the sampling stream) and the replay memory beside it
    /// (`AgentFile::sidecar_path`), each atomically, the replay memory first.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        let mut bytes = Vec::new();
        self.learner.memory().write_to(&mut bytes).map_err(|e| malformed(&path, e))?;
        let sidecar_path = AgentFile::sidecar_path(&path);
        let file = EnvAgentFile {
            format: ENV_AGENT_FORMAT.to_owned(),
            format_version: ENV_AGENT_FORMAT_VERSION,
            family: self.preset.family().name().to_owned(),
            pamdp_version: env!("CARGO_PKG_VERSION").to_owned(),
            trained_episodes: self.trained_episodes,
            preset: self.preset.definition().clone(),
            spaces: saved_spaces(self.learner.view()),
            learner: self.learner.deep_state(),
            session: SavedSession {
                seed: self.seeds.seed,
                budget: self.budget,
                sampling: self.sampling.clone(),
                env_started: self.env.pending_seed.is_none(),
            },
            sidecar: SidecarRef {
                file: sidecar_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
                bytes: bytes.len() as u64,
                fnv1a64: format!("{:016x}", fnv1a64(&bytes)),
            },
        };
        let text = serde_json::to_string_pretty(&file).map_err(|e| malformed(&path, e))?;
        write_atomically(&sidecar_path, |out| out.write_all(&bytes)).map_err(file_error)?;
        write_atomically(&path, |out| {
            out.write_all(text.as_bytes())?;
            out.write_all(b"\n")
        })
        .map_err(file_error)
    }

    /// The agent saved in `path` on the environment behind `bridge`, whose spaces must be those
    /// it was saved with: exactly as saved (the environment's own stream is not in the file: it
    /// goes on from wherever the environment is), or with every stream started again from
    /// `seed` (the environment's next reset then seeded from it).
    #[staticmethod]
    #[pyo3(signature = (path, bridge, observation_bounds, param_bounds, max_episode_steps = None, seed = None))]
    fn load(
        path: PathBuf,
        bridge: Py<PyAny>,
        observation_bounds: Bounds,
        param_bounds: Vec<Bounds>,
        max_episode_steps: Option<u32>,
        seed: Option<u64>,
    ) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| match e.kind() {
            std::io::ErrorKind::InvalidData => malformed(&path, e),
            _ => os_error(&path, &e),
        })?;
        let value: Value = serde_json::from_str(&text).map_err(|e| malformed(&path, e))?;
        match value.get("format").and_then(Value::as_str) {
            Some(ENV_AGENT_FORMAT) => {}
            Some(pamdp_agents::agent_file::AGENT_FORMAT) => {
                return Err(PyValueError::new_err(format!(
                    "{} holds an agent of one of pamdp's own environments, not of an environment of your own: load \
                     it without env",
                    path.display()
                )));
            }
            _ => return Err(malformed(&path, format!("its `format` is not \"{ENV_AGENT_FORMAT}\""))),
        }
        match value.get("format_version").and_then(Value::as_u64) {
            Some(v) if v == u64::from(ENV_AGENT_FORMAT_VERSION) => {}
            Some(v) if v > u64::from(ENV_AGENT_FORMAT_VERSION) => {
                return Err(AgentFileError::new_err(format!(
                    "{}: agent format version {v} is newer than this pamdp reads (up to {ENV_AGENT_FORMAT_VERSION}); \
                     upgrade pamdp",
                    path.display()
                )));
            }
            _ => return Err(malformed(&path, "`format_version` is missing or not a version this pamdp wrote")),
        }
        let file: EnvAgentFile = serde_path_to_error::deserialize(value)
            .map_err(|e| malformed(&path, format!("field `{}`: {}", e.path(), e.inner())))?;
        let sidecar = path.parent().unwrap_or(Path::new("")).join(&file.sidecar.file);
        let bytes = std::fs::read(&sidecar).map_err(|e| os_error(&sidecar, &e))?;
        if bytes.len() as u64 != file.sidecar.bytes || format!("{:016x}", fnv1a64(&bytes)) != file.sidecar.fnv1a64 {
            return Err(malformed(
                &path,
                format!(
                    "{} is not the replay memory saved with this agent (size or checksum differ)",
                    sidecar.display()
                ),
            ));
        }
        let memory = ReplayMemory::read_from(&mut &bytes[..]).map_err(|e| malformed(&path, e))?;
        let preset = AgentPreset::from_definition(&file.preset).map_err(|e| malformed(&path, e.within("preset")))?;
        let deep = deep_preset(&preset).map_err(|e| malformed(&path, e))?;
        let view = view_of(&observation_bounds, &param_bounds)?;
        let env_spaces = saved_spaces(&view);
        if env_spaces != file.spaces {
            return Err(PyValueError::new_err(format!(
                "{} holds an agent of an environment with other spaces (observation bounds {:?}, parameter bounds \
                 {:?}) than this one's ({:?}, {:?})",
                path.display(),
                file.spaces.observation,
                file.spaces.params,
                env_spaces.observation,
                env_spaces.params
            )));
        }
        let mut learner =
            DeepLearner::restore_with_view(deep, view, file.learner, memory).map_err(|e| malformed(&path, e))?;
        let (seeds, sampling, budget, pending) = match seed {
            Some(seed) => {
                let seeds = Seeds::new(seed);
                learner.reseed(seeds.agent);
                (seeds, rng_from_seed(seeds.sampling), file.session.budget, Some(seeds.env))
            }
            None => {
                let seeds = Seeds::new(file.session.seed);
                let pending = (!file.session.env_started).then_some(seeds.env);
                (seeds, file.session.sampling, file.session.budget, pending)
            }
        };
        let env = PyEnv::new(bridge, &observation_bounds, &param_bounds, max_episode_steps, pending)?;
        Ok(Self::assemble(preset, learner, env, seeds, sampling, budget, file.trained_episodes))
    }

    /// The preset's name.
    #[getter]
    fn preset_name(&self) -> String {
        self.preset.name().to_owned()
    }

    /// The complete resolved preset (overrides included) as JSON text; its `env` is not used.
    #[getter]
    fn preset_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(&self.preset).map_err(|e| PyValueError::new_err(chain(&e)))
    }

    /// The algorithm: `"pdqn"`, `"mpdqn"`, `"spdqn"` or `"paddpg"`.
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.preset.algorithm()
    }

    /// The learner family, `"deep"`.
    #[getter]
    fn family(&self) -> &'static str {
        self.preset.family().name()
    }

    /// The seed the agent's streams were derived from.
    #[getter]
    fn seed(&self) -> u64 {
        self.seeds.seed
    }

    /// The training episodes that produced the weights, over every run.
    #[getter]
    fn trained_episodes(&self) -> u64 {
        self.trained_episodes
    }

    /// The training episodes of the current run.
    #[getter]
    fn episodes(&self) -> u64 {
        self.learner.episodes()
    }

    /// The length of the observations `predict` takes.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.learner.view().env_obs_dim()
    }

    /// The number of discrete actions.
    #[getter]
    fn num_actions(&self) -> usize {
        self.learner.num_actions()
    }

    /// The number of parameters of each discrete action.
    #[getter]
    fn param_dims(&self) -> Vec<usize> {
        (0..self.learner.num_actions()).map(|a| self.learner.param_dim(a)).collect()
    }

    /// Copies of the learned weights by name.
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        weights_dict(py, self.learner.weights())
    }

    /// The preset, seed and trained episodes.
    fn __repr__(&self) -> String {
        format!(
            "CoreEnvAgent(preset={:?}, seed={}, trained_episodes={})",
            self.preset.name(),
            self.seeds.seed,
            self.trained_episodes
        )
    }
}

impl CoreEnvAgent {
    fn assemble(
        preset: AgentPreset,
        learner: DeepLearner,
        env: PyEnv,
        seeds: Seeds,
        sampling: Rng,
        budget: u64,
        trained_episodes: u64,
    ) -> Self {
        Self {
            preset,
            learner,
            env,
            seeds,
            sampling,
            budget,
            trained_episodes,
            obs: Vec::new(),
            action: ParamAction::default(),
        }
    }
}

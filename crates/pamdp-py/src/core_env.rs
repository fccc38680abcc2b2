//! `pamdp._core.CoreEnv`: one simulator of any domain as Python sees it, built from a checked
//! [`EnvSpec`] ([`env_spec`]). The Gymnasium classes in
//! `python/pamdp/envs.py` hold one and add the spaces and seeding; the actions they
//! receive are read here ([`crate::actions`]).

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use pamdp_core::{BoxSpace, ParamAction, ParamError};
use pamdp_domains::hard_move::MAX_ACTUATORS;
use pamdp_domains::{Domain, EnvSpec, NoiseSource, Variant};
use pamdp_render::FrameRenderer;

use crate::actions::read_action;
use crate::errors::{env_error, render_error, value_error};
use crate::simulator::Simulator;

/// What `CoreEnv.step` returns: `(obs, reward, terminated, truncated, frames, executed)`.
type StepTuple<'py> = (Bound<'py, PyArray1<f32>>, f64, bool, bool, u32, Bound<'py, PyArray1<f64>>);

/// The checked description of the environment named by `domain` (`"goal"`, `"platform"`,
/// `"moving"`, `"sliding"`, `"hard-goal"`, `"catch-point"`, `"hard-move"`), `variant`
/// (`"gym-port"`, `"original"`; the later domains have none and take the default, `"gym-port"`)
/// and `n_actuators` (Hard Move only; `None`: the default, [`pamdp_domains::HARD_MOVE_ACTUATORS`]).
/// Anything that does not fit is a `ValueError` naming it.
pub fn env_spec(domain: &str, variant: &str, n_actuators: Option<i64>) -> PyResult<EnvSpec> {
    let domain: Domain = domain.parse().map_err(value_error)?;
    let variant: Variant = variant.parse().map_err(value_error)?;
    let mut spec = EnvSpec::new(domain, variant);
    if let Some(n) = n_actuators {
        let fits = u32::try_from(n)
            .map_err(|_| ParamError::new("n_actuators", format!("must be from 1 to {MAX_ACTUATORS}, not {n}")));
        spec.n_actuators = Some(fits.map_err(value_error)?);
    }
    spec.validate().map_err(value_error)?;
    Ok(spec)
}

/// One environment of any domain (no Gymnasium API: see `pamdp.envs`).
#[pyclass(module = "pamdp._core")]
pub struct CoreEnv {
    sim: Simulator,
    renderer: FrameRenderer,
    action: ParamAction,
}

#[pymethods]
impl CoreEnv {
    /// A `domain` environment in `variant` with `n_actuators` (Hard Move only; see
    /// [`env_spec`]), its noise seeded by `seed`.
    #[new]
    #[pyo3(signature = (domain, variant = "gym-port", seed = 0, n_actuators = None))]
    fn new(domain: &str, variant: &str, seed: u64, n_actuators: Option<i64>) -> PyResult<Self> {
        let spec = env_spec(domain, variant, n_actuators)?;
        Ok(Self {
            sim: Simulator::new(spec, seed),
            renderer: FrameRenderer::for_domain(spec.domain),
            action: ParamAction::default(),
        })
    }

    /// The domain's name.
    #[getter]
    fn domain(&self) -> &'static str {
        self.sim.spec().domain.as_str()
    }

    /// The variant's name (the later domains, which have none, report the default `gym-port`).
    #[getter]
    fn variant(&self) -> &'static str {
        self.sim.spec().variant.as_str()
    }

    /// Hard Move's number of actuators (`None` for the other domains).
    #[getter]
    fn n_actuators(&self) -> Option<u32> {
        self.sim.spec().n_actuators
    }

    /// The discrete actions' names, in index order.
    #[getter]
    fn action_names(&self) -> Vec<String> {
        self.sim.env().action_space().actions().iter().map(|a| a.name.clone()).collect()
    }

    /// Each discrete action's parameter bounds `(low, high)`, in index order.
    #[getter]
    fn param_bounds(&self) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.sim.env().action_space().actions().iter().map(|a| bounds(&a.params)).collect()
    }

    /// The observation bounds `(low, high)` (infinite where unbounded).
    #[getter]
    fn observation_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        bounds(self.sim.env().observation_space())
    }

    /// The most steps an episode can last (`None` for no limit).
    #[getter]
    fn max_episode_steps(&self) -> Option<u32> {
        self.sim.env().max_episode_steps()
    }

    /// The rendered frame size `(width, height)` in pixels.
    #[getter]
    fn frame_size(&self) -> (u32, u32) {
        self.renderer.size()
    }

    /// Starts an episode and returns its first observation (float32); a seed reseeds the noise
    /// first, `None` continues the current stream.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyArray1<f32>> {
        float32(py, self.sim.reset(seed))
    }

    /// Starts an episode at decision 0 from the raw `state` (the golden files' layout), with
    /// the recorded unit draws `noise` (one list per step) or, if `None`, noise-free dynamics.
    /// It runs until the next `reset`, which returns to the live noise stream untouched.
    #[pyo3(signature = (state, noise = None))]
    fn reset_to_state<'py>(
        &mut self,
        py: Python<'py>,
        state: Vec<f64>,
        noise: Option<Vec<Vec<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let draws = noise.map_or(NoiseSource::Zero, NoiseSource::Recorded);
        self.sim.reset_to_state(&state, draws).map(|obs| float32(py, obs)).map_err(env_error)
    }

    /// Carries out `action`, a pair `(index, params)` with `params` the chosen action's
    /// parameters or one parameter vector per action (the `Tuple` space's layout); returns
    /// `(obs, reward, terminated, truncated, frames, executed_params)`, the executed parameters
    /// padded with zeros to the longest action's dimension (so that vector environments can stack
    /// them).
    fn step<'py>(&mut self, py: Python<'py>, action: &Bound<'py, PyAny>) -> PyResult<StepTuple<'py>> {
        read_action(action, self.sim.env().action_space(), &mut self.action)?;
        let width = self.sim.env().action_space().max_param_dim();
        let step = self.sim.step(&self.action).map_err(env_error)?;
        let mut executed = vec![0.0; width.max(step.executed.len())];
        executed[..step.executed.len()].copy_from_slice(step.executed);
        let obs = float32(py, step.obs);
        Ok((obs, step.reward, step.terminated, step.truncated, step.frames, executed.into_pyarray(py)))
    }

    /// The complete raw simulator state (the golden files' `state` layout).
    fn state(&self) -> Vec<f64> {
        self.sim.env().state().to_vec()
    }

    /// How the episode ended, `(label, success)`, once it has ended.
    fn outcome(&self) -> Option<(&'static str, bool)> {
        self.sim.env().outcome().map(|o| (o.label, o.success))
    }

    /// The current state drawn as packed RGB bytes, `height × width × 3`, rows from the top.
    fn render<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let domain = self.sim.spec().domain;
        let pixels = self.renderer.rgb_array(domain, self.sim.env().state()).map_err(render_error)?;
        Ok(PyBytes::new(py, pixels))
    }
}

/// `values` as a new float32 array.
fn float32<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f32>> {
    values.iter().map(|&v| v as f32).collect::<Vec<f32>>().into_pyarray(py)
}

/// A box's bounds as owned vectors.
fn bounds(space: &BoxSpace) -> (Vec<f64>, Vec<f64>) {
    (space.low().to_vec(), space.high().to_vec())
}

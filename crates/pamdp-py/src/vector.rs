//! `pamdp._core.CoreVecEnv`: N simulators stepped in one call, numpy arrays in and out. The
//! Gymnasium vector environment in `python/pamdp/vector.py` holds one.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use pamdp_render::FrameRenderer;

use crate::actions::read_batch;
use crate::batch::{BatchError, BatchParams, BatchSim, BatchStep};
use crate::core_env::env_spec;
use crate::errors::{ResetNeeded, render_error};

/// What `CoreVecEnv.step` returns: `(obs, rewards, terminated, truncated, frames, executed,
/// was_reset, success, labels)`.
type VecStepTuple<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Vec<&'static str>,
);

/// N copies of one environment of any domain (no Gymnasium API: see `pamdp.vector`).
#[pyclass(module = "pamdp._core")]
pub struct CoreVecEnv {
    batch: BatchSim,
    renderer: FrameRenderer,
}

#[pymethods]
impl CoreVecEnv {
    /// `num_envs` copies of `domain` in `variant` with `n_actuators` (Hard Move only; see
    /// [`env_spec`]), each truncated after `max_episode_steps` decisions (`None`: only the
    /// simulator's own limit), stepped on `num_threads` threads.
    #[new]
    #[pyo3(signature = (
        domain, variant = "gym-port", num_envs = 1, max_episode_steps = None, num_threads = 1, n_actuators = None
    ))]
    fn new(
        domain: &str,
        variant: &str,
        num_envs: usize,
        max_episode_steps: Option<u32>,
        num_threads: usize,
        n_actuators: Option<i64>,
    ) -> PyResult<Self> {
        let spec = env_spec(domain, variant, n_actuators)?;
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        if max_episode_steps == Some(0) {
            return Err(PyValueError::new_err("max_episode_steps must be at least 1 (or None)"));
        }
        Ok(Self {
            batch: BatchSim::new(spec, num_envs, max_episode_steps, num_threads).map_err(batch_error)?,
            renderer: FrameRenderer::for_domain(spec.domain),
        })
    }

    /// The number of copies.
    #[getter]
    fn num_envs(&self) -> usize {
        self.batch.len()
    }

    /// Starts an episode in every copy: `seeds[i]` reseeds copy `i` first, `None` continues its
    /// stream. Returns the `(num_envs, obs_dim)` float32 observations.
    fn reset<'py>(&mut self, py: Python<'py>, seeds: Vec<Option<u64>>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let obs = self.batch.reset(&seeds).map_err(batch_error)?;
        rows(py, obs, self.batch.obs_dim())
    }

    /// One decision in every copy (next-step autoreset: a copy whose episode ended in the
    /// previous call is reset instead, and its action ignored). `actions` is `(indices, params)`
    /// with one integer per copy and `params` either one `(num_envs, d_a)` array per action (the
    /// batched `Tuple` layout) or a single `(num_envs, max_d)` array, or `num_envs` pairs
    /// `(index, params)` (the batched `OneOf` layout). Returns `(obs, rewards, terminated,
    /// truncated, frames, executed, was_reset, success, labels)`: `executed` the parameters as
    /// executed, `(num_envs, max_d)` padded with zeros; `labels` naming the outcome of each copy
    /// whose episode ended, in copy order; `success` true where it was the task's. The GIL is
    /// released while the copies step.
    fn step<'py>(&mut self, py: Python<'py>, actions: &Bound<'py, PyAny>) -> PyResult<VecStepTuple<'py>> {
        let Some(space) = self.batch.action_space() else { return Err(PyValueError::new_err("no environments")) };
        let read = read_batch(actions, self.batch.len(), space)?;
        let layout = match read.params.as_slice() {
            [compact] => BatchParams::Compact(compact.view()),
            arrays => BatchParams::PerAction(arrays.iter().map(|a| a.view()).collect()),
        };
        let batch = &mut self.batch;
        let out = py.detach(|| batch.step(&read.indices, &layout)).map_err(batch_error)?;
        step_tuple(py, out, self.batch.obs_dim(), self.batch.max_param_dim())
    }

    /// Copy `index`'s current state drawn as packed RGB bytes, `height × width × 3`.
    fn render<'py>(&mut self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyBytes>> {
        let domain = self.batch.domain();
        let state = self
            .batch
            .state(index)
            .ok_or_else(|| PyIndexError::new_err(format!("environment {index} of {}", self.batch.len())))?;
        let pixels = self.renderer.rgb_array(domain, state).map_err(render_error)?;
        Ok(PyBytes::new(py, pixels))
    }

    /// The rendered frame size `(width, height)` in pixels.
    #[getter]
    fn frame_size(&self) -> (u32, u32) {
        self.renderer.size()
    }
}

/// `values`, `n × width`, as an `(n, width)` array (no copy).
fn rows<T: numpy::Element>(py: Python<'_>, values: Vec<T>, width: usize) -> PyResult<Bound<'_, PyArray2<T>>> {
    let n = values.len().checked_div(width).unwrap_or(0);
    let array = Array2::from_shape_vec((n, width), values).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(array.into_pyarray(py))
}

fn step_tuple(py: Python<'_>, out: BatchStep, obs_dim: usize, max_dim: usize) -> PyResult<VecStepTuple<'_>> {
    let success: Vec<bool> = out.outcomes.iter().map(|o| o.is_some_and(|(_, s)| s)).collect();
    let labels: Vec<&'static str> = out.outcomes.iter().filter_map(|o| o.map(|(label, _)| label)).collect();
    let frames: Vec<i64> = out.frames.iter().map(|&f| i64::from(f)).collect();
    Ok((
        rows(py, out.obs, obs_dim)?,
        out.rewards.into_pyarray(py),
        out.terminated.into_pyarray(py),
        out.truncated.into_pyarray(py),
        frames.into_pyarray(py),
        rows(py, out.executed, max_dim)?,
        out.was_reset.into_pyarray(py),
        success.into_pyarray(py),
        labels,
    ))
}

fn batch_error(err: BatchError) -> PyErr {
    let message = err.to_string();
    match err {
        BatchError::NeedsReset => ResetNeeded::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

//! The pieces of `pamdp run` that a driver elsewhere puts together — the Ray driver of
//! `pamdp.ray`: resolving a config (every point of a sweep), opening a results directory,
//! computing one run into its files (on a worker, with the GIL released), storing the files, and
//! closing the directory with its summaries. The bytes are those `pamdp run` writes, as both go
//! through `pamdp_experiment::run_files`.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Mutex;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

use pamdp_agents::records::EvalRow;
use pamdp_experiment::dir_lock::DirLock;
use pamdp_experiment::manifest::StoppedRun;
use pamdp_experiment::run_files::{RunFile, RunFiles};
use pamdp_experiment::runner::{RunWatch, run_one_until};
use pamdp_experiment::{
    CliOverrides, Experiment, ResolvedConfig, ResolvedSweep, RunReport, close_experiment as close,
    open_experiment as open,
};

use crate::experiment::{experiment_error, resolve_any, summary_dict};

/// Resolves an experiment config (a TOML file's path if `from_file`, else its fields as JSON)
/// and returns a dict: `name`, `label`, `sweep` (the resolved sweep as JSON, or `None`), and
/// `experiments`, one dict per experiment — the config's, or every sweep point's — with `point`
/// (the point's name, or `None`), `config` (the resolved config as JSON, what the other
/// functions take), `name`, `runs`, `episodes` and `evaluate_every`.
#[pyfunction]
#[pyo3(signature = (config, *, from_file, runs = None, episodes = None, seed = None))]
pub fn resolve_experiment<'py>(
    py: Python<'py>,
    config: &str,
    from_file: bool,
    runs: Option<usize>,
    episodes: Option<u64>,
    seed: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    let experiment = resolve_any(config, from_file, CliOverrides { runs, episodes, seed })?;
    let dict = PyDict::new(py);
    let list = PyList::empty(py);
    let entry = |point: Option<&str>, config: &ResolvedConfig| -> PyResult<Bound<'py, PyDict>> {
        let e = PyDict::new(py);
        e.set_item("point", point)?;
        e.set_item("config", to_json(config)?)?;
        e.set_item("name", &config.name)?;
        e.set_item("runs", config.runs)?;
        e.set_item("episodes", config.episodes)?;
        e.set_item("evaluate_every", config.evaluation.every)?;
        Ok(e)
    };
    match &experiment {
        Experiment::Single(config) => {
            dict.set_item("name", &config.name)?;
            dict.set_item("label", &config.label)?;
            dict.set_item("sweep", py.None())?;
            list.append(entry(None, config)?)?;
        }
        Experiment::Sweep(sweep) => {
            dict.set_item("name", &sweep.name)?;
            dict.set_item("label", &sweep.label)?;
            dict.set_item("sweep", to_json(sweep)?)?;
            for (point, config) in &sweep.points {
                list.append(entry(Some(&point.name), config)?)?;
            }
        }
    }
    dict.set_item("experiments", list)?;
    Ok(dict)
}

/// Opens `dir` for the resolved config `config` (as `pamdp run` does: another config's results
/// are refused unless `force`) and returns the runs still to compute and the directory's lock,
/// to hold until the directory is closed.
#[pyfunction]
pub fn open_experiment(
    config: &str,
    dir: PathBuf,
    force: bool,
    save_agents: bool,
) -> PyResult<(Vec<usize>, DirectoryLock)> {
    let opened = open(&from_json(config)?, &dir, force, save_agents).map_err(experiment_error)?;
    Ok((opened.pending, DirectoryLock(Mutex::new(Some(opened.lock)))))
}

/// The lock on a results directory [`open_experiment`] opened: no other pamdp process writes
/// the directory while it is held. `release()`, or the end of a `with` block, releases it.
#[pyclass(module = "pamdp._core")]
pub struct DirectoryLock(Mutex<Option<DirLock>>);

#[pymethods]
impl DirectoryLock {
    /// Releases the lock (again: nothing).
    fn release(&self) {
        self.0.lock().unwrap_or_else(std::sync::PoisonError::into_inner).take();
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    #[pyo3(signature = (*_exception))]
    fn __exit__(&self, _exception: &Bound<'_, PyTuple>) {
        self.release();
    }
}

/// Tells Python of every greedy evaluation made during training, and carries its answer and
/// Ctrl-C back to the run.
struct PyWatch {
    /// Called as `on_evaluation(at_episode, mean_return, success_rate)`.
    callback: Option<Py<PyAny>>,
    /// The run's budget: the evaluation after training is not reported here.
    episodes: u64,
    /// The exception that stopped the run.
    error: Mutex<Option<PyErr>>,
}

impl PyWatch {
    fn stop_with(&self, err: PyErr) {
        *self.error.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(err);
    }
}

impl RunWatch for PyWatch {
    fn cancelled(&self) -> bool {
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(err) => {
                self.stop_with(err);
                true
            }
        }
    }

    fn evaluated(&self, evaluation: &EvalRow) -> ControlFlow<()> {
        let Some(callback) = &self.callback else { return ControlFlow::Continue(()) };
        if evaluation.at_episode >= self.episodes {
            return ControlFlow::Continue(());
        }
        let args = (evaluation.at_episode, evaluation.mean_return, evaluation.success_rate);
        match Python::attach(|py| callback.call1(py, args).map(drop)) {
            Ok(()) => ControlFlow::Continue(()),
            Err(err) => {
                self.stop_with(err);
                ControlFlow::Break(())
            }
        }
    }
}

/// Computes run `run` of the resolved config `config` with the GIL released, and returns a
/// dict: `files` (a list of `(path, bytes)`, paths relative to the results directory, in storing
/// order), `episodes`, `seconds`, and `final` (`at_episode`, `mean_return`, `success_rate` of
/// the evaluation after training). `on_evaluation(at_episode, mean_return, success_rate)` is
/// called at every evaluation during training; an exception it raises stops the run and is
/// raised here. Ctrl-C stops it too.
#[pyfunction]
#[pyo3(signature = (config, run, save_agents, on_evaluation = None))]
pub fn compute_run<'py>(
    py: Python<'py>,
    config: &str,
    run: usize,
    save_agents: bool,
    on_evaluation: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = from_json(config)?;
    if run >= config.runs {
        return Err(PyValueError::new_err(format!("run {run}: the experiment has runs 0..{}", config.runs)));
    }
    let watch = PyWatch { callback: on_evaluation, episodes: config.episodes, error: Mutex::new(None) };
    let result = py.detach(|| {
        let output = run_one_until(&config, run, None, &watch)?;
        let last = output.evals.last().map(|e| (e.at_episode, e.mean_return, e.success_rate));
        Ok::<_, pamdp_experiment::ExperimentError>((
            RunFiles::of(run, &output, save_agents)?,
            output.episodes.len(),
            output.seconds,
            last,
        ))
    });
    if let Some(err) = watch.error.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner) {
        return Err(err);
    }
    let (files, episodes, seconds, last) = result.map_err(experiment_error)?;
    let dict = PyDict::new(py);
    let list = PyList::empty(py);
    for RunFile { path, bytes } in files.files {
        list.append((path, PyBytes::new(py, &bytes)))?;
    }
    dict.set_item("files", list)?;
    dict.set_item("episodes", episodes)?;
    dict.set_item("seconds", seconds)?;
    if let Some((at_episode, mean_return, success_rate)) = last {
        let last = PyDict::new(py);
        last.set_item("at_episode", at_episode)?;
        last.set_item("mean_return", mean_return)?;
        last.set_item("success_rate", success_rate)?;
        dict.set_item("final", last)?;
    }
    Ok(dict)
}

/// Stores run `run`'s `files` (from [`compute_run`]) in `dir`, each atomically, after checking
/// they are that run's files.
#[pyfunction]
pub fn store_run(dir: PathBuf, run: usize, files: Vec<(String, Bound<'_, PyBytes>)>) -> PyResult<()> {
    let files = files.into_iter().map(|(path, bytes)| RunFile { path, bytes: bytes.as_bytes().to_vec() }).collect();
    RunFiles { run, files }.store(&dir).map_err(experiment_error)
}

/// Closes `dir` once its runs are stored: writes the summaries and the manifest (`seconds` more
/// wall time; `stopped`, `(run, at_episode)` pairs a scheduler stopped early) and returns the
/// summary dict `pamdp.run_experiment` returns (`computed` and `skipped` as given).
#[pyfunction]
#[pyo3(signature = (config, dir, *, seconds, computed, skipped, stopped = Vec::new()))]
pub fn close_experiment<'py>(
    py: Python<'py>,
    config: &str,
    dir: PathBuf,
    seconds: f64,
    computed: Vec<usize>,
    skipped: Vec<usize>,
    stopped: Vec<(usize, u64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = from_json(config)?;
    let stopped: Vec<StoppedRun> =
        stopped.into_iter().map(|(run, at_episode)| StoppedRun { run, at_episode }).collect();
    let complete = close(&config, &dir, seconds, &stopped).map_err(experiment_error)?;
    let manifest = pamdp_experiment::manifest::Manifest::read(&dir).map_err(experiment_error)?;
    let report = RunReport {
        computed,
        skipped,
        complete,
        total: config.runs,
        seconds,
        total_seconds: manifest.map_or(seconds, |m| m.wall_seconds),
    };
    summary_dict(py, &config, &dir, &report)
}

/// Makes `dir` the directory of the resolved sweep `sweep` (its `sweep.json`; another sweep's
/// is refused unless `force`).
#[pyfunction]
pub fn open_sweep(sweep: &str, dir: PathBuf, force: bool) -> PyResult<()> {
    sweep_from_json(sweep)?.open(&dir, force).map_err(experiment_error)
}

/// Writes the sweep's comparison (`sweep.csv`, `report.md` and figures) into `dir`; returns the
/// files written.
#[pyfunction]
pub fn write_sweep_report(sweep: &str, dir: PathBuf) -> PyResult<Vec<String>> {
    let written = sweep_from_json(sweep)?.write_report(&dir).map_err(experiment_error)?;
    Ok(written.iter().map(|p| p.display().to_string()).collect())
}

fn to_json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyValueError::new_err(format!("cannot serialise the config: {e}")))
}

fn from_json(config: &str) -> PyResult<ResolvedConfig> {
    let config: ResolvedConfig = serde_json::from_str(config)
        .map_err(|e| PyValueError::new_err(format!("not a resolved experiment config: {e}")))?;
    config.preset.validate().map_err(|e| PyValueError::new_err(format!("resolved experiment config: {e}")))?;
    Ok(config)
}

fn sweep_from_json(sweep: &str) -> PyResult<ResolvedSweep> {
    serde_json::from_str(sweep).map_err(|e| PyValueError::new_err(format!("not a resolved sweep: {e}")))
}

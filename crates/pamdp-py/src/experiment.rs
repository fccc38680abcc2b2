//! `pamdp._core.run_experiment`: an experiment config (a TOML file, or the same fields as JSON)
//! run into a results directory exactly as `pamdp run` does, with the GIL released and Ctrl-C
//! honoured; returns the summary as numpy arrays.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use numpy::IntoPyArray;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use pamdp_experiment::summary::{EvalSummaryRow, Stats, SummaryRow, read_eval_summary, read_summary};
use pamdp_experiment::{
    CliOverrides, Experiment, ExperimentConfig, ExperimentError, Progress, ResolvedConfig, RunReport, RunRequest,
    Shard, default_jobs, run_experiment as run,
};

use pamdp_agents::csv_table::CsvError;

use crate::errors::{Error, chain, os_error};

/// How often the waiting thread looks for Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Reports to standard error when asked, and carries the Ctrl-C request to the runs.
struct PyProgress {
    verbose: bool,
    stop: AtomicBool,
    done: AtomicUsize,
    pending: AtomicUsize,
}

impl Progress for PyProgress {
    fn begin(&self, name: &str, pending: usize, total: usize, episodes: u64) {
        self.pending.store(pending, Ordering::SeqCst);
        if self.verbose {
            eprintln!("{name}: {pending} of {total} runs to compute, {episodes} training episodes each");
        }
    }

    fn run_finished(&self, run: usize, episodes: u64, seconds: f64) {
        let done = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if self.verbose {
            let pending = self.pending.load(Ordering::SeqCst);
            eprintln!("run {run} finished: {episodes} episodes in {seconds:.1} s ({done}/{pending})");
        }
    }

    fn end(&self) {}

    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// Runs the experiment `config` (a TOML file's path if `from_file`, else the config's fields
/// as a JSON object) into `out` (default `results/NAME`) and returns its summary: `name`,
/// `label`, `dir`, `runs`, `episodes`, `seed`, `computed`, `skipped`, `seconds`, `curve`
/// (per episode index: `episode`, `n`, `cumulative_mean`, `cumulative_se`, `window_mean`,
/// `window_se`), `evaluations` (`at_episode`, `n`, `mean_return`, `mean_return_se`,
/// `success_rate`, `success_rate_se`) and `final` (the last point of both); standard errors
/// are NaN where fewer than two runs contribute.
#[pyfunction]
#[pyo3(signature = (
    config, *, from_file, out = None, runs = None, episodes = None, seed = None, jobs = None,
    force = false, save_agents = false, progress = false
))]
#[allow(clippy::too_many_arguments)]
pub fn run_experiment<'py>(
    py: Python<'py>,
    config: &str,
    from_file: bool,
    out: Option<PathBuf>,
    runs: Option<usize>,
    episodes: Option<u64>,
    seed: Option<u64>,
    jobs: Option<usize>,
    force: bool,
    save_agents: bool,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let cli = CliOverrides { runs, episodes, seed };
    let resolved = resolve(config, from_file, cli)?;
    let dir = out.unwrap_or_else(|| resolved.default_dir());
    let request = RunRequest { jobs: jobs.unwrap_or_else(default_jobs).max(1), shard: Shard::ALL, force, save_agents };
    let reporter = PyProgress { verbose: progress, stop: AtomicBool::new(false), done: 0.into(), pending: 0.into() };
    let report = run_watching_signals(py, &resolved, &dir, &request, &reporter)?;
    summary_dict(py, &resolved, &dir, &report)
}

fn resolve(config: &str, from_file: bool, cli: CliOverrides) -> PyResult<ResolvedConfig> {
    match resolve_any(config, from_file, cli)? {
        Experiment::Single(config) => Ok(*config),
        Experiment::Sweep(sweep) => Err(PyValueError::new_err(format!(
            "experiment config: `{}` is a sweep ([sweep], {} points): run it with `pamdp run` or \
             `pamdp.ray.run_experiment`",
            sweep.name,
            sweep.points.len()
        ))),
    }
}

/// An experiment config — a TOML file's path if `from_file`, else the config's fields as JSON —
/// resolved: one experiment, or every point of a sweep.
pub(crate) fn resolve_any(config: &str, from_file: bool, cli: CliOverrides) -> PyResult<Experiment> {
    if from_file {
        let path = Path::new(config);
        if !path.is_file() {
            return Err(PyFileNotFoundError::new_err(format!("experiment config {config}: no such file")));
        }
        return Experiment::load(path, cli).map_err(experiment_error);
    }
    let mut de = serde_json::Deserializer::from_str(config);
    let parsed: ExperimentConfig = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| PyValueError::new_err(format!("experiment config: key `{}`: {}", e.path(), e.inner())))?;
    Experiment::resolve(parsed, Path::new("experiment config"), cli).map_err(experiment_error)
}

/// Runs the experiment on a worker thread with the GIL released; the calling thread checks for
/// Ctrl-C (and any other pending signal) meanwhile and, if one arrives, stops the runs and
/// raises it once the worker has stopped.
fn run_watching_signals(
    py: Python<'_>,
    config: &ResolvedConfig,
    dir: &Path,
    request: &RunRequest,
    progress: &PyProgress,
) -> PyResult<RunReport> {
    let (result, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| run(config, dir, request, progress));
            let mut signal = None;
            while !worker.is_finished() {
                std::thread::sleep(SIGNAL_POLL);
                if signal.is_none() {
                    signal = Python::attach(|py| py.check_signals()).err();
                    if signal.is_some() {
                        progress.stop.store(true, Ordering::SeqCst);
                    }
                }
            }
            (worker.join(), signal)
        })
    });
    match (result, signal) {
        (_, Some(signal)) => Err(signal),
        (Ok(result), None) => result.map_err(experiment_error),
        (Err(_), None) => Err(Error::new_err("an experiment run panicked; this is a bug in pamdp, please report it")),
    }
}

/// The Python exception for an experiment error: a file's `OSError`, a bad config's
/// `ValueError`, otherwise [`Error`].
pub(crate) fn experiment_error(err: ExperimentError) -> PyErr {
    let message = chain(&err);
    let file = match &err {
        ExperimentError::File(e) | ExperimentError::Csv(CsvError::File(e)) => Some(e),
        _ => None,
    };
    match (file, &err) {
        (Some(e), _) => os_error(&e.path, &e.cause),
        (None, ExperimentError::Config { .. } | ExperimentError::Param(_) | ExperimentError::Preset(_)) => {
            PyValueError::new_err(message)
        }
        _ => Error::new_err(message),
    }
}

/// The summary of the results in `dir` (see [`run_experiment`]'s return value).
pub(crate) fn summary_dict<'py>(
    py: Python<'py>,
    config: &ResolvedConfig,
    dir: &Path,
    report: &RunReport,
) -> PyResult<Bound<'py, PyDict>> {
    let curve = read_summary(&dir.join(pamdp_experiment::experiment::SUMMARY)).map_err(experiment_error)?;
    let evals = read_eval_summary(&dir.join(pamdp_experiment::experiment::EVAL_SUMMARY)).map_err(experiment_error)?;
    let dict = PyDict::new(py);
    dict.set_item("name", &config.name)?;
    dict.set_item("label", &config.label)?;
    dict.set_item("dir", dir.display().to_string())?;
    dict.set_item("runs", report.complete)?;
    dict.set_item("episodes", config.episodes)?;
    dict.set_item("seed", config.seed)?;
    dict.set_item("computed", report.computed.clone())?;
    dict.set_item("skipped", report.skipped.clone())?;
    dict.set_item("seconds", report.seconds)?;
    dict.set_item("curve", curve_dict(py, &curve)?)?;
    dict.set_item("evaluations", evals_dict(py, &evals)?)?;
    dict.set_item("final", final_dict(py, curve.last(), evals.last())?)?;
    Ok(dict)
}

fn se(stats: &Stats) -> f64 {
    stats.se.unwrap_or(f64::NAN)
}

fn curve_dict<'py>(py: Python<'py>, rows: &[SummaryRow]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let column = |f: fn(&SummaryRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>().into_pyarray(py);
    dict.set_item("episode", rows.iter().map(|r| r.episode as i64).collect::<Vec<_>>().into_pyarray(py))?;
    dict.set_item("n", rows.iter().map(|r| r.n as i64).collect::<Vec<_>>().into_pyarray(py))?;
    dict.set_item("cumulative_mean", column(|r| r.cumulative.mean))?;
    dict.set_item("cumulative_se", column(|r| se(&r.cumulative)))?;
    dict.set_item("window_mean", column(|r| r.window.mean))?;
    dict.set_item("window_se", column(|r| se(&r.window)))?;
    Ok(dict)
}

fn evals_dict<'py>(py: Python<'py>, rows: &[EvalSummaryRow]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let column = |f: fn(&EvalSummaryRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>().into_pyarray(py);
    dict.set_item("at_episode", rows.iter().map(|r| r.at_episode as i64).collect::<Vec<_>>().into_pyarray(py))?;
    dict.set_item("n", rows.iter().map(|r| r.n as i64).collect::<Vec<_>>().into_pyarray(py))?;
    dict.set_item("mean_return", column(|r| r.mean_return.mean))?;
    dict.set_item("mean_return_se", column(|r| se(&r.mean_return)))?;
    dict.set_item("success_rate", column(|r| r.success_rate.mean))?;
    dict.set_item("success_rate_se", column(|r| se(&r.success_rate)))?;
    Ok(dict)
}

fn final_dict<'py>(
    py: Python<'py>,
    curve: Option<&SummaryRow>,
    eval: Option<&EvalSummaryRow>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    if let Some(row) = curve {
        dict.set_item("cumulative_mean", row.cumulative.mean)?;
        dict.set_item("cumulative_se", se(&row.cumulative))?;
    }
    if let Some(row) = eval {
        dict.set_item("greedy_mean_return", row.mean_return.mean)?;
        dict.set_item("greedy_mean_return_se", se(&row.mean_return))?;
        dict.set_item("greedy_success_rate", row.success_rate.mean)?;
        dict.set_item("greedy_success_rate_se", se(&row.success_rate))?;
    }
    Ok(dict)
}

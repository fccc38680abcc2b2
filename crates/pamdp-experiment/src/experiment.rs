//! A results directory: running an experiment's runs in parallel into it (resuming what an
//! interruption left), summarising it, and merging shard directories.
//!
//! ```text
//! DIR/manifest.json          resolved config, seeds, version, times
//! DIR/runs/run-NNN.csv       one row per training episode
//! DIR/eval/run-NNN.csv       the greedy evaluations of the run
//! DIR/agents/run-NNN.json    the trained agent (with `save_agents`)
//! DIR/checkpoints/run-NNN.json  a run in progress (with `checkpoint_every`), removed once done
//! DIR/summary.csv            across-run mean ± s.e. of the cumulative and sliding-window means
//! DIR/eval_summary.csv       across-run mean ± s.e. of the greedy evaluations
//! ```
//! Every file is written atomically, and a run counts as complete once its evaluation file
//! exists (it is written after the episode file), so an interrupted experiment resumes by
//! recomputing only the incomplete runs — each from its last checkpoint, if it has one.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::config::ResolvedConfig;
use crate::error::ExperimentError;
use crate::manifest::{MANIFEST, Manifest};
use pamdp_agents::records::{Metric, read_episodes, read_evals, run_file_name};

use crate::dir_lock::DirLock;
use crate::manifest::StoppedRun;
use crate::run_files::RunFiles;

use crate::runner::run_one_until;
use crate::shard::Shard;
use crate::summary::{summarise, summarise_evals, write_eval_summary, write_summary};

/// The training summary's file name.
pub const SUMMARY: &str = "summary.csv";
/// The evaluation summary's file name.
pub const EVAL_SUMMARY: &str = "eval_summary.csv";

/// The episode file of run `run` in `dir`.
pub fn episodes_path(dir: &Path, run: usize) -> PathBuf {
    dir.join("runs").join(run_file_name(run))
}

/// The evaluation file of run `run` in `dir`.
pub fn evals_path(dir: &Path, run: usize) -> PathBuf {
    dir.join("eval").join(run_file_name(run))
}

/// The saved agent of run `run` in `dir`.
pub fn agent_path(dir: &Path, run: usize) -> PathBuf {
    dir.join("agents").join(run_file_name(run)).with_extension("json")
}

/// The checkpoint of run `run` in `dir`.
pub fn checkpoint_path(dir: &Path, run: usize) -> PathBuf {
    dir.join("checkpoints").join(run_file_name(run)).with_extension("json")
}

/// Whether run `run` is complete in `dir`.
pub fn is_complete(dir: &Path, run: usize) -> bool {
    evals_path(dir, run).is_file() && episodes_path(dir, run).is_file()
}

fn is_complete_for(dir: &Path, run: usize, request: &RunRequest) -> bool {
    is_complete(dir, run) && (!request.save_agents || agent_path(dir, run).is_file())
}

/// The default number of worker threads: the machine's cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// How an experiment is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunRequest {
    /// Worker threads (runs in parallel).
    pub jobs: usize,
    /// The share of the runs to compute.
    pub shard: Shard,
    /// Replace results of a different config instead of refusing.
    pub force: bool,
    /// Also save every run's trained agent (`agents/run-NNN.json`); a run without its agent
    /// file then counts as incomplete.
    pub save_agents: bool,
}

/// Receives progress reports; called from the worker threads.
///
/// For one experiment: `begin`, then `run_finished` for each run, then `end`. For a batch
/// ([`run_experiments`]): `begin` for every experiment before any run starts, then the runs of
/// all of them, then one `end`.
pub trait Progress: Sync {
    /// An experiment is scheduled: `pending` of its `total` runs are to be computed, each of
    /// `episodes` training episodes.
    fn begin(&self, name: &str, pending: usize, total: usize, episodes: u64);
    /// Run `run` (of any scheduled experiment) finished with `episodes` training episodes in
    /// `seconds`.
    fn run_finished(&self, run: usize, episodes: u64, seconds: f64);
    /// Every scheduled run is done.
    fn end(&self);
    /// Whether the caller wants the experiment stopped (asked before each run and after each
    /// training episode); a stopped experiment returns [`ExperimentError::Interrupted`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn begin(&self, _: &str, _: usize, _: usize, _: u64) {}
    fn run_finished(&self, _: usize, _: u64, _: f64) {}
    fn end(&self) {}
}

/// What [`run_experiment`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// The runs computed now.
    pub computed: Vec<usize>,
    /// The runs of the shard that were already complete.
    pub skipped: Vec<usize>,
    /// The complete runs in the directory afterwards (all shards).
    pub complete: usize,
    /// The experiment's runs.
    pub total: usize,
    /// This command's wall time in seconds.
    pub seconds: f64,
    /// The wall time spent on this directory's runs over every command that ran or resumed it.
    pub total_seconds: f64,
}

/// Runs the shard's incomplete runs of `config` into `dir` on `request.jobs` threads, then
/// writes the summaries over every complete run in `dir`.
///
/// A directory holding results of a different config (or files but no manifest) is refused
/// unless `request.force`, which deletes those results first.
pub fn run_experiment(
    config: &ResolvedConfig,
    dir: &Path,
    request: &RunRequest,
    progress: &dyn Progress,
) -> Result<RunReport, ExperimentError> {
    let mut reports = run_experiments(&[(config, dir)], request, progress)?;
    Ok(reports.remove(0))
}

/// [`run_experiment`] for several experiments at once, on one pool of `request.jobs` threads:
/// their pending runs form one queue, taken in order (the first experiment's runs first), so
/// no thread waits for an experiment's last runs while another experiment has runs to do.
///
/// Every experiment is announced to `progress` ([`Progress::begin`]) before the first run
/// starts, and [`Progress::end`] comes once, after the last. The worker that finishes an
/// experiment's last run writes its summaries. An experiment's wall time is the stretch from the
/// end of the previous experiment's summaries (the start, for the first) to the end of its own,
/// never negative, so that the experiments' times add up to the batch's.
pub fn run_experiments(
    experiments: &[(&ResolvedConfig, &Path)],
    request: &RunRequest,
    progress: &dyn Progress,
) -> Result<Vec<RunReport>, ExperimentError> {
    let start = Instant::now();
    let mut prepared = Vec::with_capacity(experiments.len());
    for &(config, dir) in experiments {
        prepared.push(Prepared::new(config, dir, request)?);
    }
    for p in &prepared {
        progress.begin(&p.config.name, p.pending.len(), p.config.runs, p.config.episodes);
    }
    let queue: Vec<(usize, usize)> =
        prepared.iter().enumerate().flat_map(|(i, p)| p.pending.iter().map(move |&run| (i, run))).collect();
    // Per experiment: its runs still to finish, and once they have, its summarised runs and
    // when that was done (seconds since `start`).
    let remaining: Vec<AtomicUsize> = prepared.iter().map(|p| AtomicUsize::new(p.pending.len())).collect();
    let summarised: Vec<Mutex<Option<(usize, f64)>>> = prepared.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(request.jobs.max(1)).build().map_err(|e| {
        let path = experiments.first().map(|&(_, dir)| dir.to_path_buf()).unwrap_or_default();
        ExperimentError::Mismatch { path, message: format!("thread pool: {e}") }
    })?;
    pool.install(|| {
        (0..request.jobs.max(1)).into_par_iter().try_for_each(|_| {
            while !failed.load(Ordering::SeqCst) {
                let Some(&(i, run)) = queue.get(next.fetch_add(1, Ordering::SeqCst)) else { break };
                let p = &prepared[i];
                // The worker that finishes an experiment's last run summarises it, while the
                // other workers go on with the next experiment's runs.
                let done = compute_run(p.config, p.dir, run, request, progress).and_then(|()| {
                    if remaining[i].fetch_sub(1, Ordering::SeqCst) == 1 {
                        let complete = summarise_dir(p.dir, p.config)?;
                        *lock(&summarised[i]) = Some((complete, start.elapsed().as_secs_f64()));
                    }
                    Ok(())
                });
                if done.is_err() {
                    failed.store(true, Ordering::SeqCst);
                }
                done?;
            }
            Ok::<(), ExperimentError>(())
        })
    })?;
    progress.end();
    let mut frontier = 0.0;
    let mut reports = Vec::with_capacity(prepared.len());
    for (p, summarised) in prepared.into_iter().zip(summarised) {
        let report = match summarised.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner) {
            Some((complete, end)) => {
                let charged = (end - frontier).max(0.0);
                frontier = f64::max(frontier, end);
                p.finish(charged, complete)?
            }
            None => {
                let complete = summarise_dir(p.dir, p.config)?;
                p.finish(0.0, complete)?
            }
        };
        reports.push(report);
    }
    Ok(reports)
}

/// [`run_experiments`] for a suite of configs, each into `out/<its name>`.
pub(crate) fn run_suite(
    configs: &[ResolvedConfig],
    out: &Path,
    request: &RunRequest,
    progress: &dyn Progress,
) -> Result<Vec<RunReport>, ExperimentError> {
    let dirs: Vec<PathBuf> = configs.iter().map(|config| out.join(&config.name)).collect();
    let batch: Vec<(&ResolvedConfig, &Path)> = configs.iter().zip(&dirs).map(|(c, d)| (c, d.as_path())).collect();
    run_experiments(&batch, request, progress)
}

/// The value behind `mutex`, also after a panic elsewhere.
fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// An experiment whose directory is ready and whose pending runs are known.
struct Prepared<'a> {
    /// Held while the directory is written.
    lock: DirLock,
    config: &'a ResolvedConfig,
    dir: &'a Path,
    manifest: Manifest,
    skipped: Vec<usize>,
    pending: Vec<usize>,
}

impl<'a> Prepared<'a> {
    /// Checks (or, with `force`, clears) `dir`, writes the manifest and sorts the shard's runs
    /// into complete and pending.
    fn new(config: &'a ResolvedConfig, dir: &'a Path, request: &RunRequest) -> Result<Self, ExperimentError> {
        let lock = DirLock::acquire(dir)?;
        let manifest = prepare(dir, config, request.force, (request.shard != Shard::ALL).then_some(request.shard))?;
        let (skipped, pending) = request.shard.runs(config.runs).partition(|&run| is_complete_for(dir, run, request));
        if request.save_agents {
            let agents = dir.join("agents");
            std::fs::create_dir_all(&agents).map_err(|e| ExperimentError::io(agents, e))?;
        }
        Ok(Self { lock, config, dir, manifest, skipped, pending })
    }

    /// Writes the finished manifest, `seconds` more wall time spent on the experiment, whose
    /// summaries cover `complete` runs.
    fn finish(mut self, seconds: f64, complete: usize) -> Result<RunReport, ExperimentError> {
        self.manifest.wall_seconds += seconds;
        self.manifest.finish();
        self.manifest.write(self.dir)?;
        Ok(RunReport {
            computed: self.pending,
            skipped: self.skipped,
            complete,
            total: self.config.runs,
            seconds,
            total_seconds: self.manifest.wall_seconds,
        })
    }
}

/// Makes `dir` the results directory of `config` for runs computed elsewhere (by another
/// process, or machines of a cluster) and stored with [`RunFiles::store`]: checks it as
/// [`run_experiment`] does (another config's results are refused unless `force`, which clears
/// them), writes the manifest and returns the runs still to compute (all of them, [`Shard::ALL`]).
/// [`close_experiment`] then writes the summaries.
pub fn open_experiment(
    config: &ResolvedConfig,
    dir: &Path,
    force: bool,
    save_agents: bool,
) -> Result<OpenedExperiment, ExperimentError> {
    let request = RunRequest { jobs: 1, shard: Shard::ALL, force, save_agents };
    let Prepared { lock, pending, .. } = Prepared::new(config, dir, &request)?;
    Ok(OpenedExperiment { pending, lock })
}

/// A results directory [`open_experiment`] opened for runs computed elsewhere.
#[derive(Debug)]
pub struct OpenedExperiment {
    /// The runs still to compute.
    pub pending: Vec<usize>,
    /// The directory's lock: no other pamdp process writes the directory until it is dropped,
    /// after [`close_experiment`].
    pub lock: DirLock,
}

/// Finishes a directory [`open_experiment`] opened, once its runs are stored: writes the
/// summaries over its complete runs and the manifest, with `seconds` more wall time and the
/// runs a scheduler `stopped` early. Returns the number of complete runs.
pub fn close_experiment(
    config: &ResolvedConfig,
    dir: &Path,
    seconds: f64,
    stopped: &[StoppedRun],
) -> Result<usize, ExperimentError> {
    let mut manifest = match Manifest::read(dir)? {
        Some(m) if m.config.same_results_as(config) => m,
        _ => {
            return Err(ExperimentError::Mismatch {
                path: dir.to_path_buf(),
                message: "was not opened for this config (no manifest of it)".into(),
            });
        }
    };
    let complete = summarise_dir(dir, config)?;
    manifest.wall_seconds += seconds.max(0.0);
    manifest.stopped = stopped.to_vec();
    manifest.finish();
    manifest.write(dir)?;
    Ok(complete)
}

/// Computes run `run` of `config` into `dir` (from its checkpoint, if there is one) and
/// reports it to `progress`.
fn compute_run(
    config: &ResolvedConfig,
    dir: &Path,
    run: usize,
    request: &RunRequest,
    progress: &dyn Progress,
) -> Result<(), ExperimentError> {
    if progress.cancelled() {
        return Err(ExperimentError::Interrupted);
    }
    let checkpoint = (config.checkpoint_every > 0).then(|| checkpoint_path(dir, run));
    let out = run_one_until(config, run, checkpoint.as_deref(), &|| progress.cancelled())?;
    RunFiles::of(run, &out, request.save_agents)?.store(dir)?;
    if let Some(path) = checkpoint {
        for file in [pamdp_agents::AgentFile::sidecar_path(&path), path] {
            if file.is_file() {
                std::fs::remove_file(&file).map_err(|e| ExperimentError::io(file, e))?;
            }
        }
    }
    progress.run_finished(run, out.episodes.len() as u64, out.seconds);
    Ok(())
}

/// Checks that `dir` is empty, absent or holds results of `config`; with `force`, clears
/// results of another config. Writes the manifest of `config` (with the wall time already spent
/// on the results kept), then creates `dir/runs` and `dir/eval`, and returns the manifest.
fn prepare(
    dir: &Path,
    config: &ResolvedConfig,
    force: bool,
    shard: Option<Shard>,
) -> Result<Manifest, ExperimentError> {
    // What an interrupted write of the directory's own files left (never another program's).
    for file in [MANIFEST, SUMMARY, EVAL_SUMMARY] {
        let tmp = pamdp_agents::files::tmp_path(&dir.join(file));
        if tmp.is_file() {
            std::fs::remove_file(&tmp).map_err(|e| ExperimentError::io(tmp, e))?;
        }
    }
    let mismatch = |message: String| ExperimentError::Mismatch { path: dir.to_path_buf(), message };
    let mut earlier_seconds = 0.0;
    match Manifest::read(dir)? {
        Some(existing) if existing.config.same_results_as(config) => earlier_seconds = existing.wall_seconds,
        Some(existing) if !force => {
            return Err(mismatch(format!(
                "holds results of a different config (experiment `{}`, {} runs × {} episodes, seed {}); use another \
                 --out or --force to replace them",
                existing.config.name, existing.config.runs, existing.config.episodes, existing.config.seed
            )));
        }
        None if has_entries(dir)? && !force => {
            return Err(mismatch(format!("is not empty and has no {MANIFEST}; use another --out or --force")));
        }
        _ => clear(dir)?,
    }
    // The manifest first: a directory with anything in it has one, so an interruption at any
    // later point (a kill, a full disk) leaves a directory that resumes.
    let mut manifest = Manifest::new(config, shard);
    manifest.wall_seconds = earlier_seconds;
    manifest.write(dir)?;
    for sub in ["runs", "eval"] {
        let path = dir.join(sub);
        std::fs::create_dir_all(&path).map_err(|e| ExperimentError::io(&path, e))?;
        remove_temporary_files(&path)?;
    }
    for sub in ["agents", "checkpoints"] {
        let path = dir.join(sub);
        if path.is_dir() {
            remove_temporary_files(&path)?;
        }
    }
    Ok(manifest)
}

/// Removes the `*.tmp` files an interrupted write left in `dir`.
fn remove_temporary_files(dir: &Path) -> Result<(), ExperimentError> {
    let entries = std::fs::read_dir(dir).map_err(|e| ExperimentError::io(dir, e))?;
    for entry in entries {
        let path = entry.map_err(|e| ExperimentError::io(dir, e))?.path();
        if path.extension().is_some_and(|ext| ext == "tmp") {
            std::fs::remove_file(&path).map_err(|e| ExperimentError::io(path, e))?;
        }
    }
    Ok(())
}

fn has_entries(dir: &Path) -> Result<bool, ExperimentError> {
    match std::fs::read_dir(dir) {
        Ok(mut entries) => Ok(entries.next().is_some()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(ExperimentError::io(dir, e)),
    }
}

/// Removes the results pamdp writes into `dir` (nothing else).
fn clear(dir: &Path) -> Result<(), ExperimentError> {
    for sub in ["runs", "eval", "agents", "checkpoints"] {
        let path = dir.join(sub);
        if path.is_dir() {
            std::fs::remove_dir_all(&path).map_err(|e| ExperimentError::io(path, e))?;
        }
    }
    for file in [MANIFEST, SUMMARY, EVAL_SUMMARY] {
        let path = dir.join(file);
        if path.is_file() {
            std::fs::remove_file(&path).map_err(|e| ExperimentError::io(path, e))?;
        }
    }
    Ok(())
}

/// Writes `summary.csv` and `eval_summary.csv` over the complete runs in `dir`, read back from
/// their files (so the summary is the same however the runs were computed). Returns how many.
pub fn summarise_dir(dir: &Path, config: &ResolvedConfig) -> Result<usize, ExperimentError> {
    let metric = Metric::for_domain(config.preset.env().domain);
    let complete: Vec<usize> = (0..config.runs).filter(|&run| is_complete(dir, run)).collect();
    let mut curves = Vec::with_capacity(complete.len());
    let mut evals = Vec::with_capacity(complete.len());
    for &run in &complete {
        let rows = read_episodes(&episodes_path(dir, run))?;
        curves.push(rows.iter().map(|r| r.metric(metric)).collect::<Vec<f64>>());
        evals.push(read_evals(&evals_path(dir, run))?);
    }
    write_summary(&dir.join(SUMMARY), &summarise(&curves, config.summary.window))?;
    write_eval_summary(&dir.join(EVAL_SUMMARY), &summarise_evals(&evals))?;
    Ok(complete.len())
}

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeReport {
    /// The complete runs in the merged directory.
    pub complete: usize,
    /// The experiment's runs.
    pub total: usize,
}

/// Merges shard directories of one experiment into `out`: checks that their configs agree,
/// copies every complete run (a run found in two shards must be byte-identical in both), writes
/// the manifest (its wall time is the shards' summed) and the summaries. The result equals an
/// unsharded run's.
pub fn merge(out: &Path, shards: &[PathBuf], force: bool) -> Result<MergeReport, ExperimentError> {
    let first = shards.first().ok_or_else(|| ExperimentError::NoResults {
        path: out.to_path_buf(),
        message: "no shard directories given".into(),
    })?;
    let config = read_config(first)?;
    for dir in &shards[1..] {
        if !read_config(dir)?.same_results_as(&config) {
            return Err(ExperimentError::Mismatch {
                path: dir.clone(),
                message: format!(
                    "its config differs from {}'s; only shards of one experiment can be merged",
                    first.display()
                ),
            });
        }
    }
    let _lock = DirLock::acquire(out)?;
    let mut manifest = prepare(out, &config, force, None)?;
    manifest.wall_seconds = 0.0;
    for dir in shards {
        manifest.wall_seconds += Manifest::read(dir)?.map_or(0.0, |m| m.wall_seconds);
    }
    manifest.merged_from = shards.iter().map(|d| d.display().to_string()).collect();
    for dir in shards {
        for run in (0..config.runs).filter(|&run| is_complete(dir, run)) {
            if agent_path(dir, run).is_file() {
                let agents = out.join("agents");
                std::fs::create_dir_all(&agents).map_err(|e| ExperimentError::io(agents, e))?;
                copy_run_file(&agent_path(dir, run), &agent_path(out, run))?;
            }
            copy_run_file(&episodes_path(dir, run), &episodes_path(out, run))?;
            copy_run_file(&evals_path(dir, run), &evals_path(out, run))?;
        }
    }
    let complete = summarise_dir(out, &config)?;
    manifest.finish();
    manifest.write(out)?;
    Ok(MergeReport { complete, total: config.runs })
}

/// The resolved config recorded in `dir`'s manifest.
pub fn read_config(dir: &Path) -> Result<ResolvedConfig, ExperimentError> {
    Manifest::read(dir)?
        .map(|m| m.config)
        .ok_or_else(|| ExperimentError::NoResults { path: dir.to_path_buf(), message: format!("no {MANIFEST}") })
}

fn copy_run_file(from: &Path, to: &Path) -> Result<(), ExperimentError> {
    let bytes = std::fs::read(from).map_err(|e| ExperimentError::io(from, e))?;
    if to.is_file() {
        let existing = std::fs::read(to).map_err(|e| ExperimentError::io(to, e))?;
        if existing != bytes {
            return Err(ExperimentError::Mismatch {
                path: from.to_path_buf(),
                message: format!("differs from {} for the same run", to.display()),
            });
        }
        return Ok(());
    }
    Ok(pamdp_agents::files::write_atomically(to, |w| w.write_all(&bytes))?)
}

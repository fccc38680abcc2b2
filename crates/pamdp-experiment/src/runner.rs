//! One run of an experiment: the run's [`Session`] trained on its preset from its seed, with the
//! greedy policy evaluated on its own environment at the configured schedule and at the end, and
//! a checkpoint of the whole session every `checkpoint_every` episodes.

use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

use pamdp_agents::records::{EpisodeRow, EvalRow, Metric};
use pamdp_agents::{Seeds, Session};
use pamdp_core::{EvalError, TrainStop};

use crate::checkpoint::{self, Checkpoint};
use crate::config::ResolvedConfig;
use crate::error::ExperimentError;

/// The most episode rows a run reserves room for up front (a million, 56 MB): runs up to it
/// never reallocate, and a config asking for more episodes than memory holds does not abort.
const RESERVED_EPISODES: usize = 1 << 20;

/// What one run produced.
pub struct RunOutput {
    /// One row per training episode.
    pub episodes: Vec<EpisodeRow>,
    /// The greedy evaluations, in training order (the last one after training).
    pub evals: Vec<EvalRow>,
    /// The trained session, ready to save.
    pub session: Session,
    /// The run's wall time in seconds (not part of its results).
    pub seconds: f64,
}

/// Watches a run as it is computed, and can stop it.
pub trait RunWatch {
    /// Whether to abandon the run; asked after every training episode.
    fn cancelled(&self) -> bool {
        false
    }

    /// Told every greedy evaluation as soon as it is made (the one after training too);
    /// `ControlFlow::Break` abandons the run (a scheduler stopping a poor trial early). The run's
    /// results do not depend on the watcher.
    fn evaluated(&self, _evaluation: &EvalRow) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// Watches nothing and never stops a run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwatched;

impl RunWatch for Unwatched {}

/// Stops a run when the closure returns true.
impl<F: Fn() -> bool> RunWatch for F {
    fn cancelled(&self) -> bool {
        self()
    }
}

/// Runs run `run` of `config`. Its output depends only on the config and `run`.
pub fn run_one(config: &ResolvedConfig, run: usize) -> Result<RunOutput, ExperimentError> {
    run_one_until(config, run, None, &Unwatched)
}

/// [`run_one`], going on from the checkpoint at `checkpoint` if there is one (and writing one
/// there every `config.checkpoint_every` episodes), and abandoned with
/// [`ExperimentError::Interrupted`] as soon as `watch` says so ([`RunWatch::cancelled`] is
/// asked after every training episode, [`RunWatch::evaluated`] told every evaluation).
pub fn run_one_until(
    config: &ResolvedConfig,
    run: usize,
    checkpoint: Option<&Path>,
    watch: &dyn RunWatch,
) -> Result<RunOutput, ExperimentError> {
    let start = Instant::now();
    let metric = Metric::for_domain(config.preset.env().domain);
    let resumed = match checkpoint {
        Some(path) => checkpoint::read(path, run)?,
        None => None,
    };
    let Checkpoint { mut session, mut episodes, mut evals } = match resumed {
        Some(resumed) => resumed,
        None => Checkpoint {
            session: Session::new(config.preset.clone(), Seeds::of_run(config.seed, run).seed)?,
            episodes: Vec::with_capacity(
                usize::try_from(config.episodes)
                    .map_or(RESERVED_EPISODES, |n| n.saturating_add(64).min(RESERVED_EPISODES)),
            ),
            evals: Vec::new(),
        },
    };
    let every = config.evaluation.every;
    let length = |at: u64| config.evaluation.length_at(at, config.episodes);
    let checkpoint_every = if checkpoint.is_some() { config.checkpoint_every } else { 0 };
    loop {
        let mut eval_error: Option<EvalError> = None;
        let mut interrupted = false;
        let stop = session
            .train_until(config.episodes, &mut |record, evaluator| {
                episodes.push(EpisodeRow::from_record(record, metric));
                let done = record.episode + 1;
                if every > 0 && done % every == 0 && eval_error.is_none() {
                    match evaluator.evaluate(length(done)) {
                        Ok(e) => {
                            let row = EvalRow::from_summary(done, &e);
                            interrupted = watch.evaluated(&row).is_break();
                            evals.push(row);
                        }
                        Err(e) => eval_error = Some(e),
                    }
                }
                interrupted = interrupted || watch.cancelled();
                let pause = checkpoint_every > 0 && done % checkpoint_every == 0;
                if interrupted || pause { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            })
            .map_err(|cause| ExperimentError::Learn { run, cause })?;
        if let Some(cause) = eval_error {
            return Err(ExperimentError::Eval { run, cause });
        }
        if interrupted {
            return Err(ExperimentError::Interrupted);
        }
        if stop == TrainStop::Budget {
            break;
        }
        if let Some(path) = checkpoint {
            checkpoint::write(path, run, &session, &episodes, &evals)?;
        }
    }
    let ran = session.episodes();
    if evals.last().is_none_or(|e| e.at_episode != ran) {
        let e = session.evaluate(length(ran)).map_err(|cause| ExperimentError::Eval { run, cause })?;
        let row = EvalRow::from_summary(ran, &e);
        // The run is complete: a request to stop it now changes nothing.
        let _ = watch.evaluated(&row);
        evals.push(row);
    }
    Ok(RunOutput { episodes, evals, session, seconds: start.elapsed().as_secs_f64() })
}

//! One run of an experiment: train the preset from the run's seeds, evaluating the greedy policy
//! on its own environment at the configured schedule and at the end.

use std::ops::ControlFlow;
use std::time::Instant;

use pamdp_core::seed::rng_from_seed;
use pamdp_linear::{LearnError, LinearAgent, SavedAgent, Trainer, evaluate_greedy};

use crate::config::ResolvedConfig;
use crate::error::ExperimentError;
use crate::records::{EpisodeRow, EvalRow, Metric};
use crate::seeds::RunSeeds;

/// What one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// One row per training episode.
    pub episodes: Vec<EpisodeRow>,
    /// The greedy evaluations, in training order (the last one after training).
    pub evals: Vec<EvalRow>,
    /// The trained agent, ready to save.
    pub agent: SavedAgent,
    /// The run's wall time in seconds (not part of its results).
    pub seconds: f64,
}

/// Runs run `run` of `config`. Its output depends only on the config and `run`.
pub fn run_one(config: &ResolvedConfig, run: usize) -> Result<RunOutput, ExperimentError> {
    run_one_until(config, run, &|| false)
}

/// [`run_one`], abandoned with [`ExperimentError::Interrupted`] as soon as `cancelled()` is true
/// (it is asked after every training episode).
pub fn run_one_until(
    config: &ResolvedConfig,
    run: usize,
    cancelled: &dyn Fn() -> bool,
) -> Result<RunOutput, ExperimentError> {
    let start = Instant::now();
    let learn = |cause: LearnError| ExperimentError::Learn { run, cause };
    let seeds = RunSeeds::new(config.seed, run);
    let metric = Metric::for_domain(config.preset.env.domain);
    let mut trainer = Trainer::new(config.preset.clone())?;
    let mut env = config.preset.env.build(seeds.env);
    let mut eval_env = config.preset.env.build(seeds.eval_env);
    let mut rng = rng_from_seed(seeds.agent);
    let capacity = usize::try_from(config.episodes).unwrap_or(0).saturating_add(64);
    let mut episodes = Vec::with_capacity(capacity);
    let mut evals = Vec::new();
    let mut eval_agent: Option<LinearAgent> = None;
    let mut eval_error = None;
    let every = config.evaluation.every;
    let mut evaluate = |agent: &mut LinearAgent, at_episode: u64, evals: &mut Vec<EvalRow>| {
        let n = config.evaluation.episodes;
        evaluate_greedy(agent, eval_env.as_mut(), n).map(|e| {
            evals.push(EvalRow { at_episode, episodes: n, mean_return: e.mean_return, success_rate: e.success_rate })
        })
    };
    let mut interrupted = false;
    let ran = trainer
        .train_until(env.as_mut(), config.episodes, &mut rng, &mut |record, agent| {
            episodes.push(EpisodeRow::from_record(record, metric));
            let done = record.episode + 1;
            if every > 0 && done % every == 0 && eval_error.is_none() {
                let copy = eval_agent.get_or_insert_with(|| agent.clone());
                copy.clone_from(agent);
                eval_error = evaluate(copy, done, &mut evals).err();
            }
            interrupted = cancelled();
            if interrupted { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
        })
        .map_err(learn)?;
    if interrupted {
        return Err(ExperimentError::Interrupted);
    }
    if let Some(cause) = eval_error {
        return Err(learn(cause));
    }
    if evals.last().is_none_or(|e| e.at_episode != ran) {
        evaluate(trainer.agent_mut(), ran, &mut evals).map_err(learn)?;
    }
    let agent = SavedAgent::from_agent(&config.preset, trainer.agent(), ran);
    Ok(RunOutput { episodes, evals, agent, seconds: start.elapsed().as_secs_f64() })
}

//! `pamdp reproduce deep`: the deep comparison of Bester, James & Konidaris (2019) — P-DQN,
//! MP-DQN, SP-DQN, PA-DDPG (as cycraig/MP-DQN runs it and with its terminal flags corrected) and
//! MP-DQN's Q-PAMDP baseline on Platform and Goal (`configs/deep/`, compiled in) — beside the
//! published numbers (`crates/pamdp-experiment/published/deep.toml`), with figures and `report.md`
//! ([`crate::deep_report`]).

use std::path::{Path, PathBuf};

use pamdp_agents::records::{read_episodes, read_evals};
use pamdp_domains::Domain;
use serde::Deserialize;

use crate::config::{CliOverrides, ResolvedConfig};
use crate::deep_report::write_deep_report;
use crate::error::ExperimentError;
use crate::experiment::{Progress, RunRequest, episodes_path, evals_path, is_complete, run_suite};
use crate::figures::{MethodCurves, PlotMetric};
use crate::manifest::Manifest;
use crate::plot::{Curve, Figure, draw};
use crate::report::domain_name;
use crate::shard::Shard;
use crate::summary::{Stats, summarise, summarise_evals};

/// One config of the deep comparison: its file name in `configs/deep/` and its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DeepExperiment {
    /// The file name.
    pub file: &'static str,
    /// The config's text.
    pub toml: &'static str,
}

macro_rules! deep {
    ($file:literal) => {
        DeepExperiment { file: $file, toml: include_str!(concat!("../configs/deep/", $file)) }
    };
}

/// The deep comparison's configs, in report order.
pub const DEEP: [DeepExperiment; 12] = [
    deep!("platform-pdqn.toml"),
    deep!("platform-mpdqn.toml"),
    deep!("platform-spdqn.toml"),
    deep!("platform-paddpg.toml"),
    deep!("platform-paddpg-fixed.toml"),
    deep!("platform-qpamdp-mpdqn.toml"),
    deep!("goal-pdqn.toml"),
    deep!("goal-mpdqn.toml"),
    deep!("goal-spdqn.toml"),
    deep!("goal-paddpg.toml"),
    deep!("goal-paddpg-fixed.toml"),
    deep!("goal-qpamdp-mpdqn.toml"),
];

/// The published numbers' file, compiled in.
const PUBLISHED_TOML: &str = include_str!("../published/deep.toml");

/// A published result: the greedy policy's level after training (Goal: goal probability;
/// Platform: return), as its source gives it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Published {
    /// The config it stands beside (`platform-mpdqn`).
    pub config: String,
    /// The published level.
    pub value: f64,
    /// The published spread (`±`), as the source prints it, if it gives one.
    #[serde(default)]
    pub plus_minus: Option<f64>,
    /// The source's number of runs, if it says.
    #[serde(default)]
    pub runs: Option<usize>,
    /// Where it is published.
    pub source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PublishedFile {
    result: Vec<Published>,
}

/// The published numbers of `crates/pamdp-experiment/published/deep.toml`.
pub fn published() -> Result<Vec<Published>, ExperimentError> {
    let file: PublishedFile = toml::from_str(PUBLISHED_TOML).map_err(|e| ExperimentError::Config {
        path: PathBuf::from("crates/pamdp-experiment/published/deep.toml"),
        message: e.to_string().trim_end().to_owned(),
    })?;
    Ok(file.result)
}

/// The resolved configs of the deep comparison; with `quick`, a miniature of each (2 runs, the
/// shortest budget its schedule allows plus 200 episodes, a greedy evaluation of 5 episodes
/// half-way and of 20 at the end).
pub fn deep_configs(quick: bool) -> Result<Vec<ResolvedConfig>, ExperimentError> {
    DEEP.iter()
        .map(|d| {
            let path = Path::new("configs/deep").join(d.file);
            let mut config = ResolvedConfig::from_toml(d.toml, &path, CliOverrides::default())?;
            if quick {
                config.runs = 2;
                config.episodes = config.preset.min_episodes() + 200;
                config.evaluation.every = config.episodes / 2;
                config.evaluation.episodes = 5;
                config.evaluation.final_episodes = Some(20);
            }
            Ok(config)
        })
        .collect()
}

/// How to run the deep comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct DeepRequest {
    /// The output directory: one results directory per config, figures and report at the top.
    pub out: PathBuf,
    /// The miniature ([`deep_configs`]).
    pub quick: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Replace results of different configs.
    pub force: bool,
    /// The share of every config's runs to compute; the report needs every run, so a shard
    /// writes none (merge the shards, then `--report-only`).
    pub shard: Shard,
    /// Compute nothing: write the figures and the report from the results in `out`.
    pub report_only: bool,
    /// The command line to print in the report.
    pub command: String,
}

/// One config's results as the report needs them.
#[derive(Debug, Clone, PartialEq)]
pub struct DeepResult {
    /// The resolved config.
    pub config: ResolvedConfig,
    /// Complete runs.
    pub runs: usize,
    /// The final greedy evaluation's level per run (Goal: goal probability; Platform: return),
    /// over runs.
    pub greedy: Stats,
    /// The same level, run by run.
    pub greedy_runs: Vec<f64>,
    /// Each run's mean training return over all its episodes, over runs.
    pub training: Stats,
    /// The wall time spent on its runs, over every command that ran or resumed them.
    pub seconds: f64,
    /// The published number beside it, if any.
    pub published: Option<Published>,
    /// The training return's sliding-window mean over runs, per episode.
    pub return_curve: Curve,
    /// The greedy evaluations during training over runs (the level as in `greedy`).
    pub greedy_curve: Curve,
}

impl DeepResult {
    /// Reads the results of `config` in `dir` (every complete run).
    pub fn load(config: &ResolvedConfig, dir: &Path, published: &[Published]) -> Result<Self, ExperimentError> {
        let manifest = Manifest::read(dir)?.ok_or_else(|| ExperimentError::NoResults {
            path: dir.to_path_buf(),
            message: "no manifest.json".into(),
        })?;
        if !manifest.config.same_results_as(config) {
            return Err(ExperimentError::Mismatch {
                path: dir.to_path_buf(),
                message: format!("results of another config than `{}` (quick or full?)", config.name),
            });
        }
        let complete: Vec<usize> = (0..config.runs).filter(|&r| is_complete(dir, r)).collect();
        if complete.is_empty() {
            return Err(ExperimentError::NoResults { path: dir.to_path_buf(), message: "no complete run".into() });
        }
        let domain = config.preset.env().domain;
        let level = PlotMetric::greedy_level(domain);
        let mut returns = Vec::with_capacity(complete.len());
        let mut evals = Vec::with_capacity(complete.len());
        for &run in &complete {
            returns.push(read_episodes(&episodes_path(dir, run))?.iter().map(|e| e.ret).collect::<Vec<f64>>());
            evals.push(read_evals(&evals_path(dir, run))?);
        }
        let finals: Vec<f64> = evals.iter().filter_map(|e| e.last()).filter_map(|e| level.of_evaluation(e)).collect();
        let means: Vec<f64> = returns.iter().map(|r| r.iter().sum::<f64>() / r.len().max(1) as f64).collect();
        let no_results = |what: &str| ExperimentError::NoResults { path: dir.to_path_buf(), message: what.into() };
        let curves = MethodCurves {
            label: config.label.clone(),
            domain,
            summary: summarise(&returns, config.summary.window),
            evals: summarise_evals(&evals),
        };
        let (return_curve, greedy_curve) = (curves.curve(PlotMetric::Window), curves.curve(level));
        Ok(Self {
            config: config.clone(),
            runs: complete.len(),
            greedy: Stats::of(&finals).ok_or_else(|| no_results("no evaluation"))?,
            greedy_runs: finals,
            training: Stats::of(&means).ok_or_else(|| no_results("no training episode"))?,
            seconds: manifest.wall_seconds,
            published: published.iter().find(|p| p.config == config.name).cloned(),
            return_curve,
            greedy_curve,
        })
    }
}

/// Runs the deep comparison into `request.out/<name>/` (resuming what is there; only the shard's
/// runs with a shard), then — unless a shard was asked for — draws the figures and writes
/// `report.md`. Returns the report's path, `None` for a shard.
pub fn reproduce_deep(request: &DeepRequest, progress: &dyn Progress) -> Result<Option<PathBuf>, ExperimentError> {
    let configs = deep_configs(request.quick)?;
    if !request.report_only {
        let run = RunRequest { jobs: request.jobs, shard: request.shard, force: request.force, save_agents: false };
        run_suite(&configs, &request.out, &run, progress)?;
        if request.shard != Shard::ALL {
            return Ok(None);
        }
    }
    let published = published()?;
    let results: Vec<DeepResult> = configs
        .iter()
        .map(|c| DeepResult::load(c, &request.out.join(&c.name), &published))
        .collect::<Result<_, _>>()?;
    for domain in Domain::PAPER {
        draw_deep_figures(domain, &results, &request.out)?;
    }
    write_deep_report(&request.out, &results, request).map(Some)
}

/// `<domain>-return.png/.svg` (training return, sliding-window mean ± s.e. over runs) and
/// `<domain>-greedy.png/.svg` (the greedy evaluations during training) in `out`.
pub fn draw_deep_figures(domain: Domain, results: &[DeepResult], out: &Path) -> Result<Vec<PathBuf>, ExperimentError> {
    let of_domain: Vec<&DeepResult> = results.iter().filter(|r| r.config.preset.env().domain == domain).collect();
    let name = domain_name(domain);
    let window = of_domain.first().map_or(1000, |r| r.config.summary.window);
    let training = Figure {
        title: format!("{name}: training return, {window}-episode window mean ± s.e. over runs"),
        x_label: "training episodes".into(),
        y_label: "return (window mean)".into(),
        y_range: None,
        error_bars_every: Some(2000.0),
    };
    let greedy = crate::figures::figure(domain, PlotMetric::greedy_level(domain), None);
    let mut files = Vec::with_capacity(4);
    for (suffix, figure, curves) in [
        ("return", training, of_domain.iter().map(|r| r.return_curve.clone()).collect::<Vec<_>>()),
        ("greedy", greedy, of_domain.iter().map(|r| r.greedy_curve.clone()).collect()),
    ] {
        let stem = out.join(format!("{}-{suffix}", domain.as_str()));
        let (png, svg) = (stem.with_extension("png"), stem.with_extension("svg"));
        draw(&figure, &curves, &png, &svg)?;
        files.extend([png, svg]);
    }
    Ok(files)
}

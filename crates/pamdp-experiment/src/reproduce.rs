//! `pamdp reproduce`: the paper's experiments (`configs/paper/`), their figures and the report.
//!
//! Goal and Platform, each with Q-PAMDP(1), Q-PAMDP(∞), direct eNAC and fixed-parameter Sarsa on
//! the paper author's code (ORIG presets), plus MP-DQN's Q-PAMDP, 20 runs each. The configs are
//! compiled in from `configs/paper/`, so the binary reproduces the paper from anywhere, and each
//! file can also be run alone with `pamdp run`.

use std::path::{Path, PathBuf};

use pamdp_domains::Domain;

use crate::config::{CliOverrides, ResolvedConfig};
use crate::error::ExperimentError;
use crate::experiment::{Progress, RunRequest, run_suite};
use crate::figures::{draw_domain_figures, load_curves};
use crate::report::{ExperimentResult, write_report};
use crate::shard::Shard;

/// One of the paper's experiments: its config file and the level the paper reports for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperExperiment {
    /// The config's file name in `configs/paper/`.
    pub file: &'static str,
    /// The config's text.
    pub toml: &'static str,
    /// The paper's reported final level of the cumulative mean (Goal: goal probability;
    /// Platform: fraction of the distance), where it reports one.
    pub published: Option<f64>,
}

macro_rules! paper {
    ($file:literal, $published:expr) => {
        PaperExperiment { file: $file, toml: include_str!(concat!("../configs/paper/", $file)), published: $published }
    };
}

/// The paper's experiments, in report order. Published levels: the paper's text (Goal:
/// Q-PAMDP(1) and (∞) "roughly 35 %", eNAC 15 %, fixed Sarsa "roughly 20 %"; Platform:
/// Q-PAMDP(1) 50 %, Q-PAMDP(∞) 65 %, fixed Sarsa 40 %, eNAC 10 %). MP-DQN reports no
/// cumulative training curve.
pub const PAPER: [PaperExperiment; 10] = [
    paper!("goal-qpamdp1.toml", Some(0.35)),
    paper!("goal-qpamdp-inf.toml", Some(0.35)),
    paper!("goal-enac.toml", Some(0.15)),
    paper!("goal-fixed-sarsa.toml", Some(0.20)),
    paper!("goal-qpamdp-mpdqn.toml", None),
    paper!("platform-qpamdp1.toml", Some(0.50)),
    paper!("platform-qpamdp-inf.toml", Some(0.65)),
    paper!("platform-enac.toml", Some(0.10)),
    paper!("platform-fixed-sarsa.toml", Some(0.40)),
    paper!("platform-qpamdp-mpdqn.toml", None),
];

/// How to reproduce.
#[derive(Debug, Clone, PartialEq)]
pub struct ReproduceRequest {
    /// The output directory (one subdirectory per experiment, figures and report at the top).
    pub out: PathBuf,
    /// The small version: 2 runs, the shortest budget each schedule allows plus 1000 episodes.
    pub quick: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Replace results of different configs.
    pub force: bool,
    /// The command line to print in the report.
    pub command: String,
}

/// The resolved configs of the paper's experiments (the quick ones with `quick`).
pub fn paper_configs(quick: bool) -> Result<Vec<ResolvedConfig>, ExperimentError> {
    PAPER.iter().map(|p| paper_config(p, quick)).collect()
}

fn paper_config(p: &PaperExperiment, quick: bool) -> Result<ResolvedConfig, ExperimentError> {
    let path = Path::new("configs/paper").join(p.file);
    let mut config = ResolvedConfig::from_toml(p.toml, &path, CliOverrides::default())?;
    if quick {
        config.runs = 2;
        config.episodes = config.preset.min_episodes() + 1000;
        config.evaluation.every = 1000;
        config.evaluation.episodes = 20;
    }
    Ok(config)
}

/// Runs every paper experiment into `request.out/<name>/` (resuming what is there), then draws
/// the figures and writes `report.md`. Returns the report's path.
pub fn reproduce(request: &ReproduceRequest, progress: &dyn Progress) -> Result<PathBuf, ExperimentError> {
    let run_request = RunRequest { jobs: request.jobs, shard: Shard::ALL, force: request.force, save_agents: false };
    let configs = paper_configs(request.quick)?;
    let reports = run_suite(&configs, &request.out, &run_request, progress)?;
    let results: Vec<ExperimentResult> = configs
        .into_iter()
        .zip(reports)
        .zip(&PAPER)
        .map(|((config, run), paper)| {
            let dir = request.out.join(&config.name);
            ExperimentResult { config, dir, published: paper.published, run }
        })
        .collect();
    for domain in Domain::PAPER {
        let of_domain: Vec<&ExperimentResult> =
            results.iter().filter(|r| r.config.preset.env().domain == domain).collect();
        let curves = load_curves(&of_domain)?;
        draw_domain_figures(domain, &curves, &request.out)?;
    }
    write_report(&request.out, &results, request)
}

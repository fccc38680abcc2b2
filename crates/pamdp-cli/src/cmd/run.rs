//! `pamdp run CONFIG`: an experiment's runs, in parallel, into a results directory.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::{CliOverrides, ResolvedConfig, RunRequest, Shard, default_jobs, run_experiment};

use super::progress::Reporter;

/// Options of `pamdp run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment config (TOML).
    config: PathBuf,
    /// Runs (overrides the config's `runs`).
    #[arg(long)]
    runs: Option<usize>,
    /// Training episodes per run (overrides the config's `episodes`).
    #[arg(long)]
    episodes: Option<u64>,
    /// Worker threads (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// The master seed (overrides the config's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// The results directory (default: `results/NAME`, NAME the config's name).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Compute only shard I of N (runs i with i mod N = I), e.g. 0/4.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Replace results of a different config in the output directory.
    #[arg(long)]
    force: bool,
    /// Also save every run's trained agent as DIR/agents/run-NNN.json.
    #[arg(long)]
    save_agents: bool,
}

/// Runs the experiment and prints where its results are.
pub fn run(args: &Args) -> Result<ExitCode> {
    let cli = CliOverrides { runs: args.runs, episodes: args.episodes, seed: args.seed };
    let config = ResolvedConfig::load(&args.config, cli)?;
    let out = args.out.clone().unwrap_or_else(|| config.default_dir());
    let request = RunRequest {
        jobs: args.jobs.unwrap_or_else(default_jobs),
        shard: args.shard.unwrap_or(Shard::ALL),
        force: args.force,
        save_agents: args.save_agents,
    };
    let report = run_experiment(&config, &out, &request, &Reporter::stderr())?;
    println!(
        "{}: {} runs computed, {} already complete; {}/{} runs complete in {} ({:.1} s)",
        config.name,
        report.computed.len(),
        report.skipped.len(),
        report.complete,
        report.total,
        out.display(),
        report.seconds
    );
    Ok(ExitCode::SUCCESS)
}

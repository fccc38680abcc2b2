//! `pamdp run CONFIG`: an experiment's runs, in parallel, into a results directory; a sweep's
//! points each into their own, compared in the sweep's report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::sweep::SWEEP_REPORT;
use pamdp_experiment::{
    CliOverrides, Experiment, ResolvedSweep, RunReport, RunRequest, Shard, default_jobs, run_experiment, run_sweep,
};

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
    /// The results directory (default: `results/NAME`, NAME the config's name; a sweep's points
    /// go into its subdirectories).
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

/// Runs the experiment (every point of a sweep) and prints where its results are.
pub fn run(args: &Args) -> Result<ExitCode> {
    let cli = CliOverrides { runs: args.runs, episodes: args.episodes, seed: args.seed };
    let request = RunRequest {
        jobs: args.jobs.unwrap_or_else(default_jobs),
        shard: args.shard.unwrap_or(Shard::ALL),
        force: args.force,
        save_agents: args.save_agents,
    };
    match Experiment::load(&args.config, cli)? {
        Experiment::Single(config) => {
            let out = args.out.clone().unwrap_or_else(|| config.default_dir());
            let report = run_experiment(&config, &out, &request, &Reporter::stderr())?;
            print_report(&config.name, &report, &out);
        }
        Experiment::Sweep(sweep) => {
            let out = args.out.clone().unwrap_or_else(|| Path::new("results").join(&sweep.name));
            let reports = run_sweep(&sweep, &out, &request, &Reporter::stderr())?;
            for ((point, _), report) in sweep.points.iter().zip(&reports) {
                print_report(&point.name, report, &ResolvedSweep::point_dir(&out, point));
            }
            println!("{}: {} points compared in {}", sweep.name, sweep.points.len(), out.join(SWEEP_REPORT).display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_report(name: &str, report: &RunReport, dir: &Path) {
    println!(
        "{name}: {} runs computed, {} already complete; {}/{} runs complete in {} ({:.1} s)",
        report.computed.len(),
        report.skipped.len(),
        report.complete,
        report.total,
        dir.display(),
        report.seconds
    );
}

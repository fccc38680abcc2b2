//! `pamdp reproduce`: the paper's experiments, figures and report in one command.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::default_jobs;
use pamdp_experiment::reproduce::{ReproduceRequest, reproduce};

use super::progress::Reporter;

/// Options of `pamdp reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The output directory (default: results/paper, or results/paper-quick with --quick).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A small version for smoke tests: 2 runs per method, short budgets (seconds).
    #[arg(long)]
    quick: bool,
    /// Worker threads (default: the number of cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Replace results of different configs in the output directory.
    #[arg(long)]
    force: bool,
}

/// Runs everything and prints where the report is.
pub fn run(args: &Args) -> Result<ExitCode> {
    let default_out = if args.quick { "results/paper-quick" } else { "results/paper" };
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from(default_out));
    let mut command = String::from("pamdp reproduce");
    if args.quick {
        command.push_str(" --quick");
    }
    let request = ReproduceRequest {
        out,
        quick: args.quick,
        jobs: args.jobs.unwrap_or_else(default_jobs),
        force: args.force,
        command,
    };
    let report = reproduce(&request, &Reporter::stderr())?;
    println!("{}", report.display());
    Ok(ExitCode::SUCCESS)
}

//! `pamdp reproduce [masson2016|deep]`: a whole comparison — its experiments, figures and report —
//! in one command.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Result, bail};
use pamdp_experiment::Shard;
use pamdp_experiment::deep::{DeepRequest, reproduce_deep};
use pamdp_experiment::default_jobs;
use pamdp_experiment::reproduce::{ReproduceRequest, reproduce};

use super::progress::Reporter;

/// Which comparison to reproduce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Suite {
    /// Masson, Ranchod & Konidaris (AAAI 2016): Q-PAMDP, eNAC and fixed-parameter Sarsa
    /// (configs/paper/, output results/paper).
    #[default]
    Masson2016,
    /// Bester, James & Konidaris (2019): P-DQN, MP-DQN, SP-DQN, PA-DDPG and Q-PAMDP beside their
    /// published numbers (configs/deep/, output results/deep).
    Deep,
}

/// Options of `pamdp reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The comparison (default: masson2016, the Q-PAMDP paper).
    #[arg(value_enum)]
    suite: Option<Suite>,
    /// The output directory (default: results/paper or results/deep, with -quick appended for
    /// --quick).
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
    /// deep only: compute only shard I of N of every config's runs (runs i with i mod N = I),
    /// writing no report; merge the shards with `pamdp merge`, then `--report-only`.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// deep only: compute nothing; write the figures and report from the results in the output
    /// directory (e.g. merged shards).
    #[arg(long)]
    report_only: bool,
}

/// Runs everything and prints where the report is.
pub fn run(args: &Args) -> Result<ExitCode> {
    let suite = args.suite.unwrap_or_default();
    let stem = match suite {
        Suite::Masson2016 => "results/paper",
        Suite::Deep => "results/deep",
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(if args.quick { format!("{stem}-quick") } else { stem.to_owned() }));
    let mut command = String::from(match suite {
        Suite::Masson2016 => "pamdp reproduce",
        Suite::Deep => "pamdp reproduce deep",
    });
    if args.quick {
        command.push_str(" --quick");
    }
    let jobs = args.jobs.unwrap_or_else(default_jobs);
    let report = match suite {
        Suite::Masson2016 => {
            if args.shard.is_some() || args.report_only {
                bail!(
                    "--shard and --report-only are options of `pamdp reproduce deep`; shard the paper's experiments with `pamdp run --shard` (docs/experiments.md)"
                );
            }
            let request = ReproduceRequest { out: out.clone(), quick: args.quick, jobs, force: args.force, command };
            Some(reproduce(&request, &Reporter::stderr())?)
        }
        Suite::Deep => {
            if args.report_only {
                command.push_str(" --report-only");
            }
            let request = DeepRequest {
                out: out.clone(),
                quick: args.quick,
                jobs,
                force: args.force,
                shard: args.shard.unwrap_or(Shard::ALL),
                report_only: args.report_only,
                command,
            };
            reproduce_deep(&request, &Reporter::stderr())?
        }
    };
    match report {
        Some(path) => println!("{}", path.display()),
        None => eprintln!(
            "shard written to {}; merge every shard of each config, then `pamdp reproduce deep --report-only --out DIR`",
            out.display()
        ),
    }
    Ok(ExitCode::SUCCESS)
}

//! `pamdp merge --out DIR SHARD_DIR…`: one results directory from an experiment's shards.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::merge;

/// Options of `pamdp merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The merged results directory.
    #[arg(long)]
    out: PathBuf,
    /// The shards' results directories.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Replace results of a different config in the output directory.
    #[arg(long)]
    force: bool,
}

/// Merges and reports how many runs the result holds.
pub fn run(args: &Args) -> Result<ExitCode> {
    let report = merge(&args.out, &args.shards, args.force)?;
    println!("{}: {}/{} runs complete", args.out.display(), report.complete, report.total);
    if report.complete < report.total {
        eprintln!(
            "warning: {} runs are missing; run the missing shards and merge again",
            report.total - report.complete
        );
    }
    Ok(ExitCode::SUCCESS)
}

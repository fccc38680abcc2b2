//! `pamdp check-config FILE`: the fully resolved config (every point of a sweep), or the first
//! problem in it.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::{CliOverrides, Experiment};

/// Options of `pamdp check-config`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment config (TOML).
    config: PathBuf,
}

/// Prints the resolved config as TOML; for a sweep, every point's, each after a comment line
/// naming the point.
pub fn run(args: &Args) -> Result<ExitCode> {
    match Experiment::load(&args.config, CliOverrides::default())? {
        Experiment::Single(config) => print!("{}", config.to_toml()?),
        Experiment::Sweep(sweep) => {
            for (i, (point, config)) in sweep.points.iter().enumerate() {
                let separator = if i == 0 { "" } else { "\n" };
                print!(
                    "{separator}# sweep point {} of {}: {}\n{}",
                    i + 1,
                    sweep.points.len(),
                    point.name,
                    config.to_toml()?
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

//! `pamdp check-config FILE`: the fully resolved config, or the first problem in it.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::{CliOverrides, ResolvedConfig};

/// Options of `pamdp check-config`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment config (TOML).
    config: PathBuf,
}

/// Prints the resolved config as TOML.
pub fn run(args: &Args) -> Result<ExitCode> {
    let config = ResolvedConfig::load(&args.config, CliOverrides::default())?;
    print!("{}", config.to_toml()?);
    Ok(ExitCode::SUCCESS)
}

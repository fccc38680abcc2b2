//! `pamdp presets [NAME]`: the built-in learner presets.

use std::process::ExitCode;

use anyhow::Result;
use pamdp_linear::presets;

/// Options of `pamdp presets`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print this preset in full, as JSON (a file `train --preset-file` accepts).
    name: Option<String>,
}

/// Lists the presets (name and one-line description), or prints one.
pub fn run(args: &Args) -> Result<ExitCode> {
    match &args.name {
        Some(name) => println!("{}", serde_json::to_string_pretty(&presets::by_name(name)?)?),
        None => {
            for preset in presets::all() {
                println!("{:<30} {}", preset.name, preset.description);
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

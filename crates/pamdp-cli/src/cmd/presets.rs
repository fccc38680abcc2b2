//! `pamdp presets [NAME]`: the built-in learner presets of every family.

use std::process::ExitCode;

use anyhow::Result;
use pamdp_agents::{AgentPreset, registry};

/// Options of `pamdp presets`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print this preset in full, as JSON (a file `train --preset-file` accepts).
    name: Option<String>,
}

/// Lists the presets (name and one-line description), or prints one.
pub fn run(args: &Args) -> Result<ExitCode> {
    match &args.name {
        Some(name) => println!("{}", serde_json::to_string_pretty(&AgentPreset::builtin(name)?)?),
        None => {
            for name in registry::preset_names() {
                println!("{:<30} {}", name, AgentPreset::builtin(name)?.description());
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

//! `pamdp check-config FILE`: the fully resolved config, or the first problem in it.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::{CliOverrides, ResolvedConfig};
use serde_json::Value;

/// Options of `pamdp check-config`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The experiment config (TOML).
    config: PathBuf,
}

/// Prints the resolved config as TOML (a field without a value, JSON's `null`, is left out, as
/// TOML has no null: `max_steps` absent means no step limit).
pub fn run(args: &Args) -> Result<ExitCode> {
    let config = ResolvedConfig::load(&args.config, CliOverrides::default())?;
    print!("{}", toml::to_string(&without_nulls(serde_json::to_value(&config)?))?);
    Ok(ExitCode::SUCCESS)
}

/// `value` with every null object member removed, recursively.
fn without_nulls(value: Value) -> Value {
    match value {
        Value::Object(map) => {
            Value::Object(map.into_iter().filter(|(_, v)| !v.is_null()).map(|(k, v)| (k, without_nulls(v))).collect())
        }
        Value::Array(items) => Value::Array(items.into_iter().map(without_nulls).collect()),
        other => other,
    }
}

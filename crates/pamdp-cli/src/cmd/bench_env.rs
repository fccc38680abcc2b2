//! `pamdp bench-env`: simulation speed under a uniform-random policy.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Result, ensure};
use pamdp_core::seed::derive_seed;
use pamdp_core::{ParamAction, UniformPolicy, rollout};
use pamdp_domains::EnvSpec;
use serde::Serialize;

use super::env_args::EnvArgs;

/// Options of `pamdp bench-env`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The environment.
    #[command(flatten)]
    env: EnvArgs,
    /// How long to run, in seconds.
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// The master seed (environment noise and policy streams are derived from it).
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

#[derive(Debug, Serialize)]
struct Report {
    #[serde(flatten)]
    env: EnvSpec,
    seed: u64,
    seconds: f64,
    episodes: u64,
    decisions: u64,
    frames: u64,
    episodes_per_second: f64,
    decisions_per_second: f64,
    frames_per_second: f64,
}

/// Runs whole episodes until `--seconds` have passed and prints one JSON object.
pub fn run(args: &Args) -> Result<ExitCode> {
    ensure!(
        args.seconds.is_finite() && args.seconds > 0.0,
        "--seconds must be a positive number, got {}",
        args.seconds
    );
    let budget = Duration::from_secs_f64(args.seconds);
    let spec = args.env.spec()?;
    let mut env = spec.live(derive_seed(args.seed, "env", 0));
    let mut policy = UniformPolicy::new(env.action_space().clone(), derive_seed(args.seed, "policy", 0));
    let mut action = ParamAction::default();
    let (mut episodes, mut decisions, mut frames) = (0_u64, 0_u64, 0_u64);
    let start = Instant::now();
    while start.elapsed() < budget {
        let stats = rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a))?;
        episodes += 1;
        decisions += u64::from(stats.decisions);
        frames += stats.frames;
    }
    let seconds = start.elapsed().as_secs_f64();
    let report = Report {
        env: spec,
        seed: args.seed,
        seconds,
        episodes,
        decisions,
        frames,
        episodes_per_second: episodes as f64 / seconds,
        decisions_per_second: decisions as f64 / seconds,
        frames_per_second: frames as f64 / seconds,
    };
    println!("{}", serde_json::to_string(&report)?);
    Ok(ExitCode::SUCCESS)
}

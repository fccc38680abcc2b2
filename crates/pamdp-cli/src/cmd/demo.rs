//! `pamdp demo`: what a uniform-random policy achieves on each domain and variant.

use std::collections::BTreeMap;
use std::process::ExitCode;
use std::time::Instant;

use super::env_args::{every_environment, variant_label};
use anyhow::Result;
use pamdp_core::seed::derive_seed;
use pamdp_core::{ParamAction, UniformPolicy, rollout};

/// Options of `pamdp demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Episodes per environment.
    #[arg(long, default_value_t = 2000)]
    episodes: u32,
    /// The master seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// Runs the random policy and prints one table row per environment (domain and variant, Hard
/// Move per number of actuators).
pub fn run(args: &Args) -> Result<ExitCode> {
    println!(
        "Uniform-random policy (uniform discrete action, parameters uniform in its box), {} episodes each, seed {}:\n",
        args.episodes, args.seed
    );
    println!(
        "{:<11} {:<9} {:>16} {:>8} {:>10} {:>10} {:>12}  outcomes",
        "domain", "variant", "return ± s.e.", "success", "steps/ep", "frames/ep", "frames/s"
    );
    for (stream, spec) in (0_u64..).zip(every_environment()) {
        let mut env = spec.live(derive_seed(args.seed, "env", stream));
        let mut policy = UniformPolicy::new(env.action_space().clone(), derive_seed(args.seed, "policy", stream));
        let mut action = ParamAction::default();
        let (mut sum, mut sum_sq, mut successes, mut decisions, mut frames) = (0.0, 0.0, 0, 0_u64, 0_u64);
        let mut outcomes: BTreeMap<&str, u32> = BTreeMap::new();
        let start = Instant::now();
        for _ in 0..args.episodes {
            let stats = rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a))?;
            sum += stats.ret;
            sum_sq += stats.ret * stats.ret;
            decisions += u64::from(stats.decisions);
            frames += stats.frames;
            if let Some(outcome) = stats.outcome {
                successes += u32::from(outcome.success);
                *outcomes.entry(outcome.label).or_default() += 1;
            }
        }
        let seconds = start.elapsed().as_secs_f64();
        let n = f64::from(args.episodes.max(1));
        let mean = sum / n;
        let var = (sum_sq / n - mean * mean).max(0.0) * n / (n - 1.0).max(1.0);
        let outcomes: Vec<String> = outcomes.iter().map(|(k, c)| format!("{k} {c}")).collect();
        println!(
            "{:<11} {:<9} {:>16} {:>7.1}% {:>10.2} {:>10.1} {:>12.3e}  {}",
            spec.domain.as_str(),
            variant_label(&spec),
            format!("{mean:.3} ± {:.3}", (var / n).sqrt()),
            100.0 * f64::from(successes) / n,
            decisions as f64 / n,
            frames as f64 / n,
            frames as f64 / seconds,
            outcomes.join(", ")
        );
    }
    println!("\nReturns: Goal +50 for a goal, minus the ball's distance to the goal otherwise;");
    println!("Platform, the fraction of the level covered; the later domains as docs/hybrid-domains.md");
    println!("describes them. `pamdp reproduce` runs the paper's experiments; `pamdp train --preset NAME`");
    println!("trains one agent (README.md).");
    Ok(ExitCode::SUCCESS)
}

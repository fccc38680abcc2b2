//! `pamdp train`: one training run of a preset, its per-episode learning curve and a summary.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use pamdp_core::seed::{derive_seed, rng_from_seed};
use pamdp_domains::Domain;
use pamdp_linear::presets::{self, Preset};
use pamdp_linear::{EpisodeRecord, SavedAgent, Trainer, evaluate_greedy};
use serde_json::json;

/// Options of `pamdp train`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A built-in preset (see `pamdp presets`).
    #[arg(long, required_unless_present = "preset_file", conflicts_with = "preset_file")]
    preset: Option<String>,
    /// A preset read from a JSON file (e.g. an edited `pamdp presets NAME`).
    #[arg(long, value_name = "FILE.json")]
    preset_file: Option<PathBuf>,
    /// Training episodes (default: the preset's, 20 000).
    #[arg(long)]
    episodes: Option<u64>,
    /// The run's seed; the training environment, the agent and the evaluation environment get
    /// streams derived from it.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write one CSV row per training episode here.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Save the trained agent (ω, θ and the preset) to this JSON file.
    #[arg(long, value_name = "FILE.json")]
    save: Option<PathBuf>,
    /// After training, run this many episodes of the greedy policy (τ = 0, Σ = 0) on a
    /// separately seeded environment (MP-DQN's protocol).
    #[arg(long, value_name = "N")]
    eval_episodes: Option<u64>,
}

/// Trains, writes the CSV, and prints the JSON summary as the last line of standard output.
pub fn run(args: &Args) -> Result<ExitCode> {
    let preset = load_preset(args)?;
    let episodes = args.episodes.unwrap_or(preset.episodes);
    let domain = preset.env.domain;
    let mut trainer = Trainer::new(preset.clone()).with_context(|| format!("preset `{}`", preset.name))?;
    preset.validate_episodes(episodes)?;
    eprintln!("training `{}` for {episodes} episodes, seed {}", preset.name, args.seed);

    let mut env = preset.env.build(derive_seed(args.seed, "env", 0));
    let mut rng = rng_from_seed(derive_seed(args.seed, "agent", 0));
    let mut records: Vec<EpisodeRecord> = Vec::with_capacity(usize::try_from(episodes).unwrap_or(0) + 64);
    let start = Instant::now();
    let ran = trainer.train(env.as_mut(), episodes, &mut rng, &mut |r, _| records.push(*r))?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        write_csv(path, domain, &records).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.save {
        SavedAgent::from_agent(&preset, trainer.agent(), ran).save(path)?;
    }

    let metric = |r: &EpisodeRecord| if domain == Domain::Goal { f64::from(u8::from(r.success)) } else { r.ret };
    let n = records.len().max(1) as f64;
    let last = &records[records.len().saturating_sub(1000)..];
    let mut summary = json!({
        "preset": preset.name,
        "seed": args.seed,
        "version": env!("CARGO_PKG_VERSION"),
        "episodes": ran,
        "seconds": seconds,
        "episodes_per_second": ran as f64 / seconds,
        "mean_return": records.iter().map(|r| r.ret).sum::<f64>() / n,
        "cumulative_mean": records.iter().map(metric).sum::<f64>() / n,
        "success_rate_last_1000": last.iter().map(metric).sum::<f64>() / last.len().max(1) as f64,
    });
    if let Some(eval_episodes) = args.eval_episodes {
        if eval_episodes == 0 {
            bail!("--eval-episodes must be at least 1");
        }
        let mut eval_env = preset.env.build(derive_seed(args.seed, "eval-env", 0));
        let eval = evaluate_greedy(trainer.agent_mut(), eval_env.as_mut(), eval_episodes)?;
        summary["greedy_episodes"] = json!(eval.episodes);
        summary["greedy_mean_return"] = json!(eval.mean_return);
        if domain == Domain::Goal {
            summary["greedy_goal_probability"] = json!(eval.success_rate);
        }
    }
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

fn load_preset(args: &Args) -> Result<Preset> {
    if let Some(name) = &args.preset {
        return Ok(presets::by_name(name)?);
    }
    let path = args.preset_file.as_ref().expect("clap requires --preset or --preset-file");
    let text = fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut de = serde_json::Deserializer::from_str(&text);
    let preset: Preset = serde_path_to_error::deserialize(&mut de)
        .with_context(|| format!("{} is not a valid preset", path.display()))?;
    Ok(preset)
}

/// Writes the per-episode CSV atomically (a temporary file beside it, then a rename).
fn write_csv(path: &Path, domain: Domain, records: &[EpisodeRecord]) -> Result<()> {
    let tmp = path.with_extension("csv.tmp");
    let mut out = BufWriter::new(File::create(&tmp)?);
    let metric = if domain == Domain::Goal { "goal" } else { "distance" };
    writeln!(out, "episode,phase,return,{metric},decisions,frames")?;
    for r in records {
        let value = if domain == Domain::Goal { f64::from(u8::from(r.success)) } else { r.ret };
        writeln!(out, "{},{},{},{},{},{}", r.episode, r.phase.as_str(), r.ret, value, r.decisions, r.frames)?;
    }
    out.into_inner()?.sync_all()?;
    fs::rename(&tmp, path)?;
    Ok(())
}

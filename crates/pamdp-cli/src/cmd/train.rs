//! `pamdp train`: one training run of a preset (or more of a saved run), its per-episode records
//! and a summary.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use pamdp_agents::files::{MAX_TEXT_BYTES, read_text_limited};
use pamdp_agents::records::{EpisodeRow, Metric, write_episodes};
use pamdp_agents::{AgentPreset, Session};
use pamdp_domains::Domain;
use serde_json::json;

/// Options of `pamdp train`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("learner").required(true).args(["preset", "preset_file", "resume"])))]
pub struct Args {
    /// A built-in preset (see `pamdp presets`).
    #[arg(long)]
    preset: Option<String>,
    /// A preset read from a JSON file (e.g. an edited `pamdp presets NAME`).
    #[arg(long, value_name = "FILE.json")]
    preset_file: Option<PathBuf>,
    /// Go on with the run saved in this agent file (`--save`): its learner, schedule and random
    /// streams continue exactly, so `--episodes N` here after M there equals M + N at once.
    #[arg(long, value_name = "FILE.json", conflicts_with = "seed")]
    resume: Option<PathBuf>,
    /// Training episodes (default: the preset's, 20 000); with --resume, episodes more.
    #[arg(long)]
    episodes: Option<u64>,
    /// The run's seed; the training environment, the agent and the evaluation environment get
    /// streams derived from it.
    #[arg(long)]
    seed: Option<u64>,
    /// Write one CSV row per training episode here (the columns of an experiment's
    /// `runs/run-NNN.csv`; with --resume the episodes are numbered on from the saved run).
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Save the run (preset, learner state and streams) to this agent file.
    #[arg(long, value_name = "FILE.json")]
    save: Option<PathBuf>,
    /// After training, run this many episodes of the greedy policy (τ = 0, Σ = 0) on a
    /// separately seeded environment (MP-DQN's protocol).
    #[arg(long, value_name = "N")]
    eval_episodes: Option<u64>,
}

/// Trains, writes the CSV, and prints the JSON summary as the last line of standard output.
pub fn run(args: &Args) -> Result<ExitCode> {
    if args.eval_episodes == Some(0) {
        bail!("--eval-episodes must be at least 1");
    }
    let mut session = open(args)?;
    let episodes = args.episodes.unwrap_or(session.preset().episodes());
    let domain = session.env_spec().domain;
    let what = if args.resume.is_some() { "resuming" } else { "training" };
    eprintln!("{what} `{}` for {episodes} episodes, seed {}", session.preset().name(), session.seed());
    if let Err(short) = session.check_more_episodes(episodes) {
        eprintln!("warning: {}; the run can go on with --save and --resume", short.message);
    }
    let metric = Metric::for_domain(domain);
    let mut rows: Vec<EpisodeRow> = Vec::with_capacity(usize::try_from(episodes).unwrap_or(0).min(1 << 20) + 64);
    let start = Instant::now();
    session.train(episodes, &mut |record, _| {
        rows.push(EpisodeRow::from_record(record, metric));
        ControlFlow::Continue(())
    })?;
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        write_episodes(path, &rows)?;
    }
    if let Some(path) = &args.save {
        session.save(path)?;
    }
    let ran = rows.len() as u64;
    let n = rows.len().max(1) as f64;
    let last = &rows[rows.len().saturating_sub(1000)..];
    let mut summary = json!({
        "preset": session.preset().name(),
        "seed": session.seed(),
        "version": env!("CARGO_PKG_VERSION"),
        "episodes": ran,
        "run_episodes": session.episodes(),
        "seconds": seconds,
        "episodes_per_second": ran as f64 / seconds,
        "mean_return": rows.iter().map(|r| r.ret).sum::<f64>() / n,
        "cumulative_mean": rows.iter().map(|r| r.metric(metric)).sum::<f64>() / n,
        "success_rate_last_1000": last.iter().map(|r| r.metric(metric)).sum::<f64>() / last.len().max(1) as f64,
    });
    if let Some(eval_episodes) = args.eval_episodes {
        let eval = session.evaluate(eval_episodes)?;
        summary["greedy_episodes"] = json!(eval.episodes);
        summary["greedy_mean_return"] = json!(eval.mean_return);
        if domain == Domain::Goal {
            summary["greedy_goal_probability"] = json!(eval.success_rate);
        }
    }
    println!("{summary}");
    Ok(ExitCode::SUCCESS)
}

/// The session the options name: a fresh one of a preset, or a saved one.
fn open(args: &Args) -> Result<Session> {
    if let Some(path) = &args.resume {
        return Ok(Session::load(path, None)?);
    }
    let preset = match (&args.preset, &args.preset_file) {
        (Some(name), _) => AgentPreset::builtin(name)?,
        (None, Some(path)) => {
            let text =
                read_text_limited(path, MAX_TEXT_BYTES).with_context(|| format!("reading {}", path.display()))?;
            let value: serde_json::Value =
                serde_json::from_str(&text).with_context(|| format!("{} is not a valid preset", path.display()))?;
            AgentPreset::from_definition(&value).with_context(|| format!("{} is not a valid preset", path.display()))?
        }
        (None, None) => bail!("give --preset NAME, --preset-file FILE or --resume FILE"),
    };
    let name = preset.name().to_owned();
    Session::new(preset, args.seed.unwrap_or(0)).with_context(|| format!("preset `{name}`"))
}

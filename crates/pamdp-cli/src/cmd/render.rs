//! `pamdp render`: one episode drawn to files (PNG and SVG still, animated GIF, per-frame CSV).

use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use pamdp_agents::{AgentPreset, Session};
use pamdp_domains::replay::{HybridEpisode, parse_episode};
use pamdp_render::{RenderOptions, Trajectory, check_size, from_golden, from_hybrid, record_policy, render_episode};
use serde_json::Value;

/// Options of `pamdp render`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("source").required(true).args(["agent", "preset", "replay"])))]
pub struct Args {
    /// Draw an episode of this saved agent (`train --save`, `run --save-agents`).
    #[arg(long, value_name = "FILE.json")]
    agent: Option<PathBuf>,
    /// Draw an episode of this built-in preset's initial policy (see `pamdp presets`).
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// Draw an episode of this recorded-episode JSON Lines file (`.gz` read compressed): the
    /// paper's domains' golden format or `pamdp replay` output, or the later domains' recordings.
    #[arg(long, value_name = "FILE.jsonl")]
    replay: Option<PathBuf>,
    /// Which episode of --replay, counting from 0.
    #[arg(long, value_name = "K", default_value_t = 0, requires = "replay")]
    episode: usize,
    /// The environment's seed for --agent and --preset (the sampled policy's generator is
    /// derived from it).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Sample actions from the policy (softmax τ = 1 and Gaussian parameters) instead of acting
    /// greedily (τ = 0, Σ = 0).
    #[arg(long)]
    sampled: bool,
    /// The directory to write episode.png, episode.svg, episode.gif and trajectory.csv into.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The GIF's frame size (the stills are twice as large); default: the domain's.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
}

/// Where the episode comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// The `episode`-th (from 0) line of a golden-trajectory file.
    Replay {
        /// The file.
        file: PathBuf,
        /// The episode.
        episode: usize,
    },
    /// A saved agent on a freshly seeded environment.
    Agent {
        /// The agent file.
        file: PathBuf,
        /// The environment's seed.
        seed: u64,
        /// Whether to sample (τ = 1) rather than act greedily.
        sampled: bool,
    },
    /// A preset's initial policy on a freshly seeded environment.
    Preset {
        /// The preset's name.
        name: String,
        /// The environment's seed.
        seed: u64,
        /// Whether to sample (τ = 1) rather than act greedily.
        sampled: bool,
    },
}

impl Args {
    /// The source the options name.
    fn source(&self) -> Result<Source> {
        let (seed, sampled) = (self.seed, self.sampled);
        match (&self.agent, &self.preset, &self.replay) {
            (Some(file), None, None) => Ok(Source::Agent { file: file.clone(), seed, sampled }),
            (None, Some(name), None) => Ok(Source::Preset { name: name.clone(), seed, sampled }),
            (None, None, Some(file)) => Ok(Source::Replay { file: file.clone(), episode: self.episode }),
            _ => bail!("give exactly one of --agent FILE, --preset NAME and --replay FILE"),
        }
    }
}

/// Records the episode, draws it and prints the files written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let trajectory = record(&args.source()?)?;
    let options = RenderOptions { frame_size: args.size, ..RenderOptions::default() };
    let files = render_episode(&trajectory, &args.out, &options)?;
    println!(
        "{} episode: {} decisions, {} frames, outcome {}, return {}",
        trajectory.domain(),
        trajectory.decisions.len(),
        trajectory.frame_count(),
        trajectory.outcome.as_deref().unwrap_or("none"),
        trajectory.total_return()
    );
    for file in files.all() {
        println!("{}", file.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Records the trajectory of `source`.
pub fn record(source: &Source) -> Result<Trajectory> {
    match source {
        Source::Replay { file, episode } => record_replay(file, *episode),
        Source::Agent { file, seed, sampled } => record_session(Session::load(file, None)?, *seed, *sampled),
        Source::Preset { name, seed, sampled } => {
            let session = Session::new(AgentPreset::builtin(name)?, 0).with_context(|| format!("preset `{name}`"))?;
            record_session(session, *seed, *sampled)
        }
    }
}

/// An episode of the session's policy on its environment with live noise seeded by `seed`.
fn record_session(mut session: Session, seed: u64, sampled: bool) -> Result<Trajectory> {
    let spec = session.env_spec();
    Ok(record_policy(session.policy(), spec, seed, sampled)?)
}

fn record_replay(file: &Path, episode: usize) -> Result<Trajectory> {
    let name = file.display();
    let mut skipped = 0;
    let mut lines = super::replay::open(file)?.lines().enumerate();
    let (line, json) = loop {
        match lines.next() {
            None => bail!("{name} has no episode {episode} (episodes count from 0)"),
            Some((i, text)) => {
                let text = text.with_context(|| format!("cannot read {name}"))?;
                if !text.trim().is_empty() {
                    if skipped == episode {
                        break (i + 1, text);
                    }
                    skipped += 1;
                }
            }
        }
    };
    let later = serde_json::from_str::<Value>(&json).ok().filter(|v| v.get("env").is_some());
    let trajectory = if let Some(value) = later {
        let recorded: HybridEpisode = serde_json::from_value(value)
            .with_context(|| format!("{name}: line {line} is not a recorded episode of the later domains"))?;
        from_hybrid(&recorded)
    } else {
        from_golden(&parse_episode(&json, line).with_context(|| format!("{name}"))?)
    };
    trajectory.with_context(|| format!("{name}, episode {episode}"))
}

/// Parses `WxH`, e.g. `480x320`.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("`{text}` is not WxH, e.g. 480x320"))?;
    let parse = |s: &str| s.trim().parse::<u32>().map_err(|e| format!("`{text}`: {e}"));
    let size = (parse(w)?, parse(h)?);
    check_size(size.0, size.1).map_err(|e| e.to_string())?;
    Ok(size)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_are_refused() {
        assert_eq!(parse_size("480x320"), Ok((480, 320)));
        assert!(parse_size("480").is_err());
        assert!(parse_size("axb").is_err());
        assert!(parse_size("4x4").is_err());
    }
}

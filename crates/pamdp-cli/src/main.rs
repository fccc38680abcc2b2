//! `pamdp`: the command-line tool of the pamdp project.

mod cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Reinforcement learning with parameterized actions (Masson, Ranchod & Konidaris, AAAI 2016).
#[derive(Debug, Parser)]
#[command(name = "pamdp", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Roll out a uniform-random policy on both domains and variants and print a summary.
    Demo(cmd::demo::Args),
    /// Replay golden-trajectory episodes through the simulators and write what they produce.
    Replay(cmd::replay::Args),
    /// Measure a domain's simulation speed under a uniform-random policy, in one thread.
    BenchEnv(cmd::bench_env::Args),
    /// List the built-in learner presets, or print one in full as JSON.
    Presets(cmd::presets::Args),
    /// Train one agent from a preset (one run, one thread) and write its learning curve.
    Train(cmd::train::Args),
    /// Reproduce a comparison: the Q-PAMDP paper (configs/paper/, the default) or the deep
    /// baselines (`deep`, configs/deep/), with figures and report.md.
    Reproduce(cmd::reproduce::Args),
    /// Run an experiment config: its independent runs in parallel, into a results directory.
    Run(cmd::run::Args),
    /// Merge the results directories of an experiment's shards into one.
    Merge(cmd::merge::Args),
    /// Draw learning curves (PNG and SVG) of results directories.
    Plot(cmd::plot::Args),
    /// Print an experiment config fully resolved (preset and overrides applied, defaults filled).
    CheckConfig(cmd::check_config::Args),
    /// Draw one episode to files, headless: PNG and SVG still, animated GIF, per-frame CSV.
    Render(cmd::render::Args),
}

fn main() -> ExitCode {
    // Output piped into a program that stops reading (`pamdp presets | head`) ends the process
    // quietly, as for any Unix tool, instead of a panic on the failed write.
    sigpipe::reset();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(args) => cmd::demo::run(&args),
        Command::Replay(args) => cmd::replay::run(&args),
        Command::BenchEnv(args) => cmd::bench_env::run(&args),
        Command::Presets(args) => cmd::presets::run(&args),
        Command::Train(args) => cmd::train::run(&args),
        Command::Reproduce(args) => cmd::reproduce::run(&args),
        Command::Run(args) => cmd::run::run(&args),
        Command::Merge(args) => cmd::merge::run(&args),
        Command::Plot(args) => cmd::plot::run(&args),
        Command::CheckConfig(args) => cmd::check_config::run(&args),
        Command::Render(args) => cmd::render::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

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
    /// Replay golden-format episodes through the simulators and write what they produce.
    Replay(cmd::replay::Args),
    /// Measure a domain's simulation speed under a uniform-random policy, in one thread.
    BenchEnv(cmd::bench_env::Args),
    /// List the built-in learner presets, or print one in full as JSON.
    Presets(cmd::presets::Args),
    /// Train one agent from a preset (one run, one thread) and write its learning curve.
    Train(cmd::train::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(args) => cmd::demo::run(&args),
        Command::Replay(args) => cmd::replay::run(&args),
        Command::BenchEnv(args) => cmd::bench_env::run(&args),
        Command::Presets(args) => cmd::presets::run(&args),
        Command::Train(args) => cmd::train::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

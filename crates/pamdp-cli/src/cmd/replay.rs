//! `pamdp replay`: golden episodes through the simulators.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use pamdp_core::Tolerance;
use pamdp_domains::replay::{GoldenCheck, parse_episode, replay};

/// Options of `pamdp replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A JSON Lines file of episodes in the golden format (domain and variant per line).
    file: PathBuf,
    /// Where to write the replayed episodes, one JSON line each (default: standard output,
    /// unless --check is given).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Compare each replay with the values recorded in FILE and print a summary per domain;
    /// exit with status 1 if any episode differs.
    #[arg(long)]
    check: bool,
    /// Relative and absolute tolerance of --check.
    #[arg(long, default_value_t = 1e-6)]
    tol: f64,
}

/// Replays every episode of the file; see [`Args`].
pub fn run(args: &Args) -> Result<ExitCode> {
    let name = args.file.display().to_string();
    let input = File::open(&args.file).with_context(|| format!("cannot open {name}"))?;
    let mut sink: Option<Box<dyn Write>> = match (&args.output, args.check) {
        (Some(path), _) => {
            let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
            Some(Box::new(BufWriter::new(file)))
        }
        (None, false) => Some(Box::new(BufWriter::new(std::io::stdout().lock()))),
        (None, true) => None,
    };
    let mut check = GoldenCheck::new(Tolerance::both(args.tol));
    let mut incomplete = 0;
    for (index, line) in BufReader::new(input).lines().enumerate() {
        let number = index + 1;
        let line = line.with_context(|| format!("{name}: cannot read line {number}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let golden = parse_episode(&line, number).with_context(|| name.clone())?;
        let result = if args.check { check.check(number, &golden) } else { replay(&golden) };
        if let Some(err) = &result.error {
            incomplete += 1;
            eprintln!("warning: {name}: line {number}: {err}");
        }
        if let Some(out) = sink.as_mut() {
            serde_json::to_writer(&mut *out, &result.episode)?;
            out.write_all(b"\n")?;
        }
    }
    if let Some(mut out) = sink {
        out.flush()?;
    }
    let all_match = incomplete == 0 && (!args.check || check.passed());
    for (domain, tally) in check.tallies() {
        print!("{domain}: {}/{} episodes match", tally.matching, tally.episodes);
        if let Some(failure) = check.first_failure(domain) {
            print!("; first mismatch: {}", failure.message);
        }
        println!();
    }
    if args.check {
        let tol = check.tolerance();
        println!("tolerance: rtol={:e} atol={:e}", tol.rtol, tol.atol);
        println!("RESULT: {}", if all_match { "PASS" } else { "FAIL" });
    }
    Ok(if all_match { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

//! `pamdp replay`: golden episodes through the simulators.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use pamdp_domains::replay::{Tolerance, compare, parse_episode, replay};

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

#[derive(Default)]
struct Tally {
    episodes: usize,
    matching: usize,
    first_failure: Option<String>,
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
    let tol = Tolerance { rtol: args.tol, atol: args.tol };
    let mut tallies: BTreeMap<&'static str, Tally> = BTreeMap::new();
    let mut incomplete = 0;
    for (index, line) in BufReader::new(input).lines().enumerate() {
        let number = index + 1;
        let line = line.with_context(|| format!("{name}: cannot read line {number}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let golden = parse_episode(&line, number).with_context(|| name.clone())?;
        let result = replay(&golden);
        if let Some(err) = &result.error {
            incomplete += 1;
            eprintln!("warning: {name}: line {number}: {err}");
        }
        if let Some(out) = sink.as_mut() {
            serde_json::to_writer(&mut *out, &result.episode)?;
            out.write_all(b"\n")?;
        }
        if args.check {
            let tally = tallies.entry(golden.domain.as_str()).or_default();
            tally.episodes += 1;
            match (&result.error, compare(&result.episode, &golden, tol)) {
                (None, Ok(())) => tally.matching += 1,
                (Some(err), _) => {
                    tally.first_failure.get_or_insert_with(|| format!("line {number}: {err}"));
                }
                (None, Err(mismatch)) => {
                    tally.first_failure.get_or_insert_with(|| format!("line {number}: {mismatch}"));
                }
            }
        }
    }
    if let Some(mut out) = sink {
        out.flush()?;
    }
    let mut all_match = incomplete == 0;
    for (domain, tally) in &tallies {
        print!("{domain}: {}/{} episodes match", tally.matching, tally.episodes);
        if let Some(failure) = &tally.first_failure {
            all_match = false;
            print!("; first mismatch: {failure}");
        }
        println!();
    }
    if args.check {
        println!("tolerance: rtol={:e} atol={:e}", tol.rtol, tol.atol);
        println!("RESULT: {}", if all_match { "PASS" } else { "FAIL" });
    }
    Ok(if all_match { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

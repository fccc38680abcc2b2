//! `pamdp replay`: golden episodes through the simulators — the paper's domains' recordings
//! (`domain` and `variant` per line) and the later domains' (`env` per line), plain or gzipped.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use flate2::read::GzDecoder;
use pamdp_agents::files::MAX_TEXT_BYTES;
use pamdp_core::Tolerance;
use pamdp_domains::replay::{GoldenCheck, HybridEpisode, compare_hybrid, parse_episode, replay, replay_hybrid};
use serde_json::Value;

/// The default tolerance of --check on the paper's domains' recordings (their checker's).
const PAPER_TOL: f64 = 1e-6;
/// The default tolerance of --check on the later domains' recordings (their checker's).
const HYBRID_TOL: f64 = 1e-9;

/// Options of `pamdp replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A JSON Lines file of recorded episodes (`.gz` read compressed): the paper's domains'
    /// golden format (domain and variant per line) or the later domains' (env per line).
    file: PathBuf,
    /// Where to write the replayed episodes, one JSON line each (default: standard output,
    /// unless --check is given).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Compare each replay with the values recorded in FILE and print a summary per domain;
    /// exit with status 1 if any episode differs.
    #[arg(long)]
    check: bool,
    /// Relative and absolute tolerance of --check (default: 1e-6 on the paper's domains,
    /// 1e-9 on the later domains, as their reference checkers).
    #[arg(long)]
    tol: Option<f64>,
}

/// The later domains' episodes checked so far, per recorded environment id.
#[derive(Debug, Default)]
struct HybridTally {
    episodes: usize,
    matching: usize,
    first_failure: Option<String>,
}

/// Opens `path`, decompressing a `.gz` file.
pub(crate) fn open(path: &Path) -> Result<Box<dyn BufRead>> {
    let file = File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let reader: Box<dyn Read> =
        if path.extension().is_some_and(|e| e == "gz") { Box::new(GzDecoder::new(file)) } else { Box::new(file) };
    Ok(Box::new(BufReader::new(reader)))
}

/// Reads the next line of `input` into `line` (without its line ending), refusing one longer than
/// [`MAX_TEXT_BYTES`] before it is buffered whole; `false` at the end of the input.
fn read_line(input: &mut dyn BufRead, line: &mut String) -> std::io::Result<bool> {
    line.clear();
    let mut bytes = Vec::new();
    (&mut *input).take(MAX_TEXT_BYTES + 1).read_until(b'\n', &mut bytes)?;
    if bytes.len() as u64 > MAX_TEXT_BYTES {
        let message = format!("the line is longer than {MAX_TEXT_BYTES} bytes");
        return Err(std::io::Error::new(std::io::ErrorKind::FileTooLarge, message));
    }
    if bytes.is_empty() {
        return Ok(false);
    }
    if bytes.last() == Some(&b'\n') {
        bytes.pop();
        if bytes.last() == Some(&b'\r') {
            bytes.pop();
        }
    }
    *line = String::from_utf8(bytes).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e))?;
    Ok(true)
}

/// Replays every episode of the file; see [`Args`].
pub fn run(args: &Args) -> Result<ExitCode> {
    let name = args.file.display().to_string();
    let mut input = open(&args.file)?;
    let mut sink: Option<Box<dyn Write>> = match (&args.output, args.check) {
        (Some(path), _) => {
            let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
            Some(Box::new(BufWriter::new(file)))
        }
        (None, false) => Some(Box::new(BufWriter::new(std::io::stdout().lock()))),
        (None, true) => None,
    };
    let mut check = GoldenCheck::new(Tolerance::both(args.tol.unwrap_or(PAPER_TOL)));
    let hybrid_tol = args.tol.unwrap_or(HYBRID_TOL);
    let mut hybrid: BTreeMap<String, HybridTally> = BTreeMap::new();
    let mut incomplete = 0;
    let mut line = String::new();
    for number in 1.. {
        if !read_line(&mut input, &mut line).with_context(|| format!("{name}: cannot read line {number}"))? {
            break;
        }
        if line.trim().is_empty() {
            continue;
        }
        // A line with `env` is a recording of the later domains; anything else (malformed lines
        // included, for their field-naming errors) is read as the paper's golden format.
        let later = serde_json::from_str::<Value>(&line).ok().filter(|v| v.get("env").is_some());
        let (output, error) = if let Some(value) = later {
            let episode: HybridEpisode = serde_json::from_value(value.clone())
                .with_context(|| format!("{name}: line {number} is not a recorded episode of the later domains"))?;
            let (replayed, error) = replay_hybrid(&episode);
            let output = serde_json::to_value(&replayed)?;
            if args.check {
                let tally = hybrid.entry(episode.env.clone()).or_default();
                tally.episodes += 1;
                let problem = match &error {
                    Some(err) => Err(err.to_string()),
                    None => compare_hybrid(&output, &value, hybrid_tol),
                };
                match problem {
                    Ok(()) => tally.matching += 1,
                    Err(message) => {
                        let seed = episode.seed.map_or_else(|| "none".to_owned(), |s| s.to_string());
                        tally.first_failure.get_or_insert(format!("line {number} (seed {seed}): {message}"));
                    }
                }
            }
            (output, error.map(|e| e.to_string()))
        } else {
            let golden = parse_episode(&line, number).with_context(|| name.clone())?;
            let result = if args.check { check.check(number, &golden) } else { replay(&golden) };
            (serde_json::to_value(&result.episode)?, result.error.map(|e| e.to_string()))
        };
        if let Some(err) = &error {
            incomplete += 1;
            eprintln!("warning: {name}: line {number}: {err}");
        }
        if let Some(out) = sink.as_mut() {
            serde_json::to_writer(&mut *out, &output)?;
            out.write_all(b"\n")?;
        }
    }
    if let Some(mut out) = sink {
        out.flush()?;
    }
    let paper_passed = check.episodes() == 0 || check.passed();
    let hybrid_passed = hybrid.values().all(|t| t.matching == t.episodes);
    let checked = check.episodes() + hybrid.values().map(|t| t.episodes).sum::<usize>();
    let all_match = incomplete == 0 && (!args.check || (checked > 0 && paper_passed && hybrid_passed));
    for (domain, tally) in check.tallies() {
        print!("{domain}: {}/{} episodes match", tally.matching, tally.episodes);
        if let Some(failure) = check.first_failure(domain) {
            print!("; first mismatch: {}", failure.message);
        }
        println!();
    }
    for (env, tally) in &hybrid {
        print!("{env}: {}/{} episodes match", tally.matching, tally.episodes);
        if let Some(failure) = &tally.first_failure {
            print!("; first mismatch: {failure}");
        }
        println!();
    }
    if args.check {
        if check.episodes() > 0 {
            let tol = check.tolerance();
            println!("tolerance: rtol={:e} atol={:e}", tol.rtol, tol.atol);
        }
        if !hybrid.is_empty() {
            println!("tolerance (later domains): {hybrid_tol:e} absolute or relative");
        }
        println!("RESULT: {}", if all_match { "PASS" } else { "FAIL" });
    }
    Ok(if all_match { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

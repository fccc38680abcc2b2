//! The per-episode and summary CSV files and the learning-curve statistics, through the public API.

use pamdp_agents::csv_table::CsvError;
use pamdp_agents::files::{FileError, write_atomically};
use pamdp_agents::records::{
    EpisodeRow, EvalRow, read_episodes, read_evals, run_file_name, write_episodes, write_evals,
};
use pamdp_experiment::ExperimentError;
use pamdp_experiment::summary::{
    EvalSummaryRow, Stats, SummaryRow, cumulative_means, read_eval_summary, read_summary, summarise, summarise_evals,
    window_means, write_eval_summary, write_summary,
};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

type TestResult = Result<(), Box<dyn std::error::Error>>;

const EPISODE_HEADER: &str = "episode,phase,return,success,distance,decisions,frames";
const EVAL_HEADER: &str = "at_episode,episodes,mean_return,success_rate";
const SUMMARY_HEADER: &str = "episode,n,cumulative_mean,cumulative_se,window_mean,window_se";
const EVAL_SUMMARY_HEADER: &str = "at_episode,n,mean_return,mean_return_se,success_rate,success_rate_se";

/// Values whose text form is easy to get wrong.
const AWKWARD: [f64; 8] = [0.1 + 0.2, 1e-300, -0.0, 5e-324, f64::MAX, -123.456, 1.0 / 3.0, 0.0];

fn episode(episode: u64, phase: &'static str, ret: f64, distance: Option<f64>) -> EpisodeRow {
    EpisodeRow { episode, phase, ret, success: ret > 0.5, distance, decisions: 3, frames: 41 }
}

fn awkward_episodes() -> Vec<EpisodeRow> {
    let phases = ["init", "enac", "relearn", "sarsa"];
    (0..AWKWARD.len())
        .map(|i| {
            let distance = (i % 3 != 0).then(|| AWKWARD[(i + 1) % AWKWARD.len()]);
            EpisodeRow {
                decisions: u32::MAX - i as u32,
                frames: u64::MAX - i as u64,
                ..episode(i as u64, phases[i % 4], AWKWARD[i], distance)
            }
        })
        .collect()
}

fn awkward_evals() -> Vec<EvalRow> {
    (0..AWKWARD.len())
        .map(|i| EvalRow {
            at_episode: 1000 * i as u64,
            episodes: 100,
            mean_return: AWKWARD[i],
            success_rate: AWKWARD[(i + 3) % AWKWARD.len()],
        })
        .collect()
}

/// Compares floats by their bits, so -0.0 ≠ 0.0.
fn bits(values: impl IntoIterator<Item = f64>) -> Vec<u64> {
    values.into_iter().map(f64::to_bits).collect()
}

fn stats_bits(s: &Stats) -> (u64, Option<u64>, usize) {
    (s.mean.to_bits(), s.se.map(f64::to_bits), s.n)
}

fn first_line(path: &Path) -> Result<String, io::Error> {
    Ok(fs::read_to_string(path)?.lines().next().unwrap_or_default().to_owned())
}

/// Writes `text` to `name` in `dir` and returns the path.
fn file_with(dir: &Path, name: &str, text: &str) -> Result<PathBuf, io::Error> {
    let path = dir.join(name);
    fs::write(&path, text)?;
    Ok(path)
}

/// The line and message of a CSV error, or a description of the wrong outcome.
fn csv_error<T: std::fmt::Debug, E: Into<ExperimentError>>(result: Result<T, E>) -> Result<(u64, String), String> {
    match result.map_err(Into::into) {
        Err(ExperimentError::Csv(CsvError::Format { line, message, .. })) => Ok((line, message)),
        other => Err(format!("expected a CSV error, got {other:?}")),
    }
}

#[test]
fn stats_match_hand_computed_values() {
    let stats = Stats::of(&[1.0, 2.0, 3.0, 4.0]).unwrap_or(Stats { mean: f64::NAN, se: None, n: 0 });
    assert_eq!(stats.mean, 2.5);
    assert_eq!(stats.n, 4);
    let se = stats.se.unwrap_or(f64::NAN);
    assert!((se - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15, "se = {se}");
    assert_eq!(Stats::of(&[2.0]).map(|s| s.se), Some(None));
    assert_eq!(Stats::of(&[]), None);
}

#[test]
fn curves_by_hand() {
    assert_eq!(cumulative_means(&[0.0, 1.0, 1.0, 0.0]), vec![0.0, 0.5, 2.0 / 3.0, 0.5]);
    assert_eq!(window_means(&[0.0, 1.0, 1.0, 0.0], 2), vec![0.0, 0.5, 1.0, 0.5]);
    assert_eq!(window_means(&[0.0, 1.0, 1.0, 0.0], 1), vec![0.0, 1.0, 1.0, 0.0]);
    assert_eq!(window_means(&[0.0, 1.0, 1.0, 0.0], 10), vec![0.0, 0.5, 2.0 / 3.0, 0.5]);
}

#[test]
fn summarise_over_runs_of_different_lengths() {
    let runs = vec![vec![1.0, 0.0, 1.0], vec![0.0, 0.0], vec![1.0]];
    let rows = summarise(&runs, 2);
    assert_eq!(rows.len(), 3);
    assert_eq!(rows.iter().map(|r| (r.episode, r.n)).collect::<Vec<_>>(), vec![(0, 3), (1, 2), (2, 1)]);

    // Episode 0: c = w = [1, 0, 1] → mean 2/3, sd = √(1/3), se = √(1/3)/√3 = 1/3.
    let first = &rows[0];
    assert!((first.cumulative.mean - 2.0 / 3.0).abs() < 1e-15);
    assert!((first.cumulative.se.unwrap_or(f64::NAN) - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(first.window, first.cumulative);
    // Episode 1: c = [1/2, 0], w (window 2) = [1/2, 0] → mean 1/4, se = (√(1/8))/√2 = 1/4.
    let second = &rows[1];
    assert_eq!(second.cumulative.mean, 0.25);
    assert!((second.cumulative.se.unwrap_or(f64::NAN) - 0.25).abs() < 1e-15);
    assert_eq!(second.window.mean, 0.25);
    // Episode 2: only run 0: c = 2/3, w = 1/2, no se.
    let third = &rows[2];
    assert_eq!(third.cumulative, Stats { mean: 2.0 / 3.0, se: None, n: 1 });
    assert_eq!(third.window, Stats { mean: 0.5, se: None, n: 1 });
}

#[test]
fn summarise_agrees_with_the_per_run_curves() {
    let runs: Vec<Vec<f64>> =
        (0..5).map(|r| (0..(50 + 7 * r)).map(|e| f64::from((e * (r + 3)) % 11) / 10.0).collect()).collect();
    let window = 8;
    let rows = summarise(&runs, window);
    let cumulative: Vec<Vec<f64>> = runs.iter().map(|run| cumulative_means(run)).collect();
    let windowed: Vec<Vec<f64>> = runs.iter().map(|run| window_means(run, window)).collect();
    let at = |curves: &[Vec<f64>], e: usize| -> Vec<f64> { curves.iter().filter_map(|c| c.get(e).copied()).collect() };
    assert_eq!(rows.len(), 78);
    for row in &rows {
        let e = row.episode as usize;
        assert_eq!(Some(row.cumulative), Stats::of(&at(&cumulative, e)), "episode {e}");
        assert_eq!(Some(row.window), Stats::of(&at(&windowed, e)), "episode {e}");
        assert_eq!(row.n, row.cumulative.n);
    }
}

#[test]
fn summarise_of_nothing_is_empty() {
    assert!(summarise(&[], 1000).is_empty());
    assert!(summarise(&[vec![], vec![]], 1000).is_empty());
    assert!(summarise_evals(&[]).is_empty());
}

#[test]
fn summarise_evals_groups_by_training_point() {
    let eval = |at_episode, mean_return, success_rate| EvalRow { at_episode, episodes: 100, mean_return, success_rate };
    let runs = vec![
        vec![eval(0, 1.0, 0.0), eval(500, 3.0, 0.5)],
        vec![eval(0, 3.0, 0.5), eval(500, 5.0, 1.0), eval(1000, 7.0, 1.0)],
    ];
    let rows = summarise_evals(&runs);
    assert_eq!(rows.iter().map(|r| (r.at_episode, r.n)).collect::<Vec<_>>(), vec![(0, 2), (500, 2), (1000, 1)]);
    // Two values a, b: se = |a − b| / 2.
    assert_eq!(rows[0].mean_return, Stats { mean: 2.0, se: Some(1.0), n: 2 });
    assert_eq!(rows[0].success_rate, Stats { mean: 0.25, se: Some(0.25), n: 2 });
    assert_eq!(rows[1].mean_return, Stats { mean: 4.0, se: Some(1.0), n: 2 });
    assert_eq!(rows[2].success_rate, Stats { mean: 1.0, se: None, n: 1 });
}

#[test]
fn episodes_round_trip_bit_exactly() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("runs").join(run_file_name(7));
    let rows = awkward_episodes();
    write_episodes(&path, &rows)?;
    let back = read_episodes(&path)?;
    assert_eq!(back.len(), rows.len());
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!(a.ret.to_bits(), b.ret.to_bits());
        assert_eq!(a.distance.map(f64::to_bits), b.distance.map(f64::to_bits));
        assert_eq!(
            (a.episode, &a.phase, a.success, a.decisions, a.frames),
            (b.episode, &b.phase, b.success, b.decisions, b.frames)
        );
    }
    assert_eq!(first_line(&path)?, EPISODE_HEADER);
    assert!(path.ends_with("runs/run-007.csv"));
    Ok(())
}

#[test]
fn episode_rows_are_written_as_specified() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("run-000.csv");
    let rows = vec![
        EpisodeRow { success: true, ..episode(0, "init", 50.0, None) },
        EpisodeRow { success: false, ..episode(1, "enac", -0.0, Some(0.1 + 0.2)) },
    ];
    write_episodes(&path, &rows)?;
    let expected = format!("{EPISODE_HEADER}\n0,init,50,1,,3,41\n1,enac,-0,0,0.30000000000000004,3,41\n");
    assert_eq!(fs::read_to_string(&path)?, expected);
    Ok(())
}

#[test]
fn evals_round_trip_bit_exactly() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("eval").join(run_file_name(12));
    let rows = awkward_evals();
    write_evals(&path, &rows)?;
    let back = read_evals(&path)?;
    assert_eq!(bits(back.iter().map(|r| r.mean_return)), bits(rows.iter().map(|r| r.mean_return)));
    assert_eq!(bits(back.iter().map(|r| r.success_rate)), bits(rows.iter().map(|r| r.success_rate)));
    assert_eq!(
        back.iter().map(|r| (r.at_episode, r.episodes)).collect::<Vec<_>>(),
        rows.iter().map(|r| (r.at_episode, r.episodes)).collect::<Vec<_>>()
    );
    assert_eq!(first_line(&path)?, EVAL_HEADER);
    Ok(())
}

#[test]
fn summaries_round_trip_bit_exactly() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("summary.csv");
    let stats = |i: usize, n| Stats {
        mean: AWKWARD[i % AWKWARD.len()],
        se: (n >= 2).then(|| AWKWARD[(i + 5) % AWKWARD.len()]),
        n,
    };
    let rows: Vec<SummaryRow> = (0..AWKWARD.len())
        .map(|i| {
            let n = if i < 5 { 20 } else { 1 };
            SummaryRow { episode: i as u64, n, cumulative: stats(i, n), window: stats(i + 2, n) }
        })
        .collect();
    write_summary(&path, &rows)?;
    let back = read_summary(&path)?;
    assert_eq!(back.len(), rows.len());
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!((a.episode, a.n), (b.episode, b.n));
        assert_eq!(stats_bits(&a.cumulative), stats_bits(&b.cumulative));
        assert_eq!(stats_bits(&a.window), stats_bits(&b.window));
    }
    assert_eq!(first_line(&path)?, SUMMARY_HEADER);
    Ok(())
}

#[test]
fn summary_rows_are_written_as_specified() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("summary.csv");
    write_summary(&path, &summarise(&[vec![1.0, 0.0], vec![0.0]], 1))?;
    assert_eq!(fs::read_to_string(&path)?, format!("{SUMMARY_HEADER}\n0,2,0.5,0.5,0.5,0.5\n1,1,0.5,,0,\n"));
    Ok(())
}

#[test]
fn eval_summaries_round_trip_bit_exactly() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("eval_summary.csv");
    let runs: Vec<Vec<EvalRow>> = (0..3)
        .map(|r| {
            awkward_evals()
                .into_iter()
                .skip(r)
                .map(|row| EvalRow { mean_return: row.mean_return / 7.0, ..row })
                .collect()
        })
        .collect();
    let rows = summarise_evals(&runs);
    assert_eq!(rows.iter().map(|r| r.n).collect::<Vec<_>>(), vec![1, 2, 3, 3, 3, 3, 3, 3]);
    write_eval_summary(&path, &rows)?;
    let back: Vec<EvalSummaryRow> = read_eval_summary(&path)?;
    assert_eq!(back.len(), rows.len());
    for (a, b) in rows.iter().zip(&back) {
        assert_eq!((a.at_episode, a.n), (b.at_episode, b.n));
        assert_eq!(stats_bits(&a.mean_return), stats_bits(&b.mean_return));
        assert_eq!(stats_bits(&a.success_rate), stats_bits(&b.success_rate));
    }
    assert_eq!(first_line(&path)?, EVAL_SUMMARY_HEADER);
    Ok(())
}

#[test]
fn a_truncated_last_row_is_an_error() -> TestResult {
    let dir = tempfile::tempdir()?;
    let whole = format!("{EPISODE_HEADER}\n0,init,1,1,,3,41\n1,init,0.5,0,,3,41\n");
    // Cut mid-row (too few fields), and cut inside the last field (no line ending).
    for cut in [whole.len() - 9, whole.len() - 2] {
        let path = file_with(dir.path(), "cut.csv", &whole[..cut])?;
        let (line, message) = csv_error(read_episodes(&path))?;
        assert_eq!(line, 3, "{message}");
    }
    let path = file_with(dir.path(), "cut.csv", &whole[..whole.len() - 9])?;
    let (_, message) = csv_error(read_episodes(&path))?;
    assert!(message.contains("expected 7 fields"), "{message}");
    Ok(())
}

#[test]
fn a_bad_number_names_its_column_and_line() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path =
        file_with(dir.path(), "bad.csv", &format!("{EPISODE_HEADER}\n0,init,1,1,,3,41\n1,sarsa,0.x5,0,,3,41\n"))?;
    let (line, message) = csv_error(read_episodes(&path))?;
    assert_eq!(line, 3);
    assert!(message.contains("`return`") && message.contains("0.x5"), "{message}");

    let path = file_with(dir.path(), "bad_eval.csv", &format!("{EVAL_HEADER}\n10,-3,0.5,0.5\n"))?;
    let (line, message) = csv_error(read_evals(&path))?;
    assert_eq!(line, 2);
    assert!(message.contains("`episodes`"), "{message}");

    let path = file_with(dir.path(), "bad_flag.csv", &format!("{EPISODE_HEADER}\n0,init,1,2,,3,41\n"))?;
    let (_, message) = csv_error(read_episodes(&path))?;
    assert!(message.contains("`success`"), "{message}");

    let path = file_with(dir.path(), "bad_se.csv", &format!("{SUMMARY_HEADER}\n0,2,0.5,,0.5,0.1\n"))?;
    let (line, message) = csv_error(read_summary(&path))?;
    assert_eq!(line, 2);
    assert!(message.contains("`cumulative_se`"), "{message}");
    Ok(())
}

#[test]
fn a_wrong_header_is_an_error() -> TestResult {
    let dir = tempfile::tempdir()?;
    let cases = [
        "episode,phase,return,success,distance,decisions\n0,init,1,1,,3\n".to_owned(),
        format!("{EVAL_HEADER}\n"),
        String::new(),
    ];
    for text in cases {
        let path = file_with(dir.path(), "header.csv", &text)?;
        let (line, message) = csv_error(read_episodes(&path))?;
        assert_eq!(line, 1, "{message}");
    }
    let path = file_with(dir.path(), "summary.csv", &format!("{EVAL_SUMMARY_HEADER}\n"))?;
    assert_eq!(csv_error(read_summary(&path))?.0, 1);
    let path = file_with(dir.path(), "eval_summary.csv", &format!("{SUMMARY_HEADER}\n"))?;
    assert_eq!(csv_error(read_eval_summary(&path))?.0, 1);
    Ok(())
}

#[test]
fn a_skipped_episode_is_an_error() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = file_with(dir.path(), "skip.csv", &format!("{EPISODE_HEADER}\n0,init,1,1,,3,41\n2,init,1,1,,3,41\n"))?;
    let (line, message) = csv_error(read_episodes(&path))?;
    assert_eq!(line, 3);
    assert!(message.contains("`episode`"), "{message}");
    let path = file_with(dir.path(), "late.csv", &format!("{EPISODE_HEADER}\n1,init,1,1,,3,41\n"))?;
    assert_eq!(csv_error(read_episodes(&path))?.0, 2);
    Ok(())
}

#[test]
fn an_unknown_phase_is_an_error() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path =
        file_with(dir.path(), "phase.csv", &format!("{EPISODE_HEADER}\n0,init,1,1,,3,41\n1,explore,1,1,,3,41\n"))?;
    let (line, message) = csv_error(read_episodes(&path))?;
    assert_eq!(line, 3);
    assert!(message.contains("`phase`") && message.contains("explore"), "{message}");
    Ok(())
}

#[test]
fn a_missing_file_is_an_io_error() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("absent.csv");
    match read_summary(&path) {
        Err(ExperimentError::Csv(CsvError::File(FileError { path: named, .. }))) => assert_eq!(named, path),
        other => return Err(format!("expected an I/O error, got {other:?}").into()),
    }
    Ok(())
}

#[test]
fn the_atomic_writer_leaves_no_tmp_file() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("out.txt");
    write_atomically(&path, |out| out.write_all(b"first"))?;
    write_atomically(&path, |out| out.write_all(b"second"))?;
    assert_eq!(fs::read_to_string(&path)?, "second");
    let names: Vec<_> =
        fs::read_dir(dir.path())?.map(|entry| entry.map(|e| e.file_name())).collect::<Result<_, _>>()?;
    assert_eq!(names, vec![std::ffi::OsString::from("out.txt")]);
    Ok(())
}

#[test]
fn a_failing_writer_leaves_the_old_target_intact() -> TestResult {
    let dir = tempfile::tempdir()?;
    let path = dir.path().join("summary.csv");
    fs::write(&path, "old content\n")?;
    let result = write_atomically(&path, |out| {
        out.write_all(b"half a new fi")?;
        Err(io::Error::other("disk on fire"))
    });
    match result {
        Err(FileError { cause, .. }) => assert_eq!(cause.to_string(), "disk on fire"),
        other => return Err(format!("expected an I/O error, got {other:?}").into()),
    }
    assert_eq!(fs::read_to_string(&path)?, "old content\n");
    assert!(!dir.path().join("summary.csv.tmp").exists());
    Ok(())
}

#[test]
fn twenty_long_runs_summarise_and_round_trip() -> TestResult {
    let (runs_count, episodes) = (20u32, 20_000u32);
    let runs: Vec<Vec<f64>> = (0..runs_count)
        .map(|r| (0..episodes).map(|e| f64::from(u8::from((e * 7 + r * 13) % 10 < 3))).collect())
        .collect();
    let rows = summarise(&runs, 1000);
    assert_eq!(rows.len(), episodes as usize);
    assert!((rows[episodes as usize - 1].cumulative.mean - 0.3).abs() < 1e-3);

    let dir = tempfile::tempdir()?;
    let rows_out: Vec<EpisodeRow> = (0..episodes)
        .map(|e| episode(u64::from(e), "fixed-sarsa", f64::from(e) / 3.0, Some(f64::from(e) / 7.0)))
        .collect();
    let path = dir.path().join("run-000.csv");
    write_episodes(&path, &rows_out)?;
    assert_eq!(read_episodes(&path)?, rows_out);
    Ok(())
}

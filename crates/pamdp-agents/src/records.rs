//! A training run's records: one row per training episode (`runs/run-NNN.csv`, `pamdp train
//! --out`) and one per greedy evaluation (`eval/run-NNN.csv`) — the one per-episode format of
//! every command — and the per-episode metric the paper plots.

use std::io::{self, Write};
use std::path::Path;

use pamdp_core::{EpisodeRecord, EvalSummary};
use pamdp_domains::Domain;
use serde::{Deserialize, Serialize};

use crate::csv_table::{CsvError, Fields, parse_table, write_header, write_optional};
use crate::files::{FileError, MAX_TABLE_BYTES, read_limited, write_atomically};
use crate::registry;

/// Which per-episode metric the paper plots for a domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The goal indicator: 1 for an episode that ended in a goal, else 0 (Goal).
    Goal,
    /// The fraction of the level's distance covered, which is the return (Platform).
    Distance,
    /// The success indicator of the later literature's domains, as HyAR and H-PPO report them:
    /// 1 for an episode that ended in the task's success (a goal, the target reached or the
    /// point caught), else 0.
    Success,
}

impl Metric {
    /// The metric the paper plots for `domain` (`docs/algorithms.md` §9.1).
    pub fn for_domain(domain: Domain) -> Self {
        match domain {
            Domain::Goal => Metric::Goal,
            Domain::Platform => Metric::Distance,
            Domain::Moving | Domain::Sliding | Domain::HardGoal | Domain::CatchPoint | Domain::HardMove => {
                Metric::Success
            }
        }
    }

    /// The metric's name in configs and reports: `goal`, `distance` or `success`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Goal => "goal",
            Metric::Distance => "distance",
            Metric::Success => "success",
        }
    }
}

/// One row of `runs/run-NNN.csv`: one training episode.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeRow {
    /// The 0-based index of the training episode.
    pub episode: u64,
    /// The phase's label (the learner family's, e.g. `init` or `enac`).
    pub phase: &'static str,
    /// The undiscounted return.
    pub ret: f64,
    /// Whether the episode ended in the task's success.
    pub success: bool,
    /// The Platform distance fraction; `None` for Goal.
    pub distance: Option<f64>,
    /// The number of decisions.
    pub decisions: u32,
    /// The number of simulator frames.
    pub frames: u64,
}

impl EpisodeRow {
    /// The row for a learner's episode record: the distance is the return for
    /// [`Metric::Distance`] and absent for [`Metric::Goal`].
    pub fn from_record(record: &EpisodeRecord, metric: Metric) -> Self {
        Self {
            episode: record.episode,
            phase: record.phase,
            ret: record.ret,
            success: record.success,
            distance: match metric {
                Metric::Goal | Metric::Success => None,
                Metric::Distance => Some(record.ret),
            },
            decisions: record.decisions,
            frames: record.frames,
        }
    }

    /// The episode's value of `metric`: 1 or 0 for [`Metric::Goal`] and [`Metric::Success`]; the
    /// distance (or the return when the row has none) for [`Metric::Distance`].
    pub fn metric(&self, metric: Metric) -> f64 {
        match metric {
            Metric::Goal | Metric::Success => f64::from(u8::from(self.success)),
            Metric::Distance => self.distance.unwrap_or(self.ret),
        }
    }
}

/// One row of `eval/run-NNN.csv`: a greedy evaluation during training.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalRow {
    /// The number of training episodes completed before the evaluation.
    pub at_episode: u64,
    /// The number of evaluation episodes.
    pub episodes: u64,
    /// The mean undiscounted return over the evaluation episodes.
    pub mean_return: f64,
    /// The fraction of evaluation episodes that ended in success.
    pub success_rate: f64,
}

impl EvalRow {
    /// The row for a greedy evaluation made after `at_episode` training episodes.
    pub fn from_summary(at_episode: u64, summary: &EvalSummary) -> Self {
        Self {
            at_episode,
            episodes: summary.episodes,
            mean_return: summary.mean_return,
            success_rate: summary.success_rate,
        }
    }
}

/// The header of `runs/run-NNN.csv`.
const EPISODE_HEADER: [&str; 7] = ["episode", "phase", "return", "success", "distance", "decisions", "frames"];

/// The header of `eval/run-NNN.csv`.
const EVAL_HEADER: [&str; 4] = ["at_episode", "episodes", "mean_return", "success_rate"];

/// A phase label that files written before the fixed-parameter baseline's phase was named
/// `fixed-sarsa` use for it; read as written.
const EARLIER_PHASE_LABELS: [&str; 1] = ["sarsa"];

/// The file name of run `run`'s CSV files: `run-007.csv` (three digits at least).
pub fn run_file_name(run: usize) -> String {
    format!("run-{run:03}.csv")
}

/// Writes the training episodes of one run to `path` (atomically).
pub fn write_episodes(path: &Path, rows: &[EpisodeRow]) -> Result<(), FileError> {
    write_atomically(path, |out| write_episodes_to(out, rows))
}

/// Writes the rows of a runs file (header first) to `out`.
pub fn write_episodes_to(out: &mut dyn Write, rows: &[EpisodeRow]) -> io::Result<()> {
    write_header(out, &EPISODE_HEADER)?;
    rows.iter().try_for_each(|row| write_episode_row(out, row))
}

/// Writes one row of a runs file.
fn write_episode_row(out: &mut dyn Write, row: &EpisodeRow) -> io::Result<()> {
    write!(out, "{},{},{},{},", row.episode, row.phase, row.ret, u8::from(row.success))?;
    write_optional(out, row.distance)?;
    writeln!(out, ",{},{}", row.decisions, row.frames)
}

/// Reads a runs file: episodes must be numbered 0, 1, 2, … and phases must be known.
pub fn read_episodes(path: &Path) -> Result<Vec<EpisodeRow>, CsvError> {
    let bytes = read_limited(path, MAX_TABLE_BYTES).map_err(|e| FileError::new(path, e))?;
    parse_episodes(&bytes, path)
}

/// [`read_episodes`] of a runs file's contents; `path` names it in errors.
pub fn parse_episodes(bytes: &[u8], path: &Path) -> Result<Vec<EpisodeRow>, CsvError> {
    let mut expected_episode = 0u64;
    parse_table(bytes, path, &EPISODE_HEADER, |fields| {
        let row = parse_episode_row(fields)?;
        if row.episode != expected_episode {
            return Err(
                fields.error(format!("column `episode`: expected episode {expected_episode}, found {}", row.episode))
            );
        }
        expected_episode += 1;
        Ok(row)
    })
}

/// Parses the fields of one runs-file row.
fn parse_episode_row(fields: &Fields<'_, 7>) -> Result<EpisodeRow, CsvError> {
    Ok(EpisodeRow {
        episode: fields.number(0)?,
        phase: phase(fields, 1)?,
        ret: fields.number(2)?,
        success: fields.flag(3)?,
        distance: fields.optional_number(4)?,
        decisions: fields.number(5)?,
        frames: fields.number(6)?,
    })
}

/// Writes the greedy evaluations of one run to `path` (atomically).
pub fn write_evals(path: &Path, rows: &[EvalRow]) -> Result<(), FileError> {
    write_atomically(path, |out| write_evals_to(out, rows))
}

/// Writes the rows of an evaluations file (header first) to `out`.
pub fn write_evals_to(out: &mut dyn Write, rows: &[EvalRow]) -> io::Result<()> {
    write_header(out, &EVAL_HEADER)?;
    rows.iter().try_for_each(|row| {
        writeln!(out, "{},{},{},{}", row.at_episode, row.episodes, row.mean_return, row.success_rate)
    })
}

/// Reads an evaluations file.
pub fn read_evals(path: &Path) -> Result<Vec<EvalRow>, CsvError> {
    let bytes = read_limited(path, MAX_TABLE_BYTES).map_err(|e| FileError::new(path, e))?;
    parse_evals(&bytes, path)
}

/// [`read_evals`] of an evaluations file's contents; `path` names it in errors.
pub fn parse_evals(bytes: &[u8], path: &Path) -> Result<Vec<EvalRow>, CsvError> {
    parse_table(bytes, path, &EVAL_HEADER, |fields| {
        Ok(EvalRow {
            at_episode: fields.number(0)?,
            episodes: fields.number(1)?,
            mean_return: fields.number(2)?,
            success_rate: fields.number(3)?,
        })
    })
}

/// Column `column` as a phase label some family's learners write (or an earlier label).
fn phase<const N: usize>(fields: &Fields<'_, N>, column: usize) -> Result<&'static str, CsvError> {
    let value = fields.text(column);
    if let Some(label) = registry::phases().chain(EARLIER_PHASE_LABELS).find(|&label| label == value) {
        return Ok(label);
    }
    let known: Vec<&str> = registry::phases().collect();
    Err(fields.error(format!(
        "column `{}`: unknown phase `{value}` (expected one of {})",
        fields.name(column),
        known.join(", ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(phase: &'static str, ret: f64, success: bool) -> EpisodeRecord {
        EpisodeRecord { episode: 4, phase, ret, success, decisions: 7, frames: 90 }
    }

    #[test]
    fn metric_follows_the_domain_and_has_its_name() {
        assert_eq!(Metric::for_domain(Domain::Goal), Metric::Goal);
        assert_eq!(Metric::for_domain(Domain::Platform), Metric::Distance);
        assert_eq!(Metric::Goal.name(), "goal");
        assert_eq!(Metric::Distance.name(), "distance");
        assert_eq!(Metric::for_domain(Domain::HardMove), Metric::Success);
        assert_eq!(Metric::Success.name(), "success");
    }

    #[test]
    fn metric_serialises_in_kebab_case() {
        assert_eq!(serde_json::to_string(&Metric::Distance).ok().as_deref(), Some("\"distance\""));
        assert_eq!(serde_json::from_str::<Metric>("\"goal\"").ok(), Some(Metric::Goal));
    }

    #[test]
    fn rows_from_records_carry_the_distance_only_for_platform() {
        let goal = EpisodeRow::from_record(&record("enac", 50.0, true), Metric::Goal);
        assert_eq!(goal.phase, "enac");
        assert_eq!(goal.distance, None);
        assert_eq!((goal.episode, goal.decisions, goal.frames), (4, 7, 90));
        assert_eq!(goal.metric(Metric::Goal), 1.0);

        let platform = EpisodeRow::from_record(&record("relearn", 0.25, false), Metric::Distance);
        assert_eq!(platform.distance, Some(0.25));
        assert_eq!(platform.metric(Metric::Distance), 0.25);
        assert_eq!(platform.metric(Metric::Goal), 0.0);
    }

    #[test]
    fn the_distance_metric_falls_back_to_the_return() {
        let row = EpisodeRow::from_record(&record("init", 0.5, false), Metric::Goal);
        assert_eq!(row.metric(Metric::Distance), 0.5);
    }

    #[test]
    fn eval_rows_come_from_greedy_summaries() {
        let summary = EvalSummary { episodes: 100, mean_return: 0.7, success_rate: 0.4, mean_decisions: 12.0 };
        let row = EvalRow::from_summary(2000, &summary);
        assert_eq!(row, EvalRow { at_episode: 2000, episodes: 100, mean_return: 0.7, success_rate: 0.4 });
    }

    #[test]
    fn run_file_names_are_zero_padded_to_three_digits() {
        assert_eq!(run_file_name(0), "run-000.csv");
        assert_eq!(run_file_name(7), "run-007.csv");
        assert_eq!(run_file_name(123), "run-123.csv");
        assert_eq!(run_file_name(1234), "run-1234.csv");
    }
}

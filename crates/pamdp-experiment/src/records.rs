//! Per-episode records and greedy evaluations of one run, their CSV files
//! (`runs/run-NNN.csv`, `eval/run-NNN.csv`) and the atomic writer every result file goes through.
//!
//! Numbers are written with Rust's `{}` Display (shortest round-trip for `f64`), so a write → read
//! round trip is bit-exact. Reading is strict: a wrong header, a row with too few or too many
//! fields or without its line ending (a file cut off), an unparsable field or an out-of-order row
//! is an [`ExperimentError::Csv`] naming the line and the column.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use pamdp_domains::Domain;
use pamdp_linear::{EpisodeRecord, EvalSummary, Phase};
use serde::{Deserialize, Serialize};

use crate::ExperimentError;

/// Which per-episode metric the paper plots for a domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The goal indicator: 1 for an episode that ended in a goal, else 0 (Goal).
    Goal,
    /// The fraction of the level's distance covered, which is the return (Platform).
    Distance,
}

impl Metric {
    /// The metric the paper plots for `domain` (`algorithms.md` §9.1).
    pub fn for_domain(domain: Domain) -> Self {
        match domain {
            Domain::Goal => Metric::Goal,
            Domain::Platform => Metric::Distance,
        }
    }

    /// The metric's name in configs and reports: `goal` or `distance`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Goal => "goal",
            Metric::Distance => "distance",
        }
    }
}

/// One row of `runs/run-NNN.csv`: one training episode.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeRow {
    /// The 0-based index of the training episode.
    pub episode: u64,
    /// The phase's name (`pamdp_linear::Phase::as_str`).
    pub phase: String,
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
            phase: record.phase.as_str().to_owned(),
            ret: record.ret,
            success: record.success,
            distance: match metric {
                Metric::Goal => None,
                Metric::Distance => Some(record.ret),
            },
            decisions: record.decisions,
            frames: record.frames,
        }
    }

    /// The episode's value of `metric`: 1 or 0 for [`Metric::Goal`]; the distance (or the return
    /// when the row has none) for [`Metric::Distance`].
    pub fn metric(&self, metric: Metric) -> f64 {
        match metric {
            Metric::Goal => f64::from(u8::from(self.success)),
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

/// The phases a runs file may name.
const PHASES: [Phase; 4] = [Phase::Init, Phase::Enac, Phase::Relearn, Phase::Sarsa];

/// The file name of run `run`'s CSV files: `run-007.csv` (three digits at least).
pub fn run_file_name(run: usize) -> String {
    format!("run-{run:03}.csv")
}

/// Writes the training episodes of one run to `path` (atomically).
pub fn write_episodes(path: &Path, rows: &[EpisodeRow]) -> Result<(), ExperimentError> {
    write_atomically(path, |out| {
        write_header(out, &EPISODE_HEADER)?;
        rows.iter().try_for_each(|row| write_episode_row(out, row))
    })
}

/// Writes one row of a runs file.
fn write_episode_row(out: &mut dyn Write, row: &EpisodeRow) -> io::Result<()> {
    write!(out, "{},{},{},{},", row.episode, row.phase, row.ret, u8::from(row.success))?;
    write_optional(out, row.distance)?;
    writeln!(out, ",{},{}", row.decisions, row.frames)
}

/// Reads a runs file: episodes must be numbered 0, 1, 2, … and phases must be known.
pub fn read_episodes(path: &Path) -> Result<Vec<EpisodeRow>, ExperimentError> {
    let mut expected_episode = 0u64;
    read_table(path, &EPISODE_HEADER, |fields| {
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
fn parse_episode_row(fields: &Fields<'_, 7>) -> Result<EpisodeRow, ExperimentError> {
    Ok(EpisodeRow {
        episode: fields.number(0)?,
        phase: fields.phase(1)?.to_owned(),
        ret: fields.number(2)?,
        success: fields.flag(3)?,
        distance: fields.optional_number(4)?,
        decisions: fields.number(5)?,
        frames: fields.number(6)?,
    })
}

/// Writes the greedy evaluations of one run to `path` (atomically).
pub fn write_evals(path: &Path, rows: &[EvalRow]) -> Result<(), ExperimentError> {
    write_atomically(path, |out| {
        write_header(out, &EVAL_HEADER)?;
        rows.iter().try_for_each(|row| {
            writeln!(out, "{},{},{},{}", row.at_episode, row.episodes, row.mean_return, row.success_rate)
        })
    })
}

/// Reads an evaluations file.
pub fn read_evals(path: &Path) -> Result<Vec<EvalRow>, ExperimentError> {
    read_table(path, &EVAL_HEADER, |fields| {
        Ok(EvalRow {
            at_episode: fields.number(0)?,
            episodes: fields.number(1)?,
            mean_return: fields.number(2)?,
            success_rate: fields.number(3)?,
        })
    })
}

/// Writes `path` atomically: `write` fills a buffered writer on `<path>.tmp`, which is synced and renamed.
///
/// Creates the parent directory if needed. On any failure (including one of `write`'s) the
/// temporary file is removed and an existing `path` is left untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), ExperimentError> {
    create_parent_dir(path)?;
    let tmp = tmp_path(path);
    let result =
        write_synced(&tmp, write).and_then(|()| fs::rename(&tmp, path).map_err(|e| ExperimentError::io(path, e)));
    if result.is_err() {
        // Best-effort clean-up: the error being returned is the one that matters.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `<path>.tmp`, in the same directory as `path`.
fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".tmp");
    PathBuf::from(name)
}

/// Creates the directory `path` lies in, if it has one and it does not exist.
fn create_parent_dir(path: &Path) -> Result<(), ExperimentError> {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => {
            fs::create_dir_all(parent).map_err(|e| ExperimentError::io(parent, e))
        }
        _ => Ok(()),
    }
}

/// Creates `tmp`, lets `write` fill it through a buffer, flushes and syncs it to disk.
fn write_synced(tmp: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), ExperimentError> {
    let io_error = |e| ExperimentError::io(tmp, e);
    let mut out = BufWriter::new(File::create(tmp).map_err(io_error)?);
    write(&mut out).map_err(io_error)?;
    let file = out.into_inner().map_err(|e| io_error(e.into_error()))?;
    file.sync_all().map_err(io_error)
}

/// Writes a CSV header line.
pub(crate) fn write_header(out: &mut dyn Write, header: &[&str]) -> io::Result<()> {
    writeln!(out, "{}", header.join(","))
}

/// Writes an optional number: its Display, or nothing for `None`.
pub(crate) fn write_optional(out: &mut dyn Write, value: Option<f64>) -> io::Result<()> {
    match value {
        Some(value) => write!(out, "{value}"),
        None => Ok(()),
    }
}

/// The fields of one data row of a CSV file with `N` columns, with what error messages need.
pub(crate) struct Fields<'a, const N: usize> {
    /// The file.
    path: &'a Path,
    /// The 1-based line number.
    line: u64,
    /// The column names.
    header: &'a [&'a str; N],
    /// The row, with exactly `N` fields.
    record: &'a csv::StringRecord,
}

impl<const N: usize> Fields<'_, N> {
    /// A CSV error on this row.
    pub(crate) fn error(&self, message: String) -> ExperimentError {
        ExperimentError::Csv { path: self.path.to_path_buf(), line: self.line, message }
    }

    /// The name of column `column`.
    pub(crate) fn name(&self, column: usize) -> &str {
        self.header[column]
    }

    fn value(&self, column: usize) -> &str {
        self.record.get(column).unwrap_or_default()
    }

    /// Column `column` parsed as a number of type `T`.
    pub(crate) fn number<T: FromStr>(&self, column: usize) -> Result<T, ExperimentError> {
        let value = self.value(column);
        value.parse().map_err(|_| {
            self.error(format!(
                "column `{}`: `{value}` is not a valid {}",
                self.header[column],
                std::any::type_name::<T>()
            ))
        })
    }

    /// Column `column` as an optional number: empty is `None`.
    pub(crate) fn optional_number(&self, column: usize) -> Result<Option<f64>, ExperimentError> {
        if self.value(column).is_empty() { Ok(None) } else { self.number(column).map(Some) }
    }

    /// Column `column` as a flag written `0` or `1`.
    fn flag(&self, column: usize) -> Result<bool, ExperimentError> {
        match self.value(column) {
            "0" => Ok(false),
            "1" => Ok(true),
            other => Err(self.error(format!("column `{}`: `{other}` is neither 0 nor 1", self.header[column]))),
        }
    }

    /// Column `column` as a phase name (`init`, `enac`, `relearn` or `sarsa`).
    fn phase(&self, column: usize) -> Result<&str, ExperimentError> {
        let value = self.value(column);
        PHASES.iter().map(|phase| phase.as_str()).find(|name| *name == value).ok_or_else(|| {
            self.error(format!(
                "column `{}`: unknown phase `{value}` (expected init, enac, relearn or sarsa)",
                self.header[column]
            ))
        })
    }
}

/// Reads the CSV file `path` (with the `csv` crate), checks its header is exactly `header` and
/// parses every data row with `parse_row`. Every line, the last included, must end with a line
/// ending, so a file cut off inside its last field is an error too.
pub(crate) fn read_table<const N: usize, T>(
    path: &Path,
    header: &[&str; N],
    mut parse_row: impl FnMut(&Fields<'_, N>) -> Result<T, ExperimentError>,
) -> Result<Vec<T>, ExperimentError> {
    let bytes = fs::read(path).map_err(|e| ExperimentError::io(path, e))?;
    let csv_error = |line, message: String| ExperimentError::Csv { path: path.to_path_buf(), line, message };
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() as u64;
    if bytes.is_empty() {
        return Err(csv_error(1, "the file is empty (no header)".to_owned()));
    }
    let cut_off = !bytes.ends_with(b"\n");
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(bytes.as_slice());
    let mut rows = Vec::with_capacity(usize::try_from(lines).unwrap_or(0));
    let mut record = csv::StringRecord::new();
    let mut line = 0;
    loop {
        let more = reader.read_record(&mut record).map_err(|e| {
            let at = e.position().map_or(line + 1, |p| p.line());
            csv_error(at, format!("not a valid CSV row: {e}"))
        })?;
        if !more {
            break;
        }
        line = record.position().map_or(line + 1, |p| p.line());
        let hint = if cut_off && line > lines { " (the file is cut off)" } else { "" };
        if line == 1 {
            if record.iter().ne(header.iter().copied()) {
                let found = record.iter().collect::<Vec<_>>().join(",");
                return Err(csv_error(1, format!("expected the header `{}`, found `{found}`{hint}", header.join(","))));
            }
            continue;
        }
        if record.len() != N {
            let message = format!("expected {N} fields ({}), found {}{hint}", header.join(","), record.len());
            return Err(csv_error(line, message));
        }
        if !hint.is_empty() {
            return Err(csv_error(line, "the row has no line ending (the file is cut off)".to_owned()));
        }
        rows.push(parse_row(&Fields { path, line, header, record: &record })?);
    }
    if line == 0 {
        return Err(csv_error(1, "the file is empty (no header)".to_owned()));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(phase: Phase, ret: f64, success: bool) -> EpisodeRecord {
        EpisodeRecord { episode: 4, phase, ret, success, decisions: 7, frames: 90 }
    }

    #[test]
    fn metric_follows_the_domain_and_has_its_name() {
        assert_eq!(Metric::for_domain(Domain::Goal), Metric::Goal);
        assert_eq!(Metric::for_domain(Domain::Platform), Metric::Distance);
        assert_eq!(Metric::Goal.name(), "goal");
        assert_eq!(Metric::Distance.name(), "distance");
    }

    #[test]
    fn metric_serialises_in_kebab_case() {
        assert_eq!(serde_json::to_string(&Metric::Distance).ok().as_deref(), Some("\"distance\""));
        assert_eq!(serde_json::from_str::<Metric>("\"goal\"").ok(), Some(Metric::Goal));
    }

    #[test]
    fn rows_from_records_carry_the_distance_only_for_platform() {
        let goal = EpisodeRow::from_record(&record(Phase::Enac, 50.0, true), Metric::Goal);
        assert_eq!(goal.phase, "enac");
        assert_eq!(goal.distance, None);
        assert_eq!((goal.episode, goal.decisions, goal.frames), (4, 7, 90));
        assert_eq!(goal.metric(Metric::Goal), 1.0);

        let platform = EpisodeRow::from_record(&record(Phase::Relearn, 0.25, false), Metric::Distance);
        assert_eq!(platform.distance, Some(0.25));
        assert_eq!(platform.metric(Metric::Distance), 0.25);
        assert_eq!(platform.metric(Metric::Goal), 0.0);
    }

    #[test]
    fn the_distance_metric_falls_back_to_the_return() {
        let row = EpisodeRow::from_record(&record(Phase::Init, 0.5, false), Metric::Goal);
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

    #[test]
    fn the_tmp_file_sits_beside_the_target() {
        assert_eq!(tmp_path(Path::new("out/runs/run-001.csv")), PathBuf::from("out/runs/run-001.csv.tmp"));
    }
}

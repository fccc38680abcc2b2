//! Hyper-parameter sweeps: an experiment config's `[sweep]` table, a grid of preset overrides,
//! expanded into one experiment per point of the grid.
//!
//! ```toml
//! [sweep]                                  # every list is an axis of the grid
//! algorithm.q_optimiser.lr = [0.001, 0.0001]
//! algorithm.param_optimiser.lr = [0.0001, 0.00001]
//! ```
//!
//! Each point is a normal experiment — the config with the point's values added to its
//! `[overrides]` — run into `DIR/<point>/`, where `<point>` joins the paths and values
//! (`algorithm.param_optimiser.lr=0.0001,algorithm.q_optimiser.lr=0.001`; axes in the order of
//! their paths). `DIR/sweep.json` records the grid, and once the points have run,
//! `DIR/sweep.csv` and `DIR/report.md` compare them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::config::{CliOverrides, ExperimentConfig, ResolvedConfig, config_error};
use crate::error::ExperimentError;
use crate::experiment::{Progress, RunReport, RunRequest, run_experiments};
use crate::figures::{MethodCurves, PlotMetric, draw_metric};
use crate::summary::Stats;
use pamdp_agents::files::{MAX_TEXT_BYTES, read_text_limited, write_atomically};

/// The file recording a sweep's grid in its directory.
pub const SWEEP_FILE: &str = "sweep.json";
/// The sweep's comparison table.
pub const SWEEP_CSV: &str = "sweep.csv";
/// The sweep's report.
pub const SWEEP_REPORT: &str = "report.md";

/// The value of `sweep.json`'s `format` field.
const FORMAT: &str = "pamdp-sweep";

/// The most points a grid may have.
pub const MAX_POINTS: usize = 10_000;

/// One axis of a grid: a preset field (by its path) and the values it takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The field's path in the preset, e.g. `algorithm.q_optimiser.lr`.
    pub path: String,
    /// Its values (at least one).
    pub values: Vec<Value>,
}

/// One point of a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPoint {
    /// The point's name, also its directory: `path=value` for every axis, joined by commas.
    pub name: String,
    /// The value of every axis at this point, in the axes' order.
    pub values: Vec<Value>,
}

/// A config's `[sweep]` table as a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// The axes, in the order of their paths.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// The grid of a `[sweep]` table: every list in it (at any depth) is an axis; the error
    /// names the offending key (`sweep.…`).
    pub fn from_table(table: &toml::Table) -> Result<Self, String> {
        let mut axes = Vec::new();
        collect_axes(table, "", &mut axes)?;
        let size = axes.iter().try_fold(1usize, |n, axis| n.checked_mul(axis.values.len()));
        if size.is_none_or(|n| n > MAX_POINTS) {
            return Err(format!("key `sweep`: the grid has more than {MAX_POINTS} points"));
        }
        Ok(Self { axes })
    }

    /// Every point of the grid, the first axis varying slowest.
    pub fn points(&self) -> Vec<SweepPoint> {
        let mut points = vec![Vec::<Value>::new()];
        for axis in &self.axes {
            points = points
                .into_iter()
                .flat_map(|point| {
                    axis.values.iter().map(move |value| {
                        let mut next = point.clone();
                        next.push(value.clone());
                        next
                    })
                })
                .collect();
        }
        points
            .into_iter()
            .map(|values| {
                let name = self
                    .axes
                    .iter()
                    .zip(&values)
                    .map(|(axis, value)| format!("{}={}", axis.path, value_text(value)))
                    .collect::<Vec<_>>()
                    .join(",");
                SweepPoint { name, values }
            })
            .collect()
    }
}

/// Walks `table`, adding an axis for every list, whose path is `prefix` and the keys to it.
fn collect_axes(table: &toml::Table, prefix: &str, axes: &mut Vec<Axis>) -> Result<(), String> {
    for (key, value) in table {
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        match value {
            toml::Value::Table(inner) => collect_axes(inner, &path, axes)?,
            toml::Value::Array(values) if values.is_empty() => {
                return Err(format!("key `sweep.{path}`: an empty list of values"));
            }
            toml::Value::Array(values) => {
                let values = values
                    .iter()
                    .map(|v| serde_json::to_value(v).map_err(|e| format!("key `sweep.{path}`: {e}")))
                    .collect::<Result<Vec<_>, _>>()?;
                for (i, value) in values.iter().enumerate() {
                    let text = value_text(value);
                    if text.is_empty() || text.contains(['/', '\0', ',']) || text == "." || text == ".." {
                        return Err(format!("key `sweep.{path}`: the value `{text}` cannot name a directory"));
                    }
                    if values[..i].contains(value) {
                        return Err(format!("key `sweep.{path}`: the value `{text}` is listed twice"));
                    }
                }
                axes.push(Axis { path, values });
            }
            other => {
                return Err(format!(
                    "key `sweep.{path}`: expected a list of values (e.g. [0.001, 0.0001]), found {}",
                    other.type_str()
                ));
            }
        }
    }
    Ok(())
}

/// A value as it appears in a point's name: numbers and booleans as written, strings without
/// quotes, lists as `[a;b]`, tables as compact JSON.
fn value_text(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Array(items) => format!("[{}]", items.iter().map(value_text).collect::<Vec<_>>().join(";")),
        Value::Object(_) => value.to_string().replace(',', ";"),
        other => other.to_string(),
    }
}

/// A sweep with every point resolved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolvedSweep {
    /// The experiment's name (its results directory, `results/NAME`, holds the points).
    pub name: String,
    /// The method's name.
    pub label: String,
    /// The grid.
    pub grid: Grid,
    /// The points, each with its experiment (named `NAME/<point>`, labelled `<point>`).
    pub points: Vec<(SweepPoint, ResolvedConfig)>,
}

/// What an experiment config describes: one experiment, or a sweep of them.
#[derive(Debug, Clone, PartialEq)]
pub enum Experiment {
    /// A config without `[sweep]`.
    Single(Box<ResolvedConfig>),
    /// A config with `[sweep]`.
    Sweep(ResolvedSweep),
}

impl Experiment {
    /// Reads and resolves the config file `path` (every point of a sweep).
    pub fn load(path: &Path, cli: CliOverrides) -> Result<Self, ExperimentError> {
        let text = read_text_limited(path, MAX_TEXT_BYTES).map_err(|e| ExperimentError::io(path, e))?;
        Self::from_toml(&text, path, cli)
    }

    /// Parses and resolves a config given as TOML text; `path` names it in errors.
    pub fn from_toml(text: &str, path: &Path, cli: CliOverrides) -> Result<Self, ExperimentError> {
        let config: ExperimentConfig = toml::from_str(text).map_err(|e| config_error(path, e.to_string()))?;
        Self::resolve(config, path, cli)
    }

    /// Resolves a parsed config (every point of a sweep); `path` names it in errors.
    pub fn resolve(mut config: ExperimentConfig, path: &Path, cli: CliOverrides) -> Result<Self, ExperimentError> {
        if config.sweep.is_empty() {
            return config.resolve(path, cli).map(|c| Self::Single(Box::new(c)));
        }
        let err = |message: String| config_error(path, message);
        let grid = Grid::from_table(&std::mem::take(&mut config.sweep)).map_err(err)?;
        let label = config.label.clone().unwrap_or_else(|| config.name.clone());
        let mut points = Vec::new();
        for point in grid.points() {
            let mut sub = config.clone();
            for (axis, value) in grid.axes.iter().zip(&point.values) {
                insert_override(&mut sub.overrides, &axis.path, value)
                    .map_err(|message| err(format!("key `sweep.{}`: {message}", axis.path)))?;
            }
            sub.name = format!("{}/{}", config.name, point.name);
            sub.label = Some(point.name.clone());
            let resolved = sub
                .resolve(path, cli)
                .map_err(|e| err(format!("sweep point `{}`: {}", point.name, inner_message(&e))))?;
            points.push((point, resolved));
        }
        Ok(Self::Sweep(ResolvedSweep { name: config.name, label, grid, points }))
    }
}

/// An error's message without the config path it starts with.
fn inner_message(e: &ExperimentError) -> String {
    match e {
        ExperimentError::Config { message, .. } => message.clone(),
        other => other.to_string(),
    }
}

/// Sets `path` (dotted) to `value` in `overrides`, creating tables on the way; a path the
/// overrides already set is refused.
fn insert_override(overrides: &mut toml::Table, path: &str, value: &Value) -> Result<(), String> {
    let value: toml::Value = serde_json::from_value(value.clone()).map_err(|e| e.to_string())?;
    let mut keys: Vec<&str> = path.split('.').collect();
    let Some(last) = keys.pop() else { return Err("an empty path".into()) };
    let mut table = overrides;
    for key in keys {
        let entry = table.entry(key.to_owned()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry.as_table_mut().ok_or_else(|| format!("`overrides` sets `{key}` to a value, not a table"))?;
    }
    if table.contains_key(last) {
        return Err("also set in `overrides`; a field is either swept or overridden".into());
    }
    table.insert(last.to_owned(), value);
    Ok(())
}

/// `sweep.json`: the grid a sweep directory holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    format: String,
    name: String,
    label: String,
    grid: Grid,
    points: Vec<SweepPoint>,
}

impl ResolvedSweep {
    /// The results directory of point `point` of the sweep in `dir`.
    pub fn point_dir(dir: &Path, point: &SweepPoint) -> PathBuf {
        dir.join(&point.name)
    }

    /// Makes `dir` this sweep's directory: writes `sweep.json`, or checks the one there (another
    /// sweep's is refused unless `force`, which replaces it; each point's directory is then
    /// checked, or cleared, as `pamdp run` does).
    pub fn open(&self, dir: &Path, force: bool) -> Result<(), ExperimentError> {
        let file = SweepFile {
            format: FORMAT.to_owned(),
            name: self.name.clone(),
            label: self.label.clone(),
            grid: self.grid.clone(),
            points: self.points.iter().map(|(p, _)| p.clone()).collect(),
        };
        let path = dir.join(SWEEP_FILE);
        if let Some(existing) = read_sweep_file(dir)?
            && existing != file
            && !force
        {
            return Err(ExperimentError::Mismatch {
                path,
                message: format!(
                    "holds another sweep (experiment `{}`, {} points); use another --out or --force to replace it",
                    existing.name,
                    existing.points.len()
                ),
            });
        }
        let text = serde_json::to_string_pretty(&file)
            .map_err(|e| ExperimentError::Mismatch { path: path.clone(), message: e.to_string() })?;
        Ok(write_atomically(&path, |w| writeln!(w, "{text}"))?)
    }

    /// Writes `sweep.csv` and `report.md` (with figures of every point's curves) comparing the
    /// points that have complete runs; returns the files written.
    pub fn write_report(&self, dir: &Path) -> Result<Vec<PathBuf>, ExperimentError> {
        let mut rows = Vec::new();
        for (point, config) in &self.points {
            let point_dir = Self::point_dir(dir, point);
            let stopped = crate::manifest::Manifest::read(&point_dir)?.map_or(0, |m| m.stopped.len());
            let curves = match MethodCurves::load(&point_dir) {
                Ok(curves) => Some(curves),
                Err(ExperimentError::NoResults { .. }) => None,
                Err(e) => return Err(e),
            };
            rows.push(PointRow { point, config, stopped, curves });
        }
        let csv = dir.join(SWEEP_CSV);
        write_atomically(&csv, |w| w.write_all(self.csv(&rows).as_bytes()))?;
        let mut written = vec![csv];
        let curves: Vec<MethodCurves> = rows.iter().filter_map(|r| r.curves.clone()).collect();
        let mut figures = Vec::new();
        if let Some(first) = curves.first() {
            for metric in [PlotMetric::Cumulative, PlotMetric::greedy_level(first.domain)] {
                let stem = dir.join(figure_name(metric));
                let title = format!("{}: {}", self.name, figure_name(metric));
                let files = draw_metric(&curves, metric, &stem, Some(&title))?;
                figures.push(files[0].clone());
                written.extend(files);
            }
        }
        let report = dir.join(SWEEP_REPORT);
        write_atomically(&report, |w| w.write_all(self.markdown(&rows, &figures, dir).as_bytes()))?;
        written.push(report);
        Ok(written)
    }

    fn csv(&self, rows: &[PointRow<'_>]) -> String {
        let mut out = String::new();
        let mut header: Vec<String> = vec!["point".into()];
        header.extend(self.grid.axes.iter().map(|a| a.path.clone()));
        header.extend(
            [
                "runs",
                "stopped",
                "greedy_mean_return",
                "greedy_mean_return_se",
                "greedy_success_rate",
                "greedy_success_rate_se",
                "cumulative_mean",
                "cumulative_se",
            ]
            .map(String::from),
        );
        let _ = writeln!(out, "{}", header.iter().map(|h| csv_field(h)).collect::<Vec<_>>().join(","));
        for row in rows {
            let mut fields: Vec<String> = vec![row.point.name.clone()];
            fields.extend(row.point.values.iter().map(value_text));
            let (greedy, cumulative) = row.finals();
            fields.push(row.curves.as_ref().map_or(0, |c| c.summary.last().map_or(0, |s| s.n)).to_string());
            fields.push(row.stopped.to_string());
            for stats in [greedy.map(|g| g.0), greedy.map(|g| g.1), cumulative] {
                fields.push(stats.map_or(String::new(), |s| s.mean.to_string()));
                fields.push(stats.and_then(|s| s.se).map_or(String::new(), |se| se.to_string()));
            }
            let _ = writeln!(out, "{}", fields.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(","));
        }
        out
    }

    fn markdown(&self, rows: &[PointRow<'_>], figures: &[PathBuf], dir: &Path) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "# Sweep `{}` ({})\n", self.name, self.label);
        let first = &self.points[0].1;
        let _ = writeln!(
            out,
            "Preset `{}`, {} runs × {} episodes per point, master seed {}; {} points over {}.\n",
            first.preset.name(),
            first.runs,
            first.episodes,
            first.seed,
            self.points.len(),
            self.grid.axes.iter().map(|a| format!("`{}`", a.path)).collect::<Vec<_>>().join(", ")
        );
        let _ = writeln!(
            out,
            "Final values, mean ± s.e. over the complete runs; ranked by the final greedy evaluation \
             (runs a scheduler stopped early are left out and counted as stopped).\n"
        );
        let mut header = self.grid.axes.iter().map(|a| format!("`{}`", a.path)).collect::<Vec<_>>();
        header.extend(["runs", "stopped", "greedy return", "greedy success", "cumulative mean"].map(String::from));
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(header.len()));
        let mut ranked: Vec<&PointRow<'_>> = rows.iter().collect();
        let level = |row: &PointRow<'_>| {
            let domain = row.config.preset.env().domain;
            row.finals().0.map(|(ret, success)| match PlotMetric::greedy_level(domain) {
                PlotMetric::GreedyReturn => ret.mean,
                _ => success.mean,
            })
        };
        ranked.sort_by(|a, b| level(b).unwrap_or(f64::NEG_INFINITY).total_cmp(&level(a).unwrap_or(f64::NEG_INFINITY)));
        for row in ranked {
            let (greedy, cumulative) = row.finals();
            let mut cells: Vec<String> = row.point.values.iter().map(value_text).collect();
            cells.push(row.curves.as_ref().map_or(0, |c| c.summary.last().map_or(0, |s| s.n)).to_string());
            cells.push(row.stopped.to_string());
            cells.push(greedy.map_or("—".into(), |g| stats_text(&g.0)));
            cells.push(greedy.map_or("—".into(), |g| stats_text(&g.1)));
            cells.push(cumulative.map_or("—".into(), |c| stats_text(&c)));
            let _ = writeln!(out, "| {} |", cells.join(" | "));
        }
        for figure in figures {
            let name = figure.strip_prefix(dir).unwrap_or(figure).display().to_string();
            let _ = writeln!(out, "\n![{name}]({name})");
        }
        out
    }
}

/// One point's numbers for the comparison.
struct PointRow<'a> {
    point: &'a SweepPoint,
    config: &'a ResolvedConfig,
    stopped: usize,
    curves: Option<MethodCurves>,
}

impl PointRow<'_> {
    /// The final greedy evaluation (return, success) and cumulative mean, where there are runs.
    fn finals(&self) -> (Option<(Stats, Stats)>, Option<Stats>) {
        let Some(curves) = &self.curves else { return (None, None) };
        let greedy = curves.evals.last().map(|e| (e.mean_return, e.success_rate));
        (greedy, curves.summary.last().map(|s| s.cumulative))
    }
}

fn stats_text(stats: &Stats) -> String {
    match stats.se {
        Some(se) => format!("{:.3} ± {:.3}", stats.mean, se),
        None => format!("{:.3}", stats.mean),
    }
}

fn figure_name(metric: PlotMetric) -> &'static str {
    match metric {
        PlotMetric::Cumulative => "cumulative",
        PlotMetric::Window => "window",
        PlotMetric::GreedyReturn => "greedy-return",
        PlotMetric::GreedySuccess => "greedy-success",
    }
}

/// A CSV field, quoted where it must be.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_owned() }
}

fn read_sweep_file(dir: &Path) -> Result<Option<SweepFile>, ExperimentError> {
    let path = dir.join(SWEEP_FILE);
    let text = match read_text_limited(&path, MAX_TEXT_BYTES) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ExperimentError::io(path, e)),
    };
    let file: SweepFile = serde_json::from_str(&text).map_err(|e| ExperimentError::Mismatch {
        path: path.clone(),
        message: format!("not a pamdp sweep file: {e}"),
    })?;
    if file.format != FORMAT {
        return Err(ExperimentError::Mismatch { path, message: format!("its `format` is not \"{FORMAT}\"") });
    }
    Ok(Some(file))
}

/// The results directories of the sweep in `dir` (from its `sweep.json`) that hold results, in
/// the grid's order; `None` if `dir` is not a sweep's directory.
pub fn point_dirs(dir: &Path) -> Result<Option<Vec<PathBuf>>, ExperimentError> {
    Ok(read_sweep_file(dir)?.map(|file| {
        file.points.iter().map(|p| dir.join(&p.name)).filter(|d| d.join(crate::manifest::MANIFEST).is_file()).collect()
    }))
}

/// Runs every point of `sweep` into `dir/<point>/` on one pool of `request.jobs` threads (as
/// [`run_experiments`]), then writes the comparison ([`ResolvedSweep::write_report`]).
pub fn run_sweep(
    sweep: &ResolvedSweep,
    dir: &Path,
    request: &RunRequest,
    progress: &dyn Progress,
) -> Result<Vec<RunReport>, ExperimentError> {
    sweep.open(dir, request.force)?;
    let dirs: Vec<PathBuf> = sweep.points.iter().map(|(p, _)| ResolvedSweep::point_dir(dir, p)).collect();
    let batch: Vec<(&ResolvedConfig, &Path)> =
        sweep.points.iter().zip(&dirs).map(|((_, c), d)| (c, d.as_path())).collect();
    let reports = run_experiments(&batch, request, progress)?;
    sweep.write_report(dir)?;
    Ok(reports)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(text: &str) -> Result<Grid, String> {
        Grid::from_table(&toml::from_str::<toml::Table>(text).unwrap())
    }

    #[test]
    fn a_grid_is_every_combination_of_its_axes() {
        let g = grid("a.x = [1, 2]\nb = [0.001, 0.0001, 1e-5]\n").unwrap();
        let names: Vec<String> = g.points().into_iter().map(|p| p.name).collect();
        assert_eq!(
            names,
            [
                "a.x=1,b=0.001",
                "a.x=1,b=0.0001",
                "a.x=1,b=0.00001",
                "a.x=2,b=0.001",
                "a.x=2,b=0.0001",
                "a.x=2,b=0.00001"
            ]
        );
        let lists = grid("layers = [[64, 64], [128]]\nname = [\"adam\"]\n").unwrap();
        assert_eq!(lists.points()[0].name, "layers=[64;64],name=adam");
    }

    #[test]
    fn bad_grids_name_the_key() {
        for (text, expected) in [
            ("a = 1", "key `sweep.a`: expected a list"),
            ("a.b = []", "key `sweep.a.b`: an empty list"),
            ("a = [1, 1]", "listed twice"),
            ("a = [\"x/y\"]", "cannot name a directory"),
            ("a = [\"..\"]", "cannot name a directory"),
        ] {
            let err = grid(text).unwrap_err();
            assert!(err.contains(expected), "{text}: {err}");
        }
        let huge = format!(
            "a = [{}]\nb = [{}]\n",
            (0..200).map(|i| i.to_string()).collect::<Vec<_>>().join(","),
            (0..51).map(|i| i.to_string()).collect::<Vec<_>>().join(",")
        );
        assert!(grid(&huge).unwrap_err().contains("more than 10000 points"));
    }

    #[test]
    fn overrides_and_sweeps_do_not_overlap() {
        let mut overrides: toml::Table = toml::from_str("algorithm.gamma = 0.9\n").unwrap();
        insert_override(&mut overrides, "algorithm.batch_size", &Value::from(64)).unwrap();
        assert_eq!(overrides["algorithm"]["batch_size"].as_integer(), Some(64));
        let err = insert_override(&mut overrides, "algorithm.gamma", &Value::from(0.5)).unwrap_err();
        assert!(err.contains("also set in `overrides`"), "{err}");
        let err = insert_override(&mut overrides, "algorithm.gamma.x", &Value::from(0.5)).unwrap_err();
        assert!(err.contains("not a table"), "{err}");
    }
}

//! The figures of results directories: learning curves drawn from their `summary.csv` and
//! `eval_summary.csv` (so merged shards and results made by other tools plot alike).

use std::path::{Path, PathBuf};

use pamdp_agents::EvalRow;
use pamdp_domains::Domain;
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;
use crate::experiment::{EVAL_SUMMARY, SUMMARY};
use crate::manifest::Manifest;
use crate::plot::{Curve, Figure, draw};
use crate::report::ExperimentResult;
use crate::summary::{EvalSummaryRow, Stats, SummaryRow, read_eval_summary, read_summary};

/// What a figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlotMetric {
    /// The per-run cumulative mean of the paper's metric (the paper's figures).
    Cumulative,
    /// The sliding-window mean of the paper's metric.
    Window,
    /// The greedy evaluations' mean return.
    GreedyReturn,
    /// The greedy evaluations' success rate (Goal: goal probability).
    GreedySuccess,
}

impl PlotMetric {
    /// The metric a domain's greedy evaluations are judged by: Platform's return; elsewhere the
    /// success rate (Goal's goal probability).
    pub fn greedy_level(domain: Domain) -> Self {
        match domain {
            Domain::Platform => Self::GreedyReturn,
            _ => Self::GreedySuccess,
        }
    }

    /// This metric's value in one run's evaluation; `None` for the training metrics.
    pub fn of_evaluation(self, evaluation: &EvalRow) -> Option<f64> {
        match self {
            Self::Cumulative | Self::Window => None,
            Self::GreedyReturn => Some(evaluation.mean_return),
            Self::GreedySuccess => Some(evaluation.success_rate),
        }
    }
}

/// One results directory's curves.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodCurves {
    /// The method's label.
    pub label: String,
    /// The domain.
    pub domain: Domain,
    /// The training summary.
    pub summary: Vec<SummaryRow>,
    /// The evaluation summary.
    pub evals: Vec<EvalSummaryRow>,
}

impl MethodCurves {
    /// Reads `dir`'s manifest and summaries.
    pub fn load(dir: &Path) -> Result<Self, ExperimentError> {
        let manifest = Manifest::read(dir)?.ok_or_else(|| ExperimentError::NoResults {
            path: dir.to_path_buf(),
            message: "no manifest.json: not a results directory".into(),
        })?;
        let summary = read_summary(&dir.join(SUMMARY))?;
        if summary.is_empty() {
            return Err(ExperimentError::NoResults { path: dir.to_path_buf(), message: "no complete run".into() });
        }
        let evals = read_eval_summary(&dir.join(EVAL_SUMMARY))?;
        Ok(Self { label: manifest.config.label, domain: manifest.config.preset.env().domain, summary, evals })
    }

    /// The curve of `metric`.
    pub fn curve(&self, metric: PlotMetric) -> Curve {
        let point = |x: u64, s: &Stats| (x as f64, s.mean, s.se.unwrap_or(f64::NAN));
        let points: Vec<(f64, f64, f64)> = match metric {
            PlotMetric::Cumulative => self.summary.iter().map(|r| point(r.episode + 1, &r.cumulative)).collect(),
            PlotMetric::Window => self.summary.iter().map(|r| point(r.episode + 1, &r.window)).collect(),
            PlotMetric::GreedyReturn => self.evals.iter().map(|r| point(r.at_episode, &r.mean_return)).collect(),
            PlotMetric::GreedySuccess => self.evals.iter().map(|r| point(r.at_episode, &r.success_rate)).collect(),
        };
        Curve {
            label: self.label.clone(),
            x: points.iter().map(|p| p.0).collect(),
            mean: points.iter().map(|p| p.1).collect(),
            se: points.iter().map(|p| p.2).collect(),
        }
    }
}

/// The curves of the given experiments.
pub fn load_curves(results: &[&ExperimentResult]) -> Result<Vec<MethodCurves>, ExperimentError> {
    results.iter().map(|r| MethodCurves::load(&r.dir)).collect()
}

/// The figure layout for `metric` on `domain`: the paper's axes (ORIG's plotting code: Goal
/// y ∈ [0, 0.475] with error bars every 2000 episodes, Platform y ∈ [0, 0.8] every 5000); the
/// later domains' success rate in [0, 1], error bars every 500 episodes.
pub fn figure(domain: Domain, metric: PlotMetric, title: Option<&str>) -> Figure {
    let name = domain.title();
    let (quantity, y_max, bars) = match domain {
        Domain::Goal => ("goal probability", 0.475, 2000.0),
        Domain::Platform => ("fraction of the distance", 0.8, 5000.0),
        _ => ("success rate", 1.0, 500.0),
    };
    let (what, y_label, y_range, error_bars_every) = match metric {
        PlotMetric::Cumulative => (
            "cumulative mean over training episodes",
            format!("{quantity} (cumulative mean)"),
            Some((0.0, y_max)),
            Some(bars),
        ),
        PlotMetric::Window => {
            ("sliding-window mean", format!("{quantity} (window mean)"), Some((0.0, 1.0)), Some(bars))
        }
        PlotMetric::GreedyReturn => ("greedy policy (τ = 0, Σ = 0)", "greedy mean return".to_owned(), None, None),
        PlotMetric::GreedySuccess => {
            ("greedy policy (τ = 0, Σ = 0)", format!("greedy {}", success_name(domain)), Some((0.0, 1.0)), None)
        }
    };
    Figure {
        title: title.map_or_else(|| format!("{name}: {what}, mean ± s.e. over runs"), str::to_owned),
        x_label: "training episodes".into(),
        y_label,
        y_range,
        error_bars_every,
    }
}

fn success_name(domain: Domain) -> &'static str {
    match domain {
        Domain::Goal => "goal probability",
        Domain::Platform => "success rate (end reached)",
        _ => "success rate",
    }
}

/// Draws `curves` for `metric` into `<stem>.png` and `<stem>.svg`; returns both paths.
pub fn draw_metric(
    curves: &[MethodCurves],
    metric: PlotMetric,
    stem: &Path,
    title: Option<&str>,
) -> Result<[PathBuf; 2], ExperimentError> {
    let first = curves.first().ok_or_else(|| ExperimentError::NoResults {
        path: stem.to_path_buf(),
        message: "no results directories to plot".into(),
    })?;
    if let Some(other) = curves.iter().find(|c| c.domain != first.domain) {
        return Err(ExperimentError::Mismatch {
            path: stem.to_path_buf(),
            message: format!(
                "`{}` is a {} experiment and `{}` a {} one",
                first.label, first.domain, other.label, other.domain
            ),
        });
    }
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let lines: Vec<Curve> = curves.iter().map(|c| c.curve(metric)).collect();
    draw(&figure(first.domain, metric, title), &lines, &png, &svg)?;
    Ok([png, svg])
}

/// The reproduction's figures of one domain in `out`: `<domain>.png/.svg` (the paper's
/// cumulative-mean figure) and `<domain>-greedy.png/.svg` (greedy evaluations: Goal's goal
/// probability, Platform's return).
pub fn draw_domain_figures(
    domain: Domain,
    curves: &[MethodCurves],
    out: &Path,
) -> Result<Vec<PathBuf>, ExperimentError> {
    let greedy = PlotMetric::greedy_level(domain);
    let mut files = draw_metric(curves, PlotMetric::Cumulative, &out.join(domain.as_str()), None)?.to_vec();
    files.extend(draw_metric(curves, greedy, &out.join(format!("{}-greedy", domain.as_str())), None)?);
    Ok(files)
}

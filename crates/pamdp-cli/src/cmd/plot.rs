//! `pamdp plot DIR… [--metric …] [--out STEM]`: learning curves of results directories.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use pamdp_experiment::figures::{MethodCurves, PlotMetric, draw_metric};
use pamdp_experiment::sweep::point_dirs;

/// Options of `pamdp plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Results directories (of one domain), one line each; a sweep's directory stands for its
    /// points.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// What to draw.
    #[arg(long, value_enum, default_value = "cumulative")]
    metric: Metric,
    /// The figure's files without extension (default: `FIRST_DIR/METRIC`); `.png` and `.svg` are written.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The figure's title (default: domain and metric).
    #[arg(long)]
    title: Option<String>,
}

/// The `--metric` values.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Metric {
    /// The per-run cumulative mean (the paper's figures).
    Cumulative,
    /// The sliding-window mean.
    Window,
    /// The greedy evaluations' mean return.
    GreedyReturn,
    /// The greedy evaluations' success rate (Goal: goal probability).
    GreedySuccess,
}

impl Metric {
    fn plot_metric(self) -> PlotMetric {
        match self {
            Metric::Cumulative => PlotMetric::Cumulative,
            Metric::Window => PlotMetric::Window,
            Metric::GreedyReturn => PlotMetric::GreedyReturn,
            Metric::GreedySuccess => PlotMetric::GreedySuccess,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Metric::Cumulative => "cumulative",
            Metric::Window => "window",
            Metric::GreedyReturn => "greedy-return",
            Metric::GreedySuccess => "greedy-success",
        }
    }
}

/// Draws the figure and prints the files written.
pub fn run(args: &Args) -> Result<ExitCode> {
    let mut dirs = Vec::with_capacity(args.dirs.len());
    for dir in &args.dirs {
        match point_dirs(dir)? {
            Some(points) if points.is_empty() => {
                anyhow::bail!("{}: a sweep none of whose points has run", dir.display())
            }
            Some(points) => dirs.extend(points),
            None => dirs.push(dir.clone()),
        }
    }
    let curves: Vec<MethodCurves> = dirs.iter().map(|d| MethodCurves::load(d)).collect::<Result<_, _>>()?;
    let stem = args.out.clone().unwrap_or_else(|| args.dirs[0].join(args.metric.name()));
    for file in draw_metric(&curves, args.metric.plot_metric(), &stem, args.title.as_deref())? {
        println!("{}", file.display());
    }
    Ok(ExitCode::SUCCESS)
}

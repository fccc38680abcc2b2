//! The learning-curve statistics (`docs/algorithms.md` §9.3) and their CSV files `summary.csv` and
//! `eval_summary.csv`.
//!
//! At episode index e a run's curve value is its cumulative mean c_e = (m_0 + … + m_e)/(e+1), or
//! its trailing window mean over episodes max(0, e−w+1)..=e; the summary gives, per episode, the
//! across-run mean and standard error of both. Sums are compensated (Neumaier), so long runs lose
//! no precision.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

use crate::ExperimentError;
use pamdp_agents::csv_table::{CsvError, Fields, read_table, write_header, write_optional};
use pamdp_agents::files::write_atomically;
use pamdp_agents::records::EvalRow;

/// Mean, standard error (None when n < 2) and n of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// The sample mean.
    pub mean: f64,
    /// The standard error of the mean: the sample standard deviation (n − 1 denominator) / √n;
    /// `None` when n < 2.
    pub se: Option<f64>,
    /// The sample size.
    pub n: usize,
}

impl Stats {
    /// The statistics of `values`; `None` for an empty sample.
    pub fn of(values: &[f64]) -> Option<Self> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let count = n as f64;
        let mean = values.iter().sum::<f64>() / count;
        let se = (n >= 2).then(|| {
            let squares = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>();
            (squares / (count - 1.0)).sqrt() / count.sqrt()
        });
        Some(Self { mean, se, n })
    }
}

/// A running sum with Neumaier's compensation: adding and removing many values loses no precision.
#[derive(Debug, Clone, Copy, Default)]
struct CompensatedSum {
    /// The naive running sum.
    sum: f64,
    /// The accumulated rounding error of `sum`.
    compensation: f64,
}

impl CompensatedSum {
    /// Adds `x` (a negative `x` removes a value).
    fn add(&mut self, x: f64) {
        let total = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() { (self.sum - total) + x } else { (x - total) + self.sum };
        self.sum = total;
    }

    /// The compensated sum.
    fn value(self) -> f64 {
        self.sum + self.compensation
    }
}

/// One run's curve values at one episode.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CurvePoint {
    /// The cumulative mean c_e.
    cumulative: f64,
    /// The trailing window mean.
    window: f64,
}

/// Walks one run's metric sequence, yielding its curve values episode by episode.
struct Curve<'a> {
    /// The run's per-episode metric.
    metric: &'a [f64],
    /// The window length (≥ 1).
    window: usize,
    /// The next episode index.
    next: usize,
    /// The sum of the metric over episodes 0..next.
    total: CompensatedSum,
    /// The sum of the metric over the window ending before `next`.
    in_window: CompensatedSum,
}

impl<'a> Curve<'a> {
    /// The curve of `metric` with trailing window `window` (0 is taken as 1).
    fn new(metric: &'a [f64], window: usize) -> Self {
        Self {
            metric,
            window: window.max(1),
            next: 0,
            total: CompensatedSum::default(),
            in_window: CompensatedSum::default(),
        }
    }
}

impl Iterator for Curve<'_> {
    type Item = CurvePoint;

    fn next(&mut self) -> Option<CurvePoint> {
        let e = self.next;
        let m = *self.metric.get(e)?;
        self.total.add(m);
        self.in_window.add(m);
        if e >= self.window {
            self.in_window.add(-self.metric[e - self.window]);
        }
        self.next = e + 1;
        let window_len = self.next.min(self.window);
        Some(CurvePoint {
            cumulative: self.total.value() / self.next as f64,
            window: self.in_window.value() / window_len as f64,
        })
    }
}

/// c_e for every e.
pub fn cumulative_means(metric: &[f64]) -> Vec<f64> {
    Curve::new(metric, 1).map(|point| point.cumulative).collect()
}

/// Trailing window means, window w ≥ 1: the mean of the metric over episodes max(0, e−w+1)..=e.
/// A window of 0 is taken as 1.
pub fn window_means(metric: &[f64], window: usize) -> Vec<f64> {
    Curve::new(metric, window).map(|point| point.window).collect()
}

/// One row of `summary.csv`: the across-run statistics at one episode index.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The 0-based episode index.
    pub episode: u64,
    /// The number of runs that have this episode.
    pub n: usize,
    /// The statistics of the runs' cumulative means c_e.
    pub cumulative: Stats,
    /// The statistics of the runs' trailing window means.
    pub window: Stats,
}

/// The training summary over runs (each run's metric sequence).
///
/// One row per episode index present in at least one run; runs may differ in length, so n drops
/// where shorter runs end. O(total episodes) time; besides the rows it allocates only per run.
pub fn summarise(runs: &[Vec<f64>], window: usize) -> Vec<SummaryRow> {
    let longest = runs.iter().map(Vec::len).max().unwrap_or(0);
    let mut curves: Vec<Curve<'_>> = runs.iter().map(|run| Curve::new(run, window)).collect();
    let mut cumulative = Vec::with_capacity(runs.len());
    let mut windowed = Vec::with_capacity(runs.len());
    let mut rows = Vec::with_capacity(longest);
    for episode in 0..longest as u64 {
        curves.retain(|curve| curve.next < curve.metric.len());
        cumulative.clear();
        windowed.clear();
        for point in curves.iter_mut().filter_map(Iterator::next) {
            cumulative.push(point.cumulative);
            windowed.push(point.window);
        }
        if let (Some(cumulative), Some(window)) = (Stats::of(&cumulative), Stats::of(&windowed)) {
            rows.push(SummaryRow { episode, n: cumulative.n, cumulative, window });
        }
    }
    rows
}

/// One row of `eval_summary.csv`: the across-run statistics of the evaluations at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalSummaryRow {
    /// The number of training episodes completed before the evaluations.
    pub at_episode: u64,
    /// The number of evaluations at this point (one per run that has it).
    pub n: usize,
    /// The statistics of the evaluations' mean returns.
    pub mean_return: Stats,
    /// The statistics of the evaluations' success rates.
    pub success_rate: Stats,
}

/// The evaluation summary over runs (each run's evaluations): one row per `at_episode` present in
/// at least one run, in increasing order.
pub fn summarise_evals(runs: &[Vec<EvalRow>]) -> Vec<EvalSummaryRow> {
    let mut by_point: BTreeMap<u64, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for row in runs.iter().flatten() {
        let (returns, rates) = by_point.entry(row.at_episode).or_default();
        returns.push(row.mean_return);
        rates.push(row.success_rate);
    }
    by_point
        .into_iter()
        .filter_map(|(at_episode, (returns, rates))| {
            let (mean_return, success_rate) = (Stats::of(&returns)?, Stats::of(&rates)?);
            Some(EvalSummaryRow { at_episode, n: mean_return.n, mean_return, success_rate })
        })
        .collect()
}

/// The header of `summary.csv`.
const SUMMARY_HEADER: [&str; 6] = ["episode", "n", "cumulative_mean", "cumulative_se", "window_mean", "window_se"];

/// The header of `eval_summary.csv`.
const EVAL_SUMMARY_HEADER: [&str; 6] =
    ["at_episode", "n", "mean_return", "mean_return_se", "success_rate", "success_rate_se"];

/// Writes `summary.csv` (atomically).
pub fn write_summary(path: &Path, rows: &[SummaryRow]) -> Result<(), ExperimentError> {
    Ok(write_atomically(path, |out| {
        write_header(out, &SUMMARY_HEADER)?;
        rows.iter().try_for_each(|row| write_stats_row(out, row.episode, row.n, &[row.cumulative, row.window]))
    })?)
}

/// Reads `summary.csv`: episodes must be numbered 0, 1, 2, ….
pub fn read_summary(path: &Path) -> Result<Vec<SummaryRow>, ExperimentError> {
    let mut expected_episode = 0u64;
    Ok(read_table(path, &SUMMARY_HEADER, |fields| {
        let (episode, n) = (fields.number(0)?, parse_n(fields)?);
        if episode != expected_episode {
            return Err(fields.error(format!("column `episode`: expected episode {expected_episode}, found {episode}")));
        }
        expected_episode += 1;
        Ok::<_, CsvError>(SummaryRow {
            episode,
            n,
            cumulative: parse_stats(fields, n, 2)?,
            window: parse_stats(fields, n, 4)?,
        })
    })?)
}

/// Writes `eval_summary.csv` (atomically).
pub fn write_eval_summary(path: &Path, rows: &[EvalSummaryRow]) -> Result<(), ExperimentError> {
    Ok(write_atomically(path, |out| {
        write_header(out, &EVAL_SUMMARY_HEADER)?;
        rows.iter()
            .try_for_each(|row| write_stats_row(out, row.at_episode, row.n, &[row.mean_return, row.success_rate]))
    })?)
}

/// Reads `eval_summary.csv`: `at_episode` must increase strictly from row to row.
pub fn read_eval_summary(path: &Path) -> Result<Vec<EvalSummaryRow>, ExperimentError> {
    let mut previous: Option<u64> = None;
    Ok(read_table(path, &EVAL_SUMMARY_HEADER, |fields| {
        let (at_episode, n) = (fields.number(0)?, parse_n(fields)?);
        if previous.is_some_and(|previous| at_episode <= previous) {
            return Err(fields.error(format!("column `at_episode`: {at_episode} does not follow the previous row's")));
        }
        previous = Some(at_episode);
        Ok::<_, CsvError>(EvalSummaryRow {
            at_episode,
            n,
            mean_return: parse_stats(fields, n, 2)?,
            success_rate: parse_stats(fields, n, 4)?,
        })
    })?)
}

/// Writes `key,n` then `mean,se` for each of `stats` (an empty se when there is none).
fn write_stats_row(out: &mut dyn Write, key: u64, n: usize, stats: &[Stats]) -> io::Result<()> {
    write!(out, "{key},{n}")?;
    for s in stats {
        write!(out, ",{},", s.mean)?;
        write_optional(out, s.se)?;
    }
    writeln!(out)
}

/// Column 1, the sample size, which must be at least 1.
fn parse_n(fields: &Fields<'_, 6>) -> Result<usize, CsvError> {
    let n = fields.number(1)?;
    if n == 0 {
        return Err(fields.error("column `n`: a row must summarise at least one run".to_owned()));
    }
    Ok(n)
}

/// The statistics in columns `column` (mean) and `column + 1` (se, empty exactly when n < 2).
fn parse_stats(fields: &Fields<'_, 6>, n: usize, column: usize) -> Result<Stats, CsvError> {
    let mean = fields.number(column)?;
    let se = fields.optional_number(column + 1)?;
    match (se.is_some(), n >= 2) {
        (true, false) => Err(fields.error(format!("column `{}`: must be empty when n < 2", fields.name(column + 1)))),
        (false, true) => Err(fields.error(format!("column `{}`: missing although n = {n}", fields.name(column + 1)))),
        _ => Ok(Stats { mean, se, n }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_a_hand_computed_sample() {
        let stats = Stats::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(stats, Some(Stats { mean: 2.5, se: Some((5.0f64 / 3.0).sqrt() / 2.0), n: 4 }));
    }

    #[test]
    fn stats_of_tiny_samples() {
        assert_eq!(Stats::of(&[]), None);
        assert_eq!(Stats::of(&[0.75]), Some(Stats { mean: 0.75, se: None, n: 1 }));
        assert_eq!(Stats::of(&[3.0, 3.0]), Some(Stats { mean: 3.0, se: Some(0.0), n: 2 }));
    }

    #[test]
    fn compensated_sums_survive_adding_and_removing() {
        let mut sum = CompensatedSum::default();
        for _ in 0..10 {
            sum.add(0.1);
        }
        sum.add(1e20);
        sum.add(-1e20);
        assert_eq!(sum.value(), 1.0);
    }

    #[test]
    fn cumulative_means_by_hand() {
        assert_eq!(cumulative_means(&[1.0, 0.0, 0.0, 1.0]), vec![1.0, 0.5, 1.0 / 3.0, 0.5]);
        assert!(cumulative_means(&[]).is_empty());
    }

    #[test]
    fn window_means_by_hand() {
        let metric = [1.0, 0.0, 1.0, 1.0, 0.0];
        assert_eq!(window_means(&metric, 2), vec![1.0, 0.5, 0.5, 1.0, 0.5]);
        assert_eq!(window_means(&metric, 3), vec![1.0, 0.5, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0]);
    }

    #[test]
    fn window_of_one_is_the_metric_itself() {
        let metric = [0.25, 0.5, 0.125, 1.0];
        assert_eq!(window_means(&metric, 1), metric.to_vec());
        assert_eq!(window_means(&metric, 0), metric.to_vec());
    }

    #[test]
    fn a_window_longer_than_the_run_is_the_cumulative_mean() {
        let metric = [0.2, 0.4, 0.9, 0.1];
        assert_eq!(window_means(&metric, 1000), cumulative_means(&metric));
    }

    #[test]
    fn long_windows_stay_exact() {
        let metric: Vec<f64> = (0..10_000).map(|i| f64::from(i % 10) / 10.0).collect();
        let window = 100;
        let fast = window_means(&metric, window);
        for e in [99, 100, 5_555, 9_999] {
            let slice = &metric[e + 1 - window..=e];
            let slow = slice.iter().sum::<f64>() / window as f64;
            assert!((fast[e] - slow).abs() < 1e-14, "e = {e}: {} vs {slow}", fast[e]);
        }
    }
}

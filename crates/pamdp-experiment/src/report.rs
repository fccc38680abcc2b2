//! `report.md`: per domain, a table of every method's final cumulative mean (the paper's
//! metric) against the paper's published level, its final greedy evaluation and its wall time,
//! and a discussion of where the reproduction agrees and differs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use pamdp_domains::Domain;

use crate::config::ResolvedConfig;
use crate::error::ExperimentError;
use crate::experiment::RunReport;
use crate::figures::MethodCurves;
use crate::reproduce::ReproduceRequest;
use crate::summary::Stats;
use pamdp_agents::files::write_atomically;

/// One experiment of a reproduction, as the report needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentResult {
    /// Its resolved config.
    pub config: ResolvedConfig,
    /// Its results directory.
    pub dir: PathBuf,
    /// The paper's level for it, if published.
    pub published: Option<f64>,
    /// What running it did.
    pub run: RunReport,
}

/// The numbers of one table row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The method's label.
    pub label: String,
    /// The preset.
    pub preset: String,
    /// Complete runs.
    pub runs: usize,
    /// Training episodes per run (the longest run).
    pub episodes: u64,
    /// The final across-run cumulative mean.
    pub cumulative: Stats,
    /// The final across-run sliding-window mean (the level of the last episodes).
    pub window: Stats,
    /// The paper's level.
    pub published: Option<f64>,
    /// The final greedy evaluation's success rate and mean return.
    pub greedy: Option<(Stats, Stats)>,
    /// The wall time spent on the experiment's runs, in seconds (over every command that ran or
    /// resumed it).
    pub seconds: f64,
}

impl Row {
    /// The row of `result`, from its summaries.
    pub fn of(result: &ExperimentResult) -> Result<Self, ExperimentError> {
        let curves = MethodCurves::load(&result.dir)?;
        let last = curves
            .summary
            .last()
            .ok_or_else(|| ExperimentError::NoResults { path: result.dir.clone(), message: "empty summary".into() })?;
        Ok(Self {
            label: result.config.label.clone(),
            preset: result.config.preset.name().to_owned(),
            runs: result.run.complete,
            episodes: last.episode + 1,
            cumulative: last.cumulative,
            window: last.window,
            published: result.published,
            greedy: curves.evals.last().map(|e| (e.success_rate, e.mean_return)),
            seconds: result.run.total_seconds,
        })
    }

    /// How our level compares with the paper's, by [`agreement`] (the paper gives no ±).
    pub fn verdict(&self) -> Option<&'static str> {
        Some(agreement(&self.cumulative, self.published?, 0.0))
    }
}

/// The smallest difference [`agreement`] tolerates, whatever the standard errors.
pub const AGREEMENT_FLOOR: f64 = 0.05;

/// How a level of ours (mean ± s.e. over runs) compares with a published value whose own
/// spread is `published_pm` (0 where none is given): "agrees" when they differ by at most
/// `max(2·s.e. + published_pm, AGREEMENT_FLOOR)`, else "higher" or "lower".
pub fn agreement(ours: &Stats, published: f64, published_pm: f64) -> &'static str {
    let tolerance = (2.0 * ours.se.unwrap_or(0.0) + published_pm).max(AGREEMENT_FLOOR);
    let diff = ours.mean - published;
    if diff.abs() <= tolerance {
        "agrees"
    } else if diff > 0.0 {
        "higher"
    } else {
        "lower"
    }
}

/// `mean ± s.e.` to three decimals (the mean alone where there is no s.e.).
pub(crate) fn pm(s: &Stats) -> String {
    match s.se {
        Some(se) => format!("{:.3} ± {:.3}", s.mean, se),
        None => format!("{:.3}", s.mean),
    }
}

fn percent(v: f64) -> String {
    format!("{:.0} %", 100.0 * v)
}

/// Writes `out/report.md` for `results`; returns its path.
pub fn write_report(
    out: &Path,
    results: &[ExperimentResult],
    request: &ReproduceRequest,
) -> Result<PathBuf, ExperimentError> {
    let rows: Vec<Row> = results.iter().map(Row::of).collect::<Result<_, _>>()?;
    let total: f64 = rows.iter().map(|r| r.seconds).sum();
    let mut md = String::new();
    header(&mut md, request, total);
    for domain in Domain::PAPER {
        let of_domain: Vec<&Row> = rows
            .iter()
            .zip(results)
            .filter(|(_, r)| r.config.preset.env().domain == domain)
            .map(|(row, _)| row)
            .collect();
        domain_section(&mut md, domain, &of_domain);
    }
    discussion(&mut md, &rows, results);
    let path = out.join("report.md");
    write_atomically(&path, |w| w.write_all(md.as_bytes()))?;
    Ok(path)
}

fn header(md: &mut String, request: &ReproduceRequest, total: f64) {
    let revision =
        option_env!("PAMDP_GIT_REVISION").map_or(String::new(), |r| format!(", git {}", &r[..r.len().min(10)]));
    let _ = writeln!(
        md,
        "# Reproduction of Masson, Ranchod & Konidaris, *Reinforcement Learning with Parameterized Actions* (AAAI 2016)\n"
    );
    let _ = writeln!(
        md,
        "Generated by `{}` — pamdp {}{revision}, {} worker threads{}. Wall time of the runs: **{:.0} s** ({:.1} min).\n",
        request.command,
        env!("CARGO_PKG_VERSION"),
        request.jobs,
        if request.quick { ", **quick version** (2 runs, short budgets: not a reproduction)" } else { "" },
        total,
        total / 60.0
    );
    let _ = writeln!(
        md,
        "The paper's metric is the **cumulative mean over all training episodes so far** (eNAC rollouts \
         included), per run, averaged over runs with the standard error over runs \
         (`docs/algorithms.md` §9.1): Goal's goal indicator, Platform's fraction of the level covered. \
         The greedy column is MP-DQN's protocol (§9.2): after training, the greedy policy (τ = 0, Σ = 0) \
         on a separately seeded environment, mean ± s.e. over runs of each run's evaluation mean.\n"
    );
}

/// The domain's name as the reports write it.
pub(crate) fn domain_name(domain: Domain) -> &'static str {
    domain.title()
}

fn domain_section(md: &mut String, domain: Domain, rows: &[&Row]) {
    let name = domain_name(domain);
    let greedy = match domain {
        Domain::Goal => "greedy P(goal) · return",
        Domain::Platform => "greedy return",
        _ => "greedy success rate · return",
    };
    let _ = writeln!(md, "## {name}\n");
    let _ = writeln!(md, "![{name}: cumulative mean]({0}.png) ![{name}: greedy]({0}-greedy.png)\n", domain.as_str());
    let _ = writeln!(
        md,
        "| method | preset | runs × episodes | ours: cumulative mean ± s.e. | paper | | {greedy} (± s.e.) | wall time |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let paper = r.published.map_or("—".to_owned(), percent);
        let greedy = match (domain, &r.greedy) {
            (_, None) => "—".to_owned(),
            (Domain::Platform, Some((_, ret))) => pm(ret),
            (_, Some((success, ret))) => format!("{} · {}", pm(success), pm(ret)),
        };
        let _ = writeln!(
            md,
            "| {} | `{}` | {} × {} | {} ({}) | {} | {} | {} | {:.1} s |",
            r.label,
            r.preset,
            r.runs,
            r.episodes,
            pm(&r.cumulative),
            percent(r.cumulative.mean),
            paper,
            r.verdict().unwrap_or(""),
            greedy,
            r.seconds
        );
    }
    let _ = writeln!(md);
}

fn discussion(md: &mut String, rows: &[Row], results: &[ExperimentResult]) {
    let _ = writeln!(md, "## Where we agree and where we differ\n");
    for (row, result) in rows.iter().zip(results) {
        let Some(paper) = row.published else { continue };
        let rising = if row.window.mean > row.cumulative.mean + 0.01 {
            " — above the cumulative mean, which is therefore still rising"
        } else {
            ""
        };
        let points = (100.0 * (row.cumulative.mean - paper)).round() as i64;
        let _ = writeln!(
            md,
            "* {} {}: ours {} against the paper's ≈ {} ({points:+} points) — {}. The last {} episodes average {}{rising}.",
            domain_name(result.config.preset.env().domain),
            row.label,
            percent(row.cumulative.mean),
            percent(paper),
            row.verdict().unwrap_or(""),
            result.config.summary.window,
            percent(row.window.mean),
        );
    }
    let _ = writeln!(md);
    md.push_str(NOTES);
}

/// The fixed part of the discussion: what the comparison rests on.
const NOTES: &str = include_str!("report_notes.md");

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(mean: f64, se: Option<f64>) -> Stats {
        Stats { mean, se, n: 10 }
    }

    #[test]
    fn agreement_tolerates_two_standard_errors_plus_the_published_spread() {
        // Tolerance 2·0.04 + 0.05 = 0.13.
        assert_eq!(agreement(&stats(0.80, Some(0.04)), 0.67, 0.05), "agrees");
        assert_eq!(agreement(&stats(0.81, Some(0.04)), 0.67, 0.05), "higher");
        assert_eq!(agreement(&stats(0.53, Some(0.04)), 0.67, 0.05), "lower");
    }

    #[test]
    fn agreement_never_tolerates_less_than_the_floor() {
        assert_eq!(agreement(&stats(0.54, Some(0.0)), 0.5, 0.0), "agrees");
        assert_eq!(agreement(&stats(0.44, None), 0.5, 0.0), "lower");
        assert_eq!(agreement(&stats(0.5 + AGREEMENT_FLOOR + 0.01, None), 0.5, 0.0), "higher");
    }
}

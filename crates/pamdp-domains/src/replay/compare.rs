//! Compares a replayed episode with the golden one, with `tools/golden_check.py`'s rules.

use std::fmt;

use super::format::GoldenEpisode;
use super::run::ReplayedEpisode;

/// Numbers `a` (replayed) and `b` (golden) match when `|a − b| ≤ atol + rtol·|b|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance (default 1e-6).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-6).
    pub atol: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self { rtol: 1e-6, atol: 1e-6 }
    }
}

impl Tolerance {
    /// Whether `got` matches `expected` (two NaNs match; infinities must be equal).
    pub fn close(&self, got: f64, expected: f64) -> bool {
        if got.is_nan() || expected.is_nan() {
            return got.is_nan() && expected.is_nan();
        }
        if got.is_infinite() || expected.is_infinite() {
            return got == expected;
        }
        (got - expected).abs() <= self.atol + self.rtol * expected.abs()
    }
}

/// The first difference between a replay and its golden episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    /// The step (None for the episode as a whole).
    pub step: Option<usize>,
    /// The field, e.g. `state[2]`.
    pub field: String,
    /// The golden value.
    pub expected: String,
    /// The replayed value.
    pub got: String,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.step {
            Some(step) => write!(f, "step {step} field {}", self.field)?,
            None => write!(f, "episode field {}", self.field)?,
        }
        write!(f, " expected {} got {}", self.expected, self.got)
    }
}

fn mismatch(
    step: Option<usize>,
    field: impl Into<String>,
    expected: impl fmt::Debug,
    got: impl fmt::Debug,
) -> Mismatch {
    Mismatch { step, field: field.into(), expected: format!("{expected:?}"), got: format!("{got:?}") }
}

fn compare_vec(
    step: usize,
    field: &str,
    got: &[f64],
    expected: Option<&Vec<f64>>,
    tol: Tolerance,
) -> Result<(), Mismatch> {
    let Some(expected) = expected else { return Ok(()) };
    if got.len() != expected.len() {
        return Err(mismatch(Some(step), format!("{field}.length"), expected.len(), got.len()));
    }
    for (k, (&g, &e)) in got.iter().zip(expected).enumerate() {
        if !tol.close(g, e) {
            return Err(mismatch(Some(step), format!("{field}[{k}]"), e, g));
        }
    }
    Ok(())
}

/// Compares every field the golden episode records (action, params, state, obs, reward,
/// terminal, truncated, frames, the episode's length and outcome).
pub fn compare(replayed: &ReplayedEpisode, golden: &GoldenEpisode, tol: Tolerance) -> Result<(), Mismatch> {
    for (i, (got, gold)) in replayed.steps.iter().zip(&golden.steps).enumerate() {
        let at = Some(i);
        if got.action != gold.action {
            return Err(mismatch(at, "action", gold.action, got.action));
        }
        compare_vec(i, "params", &got.params, gold.params.as_ref(), tol)?;
        compare_vec(i, "state", &got.state, gold.state.as_ref(), tol)?;
        compare_vec(i, "obs", &got.obs, gold.obs.as_ref(), tol)?;
        if let Some(reward) = gold.reward
            && !tol.close(got.reward, reward)
        {
            return Err(mismatch(at, "reward", reward, got.reward));
        }
        if let Some(terminal) = gold.terminal
            && got.terminal != terminal
        {
            return Err(mismatch(at, "terminal", terminal, got.terminal));
        }
        let truncated = gold.truncated.unwrap_or(false);
        if got.truncated != truncated {
            return Err(mismatch(at, "truncated", truncated, got.truncated));
        }
        if let Some(frames) = gold.frames
            && got.frames != frames
        {
            return Err(mismatch(at, "frames", frames, got.frames));
        }
    }
    if replayed.steps.len() != golden.steps.len() {
        let which = if replayed.steps.len() < golden.steps.len() { "ended early" } else { "ended late" };
        let at = Some(replayed.steps.len().min(golden.steps.len()));
        return Err(mismatch(at, format!("steps.length ({which})"), golden.steps.len(), replayed.steps.len()));
    }
    if let Some(outcome) = &golden.outcome
        && replayed.outcome != Some(outcome.as_str())
    {
        return Err(mismatch(None, "outcome", outcome, replayed.outcome));
    }
    Ok(())
}

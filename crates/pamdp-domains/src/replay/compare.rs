//! Compares a replayed episode with the golden one, by the rules of `tools/golden_check.py`
//! ([`Tolerance`] on numbers, exact equality on actions, flags, frame counts and outcomes).

use std::fmt;

use pamdp_core::Tolerance;

use super::format::GoldenEpisode;
use super::run::ReplayedEpisode;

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

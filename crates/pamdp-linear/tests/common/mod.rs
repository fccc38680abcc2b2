//! What the integration tests share: reading a fixture of `data/golden/learners/` and its
//! numbers, the golden tolerance, and training a learner while recording its episodes.
// Each test binary uses its own part of this module.
#![allow(dead_code)]

use serde::de::DeserializeOwned;
use serde_json::Value;

pub use pamdp_core::Tolerance;

/// The learner recordings' tolerance (`docs/algorithms.md` §12): `|mine − ref| ≤ 1e-9 + 1e-9·|ref|`.
pub const TOLERANCE: Tolerance = Tolerance::LEARNERS;

/// The fixture `name` of `data/golden/learners/`, parsed as `T` (exact f64s).
pub fn load<T: DeserializeOwned>(name: &str) -> T {
    let path = format!("{}/../../data/golden/learners/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A number, `null` read as NaN.
pub fn float(v: &Value) -> f64 {
    if v.is_null() { f64::NAN } else { v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")) }
}

/// An array of numbers (`null` entries as NaN), or a single number as a 1-vector.
pub fn floats(v: &Value) -> Vec<f64> {
    match v.as_array() {
        Some(a) => a.iter().map(float).collect(),
        None => vec![float(v)],
    }
}

/// Whether `mine` is within the golden tolerance of `reference`.
pub fn close(mine: f64, reference: f64) -> bool {
    TOLERANCE.close(mine, reference)
}

/// `|mine − ref| / max(1, |ref|)`, the deviation the tests report.
pub fn scaled_deviation(mine: f64, reference: f64) -> f64 {
    (mine - reference).abs() / reference.abs().max(1.0)
}

/// Trains `learner` on `env` until the run's budget `budget` (or until `stop_after` episodes
/// have been recorded, counted from the run's start), returning the records of this call.
pub fn train(
    learner: &mut pamdp_linear::LinearLearner,
    env: &mut dyn pamdp_core::Env,
    budget: u64,
    stop_after: Option<u64>,
) -> Vec<pamdp_core::EpisodeRecord> {
    use pamdp_core::Learner;
    let mut records = Vec::new();
    learner
        .train(env, budget, &mut |record, _| {
            records.push(*record);
            if stop_after.is_some_and(|n| record.episode + 1 >= n) {
                std::ops::ControlFlow::Break(())
            } else {
                std::ops::ControlFlow::Continue(())
            }
        })
        .unwrap_or_else(|e| panic!("training failed: {e}"));
    records
}

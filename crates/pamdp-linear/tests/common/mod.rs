//! What the conformance tests against `data/golden/learners/` share: reading a fixture and its
//! numbers, and the golden tolerance.
// Each test binary uses its own part of this module.
#![allow(dead_code)]

use serde::de::DeserializeOwned;
use serde_json::Value;

/// The golden tolerance: `|mine − ref| ≤ TOLERANCE · max(1, |ref|)` (`learner-goldens.md` §1).
pub const TOLERANCE: f64 = 1e-9;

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
    (mine - reference).abs() <= TOLERANCE * reference.abs().max(1.0)
}

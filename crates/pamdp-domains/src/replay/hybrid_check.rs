//! Comparing a replay of the later domains' recordings with the recording
//! (`docs/hybrid-domains.md` §5.3), as the reference checker `tools/hybrid_golden_check.py` does:
//! `obs0`, and per step the action (exact), `obs` and `reward` (within the tolerance), the two
//! flags (exact), `params`, `state` and `goal_params` (within the tolerance) and `frames` and
//! `goal_action` (exact) where both sides hold them, then the number of steps.

use serde_json::Value;

/// The fields every recorded step has.
const REQUIRED_STEP: [&str; 3] = ["action", "obs", "reward"];
/// Fields compared numerically where both sides hold them.
const OPTIONAL_NUMERIC: [&str; 3] = ["params", "state", "goal_params"];
/// Fields compared exactly where both sides hold them.
const OPTIONAL_EXACT: [&str; 2] = ["frames", "goal_action"];

/// Whether `a` (replayed) matches `b` (recorded): `|a − b| ≤ tol` or `|a − b| ≤ tol·|b|`; NaN
/// matches only NaN, an infinity only itself.
pub fn numbers_match(a: f64, b: f64, tol: f64) -> bool {
    if a.is_nan() || b.is_nan() {
        return a.is_nan() && b.is_nan();
    }
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    let d = (a - b).abs();
    d <= tol || d <= tol * b.abs()
}

/// Compares `replayed` (a [`super::HybridReplay`] as JSON) with `recorded` (the episode's line),
/// numbers within `tol`; the first difference comes back as a message naming its place, e.g.
/// `step 12 obs[3]: expected 0.25 got 0.2500001 (diff 1e-7)`.
pub fn compare_hybrid(replayed: &Value, recorded: &Value, tol: f64) -> Result<(), String> {
    for key in ["env", "seed"] {
        if let (Some(a), Some(b)) = (replayed.get(key), recorded.get(key))
            && a != b
        {
            return Err(format!("{key}: expected {b} got {a} (episodes out of order?)"));
        }
    }
    let field = |v: &'_ Value, key: &str, what: &str| -> Result<Value, String> {
        v.get(key).cloned().ok_or_else(|| format!("{what}{key}: missing"))
    };
    close(&field(replayed, "obs0", "")?, &field(recorded, "obs0", "recorded ")?, tol, "obs0")?;
    let steps = |v: &Value, what: &str| -> Result<Vec<Value>, String> {
        v.get("steps").and_then(Value::as_array).cloned().ok_or_else(|| format!("{what}steps: missing"))
    };
    let (mine, theirs) = (steps(replayed, "")?, steps(recorded, "recorded ")?);
    for (t, (c, g)) in mine.iter().zip(&theirs).enumerate() {
        let at = |key: &str| format!("step {t} {key}");
        for key in REQUIRED_STEP.into_iter().chain(["terminated", "truncated"]) {
            if c.get(key).is_none() || g.get(key).is_none() {
                return Err(format!("{}: missing", at(key)));
            }
        }
        exact_integer(&c["action"], &g["action"], &at("action"))?;
        close(&c["obs"], &g["obs"], tol, &at("obs"))?;
        close(&c["reward"], &g["reward"], tol, &at("reward"))?;
        for key in ["terminated", "truncated"] {
            if !c[key].is_boolean() || c[key] != g[key] {
                return Err(format!("{}: expected {} got {}", at(key), g[key], c[key]));
            }
        }
        for key in OPTIONAL_NUMERIC {
            if let (Some(a), Some(b)) = (c.get(key), g.get(key)) {
                close(a, b, tol, &at(key))?;
            }
        }
        for key in OPTIONAL_EXACT {
            if let (Some(a), Some(b)) = (c.get(key), g.get(key)) {
                exact_integer(a, b, &at(key))?;
            }
        }
    }
    if mine.len() != theirs.len() {
        return Err(format!("episode length: expected {} steps got {}", theirs.len(), mine.len()));
    }
    Ok(())
}

/// The recursive comparison: numbers within `tol`, booleans, nulls and strings exactly, lists of
/// equal length element by element, objects with the same keys key by key.
fn close(cand: &Value, gold: &Value, tol: f64, at: &str) -> Result<(), String> {
    let differ = || Err(format!("{at}: expected {gold} got {cand}"));
    match (cand, gold) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap_or(f64::NAN), b.as_f64().unwrap_or(f64::NAN));
            if numbers_match(a, b, tol) {
                Ok(())
            } else {
                Err(format!("{at}: expected {b:?} got {a:?} (diff {:.3e})", (a - b).abs()))
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            a.iter().zip(b).enumerate().try_for_each(|(i, (x, y))| close(x, y, tol, &format!("{at}[{i}]")))
        }
        (Value::Array(a), Value::Array(b)) => {
            Err(format!("{at}: expected a list of {} got a list of {}", b.len(), a.len()))
        }
        (Value::Object(a), Value::Object(b)) => {
            if a.len() != b.len() || a.keys().any(|k| !b.contains_key(k)) {
                let keys = |m: &serde_json::Map<String, Value>| m.keys().cloned().collect::<Vec<_>>().join(", ");
                return Err(format!("{at}: expected keys [{}] got [{}]", keys(b), keys(a)));
            }
            b.iter().try_for_each(|(k, y)| close(&a[k], y, tol, &format!("{at}.{k}")))
        }
        _ if cand == gold => Ok(()),
        _ => differ(),
    }
}

/// Integers compared exactly (an integral float equal to the integer also matches).
fn exact_integer(cand: &Value, gold: &Value, at: &str) -> Result<(), String> {
    match (cand.as_f64(), gold.as_f64()) {
        (Some(a), Some(b)) if a == b && b.fract() == 0.0 => Ok(()),
        _ => Err(format!("{at}: expected {gold} got {cand}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn episode(reward: f64, obs: f64, terminated: bool) -> Value {
        json!({"env": "CatchPoint", "seed": 3, "obs0": [0.5, 1.0],
               "steps": [{"action": 1, "params": [0.2], "obs": [obs, 1.0], "reward": reward,
                          "terminated": terminated, "truncated": false, "state": [1.0, 2.0]}]})
    }

    #[test]
    fn equal_and_near_episodes_match_and_the_first_difference_is_named() {
        let gold = episode(-1.5, 0.25, false);
        assert_eq!(compare_hybrid(&gold, &gold, 1e-9), Ok(()));
        assert_eq!(compare_hybrid(&episode(-1.5 * (1.0 + 5e-10), 0.25, false), &gold, 1e-9), Ok(()));
        let err = compare_hybrid(&episode(-1.5 + 1e-6, 0.25, false), &gold, 1e-9).unwrap_err();
        assert!(err.starts_with("step 0 reward: expected -1.5"), "{err}");
        let err = compare_hybrid(&episode(-1.5, 0.26, false), &gold, 1e-9).unwrap_err();
        assert!(err.starts_with("step 0 obs[0]"), "{err}");
        let err = compare_hybrid(&episode(-1.5, 0.25, true), &gold, 1e-9).unwrap_err();
        assert_eq!(err, "step 0 terminated: expected false got true");
    }

    #[test]
    fn lengths_order_and_missing_fields_are_reported() {
        let gold = episode(-1.5, 0.25, false);
        let mut short = gold.clone();
        short["steps"] = json!([]);
        assert_eq!(compare_hybrid(&short, &gold, 1e-9), Err("episode length: expected 1 steps got 0".into()));
        let mut other = gold.clone();
        other["seed"] = json!(4);
        assert!(compare_hybrid(&other, &gold, 1e-9).unwrap_err().contains("out of order"));
        let mut no_obs = gold.clone();
        no_obs.as_object_mut().unwrap().remove("obs0");
        assert_eq!(compare_hybrid(&no_obs, &gold, 1e-9), Err("obs0: missing".into()));
        let mut wrong_state = gold.clone();
        wrong_state["steps"][0]["state"] = json!([1.0]);
        assert_eq!(
            compare_hybrid(&wrong_state, &gold, 1e-9),
            Err("step 0 state: expected a list of 2 got a list of 1".into())
        );
    }

    #[test]
    fn nan_and_infinities_match_only_themselves() {
        assert!(numbers_match(f64::NAN, f64::NAN, 1e-9));
        assert!(!numbers_match(0.0, f64::NAN, 1e-9));
        assert!(numbers_match(f64::INFINITY, f64::INFINITY, 1e-9));
        assert!(!numbers_match(1e300, f64::INFINITY, 1e-9));
        assert!(numbers_match(1e-10, 0.0, 1e-9));
        assert!(!numbers_match(2e-9, 0.0, 1e-9));
    }
}

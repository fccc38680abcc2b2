//! The check every domain makes of a raw state given to `reset_to` (`EnvSpec::build_at`).

use pamdp_core::EnvError;

/// The largest magnitude of a raw state value `reset_to` accepts. No domain's own episodes come
/// near it (positions and velocities are at most hundreds, orientations accumulate slowly), and
/// below it every domain's arithmetic — squared distances, normalised observations, Goal's
/// loop-based angle normalisation — stays finite, so a hand-made state cannot turn into
/// infinities or NaN.
pub const MAX_STATE_MAGNITUDE: f64 = 1e6;

/// Checks that every value of `raw` (named by `fields`) is finite and within
/// ±[`MAX_STATE_MAGNITUDE`]; the error names the first that is not.
pub fn check_state_values(domain: &'static str, fields: &[&'static str], raw: &[f64]) -> Result<(), EnvError> {
    let bad = raw.iter().zip(fields).find_map(|(&value, &field)| {
        let reason = if !value.is_finite() {
            "must be finite"
        } else if value.abs() > MAX_STATE_MAGNITUDE {
            "must be within ±1e6"
        } else {
            return None;
        };
        Some(EnvError::InvalidState { domain, field, value, reason })
    });
    bad.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_must_be_finite_and_within_the_bound() {
        let fields = ["a", "b"];
        assert_eq!(check_state_values("goal", &fields, &[1e6, -1e6]), Ok(()));
        let err = check_state_values("goal", &fields, &[0.0, -1.5e6]).unwrap_err();
        assert_eq!(err.to_string(), "invalid goal state: b = -1500000.0 (must be within ±1e6)");
        let err = check_state_values("goal", &fields, &[f64::NAN, 2e6]).unwrap_err();
        assert_eq!(err.to_string(), "invalid goal state: a = NaN (must be finite)");
    }
}

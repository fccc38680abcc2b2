//! Softmax temperature schedules (`docs/algorithms.md` §4.6): τ starts at a value at the beginning
//! of a phase and is multiplied by a cooling factor after every episode of the phase.

use serde::{Deserialize, Serialize};

use pamdp_core::ParamError;

/// τ at the start of a phase, and its per-episode cooling factor. `start = 0` is greedy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Temperature {
    /// τ at the start of the phase (≥ 0).
    pub start: f64,
    /// The factor τ is multiplied by after each episode, in (0, 1] (1: constant).
    pub cooling: f64,
}

impl Temperature {
    /// A constant temperature τ.
    pub const fn constant(tau: f64) -> Self {
        Self { start: tau, cooling: 1.0 }
    }

    /// Greedy action selection (τ = 0).
    pub const GREEDY: Self = Self::constant(0.0);

    /// Checks the fields; `field` names this schedule in errors.
    pub fn validate(&self, field: &str) -> Result<(), ParamError> {
        if !(self.start.is_finite() && self.start >= 0.0) {
            return Err(ParamError::new(
                format!("{field}.start"),
                format!("must be finite and ≥ 0, got {}", self.start),
            ));
        }
        if !(self.cooling > 0.0 && self.cooling <= 1.0) {
            return Err(ParamError::new(
                format!("{field}.cooling"),
                format!("must lie in (0, 1], got {}", self.cooling),
            ));
        }
        Ok(())
    }

    /// τ after `episodes` episodes of the phase: `start · cooling^episodes`, computed as the
    /// references do, by repeated multiplication.
    pub fn after(&self, episodes: u64) -> f64 {
        (0..episodes).fold(self.start, |tau, _| tau * self.cooling)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cooling_is_repeated_multiplication() {
        let t = Temperature { start: 1.0, cooling: 0.5 };
        assert_eq!(t.after(0), 1.0);
        assert_eq!(t.after(3), 0.125);
        assert_eq!(Temperature::constant(2.0).after(10), 2.0);
    }

    #[test]
    fn invalid_schedules_name_the_field() {
        assert_eq!(Temperature { start: -1.0, cooling: 1.0 }.validate("init").unwrap_err().field, "init.start");
        assert_eq!(Temperature { start: 1.0, cooling: 1.5 }.validate("init").unwrap_err().field, "init.cooling");
        assert_eq!(Temperature { start: 1.0, cooling: 0.0 }.validate("init").unwrap_err().field, "init.cooling");
    }
}

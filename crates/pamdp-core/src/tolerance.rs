//! The one rule by which recorded reference values are compared with ours.

/// `got` matches `expected` when `|got − expected| ≤ atol + rtol·|expected|` (two NaNs match,
/// infinities must be equal): the rule of the golden-trajectory checker, used for every
/// comparison with reference recordings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl Tolerance {
    /// The golden trajectories' default: 1e-6 relative and absolute.
    pub const TRAJECTORIES: Tolerance = Tolerance::both(1e-6);

    /// The learner recordings' tolerance: 1e-9 relative and absolute.
    pub const LEARNERS: Tolerance = Tolerance::both(1e-9);

    /// The deep agents' float32 quantities of order one (outputs, Q-values, targets, losses,
    /// weights after a step): 1e-5 relative and absolute, ten times the largest difference of an
    /// independent float64 re-implementation (`docs/deep.md` §12).
    pub const DEEP: Tolerance = Tolerance::both(1e-5);

    /// `rtol = atol = tol`.
    pub const fn both(tol: f64) -> Self {
        Self { rtol: tol, atol: tol }
    }

    /// Whether `got` matches `expected`.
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

impl Default for Tolerance {
    fn default() -> Self {
        Self::TRAJECTORIES
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_is_absolute_plus_relative() {
        let t = Tolerance::both(1e-6);
        assert!(t.close(1.0 + 1.9e-6, 1.0) && !t.close(1.0 + 2.1e-6, 1.0));
        assert!(t.close(1e-7, 0.0) && !t.close(2e-6, 0.0));
        assert!(t.close(f64::NAN, f64::NAN) && !t.close(f64::NAN, 0.0));
        assert!(t.close(f64::INFINITY, f64::INFINITY) && !t.close(f64::INFINITY, 1e300));
    }
}

//! Accumulating eligibility traces `e_b`, one per discrete action (`docs/algorithms.md` §4).

/// Accumulating traces over `n_actions × n_features`, action-major like [`crate::LinearQ`].
#[derive(Debug, Clone, PartialEq)]
pub struct AccumulatingTraces {
    n_features: usize,
    e: Vec<f64>,
}

impl AccumulatingTraces {
    /// Zero traces.
    pub fn zeros(n_actions: usize, n_features: usize) -> Self {
        Self { n_features, e: vec![0.0; n_actions * n_features] }
    }

    /// Zeroes every trace (the start of every Sarsa episode).
    pub fn clear(&mut self) {
        self.e.fill(0.0);
    }

    /// `e_b ← decay · e_b` for every `b`, then `e_a ← e_a + φ`.
    pub fn decay_and_accumulate(&mut self, decay: f64, a: usize, phi: &[f64]) {
        for v in &mut self.e {
            *v *= decay;
        }
        for (v, p) in self.trace_mut(a).iter_mut().zip(phi) {
            *v += p;
        }
    }

    /// `e_b`.
    pub fn trace(&self, b: usize) -> &[f64] {
        &self.e[b * self.n_features..(b + 1) * self.n_features]
    }

    fn trace_mut(&mut self, b: usize) -> &mut [f64] {
        &mut self.e[b * self.n_features..(b + 1) * self.n_features]
    }

    /// All traces, action-major.
    pub fn all(&self) -> &[f64] {
        &self.e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traces_decay_for_all_actions_and_accumulate_for_the_taken_one() {
        let mut e = AccumulatingTraces::zeros(2, 2);
        e.decay_and_accumulate(0.5, 0, &[1.0, 2.0]);
        e.decay_and_accumulate(0.5, 0, &[1.0, 0.0]);
        e.decay_and_accumulate(0.5, 1, &[4.0, 4.0]);
        assert_eq!(e.trace(0), &[0.75, 0.5]);
        assert_eq!(e.trace(1), &[4.0, 4.0]);
        e.clear();
        assert!(e.all().iter().all(|v| *v == 0.0));
    }
}

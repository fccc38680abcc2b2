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

    /// [`AccumulatingTraces::decay_and_accumulate`] and then `ω_b ← ω_b + step · e_b · s` for
    /// every action b (s elementwise, action-major ω like the traces), in one pass over the
    /// traces: each element is decayed, accumulated and applied with the same operations as
    /// the two steps one after the other, so the results are bit for bit theirs.
    pub fn decay_accumulate_and_apply(
        &mut self,
        decay: f64,
        a: usize,
        phi: &[f64],
        omega: &mut [f64],
        step: f64,
        s: &[f64],
    ) {
        let n = self.n_features;
        for (b, (e, w)) in self.e.chunks_exact_mut(n).zip(omega.chunks_exact_mut(n)).enumerate() {
            decay_and_apply(e, w, decay, (b == a).then_some(phi), step, s);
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

/// One action's part of [`AccumulatingTraces::decay_accumulate_and_apply`]: `e ← decay·e (+ φ
/// for the taken action)`, then `w ← w + step·e·s`, elementwise. Compiled also for AVX2 and
/// AVX-512 and chosen at run time: nothing is fused, so every clone gives the same bits.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn decay_and_apply(e: &mut [f64], w: &mut [f64], decay: f64, phi: Option<&[f64]>, step: f64, s: &[f64]) {
    match phi {
        Some(phi) => {
            for (((e, w), p), s) in e.iter_mut().zip(w.iter_mut()).zip(phi).zip(s) {
                *e = *e * decay + p;
                *w += step * *e * s;
            }
        }
        None => {
            for ((e, w), s) in e.iter_mut().zip(w.iter_mut()).zip(s) {
                *e *= decay;
                *w += step * *e * s;
            }
        }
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

    #[test]
    fn the_fused_update_matches_the_two_steps() {
        let (mut fused, mut apart) = (AccumulatingTraces::zeros(3, 5), AccumulatingTraces::zeros(3, 5));
        let s = [0.5, 0.25, 1.0, 2.0, 0.125];
        let (mut w_fused, mut w_apart) = (vec![0.1; 15], vec![0.1; 15]);
        for (step, a) in [(0.3, 1), (-0.7, 1), (1.1, 2), (0.01, 0)] {
            let phi: Vec<f64> = (0..5).map(|i| (i as f64 * 0.37 + step).cos()).collect();
            fused.decay_accumulate_and_apply(0.9, a, &phi, &mut w_fused, step, &s);
            apart.decay_and_accumulate(0.9, a, &phi);
            for (i, (w, e)) in w_apart.iter_mut().zip(apart.all()).enumerate() {
                *w += step * e * s[i % 5];
            }
        }
        assert_eq!(fused, apart);
        assert_eq!(
            w_fused.iter().map(|w| w.to_bits()).collect::<Vec<_>>(),
            w_apart.iter().map(|w| w.to_bits()).collect::<Vec<_>>()
        );
    }
}

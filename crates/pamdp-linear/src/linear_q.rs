//! Linear action values `Q_ω(s, b) = ω_b · φ(s)`, one weight vector per discrete action
//! (`docs/algorithms.md` §3, §4). The same type holds direct eNAC's softmax preferences (§7).
//! Bare § in this file are sections of `docs/algorithms.md`.

/// `ω_b · φ` for every discrete action `b`; the weights of all actions in one flat,
/// action-major vector `[ω_0, ω_1, …]`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearQ {
    n_features: usize,
    omega: Vec<f64>,
}

impl LinearQ {
    /// All-zero weights (§4.5) for `n_actions` actions over `n_features` features.
    pub fn zeros(n_actions: usize, n_features: usize) -> Self {
        Self { n_features, omega: vec![0.0; n_actions * n_features] }
    }

    /// The number of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.omega.len().checked_div(self.n_features).unwrap_or(0)
    }

    /// The length of φ.
    pub fn num_features(&self) -> usize {
        self.n_features
    }

    /// All weights, action-major.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// All weights, action-major, for in-place updates.
    pub fn omega_mut(&mut self) -> &mut [f64] {
        &mut self.omega
    }

    /// `ω_b`.
    pub fn weights(&self, b: usize) -> &[f64] {
        &self.omega[b * self.n_features..(b + 1) * self.n_features]
    }

    /// `Q(s, b) = ω_b · φ(s)`.
    pub fn value(&self, b: usize, phi: &[f64]) -> f64 {
        dot(self.weights(b), phi)
    }

    /// `Q(s, b)` for every `b`, into `out`: up to four actions per pass over φ, each summed
    /// exactly as [`dot`] sums it, so every value has the bits of [`LinearQ::value`].
    pub fn values(&self, phi: &[f64], out: &mut [f64]) {
        values(&self.omega, self.n_features, phi, out);
    }
}

/// The body of [`LinearQ::values`] for weights `omega` of `n` features per action. Compiled
/// also for AVX2 and AVX-512 and chosen at run time: the four lanes of each sum stay four
/// lanes and nothing is fused, so every clone gives the same bits.
#[multiversion::multiversion(targets("x86_64+avx512f", "x86_64+avx2"))]
fn values(omega: &[f64], n: usize, phi: &[f64], out: &mut [f64]) {
    for (group, q) in out.chunks_mut(4).enumerate() {
        let row = |k: usize| &omega[(4 * group + k) * n..(4 * group + k + 1) * n];
        match q.len() {
            4 => q.copy_from_slice(&dots([row(0), row(1), row(2), row(3)], phi)),
            3 => q.copy_from_slice(&dots([row(0), row(1), row(2)], phi)),
            2 => q.copy_from_slice(&dots([row(0), row(1)], phi)),
            _ => q[0] = dots([row(0)], phi)[0],
        }
    }
}

/// `[x_g · y]` for each row `x_g`, in one pass over `y`: per row four interleaved lanes over
/// the complete groups of four, summed `(l₀ + l₁) + (l₂ + l₃)`, then the rest in order — the same
/// sum whatever the number of rows.
#[inline(always)]
fn dots<const G: usize>(x: [&[f64]; G], y: &[f64]) -> [f64; G] {
    let (yc, yr) = y.as_chunks::<4>();
    let chunks = x.map(|row| {
        debug_assert_eq!(row.len(), y.len());
        row.as_chunks::<4>().0
    });
    let mut lanes = [[0.0; 4]; G];
    for (i, b) in yc.iter().enumerate() {
        for g in 0..G {
            let a = &chunks[g][i];
            for k in 0..4 {
                lanes[g][k] += a[k] * b[k];
            }
        }
    }
    std::array::from_fn(|g| {
        let tail: f64 = x[g][4 * yc.len()..].iter().zip(yr).map(|(a, b)| a * b).sum();
        let l = lanes[g];
        (l[0] + l[1]) + (l[2] + l[3]) + tail
    })
}

/// `x · y`, summed in four interleaved lanes (vectorizes; differs from a left-to-right sum only
/// in rounding): the sum [`LinearQ::values`] forms for every action.
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    dots([x], y)[0]
}

/// `Σ_i x_i (y_i s_i)`, summed in four interleaved lanes like [`dot`].
pub fn dot_scaled(x: &[f64], y: &[f64], s: &[f64]) -> f64 {
    debug_assert!(x.len() == y.len() && y.len() == s.len());
    let mut lanes = [0.0; 4];
    let (xc, xr) = x.as_chunks::<4>();
    let (yc, yr) = y.as_chunks::<4>();
    let (sc, sr) = s.as_chunks::<4>();
    for ((a, b), c) in xc.iter().zip(yc).zip(sc) {
        for k in 0..4 {
            lanes[k] += a[k] * (b[k] * c[k]);
        }
    }
    let tail: f64 = xr.iter().zip(yr).zip(sr).map(|((a, b), c)| a * (b * c)).sum();
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_per_action_dot_products() {
        let mut q = LinearQ::zeros(2, 3);
        q.omega_mut().copy_from_slice(&[1.0, 2.0, 3.0, -1.0, 0.5, 0.0]);
        let mut out = [0.0; 2];
        q.values(&[1.0, 1.0, 2.0], &mut out);
        assert_eq!(out, [9.0, -0.5]);
        assert_eq!(q.num_actions(), 2);
        assert_eq!(q.weights(1), &[-1.0, 0.5, 0.0]);
    }

    #[test]
    fn values_have_the_bits_of_one_dot_per_action() {
        for n_actions in 1..=9 {
            for n in [0, 1, 3, 4, 7, 171] {
                let mut q = LinearQ::zeros(n_actions, n);
                for (i, w) in q.omega_mut().iter_mut().enumerate() {
                    *w = (i as f64 * 0.731).sin() * 1e3_f64.powi(i as i32 % 3);
                }
                let phi: Vec<f64> = (0..n).map(|i| (i as f64 * 1.37).cos()).collect();
                let mut out = vec![f64::NAN; n_actions];
                q.values(&phi, &mut out);
                for (b, v) in out.iter().enumerate() {
                    assert_eq!(v.to_bits(), q.value(b, &phi).to_bits(), "{n_actions} actions, {n} features, b = {b}");
                }
            }
        }
    }

    #[test]
    fn dot_scaled_weights_every_term() {
        for n in 0..11 {
            let x: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
            let expected: f64 = x.iter().map(|v| v * (v * 0.5)).sum();
            assert_eq!(dot_scaled(&x, &x, &vec![0.5; n]), expected, "n = {n}");
        }
    }

    #[test]
    fn dot_handles_every_tail_length() {
        for n in 0..11 {
            let x: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
            let expected: f64 = x.iter().map(|v| v * v).sum();
            assert_eq!(dot(&x, &x), expected, "n = {n}");
        }
    }
}

//! The discrete policy π^d: a softmax (Boltzmann) distribution over linear preferences h_b(s) with
//! temperature τ, and the two reference code bases' ways of sampling from it
//! (`docs/algorithms.md` §1 and §4.6: the walks in §1.3, the greedy branches in §1.4). Bare § in
//! this file are sections of `docs/algorithms.md`.
//!
//! `π^d(b|s) = exp(h_b/τ) / Σ_c exp(h_c/τ)`, evaluated as the references do: the preferences are divided
//! by τ first and the largest scaled preference is subtracted before `exp`, which reproduces their
//! probability vectors bit for bit. τ = 0 is the greedy policy (one-hot at the first maximum).
//!
//! A draw `u ~ U[0, 1)` is turned into an action by walking the probabilities with subtraction,
//! `u -= p_i`, not over precomputed cumulative sums; the comparison and the fallback differ
//! between the code bases ([`SoftmaxRule`]).

use pamdp_core::seed::Rng;
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// MPDQN takes its greedy branch (no draw) whenever τ is below this (§1.4).
pub const MPDQN_GREEDY_BELOW: f64 = 1e-16;

/// The reference code base's sampling walk and greedy branch (§1.3, §1.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SoftmaxRule {
    /// ORIG: walk `u -= p_i` and return the first i with `u <= p_i`, falling back to index 0.
    /// τ = 0 gives the one-hot vector at the first maximum, still walked with one draw (so u = 0
    /// picks index 0 even when p_0 = 0).
    Orig,
    /// MPDQN: return the first i with `u < p_i`, or nothing when rounding lets the walk fall
    /// through. τ = 0 or τ < 10⁻¹⁶ returns the first argmax without drawing.
    Mpdqn,
}

impl SoftmaxRule {
    /// Whether `u` selects the current index, given the remaining mass `p` of that index.
    fn accepts(self, u: f64, p: f64) -> bool {
        match self {
            Self::Orig => u <= p,
            Self::Mpdqn => u < p,
        }
    }

    /// The index returned when the walk finds nothing.
    fn fallback(self) -> Option<usize> {
        match self {
            Self::Orig => Some(0),
            Self::Mpdqn => None,
        }
    }

    /// Whether this rule answers with `argmax` and no draw at temperature `tau`.
    fn is_greedy(self, tau: f64) -> bool {
        match self {
            Self::Orig => false,
            Self::Mpdqn => tau == 0.0 || tau < MPDQN_GREEDY_BELOW,
        }
    }
}

/// π^d(b|s) = exp(q_b/τ)/Σ exp(q_c/τ), max subtracted; τ = 0 → one-hot at the first maximum.
///
/// Writes one probability per preference into `out[..q.len()]`. The scaled preferences `q_b/τ` are formed
/// first and their maximum subtracted (the references' order, bit-exact on their data); if a
/// scaled preference overflows to ±∞ the differences `(q_b − max q)/τ` are used instead, so finite `q`
/// and τ never give NaN. Any τ that is not positive (0, negative, NaN) is treated as τ = 0.
/// The preferences must be finite for the result to be a distribution.
///
/// # Panics
/// If `out` is shorter than `q`.
pub fn probabilities(q: &[f64], tau: f64, out: &mut [f64]) {
    let out = &mut out[..q.len()];
    if tau > 0.0 {
        exponentials(q, tau, out);
        let total: f64 = out.iter().sum();
        out.iter_mut().for_each(|p| *p /= total);
    } else {
        one_hot(greedy(q), out);
    }
}

/// `exp(q_b/τ − max_c q_c/τ)` into `out`, or `exp((q_b − max q)/τ)` when the scaled maximum
/// overflows.
fn exponentials(q: &[f64], tau: f64, out: &mut [f64]) {
    let scaled_max = q.iter().map(|&h| h / tau).fold(f64::NEG_INFINITY, f64::max);
    if scaled_max.is_finite() {
        out.iter_mut().zip(q).for_each(|(e, &h)| *e = (h / tau - scaled_max).exp());
    } else {
        let max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        out.iter_mut().zip(q).for_each(|(e, &h)| *e = ((h - max) / tau).exp());
    }
}

/// Writes the one-hot vector of index `i` into `out`.
fn one_hot(i: usize, out: &mut [f64]) {
    out.iter_mut().enumerate().for_each(|(j, p)| *p = if j == i { 1.0 } else { 0.0 });
}

/// First index of the maximum (`numpy.argmax`); 0 for an empty slice. A NaN preference never wins
/// unless it comes first.
pub fn greedy(q: &[f64]) -> usize {
    let mut best = 0;
    for (i, &h) in q.iter().enumerate().skip(1) {
        if h > q[best] {
            best = i;
        }
    }
    best
}

/// The walk of `rule` over `probs` with the unit draw `u` (None: MPDQN fell through).
///
/// For each index i in turn: if `u <= p_i` (ORIG) or `u < p_i` (MPDQN) return i, else
/// `u -= p_i`. When no index matches ORIG returns `Some(0)` and MPDQN `None`.
pub fn walk(probs: &[f64], u: f64, rule: SoftmaxRule) -> Option<usize> {
    let mut rest = u;
    for (i, &p) in probs.iter().enumerate() {
        if rule.accepts(rest, p) {
            return Some(i);
        }
        rest -= p;
    }
    rule.fallback()
}

/// One decision of π^d: the greedy branch, or [`probabilities`] + one draw
/// `u = rng.random::<f64>()` + [`walk`].
///
/// * [`SoftmaxRule::Orig`] always draws exactly one `u`, also at τ = 0.
/// * [`SoftmaxRule::Mpdqn`] at τ = 0 or τ < 10⁻¹⁶ returns [`greedy`] and draws nothing.
///
/// Where MPDQN's walk falls through (its reference returns `None` and crashes a moment later,
/// probability ~10⁻¹⁶ per draw: rounding left u above the summed probabilities), the **last
/// action with non-zero probability** is taken instead: that is where u, being just below the
/// total mass, belongs. `probs` is scratch of length ≥ `q.len()` and holds the probabilities
/// afterwards (untouched on MPDQN's greedy branch); nothing is allocated. An empty `q` gives 0.
///
/// # Panics
/// If `probs` is shorter than `q`.
pub fn select(rule: SoftmaxRule, q: &[f64], tau: f64, probs: &mut [f64], rng: &mut Rng) -> usize {
    if rule.is_greedy(tau) {
        return greedy(q);
    }
    let probs = &mut probs[..q.len()];
    probabilities(q, tau, probs);
    let u = rng.random::<f64>();
    walk(probs, u, rule).unwrap_or_else(|| last_non_zero(probs))
}

/// `g_b += (1[a = b] − π^d(b|s)) φ(s) / τ` for every action b: the log-gradient of the softmax
/// policy with linear preferences `h_b = ω_b·φ(s)` with respect to ω, `∂ log π^d(a|s) / ∂ω_b`,
/// accumulated into `g` (action-major blocks of `φ.len()`), as direct eNAC differentiates it
/// (`docs/algorithms.md` §7). `probs` is scratch of length ≥ `h.len()` and holds π^d(·|s)
/// afterwards. τ must be positive.
///
/// # Panics
/// If `probs` is shorter than `h` or `g` is not `h.len() · φ.len()` long.
pub fn add_grad_log(h: &[f64], tau: f64, a: usize, phi: &[f64], probs: &mut [f64], g: &mut [f64]) {
    assert_eq!(g.len(), h.len() * phi.len(), "softmax log-gradient length");
    probabilities(h, tau, probs);
    for (b, block) in g.chunks_exact_mut(phi.len()).enumerate() {
        let coef = (f64::from(u8::from(a == b)) - probs[b]) / tau;
        for (gi, p) in block.iter_mut().zip(phi) {
            *gi += coef * p;
        }
    }
}

/// The last index with a positive probability (0 if there is none).
fn last_non_zero(probs: &[f64]) -> usize {
    probs.iter().rposition(|&p| p > 0.0).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use pamdp_core::seed::rng_from_seed;
    use proptest::prelude::*;

    #[test]
    fn hand_computed_probabilities() {
        let mut p = [0.0; 3];
        probabilities(&[0.0, 2f64.ln(), 0.0], 1.0, &mut p);
        assert_relative_eq!(p.as_slice(), [0.25, 0.5, 0.25].as_slice(), max_relative = 1e-15);
        probabilities(&[1.0, 1.0 + 2.0 * 3f64.ln()], 2.0, &mut p);
        assert_relative_eq!(&p[..2], [0.25, 0.75].as_slice(), max_relative = 1e-15);
    }

    #[test]
    fn temperature_zero_and_below_is_one_hot_at_the_first_max() {
        let mut p = [9.0; 3];
        for tau in [0.0, -1.0, f64::NAN] {
            probabilities(&[0.3, 0.9, 0.9], tau, &mut p);
            assert_eq!(p, [0.0, 1.0, 0.0]);
        }
    }

    #[test]
    fn overflowing_scaled_preferences_fall_back_to_differences() {
        let mut p = [0.0; 3];
        probabilities(&[1e300, 1e300, -1e300], 1e-300, &mut p);
        assert_eq!(p, [0.5, 0.5, 0.0]);
        probabilities(&[-1e308, 1e308, 0.0], 1e-10, &mut p);
        assert_eq!(p, [0.0, 1.0, 0.0]);
    }

    #[test]
    fn greedy_takes_the_first_of_tied_maxima() {
        assert_eq!(greedy(&[1.0, 3.0, 3.0, 2.0]), 1);
        assert_eq!(greedy(&[-1.0, -1.0]), 0);
        assert_eq!(greedy(&[]), 0);
        assert_eq!(greedy(&[0.0, f64::NAN, 1.0]), 2);
    }

    #[test]
    fn walk_compares_before_subtracting() {
        let third = 1.0 / 3.0;
        let p = [third; 3];
        assert_eq!(walk(&p, third, SoftmaxRule::Orig), Some(0));
        assert_eq!(walk(&p, third, SoftmaxRule::Mpdqn), Some(1));
        assert_eq!(walk(&p, 0.0, SoftmaxRule::Mpdqn), Some(0));
    }

    #[test]
    fn walk_edge_cases() {
        let one_hot = [0.0, 1.0, 0.0];
        assert_eq!(walk(&one_hot, 0.0, SoftmaxRule::Orig), Some(0));
        assert_eq!(walk(&one_hot, 0.0, SoftmaxRule::Mpdqn), Some(1));
        let short = [0.25, 0.25];
        assert_eq!(walk(&short, 0.75, SoftmaxRule::Orig), Some(0));
        assert_eq!(walk(&short, 0.75, SoftmaxRule::Mpdqn), None);
        assert_eq!(walk(&[], 0.5, SoftmaxRule::Orig), Some(0));
        assert_eq!(walk(&[], 0.5, SoftmaxRule::Mpdqn), None);
    }

    #[test]
    fn mpdqn_fall_through_takes_the_last_non_zero_action() {
        assert_eq!(last_non_zero(&[0.2, 0.8, 0.0]), 1);
        assert_eq!(last_non_zero(&[0.0, 0.0]), 0);
    }

    #[test]
    fn select_writes_the_probabilities_and_follows_the_draw() {
        let q = [1.0, 2.0, 3.0];
        let mut probs = [0.0; 3];
        for seed in 0..20 {
            let mut rng = rng_from_seed(seed);
            let mut twin = rng.clone();
            let a = select(SoftmaxRule::Orig, &q, 1.0, &mut probs, &mut rng);
            let u = twin.random::<f64>();
            let mut expected = [0.0; 3];
            probabilities(&q, 1.0, &mut expected);
            assert_eq!(probs, expected);
            assert_eq!(Some(a), walk(&expected, u, SoftmaxRule::Orig));
        }
    }

    #[test]
    fn the_log_gradient_matches_finite_differences() {
        // h_b = ω_b·φ with two actions and two features: d/dω_{b,i} log π(a) = (1[a=b] − π_b) φ_i / τ.
        let (phi, tau, a) = ([0.7, -1.3], 0.8, 1);
        let omega = [0.2, -0.4, 0.9, 0.1];
        let log_pi = |w: &[f64]| {
            let h = [w[0] * phi[0] + w[1] * phi[1], w[2] * phi[0] + w[3] * phi[1]];
            let mut p = [0.0; 2];
            probabilities(&h, tau, &mut p);
            p[a].ln()
        };
        let h = [omega[0] * phi[0] + omega[1] * phi[1], omega[2] * phi[0] + omega[3] * phi[1]];
        let mut g = [0.5; 4];
        add_grad_log(&h, tau, a, &phi, &mut [0.0; 2], &mut g);
        for i in 0..4 {
            let (mut up, mut down) = (omega, omega);
            up[i] += 1e-6;
            down[i] -= 1e-6;
            let numeric = (log_pi(&up) - log_pi(&down)) / 2e-6;
            assert_relative_eq!(g[i] - 0.5, numeric, max_relative = 1e-7);
        }
    }

    fn preferences() -> impl Strategy<Value = Vec<f64>> {
        let magnitude = prop_oneof![-1e3..1e3f64, -1e300..1e300f64, -1.0..1.0f64];
        prop::collection::vec(magnitude, 1..8)
    }

    fn temperatures() -> impl Strategy<Value = f64> {
        prop_oneof![1e-300..1e-290f64, 1e-20..1e-10f64, 1e-3..1e3f64, 1e290..1e300f64, Just(0.0)]
    }

    proptest! {
        #[test]
        fn probabilities_form_a_distribution(q in preferences(), tau in temperatures()) {
            let mut p = vec![0.0; q.len()];
            probabilities(&q, tau, &mut p);
            prop_assert!(p.iter().all(|x| (0.0..=1.0).contains(x)), "{p:?}");
            prop_assert!((p.iter().sum::<f64>() - 1.0).abs() <= 1e-12, "{p:?}");
            prop_assert!(p[greedy(&q)] >= p.iter().copied().fold(0.0, f64::max));
        }
    }
}

//! eNAC on one-step parameterized bandits with a known optimum: the natural-gradient steps must
//! drive the Gaussian policy's mean to the optimum.
//!
//! Each rollout is one decision: `x ~ N(θᵀψ(s), σ²)`, reward `r = −(x − x*(s))²`, and the true
//! score `g = (x − μ)ψ/σ²`. Then `E[R | x] = −ε² − 2ε(μ − x*) − (μ − x*)²` with `ε = x − μ`,
//! so the regression of R on g finds `w = −2σ²(θ − θ*)`: with β = 1/(4σ²) each update halves the
//! distance to θ*, up to the regression noise. That noise (from the ε² term, heteroscedastic)
//! leaves θ hovering around θ* with a spread ∝ σ²: about 0.02 for σ = 0.2 and N = 50.

use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_linear::enac::{BaselineFeatures, EnacBatch, EnacParams, NUMPY_RCOND, apply_step};
use rand::RngExt;
use rand_distr::StandardNormal;

/// The exploration standard deviation σ.
const SIGMA: f64 = 0.2;

/// A one-step contextual bandit: context s ~ U[−1, 1], features ψ(s), optimum x*(s) = θ*ᵀψ(s).
struct Bandit {
    /// θ*, the optimal weights.
    optimum: Vec<f64>,
    /// Whether ψ(s) = (1, s) (else ψ = (1) and the context is ignored).
    contextual: bool,
}

impl Bandit {
    fn features(&self, s: f64) -> Vec<f64> {
        if self.contextual { vec![1.0, s] } else { vec![1.0] }
    }

    /// φ0 of the start state: the return's context-dependent part, −((θ − θ*)ᵀψ(s))², is
    /// quadratic in s, so (1, s, s²) (the Goal baseline read from s0 = (0, s)) is the exact
    /// baseline; without context (1) is.
    fn baseline(&self) -> BaselineFeatures {
        if self.contextual { BaselineFeatures::GoalPlayerY } else { BaselineFeatures::Constant }
    }

    /// One rollout under θ: returns (g, s0, R).
    fn rollout(&self, theta: &[f64], rng: &mut Rng) -> (Vec<f64>, Vec<f64>, f64) {
        let s = 2.0 * rng.random::<f64>() - 1.0;
        let psi = self.features(s);
        let dot = |w: &[f64]| w.iter().zip(&psi).map(|(a, b)| a * b).sum::<f64>();
        let mu = dot(theta);
        let x = mu + SIGMA * rng.sample::<f64, _>(StandardNormal);
        let reward = -(x - dot(&self.optimum)).powi(2);
        let g = psi.iter().map(|p| (x - mu) * p / (SIGMA * SIGMA)).collect();
        (g, vec![0.0, s], reward)
    }

    /// Runs `updates` eNAC updates from θ = 0 and returns the final θ.
    fn learn(&self, params: &EnacParams, updates: usize, seed: u64) -> Vec<f64> {
        params.validate().unwrap();
        let n = self.optimum.len();
        let mut rng = rng_from_seed(seed);
        let mut theta = vec![0.0; n];
        let mut batch = EnacBatch::new(n, self.baseline(), params.rollouts);
        let mut w = vec![0.0; n];
        for _ in 0..updates {
            batch.clear();
            while !batch.is_full() {
                let (g, s0, ret) = self.rollout(&theta, &mut rng);
                batch.push(&g, &s0, ret);
            }
            batch.natural_gradient(params.rcond, &mut w).unwrap();
            apply_step(&mut theta, &w, params);
        }
        theta
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// N = 50, β = 1/(4σ²) (halving the distance per update), no normalisation.
const RAW: EnacParams =
    EnacParams { rollouts: 50, step_size: 1.0 / (4.0 * SIGMA * SIGMA), normalise: false, rcond: NUMPY_RCOND };

#[test]
fn one_feature_bandit_converges_to_the_optimum() {
    let bandit = Bandit { optimum: vec![2.5], contextual: false };
    // Distances 0.013–0.024 for these seeds; the largest over seeds 100–299 is 0.087.
    for seed in [1, 2, 3] {
        let theta = bandit.learn(&RAW, 30, seed);
        assert!(distance(&theta, &bandit.optimum) < 0.1, "seed {seed}: θ = {theta:?}");
    }
}

#[test]
fn contextual_bandit_converges_to_the_optimum() {
    let bandit = Bandit { optimum: vec![-1.0, 3.0], contextual: true };
    // Distances 0.030–0.063 for these seeds; the largest over seeds 100–299 is 0.132.
    for seed in [4, 5, 6] {
        let theta = bandit.learn(&RAW, 40, seed);
        assert!(distance(&theta, &bandit.optimum) < 0.15, "seed {seed}: θ = {theta:?}");
    }
}

#[test]
fn normalised_steps_reach_the_optimum_within_a_few_step_sizes() {
    // ‖step‖ = β always, so θ walks straight to θ* and then hovers within about β of it.
    let bandit = Bandit { optimum: vec![-1.0, 3.0], contextual: true };
    let params = EnacParams { step_size: 0.1, normalise: true, ..RAW };
    // Distance 0.073 for this seed; the largest over seeds 100–299 is 0.175.
    let theta = bandit.learn(&params, 60, 7);
    assert!(distance(&theta, &bandit.optimum) < 0.25, "θ = {theta:?}");
}

#[test]
fn the_first_update_points_along_the_natural_gradient() {
    // From θ = 0, β·w ≈ −2σ²β(θ − θ*) = θ*/2: check it closely, with many rollouts.
    let bandit = Bandit { optimum: vec![-1.0, 3.0], contextual: true };
    let params = EnacParams { rollouts: 2000, ..RAW };
    // Off by 0.006 for this seed.
    let theta = bandit.learn(&params, 1, 8);
    let expected: Vec<f64> = bandit.optimum.iter().map(|t| t / 2.0).collect();
    assert!(distance(&theta, &expected) < 0.05, "θ = {theta:?}, expected ≈ {expected:?}");
}

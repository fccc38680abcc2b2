//! Sarsa(λ) on a tiny chain MDP converges to the analytic action values.
//!
//! Chain of states 0..=4; action 0 steps left (staying at 0), action 1 steps right; entering
//! state 4 ends the episode with reward 1, every other reward is 0; γ = 0.9. The behaviour
//! policy is uniform, so Sarsa(λ) with one-hot features evaluates `Q^π` of the uniform policy,
//! which solves the linear Bellman equations below.

use pamdp_core::seed::rng_from_seed;
use pamdp_linear::{LinearQ, SarsaLambda, SarsaParams, StepSize, Transition, TruncationRule};
use rand::RngExt;

const N: usize = 5;
const GAMMA: f64 = 0.9;

fn next(s: usize, a: usize) -> usize {
    if a == 0 { s.saturating_sub(1) } else { s + 1 }
}

/// `Q^π` of the uniform policy by iterating the Bellman equations to convergence.
fn analytic_q() -> [[f64; 2]; N - 1] {
    let mut q = [[0.0; 2]; N - 1];
    for _ in 0..10_000 {
        let v = |s: usize, q: &[[f64; 2]; N - 1]| if s == N - 1 { 0.0 } else { 0.5 * (q[s][0] + q[s][1]) };
        let mut new = q;
        for (s, row) in new.iter_mut().enumerate() {
            for (a, value) in row.iter_mut().enumerate() {
                let s2 = next(s, a);
                let r = if s2 == N - 1 { 1.0 } else { 0.0 };
                *value = r + GAMMA * v(s2, &q);
            }
        }
        q = new;
    }
    q
}

fn one_hot(s: usize) -> [f64; N] {
    let mut phi = [0.0; N];
    phi[s] = 1.0;
    phi
}

#[test]
fn sarsa_lambda_learns_the_uniform_policys_action_values() {
    let params = SarsaParams {
        alpha: StepSize::Decaying { alpha0: 0.2, horizon: 2000.0 },
        lambda: 0.5,
        gamma: GAMMA,
        smdp_discount: false,
        bootstrap_terminal: false,
        truncation: TruncationRule::AsTerminal,
    };
    params.validate("sarsa").unwrap();
    let mut sarsa = SarsaLambda::new(params, 2, &[1.0; N]);
    let mut q = LinearQ::zeros(2, N);
    let mut rng = rng_from_seed(5);
    for episode in 0..40_000 {
        sarsa.begin_episode(episode);
        let mut s = 0;
        let mut a = rng.random_range(0..2);
        loop {
            let s2 = next(s, a);
            let terminal = s2 == N - 1;
            let a2 = rng.random_range(0..2);
            let (phi, phi_next) = (one_hot(s), one_hot(s2));
            let reward = if terminal { 1.0 } else { 0.0 };
            let t = Transition {
                phi: &phi,
                action: a,
                reward,
                phi_next: &phi_next,
                action_next: a2,
                terminated: terminal,
                truncated: false,
                frames: 1,
            };
            sarsa.update(&mut q, &t).unwrap();
            if terminal {
                break;
            }
            (s, a) = (s2, a2);
        }
    }
    let analytic = analytic_q();
    for (s, row) in analytic.iter().enumerate() {
        for (a, expected) in row.iter().enumerate() {
            let learned = q.value(a, &one_hot(s));
            assert!((learned - expected).abs() < 0.02, "Q({s}, {a}): learned {learned}, analytic {expected}");
        }
    }
}

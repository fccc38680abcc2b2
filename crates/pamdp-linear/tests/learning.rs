//! Learning smoke tests: with a fixed seed and a small budget, every preset's greedy policy
//! (τ = 0, Σ = 0) beats the greedy policy of its own initial agent (ω = 0, θ = θ0) on a
//! separately seeded evaluation environment — except direct eNAC on Platform, whose policy is
//! a near-greedy softmax (τ = 0.01) that starts uniform (ω = 0): there the training returns
//! of the last episodes beat those of the first.

mod common;

use pamdp_core::evaluate_greedy;
use pamdp_core::seed::derive_seed;
use pamdp_linear::{LinearLearner, presets};

const EVAL_EPISODES: u64 = 200;

/// (greedy metric before, after): the goal rate on Goal, the mean return on Platform.
fn before_and_after(name: &str, episodes: u64, seed: u64) -> (f64, f64) {
    let preset = presets::by_name(name).unwrap();
    let goal = preset.env.domain == pamdp_domains::Domain::Goal;
    let mut learner = LinearLearner::new(preset.clone(), seed + 1).unwrap();
    let metric = |learner: &mut LinearLearner| {
        let mut eval_env = preset.env.live(1000 + seed);
        let eval = evaluate_greedy(learner.agent_mut(), eval_env.as_mut(), EVAL_EPISODES).unwrap();
        if goal { eval.success_rate } else { eval.mean_return }
    };
    let before = metric(&mut learner);
    let mut env = preset.env.live(seed);
    common::train(&mut learner, env.as_mut(), episodes, None);
    let after = metric(&mut learner);
    eprintln!("{name}: {before:.3} → {after:.3} after {episodes} episodes");
    (before, after)
}

fn assert_learns(name: &str, episodes: u64, seed: u64, margin: f64) {
    let (before, after) = before_and_after(name, episodes, seed);
    assert!(
        after > before + margin,
        "{name}: greedy metric {before} before training, {after} after {episodes} episodes"
    );
}

#[test]
fn goal_qpamdp1_orig_learns() {
    assert_learns("goal-qpamdp1-orig", 3000, 1, 0.1);
}

#[test]
fn goal_qpamdp_inf_orig_learns() {
    assert_learns("goal-qpamdp-inf-orig", 3000, 1, 0.1);
}

#[test]
fn goal_direct_enac_orig_learns() {
    assert_learns("goal-direct-enac-orig", 3000, 1, 0.05);
}

#[test]
fn goal_fixed_sarsa_orig_learns() {
    assert_learns("goal-fixed-sarsa-orig", 3000, 1, 0.1);
}

#[test]
fn goal_qpamdp_mpdqn_learns() {
    assert_learns("goal-qpamdp-mpdqn", 4100, 1, 0.1);
}

#[test]
fn platform_qpamdp1_orig_learns() {
    assert_learns("platform-qpamdp1-orig", 10_100, 1, 0.1);
}

#[test]
fn platform_qpamdp_inf_orig_learns() {
    assert_learns("platform-qpamdp-inf-orig", 10_100, 1, 0.1);
}

#[test]
fn platform_direct_enac_orig_learns() {
    let preset = presets::by_name("platform-direct-enac-orig").unwrap();
    // The streams of `pamdp train --preset platform-direct-enac-orig --seed 0`.
    let mut learner = LinearLearner::new(preset.clone(), derive_seed(0, "agent", 0)).unwrap();
    let mut env = preset.env.live(derive_seed(0, "env", 0));
    let returns: Vec<f64> = common::train(&mut learner, env.as_mut(), 3000, None).iter().map(|r| r.ret).collect();
    let mean = |r: &[f64]| r.iter().sum::<f64>() / r.len() as f64;
    let (first, last) = (mean(&returns[..500]), mean(&returns[2500..]));
    eprintln!(
        "platform-direct-enac-orig: training return {first:.3} in the first 500 episodes, {last:.3} in the last 500"
    );
    assert!(last > first + 0.1, "first 500 episodes {first}, last 500 {last}");
}

#[test]
fn platform_fixed_sarsa_orig_learns() {
    assert_learns("platform-fixed-sarsa-orig", 2000, 1, 0.1);
}

#[test]
fn platform_qpamdp_mpdqn_learns() {
    assert_learns("platform-qpamdp-mpdqn", 10_100, 1, 0.1);
}

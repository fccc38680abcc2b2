//! The phase schedules meet the episode budget as specified (`docs/algorithms.md` §2.4): the
//! phase of every training episode, under both budget rules, for Q-PAMDP, direct eNAC and fixed
//! Sarsa, and what a sink that stops training leaves.

mod common;

use std::ops::ControlFlow;

use pamdp_core::{Learner, TrainStop};
use pamdp_linear::{Algorithm, BudgetRule, LinearLearner, Phase, Preset, QPamdpSchedule, presets};

/// Trains `preset` for `episodes` and returns the phases as (phase, run length) pairs.
fn phases(preset: Preset, episodes: u64) -> (Vec<(&'static str, u64)>, LinearLearner) {
    let mut learner = LinearLearner::new(preset.clone(), 8).unwrap();
    let mut env = preset.env.live(7);
    let records = common::train(&mut learner, env.as_mut(), episodes, None);
    assert_eq!(learner.episodes(), records.len() as u64);
    assert!(records.iter().enumerate().all(|(i, r)| r.episode == i as u64), "episodes are numbered in order");
    let mut runs: Vec<(&'static str, u64)> = Vec::new();
    for r in &records {
        match runs.last_mut() {
            Some((phase, n)) if *phase == r.phase => *n += 1,
            _ => runs.push((r.phase, 1)),
        }
    }
    (runs, learner)
}

/// `goal-qpamdp1-orig` with a small schedule: N_init 30, 3 × 5 rollouts, N_relearn 7.
fn small_qpamdp(rule: BudgetRule) -> Preset {
    let mut preset = presets::by_name("goal-qpamdp1-orig").unwrap();
    let Algorithm::QPamdp(p) = &mut preset.algorithm else { unreachable!() };
    p.schedule = QPamdpSchedule { init_episodes: 30, updates_per_cycle: 3, relearn_episodes: 7 };
    p.enac.rollouts = 5;
    p.budget_rule = rule;
    preset.episodes = 100;
    preset
}

const INIT: &str = Phase::Init.as_str();
const ENAC: &str = Phase::Enac.as_str();
const RELEARN: &str = Phase::Relearn.as_str();
const FIXED_SARSA: &str = Phase::FixedSarsa.as_str();

#[test]
fn exact_budget_cuts_the_schedule_at_the_budget() {
    let (runs, _) = phases(small_qpamdp(BudgetRule::Exact), 100);
    let cycle = [(ENAC, 15), (RELEARN, 7)];
    let mut expected = vec![(INIT, 30)];
    for _ in 0..3 {
        expected.extend(cycle);
    }
    expected.push((ENAC, 4));
    assert_eq!(runs, expected);
}

#[test]
fn overshoot_stops_after_the_first_update_past_the_budget() {
    // MPDQN: 30 + 3 × (15 + 7) = 96 ≤ 100, then one update (5 rollouts) reaches 101 > 100.
    let (runs, _) = phases(small_qpamdp(BudgetRule::Overshoot), 100);
    let mut expected = vec![(INIT, 30)];
    for _ in 0..3 {
        expected.extend([(ENAC, 15), (RELEARN, 7)]);
    }
    expected.push((ENAC, 5));
    assert_eq!(runs, expected);
    // A Sarsa phase ends once the count exceeds the budget; one eNAC update still follows.
    let (runs, _) = phases(small_qpamdp(BudgetRule::Overshoot), 50);
    assert_eq!(runs, vec![(INIT, 30), (ENAC, 15), (RELEARN, 6), (ENAC, 5)]);
}

#[test]
fn mpdqn_goal_default_budget_gives_20050_episodes() {
    // 4000 Sarsa episodes, then 321 eNAC updates.
    let (runs, _) = phases(presets::by_name("goal-qpamdp-mpdqn").unwrap(), 20_000);
    assert_eq!(runs, vec![(INIT, 4000), (ENAC, 321 * 50)]);
}

#[test]
fn an_incomplete_enac_batch_updates_nothing() {
    let mut preset = presets::by_name("goal-direct-enac-orig").unwrap();
    let Algorithm::DirectEnac(p) = &mut preset.algorithm else { unreachable!() };
    p.enac.rollouts = 5;
    let (runs_20, after_20) = phases(preset.clone(), 20);
    let (runs_23, after_23) = phases(preset.clone(), 23);
    assert_eq!(runs_20, vec![(ENAC, 20)]);
    assert_eq!(runs_23, vec![(ENAC, 23)]);
    assert_eq!(after_20.agent().policy().theta(), after_23.agent().policy().theta());
    assert_eq!(after_20.agent().omega(), after_23.agent().omega());
    let (_, after_25) = phases(preset, 25);
    assert_ne!(after_20.agent().policy().theta(), after_25.agent().policy().theta(), "a fifth full batch updates θ");
}

#[test]
fn fixed_sarsa_runs_exactly_the_budget() {
    let (runs, learner) = phases(presets::by_name("platform-fixed-sarsa-orig").unwrap(), 321);
    assert_eq!(runs, vec![(FIXED_SARSA, 321)]);
    assert_eq!(learner.agent().policy().theta(), presets::by_name("platform-fixed-sarsa-orig").unwrap().policy.theta0);
}

#[test]
fn a_sink_that_breaks_stops_training_after_that_episode() {
    for rule in [BudgetRule::Exact, BudgetRule::Overshoot] {
        // Episode 32 is the third rollout of the first eNAC batch: the batch is not complete.
        for stop_after in [3, 32] {
            let preset = small_qpamdp(rule);
            let mut learner = LinearLearner::new(preset.clone(), 8).unwrap();
            let theta0 = learner.agent().policy().theta().to_vec();
            let mut env = preset.env.live(7);
            let mut seen = 0;
            let stop = learner
                .train(env.as_mut(), 100, &mut |r, _| {
                    seen += 1;
                    if r.episode == stop_after { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
                })
                .unwrap();
            assert_eq!((stop, learner.episodes(), seen), (TrainStop::Sink, stop_after + 1, stop_after + 1), "{rule:?}");
            assert_eq!(learner.agent().policy().theta(), theta0.as_slice(), "an incomplete batch updates nothing");
        }
    }
}

#[test]
fn a_restarted_learner_runs_its_schedule_from_the_start_on_its_weights() {
    let preset = small_qpamdp(BudgetRule::Exact);
    let (_, mut learner) = phases(preset.clone(), 60);
    let theta = learner.agent().policy().theta().to_vec();
    learner.restart();
    assert_eq!(learner.episodes(), 0);
    assert_eq!(learner.agent().policy().theta(), theta.as_slice(), "the weights stay");
    let mut env = preset.env.live(9);
    let records = common::train(&mut learner, env.as_mut(), 40, None);
    assert_eq!((records[0].episode, records[0].phase, records[30].phase), (0, INIT, ENAC));
}

//! The phase schedules meet the episode budget as specified (`algorithms.md` §2): the phase of
//! every training episode, under both budget rules, for Q-PAMDP, direct eNAC and fixed Sarsa.

use pamdp_core::seed::rng_from_seed;
use pamdp_linear::{Algorithm, BudgetRule, EpisodeRecord, Phase, Preset, QPamdpSchedule, Trainer, presets};

/// Trains `preset` for `episodes` and returns the phases as (phase, run length) pairs.
fn phases(preset: Preset, episodes: u64) -> (Vec<(Phase, u64)>, Trainer) {
    let mut trainer = Trainer::new(preset.clone()).unwrap();
    let mut env = preset.env.build(7);
    let mut rng = rng_from_seed(8);
    let mut records: Vec<EpisodeRecord> = Vec::new();
    let ran = trainer.train(env.as_mut(), episodes, &mut rng, &mut |r, _| records.push(*r)).unwrap();
    assert_eq!(ran, records.len() as u64);
    assert!(records.iter().enumerate().all(|(i, r)| r.episode == i as u64), "episodes are numbered in order");
    let mut runs: Vec<(Phase, u64)> = Vec::new();
    for r in &records {
        match runs.last_mut() {
            Some((phase, n)) if *phase == r.phase => *n += 1,
            _ => runs.push((r.phase, 1)),
        }
    }
    (runs, trainer)
}

/// `goal-qpamdp1-orig` with a small schedule: N_init 30, 3 × 5 rollouts, N_relearn 7.
fn small_qpamdp(rule: BudgetRule) -> Preset {
    let mut preset = presets::by_name("goal-qpamdp1-orig").unwrap();
    let Algorithm::Qpamdp(p) = &mut preset.algorithm else { unreachable!() };
    p.schedule = QPamdpSchedule { init_episodes: 30, updates_per_cycle: 3, relearn_episodes: 7 };
    p.enac.rollouts = 5;
    p.budget_rule = rule;
    preset.episodes = 100;
    preset
}

use Phase::{Enac, Init, Relearn, Sarsa};

#[test]
fn exact_budget_cuts_the_schedule_at_the_budget() {
    let (runs, _) = phases(small_qpamdp(BudgetRule::Exact), 100);
    let cycle = [(Enac, 15), (Relearn, 7)];
    let mut expected = vec![(Init, 30)];
    for _ in 0..3 {
        expected.extend(cycle);
    }
    expected.push((Enac, 4));
    assert_eq!(runs, expected);
}

#[test]
fn overshoot_stops_after_the_first_update_past_the_budget() {
    // MPDQN: 30 + 3 × (15 + 7) = 96 ≤ 100, then one update (5 rollouts) reaches 101 > 100.
    let (runs, _) = phases(small_qpamdp(BudgetRule::Overshoot), 100);
    let mut expected = vec![(Init, 30)];
    for _ in 0..3 {
        expected.extend([(Enac, 15), (Relearn, 7)]);
    }
    expected.push((Enac, 5));
    assert_eq!(runs, expected);
    // A Sarsa phase ends once the count exceeds the budget; one eNAC update still follows.
    let (runs, _) = phases(small_qpamdp(BudgetRule::Overshoot), 50);
    assert_eq!(runs, vec![(Init, 30), (Enac, 15), (Relearn, 6), (Enac, 5)]);
}

#[test]
fn mpdqn_goal_default_budget_gives_20050_episodes() {
    // algorithms.md §2: 4000 Sarsa episodes, then 321 eNAC updates.
    let (runs, _) = phases(presets::by_name("goal-qpamdp-mpdqn").unwrap(), 20_000);
    assert_eq!(runs, vec![(Init, 4000), (Enac, 321 * 50)]);
}

#[test]
fn an_incomplete_enac_batch_updates_nothing() {
    let mut preset = presets::by_name("goal-enac-orig").unwrap();
    let Algorithm::DirectEnac(p) = &mut preset.algorithm else { unreachable!() };
    p.enac.rollouts = 5;
    let (runs_20, after_20) = phases(preset.clone(), 20);
    let (runs_23, after_23) = phases(preset.clone(), 23);
    assert_eq!(runs_20, vec![(Enac, 20)]);
    assert_eq!(runs_23, vec![(Enac, 23)]);
    assert_eq!(after_20.agent().policy().theta(), after_23.agent().policy().theta());
    assert_eq!(after_20.agent().omega(), after_23.agent().omega());
    let (_, after_25) = phases(preset, 25);
    assert_ne!(after_20.agent().policy().theta(), after_25.agent().policy().theta(), "a fifth full batch updates θ");
}

#[test]
fn fixed_sarsa_runs_exactly_the_budget() {
    let (runs, trainer) = phases(presets::by_name("platform-fixed-sarsa-orig").unwrap(), 321);
    assert_eq!(runs, vec![(Sarsa, 321)]);
    assert_eq!(trainer.agent().policy().theta(), presets::by_name("platform-fixed-sarsa-orig").unwrap().policy.theta0);
}

#[test]
fn a_sink_that_breaks_stops_training_after_that_episode() {
    use std::ops::ControlFlow;
    for rule in [BudgetRule::Exact, BudgetRule::Overshoot] {
        // Episode 32 is the third rollout of the first eNAC batch: the batch is cut short.
        for stop_after in [3, 32] {
            let preset = small_qpamdp(rule);
            let mut trainer = Trainer::new(preset.clone()).unwrap();
            let theta0 = trainer.agent().policy().theta().to_vec();
            let mut env = preset.env.build(7);
            let mut seen = 0;
            let ran = trainer
                .train_until(env.as_mut(), 100, &mut rng_from_seed(8), &mut |r, _| {
                    seen += 1;
                    if r.episode == stop_after { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
                })
                .unwrap();
            assert_eq!((ran, seen), (stop_after + 1, stop_after + 1), "{rule:?}");
            assert_eq!(trainer.agent().policy().theta(), theta0.as_slice(), "a cut batch updates nothing");
        }
    }
}

#[test]
fn a_trainer_from_a_saved_agent_goes_on_from_its_weights() {
    let preset = small_qpamdp(BudgetRule::Exact);
    let (_, trained) = phases(preset.clone(), 60);
    let saved = pamdp_linear::SavedAgent::from_agent(&preset, trained.agent(), 60);
    let resumed = Trainer::from_saved(&saved).unwrap();
    assert_eq!(resumed.agent().omega(), trained.agent().omega());
    assert_eq!(resumed.agent().policy().theta(), trained.agent().policy().theta());
    assert_eq!(resumed.preset(), &preset);
}

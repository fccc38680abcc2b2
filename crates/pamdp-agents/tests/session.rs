//! The training session: seeded as `pamdp train --seed` seeds a run, training in parts equals
//! training at once, a restart runs the schedule again on the learned weights, evaluation runs
//! on its own stream, and observations are checked.

use std::collections::BTreeSet;
use std::ops::ControlFlow;

mod common;

use pamdp_agents::{AgentPreset, Seeds, Session, registry};
use pamdp_core::{EpisodeRecord, ObservationError, ParamAction, TrainStop};

fn session(name: &str, seed: u64) -> Session {
    Session::new(AgentPreset::builtin(name).unwrap(), seed).unwrap()
}

fn train(session: &mut Session, episodes: u64, stop_after: Option<u64>) -> Vec<EpisodeRecord> {
    let mut out = Vec::new();
    session
        .train(episodes, &mut |r, _| {
            out.push(*r);
            if stop_after.is_some_and(|n| out.len() as u64 >= n) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    out
}

#[test]
fn a_session_runs_the_learner_of_its_seed_tree() {
    let preset = AgentPreset::builtin("platform-qpamdp1-orig").unwrap();
    let seeds = Seeds::new(11);
    let mut learner = preset.learner(seeds.agent).unwrap();
    let mut env = preset.env().live(seeds.env);
    let mut direct = Vec::new();
    learner
        .train(env.as_mut(), 300, &mut |r, _| {
            direct.push(*r);
            ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(train(&mut session("platform-qpamdp1-orig", 11), 300, None), direct);
}

#[test]
fn training_in_parts_equals_training_at_once_under_both_budget_rules() {
    for name in ["goal-qpamdp1-orig", "goal-qpamdp-mpdqn"] {
        let whole = train(&mut session(name, 2), 4200, None);
        let mut parts = session(name, 2);
        let mut records = train(&mut parts, 4100, None);
        records.extend(train(&mut parts, 100, None));
        assert_eq!(records, whole, "{name}");
        // A stop by the sink, then the rest of the budget.
        let mut stopped = session(name, 2);
        let mut records = train(&mut stopped, 4200, Some(1234));
        assert_eq!(stopped.budget(), 1234);
        records.extend(train(&mut stopped, 4200 - 1234, None));
        assert_eq!(records, whole, "{name} after a sink's stop");
    }
}

#[test]
fn training_to_a_budget_leaves_the_session_at_that_budget() {
    for name in ["goal-qpamdp1-orig", "goal-qpamdp-mpdqn"] {
        let whole = train(&mut session(name, 2), 4200, None);
        let mut parts = session(name, 2);
        let mut records = Vec::new();
        parts
            .train_until(4100, &mut |r, _| {
                records.push(*r);
                ControlFlow::Continue(())
            })
            .unwrap();
        assert_eq!(parts.budget(), 4100, "{name}");
        records.extend(train(&mut parts, 100, None));
        assert_eq!(records, whole, "{name}: train_until then train");
    }
}

#[test]
fn a_restart_runs_the_schedule_again_on_the_learned_weights() {
    let mut s = session("goal-qpamdp1-orig", 5);
    train(&mut s, 2100, None);
    let before = s.weights();
    s.restart();
    assert_eq!((s.episodes(), s.budget(), s.trained_episodes()), (0, 0, 2100));
    assert_eq!(s.weights(), before);
    let records = train(&mut s, 10, None);
    assert_eq!((records[0].episode, records[0].phase), (0, "init"));
    assert_eq!(s.trained_episodes(), 2110);
}

#[test]
fn greedy_evaluation_uses_its_own_stream() {
    let mut a = session("goal-fixed-sarsa-orig", 3);
    let mut b = session("goal-fixed-sarsa-orig", 3);
    let first = a.evaluate(20).unwrap();
    assert_eq!(b.evaluate(20).unwrap(), first, "the same seed, the same evaluation");
    assert_ne!(a.evaluate(20).unwrap().mean_return, first.mean_return, "the stream goes on");
    assert_eq!(train(&mut a, 50, None), train(&mut b, 50, None), "evaluating does not touch training");
}

#[test]
fn observations_of_the_wrong_length_or_not_finite_are_refused() {
    let mut s = session("platform-qpamdp-mpdqn", 0);
    assert_eq!(s.observation_dim(), 9);
    let mut action = ParamAction::default();
    assert_eq!(s.act(&[0.5; 4], true, &mut action).unwrap_err(), ObservationError::Length { got: 4, need: 9 });
    let mut obs = [0.5; 9];
    obs[2] = f64::NAN;
    assert!(matches!(s.act(&obs, false, &mut action), Err(ObservationError::NonFinite { index: 2, .. })));
    obs[2] = 0.5;
    s.act(&obs, true, &mut action).unwrap();
    assert_eq!((action.index, action.params.as_slice()), (0, &[3.0][..]), "ω = 0: action 0 with θ0's bias");
    assert_eq!(train(&mut s, 3, None).len(), 3 + 1 + 50, "MPDQN's loop: budget + 1 Sarsa episodes, one eNAC update");
    let stop = s.train(0, &mut |_, _| ControlFlow::Continue(())).unwrap();
    assert_eq!(stop, TrainStop::Budget, "no episodes more is nothing to do");
}

#[test]
fn every_record_carries_one_of_its_familys_phases_and_every_phase_occurs() {
    let mut used = BTreeSet::new();
    for name in registry::preset_names() {
        let preset = common::test_sized(name);
        let budget = preset.min_episodes() + 120;
        let mut s = Session::new(preset, 1).unwrap();
        let seen: BTreeSet<&str> = train(&mut s, budget, None).iter().map(|r| r.phase).collect();
        let phases: BTreeSet<&str> = s.phases().iter().copied().collect();
        assert!(!seen.is_empty() && seen.is_subset(&phases), "{name}: {seen:?} not within {phases:?}");
        used.extend(seen);
    }
    let all: BTreeSet<&str> = registry::families().iter().flat_map(|f| f.phases().iter().copied()).collect();
    assert_eq!(used, all, "every phase label is used by some preset");
}

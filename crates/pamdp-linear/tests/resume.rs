//! Training stops after any episode and goes on exactly: for every preset (with its schedule
//! shortened so that a short run passes through every phase), a run paused after episode `k` —
//! by its sink, or by a smaller budget — and continued, possibly by a learner rebuilt from its
//! saved state (through JSON text) and an environment whose stream was restored, gives the same
//! records and the same final state, bit for bit, as the run in one go.

mod common;

use pamdp_core::Learner;
use pamdp_linear::{Algorithm, BudgetRule, LinearLearner, LinearState, Preset, QPamdpSchedule, presets};

/// `preset` with its phases shortened (N_init 20, 2 updates of 4 rollouts, N_relearn 6) and the
/// run's budget.
fn shortened(mut preset: Preset) -> (Preset, u64) {
    match &mut preset.algorithm {
        Algorithm::QPamdp(p) => {
            p.schedule = QPamdpSchedule { init_episodes: 20, updates_per_cycle: 2, relearn_episodes: 6 };
            p.enac.rollouts = 4;
        }
        Algorithm::DirectEnac(p) => p.enac.rollouts = 4,
        Algorithm::FixedSarsa(_) => {}
    }
    (preset, 61)
}

/// The records and the final state of a run of `budget` in one go.
fn in_one_go(preset: &Preset, budget: u64) -> (Vec<pamdp_core::EpisodeRecord>, LinearState) {
    let mut learner = LinearLearner::new(preset.clone(), 5).unwrap();
    let mut env = preset.env.live(6);
    let records = common::train(&mut learner, env.as_mut(), budget, None);
    (records, learner.linear_state())
}

/// A learner rebuilt from `learner`'s state (through JSON text), with an environment that
/// continues `env`'s stream.
fn rebuilt(
    preset: &Preset,
    learner: &LinearLearner,
    env: &dyn pamdp_core::Env,
) -> (LinearLearner, pamdp_domains::BoxedEnv) {
    let text = serde_json::to_string(&learner.linear_state()).unwrap();
    let state: LinearState = serde_json::from_str(&text).unwrap();
    let learner = LinearLearner::restore(preset.clone(), &state).unwrap();
    let mut other = preset.env.live(99);
    other.restore_noise(&env.noise_state().unwrap()).unwrap();
    (learner, other)
}

#[test]
fn a_run_paused_by_its_sink_and_rebuilt_from_its_state_goes_on_exactly() {
    for preset in presets::all() {
        let (preset, budget) = shortened(preset);
        let (expected, final_state) = in_one_go(&preset, budget);
        for pause in [1, 7, 19, 20, 21, 23, 24, 28, 29, 33, 40, 55] {
            let mut learner = LinearLearner::new(preset.clone(), 5).unwrap();
            let mut env = preset.env.live(6);
            let mut records = common::train(&mut learner, env.as_mut(), budget, Some(pause));
            assert_eq!(learner.episodes(), pause, "{}", preset.name);
            let (mut learner, mut env) = rebuilt(&preset, &learner, env.as_ref());
            records.extend(common::train(&mut learner, env.as_mut(), budget, None));
            assert_eq!(records, expected, "{} paused after {pause}", preset.name);
            assert_eq!(learner.linear_state(), final_state, "{} paused after {pause}", preset.name);
        }
    }
}

#[test]
fn training_a_then_b_more_is_training_a_plus_b() {
    for preset in presets::all() {
        let (preset, budget) = shortened(preset);
        let overshoot = match &preset.algorithm {
            Algorithm::QPamdp(p) => p.budget_rule == BudgetRule::Overshoot,
            Algorithm::DirectEnac(p) => p.budget_rule == BudgetRule::Overshoot,
            Algorithm::FixedSarsa(_) => false,
        };
        let (expected, final_state) = in_one_go(&preset, budget);
        // Under MPDQN's rule a budget exceeded inside a Sarsa phase ends the phase (that is how a
        // run ends), so there the first budget must be exceeded inside a P-phase (20..28, 34..42,
        // 48..56) or at the end of a Q-phase: 20, 25, 33 and 37 are.
        let firsts: &[u64] = if overshoot { &[20, 25, 33, 37] } else { &[1, 4, 20, 21, 24, 27, 28, 35, 50] };
        for &first in firsts {
            let mut learner = LinearLearner::new(preset.clone(), 5).unwrap();
            let mut env = preset.env.live(6);
            let mut records = common::train(&mut learner, env.as_mut(), first, None);
            let (mut learner, mut env) = rebuilt(&preset, &learner, env.as_ref());
            records.extend(common::train(&mut learner, env.as_mut(), budget, None));
            assert_eq!(records, expected, "{}: {first} then up to {budget}", preset.name);
            assert_eq!(learner.linear_state(), final_state, "{}: {first} then up to {budget}", preset.name);
        }
    }
}

#[test]
fn a_state_that_does_not_fit_its_preset_is_refused_naming_the_field() {
    let (preset, budget) = shortened(presets::by_name("goal-qpamdp1-orig").unwrap());
    let (_, state) = in_one_go(&preset, budget);
    let mut short = state.clone();
    short.omega[1].pop();
    assert_eq!(LinearLearner::restore(preset.clone(), &short).unwrap_err().field, "omega[1]");
    let mut nan = state.clone();
    nan.theta[0][2] = f64::NAN;
    assert_eq!(LinearLearner::restore(preset.clone(), &nan).unwrap_err().field, "theta[0][2]");
    let other = in_one_go(&shortened(presets::by_name("goal-fixed-sarsa-orig").unwrap()).0, 10).1;
    let mismatch = LinearState { progress: other.progress, ..state.clone() };
    assert_eq!(LinearLearner::restore(preset.clone(), &mismatch).unwrap_err().field, "progress.kind");
    let mut value = serde_json::to_value(&state).unwrap();
    value["progress"]["stage"] = serde_json::json!({"phase": "init", "done": 20});
    let outside: LinearState = serde_json::from_value(value).unwrap();
    assert_eq!(LinearLearner::restore(preset, &outside).unwrap_err().field, "progress.stage");
}

//! The softmax probabilities and the sampling walks against the reference recordings
//! (`data/golden/learners/softmax_*.json`, `docs/algorithms.md` §12; the rules are those of
//! §1.2–§1.4).

mod common;

use common::load;

use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_linear::softmax::{SoftmaxRule, probabilities, select, walk};
use rand::{RngExt, SeedableRng};
use serde::Deserialize;

/// One recorded case: scores, temperature, probabilities and the action picked for each draw.
#[derive(Deserialize)]
struct Case {
    q: Vec<f64>,
    tau: f64,
    prob: Option<Vec<f64>>,
    u: Vec<f64>,
    selected: Vec<Option<usize>>,
    #[serde(default)]
    greedy_branch: bool,
}

/// A `softmax_*.json` file.
#[derive(Deserialize)]
struct File {
    codebase: String,
    cases: Vec<Case>,
}

/// The action `select` takes when the generator's next draw is `u`: the greedy branch for MPDQN
/// below 10⁻¹⁶, else the walk (a fall-through is reported as None, as the reference does).
fn selected_for(rule: SoftmaxRule, case: &Case, u: f64) -> Option<usize> {
    let mut probs = vec![0.0; case.q.len()];
    probabilities(&case.q, case.tau, &mut probs);
    if case.greedy_branch {
        let mut rng = rng_from_seed(0);
        return Some(select(rule, &case.q, case.tau, &mut probs, &mut rng));
    }
    walk(&probs, u, rule)
}

fn check_file(name: &str, rule: SoftmaxRule) -> usize {
    let file = load::<File>(name);
    let mut checked = 0;
    for case in &file.cases {
        let label = format!("{name} ({}): q = {:?}, τ = {}", file.codebase, case.q, case.tau);
        let mut probs = vec![0.0; case.q.len()];
        probabilities(&case.q, case.tau, &mut probs);
        match &case.prob {
            Some(reference) => {
                assert!(!case.greedy_branch, "{label}: a greedy case with probabilities");
                for (mine, r) in probs.iter().zip(reference) {
                    assert!((mine - r).abs() <= 1e-12, "{label}: probabilities {probs:?} vs {reference:?}");
                }
            }
            None => assert!(case.greedy_branch, "{label}: probabilities missing"),
        }
        assert_eq!(case.u.len(), case.selected.len(), "{label}");
        for (&u, &expected) in case.u.iter().zip(&case.selected) {
            assert_eq!(selected_for(rule, case, u), expected, "{label}, u = {u}");
            checked += 1;
        }
    }
    checked
}

#[test]
fn orig_goal_cases() {
    assert_eq!(check_file("softmax_orig_goal.json", SoftmaxRule::Orig), 67);
}

#[test]
fn orig_platform_cases() {
    assert_eq!(check_file("softmax_orig_platform.json", SoftmaxRule::Orig), 74);
}

#[test]
fn mpdqn_cases_including_the_greedy_branch_and_the_fall_through() {
    let file = load::<File>("softmax_mpdqn.json");
    assert_eq!(file.cases.iter().filter(|c| c.greedy_branch).count(), 6);
    assert!(file.cases.iter().any(|c| c.selected.contains(&None)));
    assert_eq!(check_file("softmax_mpdqn.json", SoftmaxRule::Mpdqn), 75);
}

#[test]
fn select_follows_the_walk_of_its_own_draw() {
    for name in ["softmax_orig_goal.json", "softmax_mpdqn.json"] {
        let rule = if name.contains("mpdqn") { SoftmaxRule::Mpdqn } else { SoftmaxRule::Orig };
        for (i, case) in load::<File>(name).cases.iter().enumerate() {
            let mut rng = rng_from_seed(i as u64);
            let mut twin = rng.clone();
            let mut probs = vec![0.0; case.q.len()];
            let action = select(rule, &case.q, case.tau, &mut probs, &mut rng);
            if case.greedy_branch {
                assert_eq!(Some(action), case.selected[0], "{name} case {i}");
            } else {
                let u = twin.random::<f64>();
                let walked = walk(&probs, u, rule);
                assert!(walked.is_none_or(|a| a == action), "{name} case {i}");
            }
        }
    }
}

#[test]
fn orig_draws_once_even_at_temperature_zero() {
    let mut rng = rng_from_seed(11);
    let mut expected = rng.clone();
    let mut probs = [0.0; 3];
    let action = select(SoftmaxRule::Orig, &[0.3, 0.9, 0.9], 0.0, &mut probs, &mut rng);
    assert_eq!(probs, [0.0, 1.0, 0.0]);
    let u = expected.random::<f64>();
    assert_eq!(Some(action), walk(&probs, u, SoftmaxRule::Orig));
    assert_eq!(rng, expected, "exactly one draw");
}

#[test]
fn mpdqn_greedy_branch_draws_nothing() {
    for tau in [0.0, 9.9e-17, 4e-18] {
        let mut rng = rng_from_seed(12);
        let untouched = rng.clone();
        let mut probs = [0.0; 3];
        assert_eq!(select(SoftmaxRule::Mpdqn, &[0.25, 0.5, 0.5], tau, &mut probs, &mut rng), 1);
        assert_eq!(rng, untouched, "τ = {tau}");
    }
    let mut rng = rng_from_seed(12);
    let mut once = rng.clone();
    let mut probs = [0.0; 3];
    select(SoftmaxRule::Mpdqn, &[0.25, 0.5, 0.5], 1e-16, &mut probs, &mut rng);
    once.random::<f64>();
    assert_eq!(rng, once, "τ = 1e-16 is not greedy and draws once");
}

#[test]
fn mpdqn_fall_through_is_resolved_to_the_last_possible_action() {
    // q = (1, 2, 3), τ = 1, u = 1 − 2⁻⁵³ falls through MPDQN's walk (the reference returns None).
    let q = [1.0, 2.0, 3.0];
    let mut probs = [0.0; 3];
    probabilities(&q, 1.0, &mut probs);
    let u = 1.0 - f64::EPSILON / 2.0;
    assert_eq!(walk(&probs, u, SoftmaxRule::Mpdqn), None);
    assert_eq!(walk(&probs, u, SoftmaxRule::Orig), Some(2));
    // xoshiro256++ with state (0, 0, 0, 2⁶⁴ − 1) outputs 2⁶⁴ − 1 first, i.e. the draw u.
    let mut seed = [0u8; 32];
    seed[24..].fill(0xFF);
    let rng = Rng::from_seed(seed);
    assert_eq!(rng.clone().random::<f64>(), u);
    assert_eq!(select(SoftmaxRule::Mpdqn, &q, 1.0, &mut probs, &mut rng.clone()), 2);
    // With a fourth, impossible action the walk still falls through; select skips the zero.
    let q4 = [1.0, 2.0, 3.0, -1e6];
    let mut probs4 = [0.0; 4];
    probabilities(&q4, 1.0, &mut probs4);
    assert_eq!(probs4[3], 0.0);
    assert_eq!(walk(&probs4, u, SoftmaxRule::Mpdqn), None);
    assert_eq!(select(SoftmaxRule::Mpdqn, &q4, 1.0, &mut probs4, &mut rng.clone()), 2);
}

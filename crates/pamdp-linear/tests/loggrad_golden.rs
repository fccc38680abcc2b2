//! Conformance of the means and the code's log-gradients `(x − μ) ψ / v_a` (ScoreForm::Code)
//! with the references' recordings (`data/golden/learners/loggrad_*.json`,
//! `docs/algorithms.md` §6.3, §6.4 and §12).

mod common;

use common::{close, floats, load, scaled_deviation};

use pamdp_linear::{GaussianPolicy, GaussianSpec, ParamFeatures, ScoreForm, goal_policy, platform_policy};
use serde_json::Value;

/// The largest deviations seen: absolute and scaled by `max(1, |ref|)`.
#[derive(Default, Debug)]
struct Deviation {
    absolute: f64,
    scaled: f64,
}

impl Deviation {
    fn check(&mut self, what: &str, mine: &[f64], reference: &[f64]) {
        assert_eq!(mine.len(), reference.len(), "{what}: length");
        for (i, (m, r)) in mine.iter().zip(reference).enumerate() {
            let absolute = (m - r).abs();
            let scaled = scaled_deviation(*m, *r);
            assert!(close(*m, *r), "{what}[{i}]: ours {m}, reference {r}");
            self.absolute = self.absolute.max(absolute);
            self.scaled = self.scaled.max(scaled);
        }
    }
}

/// Replays every case of `file` with `spec`; returns the case count and the deviations of the
/// means and of the gradients.
fn check_file(file: &str, spec: GaussianSpec) -> (usize, Deviation, Deviation) {
    assert_eq!(spec.score, ScoreForm::Code);
    let data = load::<Value>(file);
    let constants: Vec<f64> = spec.actions.iter().map(|a| a.constant).collect();
    match (data.get("variances"), data.get("variance_constant")) {
        (Some(v), _) => assert_eq!(constants, floats(v), "{file}: v_a"),
        (None, Some(v)) => assert!(constants.iter().all(|c| *c == v.as_f64().unwrap()), "{file}: v_a"),
        (None, None) => panic!("{file}: no constants"),
    }
    let mut policy = GaussianPolicy::new(spec).unwrap();
    let (mut mean_dev, mut grad_dev) = (Deviation::default(), Deviation::default());
    let cases = data["cases"].as_array().unwrap();
    let mut grad = vec![0.0; policy.theta().len()];
    for (i, case) in cases.iter().enumerate() {
        let what = format!("{file} case {i} ({}, a = {})", case["state_name"], case["action"]);
        policy.set_theta(&floats(&data["theta"][case["theta"].as_str().unwrap()])).unwrap();
        let obs = floats(case.get("state").or_else(|| case.get("obs")).unwrap());
        let a = case["action"].as_u64().unwrap() as usize;
        let mut mean = vec![0.0; policy.param_dim(a)];
        policy.mean(a, &obs, &mut mean);
        mean_dev.check(&format!("{what} mean"), &mean, &floats(&case["mean"]));
        policy.grad_log(a, &obs, &floats(&case["x"]), &mut grad);
        grad_dev.check(&format!("{what} grad"), &grad, &floats(&case["grad"]));
    }
    (cases.len(), mean_dev, grad_dev)
}

fn report(file: &str, expected_cases: usize, spec: GaussianSpec) {
    let (cases, mean, grad) = check_file(file, spec);
    assert_eq!(cases, expected_cases, "{file}: case count");
    println!(
        "{file}: {cases} cases; mean max |Δ| {:e} (scaled {:e}); grad max |Δ| {:e} (scaled {:e})",
        mean.absolute, mean.scaled, grad.absolute, grad.scaled
    );
}

#[test]
fn orig_goal() {
    report("loggrad_orig_goal.json", 144, goal_policy(ParamFeatures::GoalKick5));
}

#[test]
fn mpdqn_goal() {
    report("loggrad_mpdqn_goal.json", 180, goal_policy(ParamFeatures::GoalKick5));
}

#[test]
fn orig_platform() {
    report("loggrad_orig_platform.json", 180, platform_policy(ParamFeatures::PlatformOrig));
}

#[test]
fn mpdqn_platform() {
    report("loggrad_mpdqn_platform.json", 180, platform_policy(ParamFeatures::PlatformGym));
}

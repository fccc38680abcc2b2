//! Conformance of ψ_a(s), θ0 and the policy means with the references' recordings
//! (`data/golden/learners/psi_*.json`, `docs/algorithms.md` §6.1, §6.2 and §12).

mod common;

use common::{close, float, floats, load, scaled_deviation};

use pamdp_linear::{GaussianPolicy, GaussianSpec, ParamFeatures, goal_policy, keeper_projection, platform_policy};
use serde_json::Value;

/// Per action: `None` where the reference wrote `null` for the whole vector (or the whole
/// state). A flat array of numbers that is not one per action (ORIG Platform's single ψ) is
/// repeated for every action.
fn per_action(v: &Value, n: usize) -> Vec<Option<Vec<f64>>> {
    match v {
        Value::Null => vec![None; n],
        Value::Array(a) if a.iter().all(Value::is_number) && a.len() != n => vec![Some(floats(v)); n],
        Value::Array(a) => a.iter().map(|e| (!e.is_null()).then(|| floats(e))).collect(),
        other => panic!("unexpected {other}"),
    }
}

/// The largest scaled deviation seen, for the report.
#[derive(Default)]
struct Deviation(f64);

impl Deviation {
    /// Compares element-wise; a NaN reference entry requires NaN on our side.
    fn check(&mut self, what: &str, mine: &[f64], reference: &[f64]) {
        assert_eq!(mine.len(), reference.len(), "{what}: length");
        for (i, (m, r)) in mine.iter().zip(reference).enumerate() {
            if r.is_nan() {
                assert!(m.is_nan(), "{what}[{i}]: reference NaN, ours {m}");
                continue;
            }
            let scaled = scaled_deviation(*m, *r);
            assert!(close(*m, *r), "{what}[{i}]: ours {m}, reference {r}");
            self.0 = self.0.max(scaled);
        }
    }
}

/// The observation a state record holds: ORIG's `state` or MPDQN's `obs`.
fn observation(state: &Value) -> Vec<f64> {
    floats(state.get("state").or_else(|| state.get("obs")).unwrap())
}

fn means(policy: &GaussianPolicy, obs: &[f64]) -> Vec<Vec<f64>> {
    (0..policy.num_actions())
        .map(|a| {
            let mut out = vec![0.0; policy.param_dim(a)];
            policy.mean(a, obs, &mut out);
            out
        })
        .collect()
}

/// Checks the whole file against `spec`; returns the number of states and the max deviation.
fn check_file(file: &str, spec: GaussianSpec) -> (usize, f64) {
    let data = load::<Value>(file);
    let mut dev = Deviation::default();
    assert_eq!(spec.theta0, floats(&data["theta0_flat"]), "{file}: θ0");
    if let Some(variances) = data.get("variances") {
        let constants: Vec<f64> = spec.actions.iter().map(|a| a.constant).collect();
        assert_eq!(constants, floats(variances), "{file}: the constants v_a");
    }
    let mut policy = GaussianPolicy::new(spec).unwrap();
    let perturbed = floats(&data["theta_perturbed_flat"]);
    let states = data["states"].as_array().unwrap();
    for state in states {
        let name = format!("{file} {}", state["name"].as_str().unwrap());
        let obs = observation(state);
        check_psi(&name, &policy, &obs, &state["psi"], &mut dev);
        policy.set_theta(&policy.spec().theta0.clone()).unwrap();
        check_means(&format!("{name} mean"), &means(&policy, &obs), &state["mean"], &mut dev);
        policy.set_theta(&perturbed).unwrap();
        check_means(&format!("{name} perturbed mean"), &means(&policy, &obs), &state["mean_theta_perturbed"], &mut dev);
        if let Some(g) = state.get("g") {
            dev.check(&format!("{name} g"), &[keeper_projection(&obs)], &[float(g)]);
        }
        if let Some(platform) = state.get("platform_features") {
            let mut psi = [0.0; 10];
            ParamFeatures::PlatformOrig.eval(&obs, &mut psi);
            dev.check(&format!("{name} platform features"), &psi[5..], &floats(platform));
        }
    }
    (states.len(), dev.0)
}

fn check_psi(name: &str, policy: &GaussianPolicy, obs: &[f64], psi: &Value, dev: &mut Deviation) {
    for (a, reference) in per_action(psi, policy.num_actions()).iter().enumerate() {
        let features = policy.spec().actions[a].features;
        let mut mine = vec![0.0; features.dim()];
        features.eval(obs, &mut mine);
        match reference {
            Some(r) => dev.check(&format!("{name} ψ_{a}"), &mine, r),
            None => assert!(mine.iter().any(|v| v.is_nan()), "{name} ψ_{a}: reference null, ours {mine:?}"),
        }
    }
}

/// A `null` mean vector requires NaN means on our side; ORIG writes `mean: null` for the whole
/// state when the kick-to mean is NaN, so a whole-state `null` requires one NaN mean vector.
fn check_means(name: &str, mine: &[Vec<f64>], reference: &Value, dev: &mut Deviation) {
    let all_nan = |m: &[f64]| m.iter().all(|v| v.is_nan());
    if reference.is_null() {
        assert!(mine.iter().any(|m| all_nan(m)), "{name}: reference null, ours {mine:?}");
        return;
    }
    for (a, r) in per_action(reference, mine.len()).iter().enumerate() {
        match r {
            Some(r) => dev.check(&format!("{name}_{a}"), &mine[a], r),
            None => assert!(all_nan(&mine[a]), "{name}_{a}: reference null, ours {:?}", mine[a]),
        }
    }
}

#[test]
fn orig_goal() {
    let (states, dev) = check_file("psi_orig_goal.json", goal_policy(ParamFeatures::GoalKick5));
    assert_eq!(states, 26);
    println!("psi_orig_goal: {states} states, max scaled deviation {dev:e}");
}

#[test]
fn mpdqn_goal() {
    let (states, dev) = check_file("psi_mpdqn_goal.json", goal_policy(ParamFeatures::GoalKick5));
    assert_eq!(states, 34);
    println!("psi_mpdqn_goal: {states} states, max scaled deviation {dev:e}");
}

#[test]
fn orig_platform() {
    let (states, dev) = check_file("psi_orig_platform.json", platform_policy(ParamFeatures::PlatformOrig));
    assert_eq!(states, 23);
    println!("psi_orig_platform: {states} states, max scaled deviation {dev:e}");
}

#[test]
fn mpdqn_platform() {
    let (states, dev) = check_file("psi_mpdqn_platform.json", platform_policy(ParamFeatures::PlatformGym));
    assert_eq!(states, 26);
    println!("psi_mpdqn_platform: {states} states, max scaled deviation {dev:e}");
}

/// The Goal files' `theta0_blocks` say the same as the flat layout: ORIG's (5×2) columns and
/// MPDQN's (2×5) rows both read x-weights then y-weights.
#[test]
fn goal_theta0_blocks_match_the_flat_layout() {
    let spec = goal_policy(ParamFeatures::GoalKick5);
    let orig = load::<Value>("psi_orig_goal.json");
    let columns: Vec<f64> = (0..2)
        .flat_map(|c| orig["theta0_blocks"][0].as_array().unwrap().iter().map(move |row| float(&row[c])))
        .collect();
    assert_eq!(columns, spec.theta0[..10]);
    let mpdqn = load::<Value>("psi_mpdqn_goal.json");
    let rows: Vec<f64> = mpdqn["theta0_blocks"][0].as_array().unwrap().iter().flat_map(floats).collect();
    assert_eq!(rows, spec.theta0[..10]);
}

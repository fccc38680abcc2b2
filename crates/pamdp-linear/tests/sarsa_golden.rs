//! Conformance: the 16 recorded Sarsa(λ) episodes of the reference code bases
//! (`data/golden/learners/sarsa_*.json`, `docs/algorithms.md` §12), replayed through
//! [`SarsaLambda::update`] from the recorded φ, actions, rewards and frames: every TD error,
//! every α in force (adaptive bounds included), the weights after the first steps and at the end.

mod common;

use common::{close, floats, load};

use pamdp_linear::{Algorithm, FourierBasis, LinearQ, SarsaLambda, SarsaParams, Transition, presets};
use serde_json::Value;

/// The code base's Sarsa settings: those of its Q-PAMDP preset on the domain, so the test also
/// checks that the presets hold the references' settings.
fn params(codebase: &str, domain: &str) -> SarsaParams {
    let name = match (codebase, domain) {
        ("orig", _) => format!("{domain}-qpamdp1-orig"),
        _ => format!("{domain}-qpamdp-mpdqn"),
    };
    match presets::by_name(&name).unwrap().algorithm {
        Algorithm::QPamdp(p) => p.sarsa,
        other => panic!("{name} is not a Q-PAMDP preset: {other:?}"),
    }
}

/// The basis of the code base, to compute φ from the recorded states ourselves.
fn basis(codebase: &str, domain: &str) -> FourierBasis {
    let spec = match (codebase, domain) {
        ("orig", "goal") => pamdp_linear::q_features::goal_orig(),
        ("mpdqn", "goal") => pamdp_linear::q_features::goal_mpdqn(),
        ("orig", "platform") => pamdp_linear::q_features::platform_orig(),
        _ => pamdp_linear::q_features::platform_mpdqn(),
    };
    FourierBasis::new(spec).unwrap()
}

/// Replays one file; with `our_phi`, φ comes from our basis applied to the recorded states
/// (and is checked against the recorded φ) instead of from the file.
fn replay(codebase: &str, domain: &str, ep: usize, our_phi: bool) -> f64 {
    let name = format!("sarsa_{codebase}_{domain}_ep{ep}.json");
    let file = load::<Value>(&name);
    let nu = floats(&load::<Value>(&format!("fourier_{codebase}_{domain}.json"))["nu"]);
    let params = params(codebase, domain);
    assert_eq!(file["lmbda"].as_f64().unwrap(), params.lambda, "{name}: λ");
    assert_eq!(file["gamma"].as_f64().unwrap(), params.gamma, "{name}: γ");
    let mut sarsa = SarsaLambda::new(params, 3, &nu);
    let mut q = LinearQ::zeros(3, nu.len());
    if let Some(alpha) = file["alpha_start"].as_f64() {
        sarsa.set_alpha(alpha);
    }
    if let Some(rows) = file["omega_start"].as_array() {
        for (b, row) in rows.iter().enumerate() {
            q.omega_mut()[b * nu.len()..(b + 1) * nu.len()].copy_from_slice(&floats(row));
        }
    }
    sarsa.begin_episode(file["episode_index"].as_u64().unwrap());
    let steps = file["steps"].as_array().unwrap();
    let mut worst = 0.0f64;
    let mut check = |what: String, mine: f64, reference: f64| {
        assert!(close(mine, reference), "{name} {what}: mine {mine}, reference {reference}");
        worst = worst.max((mine - reference).abs() / reference.abs().max(1.0));
    };
    let mut fourier = basis(codebase, domain);
    let mut features = |state: &Value, recorded: Vec<f64>| -> Vec<f64> {
        if !our_phi {
            return recorded;
        }
        let mut phi = vec![0.0; fourier.len()];
        fourier.eval(&floats(state), &mut phi);
        for (j, (m, r)) in phi.iter().zip(&recorded).enumerate() {
            assert!(close(*m, *r), "{name}: φ[{j}] of {state}: mine {m}, reference {r}");
        }
        phi
    };
    for (i, step) in steps.iter().enumerate() {
        let phi = features(&step["s"], floats(&step["phi"]));
        let phi_next = match steps.get(i + 1) {
            Some(next) => features(&next["s"], floats(&next["phi"])),
            None => features(&step["s_next"], floats(&step["phi_next"])),
        };
        let t = Transition {
            phi: &phi,
            action: step["a"].as_u64().unwrap() as usize,
            reward: step["r"].as_f64().unwrap(),
            phi_next: &phi_next,
            action_next: step["a_next"].as_u64().unwrap() as usize,
            terminated: step["terminal"].as_bool().unwrap(),
            truncated: false,
            frames: step["k"].as_u64().unwrap() as u32,
        };
        let q_sa = q.value(t.action, t.phi);
        check(format!("step {i} q_sa"), q_sa, step["q_sa"].as_f64().unwrap());
        let info = sarsa.update(&mut q, &t).unwrap();
        check(format!("step {i} δ"), info.delta, step["delta"].as_f64().unwrap());
        check(format!("step {i} α"), info.alpha, step["alpha"].as_f64().unwrap());
        if let Some(beta) = step.get("alpha_bound").and_then(Value::as_f64) {
            check(format!("step {i} β"), info.bound.unwrap(), beta);
        }
        if let Some(rows) = step.get("omega_after").and_then(Value::as_array) {
            for (b, row) in rows.iter().enumerate() {
                for (j, (m, r)) in q.weights(b).iter().zip(floats(row)).enumerate() {
                    check(format!("step {i} ω[{b}][{j}]"), *m, r);
                }
            }
        }
    }
    for (b, row) in file["omega_end"].as_array().unwrap().iter().enumerate() {
        for (j, (m, r)) in q.weights(b).iter().zip(floats(row)).enumerate() {
            check(format!("end ω[{b}][{j}]"), *m, r);
        }
    }
    if let Some(alpha) = file["alpha_end"].as_f64() {
        check("α end".into(), sarsa.alpha(), alpha);
    }
    worst
}

fn replay_all(our_phi: bool) -> f64 {
    let mut worst = 0.0f64;
    for codebase in ["orig", "mpdqn"] {
        for domain in ["goal", "platform"] {
            for ep in 0..4 {
                worst = worst.max(replay(codebase, domain, ep, our_phi));
            }
        }
    }
    worst
}

#[test]
fn every_recorded_sarsa_episode_is_reproduced_from_the_recorded_features() {
    eprintln!("largest relative deviation over the 16 episodes: {:e}", replay_all(false));
}

#[test]
fn every_recorded_sarsa_episode_is_reproduced_from_our_own_features() {
    eprintln!("largest relative deviation over the 16 episodes: {:e}", replay_all(true));
}

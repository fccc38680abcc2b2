//! Exploration against the reference's recordings (`epsilon_noise`, with the networks' outputs
//! from `nets_*`): the ε schedules, OU samples from the recorded normals, and every training-mode
//! `act()` call with its recorded draws replayed — bit for bit (`docs/deep.md` §2.2).
//!
//! The reference draws from numpy's legacy MT19937 `RandomState`, which this crate does not
//! reimplement; the draws are replayed instead, and the live generator is only checked for the
//! noise's statistics.

mod common;

use common::golden::{assert_bits_f32, assert_bits_f64};

use std::collections::VecDeque;

use common::golden;
use pamdp_core::seed::rng_from_seed;
use pamdp_deep::explore::{Draws, EpsilonSchedule, OrnsteinUhlenbeck, select_paddpg, select_pdqn};
use serde_json::Value;

/// One recorded draw, unit by unit (a `randn(P)` is P normals, a `uniform(size=A)` A uniforms).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Draw {
    Uniform(f64),
    Index { n: usize, result: usize },
    Normal(f64),
}

/// Replays recorded draws, failing on any draw of another kind than recorded.
#[derive(Debug, Default)]
struct Replayed {
    queue: VecDeque<Draw>,
}

impl Replayed {
    fn from_normals(normals: &[f64]) -> Self {
        Self { queue: normals.iter().map(|&z| Draw::Normal(z)).collect() }
    }

    /// Appends the draws of one `act()` call's `draws_in_order`.
    fn push_call(&mut self, draws: &Value) {
        for d in draws.as_array().unwrap() {
            let result = &d["result"];
            match d["call"].as_str().unwrap() {
                "uniform" if d["kwargs"].get("size").is_none() => {
                    self.queue.push_back(Draw::Uniform(result.as_f64().unwrap()));
                }
                "uniform" => {
                    let size = golden::f64s(&d["kwargs"]["size"]);
                    let values = golden::f64s(result);
                    assert_eq!(size, [values.len() as f64]);
                    self.queue.extend(values.into_iter().map(Draw::Uniform));
                }
                "choice" => {
                    let n = d["args"][0].as_u64().unwrap() as usize;
                    self.queue.push_back(Draw::Index { n, result: result.as_u64().unwrap() as usize });
                }
                "randn" => {
                    let values = golden::f64s(result);
                    assert_eq!(d["args"][0].as_u64().unwrap() as usize, values.len());
                    self.queue.extend(values.into_iter().map(Draw::Normal));
                }
                other => panic!("unknown draw {other}"),
            }
        }
    }

    fn next(&mut self, asked: &str) -> Draw {
        self.queue.pop_front().unwrap_or_else(|| panic!("{asked} asked for, but no recorded draw is left"))
    }

    fn assert_consumed(&self, at: &str) {
        assert!(self.queue.is_empty(), "{at}: recorded draws left unused: {:?}", self.queue);
    }
}

impl Draws for Replayed {
    fn uniform(&mut self) -> f64 {
        match self.next("uniform") {
            Draw::Uniform(u) => u,
            other => panic!("uniform asked for, {other:?} recorded"),
        }
    }
    fn index(&mut self, n: usize) -> usize {
        match self.next("index") {
            Draw::Index { n: recorded, result } if recorded == n => result,
            other => panic!("index over {n} asked for, {other:?} recorded"),
        }
    }
    fn normal(&mut self) -> f64 {
        match self.next("normal") {
            Draw::Normal(z) => z,
            other => panic!("normal asked for, {other:?} recorded"),
        }
    }
}

/// `epsilon.*.after_k_end_episode_calls`: 14 points of each script's schedule, float64 exact.
#[test]
fn epsilon_schedules_match_bit_for_bit() {
    let file = golden::load("epsilon_noise");
    let mut n = 0;
    for (script, rec) in file["epsilon"].as_object().unwrap() {
        let schedule = EpsilonSchedule {
            initial: rec["epsilon_initial"].as_f64().unwrap(),
            final_value: rec["epsilon_final"].as_f64().unwrap(),
            episodes: rec["epsilon_steps"].as_u64().unwrap(),
        };
        assert_eq!(schedule, EpsilonSchedule::REFERENCE, "{script}");
        for (k, eps) in rec["after_k_end_episode_calls"].as_object().unwrap() {
            let k: u64 = k.parse().unwrap();
            assert_bits_f64(&[schedule.value(k)], &[eps.as_f64().unwrap()], &format!("{script} after {k}"));
            n += 1;
        }
    }
    assert_eq!(n, 4 * 14);
}

/// `ou.*.samples`: 20 consecutive samples per script from the recorded `randn(P)` draws,
/// float64 exact, from X₀ = 0 with the recorded μ, θ, σ (the reference's defaults).
#[test]
fn ou_samples_match_bit_for_bit_from_the_recorded_normals() {
    let file = golden::load("epsilon_noise");
    let mut n = 0;
    for (script, rec) in file["ou"].as_object().unwrap() {
        let dim = rec["dim"].as_u64().unwrap() as usize;
        let (mu, theta, sigma) =
            (rec["mu"].as_f64().unwrap(), rec["theta"].as_f64().unwrap(), rec["sigma"].as_f64().unwrap());
        assert_eq!((mu, theta, sigma), (OrnsteinUhlenbeck::MU, OrnsteinUhlenbeck::THETA, OrnsteinUhlenbeck::SIGMA));
        let mut ou = OrnsteinUhlenbeck::new(dim);
        assert_bits_f64(ou.state(), &golden::f64s(&rec["X0"]), &format!("{script} X0"));
        let normals = golden::f64s(&rec["underlying_standard_normals"]);
        let samples = rec["samples"].as_array().unwrap();
        assert_eq!(normals.len(), samples.len() * dim);
        let mut draws = Replayed::from_normals(&normals);
        for (t, sample) in samples.iter().enumerate() {
            let mine = ou.sample(&mut draws).to_vec();
            assert_bits_f64(&mine, &golden::f64s(sample), &format!("{script} sample {t}"));
            n += 1;
        }
        draws.assert_consumed(script);
    }
    assert_eq!(n, 4 * 20);
}

/// `ou.*.stats_20000_samples` against the same statistics of the live generator's process: the
/// streams differ, so this compares distributions (stationary std σ/√(1 − (1 − θ)²) ≈ 1.898e-4,
/// lag-1 autocorrelation 1 − θ), with tolerances of several standard errors for 20000
/// autocorrelated samples.
#[test]
fn live_ou_noise_has_the_reference_statistics() {
    let file = golden::load("epsilon_noise");
    for (script, rec) in file["ou"].as_object().unwrap() {
        let dim = rec["dim"].as_u64().unwrap() as usize;
        let stats = &rec["stats_20000_samples"];
        let mut rng = rng_from_seed(20_000 + dim as u64);
        let mut ou = OrnsteinUhlenbeck::new(dim);
        let xs: Vec<Vec<f64>> = (0..20_000).map(|_| ou.sample(&mut rng).to_vec()).collect();
        let analytic_std = OrnsteinUhlenbeck::SIGMA / (1.0 - (1.0 - OrnsteinUhlenbeck::THETA).powi(2)).sqrt();
        for d in 0..dim {
            let series: Vec<f64> = xs.iter().map(|x| x[d]).collect();
            let mean = series.iter().sum::<f64>() / series.len() as f64;
            let var = series.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / series.len() as f64;
            let lag1 =
                series.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / (series.len() - 1) as f64 / var;
            let (ref_std, ref_lag1) = (stats["std"][d].as_f64().unwrap(), stats["lag1_autocorr"][d].as_f64().unwrap());
            for (what, std) in [("mine", var.sqrt()), ("reference", ref_std)] {
                assert!((std / analytic_std - 1.0).abs() < 0.08, "{script} dim {d}: {what} std {std:e}");
            }
            for (what, rho) in [("mine", lag1), ("reference", ref_lag1)] {
                assert!((rho - 0.85).abs() < 0.02, "{script} dim {d}: {what} lag-1 autocorrelation {rho}");
            }
            assert!(mean.abs() < 3e-5, "{script} dim {d}: mean {mean:e}");
        }
    }
}

/// `act_training_traces`: 16 training-mode `act()` calls per agent and domain (ε forced to 1,
/// 0.5 and 0), each with its recorded draws replayed. The network outputs are the same fresh
/// networks' batch-of-one outputs on the same observation, recorded in `nets_*.act_eval`
/// (evaluation mode: no noise), so the greedy choice is `act_eval`'s action. Checked exactly:
/// the action, the chosen slice and all parameters (float32 bits), PA-DDPG's action scores
/// (the float32 of the reference's float64 uniforms, or the actor's float32 outputs), the OU
/// state after the call (float64 bits), and that each call consumes exactly its draws.
#[test]
fn act_training_traces_match_bit_for_bit() {
    let file = golden::load("epsilon_noise");
    let traces = file["act_training_traces"].as_object().unwrap();
    assert_eq!(traces.len(), 4);
    let mut calls_checked = 0;
    let mut explored = 0;
    for (name, trace) in traces {
        let nets = golden::load(&format!("nets_{name}"));
        let act_eval = nets["act_eval"].as_array().unwrap();
        let paddpg = name.starts_with("paddpg");
        let offsets: &[usize] = if name.ends_with("platform") { &[0, 1, 2, 3] } else { &[0, 2, 3, 4] };
        let p = offsets[3];
        let mut ou = OrnsteinUhlenbeck::new(p);
        for (c, call) in trace["calls"].as_array().unwrap().iter().enumerate() {
            let at = format!("{name} call {c}");
            let eval = &act_eval[call["obs_index"].as_u64().unwrap() as usize];
            let network_params = golden::f32s(&eval["all_action_parameters"]);
            let greedy_action = eval["action"].as_u64().unwrap() as usize;
            let epsilon = call["epsilon"].as_f64().unwrap();
            let mut draws = Replayed::default();
            draws.push_call(&call["draws_in_order"]);
            let mut params = network_params.clone();
            let (action, scores) = if paddpg {
                let mut scores = golden::f32s(&eval["all_actions"]);
                let k = select_paddpg(epsilon, &mut draws, Some(&mut ou), offsets, &mut scores, &mut params).unwrap();
                (k, Some(scores))
            } else {
                let k = select_pdqn(epsilon, &mut draws, Some(&mut ou), offsets, &mut params, |x| {
                    assert_bits_f32(x, &network_params, &format!("{at}: greedy input"));
                    greedy_action
                })
                .unwrap();
                (k, None)
            };
            draws.assert_consumed(&at);
            let took_random = call["draws_in_order"].as_array().unwrap().len() == 3;
            explored += usize::from(took_random);
            if !took_random {
                assert_eq!(action, greedy_action, "{at}: greedy");
            }
            assert_eq!(action, call["action"].as_u64().unwrap() as usize, "{at}: action");
            let slot = offsets[action]..offsets[action + 1];
            assert_bits_f32(&params[slot], &golden::f32s(&call["action_parameters"]), &format!("{at}: chosen"));
            assert_bits_f32(&params, &golden::f32s(&call["all_action_parameters"]), &format!("{at}: all params"));
            assert_bits_f64(ou.state(), &golden::f64s(&call["ou_state_after"]), &format!("{at}: OU state"));
            if let Some(scores) = scores {
                assert_bits_f32(&scores, &golden::f32s(&call["all_actions"]), &format!("{at}: scores"));
            }
            calls_checked += 1;
        }
    }
    assert_eq!(calls_checked, 64);
    assert_eq!(explored, 34, "calls that took the exploratory branch");
}

/// The evaluation mode of the scripts: ε = 0 and no noise. One uniform is still drawn, nothing
/// else, and the network's parameters are returned unchanged.
#[test]
fn evaluation_draws_one_uniform_and_leaves_the_parameters() {
    let mut draws = Replayed::default();
    draws.queue.push_back(Draw::Uniform(0.0));
    let mut params = [0.5f32, -0.25, 0.125];
    let k = select_pdqn(0.0, &mut draws, None, &[0, 1, 2, 3], &mut params, |_| 2).unwrap();
    assert_eq!((k, params), (2, [0.5, -0.25, 0.125]));
    draws.assert_consumed("P-DQN evaluation");

    draws.queue.push_back(Draw::Uniform(0.0));
    let mut scores = [0.1f32, 0.7, 0.7];
    let k = select_paddpg(0.0, &mut draws, None, &[0, 1, 2, 3], &mut scores, &mut params).unwrap();
    assert_eq!((k, scores), (1, [0.1, 0.7, 0.7]), "the first maximum");
    draws.assert_consumed("PA-DDPG evaluation");
}

/// PA-DDPG's exploratory argmax is over the float64 uniforms: two draws that round to the same
/// float32 still pick the larger one.
#[test]
fn paddpg_exploration_argmax_is_over_the_float64_draws() {
    let (a, b) = (0.5f64, 0.5 + 1e-12);
    assert_eq!(a as f32, b as f32);
    let mut draws = Replayed::default();
    draws.queue.extend([Draw::Uniform(0.0), Draw::Uniform(a), Draw::Uniform(b), Draw::Uniform(0.1)]);
    let (mut scores, mut params) = ([0.0f32; 3], [0.0f32; 3]);
    let k = select_paddpg(1.0, &mut draws, None, &[0, 1, 2, 3], &mut scores, &mut params).unwrap();
    assert_eq!(k, 1);
    assert_eq!(scores, [0.5, 0.5, 0.1]);
}

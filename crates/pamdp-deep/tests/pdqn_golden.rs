//! The P-DQN family (P-DQN, MP-DQN, SP-DQN) on both domains against recordings of the
//! reference (cycraig/MP-DQN): forward outputs, greedy actions and three consecutive updates
//! (`docs/deep.md` §12 for the tolerances).

mod common;

use common::golden::{f32s, load};
use common::nets::{Tensors, arch_of, assert_close, assert_normwise, memory_of, param_net, q_net};
use pamdp_deep::explore::argmax;
use pamdp_deep::pdqn::{ParamLoss, PdqnNets, PdqnUpdate, PdqnUpdateConfig};
use pamdp_deep::replay::Batch;
use pamdp_nn::{AdamConfig, Kernel, MlpGrad};
use serde_json::Value;

struct Case {
    agent: &'static str,
    domain: &'static str,
}

fn offsets(config: &Value) -> Vec<usize> {
    config["action_parameter_offsets"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect()
}

fn nets_of(file: &Value, agent: &str) -> PdqnNets {
    let config = &file["config"];
    let state_dim = config["observation_size"].as_u64().unwrap() as usize;
    let off = offsets(config);
    let q = q_net(&file["networks"]["actor"], arch_of(agent), state_dim, &off);
    let param = param_net(&file["networks"]["actor_param"]);
    let lr = |key: &str| AdamConfig::with_lr(config[key].as_f64().unwrap());
    PdqnNets::new(q, param, lr("learning_rate_actor"), lr("learning_rate_actor_param"))
}

fn check_forward(case: &Case) {
    let file = load(&format!("nets_{}_{}", case.agent, case.domain));
    let nets = nets_of(&file, case.agent);
    let kern = Kernel::best();
    let obs = f32s(&file["obs_batch"]);
    let rows = 8;
    let mut pw = nets.param.work(rows);
    let x = nets.param.forward(&kern, &obs, rows, &mut pw).to_vec();
    assert_close("action_parameters", &x, &f32s(&file["action_parameters"]));
    let mut qw = nets.q.work(rows);
    let mut q = vec![0.0; rows * nets.q.num_actions()];
    nets.q.forward(&kern, &obs, &x, rows, &mut qw, &mut q);
    assert_close("q_values", &q, &f32s(&file["q_values"]));

    let (ns, np, na) = (nets.q.state_dim, nets.q.param_dim(), nets.q.num_actions());
    let (mut pw1, mut qw1, mut q1) = (nets.param.work(1), nets.q.work(1), vec![0.0; na]);
    for (i, rec) in file["act_eval"].as_array().unwrap().iter().enumerate() {
        let s = &obs[i * ns..(i + 1) * ns];
        let p = nets.param.forward(&kern, s, 1, &mut pw1).to_vec();
        nets.q.forward(&kern, s, &p, 1, &mut qw1, &mut q1);
        assert_eq!(
            argmax(&q1),
            rec["action"].as_u64().unwrap() as usize,
            "{} {} act_eval[{i}]",
            case.agent,
            case.domain
        );
        assert_close("all_action_parameters", &p, &f32s(&rec["all_action_parameters"]));
        assert_eq!(p.len(), np);
    }
}

/// A source of randomness that must not be used (the default objective draws nothing).
struct NoDraws;

impl pamdp_deep::explore::Draws for NoDraws {
    fn uniform(&mut self) -> f64 {
        panic!("the default update draws nothing")
    }
    fn index(&mut self, _: usize) -> usize {
        panic!("the default update draws nothing")
    }
    fn normal(&mut self) -> f64 {
        panic!("the default update draws nothing")
    }
}

fn check_grads(what: &str, grads: &[&pamdp_nn::LinearGrad], recorded: &Value) {
    let t = Tensors::of(recorded);
    let got: Vec<&[f32]> = grads.iter().flat_map(|g| [g.w.as_slice(), g.b.as_slice()]).collect();
    let trained: Vec<&(String, Vec<usize>, Vec<f32>)> =
        t.0.iter().filter(|(n, _, _)| !n.contains("passthrough")).collect();
    assert_eq!(got.len(), trained.len(), "{what}: tensor count");
    for (g, (name, _, want)) in got.iter().zip(trained) {
        assert_normwise(&format!("{what} {name}"), g, want);
    }
}

fn q_grads(g: &[MlpGrad]) -> Vec<&pamdp_nn::LinearGrad> {
    g.iter().flat_map(|m| m.layers.iter()).collect()
}

fn check_updates(case: &Case) {
    let file = load(&format!("update_{}_{}", case.agent, case.domain));
    let nets_file = load(&format!("nets_{}_{}", case.agent, case.domain));
    let mut nets = nets_of(&nets_file, case.agent);
    let config = &file["config"];
    let cfg = PdqnUpdateConfig {
        gamma: config["gamma"].as_f64().unwrap(),
        tau_q: config["tau_actor"].as_f64().unwrap(),
        tau_param: config["tau_actor_param"].as_f64().unwrap(),
        clip_grad: config["clip_grad"].as_f64().unwrap() as f32,
        loss: ParamLoss::default(),
    };
    let memory = memory_of(&file);
    let batch_size = config["batch_size"].as_u64().unwrap() as usize;
    let mut batch = Batch::for_memory(&memory, batch_size);
    let mut update = PdqnUpdate::new(&nets, batch_size);
    let kern = Kernel::best();
    let name = format!("{} {}", case.agent, case.domain);
    for rec in file["updates"].as_array().unwrap() {
        let u = rec["update"].as_u64().unwrap();
        let what = |q: &str| format!("{name} update {u} {q}");
        let indices: Vec<usize> =
            rec["sampled_indices"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
        memory.gather(&indices, &mut batch).unwrap();
        let stats = update.update(&kern, &mut nets, &cfg, &batch, &mut NoDraws);
        assert_close(&what("q_target"), update.targets(), &f32s(&rec["q_target"]));
        assert_close(&what("q_predicted"), update.predicted(), &f32s(&rec["q_predicted"]));
        assert_close(&what("loss_q"), &[stats.loss_q], &[rec["loss_q"].as_f64().unwrap() as f32]);
        assert_close(&what("action_params"), update.params(), &f32s(&rec["action_params"]));
        assert_close(
            &what("param_loss_Q_loss"),
            &[stats.objective],
            &[rec["param_loss_Q_loss"].as_f64().unwrap() as f32],
        );
        assert_normwise(&what("delta_a_raw"), update.delta_raw(), &f32s(&rec["delta_a_raw"]));
        assert_normwise(&what("delta_a_inverted"), update.delta(), &f32s(&rec["delta_a_inverted"]));
        let norms = rec["grad_norms_preclip"].as_array().unwrap();
        assert_close(&what("q grad norm"), &[stats.grad_norm_q], &[norms[0]["total_norm"].as_f64().unwrap() as f32]);
        assert_close(
            &what("param grad norm"),
            &[stats.grad_norm_param],
            &[norms[1]["total_norm"].as_f64().unwrap() as f32],
        );
        let used = &rec["grads_used_by_optimiser"];
        check_grads(&what("actor grads"), &q_grads(update.grads_q()), &used["actor_optimiser"]);
        check_grads(
            &what("actor_param grads"),
            &update.grad_param().layers.iter().collect::<Vec<_>>(),
            &used["actor_param_optimiser"],
        );

        let after = &rec["params_after"];
        let arch = arch_of(case.agent);
        let (ns, off) = (nets.q.state_dim, nets.q.offsets.clone());
        for (label, got) in [("actor", &nets.q), ("actor_target", &nets.q_target)] {
            let want = q_net(&after[label], arch, ns, &off);
            for (g, w) in got.nets.iter().zip(&want.nets) {
                for (gl, wl) in g.layers.iter().zip(&w.layers) {
                    assert_close(&what(label), gl.weight(), wl.weight());
                    assert_close(&what(label), gl.bias(), wl.bias());
                }
            }
        }
        for (label, got) in [("actor_param", &nets.param), ("actor_param_target", &nets.param_target)] {
            let want = param_net(&after[label]);
            for (gl, wl) in
                got.mlp.layers.iter().chain([&got.passthrough]).zip(want.mlp.layers.iter().chain([&want.passthrough]))
            {
                assert_close(&what(label), gl.weight(), wl.weight());
                assert_close(&what(label), gl.bias(), wl.bias());
            }
        }
        let adam = &rec["adam_after"];
        let states = |key: &str| -> Vec<(Vec<f32>, Vec<f32>, u64)> {
            adam[key]["state"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|s| s["has_state"].as_bool().unwrap())
                .map(|s| (f32s(&s["exp_avg"]), f32s(&s["exp_avg_sq"]), s["step"].as_u64().unwrap()))
                .collect()
        };
        let ours_q: Vec<(&[f32], &[f32], u64)> = nets
            .adam_q
            .iter()
            .flat_map(|a| a.m.iter().zip(&a.v).map(move |(m, v)| (m.as_slice(), v.as_slice(), a.step)))
            .collect();
        let ours_p: Vec<(&[f32], &[f32], u64)> = nets
            .adam_param
            .m
            .iter()
            .zip(&nets.adam_param.v)
            .map(|(m, v)| (m.as_slice(), v.as_slice(), nets.adam_param.step))
            .collect();
        for (key, ours) in [("actor_optimiser", ours_q), ("actor_param_optimiser", ours_p)] {
            let want = states(key);
            assert_eq!(ours.len(), want.len(), "{}", what(key));
            for ((m, v, t), (wm, wv, wt)) in ours.iter().zip(&want) {
                assert_eq!(t, wt, "{}", what("adam step"));
                assert_normwise(&what("adam m"), m, wm);
                assert_normwise(&what("adam v"), v, wv);
            }
        }
    }
}

const CASES: [Case; 6] = [
    Case { agent: "pdqn", domain: "platform" },
    Case { agent: "mpdqn", domain: "platform" },
    Case { agent: "spdqn", domain: "platform" },
    Case { agent: "pdqn", domain: "goal" },
    Case { agent: "mpdqn", domain: "goal" },
    Case { agent: "spdqn", domain: "goal" },
];

#[test]
fn forward_outputs_and_greedy_actions_match_the_reference() {
    for case in &CASES {
        check_forward(case);
    }
}

#[test]
fn three_updates_match_the_reference() {
    for case in &CASES {
        check_updates(case);
    }
}

//! PA-DDPG on both domains against recordings of the reference (cycraig/MP-DQN): forward
//! outputs, greedy actions and three consecutive updates (`docs/deep.md` §12).

mod common;

use common::golden::{f32s, load};
use common::nets::{Tensors, assert_close, assert_normwise, critic, memory_of, paddpg_actor};
use pamdp_deep::explore::argmax;
use pamdp_deep::paddpg::{PaddpgNets, PaddpgUpdate, PaddpgUpdateConfig};
use pamdp_deep::replay::Batch;
use pamdp_nn::{AdamConfig, Kernel, Linear, Mlp};
use serde_json::Value;

const DOMAINS: [&str; 2] = ["platform", "goal"];

fn nets_of(file: &Value) -> PaddpgNets {
    let config = &file["config"];
    let state_dim = config["observation_size"].as_u64().unwrap() as usize;
    let actor = paddpg_actor(&file["networks"]["actor"]);
    let critic = critic(&file["networks"]["critic"], state_dim);
    let lr = |key: &str| AdamConfig::with_lr(config[key].as_f64().unwrap());
    PaddpgNets::new(actor, critic, lr("learning_rate_actor"), lr("learning_rate_critic"))
}

/// The tensors of an actor in the reference's order, the stacked heads split again.
fn actor_tensors<'a>(mlp: &'a Mlp, passthrough: Option<&'a Linear>, k: usize) -> Vec<&'a [f32]> {
    let mut out = Vec::new();
    let last = mlp.layers.len() - 1;
    for layer in &mlp.layers[..last] {
        out.extend([layer.weight(), layer.bias()]);
    }
    let head = &mlp.layers[last];
    let split = k * head.inputs();
    out.extend([&head.weight()[..split], &head.bias()[..k], &head.weight()[split..], &head.bias()[k..]]);
    if let Some(p) = passthrough {
        out.extend([p.weight(), p.bias()]);
    }
    out
}

fn split_grads(g: &pamdp_nn::MlpGrad, k: usize) -> Vec<&[f32]> {
    let mut out = Vec::new();
    let last = g.layers.len() - 1;
    for l in &g.layers[..last] {
        out.extend([l.w.as_slice(), l.b.as_slice()]);
    }
    let head = &g.layers[last];
    let split = k * (head.w.len() / head.b.len());
    out.extend([&head.w[..split], &head.b[..k], &head.w[split..], &head.b[k..]]);
    out
}

fn mlp_tensors(mlp: &Mlp) -> Vec<&[f32]> {
    mlp.layers.iter().flat_map(|l| [l.weight(), l.bias()]).collect()
}

fn compare(what: &str, got: &[&[f32]], recorded: &Value, normwise: bool) {
    let t = Tensors::of(recorded);
    assert_eq!(got.len(), t.0.len(), "{what}: tensor count");
    for (g, (name, _, want)) in got.iter().zip(&t.0) {
        if normwise {
            assert_normwise(&format!("{what} {name}"), g, want);
        } else {
            assert_close(&format!("{what} {name}"), g, want);
        }
    }
}

#[test]
fn forward_outputs_and_greedy_actions_match_the_reference() {
    let kern = Kernel::best();
    for domain in DOMAINS {
        let file = load(&format!("nets_paddpg_{domain}"));
        let nets = nets_of(&file);
        let k = file["config"]["num_actions"].as_u64().unwrap() as usize;
        let obs = f32s(&file["obs_batch"]);
        let rows = 8;
        let nu = nets.actor.outputs();
        let mut aw = nets.actor.work(rows);
        let u = nets.actor.forward(&kern, &obs, rows, &mut aw).to_vec();
        let (a, x): (Vec<f32>, Vec<f32>) = (
            u.chunks(nu).flat_map(|r| r[..k].to_vec()).collect(),
            u.chunks(nu).flat_map(|r| r[k..].to_vec()).collect(),
        );
        assert_close("actor_actions", &a, &f32s(&file["actor_actions"]));
        assert_close("actor_action_parameters", &x, &f32s(&file["actor_action_parameters"]));
        let mut cw = nets.critic.work(rows);
        let q = nets.critic.forward(&kern, &obs, &u, rows, &mut cw).to_vec();
        assert_close("critic_q", &q, &f32s(&file["critic_q"]));

        let ns = nets.critic.state_dim;
        let mut aw1 = nets.actor.work(1);
        for (i, rec) in file["act_eval"].as_array().unwrap().iter().enumerate() {
            let u = nets.actor.forward(&kern, &obs[i * ns..(i + 1) * ns], 1, &mut aw1);
            assert_eq!(argmax(&u[..k]), rec["action"].as_u64().unwrap() as usize, "{domain} act_eval[{i}]");
            assert_close("all_actions", &u[..k], &f32s(&rec["all_actions"]));
        }
    }
}

#[test]
fn three_updates_match_the_reference() {
    let kern = Kernel::best();
    for domain in DOMAINS {
        let file = load(&format!("update_paddpg_{domain}"));
        let mut nets = nets_of(&load(&format!("nets_paddpg_{domain}")));
        let config = &file["config"];
        let k = config["num_actions"].as_u64().unwrap() as usize;
        let cfg = PaddpgUpdateConfig {
            gamma: config["gamma"].as_f64().unwrap(),
            tau_actor: config["tau_actor"].as_f64().unwrap(),
            tau_critic: config["tau_critic"].as_f64().unwrap(),
            clip_grad: config["clip_grad"].as_f64().unwrap() as f32,
        };
        assert!(
            f32s(&file["replay_memory"]["terminals"]).iter().all(|&t| t == 0.0),
            "the reference stores no PA-DDPG terminal"
        );
        let memory = memory_of(&file);
        let batch_size = config["batch_size"].as_u64().unwrap() as usize;
        let mut batch = Batch::for_memory(&memory, batch_size);
        let mut update = PaddpgUpdate::new(&nets, batch_size);
        for rec in file["updates"].as_array().unwrap() {
            let what = |q: &str| format!("paddpg {domain} update {} {q}", rec["update"]);
            let indices: Vec<usize> =
                rec["sampled_indices"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
            memory.gather(&indices, &mut batch).unwrap();
            let stats = update.update(&kern, &mut nets, &cfg, &batch);
            assert_close(&what("critic_q_target"), update.targets(), &f32s(&rec["critic_q_target"]));
            assert_close(&what("critic_q_predicted"), update.predicted(), &f32s(&rec["critic_q_predicted"]));
            assert_close(&what("loss_critic"), &[stats.loss_critic], &[rec["loss_critic"].as_f64().unwrap() as f32]);
            assert_close(
                &what("actor_loss_Q_val_mean"),
                &[stats.objective],
                &[rec["actor_loss_Q_val_mean"].as_f64().unwrap() as f32],
            );
            assert_normwise(&what("delta_raw"), update.delta_raw(), &f32s(&rec["delta_raw"]));
            assert_normwise(&what("delta_inverted"), update.delta(), &f32s(&rec["delta_inverted"]));
            let norms = rec["grad_norms_preclip"].as_array().unwrap();
            assert_close(
                &what("critic grad norm"),
                &[stats.grad_norm_critic],
                &[norms[0]["total_norm"].as_f64().unwrap() as f32],
            );
            assert_close(
                &what("actor grad norm"),
                &[stats.grad_norm_actor],
                &[norms[1]["total_norm"].as_f64().unwrap() as f32],
            );
            let used = &rec["grads_used_by_optimiser"];
            let critic_grads: Vec<&[f32]> =
                update.grad_critic().layers.iter().flat_map(|l| [l.w.as_slice(), l.b.as_slice()]).collect();
            compare(&what("critic grads"), &critic_grads, &used["critic_optimiser"], true);
            compare(&what("actor grads"), &split_grads(update.grad_actor(), k), &used["actor_optimiser"], true);

            let after = &rec["params_after"];
            compare(
                &what("actor"),
                &actor_tensors(&nets.actor.mlp, Some(&nets.actor.passthrough), k),
                &after["actor"],
                false,
            );
            compare(
                &what("actor_target"),
                &actor_tensors(&nets.actor_target.mlp, Some(&nets.actor_target.passthrough), k),
                &after["actor_target"],
                false,
            );
            compare(&what("critic"), &mlp_tensors(&nets.critic.mlp), &after["critic"], false);
            compare(&what("critic_target"), &mlp_tensors(&nets.critic_target.mlp), &after["critic_target"], false);

            let adam = &rec["adam_after"];
            for (key, adam_ours, split) in
                [("actor_optimiser", &nets.adam_actor, true), ("critic_optimiser", &nets.adam_critic, false)]
            {
                let want: Vec<&Value> = adam[key]["state"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|s| s["has_state"].as_bool().unwrap())
                    .collect();
                let flat = |moments: &[Vec<f32>]| -> Vec<Vec<f32>> {
                    if !split {
                        return moments.to_vec();
                    }
                    let last = moments.len() - 2;
                    let (w, b) = (&moments[last], &moments[last + 1]);
                    let cut = k * (w.len() / b.len());
                    let mut out = moments[..last].to_vec();
                    out.extend([w[..cut].to_vec(), b[..k].to_vec(), w[cut..].to_vec(), b[k..].to_vec()]);
                    out
                };
                let (m, v) = (flat(&adam_ours.m), flat(&adam_ours.v));
                assert_eq!(m.len(), want.len(), "{}", what(key));
                for ((m, v), w) in m.iter().zip(&v).zip(&want) {
                    assert_eq!(adam_ours.step, w["step"].as_u64().unwrap());
                    assert_normwise(&what("adam m"), m, &f32s(&w["exp_avg"]));
                    assert_normwise(&what("adam v"), v, &f32s(&w["exp_avg_sq"]));
                }
            }
        }
    }
}

//! One learning update of every deep agent on both domains, at the built-in presets' sizes
//! (`docs/deep-performance.md`): P-DQN, MP-DQN, SP-DQN and PA-DDPG × Platform and Goal; the
//! greedy acting step of `platform-mpdqn`; and the MP-DQN updates on the other kernel paths this
//! CPU runs (Platform and Goal; Platform only on the portable path, where on x86-64 every fused
//! multiply-add is a software `fmaf`).
//!
//! The networks are the presets' own (a [`DeepLearner`]'s initial networks, so initialised as a
//! run initialises them); the batch is sampled once, outside the timed loop, from a replay
//! memory of random transitions of the right shapes. Every timed update starts from a fresh copy
//! of the initial networks and optimisers (the copy is made outside the timing): thousands of
//! updates on one random batch would drive the networks to diverge. Every update benchmark reports its
//! throughput in FLOPs ([`pdqn_update_flops`], [`paddpg_update_flops`]; MP-DQN counted as the
//! reference's K dense passes, [`mpdqn_cheap_update_flops`] for the cheaper form): criterion's
//! `elem/s` is then FLOP/s.
//!
//! ```text
//! cargo bench -p pamdp-deep --bench update -- --warm-up-time 1 --measurement-time 3
//! ```

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_core::{ActMode, ParamAction, Policy};
use pamdp_deep::learner::{DeepLearner, SavedNets};
use pamdp_deep::nets::QArch;
use pamdp_deep::paddpg::{PaddpgNets, PaddpgUpdate, PaddpgUpdateConfig};
use pamdp_deep::pdqn::{PdqnNets, PdqnUpdate, PdqnUpdateConfig};
use pamdp_deep::preset::{DeepAlgorithm, DeepPreset, builtin};
use pamdp_deep::replay::{Batch, ReplayMemory};
use pamdp_nn::{Kernel, KernelPath, Mlp};
use rand::RngExt;

/// Transitions in the benchmarks' replay memory.
const MEMORY: usize = 1_000;

// ---------------------------------------------------------------------------------------------
// FLOP counting.
//
// A product of an `[R, n] × [n, m]` shape costs `R·n·m` multiply-adds = `2·R·n·m` FLOPs. For a
// dense layer `in → out` over R rows:
//
// | pass                         | product               | FLOPs        |
// |------------------------------|-----------------------|--------------|
// | forward `y = x·Wᵀ + b`       | `[R,in]·[in,out]`     | `2·R·in·out` |
// | weight gradient `dW = dyᵀ·x` | `[out,R]·[R,in]`      | `2·R·in·out` |
// | input gradient `dx = dy·W`   | `[R,out]·[out,in]`    | `2·R·in·out` |
//
// A backward pass computes `dW` of every layer when weight gradients are asked for, `dx` of every
// layer but the first, and `dx` of the first only when the gradient of the input is asked for
// (`Mlp::backward`). Bias additions and sums, activations, the loss, gradient clipping, Adam and
// the soft updates are element-wise and not counted (together they are a few FLOPs per parameter,
// under 5% of the products at these sizes).
// ---------------------------------------------------------------------------------------------

/// `Σ_l in_l·out_l`: the multiply-adds of one row through every layer of `mlp`.
fn macs_per_row(mlp: &Mlp) -> u64 {
    mlp.layers.iter().map(|l| (l.inputs() * l.outputs()) as u64).sum()
}

/// FLOPs of `mlp`'s forward pass over `rows` rows.
fn mlp_forward_flops(mlp: &Mlp, rows: usize) -> u64 {
    2 * rows as u64 * macs_per_row(mlp)
}

/// FLOPs of `mlp`'s backward pass over `rows` rows: weight gradients when `weights`, the input's
/// gradient when `input` (the hidden layers' input gradients always).
fn mlp_backward_flops(mlp: &Mlp, rows: usize, weights: bool, input: bool) -> u64 {
    let first = (mlp.layers[0].inputs() * mlp.layers[0].outputs()) as u64;
    let all = macs_per_row(mlp);
    let dw = if weights { all } else { 0 };
    let dx = if input { all } else { all - first };
    2 * rows as u64 * (dw + dx)
}

/// FLOPs of one [`PdqnUpdate::update`] on a batch of `rows` rows (the products counted as in the
/// table above), step by step as the update runs:
///
/// 1. target parameter network forward (`S → … → P`, plus the passthrough `S → P`) and target
///    Q-network forward on `s'`;
/// 2. Q-network forward on `(s, x_stored)`, backward with weight gradients;
/// 3. parameter network forward (plus passthrough), Q-network forward on `(s, x(s))`, Q-network
///    backward to `∂J/∂x` only (no weight gradients, down to the input);
/// 4. parameter network backward with weight gradients.
///
/// The Q-network's passes run over `K·rows` rows for MP-DQN (one pass per action, the reference's
/// dense K-pass form, which candle computes too), over `rows` rows for P-DQN, and once per
/// action-network over `rows` rows for SP-DQN. The benchmarks' throughput is this count for
/// every agent; MP-DQN's cheaper form does fewer products ([`mpdqn_cheap_update_flops`]).
pub fn pdqn_update_flops(nets: &PdqnNets, rows: usize) -> u64 {
    let q_rows = match nets.q.arch {
        QArch::MultiPass => rows * nets.q.num_actions(),
        QArch::Joint | QArch::Split => rows,
    };
    let q_fwd: u64 = nets.q.nets.iter().map(|n| mlp_forward_flops(n, q_rows)).sum();
    let q_bwd_w: u64 = nets.q.nets.iter().map(|n| mlp_backward_flops(n, q_rows, true, false)).sum();
    let q_bwd_x: u64 = nets.q.nets.iter().map(|n| mlp_backward_flops(n, q_rows, false, true)).sum();
    let pt = &nets.param.passthrough;
    let p_fwd = mlp_forward_flops(&nets.param.mlp, rows) + 2 * (rows * pt.inputs() * pt.outputs()) as u64;
    let p_bwd = mlp_backward_flops(&nets.param.mlp, rows, true, false);
    (p_fwd + q_fwd) + (q_fwd + q_bwd_w) + (p_fwd + q_fwd + q_bwd_x) + p_bwd
}

/// FLOPs of one [`PdqnUpdate::update`] of MP-DQN when its Q-network runs in the cheaper form of
/// `docs/deep.md` §4.3 (`src/multipass.rs`, used by `QNet::work` when the first hidden layer is
/// wide and the output narrow, as at both presets' sizes): the first layer's state part
/// `W₁^s·s` once per sample (`B·S·H₁`) plus each pass's own parameter columns (`B·P·H₁` over the
/// K passes), the middle layers per pass (`K·B·in·out`), only output k of pass k (`K·B·H_L`).
/// Backward: `∂L/∂h_L` (`K·B·H_L` products), the output layer's gradient (`K·B·H_L`), the middle
/// layers as usual, the first layer's gradient (`B·(S + P)·H₁`) and `∂L/∂x` (`B·P·H₁`). With one
/// hidden layer the Q step's forward makes only the taken pass of each sample
/// (`QNet::forward_taken`): `B·S·H₁`, the taken action's parameter columns (counted as `P/K` on
/// average), `B·H_L`; its backward `∂L/∂h_L` over `B` rows. The parameter network's passes are
/// counted as in [`pdqn_update_flops`]. Panics unless `nets` is MP-DQN's.
pub fn mpdqn_cheap_update_flops(nets: &PdqnNets, rows: usize) -> u64 {
    assert_eq!(nets.q.arch, QArch::MultiPass, "the cheaper form is MP-DQN's");
    let net = &nets.q.nets[0];
    let (b, k) = (rows as u64, nets.q.num_actions() as u64);
    let (ns, np) = (nets.q.state_dim as u64, nets.q.param_dim() as u64);
    let h1 = net.layers[0].outputs() as u64;
    let last = net.layers.len() - 1;
    let hl = net.layers[last].inputs() as u64;
    let middle: u64 = net.layers[1..last].iter().map(|l| (l.inputs() * l.outputs()) as u64).sum();
    let fwd = b * ns * h1 + b * np * h1 + k * b * middle + k * b * hl;
    let (fwd_taken, dh_taken) =
        if last == 1 { (b * ns * h1 + b * np * h1 / k + b * hl, b * hl) } else { (fwd, k * b * hl) };
    let bwd_w = dh_taken + k * b * hl + 2 * k * b * middle + b * (ns + np) * h1;
    let bwd_x = k * b * hl + k * b * middle + b * np * h1;
    let q = 2 * (fwd + fwd_taken + bwd_w + fwd + bwd_x);
    let pt = &nets.param.passthrough;
    let p_fwd = mlp_forward_flops(&nets.param.mlp, rows) + 2 * (rows * pt.inputs() * pt.outputs()) as u64;
    let p_bwd = mlp_backward_flops(&nets.param.mlp, rows, true, false);
    q + 2 * p_fwd + p_bwd
}

/// FLOPs of one [`PaddpgUpdate::update`] on `rows` rows: target actor (plus passthrough) and
/// target critic forward; critic forward and backward with weight gradients; actor forward (plus
/// passthrough), critic forward, critic backward to `∂Q/∂[a; x]` only, actor backward with
/// weight gradients.
pub fn paddpg_update_flops(nets: &PaddpgNets, rows: usize) -> u64 {
    let pt = &nets.actor.passthrough;
    let a_fwd = mlp_forward_flops(&nets.actor.mlp, rows) + 2 * (rows * pt.inputs() * pt.outputs()) as u64;
    let a_bwd = mlp_backward_flops(&nets.actor.mlp, rows, true, false);
    let c_fwd = mlp_forward_flops(&nets.critic.mlp, rows);
    let c_bwd_w = mlp_backward_flops(&nets.critic.mlp, rows, true, false);
    let c_bwd_x = mlp_backward_flops(&nets.critic.mlp, rows, false, true);
    (a_fwd + c_fwd) + (c_fwd + c_bwd_w) + (a_fwd + c_fwd + c_bwd_x) + a_bwd
}

// ---------------------------------------------------------------------------------------------
// Set-up.
// ---------------------------------------------------------------------------------------------

/// The preset `name`'s initial networks (as a run initialises them) and a learner holding them.
fn learner(name: &str) -> (DeepPreset, DeepLearner, SavedNets) {
    let preset = builtin(name).unwrap_or_else(|| panic!("no preset {name}"));
    let learner = DeepLearner::new(preset.clone(), 7).expect("the presets build");
    let nets = learner.deep_state().nets;
    (preset, learner, nets)
}

/// A batch of `rows` transitions sampled once from a memory of random ones: states in `[-1, 1]`,
/// action rows from `action`, rewards in `[-1, 1]`, one in ten terminal.
fn batch(state_dim: usize, width: usize, rows: usize, rng: &mut Rng, action: impl Fn(&mut Rng, &mut [f32])) -> Batch {
    let mut memory = ReplayMemory::new(MEMORY, state_dim, width).expect("a valid memory");
    let mut s = vec![0.0f32; state_dim];
    let mut s2 = vec![0.0f32; state_dim];
    let mut u = vec![0.0f32; width];
    for _ in 0..MEMORY {
        s.iter_mut().chain(s2.iter_mut()).for_each(|v| *v = rng.random_range(-1.0f32..1.0));
        action(rng, &mut u);
        let r = rng.random_range(-1.0f32..1.0);
        let terminal = rng.random_range(0..10) == 0;
        memory.push(&s, &u, r, &s2, terminal).expect("the shapes fit");
    }
    let mut batch = Batch::for_memory(&memory, rows);
    memory.sample(rows, rng, &mut batch).expect("a filled memory");
    batch
}

/// A P-DQN-family agent ready to update: networks, config, buffers and one batch.
pub struct PdqnBench {
    /// The networks and optimisers.
    pub nets: PdqnNets,
    /// The update's hyper-parameters.
    pub cfg: PdqnUpdateConfig,
    /// The update's buffers.
    pub update: PdqnUpdate,
    /// The batch every iteration trains on.
    pub batch: Batch,
    /// The random-weighted objective's draws (unused by the presets).
    pub rng: Rng,
}

/// [`PdqnBench`] of preset `name` (a P-DQN-family preset).
pub fn pdqn_bench(name: &str) -> PdqnBench {
    let (preset, _, nets) = learner(name);
    let SavedNets::Pdqn(nets) = nets else { panic!("{name} is not a P-DQN-family preset") };
    let (_, p) = preset.algorithm.pdqn().expect("a P-DQN-family preset");
    let cfg = PdqnUpdateConfig::of(p);
    let rows = p.common.batch_size;
    let (ns, np, na) = (nets.q.state_dim, nets.q.param_dim(), nets.q.num_actions());
    let mut rng = rng_from_seed(11);
    let batch = batch(ns, 1 + np, rows, &mut rng, |rng, u| {
        u[0] = rng.random_range(0..na) as f32;
        u[1..].iter_mut().for_each(|x| *x = rng.random_range(-1.0f32..1.0));
    });
    let update = PdqnUpdate::new(&nets, rows);
    PdqnBench { nets, cfg, update, batch, rng }
}

fn bench_pdqn(c: &mut Criterion, name: &str, kern: Kernel, label: &str) {
    let mut b = pdqn_bench(name);
    let flops = pdqn_update_flops(&b.nets, b.batch.len());
    let mut group = c.benchmark_group("update");
    group.throughput(Throughput::Elements(flops));
    let fresh = b.nets.clone();
    group.bench_function(label, |bench| {
        bench.iter_batched_ref(
            || fresh.clone(),
            |nets| black_box(b.update.update(&kern, nets, &b.cfg, black_box(&b.batch), &mut b.rng)),
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

fn bench_paddpg(c: &mut Criterion, name: &str, kern: Kernel) {
    let (preset, _, nets) = learner(name);
    let SavedNets::Paddpg(fresh) = nets else { panic!("{name} is not a PA-DDPG preset") };
    let DeepAlgorithm::Paddpg(p) = &preset.algorithm else { unreachable!() };
    let cfg = PaddpgUpdateConfig {
        gamma: p.common.gamma,
        tau_actor: p.tau_actor,
        tau_critic: p.tau_critic,
        clip_grad: p.common.clip_grad as f32,
    };
    let rows = p.common.batch_size;
    let ns = fresh.critic.state_dim;
    let width = fresh.actor.outputs();
    let mut rng = rng_from_seed(13);
    let batch = batch(ns, width, rows, &mut rng, |rng, u| {
        u.iter_mut().for_each(|x| *x = rng.random_range(-1.0f32..1.0));
    });
    let mut update = PaddpgUpdate::new(&fresh, rows);
    let mut group = c.benchmark_group("update");
    group.throughput(Throughput::Elements(paddpg_update_flops(&fresh, rows)));
    group.bench_function(name, |bench| {
        bench.iter_batched_ref(
            || fresh.clone(),
            |nets| black_box(update.update(&kern, nets, &cfg, black_box(&batch))),
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

/// The greedy action of a `platform-mpdqn` learner for one observation (`Policy::act`): the
/// state scaled, one parameter-network forward on one row, one multi-pass Q forward (K rows).
fn bench_act(c: &mut Criterion) {
    let (_, mut learner, _) = learner("platform-mpdqn");
    let obs: Vec<f64> = (0..learner.observation_dim()).map(|i| 0.1 + 0.08 * i as f64).collect();
    let mut action = ParamAction::new(0, vec![0.0; 1]);
    c.bench_function("act/platform-mpdqn", |bench| {
        bench.iter(|| {
            learner.act(black_box(&obs), ActMode::Greedy, &mut action).expect("a valid observation");
            black_box(action.index)
        })
    });
}

fn updates(c: &mut Criterion) {
    let best = Kernel::best();
    eprintln!("kernel path: {}", best.path());
    for domain in ["platform", "goal"] {
        for agent in ["pdqn", "mpdqn", "spdqn"] {
            let name = format!("{domain}-{agent}");
            bench_pdqn(c, &name, best, &name);
        }
        bench_paddpg(c, &format!("{domain}-paddpg"), best);
    }
    bench_act(c);
    for kern in Kernel::available().filter(|k| k.path() != best.path()) {
        let path = kern.path();
        for name in ["platform-mpdqn", "goal-mpdqn"] {
            if path != KernelPath::Portable || name == "platform-mpdqn" {
                bench_pdqn(c, name, kern, &format!("{name}-{path}"));
            }
        }
    }
}

/// Prints the FLOPs of each update once (also criterion's throughput element count).
fn flops_table(_: &mut Criterion) {
    eprintln!("FLOPs per update (products only, forward and backward; MP-DQN as K dense passes):");
    for domain in ["platform", "goal"] {
        for agent in ["pdqn", "mpdqn", "spdqn"] {
            let name = format!("{domain}-{agent}");
            let b = pdqn_bench(&name);
            let rows = b.batch.len();
            let cheap = if agent == "mpdqn" {
                format!(" (cheaper form: {})", mpdqn_cheap_update_flops(&b.nets, rows))
            } else {
                String::new()
            };
            eprintln!("  {name:<16} B = {rows:>3}: {:>10}{cheap}", pdqn_update_flops(&b.nets, rows));
        }
        let name = format!("{domain}-paddpg");
        let (preset, _, nets) = learner(&name);
        let SavedNets::Paddpg(nets) = nets else { unreachable!() };
        let rows = preset.common().batch_size;
        eprintln!("  {name:<16} B = {rows:>3}: {:>10}", paddpg_update_flops(&nets, rows));
    }
}

criterion_group!(benches, flops_table, updates);
criterion_main!(benches);

//! The MP-DQN Platform update written on a general-purpose framework, candle (`candle-core`, CPU,
//! reverse-mode autograd through `Var` and `backward()`), timed beside `pamdp-deep`'s
//! [`PdqnUpdate::update`] on the same batch (`docs/deep-performance.md`).
//!
//! Shapes and steps follow `crates/pamdp-deep/src/pdqn.rs` (B = 128, S = 9, P = 3, K = 3, hidden 128, ReLU):
//!
//! 1. `y = r + (1 − t)·γ·max_k Q'(s', x'(s'))` with the target networks (plain tensors, so no
//!    graph is recorded), the target parameter network with its frozen passthrough;
//! 2. the multi-pass Q-network `12 → 128 → 3` over the `K·B` rows `[s; x ⊙ e_k]` on the stored
//!    parameters, `Q[b, k]` read from pass k; MSE on the stored actions; `backward()`; global
//!    gradient-norm clipping; Adam (PyTorch's formula, written out in tensor operations);
//! 3. the parameter network `9 → 128 → 3` plus passthrough on `s`; `δ = ∂J/∂x` of
//!    `J = (1/B)·Σ_b Σ_k Q[b, k]` through the updated Q-network (its weights detached, `x` a
//!    fresh `Var`); inverting gradients with bounds ±1; `backward()` of `−Σ δ·x(s)`; clipping;
//!    Adam;
//! 4. soft updates of every target tensor, the passthrough included.
//!
//! It computes approximately what the reference computes, not the same numbers (its own initial
//! weights, its own summation orders). This crate's update evaluates the multi-pass network in
//! the cheaper form of `docs/deep.md` §4.3 (the state part of the first layer once per sample,
//! only output k of pass k), which does about 40 % of the K-pass products; candle runs the K
//! dense passes, and its matmul backward forms the gradients of both operands whether or not one
//! is needed, so it does more arithmetic still. The throughput both report (criterion's
//! `elem/s`) is the K-pass count of [`update_flops`], the same number for both.
//!
//! Candle runs on one thread: its CPU matmul uses `RAYON_NUM_THREADS` threads (else one per
//! core), so this benchmark re-runs itself with `RAYON_NUM_THREADS=1` unless the variable is set.
//!
//! ```text
//! cd benchmarks/candle && cargo bench -- --warm-up-time 1 --measurement-time 3
//! ```

use std::hint::black_box;

use candle_core::{D, DType, Device, Result, Tensor, Var};
use criterion::{BatchSize, Criterion, Throughput, criterion_group};
use pamdp_core::seed::{Rng, rng_from_seed};
use pamdp_deep::learner::{DeepLearner, SavedNets};
use pamdp_deep::pdqn::{PdqnUpdate, PdqnUpdateConfig};
use pamdp_deep::preset::builtin;
use pamdp_deep::replay::{Batch, ReplayMemory};
use pamdp_nn::{Kernel, Mlp};
use rand::RngExt;

const B: usize = 128;
const S: usize = 9;
const P: usize = 3;
const K: usize = 3;
const H: usize = 128;
const GAMMA: f64 = 0.9;
const TAU_Q: f64 = 0.1;
const TAU_PARAM: f64 = 0.001;
const CLIP: f64 = 10.0;

/// FLOPs of the update's products in the K-pass form (as `crates/pamdp-deep/benches/update.rs`'s
/// `pdqn_update_flops` counts them, 8 959 488): per row and layer `in·out` multiply-adds, ×2; Q
/// passes over `K·B` rows, parameter network passes over `B` rows.
fn update_flops() -> u64 {
    let (q, p, pt) = ((S + P) * H + H * K, S * H + H * P, S * P);
    let q_first = (S + P) * H;
    let p_first = S * H;
    let (kb, b) = ((K * B) as u64, B as u64);
    let q = q as u64;
    let macs = b * (p as u64 + pt as u64) + kb * q // targets
        + kb * q + kb * (q + q - q_first as u64) // Q step: forward, dW of all, dx of layer 2
        + b * (p as u64 + pt as u64) + kb * q + kb * q // forward x(s), forward Q, dx of all
        + b * (p as u64 + p as u64 - p_first as u64); // parameter step: dW of all, dx of layer 2
    2 * macs
}

/// One dense layer's parameters, `W` `[out, in]` (PyTorch's layout) and `b` `[out]`.
struct Layer {
    w: Var,
    b: Var,
}

/// A frozen or target layer: plain tensors, no graph.
#[derive(Clone)]
struct Fixed {
    w: Tensor,
    b: Tensor,
}

fn linear(x: &Tensor, w: &Tensor, b: &Tensor) -> Result<Tensor> {
    x.matmul(&w.t()?)?.broadcast_add(b)
}

/// A two-layer ReLU network.
fn mlp(x: &Tensor, l1: (&Tensor, &Tensor), l2: (&Tensor, &Tensor)) -> Result<Tensor> {
    linear(&linear(x, l1.0, l1.1)?.relu()?, l2.0, l2.1)
}

/// Adam's moments of one tensor.
struct Moments {
    m: Tensor,
    v: Tensor,
}

/// PyTorch's Adam on a list of variables, written in tensor operations.
struct AdamOpt {
    lr: f64,
    step: i32,
    moments: Vec<Moments>,
}

impl AdamOpt {
    fn new(vars: &[&Var], lr: f64) -> Result<AdamOpt> {
        let moments =
            vars.iter().map(|v| Ok(Moments { m: v.zeros_like()?, v: v.zeros_like()? })).collect::<Result<_>>()?;
        Ok(AdamOpt { lr, step: 0, moments })
    }

    fn step(&mut self, vars: &[&Var], grads: &[Tensor]) -> Result<()> {
        let (b1, b2, eps) = (0.9f64, 0.999f64, 1e-8);
        self.step += 1;
        let bc1 = 1.0 - b1.powi(self.step);
        let bc2 = 1.0 - b2.powi(self.step);
        for ((var, g), mo) in vars.iter().zip(grads).zip(&mut self.moments) {
            mo.m = (mo.m.affine(b1, 0.0)? + g.affine(1.0 - b1, 0.0)?)?;
            mo.v = (mo.v.affine(b2, 0.0)? + g.sqr()?.affine(1.0 - b2, 0.0)?)?;
            let denom = mo.v.sqrt()?.affine(1.0 / bc2.sqrt(), eps)?;
            let update = (&mo.m / denom)?.affine(self.lr / bc1, 0.0)?;
            var.set(&(var.as_tensor() - update)?)?;
        }
        Ok(())
    }
}

/// The gradients of `vars` scaled by `min(max/(‖g‖ + 1e-6), 1)` (`clip_grad_norm_`).
fn clipped(grads: &candle_core::backprop::GradStore, vars: &[&Var], max: f64) -> Result<Vec<Tensor>> {
    let gs: Vec<Tensor> = vars.iter().map(|v| grads.get(v.as_tensor()).expect("a gradient").clone()).collect();
    let mut total = 0.0f32;
    for g in &gs {
        total += g.sqr()?.sum_all()?.to_scalar::<f32>()?;
    }
    let coef = (max / (f64::from(total.sqrt()) + 1e-6)).min(1.0);
    gs.iter().map(|g| g.affine(coef, 0.0)).collect()
}

/// `θ' ← τ·θ + (1−τ)·θ'`, detached: a target must not keep the online variables' graph alive.
fn soft(target: &mut Tensor, online: &Tensor, tau: f64) -> Result<()> {
    *target = (online.detach().affine(tau, 0.0)? + target.affine(1.0 - tau, 0.0)?)?;
    Ok(())
}

/// The MP-DQN agent on candle, with the batch as tensors.
struct CandleMpdqn {
    q1: Layer,
    q2: Layer,
    p1: Layer,
    p2: Layer,
    passthrough: Fixed,
    q1_t: Fixed,
    q2_t: Fixed,
    p1_t: Fixed,
    p2_t: Fixed,
    passthrough_t: Fixed,
    adam_q: AdamOpt,
    adam_p: AdamOpt,
    /// `[K·B, P]`: row `k·B + b` keeps action k's parameters.
    pass_mask: Tensor,
    /// `[K·B, K]`: row `k·B + b` reads column k.
    read_mask: Tensor,
    states: Tensor,
    next_states: Tensor,
    stored_params: Tensor,
    /// `[B, K]` one-hot of the stored actions.
    actions: Tensor,
    rewards: Tensor,
    not_terminal: Tensor,
}

/// A layer drawn from PyTorch's default `U(±1/√in)` on the project's seeded generator.
fn layer(inputs: usize, outputs: usize, rng: &mut Rng, dev: &Device) -> Result<Layer> {
    let bound = 1.0 / (inputs as f32).sqrt();
    let mut draw = |n: usize| (0..n).map(|_| rng.random_range(-bound..bound)).collect::<Vec<f32>>();
    Ok(Layer {
        w: Var::from_tensor(&Tensor::from_vec(draw(outputs * inputs), (outputs, inputs), dev)?)?,
        b: Var::from_tensor(&Tensor::from_vec(draw(outputs), outputs, dev)?)?,
    })
}

fn fixed(l: &Layer) -> Fixed {
    Fixed { w: l.w.as_detached_tensor().copy().expect("a copy"), b: l.b.as_detached_tensor().copy().expect("a copy") }
}

impl CandleMpdqn {
    /// Fresh networks drawn from `rng` and `batch` as tensors.
    fn new(batch: &Batch, rng: &mut Rng) -> Result<CandleMpdqn> {
        let dev = Device::Cpu;
        let (q1, q2) = (layer(S + P, H, rng, &dev)?, layer(H, K, rng, &dev)?);
        let (p1, p2) = (layer(S, H, rng, &dev)?, layer(H, P, rng, &dev)?);
        let passthrough = Fixed { w: Tensor::zeros((P, S), DType::F32, &dev)?, b: Tensor::zeros(P, DType::F32, &dev)? };
        let adam_q = AdamOpt::new(&[&q1.w, &q1.b, &q2.w, &q2.b], 1e-3)?;
        let adam_p = AdamOpt::new(&[&p1.w, &p1.b, &p2.w, &p2.b], 1e-4)?;
        let mut pass_mask = vec![0.0f32; K * B * P];
        let mut read_mask = vec![0.0f32; K * B * K];
        for k in 0..K {
            for b in 0..B {
                pass_mask[(k * B + b) * P + k] = 1.0; // Platform: action k's parameter is x[k]
                read_mask[(k * B + b) * K + k] = 1.0;
            }
        }
        let width = 1 + P;
        let acts = batch.actions();
        let mut one_hot = vec![0.0f32; B * K];
        let mut stored = vec![0.0f32; B * P];
        for b in 0..B {
            one_hot[b * K + acts[b * width] as usize] = 1.0;
            stored[b * P..(b + 1) * P].copy_from_slice(&acts[b * width + 1..(b + 1) * width]);
        }
        let not_terminal: Vec<f32> = batch.terminals().iter().map(|t| 1.0 - t).collect();
        Ok(CandleMpdqn {
            q1_t: fixed(&q1),
            q2_t: fixed(&q2),
            p1_t: fixed(&p1),
            p2_t: fixed(&p2),
            passthrough_t: passthrough.clone(),
            q1,
            q2,
            p1,
            p2,
            passthrough,
            adam_q,
            adam_p,
            pass_mask: Tensor::from_vec(pass_mask, (K * B, P), &dev)?,
            read_mask: Tensor::from_vec(read_mask, (K * B, K), &dev)?,
            states: Tensor::from_slice(&batch.states()[..B * S], (B, S), &dev)?,
            next_states: Tensor::from_slice(&batch.next_states()[..B * S], (B, S), &dev)?,
            stored_params: Tensor::from_vec(stored, (B, P), &dev)?,
            actions: Tensor::from_vec(one_hot, (B, K), &dev)?,
            rewards: Tensor::from_slice(&batch.rewards()[..B], B, &dev)?,
            not_terminal: Tensor::from_vec(not_terminal, B, &dev)?,
        })
    }

    /// The multi-pass Q-network: `[B, K]` from `s` `[B, S]` and `x` `[B, P]`.
    fn q(&self, s: &Tensor, x: &Tensor, l1: (&Tensor, &Tensor), l2: (&Tensor, &Tensor)) -> Result<Tensor> {
        let input = Tensor::cat(&[s.repeat((K, 1))?, (x.repeat((K, 1))? * &self.pass_mask)?], 1)?;
        let all = mlp(&input, l1, l2)?;
        (all * &self.read_mask)?.sum(1)?.reshape((K, B))?.t()
    }

    /// The parameter network with its passthrough.
    fn param(&self, s: &Tensor, l1: (&Tensor, &Tensor), l2: (&Tensor, &Tensor), pt: &Fixed) -> Result<Tensor> {
        mlp(s, l1, l2)? + linear(s, &pt.w, &pt.b)?
    }

    /// One update; returns the Q loss.
    fn update(&mut self) -> Result<f32> {
        // 1. TD targets from the target networks.
        let x_next = self.param(
            &self.next_states,
            (&self.p1_t.w, &self.p1_t.b),
            (&self.p2_t.w, &self.p2_t.b),
            &self.passthrough_t,
        )?;
        let q_next = self.q(&self.next_states, &x_next, (&self.q1_t.w, &self.q1_t.b), (&self.q2_t.w, &self.q2_t.b))?;
        let y = (&self.rewards + (q_next.max(D::Minus1)? * &self.not_terminal)?.affine(GAMMA, 0.0)?)?;

        // 2. The Q step on the stored parameters.
        let q = self.q(
            &self.states,
            &self.stored_params,
            (self.q1.w.as_tensor(), self.q1.b.as_tensor()),
            (self.q2.w.as_tensor(), self.q2.b.as_tensor()),
        )?;
        let predicted = (q * &self.actions)?.sum(1)?;
        let loss = (predicted - y)?.sqr()?.mean_all()?;
        let grads = loss.backward()?;
        let q_vars = [&self.q1.w, &self.q1.b, &self.q2.w, &self.q2.b];
        let g = clipped(&grads, &q_vars, CLIP)?;
        self.adam_q.step(&q_vars, &g)?;

        // 3. δ = ∂J/∂x through the updated Q-network, inverting gradients, the parameter step.
        let x = self.param(
            &self.states,
            (self.p1.w.as_tensor(), self.p1.b.as_tensor()),
            (self.p2.w.as_tensor(), self.p2.b.as_tensor()),
            &self.passthrough,
        )?;
        let x_leaf = Var::from_tensor(&x.detach())?;
        let q = self.q(
            &self.states,
            x_leaf.as_tensor(),
            (&self.q1.w.as_detached_tensor(), &self.q1.b.as_detached_tensor()),
            (&self.q2.w.as_detached_tensor(), &self.q2.b.as_detached_tensor()),
        )?;
        let objective = q.sum_all()?.affine(1.0 / B as f64, 0.0)?;
        let grads = objective.backward()?;
        let d = grads.get(x_leaf.as_tensor()).expect("∂J/∂x");
        let p = x.detach();
        let delta = d.gt(0.0)?.where_cond(&(d * p.affine(-0.5, 0.5)?)?, &(d * p.affine(0.5, 0.5)?)?)?;
        let surrogate = (delta * &x)?.sum_all()?.neg()?;
        let grads = surrogate.backward()?;
        let p_vars = [&self.p1.w, &self.p1.b, &self.p2.w, &self.p2.b];
        let g = clipped(&grads, &p_vars, CLIP)?;
        self.adam_p.step(&p_vars, &g)?;

        // 4. Soft updates.
        soft(&mut self.q1_t.w, self.q1.w.as_tensor(), TAU_Q)?;
        soft(&mut self.q1_t.b, self.q1.b.as_tensor(), TAU_Q)?;
        soft(&mut self.q2_t.w, self.q2.w.as_tensor(), TAU_Q)?;
        soft(&mut self.q2_t.b, self.q2.b.as_tensor(), TAU_Q)?;
        soft(&mut self.p1_t.w, self.p1.w.as_tensor(), TAU_PARAM)?;
        soft(&mut self.p1_t.b, self.p1.b.as_tensor(), TAU_PARAM)?;
        soft(&mut self.p2_t.w, self.p2.w.as_tensor(), TAU_PARAM)?;
        soft(&mut self.p2_t.b, self.p2.b.as_tensor(), TAU_PARAM)?;
        soft(&mut self.passthrough_t.w, &self.passthrough.w, TAU_PARAM)?;
        soft(&mut self.passthrough_t.b, &self.passthrough.b, TAU_PARAM)?;
        loss.to_scalar::<f32>()
    }
}

/// The `platform-mpdqn` preset's batch: `B` rows sampled once from random transitions.
fn platform_batch(rng: &mut Rng) -> Batch {
    let mut memory = ReplayMemory::new(1_000, S, 1 + P).expect("a valid memory");
    let (mut s, mut s2, mut u) = (vec![0.0f32; S], vec![0.0f32; S], vec![0.0f32; 1 + P]);
    for _ in 0..1_000 {
        s.iter_mut().chain(s2.iter_mut()).chain(u[1..].iter_mut()).for_each(|v| *v = rng.random_range(-1.0f32..1.0));
        u[0] = rng.random_range(0..K) as f32;
        let r = rng.random_range(-1.0f32..1.0);
        memory.push(&s, &u, r, &s2, rng.random_range(0..10) == 0).expect("the shapes fit");
    }
    let mut batch = Batch::for_memory(&memory, B);
    memory.sample(B, rng, &mut batch).expect("a filled memory");
    batch
}

fn hidden(mlp: &Mlp) -> usize {
    mlp.layers[0].outputs()
}

fn mpdqn_platform(c: &mut Criterion) {
    let mut rng = rng_from_seed(11);
    let batch = platform_batch(&mut rng);

    let preset = builtin("platform-mpdqn").expect("a preset");
    let (_, p) = preset.algorithm.pdqn().expect("a P-DQN-family preset");
    let SavedNets::Pdqn(nets) = DeepLearner::new(preset.clone(), 7).expect("the preset builds").deep_state().nets
    else {
        unreachable!("platform-mpdqn is a P-DQN-family preset")
    };
    assert_eq!((nets.q.state_dim, nets.q.param_dim(), nets.q.num_actions(), hidden(&nets.q.nets[0])), (S, P, K, H));
    assert_eq!(p.common.batch_size, B);
    let cfg = PdqnUpdateConfig::of(p);
    assert_eq!((cfg.gamma, cfg.tau_q, cfg.tau_param, f64::from(cfg.clip_grad)), (GAMMA, TAU_Q, TAU_PARAM, CLIP));
    let mut update = PdqnUpdate::new(&nets, B);
    let kern = Kernel::best();

    let candle = || CandleMpdqn::new(&batch, &mut rng_from_seed(17)).expect("candle set-up");
    assert!(candle().update().expect("a candle update").is_finite());

    // Both start every timed update from their initial networks (set up outside the timing).
    let mut group = c.benchmark_group("mpdqn-platform-update");
    group.throughput(Throughput::Elements(update_flops()));
    group.bench_function("pamdp-nn", |bench| {
        bench.iter_batched_ref(
            || nets.clone(),
            |nets| black_box(update.update(&kern, nets, &cfg, black_box(&batch), &mut rng)),
            BatchSize::PerIteration,
        )
    });
    group.bench_function("candle", |bench| {
        bench.iter_batched_ref(candle, |c| black_box(c.update().expect("a candle update")), BatchSize::PerIteration)
    });
    group.finish();
}

criterion_group!(benches, mpdqn_platform);

/// criterion's `main`, run on one candle thread: without `RAYON_NUM_THREADS` the benchmark runs
/// itself again with `RAYON_NUM_THREADS=1`.
fn main() {
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        let exe = std::env::current_exe().expect("the benchmark's own path");
        let status = std::process::Command::new(exe)
            .args(std::env::args_os().skip(1))
            .env("RAYON_NUM_THREADS", "1")
            .status()
            .expect("the benchmark runs again");
        std::process::exit(status.code().unwrap_or(1));
    }
    eprintln!("RAYON_NUM_THREADS={}", std::env::var("RAYON_NUM_THREADS").unwrap_or_default());
    benches();
    Criterion::default().configure_from_args().final_summary();
}

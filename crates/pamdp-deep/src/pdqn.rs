//! One learning update of the P-DQN family (P-DQN, MP-DQN, SP-DQN; `docs/deep.md` §5).

use pamdp_nn::{Adam, AdamConfig, Kernel, MlpGrad, clip_grad_norm, soft_update, soft_update_mlp};
use serde::{Deserialize, Serialize};

use crate::explore::Draws;
use crate::nets::{PassthroughNet, PassthroughWork, QNet, QWork};
use crate::preset::PdqnParams;
use crate::replay::Batch;

/// How the parameter network's objective `J` weighs the Q-values (`docs/deep.md` §5.2); the
/// reference's default is every option off: `J = (1/B)·Σ_b Σ_k Q[b, k]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamLoss {
    /// Column k weighted by the share of action k among the batch's stored actions.
    pub weighted: bool,
    /// Every column divided by K.
    pub average: bool,
    /// Columns weighted by a uniform random vector of unit length, drawn per update.
    pub random_weighted: bool,
    /// Only the stored action's column: `J = (1/B)·Σ_b Q[b, k_b]`.
    pub indexed: bool,
    /// δ zeroed outside the stored action's parameters.
    pub zero_index_gradients: bool,
}

/// The hyper-parameters of the update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PdqnUpdateConfig {
    /// γ.
    pub gamma: f64,
    /// τ of the Q-network's target.
    pub tau_q: f64,
    /// τ of the parameter network's target.
    pub tau_param: f64,
    /// The global gradient-norm limit of both networks.
    pub clip_grad: f32,
    /// The parameter network's objective.
    pub loss: ParamLoss,
}

impl PdqnUpdateConfig {
    /// The update's hyper-parameters in a preset's settings.
    pub fn of(p: &PdqnParams) -> Self {
        Self {
            gamma: p.common.gamma,
            tau_q: p.tau_q,
            tau_param: p.tau_param,
            clip_grad: p.common.clip_grad as f32,
            loss: p.param_loss,
        }
    }
}

/// The four networks of a P-DQN-family agent and their optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PdqnNets {
    /// The Q-network (the reference's `actor`).
    pub q: QNet,
    /// Its target.
    pub q_target: QNet,
    /// The parameter network (`actor_param`).
    pub param: PassthroughNet,
    /// Its target.
    pub param_target: PassthroughNet,
    /// Adam of each of the Q-network's networks.
    pub adam_q: Vec<Adam>,
    /// Adam of the parameter network's trained layers.
    pub adam_param: Adam,
}

impl PdqnNets {
    /// Online networks with hard-copied targets and fresh optimisers.
    pub fn new(q: QNet, param: PassthroughNet, lr_q: AdamConfig, lr_param: AdamConfig) -> PdqnNets {
        let adam_q = q.nets.iter().map(|n| Adam::for_mlp(n, lr_q)).collect();
        let adam_param = Adam::for_mlp(&param.mlp, lr_param);
        PdqnNets { q_target: q.clone(), param_target: param.clone(), q, param, adam_q, adam_param }
    }
}

/// What one update computed, for inspection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdqnUpdateStats {
    /// The Q-network's mean squared TD error.
    pub loss_q: f32,
    /// The Q-network's gradient norm before clipping.
    pub grad_norm_q: f32,
    /// The objective `J` of the parameter network.
    pub objective: f32,
    /// The parameter network's gradient norm before clipping.
    pub grad_norm_param: f32,
}

/// The buffers of [`PdqnUpdate::update`] for batches of `B` rows, sized once.
#[derive(Debug, Clone)]
pub struct PdqnUpdate {
    rows: usize,
    q_work: QWork,
    q_target_work: QWork,
    param_work: PassthroughWork,
    param_target_work: PassthroughWork,
    q_next: Vec<f32>,
    targets: Vec<f32>,
    predicted: Vec<f32>,
    /// The stored action `k_b` of every row.
    taken: Vec<usize>,
    q_all: Vec<f32>,
    dq: Vec<f32>,
    params: Vec<f32>,
    delta_raw: Vec<f32>,
    delta: Vec<f32>,
    upstream: Vec<f32>,
    weights: Vec<f32>,
    draws: Vec<f64>,
    grads_q: Vec<MlpGrad>,
    grad_param: MlpGrad,
}

impl PdqnUpdate {
    /// Buffers for `nets` and batches of up to `rows` rows.
    pub fn new(nets: &PdqnNets, rows: usize) -> PdqnUpdate {
        let (na, np) = (nets.q.num_actions(), nets.q.param_dim());
        PdqnUpdate {
            rows,
            q_work: nets.q.work(rows),
            q_target_work: nets.q_target.work(rows),
            param_work: nets.param.work(rows),
            param_target_work: nets.param_target.work(rows),
            q_next: vec![0.0; rows * na],
            targets: vec![0.0; rows],
            predicted: vec![0.0; rows],
            taken: vec![0; rows],
            q_all: vec![0.0; rows * na],
            dq: vec![0.0; rows * na],
            params: vec![0.0; rows * np],
            delta_raw: vec![0.0; rows * np],
            delta: vec![0.0; rows * np],
            upstream: vec![0.0; rows * np],
            weights: vec![0.0; na],
            draws: vec![0.0; na],
            grads_q: nets.q.grads(),
            grad_param: MlpGrad::for_mlp(&nets.param.mlp),
        }
    }

    /// The TD targets `y_b` of the last update.
    pub fn targets(&self) -> &[f32] {
        &self.targets
    }

    /// `Q(s_b, x_b)[k_b]` of the last update, before its step.
    pub fn predicted(&self) -> &[f32] {
        &self.predicted
    }

    /// The parameter network's outputs `x(s_b)` of the last update (`[B, P]`).
    pub fn params(&self) -> &[f32] {
        &self.params
    }

    /// `δ = ∂J/∂x` of the last update before inverting gradients (`[B, P]`).
    pub fn delta_raw(&self) -> &[f32] {
        &self.delta_raw
    }

    /// δ after inverting gradients (and zeroing, if asked): what the parameter network was
    /// trained along (`[B, P]`).
    pub fn delta(&self) -> &[f32] {
        &self.delta
    }

    /// The Q-networks' gradients as the optimiser used them (after clipping).
    pub fn grads_q(&self) -> &[MlpGrad] {
        &self.grads_q
    }

    /// The parameter network's gradient as the optimiser used it.
    pub fn grad_param(&self) -> &MlpGrad {
        &self.grad_param
    }

    /// One update on `batch` (its actions `[k, x_0 … x_{P−1}]`), in the reference's order:
    /// TD target from both targets, Q step, parameter step against the updated Q-network with
    /// inverting gradients, then both soft updates. `draws` is used only by the random-weighted
    /// objective.
    pub fn update(
        &mut self,
        kern: &Kernel,
        nets: &mut PdqnNets,
        cfg: &PdqnUpdateConfig,
        batch: &Batch,
        draws: &mut dyn Draws,
    ) -> PdqnUpdateStats {
        let rows = batch.len();
        assert!(rows > 0 && rows <= self.rows, "a batch of {rows} rows for buffers of {}", self.rows);
        let (na, np) = (nets.q.num_actions(), nets.q.param_dim());
        let width = 1 + np;
        let actions = batch.actions();
        let action_of = |b: usize| actions[b * width] as usize;

        // 1. y = r + (1 − t)·γ·max_k Q'(s', x'(s')).
        let next = batch.next_states();
        let x_next = nets.param_target.forward(kern, next, rows, &mut self.param_target_work);
        nets.q_target.forward(kern, next, x_next, rows, &mut self.q_target_work, &mut self.q_next);
        let gamma = cfg.gamma as f32;
        for b in 0..rows {
            let best = self.q_next[b * na..(b + 1) * na].iter().copied().fold(f32::NEG_INFINITY, f32::max);
            self.targets[b] = batch.rewards()[b] + (1.0 - batch.terminals()[b]) * gamma * best;
        }

        // 2–3. The Q step on the stored parameters.
        for b in 0..rows {
            self.params[b * np..(b + 1) * np].copy_from_slice(&actions[b * width + 1..(b + 1) * width]);
        }
        for (b, t) in self.taken[..rows].iter_mut().enumerate() {
            *t = action_of(b);
        }
        let states = batch.states();
        nets.q.forward_taken(kern, states, &self.params, &self.taken, rows, &mut self.q_work, &mut self.predicted);
        let mut loss = 0.0f32;
        let scale = 2.0 / rows as f32;
        self.dq[..rows * na].fill(0.0);
        for b in 0..rows {
            let k = self.taken[b];
            let e = self.predicted[b] - self.targets[b];
            loss += e * e;
            self.dq[b * na + k] = scale * e;
        }
        let loss_q = loss / rows as f32;
        nets.q.backward(kern, &mut self.q_work, &self.dq, Some(&mut self.grads_q), None);
        let grad_norm_q = clip_grad_norm(&mut self.grads_q, cfg.clip_grad);
        for ((net, adam), g) in nets.q.nets.iter_mut().zip(&mut nets.adam_q).zip(&self.grads_q) {
            adam.step(kern, net, g);
        }

        // 4. δ = ∂J/∂x at x = x(s), through the updated Q-network.
        let x = nets.param.forward(kern, states, rows, &mut self.param_work);
        self.params[..rows * np].copy_from_slice(x);
        nets.q.forward(kern, states, &self.params, rows, &mut self.q_work, &mut self.q_all);
        self.column_weights(cfg.loss, batch, draws, na);
        let inv_rows = 1.0 / rows as f32;
        let mut objective = 0.0f32;
        for b in 0..rows {
            for k in 0..na {
                let w = if cfg.loss.indexed {
                    if action_of(b) == k { self.weights[k] } else { 0.0 }
                } else {
                    self.weights[k]
                };
                self.dq[b * na + k] = w * inv_rows;
                objective += w * self.q_all[b * na + k];
            }
        }
        let objective = objective * inv_rows;
        nets.q.backward(kern, &mut self.q_work, &self.dq, None, Some(&mut self.delta_raw));

        // 5. Inverting gradients with bounds ±1, then the optional zeroing.
        for b in 0..rows {
            for j in 0..np {
                let (d, p) = (self.delta_raw[b * np + j], self.params[b * np + j]);
                self.delta[b * np + j] = if d > 0.0 { d * ((1.0 - p) / 2.0) } else { d * ((p - -1.0) / 2.0) };
            }
            if cfg.loss.zero_index_gradients {
                let k = action_of(b);
                let offsets = &nets.q.offsets;
                for j in (0..offsets[k]).chain(offsets[k + 1]..np) {
                    self.delta[b * np + j] = 0.0;
                }
            }
        }

        // 6. The surrogate −Σ δ·x(s): upstream gradient −δ.
        for (u, d) in self.upstream.iter_mut().zip(&self.delta).take(rows * np) {
            *u = -d;
        }
        nets.param.backward(kern, &mut self.param_work, &self.upstream[..rows * np], &mut self.grad_param);
        let grad_norm_param = clip_grad_norm(std::slice::from_mut(&mut self.grad_param), cfg.clip_grad);
        nets.adam_param.step(kern, &mut nets.param.mlp, &self.grad_param);

        // 7. Soft updates of every tensor, the frozen passthrough included.
        for (t, o) in nets.q_target.nets.iter_mut().zip(&nets.q.nets) {
            soft_update_mlp(t, o, cfg.tau_q);
        }
        soft_update_mlp(&mut nets.param_target.mlp, &nets.param.mlp, cfg.tau_param);
        soft_update(&mut nets.param_target.passthrough, &nets.param.passthrough, cfg.tau_param);
        PdqnUpdateStats { loss_q, grad_norm_q, objective, grad_norm_param }
    }

    fn column_weights(&mut self, loss: ParamLoss, batch: &Batch, draws: &mut dyn Draws, na: usize) {
        let w = &mut self.weights;
        if loss.weighted {
            w.fill(0.0);
            let width = batch.actions().len() / batch.len();
            for b in 0..batch.len() {
                w[batch.actions()[b * width] as usize] += 1.0;
            }
            let n = batch.len() as f32;
            w.iter_mut().for_each(|c| *c /= n);
        } else if loss.average {
            w.fill(1.0 / na as f32);
        } else if loss.random_weighted {
            for u in self.draws.iter_mut() {
                *u = draws.uniform();
            }
            let norm = self.draws.iter().map(|u| u * u).sum::<f64>().sqrt();
            for (c, u) in w.iter_mut().zip(&self.draws) {
                *c = (u / norm) as f32;
            }
        } else {
            w.fill(1.0);
        }
    }
}

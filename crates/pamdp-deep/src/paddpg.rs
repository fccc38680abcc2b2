//! One learning update of PA-DDPG (`docs/deep.md` §6).

use pamdp_nn::{Adam, AdamConfig, Kernel, MlpGrad, clip_grad_norm, soft_update, soft_update_mlp};
use serde::{Deserialize, Serialize};

use crate::nets::{Critic, CriticWork, PassthroughNet, PassthroughWork};
use crate::replay::Batch;

/// The hyper-parameters of the update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaddpgUpdateConfig {
    /// γ.
    pub gamma: f64,
    /// τ of the actor's target.
    pub tau_actor: f64,
    /// τ of the critic's target.
    pub tau_critic: f64,
    /// The global gradient-norm limit of both networks.
    pub clip_grad: f32,
}

/// The four networks of a PA-DDPG agent and their optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PaddpgNets {
    /// The actor `μ(s) = [a; x]`: K discrete scores, then P parameters.
    pub actor: PassthroughNet,
    /// Its target.
    pub actor_target: PassthroughNet,
    /// The critic `Q(s, a, x)`.
    pub critic: Critic,
    /// Its target.
    pub critic_target: Critic,
    /// Adam of the actor's trained layers.
    pub adam_actor: Adam,
    /// Adam of the critic.
    pub adam_critic: Adam,
}

impl PaddpgNets {
    /// Online networks with hard-copied targets and fresh optimisers.
    pub fn new(actor: PassthroughNet, critic: Critic, lr_actor: AdamConfig, lr_critic: AdamConfig) -> PaddpgNets {
        let adam_actor = Adam::for_mlp(&actor.mlp, lr_actor);
        let adam_critic = Adam::for_mlp(&critic.mlp, lr_critic);
        PaddpgNets {
            actor_target: actor.clone(),
            critic_target: critic.clone(),
            actor,
            critic,
            adam_actor,
            adam_critic,
        }
    }
}

/// What one update computed, for inspection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaddpgUpdateStats {
    /// The critic's mean squared TD error.
    pub loss_critic: f32,
    /// The critic's gradient norm before clipping.
    pub grad_norm_critic: f32,
    /// `J = mean_b Q(s_b, μ(s_b))` with the updated critic.
    pub objective: f32,
    /// The actor's gradient norm before clipping.
    pub grad_norm_actor: f32,
}

/// The buffers of [`PaddpgUpdate::update`], sized once.
#[derive(Debug, Clone)]
pub struct PaddpgUpdate {
    rows: usize,
    actor_work: PassthroughWork,
    actor_target_work: PassthroughWork,
    critic_work: CriticWork,
    critic_target_work: CriticWork,
    targets: Vec<f32>,
    predicted: Vec<f32>,
    outputs: Vec<f32>,
    dq: Vec<f32>,
    delta_raw: Vec<f32>,
    delta: Vec<f32>,
    upstream: Vec<f32>,
    grad_actor: MlpGrad,
    grad_critic: MlpGrad,
}

impl PaddpgUpdate {
    /// Buffers for `nets` and batches of up to `rows` rows.
    pub fn new(nets: &PaddpgNets, rows: usize) -> PaddpgUpdate {
        let nu = nets.actor.outputs();
        PaddpgUpdate {
            rows,
            actor_work: nets.actor.work(rows),
            actor_target_work: nets.actor_target.work(rows),
            critic_work: nets.critic.work(rows),
            critic_target_work: nets.critic_target.work(rows),
            targets: vec![0.0; rows],
            predicted: vec![0.0; rows],
            outputs: vec![0.0; rows * nu],
            dq: vec![0.0; rows],
            delta_raw: vec![0.0; rows * nu],
            delta: vec![0.0; rows * nu],
            upstream: vec![0.0; rows * nu],
            grad_actor: MlpGrad::for_mlp(&nets.actor.mlp),
            grad_critic: MlpGrad::for_mlp(&nets.critic.mlp),
        }
    }

    /// The TD targets of the last update.
    pub fn targets(&self) -> &[f32] {
        &self.targets
    }

    /// The critic's values of the stored actions in the last update, before its step.
    pub fn predicted(&self) -> &[f32] {
        &self.predicted
    }

    /// The actor's outputs `[a; x]` in the last update (`[B, K + P]`).
    pub fn outputs(&self) -> &[f32] {
        &self.outputs
    }

    /// `δ = ∂J/∂[a; x]` before inverting gradients (`[B, K + P]`).
    pub fn delta_raw(&self) -> &[f32] {
        &self.delta_raw
    }

    /// δ after inverting gradients on both parts, bounds ±1.
    pub fn delta(&self) -> &[f32] {
        &self.delta
    }

    /// The critic's gradient as the optimiser used it.
    pub fn grad_critic(&self) -> &MlpGrad {
        &self.grad_critic
    }

    /// The actor's gradient as the optimiser used it.
    pub fn grad_actor(&self) -> &MlpGrad {
        &self.grad_actor
    }

    /// One update on `batch` (its actions `[a; x]` as stored): critic step towards
    /// `r + (1 − t)·γ·Q'(s', μ'(s'))`, actor step along the inverted `∂Q/∂[a; x]` of the updated
    /// critic, then the actor's and the critic's soft updates.
    pub fn update(
        &mut self,
        kern: &Kernel,
        nets: &mut PaddpgNets,
        cfg: &PaddpgUpdateConfig,
        batch: &Batch,
    ) -> PaddpgUpdateStats {
        let rows = batch.len();
        assert!(rows > 0 && rows <= self.rows, "a batch of {rows} rows for buffers of {}", self.rows);
        let nu = nets.actor.outputs();
        let states = batch.states();

        let next = batch.next_states();
        let u_next = nets.actor_target.forward(kern, next, rows, &mut self.actor_target_work);
        let q_next = nets.critic_target.forward(kern, next, u_next, rows, &mut self.critic_target_work);
        let gamma = cfg.gamma as f32;
        let transitions = batch.rewards().iter().zip(batch.terminals()).zip(q_next);
        for (y, ((r, t), q)) in self.targets.iter_mut().zip(transitions) {
            *y = r + (1.0 - t) * gamma * q;
        }

        let q = nets.critic.forward(kern, states, batch.actions(), rows, &mut self.critic_work);
        let scale = 2.0 / rows as f32;
        let mut loss = 0.0f32;
        for (((p, d), &q), y) in self.predicted.iter_mut().zip(&mut self.dq).zip(q).zip(&self.targets) {
            *p = q;
            let e = q - y;
            loss += e * e;
            *d = scale * e;
        }
        let loss_critic = loss / rows as f32;
        nets.critic.backward(kern, &mut self.critic_work, &self.dq, Some(&mut self.grad_critic), None);
        let grad_norm_critic = clip_grad_norm(std::slice::from_mut(&mut self.grad_critic), cfg.clip_grad);
        nets.adam_critic.step(kern, &mut nets.critic.mlp, &self.grad_critic);

        let u = nets.actor.forward(kern, states, rows, &mut self.actor_work);
        self.outputs[..rows * nu].copy_from_slice(u);
        let q = nets.critic.forward(kern, states, &self.outputs, rows, &mut self.critic_work);
        let objective = q.iter().sum::<f32>() / rows as f32;
        self.dq[..rows].fill(1.0 / rows as f32);
        nets.critic.backward(kern, &mut self.critic_work, &self.dq, None, Some(&mut self.delta_raw));
        for j in 0..rows * nu {
            let (d, p) = (self.delta_raw[j], self.outputs[j]);
            self.delta[j] = if d > 0.0 { d * ((1.0 - p) / 2.0) } else { d * ((p - -1.0) / 2.0) };
            self.upstream[j] = -self.delta[j];
        }
        nets.actor.backward(kern, &mut self.actor_work, &self.upstream[..rows * nu], &mut self.grad_actor);
        let grad_norm_actor = clip_grad_norm(std::slice::from_mut(&mut self.grad_actor), cfg.clip_grad);
        nets.adam_actor.step(kern, &mut nets.actor.mlp, &self.grad_actor);

        soft_update_mlp(&mut nets.actor_target.mlp, &nets.actor.mlp, cfg.tau_actor);
        soft_update(&mut nets.actor_target.passthrough, &nets.actor.passthrough, cfg.tau_actor);
        soft_update_mlp(&mut nets.critic_target.mlp, &nets.critic.mlp, cfg.tau_critic);
        PaddpgUpdateStats { loss_critic, grad_norm_critic, objective, grad_norm_actor }
    }
}

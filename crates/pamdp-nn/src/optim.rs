//! Adam with PyTorch's (≥ 1.0) semantics, global-norm gradient clipping and soft target
//! updates, each with the float32 arithmetic that reproduces PyTorch's bits.

use serde::{Deserialize, Serialize};

use crate::kernel::Kernel;
use crate::linear::Linear;
use crate::mlp::{Mlp, MlpGrad};

/// Adam's hyper-parameters (no weight decay, no AMSGrad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdamConfig {
    /// The step size.
    pub lr: f64,
    /// β₁, the first moment's decay.
    pub beta1: f64,
    /// β₂, the second moment's decay.
    pub beta2: f64,
    /// ε, added to the bias-corrected √v.
    pub eps: f64,
}

impl AdamConfig {
    /// PyTorch's defaults, β = (0.9, 0.999) and ε = 1e-8, with step size `lr`.
    pub fn with_lr(lr: f64) -> AdamConfig {
        AdamConfig { lr, beta1: 0.9, beta2: 0.999, eps: 1e-8 }
    }
}

/// Adam's state for the layers of one network: the step count t and the moments m and v of
/// every tensor (`W` then `b` of each layer).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    /// The hyper-parameters.
    pub config: AdamConfig,
    /// Steps taken.
    pub step: u64,
    /// First moments, one per tensor.
    pub m: Vec<Vec<f32>>,
    /// Second moments, one per tensor.
    pub v: Vec<Vec<f32>>,
}

impl Adam {
    /// Fresh state (t = 0, zero moments) for `mlp`'s tensors.
    pub fn for_mlp(mlp: &Mlp, config: AdamConfig) -> Adam {
        let sizes: Vec<usize> = mlp.layers.iter().flat_map(|l| [l.weight().len(), l.bias().len()]).collect();
        Adam {
            config,
            step: 0,
            m: sizes.iter().map(|&n| vec![0.0; n]).collect(),
            v: sizes.iter().map(|&n| vec![0.0; n]).collect(),
        }
    }

    /// Whether the state's tensors have `mlp`'s shapes.
    pub fn fits(&self, mlp: &Mlp) -> bool {
        let sizes = mlp.layers.iter().flat_map(|l| [l.weight().len(), l.bias().len()]);
        self.m.len() == 2 * mlp.layers.len()
            && self.v.len() == self.m.len()
            && sizes.zip(self.m.iter().zip(&self.v)).all(|(n, (m, v))| m.len() == n && v.len() == n)
    }

    /// One step of every tensor of `mlp` along `grad`:
    /// `m ← β₁m + (1−β₁)g`, `v ← β₂v + (1−β₂)g²`,
    /// `θ ← θ − (lr/(1−β₁ᵗ))·m/(√v/√(1−β₂ᵗ) + ε)`, in the float32 forms
    /// `m = fma(g, 1−β₁, m·β₁)`, `v = fma((1−β₂)·g, g, v·β₂)` and
    /// `θ = θ + (−lr/(1−β₁ᵗ))·m / (√v/√(1−β₂ᵗ) + ε)` with the constants rounded once to f32.
    /// The loops run on `kern`'s instructions (any kernel gives the same bits).
    pub fn step(&mut self, kern: &Kernel, mlp: &mut Mlp, grad: &MlpGrad) {
        self.step += 1;
        let c = StepConstants::new(&self.config, self.step);
        for (l, (layer, g)) in mlp.layers.iter_mut().zip(&grad.layers).enumerate() {
            let (m, v) = (&mut self.m[2 * l..2 * l + 2], &mut self.v[2 * l..2 * l + 2]);
            layer.modify(|w, b| {
                kern.run(
                    #[inline(always)]
                    || {
                        c.apply(w, &g.w, &mut m[0], &mut v[0]);
                        c.apply(b, &g.b, &mut m[1], &mut v[1]);
                    },
                )
            });
        }
    }
}

struct StepConstants {
    beta1: f32,
    one_minus_beta1: f32,
    beta2: f32,
    one_minus_beta2: f32,
    neg_step: f32,
    sqrt_bc2: f32,
    eps: f32,
}

impl StepConstants {
    fn new(c: &AdamConfig, t: u64) -> StepConstants {
        let t = i32::try_from(t).unwrap_or(i32::MAX);
        let bc1 = 1.0 - c.beta1.powi(t);
        let bc2 = 1.0 - c.beta2.powi(t);
        StepConstants {
            beta1: c.beta1 as f32,
            one_minus_beta1: (1.0 - c.beta1) as f32,
            beta2: c.beta2 as f32,
            one_minus_beta2: (1.0 - c.beta2) as f32,
            neg_step: (-c.lr / bc1) as f32,
            sqrt_bc2: bc2.sqrt() as f32,
            eps: c.eps as f32,
        }
    }

    #[inline(always)]
    fn apply(&self, theta: &mut [f32], g: &[f32], m: &mut [f32], v: &mut [f32]) {
        for (((p, &g), m), v) in theta.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
            *m = g.mul_add(self.one_minus_beta1, *m * self.beta1);
            *v = (self.one_minus_beta2 * g).mul_add(g, *v * self.beta2);
            *p += (self.neg_step * *m) / (v.sqrt() / self.sqrt_bc2 + self.eps);
        }
    }
}

/// PyTorch's `clip_grad_norm_`: the global L2 norm `n` over the tensors of `grads`, then every
/// gradient multiplied by `min(max_norm/(n + 1e-6), 1)` (float32). Returns `n`.
pub fn clip_grad_norm(grads: &mut [MlpGrad], max_norm: f32) -> f32 {
    let total_sq: f64 = grads
        .iter()
        .flat_map(|g| g.layers.iter())
        .flat_map(|l| l.sum_of_squares())
        .map(|s| {
            let norm = s.sqrt() as f32;
            f64::from(norm) * f64::from(norm)
        })
        .sum();
    let total = total_sq.sqrt() as f32;
    let coef = (max_norm / (total + 1e-6)).min(1.0);
    for g in grads.iter_mut() {
        g.layers.iter_mut().for_each(|l| l.scale(coef));
    }
    total
}

/// `θ' ← τ·θ + (1−τ)·θ'` for every parameter of `target` from `online`, as two float32
/// products and a float32 sum (no fused multiply-add). Panics if the shapes differ.
pub fn soft_update(target: &mut Linear, online: &Linear, tau: f64) {
    assert_eq!(
        (target.inputs(), target.outputs()),
        (online.inputs(), online.outputs()),
        "soft update of different shapes"
    );
    let (t, keep) = (tau as f32, (1.0 - tau) as f32);
    target.blend(online, |x, y| t * y + keep * x);
}

/// [`soft_update`] of every layer of an [`Mlp`].
pub fn soft_update_mlp(target: &mut Mlp, online: &Mlp, tau: f64) {
    assert_eq!(target.layers.len(), online.layers.len(), "soft update of different depths");
    for (t, o) in target.layers.iter_mut().zip(&online.layers) {
        soft_update(t, o, tau);
    }
}

//! The networks of the deep agents (`docs/deep.md` §4): the three Q-networks of the P-DQN
//! family, the parameter network with its frozen passthrough, and PA-DDPG's actor and critic.
//!
//! Every network works on batches of rows (`[rows, features]`, row-major f32) and keeps its
//! activations in a work buffer sized once, so forward and backward passes allocate nothing.

use pamdp_nn::{Kernel, Linear, Mlp, MlpCache, MlpGrad};

use crate::multipass::{self, MultiPassWork};
use serde::{Deserialize, Serialize};

/// How the Q-network sees the action parameters (`docs/deep.md` §4.1–§4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum QArch {
    /// P-DQN's QActor: one pass over `[s; x]` with all parameters.
    Joint,
    /// MP-DQN's MultiPassQActor: pass k sees only action k's parameters; `Q_k` is read from pass k.
    MultiPass,
    /// SP-DQN's SplitQActor: a separate network per action over `[s; x_k]`.
    Split,
}

/// A Q-network `Q(s, x) ∈ R^K` of the P-DQN family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QNet {
    /// The architecture.
    pub arch: QArch,
    /// S, the state width.
    pub state_dim: usize,
    /// `off_k`: action k's parameters are `x[off_k..off_{k+1}]` (K + 1 entries).
    pub offsets: Vec<usize>,
    /// One network (joint, multi-pass: `S + P → … → K`) or K (split: `S + |x_k| → … → 1`).
    pub nets: Vec<Mlp>,
}

/// The buffers of [`QNet`]'s passes for batches of up to `capacity` rows.
#[derive(Debug, Clone)]
pub struct QWork {
    capacity: usize,
    rows: usize,
    input: Vec<f32>,
    caches: Vec<MlpCache>,
    d_out: Vec<f32>,
    d_in: Vec<f32>,
    /// `Q(s_b, x_b)` of every action, `[capacity, K]`, for [`QNet::forward_taken`].
    q_all: Vec<f32>,
    cheap: Option<MultiPassWork>,
}

impl QNet {
    /// K, the number of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.offsets.len() - 1
    }

    /// P, the width of all parameters together.
    pub fn param_dim(&self) -> usize {
        self.offsets[self.num_actions()]
    }

    fn pass_rows(&self, rows: usize) -> usize {
        match self.arch {
            QArch::MultiPass => rows * self.num_actions(),
            QArch::Joint | QArch::Split => rows,
        }
    }

    fn input_width(&self, k: usize) -> usize {
        match self.arch {
            QArch::Joint | QArch::MultiPass => self.state_dim + self.param_dim(),
            QArch::Split => self.state_dim + self.offsets[k + 1] - self.offsets[k],
        }
    }

    /// Buffers for batches of up to `capacity` rows.
    pub fn work(&self, capacity: usize) -> QWork {
        let mut w = self.work_k_pass(capacity);
        w.cheap = (self.arch == QArch::MultiPass && multipass::applies(&self.nets[0]))
            .then(|| MultiPassWork::new(&self.nets[0], capacity));
        w
    }

    /// Buffers that evaluate MP-DQN's network as K full passes (what the cheaper form must equal).
    pub fn work_k_pass(&self, capacity: usize) -> QWork {
        let pass_rows = self.pass_rows(capacity);
        let widest = (0..self.num_actions()).map(|k| self.input_width(k)).max().unwrap_or(0);
        QWork {
            capacity,
            rows: 0,
            input: vec![0.0; pass_rows * widest],
            caches: self.nets.iter().map(|n| n.cache(pass_rows)).collect(),
            d_out: vec![0.0; pass_rows * self.num_actions()],
            d_in: vec![0.0; pass_rows * widest],
            q_all: vec![0.0; capacity * self.num_actions()],
            cheap: None,
        }
    }

    /// Zero gradients, one per network.
    pub fn grads(&self) -> Vec<MlpGrad> {
        self.nets.iter().map(MlpGrad::for_mlp).collect()
    }

    /// `Q(s_b, x_b)` for `rows` rows of `s` (`[rows, S]`) and `x` (`[rows, P]`) into `q`
    /// (`[rows, K]`).
    pub fn forward(&self, kern: &Kernel, s: &[f32], x: &[f32], rows: usize, w: &mut QWork, q: &mut [f32]) {
        assert!(rows <= w.capacity, "{rows} rows exceed the work buffers' {}", w.capacity);
        w.rows = rows;
        let (ns, np, na) = (self.state_dim, self.param_dim(), self.num_actions());
        match self.arch {
            QArch::Joint => {
                let width = ns + np;
                for b in 0..rows {
                    let row = &mut w.input[b * width..(b + 1) * width];
                    row[..ns].copy_from_slice(&s[b * ns..(b + 1) * ns]);
                    row[ns..].copy_from_slice(&x[b * np..(b + 1) * np]);
                }
                let out = self.nets[0].forward(kern, &w.input, rows, &mut w.caches[0]);
                q[..rows * na].copy_from_slice(out);
            }
            QArch::MultiPass if w.cheap.is_some() => {
                let cheap = w.cheap.as_mut().expect("checked");
                multipass::forward(kern, &self.nets[0], ns, &self.offsets, s, x, None, rows, cheap, q);
            }
            QArch::MultiPass => {
                let width = ns + np;
                for k in 0..na {
                    let (lo, hi) = (self.offsets[k], self.offsets[k + 1]);
                    for b in 0..rows {
                        let row = &mut w.input[(k * rows + b) * width..(k * rows + b + 1) * width];
                        row[..ns].copy_from_slice(&s[b * ns..(b + 1) * ns]);
                        row[ns..].fill(0.0);
                        row[ns + lo..ns + hi].copy_from_slice(&x[b * np + lo..b * np + hi]);
                    }
                }
                let out = self.nets[0].forward(kern, &w.input, rows * na, &mut w.caches[0]);
                for k in 0..na {
                    for b in 0..rows {
                        q[b * na + k] = out[(k * rows + b) * na + k];
                    }
                }
            }
            QArch::Split => {
                for k in 0..na {
                    let (lo, hi) = (self.offsets[k], self.offsets[k + 1]);
                    let width = ns + hi - lo;
                    for b in 0..rows {
                        let row = &mut w.input[b * width..(b + 1) * width];
                        row[..ns].copy_from_slice(&s[b * ns..(b + 1) * ns]);
                        row[ns..].copy_from_slice(&x[b * np + lo..b * np + hi]);
                    }
                    let out = self.nets[k].forward(kern, &w.input[..rows * width], rows, &mut w.caches[k]);
                    for b in 0..rows {
                        q[b * na + k] = out[b];
                    }
                }
            }
        }
    }

    /// `Q(s_b, x_b)_{a_b}` into `q` (`[rows]`), `a_b = taken[b]`: the outputs the Q-step's loss
    /// reads. MP-DQN's cheaper form makes only pass `a_b` of sample b; the other architectures
    /// compute every output. The backward pass that follows must be given a `∂L/∂Q` that is zero
    /// outside the taken outputs. Panics if a taken action is out of range.
    #[allow(clippy::too_many_arguments)]
    pub fn forward_taken(
        &self,
        kern: &Kernel,
        s: &[f32],
        x: &[f32],
        taken: &[usize],
        rows: usize,
        w: &mut QWork,
        q: &mut [f32],
    ) {
        let (ns, na) = (self.state_dim, self.num_actions());
        let mut q_all = std::mem::take(&mut w.q_all);
        match w.cheap.as_mut() {
            Some(cheap) if self.arch == QArch::MultiPass => {
                assert!(rows <= w.capacity, "{rows} rows exceed the work buffers' {}", w.capacity);
                w.rows = rows;
                let t = Some(&taken[..rows]);
                multipass::forward(kern, &self.nets[0], ns, &self.offsets, s, x, t, rows, cheap, &mut q_all);
            }
            _ => self.forward(kern, s, x, rows, w, &mut q_all),
        }
        for (b, (qb, &k)) in q[..rows].iter_mut().zip(taken).enumerate() {
            assert!(k < na, "action {k} of {na}");
            *qb = q_all[b * na + k];
        }
        w.q_all = q_all;
    }

    /// The backward pass of the last [`QNet::forward`] or [`QNet::forward_taken`], given `dq = ∂L/∂Q` (`[rows, K]`): the
    /// weight gradients into `grads` (one per network) and `∂L/∂x` into `dx` (`[rows, P]`), each
    /// when given.
    pub fn backward(
        &self,
        kern: &Kernel,
        w: &mut QWork,
        dq: &[f32],
        mut grads: Option<&mut [MlpGrad]>,
        dx: Option<&mut [f32]>,
    ) {
        let rows = w.rows;
        let (ns, np, na) = (self.state_dim, self.param_dim(), self.num_actions());
        let want_dx = dx.is_some();
        match self.arch {
            QArch::Joint => {
                let d_in = want_dx.then_some(&mut w.d_in[..rows * (ns + np)]);
                let g = grads.as_deref_mut().map(|g| &mut g[0]);
                self.nets[0].backward(kern, &mut w.caches[0], &dq[..rows * na], g, d_in);
                if let Some(dx) = dx {
                    for b in 0..rows {
                        let src = &w.d_in[b * (ns + np) + ns..(b + 1) * (ns + np)];
                        dx[b * np..(b + 1) * np].copy_from_slice(src);
                    }
                }
            }
            QArch::MultiPass if w.cheap.is_some() => {
                let cheap = w.cheap.as_mut().expect("checked");
                let g = grads.map(|g| &mut g[0]);
                multipass::backward(kern, &self.nets[0], ns, &self.offsets, cheap, dq, g, dx);
            }
            QArch::MultiPass => {
                let d_out = &mut w.d_out[..rows * na * na];
                d_out.fill(0.0);
                for k in 0..na {
                    for b in 0..rows {
                        d_out[(k * rows + b) * na + k] = dq[b * na + k];
                    }
                }
                let width = ns + np;
                let d_in = want_dx.then_some(&mut w.d_in[..rows * na * width]);
                let g = grads.as_deref_mut().map(|g| &mut g[0]);
                self.nets[0].backward(kern, &mut w.caches[0], d_out, g, d_in);
                if let Some(dx) = dx {
                    for k in 0..na {
                        let (lo, hi) = (self.offsets[k], self.offsets[k + 1]);
                        for b in 0..rows {
                            let src = &w.d_in[(k * rows + b) * width + ns + lo..(k * rows + b) * width + ns + hi];
                            dx[b * np + lo..b * np + hi].copy_from_slice(src);
                        }
                    }
                }
            }
            QArch::Split => {
                let mut dx = dx;
                for k in 0..na {
                    let (lo, hi) = (self.offsets[k], self.offsets[k + 1]);
                    let width = ns + hi - lo;
                    let d_out = &mut w.d_out[..rows];
                    for b in 0..rows {
                        d_out[b] = dq[b * na + k];
                    }
                    let d_in = want_dx.then_some(&mut w.d_in[..rows * width]);
                    let g = grads.as_deref_mut().map(|g| &mut g[k]);
                    self.nets[k].backward(kern, &mut w.caches[k], d_out, g, d_in);
                    if let Some(dx) = dx.as_deref_mut() {
                        for b in 0..rows {
                            dx[b * np + lo..b * np + hi].copy_from_slice(&w.d_in[b * width + ns..(b + 1) * width]);
                        }
                    }
                }
            }
        }
    }
}

/// A network `μ(s) = f(s) + W_pt·s + b_pt` whose frozen passthrough layer `(W_pt, b_pt)` is
/// added to the last `passthrough.outputs()` outputs (`docs/deep.md` §4.4, §4.5): the P-DQN
/// family's parameter network (`S → … → P`, passthrough on all P outputs) and PA-DDPG's actor
/// (`S → … → K + P`, the K discrete scores first, passthrough on the P parameters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PassthroughNet {
    /// The trained layers `f`.
    pub mlp: Mlp,
    /// The frozen layer, `S → P`: it is never trained, but soft-updated like the rest.
    pub passthrough: Linear,
}

/// The buffers of [`PassthroughNet`]'s passes.
#[derive(Debug, Clone)]
pub struct PassthroughWork {
    cache: MlpCache,
    through: Vec<f32>,
    out: Vec<f32>,
}

impl PassthroughNet {
    /// The output width.
    pub fn outputs(&self) -> usize {
        self.mlp.outputs()
    }

    /// Buffers for batches of up to `capacity` rows.
    pub fn work(&self, capacity: usize) -> PassthroughWork {
        PassthroughWork {
            cache: self.mlp.cache(capacity),
            through: vec![0.0; capacity * self.passthrough.outputs()],
            out: vec![0.0; capacity * self.outputs()],
        }
    }

    /// `μ(s)` for `rows` rows of `s`; the outputs `[rows, out]` are held by `w`.
    pub fn forward<'w>(&self, kern: &Kernel, s: &[f32], rows: usize, w: &'w mut PassthroughWork) -> &'w [f32] {
        let n_out = self.outputs();
        let n_pt = self.passthrough.outputs();
        let f = self.mlp.forward(kern, s, rows, &mut w.cache);
        w.out[..rows * n_out].copy_from_slice(f);
        self.passthrough.forward(kern, s, rows, &mut w.through);
        for b in 0..rows {
            let row = &mut w.out[(b + 1) * n_out - n_pt..(b + 1) * n_out];
            for (o, t) in row.iter_mut().zip(&w.through[b * n_pt..(b + 1) * n_pt]) {
                *o += t;
            }
        }
        &w.out[..rows * n_out]
    }

    /// The gradients of the trained layers, given `∂L/∂μ` (`[rows, out]`) of the last forward pass.
    pub fn backward(&self, kern: &Kernel, w: &mut PassthroughWork, d_out: &[f32], grad: &mut MlpGrad) {
        self.mlp.backward(kern, &mut w.cache, d_out, Some(grad), None);
    }
}

/// PA-DDPG's critic `Q(s, a, x)` over `[s; a; x]` (`docs/deep.md` §4.5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Critic {
    /// `S + K + P → … → 1`.
    pub mlp: Mlp,
    /// S.
    pub state_dim: usize,
}

/// The buffers of [`Critic`]'s passes.
#[derive(Debug, Clone)]
pub struct CriticWork {
    rows: usize,
    input: Vec<f32>,
    cache: MlpCache,
    d_in: Vec<f32>,
}

impl Critic {
    /// Buffers for batches of up to `capacity` rows.
    pub fn work(&self, capacity: usize) -> CriticWork {
        CriticWork {
            rows: 0,
            input: vec![0.0; capacity * self.mlp.inputs()],
            cache: self.mlp.cache(capacity),
            d_in: vec![0.0; capacity * self.mlp.inputs()],
        }
    }

    /// `Q(s_b, u_b)` for `rows` rows of `s` (`[rows, S]`) and `u = [a; x]` (`[rows, K + P]`);
    /// the values `[rows]` are held by `w`.
    pub fn forward<'w>(&self, kern: &Kernel, s: &[f32], u: &[f32], rows: usize, w: &'w mut CriticWork) -> &'w [f32] {
        let ns = self.state_dim;
        let width = self.mlp.inputs();
        let nu = width - ns;
        w.rows = rows;
        for b in 0..rows {
            let row = &mut w.input[b * width..(b + 1) * width];
            row[..ns].copy_from_slice(&s[b * ns..(b + 1) * ns]);
            row[ns..].copy_from_slice(&u[b * nu..(b + 1) * nu]);
        }
        self.mlp.forward(kern, &w.input, rows, &mut w.cache)
    }

    /// The backward pass of the last forward pass given `∂L/∂Q` (`[rows]`): the weight gradients
    /// into `grad` and `∂L/∂u` into `du` (`[rows, K + P]`), each when given.
    pub fn backward(
        &self,
        kern: &Kernel,
        w: &mut CriticWork,
        dq: &[f32],
        grad: Option<&mut MlpGrad>,
        du: Option<&mut [f32]>,
    ) {
        let rows = w.rows;
        let ns = self.state_dim;
        let width = self.mlp.inputs();
        let want = du.is_some();
        let d_in = want.then_some(&mut w.d_in[..rows * width]);
        self.mlp.backward(kern, &mut w.cache, &dq[..rows], grad, d_in);
        if let Some(du) = du {
            let nu = width - ns;
            for b in 0..rows {
                du[b * nu..(b + 1) * nu].copy_from_slice(&w.d_in[b * width + ns..(b + 1) * width]);
            }
        }
    }
}

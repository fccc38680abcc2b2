//! MP-DQN's Q-network evaluated without its redundant work (`docs/deep.md` §4.3), with the bits
//! of the K-pass form.
//!
//! Pass k of sample b feeds `[s_b; x_b masked to action k]` through the network, and only its
//! output k is used. Given the shape rule of `pamdp_nn::linear`, the first layer's
//! pre-activation of a wide layer is the chain `b + Σ_{i<S} s_i·W_{:,i} + Σ_{j∈k} x_j·W_{:,S+j}`
//! in input order (the masked zeros add exactly nothing), so the state part is computed once per
//! sample and each pass adds its own parameters (the chain continued from the state part, then
//! the activation, in one pass over the row); the output layer computes only output k of pass k
//! (with one hidden layer, right after the row it reads); and the backward pass skips the rows
//! and columns whose upstream gradient is zero.
//! The outputs, `∂L/∂x` and every gradient but the first layer's equal the K-pass form's
//! exactly (an exact zero may carry the other sign); the first layer's weight gradient sums the
//! passes' pre-activation gradients before multiplying by the state (`Σ_b (Σ_k d_{kb})·s_b`
//! instead of `Σ_k Σ_b d_{kb}·s_b`), so it agrees within float32 rounding (tested).

use pamdp_nn::linear::is_wide;
use pamdp_nn::ops::{Chains, Start, dot, fma_chain, fma_chain_from, fma_chains, serial_dots};
use pamdp_nn::{Kernel, Mlp, MlpGrad};

/// Whether the cheaper form applies: at least one hidden layer, the first one wide, and a
/// narrow output (K below the wide width).
pub(crate) fn applies(net: &Mlp) -> bool {
    net.layers.len() >= 2 && is_wide(net.layers[0].outputs()) && !is_wide(net.outputs())
}

/// The buffers of the cheaper form for batches of up to `capacity` samples.
#[derive(Debug, Clone)]
pub(crate) struct MultiPassWork {
    rows: usize,
    /// Whether the last forward made every pass, or only pass `taken[b]` of sample b.
    every_pass: bool,
    taken: Vec<usize>,
    /// The first layer's state part `b + Σ_{i<S} s_i·W_{:,i}`, `[B, H₁]`.
    base: Vec<f32>,
    /// The states and parameters of the batch, `[B, S]` and `[B, P]`.
    s: Vec<f32>,
    x: Vec<f32>,
    /// The hidden layers' activated outputs, `[K·B, H_l]` each.
    h: Vec<Vec<f32>>,
    /// Their gradients.
    dh: Vec<Vec<f32>>,
    /// The first layer's pre-activation gradients summed over the passes, `[B, H₁]`.
    dsum: Vec<f32>,
    /// The first layer's weight gradient, transposed (`[S + P, H₁]`).
    grad_t: Vec<f32>,
}

impl MultiPassWork {
    pub(crate) fn new(net: &Mlp, capacity: usize) -> MultiPassWork {
        let na = net.outputs();
        let hidden = &net.layers[..net.layers.len() - 1];
        MultiPassWork {
            rows: 0,
            every_pass: true,
            taken: vec![0; capacity],
            base: vec![0.0; capacity * net.layers[0].outputs()],
            s: vec![0.0; capacity * net.inputs()],
            x: vec![0.0; capacity * net.inputs()],
            dsum: vec![0.0; capacity * net.layers[0].outputs()],
            grad_t: vec![0.0; net.layers[0].weight().len()],
            h: hidden.iter().map(|l| vec![0.0; na * capacity * l.outputs()]).collect(),
            dh: hidden.iter().map(|l| vec![0.0; na * capacity * l.outputs()]).collect(),
        }
    }
}

/// `Q(s_b, x_b)` into `q` (`[rows, K]`); given `taken`, only pass `taken[b]` of sample b and
/// `q[b·K + taken[b]]` (the others are left as they are) when the network has one hidden layer
/// (every pass otherwise). The activations of a pass not made are zero, so that the backward
/// pass reads no stale values; it must then be given a zero `∂L/∂Q` there.
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward(
    kern: &Kernel,
    net: &Mlp,
    ns: usize,
    offsets: &[usize],
    s: &[f32],
    x: &[f32],
    taken: Option<&[usize]>,
    rows: usize,
    w: &mut MultiPassWork,
    q: &mut [f32],
) {
    let (na, np) = (net.outputs(), offsets[offsets.len() - 1]);
    let first = &net.layers[0];
    let h1 = first.outputs();
    let wt = first.weight_t();
    let act = net.activation;
    let last = net.layers.len() - 1;
    let output = &net.layers[last];
    w.rows = rows;
    w.s[..rows * ns].copy_from_slice(&s[..rows * ns]);
    w.x[..rows * np].copy_from_slice(&x[..rows * np]);
    let taken = taken.filter(|_| last == 1);
    w.every_pass = taken.is_none();
    if let Some(t) = taken {
        assert!(t.len() >= rows && t[..rows].iter().all(|&k| k < na), "a taken action out of range");
        w.taken[..rows].copy_from_slice(&t[..rows]);
    }
    let MultiPassWork { base, h, every_pass, taken, .. } = w;
    let made = |k: usize, b: usize| *every_pass || taken[b] == k;
    kern.run(
        #[inline(always)]
        || {
            let base = &mut base[..rows * h1];
            let l = Chains::rows(rows, ns, h1);
            fma_chains(kern, &l, Start::Row(first.bias()), s, wt, base);
            for k in 0..na {
                let (lo, hi) = (offsets[k], offsets[k + 1]);
                let wk = output.weight_row(k);
                for b in 0..rows {
                    let r = k * rows + b;
                    let h_r = &mut h[0][r * h1..(r + 1) * h1];
                    if !made(k, b) {
                        h_r.fill(0.0);
                        continue;
                    }
                    let base_b = &base[b * h1..(b + 1) * h1];
                    fma_chain_from(base_b, &x[b * np + lo..], &wt[(ns + lo) * h1..], h1, hi - lo, h_r, |v| {
                        act.apply(v)
                    });
                    if last == 1 {
                        q[b * na + k] = dot(h_r, wk) + output.bias()[k];
                    }
                }
            }
        },
    );
    if last == 1 {
        return;
    }
    let total = na * rows;
    for l in 1..last {
        let layer = &net.layers[l];
        let (before, after) = h.split_at_mut(l);
        let out = &mut after[0][..total * layer.outputs()];
        layer.forward(kern, &before[l - 1], total, out);
        kern.run(
            #[inline(always)]
            || act.apply(out),
        );
    }
    let hl = output.inputs();
    let top = &h[last - 1];
    kern.run(
        #[inline(always)]
        || {
            for k in 0..na {
                let wk = output.weight_row(k);
                for b in 0..rows {
                    let r = k * rows + b;
                    q[b * na + k] = dot(&top[r * hl..(r + 1) * hl], wk) + output.bias()[k];
                }
            }
        },
    );
}

/// The backward pass of the last [`forward`] given `dq = ∂L/∂Q` (`[rows, K]`): the weight
/// gradients into `grad` and `∂L/∂x` into `dx` (`[rows, P]`), each when given.
#[allow(clippy::too_many_arguments)]
pub(crate) fn backward(
    kern: &Kernel,
    net: &Mlp,
    ns: usize,
    offsets: &[usize],
    w: &mut MultiPassWork,
    dq: &[f32],
    mut grad: Option<&mut MlpGrad>,
    dx: Option<&mut [f32]>,
) {
    let rows = w.rows;
    let (na, np) = (net.outputs(), offsets[offsets.len() - 1]);
    let total = na * rows;
    let last = net.layers.len() - 1;
    let output = &net.layers[last];
    let hl = output.inputs();
    let act = net.activation;
    let MultiPassWork { s, x, h, dh, dsum, grad_t, every_pass, taken, .. } = w;
    let made = |k: usize, b: usize| *every_pass || taken[b] == k;
    kern.run(
        #[inline(always)]
        || {
            for k in 0..na {
                let wk = output.weight_row(k);
                for b in 0..rows {
                    let r = k * rows + b;
                    let d = dq[b * na + k];
                    let out = &mut dh[last - 1][r * hl..(r + 1) * hl];
                    if !made(k, b) {
                        assert!(d == 0.0, "a gradient on the output of a pass not made");
                        out.fill(0.0);
                        continue;
                    }
                    for (o, &wi) in out.iter_mut().zip(wk) {
                        *o = d * wi;
                    }
                    act.backward(&h[last - 1][r * hl..(r + 1) * hl], out);
                }
            }
            if let Some(g) = grad.as_deref_mut() {
                let g = &mut g.layers[last];
                g.w.fill(0.0);
                g.b.fill(0.0);
                for k in 0..na {
                    fma_chain(&dq[k..], na, &h[last - 1][k * rows * hl..], hl, rows, &mut g.w[k * hl..(k + 1) * hl]);
                    g.b[k] = dq[k..].iter().step_by(na).take(rows).fold(0.0, |acc, &d| acc + d);
                }
            }
        },
    );
    for l in (1..last).rev() {
        let layer = &net.layers[l];
        let g = grad.as_deref_mut().map(|g| &mut g.layers[l]);
        let (lower, upper) = dh.split_at_mut(l);
        let dy = &upper[0][..total * layer.outputs()];
        let dxl = &mut lower[l - 1][..total * layer.inputs()];
        layer.backward(kern, &h[l - 1], dy, total, g, Some(&mut *dxl));
        let y = &h[l - 1][..total * layer.inputs()];
        kern.run(
            #[inline(always)]
            || act.backward(y, dxl),
        );
    }
    let first = &net.layers[0];
    let h1 = first.outputs();
    let dpre = &dh[0][..total * h1];
    if let Some(g) = grad {
        let g = &mut g.layers[0];
        let n_in = first.inputs();
        kern.run(
            #[inline(always)]
            || {
                let dsum = &mut dsum[..rows * h1];
                dsum.copy_from_slice(&dpre[..rows * h1]);
                for k in 1..na {
                    for (d, &e) in dsum.iter_mut().zip(&dpre[k * rows * h1..(k + 1) * rows * h1]) {
                        *d += e;
                    }
                }
                g.b.fill(0.0);
                for row in dsum.chunks_exact(h1) {
                    for (gb, &d) in g.b.iter_mut().zip(row) {
                        *gb += d;
                    }
                }
                grad_t[ns * h1..].fill(0.0);
                let l = Chains::columns(ns, rows, ns, h1);
                fma_chains(kern, &l, Start::Zero, s, dsum, grad_t);
                for k in 0..na {
                    for j in offsets[k]..offsets[k + 1] {
                        let i = ns + j;
                        fma_chain(&x[j..], np, &dpre[k * rows * h1..], h1, rows, &mut grad_t[i * h1..(i + 1) * h1]);
                    }
                }
                for o in 0..h1 {
                    for i in 0..n_in {
                        g.w[o * n_in + i] = grad_t[i * h1 + o];
                    }
                }
            },
        );
    }
    if let Some(dx) = dx {
        let n_in = first.inputs();
        kern.run(
            #[inline(always)]
            || {
                for k in 0..na {
                    let (lo, hi) = (offsets[k], offsets[k + 1]);
                    let d = &dpre[k * rows * h1..(k + 1) * rows * h1];
                    for j in lo..hi {
                        let column = first.weight_column(ns + j);
                        if is_wide(n_in) {
                            serial_dots(d, h1, column, h1, rows, &mut dx[j..], np);
                        } else {
                            for b in 0..rows {
                                dx[b * np + j] = dot(&d[b * h1..(b + 1) * h1], column);
                            }
                        }
                    }
                }
            },
        );
    }
}

//! A dense layer `y = x·Wᵀ + b` over a batch of rows, with its backward pass.

use serde::{Deserialize, Serialize};

use crate::error::ShapeError;
use crate::kernel::Kernel;
use crate::ops::{Chains, Start, dot, fma_chains};

/// The side of the square blocks in which [`Linear`] transposes its weights.
const SYNC_BLOCK: usize = 16;

/// The shape rule of every product: a result row at least [`WIDE`] wide is computed as fused
/// multiply-add chains in order over the summed index ([`crate::ops::fma_chain`], several rows
/// at once by [`fma_chains`]); a narrower one element by element as 32-lane [`dot`]s. So `y = x·Wᵀ + b` is `b_o + Σ_i x_i·W_{o,i}` in input order
/// when `out ≥ WIDE`, else `dot(x, W_o) + b_o`; `∂L/∂x` likewise by `in`; and every weight
/// gradient is a chain over the rows in order. The choice depends on the shape alone.
pub fn is_wide(width: usize) -> bool {
    width >= WIDE
}

/// The width from which a result row counts as wide.
pub const WIDE: usize = 32;

/// A dense layer with `W ∈ R^{out×in}` (row-major, PyTorch's layout) and `b ∈ R^out`.
///
/// The layer keeps a transposed copy of `W` for its forward pass; every change of the weights
/// goes through methods that keep it in step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LinearParts", into = "LinearParts")]
pub struct Linear {
    inputs: usize,
    outputs: usize,
    w: Vec<f32>,
    b: Vec<f32>,
    wt: Vec<f32>,
}

/// The serialised form of a [`Linear`]: its shape and parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LinearParts {
    /// Input width.
    pub inputs: usize,
    /// Output width.
    pub outputs: usize,
    /// `W`, `[out, in]` row-major.
    pub weight: Vec<f32>,
    /// `b`, `[out]`.
    pub bias: Vec<f32>,
}

impl TryFrom<LinearParts> for Linear {
    type Error = ShapeError;
    fn try_from(p: LinearParts) -> Result<Linear, ShapeError> {
        Linear::from_parts(p.inputs, p.outputs, p.weight, p.bias)
    }
}

impl From<Linear> for LinearParts {
    fn from(l: Linear) -> LinearParts {
        LinearParts { inputs: l.inputs, outputs: l.outputs, weight: l.w, bias: l.b }
    }
}

/// The gradient of a [`Linear`]'s loss with respect to its parameters (same shapes).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearGrad {
    /// `∂L/∂W`, `[out, in]`.
    pub w: Vec<f32>,
    /// `∂L/∂b`, `[out]`.
    pub b: Vec<f32>,
    scratch: Vec<f32>,
}

impl LinearGrad {
    /// Zero gradients for `layer`'s shape.
    pub fn for_layer(layer: &Linear) -> LinearGrad {
        LinearGrad { w: vec![0.0; layer.w.len()], b: vec![0.0; layer.b.len()], scratch: vec![0.0; layer.w.len()] }
    }

    /// `Σ g²` over both tensors, in f64.
    pub fn sum_of_squares(&self) -> [f64; 2] {
        [sum_sq(&self.w), sum_sq(&self.b)]
    }

    /// Multiplies both tensors by `c` (nothing to do when `c` is 1: `x·1 = x`).
    pub fn scale(&mut self, c: f32) {
        if c != 1.0 {
            for t in [&mut self.w, &mut self.b] {
                t.iter_mut().for_each(|g| *g *= c);
            }
        }
    }
}

fn sum_sq(v: &[f32]) -> f64 {
    v.iter().map(|&g| f64::from(g) * f64::from(g)).sum()
}

impl Linear {
    /// A layer of zeros.
    pub fn zeros(inputs: usize, outputs: usize) -> Linear {
        Linear {
            inputs,
            outputs,
            w: vec![0.0; inputs * outputs],
            b: vec![0.0; outputs],
            wt: vec![0.0; inputs * outputs],
        }
    }

    /// A layer with the given parameters (`weight` `[out, in]` row-major).
    pub fn from_parts(inputs: usize, outputs: usize, weight: Vec<f32>, bias: Vec<f32>) -> Result<Linear, ShapeError> {
        if weight.len() != inputs * outputs {
            return Err(ShapeError { what: "weight", expected: inputs * outputs, got: weight.len() });
        }
        if bias.len() != outputs {
            return Err(ShapeError { what: "bias", expected: outputs, got: bias.len() });
        }
        let mut layer = Linear { inputs, outputs, w: weight, b: bias, wt: vec![0.0; inputs * outputs] };
        layer.sync();
        Ok(layer)
    }

    /// Input width.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// Output width.
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// `W`, `[out, in]` row-major.
    pub fn weight(&self) -> &[f32] {
        &self.w
    }

    /// `b`.
    pub fn bias(&self) -> &[f32] {
        &self.b
    }

    /// Row `o` of `W` (the weights into output `o`).
    pub fn weight_row(&self, o: usize) -> &[f32] {
        &self.w[o * self.inputs..(o + 1) * self.inputs]
    }

    /// Column `i` of `W` as a contiguous slice (the weights out of input `i`).
    pub fn weight_column(&self, i: usize) -> &[f32] {
        &self.wt[i * self.outputs..(i + 1) * self.outputs]
    }

    /// `Wᵀ`, `[in, out]` row-major: row `i` holds the weights out of input `i`.
    pub fn weight_t(&self) -> &[f32] {
        &self.wt
    }

    /// Changes the parameters through `f(W, b)` and keeps the transposed copy in step.
    pub fn modify(&mut self, f: impl FnOnce(&mut [f32], &mut [f32])) {
        f(&mut self.w, &mut self.b);
        self.sync();
    }

    /// `θ ← f(θ, θ_other)` for every parameter, `other` of the same shape (a soft target
    /// update). Element-wise, so the transposed copy is updated the same way rather than
    /// transposed again. Panics if the shapes differ.
    pub fn blend(&mut self, other: &Linear, f: impl Fn(f32, f32) -> f32) {
        assert_eq!((self.inputs, self.outputs), (other.inputs, other.outputs), "blend of different shapes");
        for (mine, theirs) in [(&mut self.w, &other.w), (&mut self.b, &other.b), (&mut self.wt, &other.wt)] {
            for (x, &y) in mine.iter_mut().zip(theirs) {
                *x = f(*x, y);
            }
        }
    }

    /// `Wᵀ ← W`, in square blocks of [`SYNC_BLOCK`] so that the strided side touches few cache
    /// lines at a time (an element-by-element transpose of a 256 × 128 layer was most of an Adam
    /// step).
    fn sync(&mut self) {
        let (n_in, n_out) = (self.inputs, self.outputs);
        for o0 in (0..n_out).step_by(SYNC_BLOCK) {
            for i0 in (0..n_in).step_by(SYNC_BLOCK) {
                for o in o0..(o0 + SYNC_BLOCK).min(n_out) {
                    for i in i0..(i0 + SYNC_BLOCK).min(n_in) {
                        self.wt[i * n_out + o] = self.w[o * n_in + i];
                    }
                }
            }
        }
    }

    /// `y = x·Wᵀ + b` for `rows` rows of `x` (`[rows, in]`) into `y` (`[rows, out]`).
    pub fn forward(&self, k: &Kernel, x: &[f32], rows: usize, y: &mut [f32]) {
        let (n_in, n_out) = (self.inputs, self.outputs);
        let (x, y) = (&x[..rows * n_in], &mut y[..rows * n_out]);
        k.run(
            #[inline(always)]
            || {
                if is_wide(n_out) {
                    let l = Chains::rows(rows, n_in, n_out);
                    fma_chains(k, &l, Start::Row(&self.b), x, &self.wt, y);
                } else {
                    for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
                        for (o, yo) in yr.iter_mut().enumerate() {
                            *yo = dot(xr, self.weight_row(o)) + self.b[o];
                        }
                    }
                }
            },
        );
    }

    /// The backward pass of [`Linear::forward`] for `rows` rows: given the input `x` and
    /// `dy = ∂L/∂y`, writes `∂L/∂W` and `∂L/∂b` into `grad` (each element summed over the rows
    /// in order) and `∂L/∂x` into `dx`, each when given.
    pub fn backward(
        &self,
        k: &Kernel,
        x: &[f32],
        dy: &[f32],
        rows: usize,
        grad: Option<&mut LinearGrad>,
        dx: Option<&mut [f32]>,
    ) {
        let (n_in, n_out) = (self.inputs, self.outputs);
        let (x, dy) = (&x[..rows * n_in], &dy[..rows * n_out]);
        k.run(
            #[inline(always)]
            || {
                if let Some(g) = grad {
                    g.b.fill(0.0);
                    for dyr in dy.chunks_exact(n_out) {
                        for (gb, &d) in g.b.iter_mut().zip(dyr) {
                            *gb += d;
                        }
                    }
                    if n_in >= n_out {
                        let l = Chains::columns(n_out, rows, n_out, n_in);
                        fma_chains(k, &l, Start::Zero, dy, x, &mut g.w);
                    } else {
                        let l = Chains::columns(n_in, rows, n_in, n_out);
                        fma_chains(k, &l, Start::Zero, x, dy, &mut g.scratch);
                        for o in 0..n_out {
                            for i in 0..n_in {
                                g.w[o * n_in + i] = g.scratch[i * n_out + o];
                            }
                        }
                    }
                }
                if let Some(dx) = dx {
                    let dx = &mut dx[..rows * n_in];
                    if is_wide(n_in) {
                        let l = Chains::rows(rows, n_out, n_in);
                        fma_chains(k, &l, Start::Zero, dy, &self.w, dx);
                    } else {
                        for (dxr, dyr) in dx.chunks_exact_mut(n_in).zip(dy.chunks_exact(n_out)) {
                            for (i, dxi) in dxr.iter_mut().enumerate() {
                                *dxi = dot(dyr, self.weight_column(i));
                            }
                        }
                    }
                }
            },
        );
    }
}

//! A multi-layer perceptron: dense layers with an activation after every hidden one.

use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::kernel::Kernel;
use crate::linear::{Linear, LinearGrad};

/// Dense layers `in → h_1 → … → h_L → out`, the activation after each hidden layer and none
/// after the last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    /// The layers, input side first.
    pub layers: Vec<Linear>,
    /// The hidden activation.
    pub activation: Activation,
}

/// The activations of one forward pass, kept for the backward pass, and its work buffers;
/// sized once for at most `capacity` rows.
#[derive(Debug, Clone)]
pub struct MlpCache {
    capacity: usize,
    rows: usize,
    /// `values[0]` the input, `values[l + 1]` the output of layer `l` (activated if hidden).
    values: Vec<Vec<f32>>,
    /// `∂L/∂values[l]`.
    deltas: Vec<Vec<f32>>,
}

/// The gradients of every layer of an [`Mlp`].
#[derive(Debug, Clone, PartialEq)]
pub struct MlpGrad {
    /// One per layer.
    pub layers: Vec<LinearGrad>,
}

impl MlpGrad {
    /// Zero gradients for `mlp`.
    pub fn for_mlp(mlp: &Mlp) -> MlpGrad {
        MlpGrad { layers: mlp.layers.iter().map(LinearGrad::for_layer).collect() }
    }
}

impl Mlp {
    /// Zero layers of the given widths (`widths[0]` the input, the last the output).
    pub fn zeros(widths: &[usize], activation: Activation) -> Mlp {
        Mlp { layers: widths.windows(2).map(|w| Linear::zeros(w[0], w[1])).collect(), activation }
    }

    /// Input width.
    pub fn inputs(&self) -> usize {
        self.layers[0].inputs()
    }

    /// Output width.
    pub fn outputs(&self) -> usize {
        self.layers[self.layers.len() - 1].outputs()
    }

    /// The number of parameters.
    pub fn num_params(&self) -> usize {
        self.layers.iter().map(|l| l.weight().len() + l.bias().len()).sum()
    }

    /// A cache for forward passes of at most `capacity` rows.
    pub fn cache(&self, capacity: usize) -> MlpCache {
        let mut widths = vec![self.inputs()];
        widths.extend(self.layers.iter().map(Linear::outputs));
        MlpCache {
            capacity,
            rows: 0,
            values: widths.iter().map(|&w| vec![0.0; w * capacity]).collect(),
            deltas: widths.iter().map(|&w| vec![0.0; w * capacity]).collect(),
        }
    }

    /// The forward pass of `rows` rows of `x` (`[rows, in]`); returns the outputs `[rows, out]`
    /// (held by the cache). Panics if `rows` exceeds the cache's capacity.
    pub fn forward<'c>(&self, k: &Kernel, x: &[f32], rows: usize, cache: &'c mut MlpCache) -> &'c [f32] {
        assert!(rows <= cache.capacity, "{rows} rows exceed the cache's {}", cache.capacity);
        cache.rows = rows;
        let n_in = self.inputs();
        cache.values[0][..rows * n_in].copy_from_slice(&x[..rows * n_in]);
        let last = self.layers.len() - 1;
        for (l, layer) in self.layers.iter().enumerate() {
            let (before, after) = cache.values.split_at_mut(l + 1);
            let y = &mut after[0][..rows * layer.outputs()];
            layer.forward(k, &before[l], rows, y);
            if l < last {
                let act = self.activation;
                k.run(
                    #[inline(always)]
                    || act.apply(y),
                );
            }
        }
        &cache.values[self.layers.len()][..rows * self.outputs()]
    }

    /// The backward pass of the cache's last forward pass, given `d_out = ∂L/∂output`
    /// (`[rows, out]`): the parameter gradients into `grad` and `∂L/∂input` into `d_input`, each
    /// when given.
    pub fn backward(
        &self,
        k: &Kernel,
        cache: &mut MlpCache,
        d_out: &[f32],
        mut grad: Option<&mut MlpGrad>,
        d_input: Option<&mut [f32]>,
    ) {
        let rows = cache.rows;
        let n = self.layers.len();
        cache.deltas[n][..rows * self.outputs()].copy_from_slice(&d_out[..rows * self.outputs()]);
        for l in (0..n).rev() {
            let layer = &self.layers[l];
            let g = grad.as_deref_mut().map(|g| &mut g.layers[l]);
            let (lower, upper) = cache.deltas.split_at_mut(l + 1);
            let dy = &upper[0][..rows * layer.outputs()];
            if l == 0 {
                layer.backward(k, &cache.values[0], dy, rows, g, None);
            } else {
                let dx = &mut lower[l][..rows * layer.inputs()];
                layer.backward(k, &cache.values[l], dy, rows, g, Some(&mut *dx));
                let act = self.activation;
                let y = &cache.values[l][..rows * layer.inputs()];
                k.run(
                    #[inline(always)]
                    || act.backward(y, dx),
                );
            }
        }
        if let Some(d_input) = d_input {
            let first = &self.layers[0];
            let dy = &cache.deltas[1][..rows * first.outputs()];
            first.backward(k, &cache.values[0], dy, rows, None, Some(d_input));
        }
    }
}

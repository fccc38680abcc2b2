//! Initial weights, drawn from the caller's seeded generator.

use rand::Rng;
use rand_distr::{Distribution, Normal, Uniform};
use serde::{Deserialize, Serialize};

use crate::linear::Linear;

/// How a layer's weights start; biases always start at zero (as every reference script sets
/// them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Init {
    /// PyTorch's `kaiming_normal_` (fan-in, gain √2): `W ~ N(0, 2/fan_in)`.
    KaimingNormal,
    /// PyTorch's default `Linear` weight init: `W ~ U(−1/√fan_in, 1/√fan_in)`.
    TorchDefault,
    /// `W ~ N(0, std²)`.
    Normal {
        /// The standard deviation.
        std: f64,
    },
    /// `W = 0`.
    Zeros,
}

impl Init {
    /// Sets `layer`'s weights by this rule (row-major draws, one per weight, in f64 rounded to
    /// f32) and its bias to zero.
    pub fn apply<R: Rng + ?Sized>(self, layer: &mut Linear, rng: &mut R) {
        let fan_in = layer.inputs() as f64;
        layer.modify(|w, b| {
            b.fill(0.0);
            match self {
                Init::KaimingNormal => fill_normal(w, (2.0 / fan_in).sqrt(), rng),
                Init::Normal { std } => fill_normal(w, std, rng),
                Init::TorchDefault => {
                    let bound = 1.0 / fan_in.sqrt();
                    let u = Uniform::new(-bound, bound).expect("a finite, non-empty range");
                    w.iter_mut().for_each(|x| *x = u.sample(rng) as f32);
                }
                Init::Zeros => w.fill(0.0),
            }
        });
    }
}

fn fill_normal<R: Rng + ?Sized>(w: &mut [f32], std: f64, rng: &mut R) {
    if std == 0.0 {
        w.fill(0.0);
        return;
    }
    let n = Normal::new(0.0, std).expect("a finite, positive standard deviation");
    w.iter_mut().for_each(|x| *x = n.sample(rng) as f32);
}

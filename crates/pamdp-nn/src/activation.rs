//! Hidden-layer activations, forward in place and backward from the activated values.

use serde::{Deserialize, Serialize};

/// The activation after every hidden layer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Activation {
    /// `max(x, 0)`.
    Relu,
    /// `x` for `x > 0`, else `slope·x` (PyTorch's default slope is 0.01).
    LeakyRelu {
        /// The negative slope.
        slope: f32,
    },
}

impl Activation {
    /// Leaky ReLU with PyTorch's default slope 0.01.
    pub const LEAKY_RELU: Activation = Activation::LeakyRelu { slope: 0.01 };

    /// Applies the activation to every element of `v`.
    #[inline(always)]
    pub fn apply(self, v: &mut [f32]) {
        match self {
            Activation::Relu => v.iter_mut().for_each(|x| *x = select(*x > 0.0, *x, 0.0)),
            Activation::LeakyRelu { slope } => v.iter_mut().for_each(|x| *x = select(*x > 0.0, *x, *x * slope)),
        }
    }

    /// Turns `d = ∂L/∂y` into `∂L/∂x` in place, given the activated values `y` (`y > 0` exactly
    /// where `x > 0`, both activations having a positive slope).
    #[inline(always)]
    pub fn backward(self, y: &[f32], d: &mut [f32]) {
        match self {
            Activation::Relu => d.iter_mut().zip(y).for_each(|(d, &y)| *d = select(y > 0.0, *d, 0.0)),
            Activation::LeakyRelu { slope } => {
                d.iter_mut().zip(y).for_each(|(d, &y)| *d = select(y > 0.0, *d, *d * slope))
            }
        }
    }
}

/// `if c { a } else { b }` as a bit mask, not a branch or a conditional store, so that the loops
/// over it vectorise to a compare and two logical operations (a branch made one such update
/// several times slower).
#[inline(always)]
fn select(c: bool, a: f32, b: f32) -> f32 {
    let mask = u32::from(c).wrapping_neg();
    f32::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

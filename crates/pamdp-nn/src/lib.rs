//! Small dense f32 networks with explicit backward passes, for the neural parameterized-action
//! baselines.
//!
//! * [`Linear`] and [`Mlp`]: batch-major dense layers (`[rows, features]`, weights in PyTorch's
//!   `[out, in]` layout) with forward passes that keep their activations in an [`MlpCache`] and
//!   backward passes giving parameter and input gradients.
//! * [`Adam`], [`clip_grad_norm`], [`soft_update`]: PyTorch's optimiser, clipping and target
//!   updates with the float32 arithmetic that reproduces its bits.
//! * [`Init`]: PyTorch's initialisers, drawn from the caller's generator.
//! * [`Kernel`]: the explicit instruction path. Every product accumulates in an order fixed by
//!   the shapes, with fused multiply-adds, so results are bit-identical on every CPU and path.
//!
//! Buffers are sized once: forward and backward passes, clipping, Adam steps and soft updates
//! allocate nothing.

pub mod activation;
pub mod error;
pub mod init;
pub mod kernel;
pub mod linear;
pub mod mlp;
pub mod ops;
pub mod optim;

pub use activation::Activation;
pub use error::ShapeError;
pub use init::Init;
pub use kernel::{Kernel, KernelError, KernelPath};
pub use linear::{Linear, LinearGrad, LinearParts};
pub use mlp::{Mlp, MlpCache, MlpGrad};
pub use optim::{Adam, AdamConfig, clip_grad_norm, soft_update, soft_update_mlp};

//! Errors of the deep agents.

use thiserror::Error;

/// Why a deep learner cannot be built, restored or updated.
#[derive(Debug, Error)]
pub enum DeepError {
    /// The kernel path asked for (`PAMDP_KERNEL`) is unknown or not runnable here.
    #[error(transparent)]
    Kernel(#[from] pamdp_nn::KernelError),
    /// The replay memory could not be made.
    #[error(transparent)]
    Replay(#[from] crate::replay::ReplayError),
    /// The exploration state does not fit.
    #[error(transparent)]
    Explore(#[from] crate::explore::ExploreError),
    /// The environment's spaces cannot be learned by these agents.
    #[error("the deep agents cannot learn this environment: {0}")]
    UnsupportedEnv(String),
    /// A saved state does not belong to the preset.
    #[error("the saved state does not fit the preset: {0}")]
    StateMismatch(String),
    /// An update's loss was not finite (the networks diverged).
    #[error("the TD loss is not finite ({0})")]
    NonFiniteLoss(f32),
}

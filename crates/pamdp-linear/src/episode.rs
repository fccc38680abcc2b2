//! What one training episode gives back, and how it can fail.

use pamdp_core::{EnvError, LearnError};

/// A training episode as it was played.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Played {
    /// The undiscounted return.
    pub ret: f64,
    /// The number of decisions.
    pub decisions: u32,
    /// The number of simulator frames.
    pub frames: u64,
    /// Whether it ended in the task's success.
    pub success: bool,
}

/// Why an episode (or the update that follows it) failed.
#[derive(Debug)]
pub(crate) enum EpisodeError {
    /// The environment refused a step.
    Env(EnvError),
    /// An update failed; the learned state was left unchanged.
    Update {
        /// Which update.
        what: &'static str,
        /// Which check failed.
        cause: Box<dyn std::error::Error + Send + Sync>,
    },
}

impl EpisodeError {
    /// A failed update named `what`.
    pub(crate) fn update(what: &'static str) -> impl FnOnce(Box<dyn std::error::Error + Send + Sync>) -> Self {
        move |cause| EpisodeError::Update { what, cause }
    }

    /// The learner's error for training episode `episode`.
    pub(crate) fn at(self, episode: u64) -> LearnError {
        match self {
            EpisodeError::Env(cause) => LearnError::Env { episode, cause },
            EpisodeError::Update { what, cause } => LearnError::Update { episode, what, cause },
        }
    }
}

impl From<EnvError> for EpisodeError {
    fn from(cause: EnvError) -> Self {
        EpisodeError::Env(cause)
    }
}

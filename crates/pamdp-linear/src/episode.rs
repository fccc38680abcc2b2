//! How a training episode (or the update that follows it) can fail.

use pamdp_core::{EnvError, LearnError};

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
    /// The update named `what` failed the check `cause`.
    pub(crate) fn update(what: &'static str, cause: impl std::error::Error + Send + Sync + 'static) -> Self {
        EpisodeError::Update { what, cause: Box::new(cause) }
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

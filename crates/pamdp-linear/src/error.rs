//! The errors of the learners: invalid parameters (caught once, by validation) and trouble
//! during a run (an environment error, a non-finite number).

use pamdp_core::EnvError;

/// A hyper-parameter or a learner definition that cannot be used, naming the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{field}`: {message}")]
pub struct ParamError {
    /// The field's path, e.g. `sarsa.lambda`.
    pub field: String,
    /// What is wrong with its value.
    pub message: String,
}

impl ParamError {
    /// An error for `field` with the explanation `message`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }
}

/// Why a training run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum LearnError {
    /// The learner's parameters are invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The environment refused a step.
    #[error("environment error in training episode {episode}: {cause}")]
    Env {
        /// The 0-based index of the training episode.
        episode: u64,
        /// The environment's error.
        cause: EnvError,
    },
    /// A quantity became NaN or infinite; the run cannot go on meaningfully.
    #[error("non-finite {what} in training episode {episode}")]
    NonFinite {
        /// The 0-based index of the training episode.
        episode: u64,
        /// Which quantity, e.g. `TD error` or `eNAC natural gradient`.
        what: &'static str,
    },
    /// eNAC's least-squares solve failed.
    #[error("eNAC least squares failed after training episode {episode}: {message}")]
    LeastSquares {
        /// The 0-based index of the batch's last training episode.
        episode: u64,
        /// What went wrong.
        message: String,
    },
    /// The observation does not fit the learner's features.
    #[error("observation of length {got} is too short for the features (need {need})")]
    ObservationLength {
        /// The observation's length.
        got: usize,
        /// The length the features read.
        need: usize,
    },
}

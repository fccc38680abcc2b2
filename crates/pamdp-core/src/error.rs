//! Typed errors of the core vocabulary.
//!
//! Every misuse of a space or an environment is reported as one of these values, never as a
//! panic; an environment that returns an error has left its state unchanged unless the error
//! says otherwise ([`NoiseError`]).

use thiserror::Error;

/// A space that cannot be built (returned by [`crate::BoxSpace::new`] and
/// [`crate::ParamActionSpace::new`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpaceError {
    /// `low` and `high` have different lengths.
    #[error("box bounds have different lengths: low has {low}, high has {high}")]
    LengthMismatch {
        /// Length of `low`.
        low: usize,
        /// Length of `high`.
        high: usize,
    },
    /// A bound is NaN, or `low[i] > high[i]`.
    #[error("box bound {index} is invalid: low = {low}, high = {high} (need low <= high, no NaN)")]
    InvalidBound {
        /// The dimension.
        index: usize,
        /// Its lower bound.
        low: f64,
        /// Its upper bound.
        high: f64,
    },
    /// The box has an infinite bound in dimension `index`, so it cannot be sampled uniformly.
    #[error("the box is unbounded in dimension {index}, so it cannot be sampled uniformly")]
    Unbounded {
        /// The unbounded dimension.
        index: usize,
    },
    /// An action's parameter box has an infinite bound, so it cannot be sampled uniformly.
    #[error("the parameter box of action {action} ({name}) is unbounded in dimension {index}")]
    UnboundedParams {
        /// The action index.
        action: usize,
        /// The action's name.
        name: String,
        /// The unbounded dimension.
        index: usize,
    },
    /// A parameterized action space needs at least one discrete action.
    #[error("a parameterized action space needs at least one action")]
    NoActions,
    /// A vector given to a box operation has the wrong length.
    #[error("vector has length {got}, but the box has dimension {expected}")]
    WrongLength {
        /// The box dimension.
        expected: usize,
        /// The vector's length.
        got: usize,
    },
}

/// A parameterized action `(a, x)` that does not fit its action space.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ActionError {
    /// The discrete action index is not one of the space's actions.
    #[error("{}", unknown_action(index, *count))]
    UnknownAction {
        /// The index that was given.
        index: usize,
        /// The number of actions of the space.
        count: usize,
    },
    /// The parameter vector's length is not the chosen action's parameter dimension.
    #[error("action {index} ({name}) takes {expected} parameter(s), but {got} were given")]
    WrongParamCount {
        /// The action index.
        index: usize,
        /// The action's name.
        name: String,
        /// The action's parameter dimension.
        expected: usize,
        /// The number of parameters given.
        got: usize,
    },
    /// A parameter is NaN or infinite.
    #[error("parameter {param} of action {index} ({name}) is {value}: parameters must be finite")]
    NonFiniteParam {
        /// The action index.
        index: usize,
        /// The action's name.
        name: String,
        /// The position of the parameter in the action's vector.
        param: usize,
        /// The offending value.
        value: f64,
    },
    /// A parameter is beyond the environment's limit ([`crate::ParamActionSpace::param_limit`]).
    #[error("parameter {param} of action {index} ({name}) is {value:e}, beyond this environment's limit of ±{limit:e}")]
    ParamTooLarge {
        /// The action index.
        index: usize,
        /// The action's name.
        name: String,
        /// The position of the parameter in the action's vector.
        param: usize,
        /// The offending value.
        value: f64,
        /// The limit.
        limit: f64,
    },
}

/// The message of an action index that is not one of a space's `count` actions: also for
/// indices from outside Rust that are not even a `usize` (a negative Python integer).
pub fn unknown_action(index: &dyn std::fmt::Display, count: usize) -> String {
    format!(
        "unknown action index {index}: the action space has {count} actions (indices 0 to {})",
        count.saturating_sub(1)
    )
}

/// A recorded noise stream that does not match what the simulator asked for.
///
/// Raised at the end of the step in which it happened; the state of that step is not the
/// recorded one, so the environment ends the episode (it needs a reset).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum NoiseError {
    /// The simulator asked for more draws than were recorded for the step.
    #[error("replay noise ran dry in step {step}: the simulator asked for {requested} draws, {recorded} were recorded")]
    Exhausted {
        /// The step (0-based, counted since the replay source was built).
        step: usize,
        /// Draws the simulator asked for in this step.
        requested: usize,
        /// Draws recorded for this step.
        recorded: usize,
    },
    /// The step ended with recorded draws left unused.
    #[error(
        "replay noise has draws left over at the end of step {step}: {used} of {recorded} recorded draws were used"
    )]
    LeftOver {
        /// The step (0-based, counted since the replay source was built).
        step: usize,
        /// Draws the simulator used.
        used: usize,
        /// Draws recorded for this step.
        recorded: usize,
    },
}

/// An environment operation that could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EnvError {
    /// The action does not fit the environment's action space.
    #[error(transparent)]
    Action(#[from] ActionError),
    /// `step` was called before the first `reset`, or after the episode ended.
    #[error("no episode is running (it ended, or was never started): call reset before step")]
    NeedsReset,
    /// A raw state given to `reset_to` has the wrong number of values.
    #[error("a raw {domain} state has {expected} values, but {got} were given")]
    StateLength {
        /// The domain's name.
        domain: &'static str,
        /// The raw state dimension.
        expected: usize,
        /// The number of values given.
        got: usize,
    },
    /// A raw state value given to `reset_to` is not acceptable.
    #[error("invalid {domain} state: {field} = {value:?} ({reason})")]
    InvalidState {
        /// The domain's name.
        domain: &'static str,
        /// The name of the state variable.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// The noise source did not match the simulator's draws (replay only).
    #[error(transparent)]
    Noise(#[from] NoiseError),
    /// An environment outside the project (a Python one) failed; its own error is kept by the
    /// caller that drives it.
    #[error("the {env} environment failed")]
    External {
        /// The environment's name.
        env: &'static str,
    },
    /// A random stream was to be restored, but the environment's randomness is not a generator.
    #[error("the {env} environment does not draw from a generator, so its random stream cannot be restored")]
    NoiseNotRestorable {
        /// The environment's name.
        env: &'static str,
    },
}

/// A hyper-parameter, budget or definition that cannot be used, naming the field.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("invalid parameter `{field}`: {message}")]
pub struct ParamError {
    /// The field's path, e.g. `algorithm.sarsa.lambda`.
    pub field: String,
    /// What is wrong with its value.
    pub message: String,
}

impl ParamError {
    /// An error for `field` with the explanation `message`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: field.into(), message: message.into() }
    }

    /// The same error with `prefix.` put in front of its field.
    pub fn within(self, prefix: &str) -> Self {
        Self { field: format!("{prefix}.{}", self.field), message: self.message }
    }
}

/// An observation a policy cannot act on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ObservationError {
    /// Shorter than the part of the observation the policy reads.
    #[error("the observation has {got} values, but the policy reads {need}")]
    Length {
        /// The observation's length.
        got: usize,
        /// The number of leading values the policy reads.
        need: usize,
    },
    /// A value the policy reads is NaN or infinite.
    #[error("observation value {index} is {value}; observations must be finite")]
    NonFinite {
        /// The value's position.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// A policy or learner that does not fit an environment (other actions, parameter dimensions or
/// observations).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("the {env} environment does not fit the policy: {message}")]
pub struct EnvMismatch {
    /// The environment's name.
    pub env: &'static str,
    /// What differs.
    pub message: String,
}

/// Why training stopped with an error. A learner that returns one has kept its learned state
/// (weights, step sizes, schedule) as it was before the failing update.
#[derive(Debug, Error)]
pub enum LearnError {
    /// A hyper-parameter or the budget is invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The environment does not fit the learner.
    #[error(transparent)]
    Mismatch(#[from] EnvMismatch),
    /// The environment refused a step.
    #[error("environment error in training episode {episode}: {cause}")]
    Env {
        /// The 0-based index of the training episode in the run.
        episode: u64,
        /// The environment's error.
        cause: EnvError,
    },
    /// An update could not be carried out (a non-finite TD error, gradient or solution, a failed
    /// least-squares solve); the weights were left unchanged.
    #[error("training episode {episode}: the {what} failed")]
    Update {
        /// The 0-based index of the training episode in the run.
        episode: u64,
        /// Which update, e.g. `Sarsa(λ) update`.
        what: &'static str,
        /// Which check failed.
        #[source]
        cause: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// Why a greedy evaluation could not be completed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EvalError {
    /// The environment does not fit the policy.
    #[error(transparent)]
    Mismatch(#[from] EnvMismatch),
    /// The environment refused a step.
    #[error("environment error in evaluation episode {episode}: {cause}")]
    Env {
        /// The 0-based evaluation episode.
        episode: u64,
        /// The environment's error.
        cause: EnvError,
    },
    /// The environment produced an observation the policy cannot act on.
    #[error("evaluation episode {episode}: {cause}")]
    Observation {
        /// The 0-based evaluation episode.
        episode: u64,
        /// What is wrong with the observation.
        cause: ObservationError,
    },
}

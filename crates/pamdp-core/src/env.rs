//! The environment contract, in the spirit of Gymnasium's `Env`.

use crate::action::ParamAction;
use crate::error::EnvError;
use crate::noise::NoiseState;
use crate::space::{BoxSpace, ParamActionSpace};

/// What one [`Env::step`] (one agent decision) produced.
///
/// The slices borrow the environment's own buffers, so stepping allocates nothing; copy them
/// if they must outlive the next call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<'a> {
    /// The observation after the step.
    pub obs: &'a [f64],
    /// The reward of the step.
    pub reward: f64,
    /// The dynamics ended the episode (a goal, a catch, a fall, …, or a domain's own built-in
    /// timeout such as Goal's 100th decision).
    pub terminated: bool,
    /// A step limit imposed on top of the dynamics ended the episode (Gymnasium's `TimeLimit`).
    /// Set only when `terminated` is not: the two are never both true.
    pub truncated: bool,
    /// The number of simulator frames the step ran (0 for a step that simulates nothing).
    pub frames: u32,
    /// The parameters as the simulator executed them, after the variant's own handling of the
    /// given ones (clipping to the bounds, absolute value, or nothing).
    pub executed: &'a [f64],
}

impl Step<'_> {
    /// Whether the episode is over (terminated or truncated), so the next call must be `reset`.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// How a finished episode ended, in the words of the golden files (`goal`, `caught`, `gap1`, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// The outcome's name.
    pub label: &'static str,
    /// Whether it is the task's success (a goal scored, the end of the level reached).
    pub success: bool,
}

/// A parameterized-action environment.
///
/// The contract, checked for every domain by `testing::check_env`:
/// * `reset(Some(seed))` reseeds all of the environment's randomness, so equal seeds give
///   equal initial observations and, for equal actions, equal trajectories; `reset(None)`
///   continues the current random stream.
/// * `step` before the first reset or after the episode ended fails with
///   [`EnvError::NeedsReset`]; a malformed action fails with [`EnvError::Action`]. A failed
///   step leaves the environment unchanged.
/// * Observations of episodes started by `reset` lie inside [`Env::observation_space`].
/// * An episode lasts at most [`Env::max_episode_steps`] steps.
///
/// Two capabilities are optional (their defaults say "not supported"): recording every simulated
/// frame (for drawing episodes) and saving / restoring the random stream (for resuming training).
pub trait Env {
    /// The environment's name, e.g. `goal`.
    fn name(&self) -> &'static str;
    /// The space every observation of a reset-started episode lies in.
    fn observation_space(&self) -> &BoxSpace;
    /// The parameterized action space.
    fn action_space(&self) -> &ParamActionSpace;
    /// The most steps an episode can last, if there is a limit.
    fn max_episode_steps(&self) -> Option<u32>;
    /// Starts a new episode and returns its first observation; `Some(seed)` reseeds first.
    fn reset(&mut self, seed: Option<u64>) -> &[f64];
    /// Carries out one decision `(a, x)`.
    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError>;
    /// The current observation.
    fn observation(&self) -> &[f64];
    /// The complete raw simulator state (the golden files' `state` layout).
    fn state(&self) -> &[f64];
    /// How the episode ended, once it has ended (`None` while it runs or before a reset).
    fn outcome(&self) -> Option<Outcome>;

    /// Switches the recording of every simulated frame on or off; returns whether this
    /// environment records frames (the default: it does not).
    fn record_frames(&mut self, on: bool) -> bool {
        let _ = on;
        false
    }

    /// While recording: the raw state ([`Env::state`] layout) after every simulated frame of the
    /// last step, flattened. Empty otherwise.
    fn recorded_frames(&self) -> &[f64] {
        &[]
    }

    /// Where the environment's random stream stands, if it draws from a generator (live noise):
    /// what a saved training session records so that the stream continues exactly.
    fn noise_state(&self) -> Option<NoiseState> {
        None
    }

    /// Continues the random stream from `state` (taken by [`Env::noise_state`] of an environment
    /// of the same kind). Fails with [`EnvError::NoiseNotRestorable`], changing nothing, when the
    /// environment's randomness is not a generator.
    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        let _ = state;
        Err(EnvError::NoiseNotRestorable { env: self.name() })
    }
}

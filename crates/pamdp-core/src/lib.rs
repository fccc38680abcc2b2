//! # pamdp-core — the vocabulary of parameterized-action reinforcement learning
//!
//! A *parameterized action space* (Masson, Ranchod & Konidaris, AAAI 2016) is a finite set of
//! discrete actions `a`, each with its own continuous parameter set `X_a`:
//! `A = ∪_a {(a, x) | x ∈ X_a}`. This crate holds what every domain and learner shares:
//!
//! * [`BoxSpace`], [`ParamActionSpace`] and [`ParamAction`]: spaces and the action `(a, x)`;
//! * [`Env`] and [`Step`]: the environment contract (Gymnasium's `reset`/`step`, with
//!   `terminated`, `truncated` and the number of simulator frames a decision took);
//! * [`Noise`] with [`LiveNoise`], [`ReplayNoise`] and [`ZeroNoise`]: the single injectable
//!   source of simulator randomness, so recorded reference trajectories can be replayed, and
//!   [`NoiseState`], so a live stream can be saved and continued;
//! * [`Policy`] and [`Learner`]: what every algorithm family implements, with
//!   [`evaluate_greedy`], the evaluation protocol, and [`EpisodeRecord`], what training reports;
//! * [`seed`]: the project's generator and seed derivation, and [`normal`], its fast standard
//!   normal draw;
//! * [`rollout`]: the shared episode loop, and [`UniformPolicy`], the random baseline;
//! * [`Tolerance`]: the one rule for comparing with reference recordings;
//! * typed errors ([`SpaceError`], [`ActionError`], [`EnvError`], [`NoiseError`], [`ParamError`],
//!   [`ObservationError`], [`EnvMismatch`], [`LearnError`], [`EvalError`]);
//! * with the `testing` feature, `testing::check_env`, the contract checker.
//!
//! The crate knows no concrete domain and no concrete algorithm.

mod action;
mod env;
mod error;
mod evaluate;
mod learner;
mod noise;
mod policy;
mod rollout;
mod space;
mod tolerance;
mod uniform;

pub mod normal;
pub mod seed;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use action::ParamAction;
pub use env::{Env, Outcome, Step};
pub use error::{
    ActionError, EnvError, EnvMismatch, EvalError, LearnError, NoiseError, ObservationError, ParamError, SpaceError,
    unknown_action,
};
pub use evaluate::{EvalSummary, evaluate_greedy};
pub use learner::{EpisodeRecord, Learner, TrainStop, Weights};
pub use noise::{LiveNoise, Noise, NoiseState, ReplayNoise, ZeroNoise};
pub use policy::{ActMode, Policy, check_observation};
pub use rollout::{EpisodeStats, rollout};
pub use space::{ActionSpec, BoxSpace, ParamActionSpace};
pub use tolerance::Tolerance;
pub use uniform::UniformPolicy;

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
//!   source of simulator randomness, so recorded reference trajectories can be replayed;
//! * [`seed`]: the project's generator and seed derivation;
//! * [`rollout`]: the shared episode loop, and [`UniformPolicy`], the random baseline;
//! * typed errors ([`SpaceError`], [`ActionError`], [`EnvError`], [`NoiseError`]);
//! * with the `testing` feature, `testing::check_env`, the contract checker.

mod action;
mod env;
mod error;
mod noise;
mod rollout;
mod space;
mod uniform;

pub mod seed;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use action::ParamAction;
pub use env::{Env, Outcome, Step};
pub use error::{ActionError, EnvError, NoiseError, SpaceError};
pub use noise::{LiveNoise, Noise, ReplayNoise, ZeroNoise};
pub use rollout::{EpisodeStats, rollout};
pub use space::{ActionSpec, BoxSpace, ParamActionSpace};
pub use uniform::UniformPolicy;

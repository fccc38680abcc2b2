//! # pamdp-linear — the paper's learners
//!
//! Linear function approximation and policy search for parameterized action MDPs, as in
//! Masson, Ranchod & Konidaris (AAAI 2016) and the two reference code bases (`ORIG`, the
//! authors' code, and `MPDQN`, the later re-implementation): see `shared/spec/algorithms.md`.

pub mod enac;
mod error;
pub mod softmax;

pub use error::{LearnError, ParamError};

//! # pamdp-linear — the paper's learners
//!
//! Linear function approximation and policy search for parameterized action MDPs, as in
//! Masson, Ranchod & Konidaris (AAAI 2016) and the two reference code bases (`ORIG`, the
//! authors' code, and `MPDQN`, the later re-implementation): see `shared/spec/algorithms.md`.

mod error;
pub mod linear_q;
pub mod sarsa_lambda;
pub mod traces;

pub use error::{LearnError, ParamError};
pub use linear_q::LinearQ;
pub use sarsa_lambda::{AlphaBound, SarsaLambda, SarsaParams, StepSize, Transition};
pub use traces::AccumulatingTraces;

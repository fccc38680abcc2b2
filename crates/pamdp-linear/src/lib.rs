//! # pamdp-linear — the paper's learners
//!
//! Linear function approximation and policy search for parameterized action MDPs, as in
//! Masson, Ranchod & Konidaris (AAAI 2016) and the two reference code bases (`ORIG`, the
//! authors' code, and `MPDQN`, the later re-implementation): see `shared/spec/algorithms.md`.

mod error;
pub mod budget;
pub mod environment;
pub mod fourier;
pub mod gaussian;
pub mod linear_q;
pub mod param_features;
pub mod q_features;
pub mod sarsa_lambda;
pub mod temperature;
pub mod traces;

pub use budget::{Budget, BudgetRule};
pub use environment::EnvSpec;
pub use error::{LearnError, ParamError};
pub use fourier::{Enumeration, FourierBasis, FourierSpec, NuForm};
pub use gaussian::{ActionPolicySpec, GaussianPolicy, GaussianSpec, NoiseConstant, ScoreForm};
pub use linear_q::LinearQ;
pub use param_features::{ParamFeatures, goal_policy, keeper_projection, platform_policy};
pub use sarsa_lambda::{AlphaBound, SarsaLambda, SarsaParams, StepSize, Transition};
pub use temperature::Temperature;
pub use traces::AccumulatingTraces;

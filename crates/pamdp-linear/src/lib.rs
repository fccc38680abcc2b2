//! # pamdp-linear — the paper's learners
//!
//! Linear function approximation and policy search for parameterized action MDPs, as in
//! Masson, Ranchod & Konidaris (AAAI 2016) and the two reference code bases (`ORIG`, the
//! authors' code, and `MPDQN`, the later re-implementation): `shared/spec/algorithms.md`,
//! whose section numbers the documentation cites (§3 Fourier basis, §4 Sarsa(λ), §5 eNAC, …).
//!
//! The pieces, one concept per module:
//! * features: [`fourier`] (φ, the Q-function's Fourier basis) with the reference bases in
//!   [`q_features`]; [`param_features`] (ψ_a, the parameter policies' features);
//! * the two policy tiers: [`softmax`] (π^d over `ω_b · φ(s)`) and [`gaussian`]
//!   (π^a_θ(x|s) = N(θ_aᵀψ_a(s), Σ_a)), joined in [`agent::LinearAgent`];
//! * learning: [`linear_q`], [`traces`] and [`sarsa_lambda`] (Q-LEARN), [`enac`] (P-UPDATE);
//! * algorithms: [`qpamdp`] (Q-PAMDP(k)), [`direct_enac`] and [`fixed_sarsa`] (the
//!   baselines), driven over an episode [`budget`] by [`trainer::Trainer`];
//! * [`presets`]: the reference settings of every algorithm on both domains, as data;
//! * [`saved`]: trained agents as versioned JSON files.

pub mod agent;
pub mod budget;
pub mod direct_enac;
pub mod enac;
pub mod environment;
pub mod episode;
mod error;
pub mod fixed_sarsa;
pub mod fourier;
pub mod gaussian;
pub mod linear_q;
pub mod overrides;
pub mod param_features;
pub mod presets;
pub mod q_features;
pub mod qpamdp;
pub mod sarsa_lambda;
pub mod saved;
pub mod softmax;
pub mod temperature;
pub mod traces;
pub mod trainer;

pub use agent::LinearAgent;
pub use budget::{Budget, BudgetRule};
pub use direct_enac::{DirectEnac, DirectEnacParams};
pub use enac::{BaselineFeatures, EnacBatch, EnacError, EnacParams};
pub use environment::EnvSpec;
pub use episode::{EpisodeRecord, EvalSummary, Phase, evaluate_greedy};
pub use error::{LearnError, ParamError};
pub use fixed_sarsa::{FixedSarsa, FixedSarsaParams};
pub use fourier::{Enumeration, FourierBasis, FourierSpec, NuForm};
pub use gaussian::{ActionPolicySpec, GaussianPolicy, GaussianSpec, NoiseConstant, ScoreForm};
pub use linear_q::LinearQ;
pub use overrides::{OverrideError, apply_overrides};
pub use param_features::{ParamFeatures, goal_policy, keeper_projection, platform_policy};
pub use presets::{Algorithm, Preset, UnknownPreset};
pub use qpamdp::{QPamdp, QPamdpExploration, QPamdpParams, QPamdpSchedule};
pub use sarsa_lambda::{AlphaBound, SarsaLambda, SarsaParams, StepSize, Transition};
pub use saved::{AgentFileError, SavedAgent};
pub use softmax::SoftmaxRule;
pub use temperature::Temperature;
pub use traces::AccumulatingTraces;
pub use trainer::{Learner, Trainer};

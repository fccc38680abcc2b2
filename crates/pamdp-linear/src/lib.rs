//! # pamdp-linear — the paper's learners
//!
//! Linear function approximation and policy search for parameterized action MDPs, as in
//! Masson, Ranchod & Konidaris (AAAI 2016) and the two reference code bases (ORIG, the
//! authors' code, and MPDQN, the later re-implementation), described in `docs/algorithms.md`,
//! whose section numbers the documentation cites (§3 Fourier basis, §4 Sarsa(λ), §5 eNAC, …).
//!
//! The pieces, one concept per module:
//! * features: [`fourier`] (φ, the Q-function's Fourier basis) with the reference bases in
//!   [`q_features`]; [`param_features`] (ψ_a, the parameter policies' features);
//! * the two policy tiers: [`softmax`] (π^d over the preferences `ω_b · φ(s)`) and [`gaussian`]
//!   (π^a_θ(x|s) = N(θ_aᵀψ_a(s), Σ_a)), joined in [`agent::LinearAgent`];
//! * learning: [`linear_q`], [`traces`] and [`sarsa_lambda`] (Q-LEARN), [`enac`] (P-UPDATE,
//!   with its least-squares solver [`lstsq`] and the QR of wide problems, [`householder`]);
//! * algorithms: [`qpamdp`] (Q-PAMDP(k)), [`direct_enac`] and [`fixed_sarsa`] (the baselines),
//!   each a schedule advanced one episode at a time; [`budget`] decides where a run ends;
//! * [`learner::LinearLearner`]: a preset as a [`pamdp_core::Learner`], with its complete,
//!   serialisable state;
//! * [`presets`]: the reference settings of every algorithm on both domains, as data.

pub mod agent;
pub mod budget;
pub mod direct_enac;
pub mod enac;
mod episode;
pub mod fixed_sarsa;
pub mod fourier;
pub mod gaussian;
pub mod householder;
pub mod learner;
pub mod linear_q;
pub mod lstsq;
pub mod param_features;
mod phase;
pub mod presets;
pub mod q_features;
mod q_learn;
pub mod qpamdp;
pub mod sarsa_lambda;
pub mod softmax;
pub mod temperature;
pub mod traces;

pub use agent::{LinearAgent, SAMPLING_TEMPERATURE};
pub use budget::BudgetRule;
pub use direct_enac::{DirectEnac, DirectEnacParams, DirectEnacState};
pub use enac::{BaselineFeatures, EnacBatch, EnacBatchState, EnacError, EnacParams, EnacUpdate, Gradient};
pub use fixed_sarsa::{FixedSarsa, FixedSarsaParams, FixedSarsaState};
pub use fourier::{Enumeration, FourierBasis, FourierSpec, NuForm};
pub use gaussian::{ActionPolicySpec, GaussianPolicy, GaussianSpec, NoiseConstant, ScoreForm};
pub use learner::{LinearLearner, LinearState, Progress};
pub use linear_q::LinearQ;
pub use lstsq::LstsqError;
pub use param_features::{ParamFeatures, goal_policy, keeper_projection, platform_policy};
pub use phase::Phase;
pub use presets::{Algorithm, NoPreset, Preset, UnknownPreset};
pub use q_learn::QLearnState;
pub use qpamdp::{QPamdp, QPamdpExploration, QPamdpParams, QPamdpSchedule, QPamdpState, Stage};
pub use sarsa_lambda::{AlphaBound, SarsaLambda, SarsaParams, SarsaUpdateError, StepSize, Transition, TruncationRule};
pub use softmax::SoftmaxRule;
pub use temperature::Temperature;
pub use traces::AccumulatingTraces;

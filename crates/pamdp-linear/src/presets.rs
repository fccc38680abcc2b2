//! The reference settings of every algorithm on both domains, as data (`docs/algorithms.md` §10).
//!
//! A [`Preset`] is a complete description of a learner: environment, features, policies and
//! algorithm parameters. `*-orig` presets reproduce the paper author's code (ORIG) on the
//! original simulators; `*-mpdqn` presets reproduce the later MP-DQN re-implementation on the
//! gym ports. Every value below cites the section of `docs/algorithms.md` it comes from (a bare §
//! in this file is a section of that document).

use pamdp_core::ParamError;
use pamdp_domains::{Domain, EnvSpec, Variant};
use serde::{Deserialize, Serialize};

use crate::budget::BudgetRule;
use crate::direct_enac::DirectEnacParams;
use crate::enac::{BaselineFeatures, EnacParams};
use crate::fixed_sarsa::FixedSarsaParams;
use crate::fourier::FourierSpec;
use crate::gaussian::GaussianSpec;
use crate::param_features::{ParamFeatures, goal_policy, platform_policy};
use crate::q_features;
use crate::qpamdp::{QPamdpExploration, QPamdpParams, QPamdpSchedule};
use crate::sarsa_lambda::{AlphaBound, SarsaParams, StepSize, TruncationRule};
use crate::softmax::SoftmaxRule;
use crate::temperature::Temperature;

/// Which algorithm, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Algorithm {
    /// Q-PAMDP(k) (§2): Sarsa(λ) and eNAC alternating on a fixed schedule.
    #[serde(rename = "qpamdp")]
    QPamdp(QPamdpParams),
    /// Direct eNAC policy search over (ω, θ) (§7).
    DirectEnac(DirectEnacParams),
    /// Sarsa(λ) with θ fixed at θ0 (§8).
    FixedSarsa(FixedSarsaParams),
}

impl Algorithm {
    /// Every algorithm's serde tag, in listing order.
    pub const KINDS: &'static [&'static str] = &["qpamdp", "direct-enac", "fixed-sarsa"];

    /// The algorithm's serde tag, as preset files write it in `algorithm.kind`.
    pub fn kind(&self) -> &'static str {
        match self {
            Algorithm::QPamdp(_) => Self::KINDS[0],
            Algorithm::DirectEnac(_) => Self::KINDS[1],
            Algorithm::FixedSarsa(_) => Self::KINDS[2],
        }
    }

    /// Checks every field once.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            Algorithm::QPamdp(p) => p.validate(),
            Algorithm::DirectEnac(p) => p.validate(),
            Algorithm::FixedSarsa(p) => p.validate(),
        }
    }

    /// The smallest episode budget in which the algorithm does what it is for (one eNAC update).
    pub fn min_episodes(&self) -> u64 {
        match self {
            Algorithm::QPamdp(p) => p.min_episodes(),
            Algorithm::DirectEnac(p) => p.enac.rollouts as u64,
            Algorithm::FixedSarsa(_) => 1,
        }
    }
}

/// A complete learner definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// The preset's name, e.g. `goal-qpamdp1-orig`.
    pub name: String,
    /// One line saying what it is.
    pub description: String,
    /// The environment (§9.2 for the episode caps).
    pub env: EnvSpec,
    /// The Fourier basis φ of the discrete tier (§3).
    pub features: FourierSpec,
    /// The Gaussian parameter policy π^a_θ with θ0 (§6).
    pub policy: GaussianSpec,
    /// The softmax sampling walk and greedy branch of the code base (§1.3, §1.4).
    pub softmax: SoftmaxRule,
    /// The algorithm and its hyper-parameters (§2–§8, §10).
    pub algorithm: Algorithm,
    /// The default number of training episodes (MPDQN's default; the paper prints none).
    pub episodes: u64,
}

impl Preset {
    /// Checks every field once, and that the parts fit together.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.env.validate().map_err(|e| e.within("env"))?;
        self.features.validate().map_err(|e| {
            let field = e.field.strip_prefix("fourier.").unwrap_or(&e.field).to_owned();
            ParamError { field, ..e }.within("features")
        })?;
        self.policy.validate().map_err(|e| e.within("policy"))?;
        self.algorithm.validate()?;
        self.validate_episodes(self.episodes)
    }

    /// Checks that a budget of `episodes` training episodes fits the algorithm's schedule.
    pub fn validate_episodes(&self, episodes: u64) -> Result<(), ParamError> {
        let need = self.algorithm.min_episodes();
        if episodes < need {
            return Err(ParamError::new(
                "episodes",
                format!(
                    "{episodes} training episodes are fewer than the {need} the schedule of `{}` needs before its \
                     first update",
                    self.name
                ),
            ));
        }
        Ok(())
    }
}

/// The names of the built-in presets, in the order `pamdp presets` lists them.
pub const NAMES: [&str; 12] = [
    "goal-qpamdp1-orig",
    "goal-qpamdp-inf-orig",
    "goal-direct-enac-orig",
    "goal-fixed-sarsa-orig",
    "goal-qpamdp-mpdqn",
    "platform-qpamdp1-orig",
    "platform-qpamdp-inf-orig",
    "platform-direct-enac-orig",
    "platform-fixed-sarsa-orig",
    "platform-qpamdp-mpdqn",
    "platform-qpamdp1-orig-2015",
    "platform-qpamdp-inf-orig-2015",
];

/// Earlier names of built-in presets, each with the name it now has. They keep working.
pub const ALIASES: [(&str, &str); 2] =
    [("goal-enac-orig", "goal-direct-enac-orig"), ("platform-enac-orig", "platform-direct-enac-orig")];

/// A name that is not a built-in preset.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown preset `{0}`; the presets are: {names}", names = NAMES.join(", "))]
pub struct UnknownPreset(pub String);

/// Every built-in preset.
pub fn all() -> Vec<Preset> {
    NAMES.iter().map(|name| by_name(name).expect("every listed preset exists")).collect()
}

/// The current name of the built-in preset called `name` (itself, or what an alias stands for).
pub fn canonical_name(name: &str) -> Option<&'static str> {
    NAMES
        .iter()
        .copied()
        .find(|n| *n == name)
        .or_else(|| ALIASES.iter().find(|(old, _)| *old == name).map(|(_, new)| *new))
}

/// Why no built-in preset fits a choice of algorithm, environment and schedule.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NoPreset {
    /// Q-PAMDP(1) was asked for on a gym port, which has only MP-DQN's schedule.
    #[error(
        "there is no Q-PAMDP(1) preset for the gym port of {domain}: the original variant has the paper's \
         Q-PAMDP(1), or name a preset"
    )]
    NoQPamdp1OnGymPort {
        /// The domain asked for.
        domain: Domain,
    },
    /// A Q-PAMDP schedule other than `1` and `inf`.
    #[error("Q-PAMDP's schedule is `1` or `inf`, not `{schedule}`")]
    UnknownSchedule {
        /// The schedule asked for.
        schedule: String,
    },
    /// An algorithm whose presets are all for the original variants, asked for on a gym port.
    #[error("the {algorithm} presets are for the original variants, not the gym port of {domain}")]
    OriginalOnly {
        /// The algorithm kind.
        algorithm: &'static str,
        /// The domain asked for.
        domain: Domain,
    },
    /// A schedule given for an algorithm that has one only.
    #[error("only Q-PAMDP has a choice of schedule, not {algorithm}")]
    NoScheduleChoice {
        /// The algorithm kind.
        algorithm: String,
    },
    /// An algorithm kind no preset runs.
    #[error("no built-in preset runs the algorithm `{algorithm}`")]
    UnknownAlgorithm {
        /// The kind given.
        algorithm: String,
    },
    /// A domain the linear learners have no preset for (only the paper's Goal and Platform).
    #[error("the linear learners' presets are for goal and platform, not {domain}")]
    NotAPaperDomain {
        /// The domain asked for.
        domain: Domain,
    },
}

/// The built-in preset of `algorithm` (`qpamdp`, `direct-enac`, `fixed-sarsa`) on `domain` in
/// `variant`: the paper's settings on the original variants, MP-DQN's Q-PAMDP on the gym ports.
/// `schedule` picks Q-PAMDP's `1` or `inf` (default: Q-PAMDP(1) on the original variants, the
/// only one, MP-DQN's Q-PAMDP(∞)-like schedule, on the gym ports).
pub fn preset_for(
    algorithm: &str,
    domain: Domain,
    variant: Variant,
    schedule: Option<&str>,
) -> Result<&'static str, NoPreset> {
    if !domain.has_variants() {
        return Err(NoPreset::NotAPaperDomain { domain });
    }
    let stem = match (algorithm, variant, schedule) {
        ("qpamdp", Variant::Original, None | Some("1")) => "qpamdp1-orig",
        ("qpamdp", Variant::Original, Some("inf")) => "qpamdp-inf-orig",
        ("qpamdp", Variant::GymPort, None | Some("inf")) => "qpamdp-mpdqn",
        ("qpamdp", Variant::GymPort, Some("1")) => return Err(NoPreset::NoQPamdp1OnGymPort { domain }),
        ("qpamdp", _, Some(other)) => return Err(NoPreset::UnknownSchedule { schedule: other.to_owned() }),
        ("direct-enac", Variant::GymPort, _) => {
            return Err(NoPreset::OriginalOnly { algorithm: "direct-enac", domain });
        }
        ("fixed-sarsa", Variant::GymPort, _) => {
            return Err(NoPreset::OriginalOnly { algorithm: "fixed-sarsa", domain });
        }
        ("direct-enac", Variant::Original, None) => "direct-enac-orig",
        ("fixed-sarsa", Variant::Original, None) => "fixed-sarsa-orig",
        (_, _, Some(_)) if Algorithm::KINDS.contains(&algorithm) => {
            return Err(NoPreset::NoScheduleChoice { algorithm: algorithm.to_owned() });
        }
        _ => return Err(NoPreset::UnknownAlgorithm { algorithm: algorithm.to_owned() }),
    };
    let name = format!("{domain}-{stem}");
    Ok(NAMES.iter().copied().find(|n| *n == name).expect("every domain has the presets named above"))
}

/// The built-in preset `name` (an earlier name in [`ALIASES`] gives the preset it stands for).
pub fn by_name(name: &str) -> Result<Preset, UnknownPreset> {
    let name = canonical_name(name).ok_or_else(|| UnknownPreset(name.to_owned()))?;
    let preset = match name {
        "goal-qpamdp1-orig" => goal_orig(
            name,
            "Goal, Q-PAMDP(1) as the paper's code: 2000 Sarsa episodes, then 1 eNAC update (50 rollouts) + 50 Sarsa per cycle",
            goal_qpamdp_orig(QPamdpSchedule { init_episodes: 2000, updates_per_cycle: 1, relearn_episodes: 50 }),
        ),
        "goal-qpamdp-inf-orig" => goal_orig(
            name,
            "Goal, Q-PAMDP(∞) as the paper's code: 2000 Sarsa episodes, then 1000 eNAC updates + 2000 Sarsa per cycle",
            goal_qpamdp_orig(QPamdpSchedule { init_episodes: 2000, updates_per_cycle: 1000, relearn_episodes: 2000 }),
        ),
        "goal-direct-enac-orig" => goal_orig(
            name,
            "Goal, direct eNAC policy search over (ω, θ) with a softmax on the Fourier features (τ = 1)",
            Algorithm::DirectEnac(DirectEnacParams {
                enac: EnacParams::goal(),
                baseline: BaselineFeatures::GoalPlayerY,
                temperature: 1.0,
                budget_rule: BudgetRule::Exact,
            }),
        ),
        "goal-fixed-sarsa-orig" => goal_orig(
            name,
            "Goal, Sarsa(λ) with the parameters fixed at θ0 and α = 0.01·100/(100 + t), as the paper's code",
            Algorithm::FixedSarsa(FixedSarsaParams {
                sarsa: SarsaParams { alpha: StepSize::Decaying { alpha0: 0.01, horizon: 100.0 }, ..goal_sarsa(true) },
                exploration: Temperature::constant(1.0),
            }),
        ),
        "goal-qpamdp-mpdqn" => Preset {
            name: name.into(),
            description: "Goal, Q-PAMDP as MP-DQN's run_goal_qpamdp.py: 4000 Sarsa episodes, then 1000 greedy eNAC \
                          updates + 2000 Sarsa per cycle, on the gym port"
                .into(),
            env: EnvSpec::new(Domain::Goal, Variant::GymPort),
            features: q_features::goal_mpdqn(),
            policy: goal_policy(ParamFeatures::GoalKick5),
            softmax: SoftmaxRule::Mpdqn,
            algorithm: Algorithm::QPamdp(QPamdpParams {
                sarsa: goal_sarsa(false),
                enac: EnacParams::goal(),
                baseline: BaselineFeatures::GoalPlayerY,
                schedule: QPamdpSchedule { init_episodes: 4000, updates_per_cycle: 1000, relearn_episodes: 2000 },
                exploration: QPamdpExploration {
                    init: Temperature::constant(1.0),
                    rollout: Temperature::GREEDY,
                    relearn: Temperature::constant(1.0),
                },
                budget_rule: BudgetRule::Overshoot,
            }),
            episodes: DEFAULT_EPISODES,
        },
        "platform-qpamdp1-orig" => platform_orig(
            name,
            "Platform, Q-PAMDP(1) as the paper's code (HEAD): 10 000 Sarsa episodes, then 1 greedy eNAC update + 10 \
             Sarsa (τ reset to 1, ×0.95) per cycle",
            platform_qpamdp_orig(10, 0.95, 1),
        ),
        "platform-qpamdp-inf-orig" => platform_orig(
            name,
            "Platform, Q-PAMDP(∞) as the paper's code (HEAD): 10 000 Sarsa episodes, then 180 greedy eNAC updates + \
             1000 Sarsa (τ reset to 1, ×0.995) per cycle",
            platform_qpamdp_orig(1000, 0.995, 180),
        ),
        "platform-direct-enac-orig" => platform_orig(
            name,
            "Platform, direct eNAC policy search over (ω, θ) with a softmax on the Fourier features (τ = 0.01)",
            Algorithm::DirectEnac(DirectEnacParams {
                enac: EnacParams::platform(),
                baseline: BaselineFeatures::Constant,
                temperature: 0.01,
                budget_rule: BudgetRule::Exact,
            }),
        ),
        "platform-fixed-sarsa-orig" => platform_orig(
            name,
            "Platform, Sarsa(λ) with the parameters fixed at θ0, adaptive α and τ = 1 × 0.996 per episode, as the \
             paper's code",
            Algorithm::FixedSarsa(FixedSarsaParams {
                sarsa: platform_sarsa(AlphaBound::Orig),
                exploration: Temperature { start: 1.0, cooling: 0.996 },
            }),
        ),
        "platform-qpamdp-mpdqn" => Preset {
            name: name.into(),
            description: "Platform, Q-PAMDP as MP-DQN's run_platform_qpamdp.py: 2401 Fourier features, 10 000 Sarsa \
                          episodes, then 180 greedy eNAC updates + 1000 Sarsa per cycle, on the gym port (200-step cap)"
                .into(),
            env: EnvSpec::new(Domain::Platform, Variant::GymPort),
            features: q_features::platform_mpdqn(),
            policy: platform_policy(ParamFeatures::PlatformGym),
            softmax: SoftmaxRule::Mpdqn,
            algorithm: Algorithm::QPamdp(QPamdpParams {
                sarsa: platform_sarsa(AlphaBound::Mpdqn),
                enac: EnacParams::platform(),
                baseline: BaselineFeatures::Constant,
                schedule: QPamdpSchedule { init_episodes: 10_000, updates_per_cycle: 180, relearn_episodes: 1000 },
                exploration: QPamdpExploration {
                    init: Temperature { start: 1.0, cooling: 0.995 },
                    rollout: Temperature::GREEDY,
                    relearn: Temperature { start: 1.0, cooling: 0.995 },
                },
                budget_rule: BudgetRule::Overshoot,
            }),
            episodes: DEFAULT_EPISODES,
        },
        "platform-qpamdp1-orig-2015" => platform_orig(
            name,
            "Platform, Q-PAMDP(1) as the paper's code at submission (b9ef4f5, Sep 2015): 25 re-learn episodes per cycle",
            platform_qpamdp_orig(25, 0.95, 1),
        ),
        "platform-qpamdp-inf-orig-2015" => platform_orig(
            name,
            "Platform, Q-PAMDP(∞) as the paper's code at submission (b9ef4f5, Sep 2015): re-learn cooling ×0.99",
            platform_qpamdp_orig(1000, 0.99, 180),
        ),
        _ => return Err(UnknownPreset(name.into())),
    };
    Ok(preset)
}

/// The default budget: MPDQN's run scripts' 20 000 training episodes (§10; the paper and ORIG
/// record none).
pub const DEFAULT_EPISODES: u64 = 20_000;

fn goal_orig(name: &str, description: &str, algorithm: Algorithm) -> Preset {
    Preset {
        name: name.into(),
        description: description.into(),
        env: EnvSpec::new(Domain::Goal, Variant::Original),
        features: q_features::goal_orig(),
        policy: goal_policy(ParamFeatures::GoalKick5),
        softmax: SoftmaxRule::Orig,
        algorithm,
        episodes: DEFAULT_EPISODES,
    }
}

/// The decision limit of the ORIG Platform presets. The original code has none (§11.16) and its
/// episodes last about 10 decisions; this guard, which no such episode comes near, only keeps a
/// degenerate policy (running with dx ≈ 0 on the last, enemy-free platform) from hanging a run.
pub const ORIG_PLATFORM_GUARD: u32 = 10_000;

fn platform_orig(name: &str, description: &str, algorithm: Algorithm) -> Preset {
    Preset {
        name: name.into(),
        description: description.into(),
        env: EnvSpec { max_steps: Some(ORIG_PLATFORM_GUARD), ..EnvSpec::new(Domain::Platform, Variant::Original) },
        features: q_features::platform_orig(),
        policy: platform_policy(ParamFeatures::PlatformOrig),
        softmax: SoftmaxRule::Orig,
        algorithm,
        episodes: DEFAULT_EPISODES,
    }
}

/// Goal's Sarsa(λ): α = 0.01 fixed, λ = 0.1, γ = 0.9 per decision (§4.2–§4.4); ORIG
/// bootstraps on terminal transitions (§4.1).
fn goal_sarsa(bootstrap_terminal: bool) -> SarsaParams {
    SarsaParams {
        alpha: StepSize::Fixed { alpha: 0.01 },
        lambda: 0.1,
        gamma: 0.9,
        smdp_discount: false,
        bootstrap_terminal,
        truncation: TruncationRule::AsTerminal,
    }
}

/// Platform's Sarsa(λ): α from 1.0 with the adaptive bound, λ = 0.5, γ = 0.999 per frame
/// (§4.2–§4.4).
fn platform_sarsa(bound: AlphaBound) -> SarsaParams {
    SarsaParams {
        alpha: StepSize::Adaptive { alpha0: 1.0, bound },
        lambda: 0.5,
        gamma: 0.999,
        smdp_discount: true,
        bootstrap_terminal: false,
        truncation: TruncationRule::AsTerminal,
    }
}

/// ORIG Goal's Q-PAMDP: softmax τ = 1 in every phase, eNAC rollouts included (§4.6, §11.13).
fn goal_qpamdp_orig(schedule: QPamdpSchedule) -> Algorithm {
    Algorithm::QPamdp(QPamdpParams {
        sarsa: goal_sarsa(true),
        enac: EnacParams::goal(),
        baseline: BaselineFeatures::GoalPlayerY,
        schedule,
        exploration: QPamdpExploration {
            init: Temperature::constant(1.0),
            rollout: Temperature::constant(1.0),
            relearn: Temperature::constant(1.0),
        },
        budget_rule: BudgetRule::Exact,
    })
}

/// ORIG Platform's Q-PAMDP: 10 000 initial Sarsa episodes with τ = 1 × 0.996, greedy eNAC
/// rollouts, re-learn phases with τ reset to 1 (§2.3, §4.6).
fn platform_qpamdp_orig(relearn_episodes: u64, relearn_cooling: f64, updates_per_cycle: u64) -> Algorithm {
    Algorithm::QPamdp(QPamdpParams {
        sarsa: platform_sarsa(AlphaBound::Orig),
        enac: EnacParams::platform(),
        baseline: BaselineFeatures::Constant,
        schedule: QPamdpSchedule { init_episodes: 10_000, updates_per_cycle, relearn_episodes },
        exploration: QPamdpExploration {
            init: Temperature { start: 1.0, cooling: 0.996 },
            rollout: Temperature::GREEDY,
            relearn: Temperature { start: 1.0, cooling: relearn_cooling },
        },
        budget_rule: BudgetRule::Exact,
    })
}

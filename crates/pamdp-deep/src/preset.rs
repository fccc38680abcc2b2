//! The deep agents' definitions and their built-in presets: the reference run scripts' defaults
//! (`docs/deep.md` §8, §10).

use pamdp_core::ParamError;
use pamdp_domains::{Domain, EnvSpec, Variant};
use pamdp_nn::{Activation, AdamConfig};
use serde::{Deserialize, Serialize};

use crate::nets::QArch;
use crate::pdqn::ParamLoss;

/// A complete deep-agent definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeepPreset {
    /// The preset's name, e.g. `platform-mpdqn`.
    pub name: String,
    /// One line saying what it is.
    pub description: String,
    /// The environment (the gym ports).
    pub env: EnvSpec,
    /// The default number of training episodes.
    pub episodes: u64,
    /// The algorithm and its hyper-parameters.
    pub algorithm: DeepAlgorithm,
}

/// Which algorithm, with its hyper-parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind")]
pub enum DeepAlgorithm {
    /// P-DQN (Xiong et al. 2018): one Q-network over all parameters.
    #[serde(rename = "pdqn")]
    Pdqn(PdqnParams),
    /// MP-DQN (Bester et al. 2019): one pass per action.
    #[serde(rename = "mpdqn")]
    Mpdqn(PdqnParams),
    /// SP-DQN (Bester et al. 2019): one network per action.
    #[serde(rename = "spdqn")]
    Spdqn(PdqnParams),
    /// PA-DDPG (Hausknecht & Stone 2016).
    #[serde(rename = "paddpg")]
    Paddpg(PaddpgParams),
}

impl DeepAlgorithm {
    /// Every algorithm kind, as definitions write it in `algorithm.kind`.
    pub const KINDS: &'static [&'static str] = &["pdqn", "mpdqn", "spdqn", "paddpg"];

    /// The kind.
    pub fn kind(&self) -> &'static str {
        match self {
            DeepAlgorithm::Pdqn(_) => "pdqn",
            DeepAlgorithm::Mpdqn(_) => "mpdqn",
            DeepAlgorithm::Spdqn(_) => "spdqn",
            DeepAlgorithm::Paddpg(_) => "paddpg",
        }
    }

    /// The Q-network architecture of a P-DQN-family algorithm with its parameters.
    pub fn pdqn(&self) -> Option<(QArch, &PdqnParams)> {
        match self {
            DeepAlgorithm::Pdqn(p) => Some((QArch::Joint, p)),
            DeepAlgorithm::Mpdqn(p) => Some((QArch::MultiPass, p)),
            DeepAlgorithm::Spdqn(p) => Some((QArch::Split, p)),
            DeepAlgorithm::Paddpg(_) => None,
        }
    }
}

/// The ε-greedy schedule and the Ornstein–Uhlenbeck parameter noise (`docs/deep.md` §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Exploration {
    /// ε of the first episode.
    pub epsilon_initial: f64,
    /// ε from episode `epsilon_episodes` on.
    pub epsilon_final: f64,
    /// The episodes over which ε falls linearly.
    pub epsilon_episodes: u64,
    /// OU mean reversion θ.
    pub ou_theta: f64,
    /// OU scale σ (not multiplied by the parameter range).
    pub ou_sigma: f64,
}

/// How an output layer's weights start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum OutputInit {
    /// PyTorch's default `U(±1/√fan_in)`.
    TorchDefault,
    /// `N(0, std²)`.
    Normal {
        /// The standard deviation.
        std: f64,
    },
}

/// Adam's settings of one network.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Optimiser {
    /// The step size.
    pub lr: f64,
    /// β₁ and β₂.
    pub betas: [f64; 2],
    /// ε.
    pub eps: f64,
}

impl Optimiser {
    /// PyTorch's defaults with step size `lr`.
    pub fn adam(lr: f64) -> Optimiser {
        Optimiser { lr, betas: [0.9, 0.999], eps: 1e-8 }
    }

    /// As the network crate takes it.
    pub fn config(&self) -> AdamConfig {
        AdamConfig { lr: self.lr, beta1: self.betas[0], beta2: self.betas[1], eps: self.eps }
    }

    fn validate(&self) -> Result<(), ParamError> {
        positive(self.lr, "lr")?;
        for (i, b) in self.betas.iter().enumerate() {
            if !(0.0..1.0).contains(b) {
                return Err(ParamError::new(format!("betas[{i}]"), "must lie in [0, 1)"));
            }
        }
        positive(self.eps, "eps")
    }
}

/// What the P-DQN family and PA-DDPG share.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Common {
    /// Hidden widths of every network.
    pub layers: Vec<usize>,
    /// The hidden activation.
    pub activation: Activation,
    /// B.
    pub batch_size: usize,
    /// γ.
    pub gamma: f64,
    /// The replay memory's capacity.
    pub replay_memory_size: usize,
    /// Updates start once this many steps were taken (and at least `batch_size`).
    pub initial_memory_threshold: usize,
    /// Exploration.
    pub exploration: Exploration,
    /// The global gradient-norm limit.
    pub clip_grad: f64,
    /// Rewards are multiplied by this before they are stored (Goal: 1/50).
    pub reward_scale: f64,
    /// How a step the step limit truncated is stored (the reference: as a terminal).
    #[serde(default)]
    pub truncation: Truncation,
}

/// How a transition that ended an episode by truncation (Platform's 200-decision limit, not the
/// dynamics) is stored (`docs/deep.md` §1.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Truncation {
    /// As a terminal (`d = 1`), as the reference's scripts store it.
    #[default]
    AsTerminal,
    /// As a non-terminal: the TD target bootstraps from the next state.
    Bootstrap,
}

/// The P-DQN family's hyper-parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdqnParams {
    /// What all agents share.
    #[serde(flatten)]
    pub common: Common,
    /// The Q-network's optimiser.
    pub q_optimiser: Optimiser,
    /// The parameter network's optimiser.
    pub param_optimiser: Optimiser,
    /// τ of the Q-network's target.
    pub tau_q: f64,
    /// τ of the parameter network's target.
    pub tau_param: f64,
    /// The Q-network's output layer.
    pub q_output_init: OutputInit,
    /// The parameter network's output layer.
    pub param_output_init: OutputInit,
    /// The parameter network's objective.
    #[serde(default)]
    pub param_loss: ParamLoss,
}

/// PA-DDPG's hyper-parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaddpgParams {
    /// What all agents share.
    #[serde(flatten)]
    pub common: Common,
    /// The actor's optimiser.
    pub actor_optimiser: Optimiser,
    /// The critic's optimiser.
    pub critic_optimiser: Optimiser,
    /// τ of the actor's target.
    pub tau_actor: f64,
    /// τ of the critic's target.
    pub tau_critic: f64,
    /// The actor's two output heads.
    pub actor_output_init: OutputInit,
    /// The critic's output layer.
    pub critic_output_init: OutputInit,
    /// Whether terminal transitions are stored as terminal. The reference stores every one as
    /// non-terminal (`docs/deep.md` §6.3), so its presets say `false`; the `-fixed` presets `true`.
    pub store_terminals: bool,
}

fn positive(v: f64, field: &str) -> Result<(), ParamError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(field, format!("must be positive and finite, got {v}")))
    }
}

fn unit(v: f64, field: &str) -> Result<(), ParamError> {
    if (0.0..=1.0).contains(&v) { Ok(()) } else { Err(ParamError::new(field, format!("must lie in [0, 1], got {v}"))) }
}

impl OutputInit {
    fn validate(&self, field: &str) -> Result<(), ParamError> {
        match *self {
            OutputInit::Normal { std } if !(std.is_finite() && std >= 0.0) => {
                Err(ParamError::new(format!("{field}.std"), format!("must be finite and non-negative, got {std}")))
            }
            _ => Ok(()),
        }
    }
}

/// The most hidden layers a network may have.
pub const MAX_HIDDEN_LAYERS: usize = 8;
/// The widest a hidden layer may be (the references use at most 256).
pub const MAX_LAYER_WIDTH: usize = 4096;
/// The largest replay memory, in transitions (the references use at most 10⁶).
pub const MAX_REPLAY_MEMORY: usize = 10_000_000;
/// The largest minibatch.
pub const MAX_BATCH_SIZE: usize = 65_536;

impl Common {
    fn validate(&self) -> Result<(), ParamError> {
        if self.layers.is_empty() || self.layers.contains(&0) {
            return Err(ParamError::new("layers", "needs at least one hidden layer, each at least 1 wide"));
        }
        if self.layers.len() > MAX_HIDDEN_LAYERS || self.layers.iter().any(|&w| w > MAX_LAYER_WIDTH) {
            return Err(ParamError::new(
                "layers",
                format!("at most {MAX_HIDDEN_LAYERS} hidden layers, each at most {MAX_LAYER_WIDTH} wide"),
            ));
        }
        if let Activation::LeakyRelu { slope } = self.activation
            && !(slope.is_finite() && slope > 0.0)
        {
            return Err(ParamError::new("activation.slope", "must be positive"));
        }
        if !(1..=MAX_BATCH_SIZE).contains(&self.batch_size) {
            return Err(ParamError::new("batch_size", format!("must be from 1 to {MAX_BATCH_SIZE}")));
        }
        if !(1..=MAX_REPLAY_MEMORY).contains(&self.replay_memory_size) {
            return Err(ParamError::new("replay_memory_size", format!("must be from 1 to {MAX_REPLAY_MEMORY}")));
        }
        unit(self.gamma, "gamma")?;
        let e = &self.exploration;
        unit(e.epsilon_initial, "exploration.epsilon_initial")?;
        unit(e.epsilon_final, "exploration.epsilon_final")?;
        if !(e.ou_theta.is_finite() && (0.0..=1.0).contains(&e.ou_theta)) {
            return Err(ParamError::new("exploration.ou_theta", "must lie in [0, 1]"));
        }
        if !(e.ou_sigma.is_finite() && e.ou_sigma >= 0.0) {
            return Err(ParamError::new("exploration.ou_sigma", "must be finite and non-negative"));
        }
        positive(self.clip_grad, "clip_grad")?;
        if !self.reward_scale.is_finite() {
            return Err(ParamError::new("reward_scale", "must be finite"));
        }
        Ok(())
    }
}

impl DeepPreset {
    /// Checks every field once, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.env.validate().map_err(|e| e.within("env"))?;
        if self.env.variant != Variant::GymPort {
            return Err(ParamError::new("env.variant", "the deep agents run on the gym ports (gym-port)"));
        }
        let within = |e: ParamError| e.within("algorithm");
        match &self.algorithm {
            DeepAlgorithm::Pdqn(p) | DeepAlgorithm::Mpdqn(p) | DeepAlgorithm::Spdqn(p) => {
                p.common.validate().map_err(within)?;
                p.q_optimiser.validate().map_err(|e| within(e.within("q_optimiser")))?;
                p.param_optimiser.validate().map_err(|e| within(e.within("param_optimiser")))?;
                unit(p.tau_q, "tau_q").map_err(within)?;
                unit(p.tau_param, "tau_param").map_err(within)?;
                p.q_output_init.validate("q_output_init").map_err(within)?;
                p.param_output_init.validate("param_output_init").map_err(within)?;
                let l = p.param_loss;
                if [l.weighted, l.average, l.random_weighted].iter().filter(|&&b| b).count() > 1 {
                    return Err(within(ParamError::new(
                        "param_loss",
                        "weighted, average and random_weighted exclude each other",
                    )));
                }
            }
            DeepAlgorithm::Paddpg(p) => {
                p.common.validate().map_err(within)?;
                p.actor_optimiser.validate().map_err(|e| within(e.within("actor_optimiser")))?;
                p.critic_optimiser.validate().map_err(|e| within(e.within("critic_optimiser")))?;
                unit(p.tau_actor, "tau_actor").map_err(within)?;
                unit(p.tau_critic, "tau_critic").map_err(within)?;
                p.actor_output_init.validate("actor_output_init").map_err(within)?;
                p.critic_output_init.validate("critic_output_init").map_err(within)?;
            }
        }
        Ok(())
    }

    /// The common hyper-parameters.
    pub fn common(&self) -> &Common {
        match &self.algorithm {
            DeepAlgorithm::Pdqn(p) | DeepAlgorithm::Mpdqn(p) | DeepAlgorithm::Spdqn(p) => &p.common,
            DeepAlgorithm::Paddpg(p) => &p.common,
        }
    }
}

/// Every built-in preset, in listing order: the reference's on Goal and Platform, then HyAR's
/// settings on the later domains (`docs/deep.md` §14).
pub const NAMES: [&str; 36] = [
    "goal-pdqn",
    "goal-mpdqn",
    "goal-spdqn",
    "goal-paddpg",
    "goal-paddpg-fixed",
    "platform-pdqn",
    "platform-mpdqn",
    "platform-spdqn",
    "platform-paddpg",
    "platform-paddpg-fixed",
    "moving-pdqn",
    "moving-mpdqn",
    "moving-spdqn",
    "moving-paddpg",
    "sliding-pdqn",
    "sliding-mpdqn",
    "sliding-spdqn",
    "sliding-paddpg",
    "hard-goal-pdqn",
    "hard-goal-mpdqn",
    "hard-goal-spdqn",
    "hard-goal-paddpg",
    "catch-point-pdqn",
    "catch-point-mpdqn",
    "catch-point-spdqn",
    "catch-point-paddpg",
    "hard-move4-pdqn",
    "hard-move4-mpdqn",
    "hard-move4-spdqn",
    "hard-move4-paddpg",
    "hard-move6-pdqn",
    "hard-move6-paddpg",
    "hard-move8-pdqn",
    "hard-move8-paddpg",
    "hard-move10-pdqn",
    "hard-move10-paddpg",
];

fn exploration() -> Exploration {
    Exploration { epsilon_initial: 1.0, epsilon_final: 0.01, epsilon_episodes: 1000, ou_theta: 0.15, ou_sigma: 1e-4 }
}

fn pdqn_params(domain: Domain) -> PdqnParams {
    let (layers, gamma, replay, threshold, lr_param, clip, scale, q_init, p_init) = match domain {
        Domain::Goal => (
            256,
            0.95,
            20_000,
            128,
            1e-5,
            1.0,
            1.0 / 50.0,
            OutputInit::Normal { std: 1e-5 },
            OutputInit::Normal { std: 1e-5 },
        ),
        _ => (128, 0.9, 10_000, 500, 1e-4, 10.0, 1.0, OutputInit::TorchDefault, OutputInit::Normal { std: 1e-4 }),
    };
    PdqnParams {
        common: Common {
            layers: vec![layers],
            activation: Activation::Relu,
            batch_size: 128,
            gamma,
            replay_memory_size: replay,
            initial_memory_threshold: threshold,
            exploration: exploration(),
            clip_grad: clip,
            reward_scale: scale,
            truncation: Truncation::AsTerminal,
        },
        q_optimiser: Optimiser::adam(1e-3),
        param_optimiser: Optimiser::adam(lr_param),
        tau_q: 0.1,
        tau_param: 0.001,
        q_output_init: q_init,
        param_output_init: p_init,
        param_loss: ParamLoss::default(),
    }
}

fn paddpg_params(domain: Domain, store_terminals: bool) -> PaddpgParams {
    let common = |layers: Vec<usize>, batch, gamma, replay, clip, scale| Common {
        layers,
        activation: Activation::LEAKY_RELU,
        batch_size: batch,
        gamma,
        replay_memory_size: replay,
        initial_memory_threshold: 128,
        exploration: exploration(),
        clip_grad: clip,
        reward_scale: scale,
        truncation: Truncation::AsTerminal,
    };
    match domain {
        Domain::Goal => PaddpgParams {
            common: common(vec![128, 64], 128, 0.95, 20_000, 1.0, 1.0 / 50.0),
            actor_optimiser: Optimiser::adam(1e-7),
            critic_optimiser: Optimiser::adam(1e-6),
            tau_actor: 1e-4,
            tau_critic: 0.01,
            actor_output_init: OutputInit::Normal { std: 0.01 },
            critic_output_init: OutputInit::Normal { std: 0.01 },
            store_terminals,
        },
        _ => PaddpgParams {
            common: common(vec![256, 128], 32, 0.9, 10_000, 10.0, 1.0),
            actor_optimiser: Optimiser::adam(1e-4),
            critic_optimiser: Optimiser::adam(1e-3),
            tau_actor: 0.01,
            tau_critic: 0.01,
            actor_output_init: OutputInit::Normal { std: 1e-4 },
            critic_output_init: OutputInit::Normal { std: 0.01 },
            store_terminals,
        },
    }
}

/// A later domain's preset stem: the environment and each method's default training episodes.
struct HybridStem {
    /// The stem, e.g. `hard-move6`.
    stem: &'static str,
    /// Its title in descriptions.
    title: &'static str,
    /// The environment.
    env: EnvSpec,
    /// The default training episodes of `-pdqn`, `-mpdqn`, `-spdqn` and `-paddpg` (0: no such
    /// preset, MP-DQN and SP-DQN beyond 16 actions), each run about 3 minutes on one core
    /// here, under 5 with both cores busy (`docs/deep.md` §14.2).
    episodes: [u64; 4],
}

/// The later domains' stems, in listing order.
fn hybrid_stems() -> [HybridStem; 8] {
    let env = |domain| EnvSpec::new(domain, Variant::GymPort);
    let hard_move = |n| EnvSpec { n_actuators: Some(n), ..env(Domain::HardMove) };
    let stem = |stem, title, env, episodes| HybridStem { stem, title, env, episodes };
    [
        stem("moving", "Moving (gym-hybrid)", env(Domain::Moving), [150, 75, 60, 150]),
        stem("sliding", "Sliding (gym-hybrid)", env(Domain::Sliding), [150, 75, 45, 110]),
        stem("hard-goal", "Hard Goal (HyAR)", env(Domain::HardGoal), [3000, 480, 400, 3000]),
        stem("catch-point", "Catch Point (HyAR)", env(Domain::CatchPoint), [550, 700, 700, 1100]),
        stem("hard-move4", "Hard Move, 4 actuators (HyAR)", hard_move(4), [900, 90, 75, 750]),
        stem("hard-move6", "Hard Move, 6 actuators (HyAR)", hard_move(6), [550, 0, 0, 480]),
        stem("hard-move8", "Hard Move, 8 actuators (HyAR)", hard_move(8), [250, 0, 0, 250]),
        stem("hard-move10", "Hard Move, 10 actuators (HyAR)", hard_move(10), [90, 0, 0, 90]),
    ]
}

/// HyAR's baseline settings (its appendix B.3–B.4, DDPG-based agents): two hidden layers of 256
/// ReLU units, γ = 0.99, batches of 128 from a memory of 10⁵, Adam with the actor's (parameter
/// network's) step 10⁻⁴ and the critic's (Q-network's) 10⁻³, target rates 10⁻³ and 10⁻², and
/// N(0, 0.1²) parameter noise — the Ornstein–Uhlenbeck process with θ = 1, which forgets its
/// state every step. ε falls from 1 to 0.01 over the first 1000 episodes, as in the reference's
/// scripts, or over the first half of a shorter budget (`episodes`).
fn hyar_common(episodes: u64) -> Common {
    Common {
        layers: vec![256, 256],
        activation: Activation::Relu,
        batch_size: 128,
        gamma: 0.99,
        replay_memory_size: 100_000,
        initial_memory_threshold: 128,
        exploration: Exploration {
            ou_theta: 1.0,
            ou_sigma: 0.1,
            epsilon_episodes: (episodes / 2).min(1000),
            ..exploration()
        },
        clip_grad: 10.0,
        reward_scale: 1.0,
        truncation: Truncation::AsTerminal,
    }
}

fn hyar_pdqn(episodes: u64) -> PdqnParams {
    PdqnParams {
        common: hyar_common(episodes),
        q_optimiser: Optimiser::adam(1e-3),
        param_optimiser: Optimiser::adam(1e-4),
        tau_q: 1e-2,
        tau_param: 1e-3,
        q_output_init: OutputInit::TorchDefault,
        param_output_init: OutputInit::TorchDefault,
        param_loss: ParamLoss::default(),
    }
}

fn hyar_paddpg(episodes: u64) -> PaddpgParams {
    PaddpgParams {
        common: hyar_common(episodes),
        actor_optimiser: Optimiser::adam(1e-4),
        critic_optimiser: Optimiser::adam(1e-3),
        tau_actor: 1e-3,
        tau_critic: 1e-2,
        actor_output_init: OutputInit::TorchDefault,
        critic_output_init: OutputInit::TorchDefault,
        store_terminals: true,
    }
}

/// The algorithm of a P-DQN-family kind (`pdqn`, `mpdqn`, `spdqn`) with `params`, and its name.
fn pdqn_family(kind: &str, params: PdqnParams) -> Option<(DeepAlgorithm, &'static str)> {
    Some(match kind {
        "pdqn" => (DeepAlgorithm::Pdqn(params), "P-DQN (Xiong et al. 2018)"),
        "mpdqn" => (DeepAlgorithm::Mpdqn(params), "MP-DQN, multi-pass P-DQN (Bester, James & Konidaris 2019)"),
        "spdqn" => (DeepAlgorithm::Spdqn(params), "SP-DQN, split P-DQN (Bester, James & Konidaris 2019)"),
        _ => return None,
    })
}

/// The built-in preset `name`.
pub fn builtin(name: &str) -> Option<DeepPreset> {
    if !NAMES.contains(&name) {
        return None;
    }
    builtin_paper(name).or_else(|| builtin_hybrid(name))
}

/// A preset of cycraig/MP-DQN's on Goal or Platform.
fn builtin_paper(name: &str) -> Option<DeepPreset> {
    let (domain_name, algorithm_name) = name.split_once('-')?;
    let (domain, title) = match domain_name {
        "goal" => (Domain::Goal, "Goal"),
        "platform" => (Domain::Platform, "Platform"),
        _ => return None,
    };
    let (algorithm, what) = match algorithm_name {
        "paddpg" => (
            DeepAlgorithm::Paddpg(paddpg_params(domain, false)),
            "PA-DDPG (Hausknecht & Stone 2016), every stored terminal 0 as in the reference",
        ),
        "paddpg-fixed" => (
            DeepAlgorithm::Paddpg(paddpg_params(domain, true)),
            "PA-DDPG (Hausknecht & Stone 2016), terminals stored (corrected)",
        ),
        kind => pdqn_family(kind, pdqn_params(domain))?,
    };
    let note = if algorithm_name == "mpdqn" {
        format!(" (the algorithm; {domain_name}-qpamdp-mpdqn is Q-PAMDP as that repository runs it)")
    } else {
        String::new()
    };
    Some(DeepPreset {
        name: name.to_owned(),
        description: format!("{title}, {what}, as cycraig/MP-DQN runs it{note}"),
        env: EnvSpec::new(domain, Variant::GymPort),
        episodes: 20_000,
        algorithm,
    })
}

/// A preset of HyAR's settings on a later domain.
fn builtin_hybrid(name: &str) -> Option<DeepPreset> {
    let stem = hybrid_stems().into_iter().find(|s| name.strip_prefix(s.stem).is_some_and(|r| r.starts_with('-')))?;
    let kind = &name[stem.stem.len() + 1..];
    let episodes = match kind {
        "pdqn" => stem.episodes[0],
        "mpdqn" => stem.episodes[1],
        "spdqn" => stem.episodes[2],
        "paddpg" => stem.episodes[3],
        _ => 0,
    };
    if episodes == 0 {
        return None;
    }
    let (algorithm, what) = match kind {
        "paddpg" => (DeepAlgorithm::Paddpg(hyar_paddpg(episodes)), "PA-DDPG (Hausknecht & Stone 2016)"),
        kind => pdqn_family(kind, hyar_pdqn(episodes))?,
    };
    Some(DeepPreset {
        name: name.to_owned(),
        description: format!("{}, {what}, with HyAR's baseline settings (Li et al. 2022)", stem.title),
        env: stem.env,
        episodes,
        algorithm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_a_valid_preset_and_nothing_else_is() {
        for name in NAMES {
            let p = builtin(name).unwrap();
            assert_eq!(p.name, name);
            p.validate().unwrap();
        }
        assert!(builtin("goal-dqn").is_none());
        for stem in hybrid_stems() {
            for (kind, episodes) in ["pdqn", "mpdqn", "spdqn", "paddpg"].into_iter().zip(stem.episodes) {
                let name = format!("{}-{kind}", stem.stem);
                assert_eq!(NAMES.contains(&name.as_str()), episodes > 0, "{name}");
                if let Some(p) = builtin(&name) {
                    assert_eq!(
                        (p.episodes, p.common().exploration.epsilon_episodes),
                        (episodes, (episodes / 2).min(1000)),
                        "{name}"
                    );
                }
            }
        }
        assert!(builtin("soccer-pdqn").is_none());
    }

    #[test]
    fn bad_values_name_their_field() {
        let mut p = builtin("platform-mpdqn").unwrap();
        if let DeepAlgorithm::Mpdqn(ref mut q) = p.algorithm {
            q.common.gamma = 1.5;
        }
        assert_eq!(p.validate().unwrap_err().field, "algorithm.gamma");
        let mut p = builtin("goal-paddpg").unwrap();
        if let DeepAlgorithm::Paddpg(ref mut q) = p.algorithm {
            q.critic_optimiser.lr = f64::NAN;
        }
        assert_eq!(p.validate().unwrap_err().field, "algorithm.critic_optimiser.lr");
        let mut p = builtin("goal-pdqn").unwrap();
        p.env.variant = Variant::Original;
        assert_eq!(p.validate().unwrap_err().field, "env.variant");
    }
}

#[cfg(test)]
mod serde_tests {
    use super::*;

    #[test]
    fn presets_round_trip_and_unknown_fields_are_refused() {
        for name in NAMES {
            let p = builtin(name).unwrap();
            let v = serde_json::to_value(&p).unwrap();
            let back: DeepPreset = serde_json::from_value(v.clone()).unwrap();
            assert_eq!(back, p, "{name}");
            let mut bad = v.clone();
            bad["algorithm"]["gama"] = serde_json::json!(0.9);
            assert!(serde_json::from_value::<DeepPreset>(bad).is_err(), "{name}: an unknown field is refused");
        }
    }
}

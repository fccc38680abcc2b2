//! [`DeepLearner`]: a deep agent behind the project's learner seam — the reference's training
//! loop (`docs/deep.md` §3) on any environment of the gym ports, the wrappers applied inside.

use std::ops::ControlFlow;

use pamdp_core::seed::{Rng, derive_seed, rng_from_seed};
use pamdp_core::{
    ActMode, Env, EpisodeRecord, LearnError, Learner, ObservationError, ParamAction, Policy, TrainStop, Weights,
    check_observation,
};
use pamdp_domains::{Domain, EnvSpec, NoiseSource};
use pamdp_nn::{Activation, Init, Kernel, KernelPath, Linear, Mlp};
use serde::{Deserialize, Serialize};

use crate::error::DeepError;
use crate::explore::{Draws, EpsilonSchedule, OrnsteinUhlenbeck, argmax, select_paddpg, select_pdqn};
use crate::nets::{Critic, PassthroughNet, PassthroughWork, QArch, QNet, QWork};
use crate::paddpg::{PaddpgNets, PaddpgUpdate, PaddpgUpdateConfig};
use crate::pdqn::{PdqnNets, PdqnUpdate, PdqnUpdateConfig};
use crate::preset::{DeepAlgorithm, DeepPreset, OutputInit, Truncation};
use crate::replay::{Batch, ReplayMemory};
use crate::wrappers::DeepView;

/// The phase label of every training episode.
pub const PHASE: &str = "train";

/// The networks of an agent with the buffers of its updates and of acting on one state (one
/// per learner: the size difference of the variants does not matter).
#[allow(clippy::large_enum_variant)]
enum Brain {
    Pdqn {
        nets: PdqnNets,
        cfg: PdqnUpdateConfig,
        update: PdqnUpdate,
        param_work: PassthroughWork,
        q_work: QWork,
        q: Vec<f32>,
    },
    Paddpg {
        nets: PaddpgNets,
        cfg: PaddpgUpdateConfig,
        update: PaddpgUpdate,
        actor_work: PassthroughWork,
    },
}

/// The saved networks and optimisers.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SavedNets {
    /// A P-DQN-family agent.
    Pdqn(PdqnNets),
    /// A PA-DDPG agent.
    Paddpg(PaddpgNets),
}

/// The complete state of a [`DeepLearner`], except the replay memory's contents, which are saved
/// in their own binary file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeepState {
    /// The kernel path that computed the run (any path gives the same bits).
    pub kernel: KernelPath,
    /// Training episodes of the run.
    pub episodes: u64,
    /// Transitions stored in the run (the reference's `_step`).
    pub steps: u64,
    /// The exploration and sampling generator.
    pub rng: Rng,
    /// The OU process's state.
    pub ou: Vec<f64>,
    /// Networks, targets and optimisers.
    pub nets: SavedNets,
}

/// A deep agent with its replay memory and exploration.
pub struct DeepLearner {
    preset: DeepPreset,
    view: DeepView,
    kern: Kernel,
    brain: Brain,
    memory: ReplayMemory,
    batch: Batch,
    rng: Rng,
    ou: OrnsteinUhlenbeck,
    epsilon: EpsilonSchedule,
    episodes: u64,
    steps: u64,
    state: Vec<f32>,
    next_state: Vec<f32>,
    row: Vec<f32>,
    next_row: Vec<f32>,
    raw: Vec<f64>,
    action: ParamAction,
}

/// Greedy acting: no exploration draw can change the outcome (ε = 0, no noise).
struct NoDraws;

impl Draws for NoDraws {
    fn uniform(&mut self) -> f64 {
        1.0
    }
    fn index(&mut self, _: usize) -> usize {
        0
    }
    fn normal(&mut self) -> f64 {
        0.0
    }
}

/// The kernel path of `PAMDP_KERNEL` (`avx512`, `avx2-fma` or `portable`), or the best this CPU
/// runs.
pub fn kernel_from_env() -> Result<Kernel, DeepError> {
    match std::env::var("PAMDP_KERNEL") {
        Ok(name) if !name.is_empty() => Ok(Kernel::new(name.parse()?)?),
        _ => Ok(Kernel::best()),
    }
}

/// The networks need a state and at least one continuous parameter.
fn check_view(view: &DeepView) -> Result<(), DeepError> {
    if view.state_dim() == 0 || view.param_dim() == 0 {
        return Err(DeepError::UnsupportedEnv(format!(
            "it needs observations and at least one action parameter, and has {} observation values and {} parameters",
            view.state_dim(),
            view.param_dim()
        )));
    }
    Ok(())
}

/// How the agents see the environment of `spec`: the reference's wrapper chains on Platform and
/// Goal; on the later domains their observation as it is and the parameters scaled from the
/// environment's own boxes (`docs/deep.md` §14).
pub fn view_of(spec: &EnvSpec) -> DeepView {
    match spec.domain {
        Domain::Platform => DeepView::platform(),
        Domain::Goal => DeepView::goal(),
        Domain::Moving | Domain::Sliding | Domain::HardGoal | Domain::CatchPoint | Domain::HardMove => {
            let env = spec.build(NoiseSource::Zero);
            let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
            let actions = env.action_space().actions();
            DeepView::unscaled(
                env.observation_space().dim(),
                actions.iter().map(|a| f32s(a.params.low())).collect(),
                actions.iter().map(|a| f32s(a.params.high())).collect(),
            )
            .expect("every built-in domain has actions with bounded parameter boxes")
        }
    }
}

fn init_mlp(widths: &[usize], activation: Activation, output: OutputInit, rng: &mut Rng) -> Mlp {
    let mut mlp = Mlp::zeros(widths, activation);
    let last = mlp.layers.len() - 1;
    for (l, layer) in mlp.layers.iter_mut().enumerate() {
        let init = if l < last {
            Init::KaimingNormal
        } else {
            match output {
                OutputInit::TorchDefault => Init::TorchDefault,
                OutputInit::Normal { std } => Init::Normal { std },
            }
        };
        init.apply(layer, rng);
    }
    mlp
}

fn to_value(nets: &SavedNets) -> Result<serde_json::Value, DeepError> {
    serde_json::to_value(nets).map_err(|e| DeepError::StateMismatch(format!("the networks do not serialise: {e}")))
}

/// Whether two saved networks (as JSON) have one architecture: the same keys, the same array
/// lengths, the same strings and integers (kinds, dimensions, offsets); only the real numbers
/// (weights, moments) and the optimisers' step counters may differ.
fn same_architecture(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Array(a), Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(a, b)| same_architecture(a, b))
        }
        (Value::Object(a), Value::Object(b)) => {
            a.len() == b.len()
                && a.iter().all(|(key, a)| {
                    b.get(key).is_some_and(|b| match key.as_str() {
                        "step" => a.is_u64() && b.is_u64(),
                        _ => same_architecture(a, b),
                    })
                })
        }
        (Value::Number(a), Value::Number(b)) if a.is_f64() || b.is_f64() => a.is_f64() && b.is_f64(),
        (Value::Number(_), Value::Number(_)) => a == b,
        (Value::String(_), Value::String(_)) | (Value::Bool(_), Value::Bool(_)) | (Value::Null, Value::Null) => a == b,
        _ => false,
    }
}

fn widths(input: usize, hidden: &[usize], output: usize) -> Vec<usize> {
    let mut w = vec![input];
    w.extend_from_slice(hidden);
    w.push(output);
    w
}

fn passthrough(view: &DeepView) -> Linear {
    let (w, b) = view.initial_passthrough();
    Linear::from_parts(view.state_dim(), view.param_dim(), w, b).expect("the view's passthrough has its shape")
}

impl Brain {
    fn build(preset: &DeepPreset, view: &DeepView, rng: &mut Rng) -> Brain {
        let (ns, np, na) = (view.state_dim(), view.param_dim(), view.num_actions());
        let offsets = view.param_offsets().to_vec();
        match &preset.algorithm {
            DeepAlgorithm::Paddpg(p) => {
                let c = &p.common;
                let actor = PassthroughNet {
                    mlp: init_mlp(&widths(ns, &c.layers, na + np), c.activation, p.actor_output_init, rng),
                    passthrough: passthrough(view),
                };
                let critic = Critic {
                    mlp: init_mlp(&widths(ns + na + np, &c.layers, 1), c.activation, p.critic_output_init, rng),
                    state_dim: ns,
                };
                let nets = PaddpgNets::new(actor, critic, p.actor_optimiser.config(), p.critic_optimiser.config());
                Brain::from_paddpg(preset, nets)
            }
            algorithm => {
                let (arch, p) = algorithm.pdqn().expect("a P-DQN-family algorithm");
                let c = &p.common;
                let nets = match arch {
                    QArch::Joint | QArch::MultiPass => {
                        vec![init_mlp(&widths(ns + np, &c.layers, na), c.activation, p.q_output_init, rng)]
                    }
                    QArch::Split => (0..na)
                        .map(|k| {
                            let width = ns + offsets[k + 1] - offsets[k];
                            init_mlp(&widths(width, &c.layers, 1), c.activation, p.q_output_init, rng)
                        })
                        .collect(),
                };
                let q = QNet { arch, state_dim: ns, offsets, nets };
                let param = PassthroughNet {
                    mlp: init_mlp(&widths(ns, &c.layers, np), c.activation, p.param_output_init, rng),
                    passthrough: passthrough(view),
                };
                let nets = PdqnNets::new(q, param, p.q_optimiser.config(), p.param_optimiser.config());
                Brain::from_pdqn(preset, nets)
            }
        }
    }

    fn from_pdqn(preset: &DeepPreset, nets: PdqnNets) -> Brain {
        let (_, p) = preset.algorithm.pdqn().expect("a P-DQN-family algorithm");
        let cfg = PdqnUpdateConfig::of(p);
        let update = PdqnUpdate::new(&nets, p.common.batch_size);
        Brain::Pdqn {
            param_work: nets.param.work(1),
            q_work: nets.q.work(1),
            q: vec![0.0; nets.q.num_actions()],
            nets,
            cfg,
            update,
        }
    }

    fn from_paddpg(preset: &DeepPreset, nets: PaddpgNets) -> Brain {
        let DeepAlgorithm::Paddpg(p) = &preset.algorithm else { unreachable!("a PA-DDPG preset") };
        let cfg = PaddpgUpdateConfig {
            gamma: p.common.gamma,
            tau_actor: p.tau_actor,
            tau_critic: p.tau_critic,
            clip_grad: p.common.clip_grad as f32,
        };
        let update = PaddpgUpdate::new(&nets, p.common.batch_size);
        Brain::Paddpg { actor_work: nets.actor.work(1), nets, cfg, update }
    }

    fn saved(&self) -> SavedNets {
        match self {
            Brain::Pdqn { nets, .. } => SavedNets::Pdqn(nets.clone()),
            Brain::Paddpg { nets, .. } => SavedNets::Paddpg(nets.clone()),
        }
    }

    /// The action for state `s` and the row the replay memory stores for it.
    #[allow(clippy::too_many_arguments)]
    fn choose(
        &mut self,
        kern: &Kernel,
        view: &DeepView,
        s: &[f32],
        epsilon: f64,
        draws: &mut dyn Draws,
        ou: Option<&mut OrnsteinUhlenbeck>,
        row: &mut [f32],
    ) -> usize {
        let offsets = view.param_offsets();
        match self {
            Brain::Pdqn { nets, param_work, q_work, q, .. } => {
                let x = nets.param.forward(kern, s, 1, param_work);
                let (head, params) = row.split_at_mut(1);
                params.copy_from_slice(x);
                let k = select_pdqn(epsilon, draws, ou, offsets, params, |p| {
                    nets.q.forward(kern, s, p, 1, q_work, q);
                    argmax(q)
                })
                .expect("the networks fit the view");
                head[0] = k as f32;
                k
            }
            Brain::Paddpg { nets, actor_work, .. } => {
                let u = nets.actor.forward(kern, s, 1, actor_work);
                row.copy_from_slice(u);
                let (scores, params) = row.split_at_mut(view.num_actions());
                select_paddpg(epsilon, draws, ou, offsets, scores, params).expect("the networks fit the view")
            }
        }
    }

    fn update(&mut self, kern: &Kernel, batch: &Batch, draws: &mut dyn Draws) -> Result<(), DeepError> {
        let loss = match self {
            Brain::Pdqn { nets, cfg, update, .. } => update.update(kern, nets, cfg, batch, draws).loss_q,
            Brain::Paddpg { nets, cfg, update, .. } => update.update(kern, nets, cfg, batch).loss_critic,
        };
        if loss.is_finite() { Ok(()) } else { Err(DeepError::NonFiniteLoss(loss)) }
    }
}

impl DeepLearner {
    /// A fresh learner of `preset` (validated by the caller): networks initialised from
    /// `derive_seed(seed, "init", 0)`, exploration and sampling from `seed`.
    pub fn new(preset: DeepPreset, seed: u64) -> Result<DeepLearner, DeepError> {
        let view = view_of(&preset.env);
        DeepLearner::with_view(preset, view, seed)
    }

    /// A fresh learner of `preset`'s algorithm on an environment seen through `view` (a user's
    /// own environment: [`DeepView::from_bounds`]); `preset.env` is then not used.
    pub fn with_view(preset: DeepPreset, view: DeepView, seed: u64) -> Result<DeepLearner, DeepError> {
        check_view(&view)?;
        let mut init = rng_from_seed(derive_seed(seed, "init", 0));
        let brain = Brain::build(&preset, &view, &mut init);
        DeepLearner::assemble(preset, view, brain, rng_from_seed(seed))
    }

    fn assemble(preset: DeepPreset, view: DeepView, brain: Brain, rng: Rng) -> Result<DeepLearner, DeepError> {
        let c = preset.common().clone();
        let width = match brain {
            Brain::Pdqn { .. } => 1 + view.param_dim(),
            Brain::Paddpg { .. } => view.num_actions() + view.param_dim(),
        };
        let memory = ReplayMemory::new(c.replay_memory_size, view.state_dim(), width)?;
        let batch = Batch::for_memory(&memory, c.batch_size);
        let e = c.exploration;
        let ou = OrnsteinUhlenbeck::with_params(view.param_dim(), 0.0, e.ou_theta, e.ou_sigma);
        let epsilon =
            EpsilonSchedule { initial: e.epsilon_initial, final_value: e.epsilon_final, episodes: e.epsilon_episodes };
        let widest = view.param_offsets().windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0);
        Ok(DeepLearner {
            kern: kernel_from_env()?,
            state: vec![0.0; view.state_dim()],
            next_state: vec![0.0; view.state_dim()],
            row: vec![0.0; width],
            next_row: vec![0.0; width],
            raw: vec![0.0; widest],
            action: ParamAction::new(0, vec![0.0; widest]),
            preset,
            view,
            brain,
            memory,
            batch,
            rng,
            ou,
            epsilon,
            episodes: 0,
            steps: 0,
        })
    }

    /// A learner continuing from `state` exactly, its replay memory `memory` (what
    /// [`DeepLearner::memory`] held when the state was taken).
    pub fn restore(preset: DeepPreset, state: DeepState, memory: ReplayMemory) -> Result<DeepLearner, DeepError> {
        let view = view_of(&preset.env);
        DeepLearner::restore_with_view(preset, view, state, memory)
    }

    /// [`DeepLearner::restore`] on an environment seen through `view`.
    pub fn restore_with_view(
        preset: DeepPreset,
        view: DeepView,
        state: DeepState,
        memory: ReplayMemory,
    ) -> Result<DeepLearner, DeepError> {
        check_view(&view)?;
        // Sizes from a file are checked before anything is sized by them: a freshly built
        // learner of the preset has the same architecture, or the file is refused.
        let fresh = Brain::build(&preset, &view, &mut rng_from_seed(0)).saved();
        if !same_architecture(&to_value(&fresh)?, &to_value(&state.nets)?) {
            return Err(DeepError::StateMismatch(
                "the saved networks' sizes (layers, dimensions, offsets, optimiser state) are not the preset's".into(),
            ));
        }
        let brain = match (state.nets, &preset.algorithm) {
            (SavedNets::Paddpg(nets), DeepAlgorithm::Paddpg(_)) => Brain::from_paddpg(&preset, nets),
            (SavedNets::Pdqn(nets), a) if a.pdqn().is_some_and(|(arch, _)| arch == nets.q.arch) => {
                Brain::from_pdqn(&preset, nets)
            }
            _ => return Err(DeepError::StateMismatch("the saved networks are not the preset's algorithm".into())),
        };
        let mut learner = DeepLearner::assemble(preset, view, brain, state.rng)?;
        if (memory.capacity(), memory.state_dim(), memory.action_width())
            != (learner.memory.capacity(), learner.memory.state_dim(), learner.memory.action_width())
        {
            return Err(DeepError::StateMismatch("the replay memory's shape is not the preset's".into()));
        }
        learner.ou.set_state(&state.ou)?;
        learner.memory = memory;
        learner.episodes = state.episodes;
        learner.steps = state.steps;
        Ok(learner)
    }

    /// How the learner sees its environment.
    pub fn view(&self) -> &DeepView {
        &self.view
    }

    /// The replay memory.
    pub fn memory(&self) -> &ReplayMemory {
        &self.memory
    }

    /// The complete state but the replay memory.
    pub fn deep_state(&self) -> DeepState {
        DeepState {
            kernel: self.kern.path(),
            episodes: self.episodes,
            steps: self.steps,
            rng: self.rng.clone(),
            ou: self.ou.state().to_vec(),
            nets: self.brain.saved(),
        }
    }

    /// The kernel path the learner computes with.
    pub fn kernel(&self) -> KernelPath {
        self.kern.path()
    }

    /// Computes with `kernel` from now on (the results do not change).
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kern = kernel;
    }

    fn write_action(&mut self, k: usize, row: &[f32]) {
        let offsets = self.view.param_offsets();
        let skip = row.len() - self.view.param_dim();
        let scaled = &row[skip + offsets[k]..skip + offsets[k + 1]];
        let raw = &mut self.raw[..scaled.len()];
        self.view.unscale(k, scaled, raw).expect("the action's parameters");
        self.action.set(k, raw);
    }

    fn episode(&mut self, env: &mut dyn Env) -> Result<EpisodeRecord, LearnError> {
        let episode = self.episodes;
        let c = self.preset.common();
        let (reward_scale, batch_size, threshold) =
            (c.reward_scale, c.batch_size as u64, c.initial_memory_threshold as u64);
        let store_terminals = match &self.preset.algorithm {
            DeepAlgorithm::Paddpg(p) => p.store_terminals,
            _ => true,
        };
        let store_truncation = c.truncation == Truncation::AsTerminal;
        let epsilon = self.epsilon.value(episode);
        let obs = env.reset(None);
        self.view.observe(obs, &mut self.state).map_err(|e| update_error(episode, "observation", e))?;
        let mut k = self.brain.choose(
            &self.kern,
            &self.view,
            &self.state,
            epsilon,
            &mut self.rng,
            Some(&mut self.ou),
            &mut self.row,
        );
        let (mut ret, mut decisions, mut frames) = (0.0, 0u32, 0u64);
        loop {
            let row = std::mem::take(&mut self.row);
            self.write_action(k, &row);
            self.row = row;
            let step = env.step(&self.action).map_err(|cause| LearnError::Env { episode, cause })?;
            let (reward, done) = (step.reward, step.done());
            let terminal = store_terminals && (step.terminated || (step.truncated && store_truncation));
            ret += reward;
            decisions += 1;
            frames += u64::from(step.frames);
            self.view.observe(step.obs, &mut self.next_state).map_err(|e| update_error(episode, "observation", e))?;
            let next_k = self.brain.choose(
                &self.kern,
                &self.view,
                &self.next_state,
                epsilon,
                &mut self.rng,
                Some(&mut self.ou),
                &mut self.next_row,
            );
            let stored = (reward * reward_scale) as f32;
            self.memory
                .push(&self.state, &self.row, stored, &self.next_state, terminal)
                .map_err(|e| update_error(episode, "replay memory", e))?;
            self.steps += 1;
            if self.steps >= batch_size && self.steps >= threshold {
                self.memory
                    .sample(batch_size as usize, &mut self.rng, &mut self.batch)
                    .map_err(|e| update_error(episode, "sample", e))?;
                self.brain
                    .update(&self.kern, &self.batch, &mut self.rng)
                    .map_err(|e| update_error(episode, "update", e))?;
            }
            std::mem::swap(&mut self.state, &mut self.next_state);
            std::mem::swap(&mut self.row, &mut self.next_row);
            k = next_k;
            if done {
                break;
            }
        }
        let success = env.outcome().is_some_and(|o| o.success);
        self.episodes += 1;
        Ok(EpisodeRecord { episode, phase: PHASE, ret, success, decisions, frames })
    }
}

fn update_error(episode: u64, what: &'static str, e: impl std::error::Error + Send + Sync + 'static) -> LearnError {
    LearnError::Update { episode, what, cause: Box::new(e) }
}

impl Policy for DeepLearner {
    fn observation_dim(&self) -> usize {
        self.view.env_obs_dim()
    }

    fn num_actions(&self) -> usize {
        self.view.num_actions()
    }

    fn param_dim(&self, a: usize) -> usize {
        let o = self.view.param_offsets();
        o[a + 1] - o[a]
    }

    /// Greedy: the networks' action (ε = 0, no noise). Sampled: ε-greedy with the schedule's
    /// current ε on the caller's generator, without the training run's OU noise.
    fn act(&mut self, obs: &[f64], mode: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError> {
        check_observation(obs, self.view.env_obs_dim())?;
        let mut s = std::mem::take(&mut self.state);
        self.view.observe(obs, &mut s).expect("the observation's length was checked");
        let mut row = std::mem::take(&mut self.row);
        let k = match mode {
            ActMode::Greedy => self.brain.choose(&self.kern, &self.view, &s, 0.0, &mut NoDraws, None, &mut row),
            ActMode::Sampled(rng) => {
                let eps = self.epsilon.value(self.episodes);
                self.brain.choose(&self.kern, &self.view, &s, eps, rng, None, &mut row)
            }
        };
        self.write_action(k, &row);
        action.set(self.action.index, &self.action.params);
        self.state = s;
        self.row = row;
        Ok(())
    }
}

impl Learner for DeepLearner {
    fn episodes(&self) -> u64 {
        self.episodes
    }

    fn train(
        &mut self,
        env: &mut dyn Env,
        budget: u64,
        sink: &mut dyn FnMut(&EpisodeRecord, &mut dyn Policy) -> ControlFlow<()>,
    ) -> Result<TrainStop, LearnError> {
        self.check_env(env)?;
        while self.episodes < budget {
            let record = self.episode(env)?;
            if sink(&record, self).is_break() {
                return Ok(TrainStop::Sink);
            }
        }
        Ok(TrainStop::Budget)
    }

    /// A new run on the learned weights: the ε schedule, the episode and step counts (so the
    /// warm-up) start again; the replay memory, the optimisers, the noise and the generator go on.
    fn restart(&mut self) {
        self.episodes = 0;
        self.steps = 0;
    }

    fn reseed(&mut self, seed: u64) {
        self.rng = rng_from_seed(seed);
    }

    fn policy(&mut self) -> &mut dyn Policy {
        self
    }

    fn state(&self) -> Result<serde_json::Value, serde_json::Error> {
        serde_json::to_value(self.deep_state())
    }

    /// The replay memory in its binary file format (`replay::ReplayMemory::write_to`).
    fn sidecar(&self) -> Option<Vec<u8>> {
        let mut bytes = Vec::new();
        self.memory.write_to(&mut bytes).ok()?;
        Some(bytes)
    }

    fn weights(&self) -> Vec<Weights> {
        let mut out = Vec::new();
        let mut push = |net: &str, mlp: &Mlp| {
            for (l, layer) in mlp.layers.iter().enumerate() {
                let f = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
                out.push(Weights {
                    name: format!("{net}.{l}.weight"),
                    shape: vec![layer.outputs(), layer.inputs()],
                    values: f(layer.weight()),
                });
                out.push(Weights {
                    name: format!("{net}.{l}.bias"),
                    shape: vec![layer.outputs()],
                    values: f(layer.bias()),
                });
            }
        };
        match &self.brain {
            Brain::Pdqn { nets, .. } => {
                for (k, n) in nets.q.nets.iter().enumerate() {
                    push(&format!("q{k}"), n);
                }
                push("param", &nets.param.mlp);
            }
            Brain::Paddpg { nets, .. } => {
                push("actor", &nets.actor.mlp);
                push("critic", &nets.critic.mlp);
            }
        }
        out
    }
}

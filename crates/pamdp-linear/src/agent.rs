//! The paper's two-tier policy `π(a, x | s) = π^d(a | s) · π^a_θ(x | s)` with linear tiers:
//! a softmax over the preferences `h_b = ω_b · φ(s)` (Fourier features φ) and Gaussian parameters
//! `N(θ_aᵀψ_a(s), Σ_a)` (`docs/algorithms.md` §1). Bare § in this file are sections of
//! `docs/algorithms.md`.

use pamdp_core::seed::Rng;
use pamdp_core::{ActMode, ObservationError, ParamAction, ParamError, Policy, check_observation};

use crate::fourier::{FourierBasis, FourierSpec};
use crate::gaussian::{GaussianPolicy, GaussianSpec};
use crate::linear_q::LinearQ;
use crate::sarsa_lambda::{SarsaLambda, SarsaUpdateError, Transition};
use crate::softmax::{self, SoftmaxRule};

/// The softmax temperature of [`ActMode::Sampled`] outside training.
pub const SAMPLING_TEMPERATURE: f64 = 1.0;

/// The learned state of every algorithm of the paper: φ, ω, θ and the softmax rule.
///
/// For Q-PAMDP and fixed-parameter Sarsa the preferences are the action values,
/// `h_b = Q_ω(s, b)`; for direct eNAC they are preferences on the same features (§7). The agent
/// owns every buffer a decision needs, so acting allocates nothing.
#[derive(Debug, Clone)]
pub struct LinearAgent {
    basis: FourierBasis,
    omega: LinearQ,
    policy: GaussianPolicy,
    rule: SoftmaxRule,
    scratch: Scratch,
}

/// What one decision computes, kept between calls so that nothing is allocated: the current
/// observation `s` with φ(s), the next one `s'` with φ(s') for a Sarsa update, the preferences
/// and probabilities of the last observation scored, and the chosen action.
#[derive(Debug, Clone)]
struct Scratch {
    obs: Vec<f64>,
    phi: Vec<f64>,
    obs_next: Vec<f64>,
    phi_next: Vec<f64>,
    preferences: Vec<f64>,
    probabilities: Vec<f64>,
    action: ParamAction,
}

impl LinearAgent {
    /// An agent with ω = 0 (§4.5) and θ = θ0 of `policy`.
    pub fn new(features: FourierSpec, policy: GaussianSpec, rule: SoftmaxRule) -> Result<Self, ParamError> {
        let basis = FourierBasis::new(features)?;
        let policy = GaussianPolicy::new(policy)?;
        let k = policy.num_actions();
        let n = basis.len();
        let max_dim = max_param_dim(&policy);
        let obs_len = basis.input_dim().max(policy.input_dim());
        let scratch = Scratch {
            obs: vec![0.0; obs_len],
            phi: vec![0.0; n],
            obs_next: vec![0.0; obs_len],
            phi_next: vec![0.0; n],
            preferences: vec![0.0; k],
            probabilities: vec![0.0; k],
            action: ParamAction { index: 0, params: Vec::with_capacity(max_dim) },
        };
        Ok(Self { basis, omega: LinearQ::zeros(k, n), policy, rule, scratch })
    }

    /// The Fourier basis φ.
    pub fn basis(&self) -> &FourierBasis {
        &self.basis
    }

    /// The discrete tier's weights ω (action values or preferences).
    pub fn omega(&self) -> &LinearQ {
        &self.omega
    }

    /// ω, for loading trained weights.
    pub fn omega_mut(&mut self) -> &mut LinearQ {
        &mut self.omega
    }

    /// The parameter policy π^a_θ.
    pub fn policy(&self) -> &GaussianPolicy {
        &self.policy
    }

    /// π^a_θ, for loading trained weights.
    pub fn policy_mut(&mut self) -> &mut GaussianPolicy {
        &mut self.policy
    }

    /// The softmax sampling rule.
    pub fn rule(&self) -> SoftmaxRule {
        self.rule
    }

    /// The greedy action of the paper's evaluation protocol (τ = 0, Σ = 0; `docs/algorithms.md`
    /// §9.2): `argmax_b h_b` (first maximum) with the mean parameters θ_aᵀψ_a(s).
    ///
    /// # Panics
    /// If `obs` is shorter than [`Policy::observation_dim`] ([`Policy::act`] checks instead).
    pub fn act_greedy(&mut self, obs: &[f64]) -> &ParamAction {
        self.observe(obs);
        let a = softmax::greedy(&self.scratch.preferences);
        self.mean_params(a)
    }

    /// An action sampled from π(a, x | s) with softmax temperature τ.
    ///
    /// # Panics
    /// If `obs` is shorter than [`Policy::observation_dim`] ([`Policy::act`] checks instead).
    pub fn act_sampled(&mut self, obs: &[f64], tau: f64, rng: &mut Rng) -> &ParamAction {
        self.observe(obs);
        let a = self.choose(tau, rng);
        self.sample_params(a, rng)
    }

    /// Makes `obs` the current observation `s` and computes φ(s) and the preferences `h(s)`.
    pub(crate) fn observe(&mut self, obs: &[f64]) {
        self.observe_next(obs);
        self.advance();
    }

    /// Makes `obs` the next observation `s'` of a Sarsa update and computes φ(s') and `h(s')`
    /// (the preferences now belong to `s'`).
    pub(crate) fn observe_next(&mut self, obs: &[f64]) {
        let s = &mut self.scratch;
        let n = s.obs_next.len();
        s.obs_next.copy_from_slice(&obs[..n]);
        self.basis.eval(&s.obs_next, &mut s.phi_next);
        self.omega.values(&s.phi_next, &mut s.preferences);
    }

    /// `s ← s'`: the next observation becomes the current one.
    pub(crate) fn advance(&mut self) {
        let s = &mut self.scratch;
        std::mem::swap(&mut s.obs, &mut s.obs_next);
        std::mem::swap(&mut s.phi, &mut s.phi_next);
    }

    /// The current observation as the features read it.
    pub(crate) fn observation(&self) -> &[f64] {
        &self.scratch.obs
    }

    /// A discrete action from the last scored preferences at temperature τ.
    pub(crate) fn choose(&mut self, tau: f64, rng: &mut Rng) -> usize {
        let s = &mut self.scratch;
        softmax::select(self.rule, &s.preferences, tau, &mut s.probabilities, rng)
    }

    /// `(a, x)` with x sampled from π^a_θ(·|s) of the current observation.
    pub(crate) fn sample_params(&mut self, a: usize, rng: &mut Rng) -> &ParamAction {
        let s = &mut self.scratch;
        s.action.index = a;
        s.action.params.resize(self.policy.param_dim(a), 0.0);
        self.policy.sample(a, &s.obs, rng, &mut s.action.params);
        &s.action
    }

    /// `(a, θ_aᵀψ_a(s))` of the current observation.
    fn mean_params(&mut self, a: usize) -> &ParamAction {
        let s = &mut self.scratch;
        s.action.index = a;
        s.action.params.resize(self.policy.param_dim(a), 0.0);
        self.policy.mean(a, &s.obs, &mut s.action.params);
        &s.action
    }

    /// The longest parameter vector of any action.
    pub(crate) fn max_param_dim(&self) -> usize {
        max_param_dim(&self.policy)
    }

    /// The action last chosen.
    pub(crate) fn action(&self) -> &ParamAction {
        &self.scratch.action
    }

    /// One Sarsa(λ) update of ω for the transition `(s, a, r, s', a')`, with φ(s) and φ(s') and
    /// `h_{a'}(s')` as the last calls left them.
    pub(crate) fn sarsa_update(&mut self, sarsa: &mut SarsaLambda, step: SarsaStep) -> Result<(), SarsaUpdateError> {
        let s = &self.scratch;
        let t = Transition {
            phi: &s.phi,
            action: step.action,
            reward: step.reward,
            phi_next: &s.phi_next,
            action_next: step.action_next,
            terminated: step.terminated,
            truncated: step.truncated,
            frames: step.frames,
        };
        let q_next = s.preferences[step.action_next];
        sarsa.update_with_next_value(&mut self.omega, &t, q_next).map(drop)
    }

    /// Adds `∇ log π` of the current decision `(a, x)` to an eNAC rollout's sum `g`: the θ-part
    /// `∇_θ log π^a_θ(x|s)` into `g[theta_at..]`, and, with `joint`, the softmax part
    /// `(1[a = b] − π^d(b|s)) φ(s) / τ` of every action b into `g[..theta_at]` (direct eNAC, §7).
    pub(crate) fn add_grad_log(&mut self, tau: f64, joint: bool, g: &mut [f64]) {
        let s = &mut self.scratch;
        let a = s.action.index;
        let theta_at = if joint { self.omega.omega().len() } else { 0 };
        if joint {
            softmax::add_grad_log(&s.preferences, tau, a, &s.phi, &mut s.probabilities, &mut g[..theta_at]);
        }
        self.policy.add_grad_log(a, &s.obs, &s.action.params, &mut g[theta_at..]);
    }
}

/// One decision as the Sarsa update needs it, besides the features the agent holds.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SarsaStep {
    /// The action taken in s.
    pub action: usize,
    /// The reward.
    pub reward: f64,
    /// The action chosen in s'.
    pub action_next: usize,
    /// Whether the dynamics ended the episode.
    pub terminated: bool,
    /// Whether a step limit ended it.
    pub truncated: bool,
    /// The frames the decision took.
    pub frames: u32,
}

impl Policy for LinearAgent {
    fn observation_dim(&self) -> usize {
        self.scratch.obs.len()
    }

    fn num_actions(&self) -> usize {
        self.policy.num_actions()
    }

    fn param_dim(&self, a: usize) -> usize {
        self.policy.param_dim(a)
    }

    /// Greedy: [`LinearAgent::act_greedy`]; sampled: [`LinearAgent::act_sampled`] at
    /// τ = [`SAMPLING_TEMPERATURE`].
    fn act(&mut self, obs: &[f64], mode: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError> {
        check_observation(obs, self.observation_dim())?;
        let chosen = match mode {
            ActMode::Greedy => self.act_greedy(obs),
            ActMode::Sampled(rng) => self.act_sampled(obs, SAMPLING_TEMPERATURE, rng),
        };
        action.set(chosen.index, &chosen.params);
        Ok(())
    }
}

/// The longest parameter vector of any of `policy`'s actions.
fn max_param_dim(policy: &GaussianPolicy) -> usize {
    (0..policy.num_actions()).map(|a| policy.param_dim(a)).max().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use pamdp_core::seed::rng_from_seed;
    use pamdp_domains::BoxedEnv;

    use super::*;
    use crate::presets;

    fn agent(name: &str) -> (LinearAgent, BoxedEnv) {
        let p = presets::by_name(name).unwrap();
        let agent = LinearAgent::new(p.features.clone(), p.policy.clone(), p.softmax).unwrap();
        (agent, p.env.live(1))
    }

    #[test]
    fn the_initial_greedy_action_is_the_first_with_the_mean_parameters() {
        let (mut agent, mut env) = agent("platform-qpamdp-mpdqn");
        agent.check_env(env.as_ref()).unwrap();
        let obs = env.reset(None).to_vec();
        // ω = 0: all preferences tie, so the greedy action is action 0 (run) with θ0's bias 3.
        let action = agent.act_greedy(&obs);
        assert_eq!((action.index, action.params.as_slice()), (0, &[3.0][..]));
    }

    #[test]
    fn greedy_follows_the_largest_preference() {
        let (mut agent, mut env) = agent("goal-qpamdp1-orig");
        let obs = env.reset(None).to_vec();
        let n = agent.basis().len();
        agent.omega_mut().omega_mut()[2 * n] = 1.0; // the constant feature of action 2
        let action = agent.act_greedy(&obs).clone();
        assert_eq!(action.index, 2);
        assert_eq!(action.params, [-6.01], "shoot-goal 2's θ0 with g = 0 at the start");
    }

    #[test]
    fn sampled_actions_fit_the_action_space_and_repeat_for_a_seed() {
        let (mut agent, mut env) = agent("goal-qpamdp-mpdqn");
        let obs = env.reset(None).to_vec();
        let draw = |agent: &mut LinearAgent, seed| {
            let mut rng = rng_from_seed(seed);
            (0..50).map(|_| agent.act_sampled(&obs, 1.0, &mut rng).clone()).collect::<Vec<_>>()
        };
        let a = draw(&mut agent, 3);
        assert_eq!(a, draw(&mut agent, 3));
        assert_ne!(a, draw(&mut agent, 4));
        assert!(a.iter().all(|x| env.action_space().check(x).is_ok()));
        assert!((0..3).all(|b| a.iter().any(|x| x.index == b)), "τ = 1 with ω = 0 is uniform over the actions");
    }

    #[test]
    fn the_policy_interface_checks_observations_and_environments() {
        let (mut agent, mut env) = agent("goal-qpamdp1-orig");
        let mut action = ParamAction::default();
        let obs = env.reset(None).to_vec();
        agent.act(&obs, ActMode::Greedy, &mut action).unwrap();
        assert_eq!(&action, agent.act_greedy(&obs));
        let short = agent.act(&obs[..3], ActMode::Greedy, &mut action).unwrap_err();
        assert_eq!(short, ObservationError::Length { got: 3, need: 14 });
        let mut nan = obs.clone();
        nan[1] = f64::NAN;
        assert!(matches!(
            agent.act(&nan, ActMode::Greedy, &mut action),
            Err(ObservationError::NonFinite { index: 1, .. })
        ));
        let platform = presets::by_name("platform-qpamdp1-orig").unwrap().env.live(0);
        assert!(agent.check_env(platform.as_ref()).is_err());
    }
}

//! The paper's two-tier policy `π(a, x | s) = π^d(a | s) · π^a_θ(x | s)` with linear tiers:
//! softmax over `h_b = ω_b · φ(s)` (Fourier features φ) and Gaussian parameters
//! `N(θ_aᵀψ_a(s), Σ_a)` (`algorithms.md` §1).

use pamdp_core::seed::Rng;
use pamdp_core::{Env, ParamAction};

use crate::error::{LearnError, ParamError};
use crate::fourier::{FourierBasis, FourierSpec};
use crate::gaussian::{GaussianPolicy, GaussianSpec};
use crate::linear_q::LinearQ;
use crate::softmax::{self, SoftmaxRule};

/// The learned state of every algorithm of the paper: φ, ω, θ and the softmax rule.
///
/// For Q-PAMDP and fixed-parameter Sarsa, `h_b = Q_ω(s, b)`; for direct eNAC `h_b` is a
/// preference on the same features (§7). All buffers a decision needs are owned here, so
/// acting allocates nothing.
#[derive(Debug, Clone)]
pub struct LinearAgent {
    pub(crate) basis: FourierBasis,
    pub(crate) omega: LinearQ,
    pub(crate) policy: GaussianPolicy,
    pub(crate) rule: SoftmaxRule,
    pub(crate) buf: Buffers,
}

/// Per-decision scratch space.
#[derive(Debug, Clone)]
pub(crate) struct Buffers {
    pub(crate) phi: Vec<f64>,
    pub(crate) phi_next: Vec<f64>,
    pub(crate) h: Vec<f64>,
    pub(crate) probs: Vec<f64>,
    pub(crate) obs: Vec<f64>,
    pub(crate) obs_next: Vec<f64>,
    pub(crate) x: Vec<f64>,
    pub(crate) action: ParamAction,
}

impl LinearAgent {
    /// An agent with ω = 0 (§4.5) and θ = θ0 of `policy`.
    pub fn new(features: FourierSpec, policy: GaussianSpec, rule: SoftmaxRule) -> Result<Self, ParamError> {
        let basis = FourierBasis::new(features)?;
        let policy = GaussianPolicy::new(policy)?;
        let k = policy.num_actions();
        let n = basis.len();
        let max_dim = (0..k).map(|a| policy.param_dim(a)).max().unwrap_or(0);
        let obs_len = basis.input_dim().max(policy.input_dim());
        let buf = Buffers {
            phi: vec![0.0; n],
            phi_next: vec![0.0; n],
            h: vec![0.0; k],
            probs: vec![0.0; k],
            obs: vec![0.0; obs_len],
            obs_next: vec![0.0; obs_len],
            x: vec![0.0; max_dim],
            action: ParamAction { index: 0, params: Vec::with_capacity(max_dim) },
        };
        Ok(Self { basis, omega: LinearQ::zeros(k, n), policy, rule, buf })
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

    /// The number of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.policy.num_actions()
    }

    /// Checks that `env` fits the agent: same number of actions and parameter dimensions, and
    /// observations long enough for φ and ψ.
    pub fn check_env(&self, env: &dyn Env) -> Result<(), LearnError> {
        let space = env.action_space();
        let mismatch = |message: String| LearnError::Param(ParamError::new("policy", message));
        if space.num_actions() != self.num_actions() {
            return Err(mismatch(format!(
                "the policy has {} actions, the {} environment {}",
                self.num_actions(),
                env.name(),
                space.num_actions()
            )));
        }
        for a in 0..self.num_actions() {
            let dim = space.params(a).map_or(0, |b| b.dim());
            if dim != self.policy.param_dim(a) {
                return Err(mismatch(format!(
                    "action {a} has {} parameters in the policy, {} in the environment",
                    self.policy.param_dim(a),
                    dim
                )));
            }
        }
        let got = env.observation_space().dim();
        let need = self.buf.obs.len();
        if got < need {
            return Err(LearnError::ObservationLength { got, need });
        }
        Ok(())
    }

    /// Copies `obs` into the current-observation buffer.
    pub(crate) fn load_obs(&mut self, obs: &[f64]) {
        let n = self.buf.obs.len();
        self.buf.obs.copy_from_slice(&obs[..n]);
    }

    /// φ(s) and `h_b = ω_b · φ(s)` of the current observation.
    pub(crate) fn score_current(&mut self) {
        self.basis.eval(&self.buf.obs, &mut self.buf.phi);
        self.omega.values(&self.buf.phi, &mut self.buf.h);
    }

    /// φ(s') and `h` of the next observation.
    pub(crate) fn score_next(&mut self) {
        self.basis.eval(&self.buf.obs_next, &mut self.buf.phi_next);
        self.omega.values(&self.buf.phi_next, &mut self.buf.h);
    }

    /// A discrete action from the scores in the buffer at temperature τ.
    pub(crate) fn select(&mut self, tau: f64, rng: &mut Rng) -> usize {
        softmax::select(self.rule, &self.buf.h, tau, &mut self.buf.probs, rng)
    }

    /// Fills the action buffer with `(a, x)`, x sampled from π^a_θ(·|s) of the current
    /// observation.
    pub(crate) fn sample_params(&mut self, a: usize, rng: &mut Rng) {
        let dim = self.policy.param_dim(a);
        self.policy.sample(a, &self.buf.obs, rng, &mut self.buf.x[..dim]);
        self.buf.action.set(a, &self.buf.x[..dim]);
    }

    /// The greedy action of the paper's evaluation protocol (τ = 0, Σ = 0; `algorithms.md`
    /// §9.2): `argmax_b h_b` (first maximum) with the mean parameters θ_aᵀψ_a(s).
    pub fn act_greedy(&mut self, obs: &[f64]) -> &ParamAction {
        self.load_obs(obs);
        self.act_greedy_loaded()
    }

    /// [`LinearAgent::act_greedy`] for the observation already in the buffer.
    pub(crate) fn act_greedy_loaded(&mut self) -> &ParamAction {
        self.score_current();
        let a = softmax::greedy(&self.buf.h);
        let dim = self.policy.param_dim(a);
        self.policy.mean(a, &self.buf.obs, &mut self.buf.x[..dim]);
        self.buf.action.set(a, &self.buf.x[..dim]);
        &self.buf.action
    }

    /// An action sampled from π(a, x | s) with softmax temperature τ.
    pub fn act(&mut self, obs: &[f64], tau: f64, rng: &mut Rng) -> &ParamAction {
        self.load_obs(obs);
        self.score_current();
        let a = self.select(tau, rng);
        self.sample_params(a, rng);
        &self.buf.action
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::seed::rng_from_seed;

    use super::*;
    use crate::presets;

    fn agent(name: &str) -> (LinearAgent, Box<dyn Env + Send>) {
        let p = presets::by_name(name).unwrap();
        let agent = LinearAgent::new(p.features.clone(), p.policy.clone(), p.softmax).unwrap();
        (agent, p.env.build(1))
    }

    #[test]
    fn the_initial_greedy_action_is_the_first_with_the_mean_parameters() {
        let (mut agent, mut env) = agent("platform-qpamdp-mpdqn");
        agent.check_env(env.as_ref()).unwrap();
        let obs = env.reset(None).to_vec();
        // ω = 0: all scores tie, so the greedy action is action 0 (run) with θ0's bias 3.
        let action = agent.act_greedy(&obs);
        assert_eq!((action.index, action.params.as_slice()), (0, &[3.0][..]));
    }

    #[test]
    fn greedy_follows_the_largest_score() {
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
            (0..50).map(|_| agent.act(&obs, 1.0, &mut rng).clone()).collect::<Vec<_>>()
        };
        let a = draw(&mut agent, 3);
        assert_eq!(a, draw(&mut agent, 3));
        assert_ne!(a, draw(&mut agent, 4));
        assert!(a.iter().all(|x| env.action_space().check(x).is_ok()));
        assert!((0..3).all(|b| a.iter().any(|x| x.index == b)), "τ = 1 with ω = 0 is uniform over the actions");
    }

    #[test]
    fn a_mismatched_environment_is_named() {
        let (agent, _) = agent("goal-qpamdp1-orig");
        let platform = presets::by_name("platform-qpamdp1-orig").unwrap().env.build(0);
        assert!(agent.check_env(platform.as_ref()).is_err());
    }
}

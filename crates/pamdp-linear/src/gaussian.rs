//! The Gaussian parameter policy π^a_θ(x|s) = N(θ_aᵀψ_a(s), Σ_a) with fixed Σ_a
//! (`docs/algorithms.md` §1.1, the parameter tier, and §6), its sampling and its log-gradient for
//! eNAC (§5.1 step 2, §6.3). Bare § in this file are sections of `docs/algorithms.md`.
//!
//! θ is one flat vector in the references' layout (§6.4): blocks by action, each block one
//! parameter dimension after another, the features inside. Entry `(d, f)` of
//! action a's block, at `block(a).start + d·dim(ψ_a) + f`, weighs ψ_a,f in the mean of x_d.

use std::ops::Range;

use pamdp_core::normal::std_normal;
use pamdp_core::seed::Rng;
use serde::{Deserialize, Serialize};

use crate::param_features::ParamFeatures;
use pamdp_core::ParamError;

/// How an action's constant v_a is used when sampling (§6.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseConstant {
    /// v_a is the standard deviation σ of every parameter dimension (the code's 1-d parameters).
    Std,
    /// v_a is the variance: Σ_a = v_a·I, σ = √v_a (the code's 2-d kick-to).
    Variance,
}

impl NoiseConstant {
    /// The sampling standard deviation σ for the constant `v`.
    fn sigma(self, v: f64) -> f64 {
        match self {
            Self::Std => v,
            Self::Variance => v.sqrt(),
        }
    }
}

/// Which log-gradient eNAC gets (§6.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScoreForm {
    /// `(x − μ) ψ / v_a`, as both references compute it, whatever v_a means: the true score only
    /// where v_a is the variance, σ × the true score where it is the std.
    #[default]
    Code,
    /// The true Gaussian score `∇_θ log N(x; θᵀψ, σ²I) = (x − μ) ψ / σ²`.
    TrueGaussian,
}

/// One action's parameter policy: x ∈ R^{param_dim}, x_d ~ N(θ_{a,d}ᵀψ_a(s), σ²), σ from
/// `constant` v_a as `constant_is` says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActionPolicySpec {
    /// The features ψ_a.
    pub features: ParamFeatures,
    /// The parameter's dimension m_a (2 for kick-to, 1 otherwise).
    pub param_dim: usize,
    /// The code's noise constant v_a (> 0).
    pub constant: f64,
    /// Whether v_a is the standard deviation or the variance when sampling.
    pub constant_is: NoiseConstant,
}

impl ActionPolicySpec {
    /// The number of weights in θ_a: m_a · dim(ψ_a).
    fn theta_len(&self) -> usize {
        self.param_dim * self.features.dim()
    }

    /// Rejects a zero dimension and a constant that is not a positive finite number.
    fn validate(&self, index: usize) -> Result<(), ParamError> {
        if self.param_dim == 0 {
            return Err(ParamError::new(format!("actions[{index}].param_dim"), "must be at least 1"));
        }
        if !(self.constant.is_finite() && self.constant > 0.0) {
            let message = format!("must be a positive finite number, got {}", self.constant);
            return Err(ParamError::new(format!("actions[{index}].constant"), message));
        }
        Ok(())
    }
}

/// A whole Gaussian parameter policy: one [`ActionPolicySpec`] per discrete action, the score
/// form eNAC uses, and the initial weights θ0 in the flat layout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianSpec {
    /// The actions' policies, by discrete action index.
    pub actions: Vec<ActionPolicySpec>,
    /// The log-gradient form (default [`ScoreForm::Code`]).
    #[serde(default)]
    pub score: ScoreForm,
    /// θ0, of length [`theta_len`](Self::theta_len).
    pub theta0: Vec<f64>,
}

impl GaussianSpec {
    /// Checks the definition: at least one action, every `param_dim ≥ 1`, every constant positive
    /// and finite, θ0 of the right length and finite. The error names the field, e.g.
    /// `actions[1].constant` or `theta0`.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.actions.is_empty() {
            return Err(ParamError::new("actions", "at least one action is needed"));
        }
        for (i, action) in self.actions.iter().enumerate() {
            action.validate(i)?;
        }
        if self.theta0.len() != self.theta_len() {
            let message = format!("has {} entries, the actions need {}", self.theta0.len(), self.theta_len());
            return Err(ParamError::new("theta0", message));
        }
        check_finite("theta0", &self.theta0)
    }

    /// |θ| = Σ_a m_a · dim(ψ_a).
    pub fn theta_len(&self) -> usize {
        self.actions.iter().map(ActionPolicySpec::theta_len).sum()
    }
}

/// A `ParamError` at `name[i]` for the first non-finite entry.
fn check_finite(name: &str, values: &[f64]) -> Result<(), ParamError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ParamError::new(format!("{name}[{i}]"), format!("must be finite, got {}", values[i]))),
        None => Ok(()),
    }
}

/// π^a_θ(x|s) = N(θ_aᵀψ_a(s), Σ_a): θ in the references' flat layout (§6.4):
/// blocks by action, each block one parameter dimension after another, features inside.
///
/// The evaluation methods allocate nothing (ψ goes into a stack buffer of
/// [`ParamFeatures::MAX_DIM`]). Their preconditions (`a < num_actions()`, observation of at
/// least the action's `input_dim`, output lengths) are checked by panicking: callers validate
/// once, up front.
#[derive(Debug, Clone)]
pub struct GaussianPolicy {
    spec: GaussianSpec,
    theta: Vec<f64>,
    /// `starts[a]..starts[a + 1]` is θ_a.
    starts: Vec<usize>,
    /// Sampling std σ_a.
    sigma: Vec<f64>,
    /// The score's divisor: v_a ([`ScoreForm::Code`]) or σ_a² ([`ScoreForm::TrueGaussian`]).
    score_divisor: Vec<f64>,
    input_dim: usize,
}

impl GaussianPolicy {
    /// A policy with θ ← `spec.theta0`, after [`GaussianSpec::validate`].
    pub fn new(spec: GaussianSpec) -> Result<Self, ParamError> {
        spec.validate()?;
        let mut starts = vec![0];
        starts.extend(spec.actions.iter().scan(0, |end, a| {
            *end += a.theta_len();
            Some(*end)
        }));
        let sigma: Vec<f64> = spec.actions.iter().map(|a| a.constant_is.sigma(a.constant)).collect();
        let score_divisor = spec
            .actions
            .iter()
            .zip(&sigma)
            .map(|(a, s)| match spec.score {
                ScoreForm::Code => a.constant,
                ScoreForm::TrueGaussian => s * s,
            })
            .collect();
        let input_dim = spec.actions.iter().map(|a| a.features.input_dim()).max().unwrap_or(0);
        Ok(Self { theta: spec.theta0.clone(), spec, starts, sigma, score_divisor, input_dim })
    }

    /// The definition the policy was built from (its `theta0` is the initial θ, not the current).
    pub fn spec(&self) -> &GaussianSpec {
        &self.spec
    }

    /// The current flat θ.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// The current flat θ, for in-place updates (`θ ← θ + β w`).
    pub fn theta_mut(&mut self) -> &mut [f64] {
        &mut self.theta
    }

    /// Replaces θ; it must have [`GaussianSpec::theta_len`] finite entries (error field `theta`).
    pub fn set_theta(&mut self, theta: &[f64]) -> Result<(), ParamError> {
        if theta.len() != self.theta.len() {
            let message = format!("has {} entries, the policy has {}", theta.len(), self.theta.len());
            return Err(ParamError::new("theta", message));
        }
        check_finite("theta", theta)?;
        self.theta.copy_from_slice(theta);
        Ok(())
    }

    /// The number of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.spec.actions.len()
    }

    /// m_a, the dimension of action `a`'s parameter. Panics if `a ≥ num_actions()`.
    pub fn param_dim(&self, a: usize) -> usize {
        self.spec.actions[a].param_dim
    }

    /// θ_a's indices in the flat θ. Panics if `a ≥ num_actions()`.
    pub fn block(&self, a: usize) -> Range<usize> {
        self.starts[a]..self.starts[a + 1]
    }

    /// The observation length the features read: the largest over the actions.
    pub fn input_dim(&self) -> usize {
        self.input_dim
    }

    /// ψ_a(obs) into a stack buffer, with its length.
    fn psi(&self, a: usize, obs: &[f64]) -> ([f64; ParamFeatures::MAX_DIM], usize) {
        let features = self.spec.actions[a].features;
        let k = features.dim();
        let mut psi = [0.0; ParamFeatures::MAX_DIM];
        features.eval(obs, &mut psi[..k]);
        (psi, k)
    }

    /// μ_d = θ_{a,d}ᵀψ for dimension `d` of action `a`.
    fn mean_dim(&self, a: usize, d: usize, psi: &[f64]) -> f64 {
        let start = self.starts[a] + d * psi.len();
        self.theta[start..start + psi.len()].iter().zip(psi).fold(0.0, |acc, (t, p)| acc + t * p)
    }

    /// The mean θ_aᵀψ_a(s) into `out` (length `param_dim(a)`). Allocates nothing.
    ///
    /// # Panics
    /// If `a ≥ num_actions()`, `obs` is shorter than action a's features read, or `out` has the
    /// wrong length.
    pub fn mean(&self, a: usize, obs: &[f64], out: &mut [f64]) {
        assert_eq!(out.len(), self.param_dim(a), "mean output length of action {a}");
        let (psi, k) = self.psi(a, obs);
        for (d, o) in out.iter_mut().enumerate() {
            *o = self.mean_dim(a, d, &psi[..k]);
        }
    }

    /// Draws x ~ π^a_θ(·|s) into `out` (length `param_dim(a)`): `μ_d + σ_a·Z_d`, one
    /// standard normal draw ([`std_normal`]) per dimension in dimension order; σ_a = v_a
    /// ([`NoiseConstant::Std`]) or √v_a ([`NoiseConstant::Variance`]). The sample is not
    /// clipped. Allocates nothing.
    ///
    /// # Panics
    /// As [`mean`](Self::mean).
    pub fn sample(&self, a: usize, obs: &[f64], rng: &mut Rng, out: &mut [f64]) {
        self.mean(a, obs, out);
        let sigma = self.sigma[a];
        for o in out.iter_mut() {
            *o += sigma * std_normal(rng);
        }
    }

    /// ∇_θ log π^a_θ(x|s) in the form of the spec's [`ScoreForm`], full θ length: zero outside
    /// `block(a)`, entry (d, f) inside it `((x_d − μ_d)·ψ_f) / v_a` (Code) or `/ σ_a²`
    /// (TrueGaussian). `x` is the unclipped sample. Allocates nothing.
    ///
    /// # Panics
    /// If `a ≥ num_actions()`, `obs` is too short, `x.len() != param_dim(a)` or `out.len()` is
    /// not the θ length.
    pub fn grad_log(&self, a: usize, obs: &[f64], x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        self.add_grad_log(a, obs, x, out);
    }

    /// `acc += ∇_θ log π^a_θ(x|s)` (see [`grad_log`](Self::grad_log)), touching only `block(a)`:
    /// eNAC's per-episode sum g_i. Allocates nothing.
    ///
    /// # Panics
    /// As [`grad_log`](Self::grad_log).
    pub fn add_grad_log(&self, a: usize, obs: &[f64], x: &[f64], acc: &mut [f64]) {
        assert_eq!(acc.len(), self.theta.len(), "log-gradient length");
        assert_eq!(x.len(), self.param_dim(a), "parameter length of action {a}");
        let (psi, k) = self.psi(a, obs);
        let psi = &psi[..k];
        let divisor = self.score_divisor[a];
        for (d, &xd) in x.iter().enumerate() {
            let residual = xd - self.mean_dim(a, d, psi);
            let start = self.starts[a] + d * k;
            for (g, p) in acc[start..start + k].iter_mut().zip(psi) {
                *g += residual * p / divisor;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param_features::{goal_policy, platform_policy};
    use pamdp_core::seed::rng_from_seed;

    /// A Goal state: keeper (14, 1), ball (6, 3).
    fn goal_state() -> [f64; 14] {
        let mut s = [0.0; 14];
        (s[5], s[6], s[10], s[11]) = (14.0, 1.0, 6.0, 3.0);
        s
    }

    /// An observation of the right kind for `features`.
    fn obs_for(features: ParamFeatures) -> Vec<f64> {
        match features {
            ParamFeatures::PlatformOrig => vec![510.0, 40.0, 700.0, -12.0],
            ParamFeatures::PlatformGym => vec![0.3, 0.4, 0.2, 0.7, 1.0, 0.18, 1.0, 0.46, 0.0],
            _ => goal_state().to_vec(),
        }
    }

    /// A one-action spec with a non-trivial θ0.
    fn single(features: ParamFeatures, param_dim: usize, constant_is: NoiseConstant, score: ScoreForm) -> GaussianSpec {
        let action = ActionPolicySpec { features, param_dim, constant: 0.04, constant_is };
        let theta0 = (0..action.theta_len()).map(|i| 0.3 - 0.1 * i as f64).collect();
        GaussianSpec { actions: vec![action], score, theta0 }
    }

    const ALL_FEATURES: [ParamFeatures; 5] = [
        ParamFeatures::GoalKick5,
        ParamFeatures::GoalKick7,
        ParamFeatures::GoalShoot,
        ParamFeatures::PlatformOrig,
        ParamFeatures::PlatformGym,
    ];

    /// log N(x; θᵀψ, σ²I) up to its constant.
    fn log_density(policy: &GaussianPolicy, obs: &[f64], x: &[f64]) -> f64 {
        let mut mu = vec![0.0; x.len()];
        policy.mean(0, obs, &mut mu);
        let sigma = policy.sigma[0];
        x.iter().zip(&mu).map(|(x, m)| -(x - m).powi(2) / (2.0 * sigma * sigma)).sum()
    }

    /// ∂ log N / ∂θ_i by central differences.
    fn numeric_derivative(policy: &mut GaussianPolicy, obs: &[f64], x: &[f64], i: usize) -> f64 {
        let h = 1e-6;
        let t = policy.theta()[i];
        policy.theta_mut()[i] = t + h;
        let up = log_density(policy, obs, x);
        policy.theta_mut()[i] = t - h;
        let down = log_density(policy, obs, x);
        policy.theta_mut()[i] = t;
        (up - down) / (2.0 * h)
    }

    #[test]
    fn true_gaussian_score_matches_finite_differences() {
        for features in ALL_FEATURES {
            for (m, constant_is) in [(1, NoiseConstant::Std), (2, NoiseConstant::Variance), (2, NoiseConstant::Std)] {
                let mut policy =
                    GaussianPolicy::new(single(features, m, constant_is, ScoreForm::TrueGaussian)).unwrap();
                let obs = obs_for(features);
                let mut mu = vec![0.0; m];
                policy.mean(0, &obs, &mut mu);
                let x: Vec<f64> = mu.iter().enumerate().map(|(d, v)| v + 0.05 - 0.08 * d as f64).collect();
                let mut grad = vec![0.0; policy.theta().len()];
                policy.grad_log(0, &obs, &x, &mut grad);
                for (i, g) in grad.iter().enumerate() {
                    let numeric = numeric_derivative(&mut policy, &obs, &x, i);
                    let tol = 1e-5 * g.abs().max(1.0);
                    assert!((g - numeric).abs() < tol, "{features:?} {constant_is:?} θ[{i}]: {g} vs {numeric}");
                }
            }
        }
    }

    #[test]
    fn code_score_is_residual_times_psi_over_v() {
        let spec = platform_policy(ParamFeatures::PlatformOrig);
        let policy = GaussianPolicy::new(spec).unwrap();
        let obs = [510.0, 40.0, 700.0, -12.0];
        let psi = [1.0, 530.0 / 1055.0, 0.4, 700.0 / 1035.0, 18.0 / 60.0, 1.0, 0.0, 1.0, 0.0, 0.0];
        let mut grad = [7.0; 30];
        // leap: μ = 400 (bias only), v = 0.01; x − μ = 0.5 → 50·ψ.
        policy.grad_log(2, &obs, &[400.5], &mut grad);
        assert_eq!(grad[..20], [0.0; 20]);
        for (g, p) in grad[20..].iter().zip(psi) {
            assert!((g - 50.0 * p).abs() < 1e-12, "{g} vs {}", 50.0 * p);
        }
    }

    #[test]
    fn code_score_of_kick_to_divides_by_the_variance() {
        let policy = GaussianPolicy::new(goal_policy(ParamFeatures::GoalKick5)).unwrap();
        let s = goal_state();
        let mut mu = [0.0; 2];
        policy.mean(0, &s, &mut mu);
        // ψ = (1, 6, 3, −0.8·…): b − k = (−8, 2).
        let n = 68f64.sqrt();
        let psi = [1.0, 6.0, 3.0, -8.0 / n, 2.0 / n];
        assert!((mu[0] - (2.5 + 6.0 + 1.25 * psi[3])).abs() < 1e-12);
        assert!((mu[1] - (2.5 + (5.0 / 3.0) * psi[4])).abs() < 1e-12);
        let mut grad = [0.0; 14];
        policy.grad_log(0, &s, &[mu[0] + 0.02, mu[1] - 0.03], &mut grad);
        for f in 0..5 {
            assert!((grad[f] - 2.0 * psi[f]).abs() < 1e-12);
            assert!((grad[5 + f] + 3.0 * psi[f]).abs() < 1e-12);
        }
        assert_eq!(grad[10..], [0.0; 4]);
    }

    #[test]
    fn add_grad_log_accumulates() {
        let policy = GaussianPolicy::new(goal_policy(ParamFeatures::GoalKick5)).unwrap();
        let s = goal_state();
        let (mut one, mut acc) = ([0.0; 14], [1.0; 14]);
        policy.grad_log(1, &s, &[6.5], &mut one);
        policy.add_grad_log(1, &s, &[6.5], &mut acc);
        policy.add_grad_log(1, &s, &[6.5], &mut acc);
        for (o, a) in one.iter().zip(acc) {
            assert_eq!(a, 1.0 + o + o);
        }
        assert_eq!(policy.block(1), 10..12);
    }

    #[test]
    fn sample_moments_match_mean_and_sigma() {
        let goal = goal_policy(ParamFeatures::GoalKick5);
        let platform = platform_policy(ParamFeatures::PlatformGym);
        for (spec, a, sigma) in [(&goal, 0, 0.1), (&goal, 1, 0.01), (&platform, 1, 0.1), (&platform, 2, 0.01)] {
            let policy = GaussianPolicy::new(spec.clone()).unwrap();
            let obs = obs_for(spec.actions[a].features);
            let m = policy.param_dim(a);
            let mut mu = vec![0.0; m];
            policy.mean(a, &obs, &mut mu);
            let mut rng = rng_from_seed(11);
            let n = 100_000;
            let (mut sum, mut sq) = (vec![0.0; m], vec![0.0; m]);
            let mut x = vec![0.0; m];
            for _ in 0..n {
                policy.sample(a, &obs, &mut rng, &mut x);
                for d in 0..m {
                    sum[d] += x[d] - mu[d];
                    sq[d] += (x[d] - mu[d]).powi(2);
                }
            }
            for d in 0..m {
                let mean_offset = sum[d] / n as f64;
                let std = (sq[d] / n as f64 - mean_offset * mean_offset).sqrt();
                assert!(mean_offset.abs() < 5.0 * sigma / (n as f64).sqrt(), "action {a} dim {d}: {mean_offset}");
                assert!((std / sigma - 1.0).abs() < 0.01, "action {a} dim {d}: std {std} vs {sigma}");
            }
        }
    }

    #[test]
    fn sampling_is_deterministic_for_a_seed() {
        let policy = GaussianPolicy::new(goal_policy(ParamFeatures::GoalKick7)).unwrap();
        let draws = |seed| {
            let mut rng = rng_from_seed(seed);
            let mut x = [0.0; 2];
            (0..20)
                .map(|_| {
                    policy.sample(0, &goal_state(), &mut rng, &mut x);
                    x
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(draws(5), draws(5));
        assert_ne!(draws(5), draws(6));
    }

    #[test]
    fn invalid_specs_name_the_field() {
        let field = |spec: GaussianSpec| spec.validate().unwrap_err().field;
        let mut spec = goal_policy(ParamFeatures::GoalKick5);
        spec.actions[1].constant = 0.0;
        assert_eq!(field(spec.clone()), "actions[1].constant");
        spec.actions[1].constant = f64::NAN;
        assert_eq!(field(spec), "actions[1].constant");
        let mut spec = platform_policy(ParamFeatures::PlatformOrig);
        spec.actions[2].param_dim = 0;
        assert_eq!(field(spec), "actions[2].param_dim");
        let mut spec = platform_policy(ParamFeatures::PlatformOrig);
        spec.theta0.pop();
        assert_eq!(GaussianPolicy::new(spec).unwrap_err().field, "theta0");
        let mut spec = platform_policy(ParamFeatures::PlatformGym);
        spec.theta0[4] = f64::INFINITY;
        assert_eq!(field(spec), "theta0[4]");
        let spec = GaussianSpec { actions: vec![], score: ScoreForm::Code, theta0: vec![] };
        assert_eq!(field(spec), "actions");
    }

    #[test]
    fn set_theta_checks_length_and_values() {
        let mut policy = GaussianPolicy::new(platform_policy(ParamFeatures::PlatformGym)).unwrap();
        assert_eq!(policy.set_theta(&[0.0; 29]).unwrap_err().field, "theta");
        assert_eq!(policy.set_theta(&[f64::NAN; 30]).unwrap_err().field, "theta[0]");
        policy.set_theta(&[0.5; 30]).unwrap();
        assert_eq!(policy.theta(), [0.5; 30]);
        assert_eq!(policy.spec().theta0[0], 3.0, "the spec keeps θ0");
    }

    #[test]
    fn layout_and_dimensions() {
        let policy = GaussianPolicy::new(goal_policy(ParamFeatures::GoalKick5)).unwrap();
        assert_eq!(policy.num_actions(), 3);
        assert_eq!([0, 1, 2].map(|a| policy.block(a)), [0..10, 10..12, 12..14]);
        assert_eq!([0, 1, 2].map(|a| policy.param_dim(a)), [2, 1, 1]);
        assert_eq!(policy.input_dim(), 14);
        assert_eq!(GaussianPolicy::new(platform_policy(ParamFeatures::PlatformOrig)).unwrap().input_dim(), 4);
    }

    #[test]
    fn spec_serde_round_trip_and_strictness() {
        let spec = goal_policy(ParamFeatures::GoalKick5);
        let json = serde_json::to_string(&spec).unwrap();
        assert!(json.contains("\"constant_is\":\"variance\"") && json.contains("\"score\":\"code\""));
        assert_eq!(serde_json::from_str::<GaussianSpec>(&json).unwrap(), spec);
        let defaulted = json.replace("\"score\":\"code\",", "");
        assert_eq!(serde_json::from_str::<GaussianSpec>(&defaulted).unwrap().score, ScoreForm::Code);
        let extra = json.replace("\"score\"", "\"extra\":1,\"score\"");
        assert!(serde_json::from_str::<GaussianSpec>(&extra).is_err());
        let true_score: ScoreForm = serde_json::from_str("\"true-gaussian\"").unwrap();
        assert_eq!(true_score, ScoreForm::TrueGaussian);
    }
}

//! The P-UPDATE: episodic Natural Actor-Critic (eNAC) in its regression form, as the reference
//! code bases implement it (`docs/algorithms.md` §5 and §7): the rollouts that make a batch
//! ([`EnacUpdate`]), the regression ([`EnacBatch`]) and the step ([`apply_step`]).
//!
//! After N rollouts with the discrete policy frozen, each rollout i gives its summed log-gradient
//! `g_i = Σ_t ∇_θ log π_θ(x_t|s_t)`, its start-state features φ0(s0_i) and its undiscounted return
//! `R_i`. The rows `Ψ_i = [g_iᵀ, φ0(s0_i)ᵀ]` are regressed on R by the Moore–Penrose
//! pseudo-inverse, `[w; v] = pinv(Ψ)·R` (the minimum-norm least-squares solution, no ridge); `w`
//! is the natural-gradient estimate and `θ ← θ + β·w` (w normalised first where asked).
//!
//! Ψ is structurally rank-deficient in both domains (§5.3), so the pseudo-inverse's cut-off
//! matters; the solver is [`crate::lstsq`]. Bare § in this file are sections of
//! `docs/algorithms.md`.

use pamdp_core::seed::Rng;
use pamdp_core::{Env, EpisodeStats, ParamAction, ParamError, rollout};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::episode::EpisodeError;
pub use crate::lstsq::NUMPY_RCOND;
use crate::lstsq::{LstsqError, MinNormSolution, check_len, check_rcond, min_norm_lstsq_svd};
use crate::temperature::Temperature;

/// The eNAC hyper-parameters (§5.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnacParams {
    /// N, the rollouts per update (50 in every reference setting).
    pub rollouts: usize,
    /// β, the step size of `θ ← θ + β·w`.
    pub step_size: f64,
    /// Whether to use `w/‖w‖` instead of w (when ‖w‖ > 0).
    pub normalise: bool,
    /// The relative SVD cut-off: singular values `≤ rcond·σ_max` are treated as zero.
    pub rcond: f64,
}

impl EnacParams {
    /// The Goal setting of both code bases: N = 50, β = 0.1, normalised.
    pub fn goal() -> Self {
        Self { rollouts: 50, step_size: 0.1, normalise: true, rcond: NUMPY_RCOND }
    }

    /// The Platform setting of both code bases: N = 50, β = 1, not normalised.
    pub fn platform() -> Self {
        Self { rollouts: 50, step_size: 1.0, normalise: false, rcond: NUMPY_RCOND }
    }

    /// Checks N ≥ 1, β finite and > 0, and rcond finite in [0, 1).
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.rollouts == 0 {
            return Err(ParamError::new("rollouts", "must be at least 1"));
        }
        if !(self.step_size.is_finite() && self.step_size > 0.0) {
            return Err(ParamError::new("step_size", format!("must be finite and > 0, got {}", self.step_size)));
        }
        check_rcond(self.rcond)
            .map_err(|_| ParamError::new("rcond", format!("must be finite and in [0, 1), got {}", self.rcond)))
    }
}

/// φ0(s0), the start-state baseline features (§5.1, step 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaselineFeatures {
    /// φ0 = (1) (Platform).
    Constant,
    /// φ0 = (1, p_y, p_y²) with p_y = s0\[1\], the player's initial y, unscaled (Goal).
    GoalPlayerY,
}

impl BaselineFeatures {
    /// |φ0|, the number of baseline columns.
    pub fn dim(self) -> usize {
        match self {
            Self::Constant => 1,
            Self::GoalPlayerY => 3,
        }
    }

    /// Writes φ0(s0) into `out`.
    ///
    /// # Panics
    /// If `out.len() != self.dim()`, or for [`BaselineFeatures::GoalPlayerY`] if `s0` has fewer
    /// than 2 entries.
    pub fn eval(self, s0: &[f64], out: &mut [f64]) {
        assert_eq!(out.len(), self.dim(), "baseline feature output length");
        match self {
            Self::Constant => out[0] = 1.0,
            Self::GoalPlayerY => {
                let py = s0[1];
                out.copy_from_slice(&[1.0, py, py * py]);
            }
        }
    }
}

/// One eNAC batch: rows Ψ_i = [g_iᵀ, φ0(s0_i)ᵀ] and returns R_i; buffers reused between updates.
#[derive(Debug, Clone)]
pub struct EnacBatch {
    /// |θ|, the length of each g_i.
    n_theta: usize,
    /// The φ0 of the start states.
    baseline: BaselineFeatures,
    /// N, the intended number of rows (also the reserved capacity).
    rollouts: usize,
    /// Ψ, row-major, `len() × (n_theta + baseline.dim())`.
    psi: Vec<f64>,
    /// R, one undiscounted return per row.
    returns: Vec<f64>,
}

impl EnacBatch {
    /// An empty batch for |θ| = `n_theta`, reserving room for `rollouts` rows.
    pub fn new(n_theta: usize, baseline: BaselineFeatures, rollouts: usize) -> Self {
        let cols = n_theta + baseline.dim();
        Self {
            n_theta,
            baseline,
            rollouts,
            psi: Vec::with_capacity(rollouts * cols),
            returns: Vec::with_capacity(rollouts),
        }
    }

    /// Removes every row, keeping the buffers.
    pub fn clear(&mut self) {
        self.psi.clear();
        self.returns.clear();
    }

    /// The number of rows (rollouts) pushed so far.
    pub fn len(&self) -> usize {
        self.returns.len()
    }

    /// Whether no row has been pushed.
    pub fn is_empty(&self) -> bool {
        self.returns.is_empty()
    }

    /// Whether the batch holds at least the `rollouts` rows it was made for.
    pub fn is_full(&self) -> bool {
        self.len() >= self.rollouts
    }

    /// |θ|.
    pub fn n_theta(&self) -> usize {
        self.n_theta
    }

    /// The columns of Ψ, |θ| + |φ0|.
    pub fn cols(&self) -> usize {
        self.n_theta + self.baseline.dim()
    }

    /// Ψ so far, row-major `len() × cols()`.
    pub fn psi(&self) -> &[f64] {
        &self.psi
    }

    /// R so far.
    pub fn returns(&self) -> &[f64] {
        &self.returns
    }

    /// Adds one rollout: g = Σ_t ∇θ log π (length n_theta), its start state, its undiscounted return.
    ///
    /// Pushing more than `rollouts` rows is allowed (the buffers grow). Allocates nothing within
    /// the reserved `rollouts` rows.
    ///
    /// # Panics
    /// If `g.len() != n_theta`, or if `s0` is too short for the baseline features.
    pub fn push(&mut self, g: &[f64], s0: &[f64], ret: f64) {
        assert_eq!(g.len(), self.n_theta, "eNAC log-gradient length");
        let start = self.psi.len() + self.n_theta;
        self.psi.extend_from_slice(g);
        self.psi.resize(start + self.baseline.dim(), 0.0);
        self.baseline.eval(s0, &mut self.psi[start..]);
        self.returns.push(ret);
    }

    /// Adds a complete row `[g, φ0(s0)]` of Ψ (as [`EnacBatch::psi`] lists it) with its return.
    ///
    /// # Panics
    /// If `row.len() != cols()`.
    pub fn push_row(&mut self, row: &[f64], ret: f64) {
        assert_eq!(row.len(), self.cols(), "eNAC row length");
        self.psi.extend_from_slice(row);
        self.returns.push(ret);
    }

    /// `[w; v] = pinv(Ψ)·R` with its singular values and rank.
    pub fn solve(&self, rcond: f64) -> Result<MinNormSolution, LstsqError> {
        min_norm_lstsq_svd(&self.psi, self.len(), self.cols(), &self.returns, rcond)
    }

    /// w = first n_theta entries of pinv(Ψ)·R (minimum-norm least squares, no ridge).
    ///
    /// The regression allocates its own workspace (see [`crate::lstsq::min_norm_lstsq`]); `w` must have
    /// length n_theta.
    pub fn natural_gradient(&self, rcond: f64, w: &mut [f64]) -> Result<(), LstsqError> {
        check_len("natural gradient output", self.n_theta, w.len())?;
        let solution = self.solve(rcond)?;
        w.copy_from_slice(&solution.x[..self.n_theta]);
        Ok(())
    }
}

/// Why a rollout or an eNAC update failed; the batch and θ were left as they were.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnacError {
    /// A rollout's summed log-policy gradient has a NaN or infinite entry.
    #[error("entry {index} of the rollout's log-policy gradient is not finite")]
    NonFiniteLogGradient {
        /// The first offending entry.
        index: usize,
    },
    /// The regression failed (a non-finite solution included).
    #[error(transparent)]
    Solve(#[from] LstsqError),
}

/// Which log-gradient a rollout sums (§5, §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gradient {
    /// θ only (Q-PAMDP's P-UPDATE): `g` has θ's length.
    Theta,
    /// ω and θ jointly (direct eNAC): `g = [ω-part (K·|φ|), θ-part]`.
    Joint,
}

/// The batch of rollouts an eNAC update is computed from, as it is collected: ω frozen, one
/// rollout after another at the temperatures of `temperature` (reset for every batch, cooled after
/// each rollout), until `rollouts` rows are in. All buffers are allocated once.
#[derive(Debug, Clone)]
pub struct EnacUpdate {
    params: EnacParams,
    gradient: Gradient,
    temperature: Temperature,
    tau: f64,
    batch: EnacBatch,
    g: Vec<f64>,
    s0: Vec<f64>,
    w: Vec<f64>,
    action: ParamAction,
}

/// The rows of a batch collected so far and the temperature of the next rollout: what an update
/// in progress carries over between training calls and in saved agents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnacBatchState {
    /// The softmax temperature of the next rollout.
    pub tau: f64,
    /// Ψ so far, row-major.
    pub psi: Vec<f64>,
    /// R so far.
    pub returns: Vec<f64>,
}

impl EnacUpdate {
    /// Buffers for a gradient of length `n` (θ's, or ω's and θ's), with `agent`'s observation
    /// length for the start states; `params` must have been validated.
    pub fn new(
        params: EnacParams,
        baseline: BaselineFeatures,
        gradient: Gradient,
        temperature: Temperature,
        n: usize,
        agent: &LinearAgent,
    ) -> Self {
        Self {
            params,
            gradient,
            temperature,
            tau: temperature.start,
            batch: EnacBatch::new(n, baseline, params.rollouts),
            g: vec![0.0; n],
            s0: vec![0.0; agent.observation().len()],
            w: vec![0.0; n],
            action: ParamAction { index: 0, params: Vec::with_capacity(agent.max_param_dim()) },
        }
    }

    /// One rollout with ω frozen and no learning at the current temperature: its summed
    /// log-gradient, start state and undiscounted return become the batch's next row.
    pub(crate) fn rollout(
        &mut self,
        agent: &mut LinearAgent,
        env: &mut dyn Env,
        rng: &mut Rng,
    ) -> Result<EpisodeStats, EpisodeError> {
        let (joint, tau) = (self.gradient == Gradient::Joint, self.tau);
        let Self { g, s0, action, .. } = self;
        g.fill(0.0);
        let mut start = true;
        let stats = rollout(env, None, action, |obs, action| {
            agent.observe(obs);
            if start {
                s0.copy_from_slice(agent.observation());
                start = false;
            }
            let a = agent.choose(tau, rng);
            let chosen = agent.sample_params(a, rng);
            action.set(chosen.index, &chosen.params);
            agent.add_grad_log(tau, joint, g);
        })?;
        if let Some(index) = self.g.iter().position(|v| !v.is_finite()) {
            return Err(EpisodeError::update("eNAC rollout", EnacError::NonFiniteLogGradient { index }));
        }
        self.batch.push(&self.g, &self.s0, stats.ret);
        self.tau *= self.temperature.cooling;
        Ok(stats)
    }

    /// Whether the batch holds its `rollouts` rows, so the update can be computed.
    pub fn is_full(&self) -> bool {
        self.batch.is_full()
    }

    /// The natural gradient `w` of the full batch (the batch is kept until
    /// [`EnacUpdate::start_batch`]).
    pub fn natural_gradient(&mut self) -> Result<&[f64], EnacError> {
        self.batch.natural_gradient(self.params.rcond, &mut self.w)?;
        Ok(&self.w)
    }

    /// Forgets the rows and resets the temperature: the next rollout starts a new batch.
    pub fn start_batch(&mut self) {
        self.batch.clear();
        self.tau = self.temperature.start;
    }

    /// The batch in progress.
    pub fn state(&self) -> EnacBatchState {
        EnacBatchState { tau: self.tau, psi: self.batch.psi().to_vec(), returns: self.batch.returns().to_vec() }
    }

    /// Continues the batch `state`; fails (naming the field) if its rows do not fit this batch.
    pub fn restore(&mut self, state: &EnacBatchState) -> Result<(), ParamError> {
        let cols = self.batch.cols();
        let rows = state.returns.len();
        if state.psi.len() != rows * cols || rows > self.params.rollouts {
            return Err(ParamError::new(
                "psi",
                format!(
                    "has {} values for {rows} rows; a batch holds at most {} rows of {cols}",
                    state.psi.len(),
                    self.params.rollouts
                ),
            ));
        }
        if let Some(i) = state.psi.iter().chain(&state.returns).position(|v| !v.is_finite()) {
            return Err(ParamError::new("psi", format!("value {i} of the batch is not finite")));
        }
        if !(state.tau.is_finite() && state.tau >= 0.0) {
            return Err(ParamError::new("tau", format!("must be finite and ≥ 0, got {}", state.tau)));
        }
        self.batch.clear();
        for (row, &ret) in state.psi.chunks_exact(cols).zip(&state.returns) {
            self.batch.push_row(row, ret);
        }
        self.tau = state.tau;
        Ok(())
    }
}

/// θ ← θ + β·w (w normalised first when asked and ‖w‖ > 0). Returns the norm of the step
/// actually added, β·‖w‖ (β when normalised, 0 for w = 0).
///
/// Normalising divides each entry by ‖w‖ (as `w/‖w‖` does), then the step adds `β·ŵ_i`.
///
/// # Panics
/// If `theta` and `w` differ in length.
pub fn apply_step(theta: &mut [f64], w: &[f64], params: &EnacParams) -> f64 {
    assert_eq!(theta.len(), w.len(), "θ and w lengths");
    let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let beta = params.step_size;
    if params.normalise && norm > 0.0 {
        theta.iter_mut().zip(w).for_each(|(t, &x)| *t += beta * (x / norm));
        beta
    } else {
        theta.iter_mut().zip(w).for_each(|(t, &x)| *t += beta * x);
        beta * norm
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn batch_rows_are_g_then_baseline() {
        let mut batch = EnacBatch::new(2, BaselineFeatures::GoalPlayerY, 2);
        batch.push(&[0.5, -1.0], &[0.0, 3.0], 7.0);
        batch.push(&[2.0, 4.0], &[9.0, -2.0], -1.0);
        assert_eq!(batch.psi(), [0.5, -1.0, 1.0, 3.0, 9.0, 2.0, 4.0, 1.0, -2.0, 4.0]);
        assert_eq!(batch.returns(), [7.0, -1.0]);
        assert_eq!((batch.len(), batch.cols(), batch.is_full()), (2, 5, true));
        batch.clear();
        assert!(batch.is_empty() && !batch.is_full());
        let mut w = [0.0; 2];
        assert_eq!(batch.natural_gradient(NUMPY_RCOND, &mut w), Err(LstsqError::Empty { rows: 0, cols: 5 }));
        let mut wrong = [0.0; 3];
        assert!(matches!(batch.natural_gradient(NUMPY_RCOND, &mut wrong), Err(LstsqError::Shape { .. })));
    }

    #[test]
    fn natural_gradient_recovers_an_exact_linear_return() {
        // R_i = gᵢ·(2, −1) + 5 exactly, Ψ of full column rank: w = (2, −1), v = 5.
        let mut batch = EnacBatch::new(2, BaselineFeatures::Constant, 4);
        for g in [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [3.0, -2.0]] {
            batch.push(&g, &[], 2.0 * g[0] - g[1] + 5.0);
        }
        let solution = batch.solve(NUMPY_RCOND).unwrap();
        assert_relative_eq!(solution.x.as_slice(), [2.0, -1.0, 5.0].as_slice(), epsilon = 1e-13);
        let mut w = [0.0; 2];
        batch.natural_gradient(NUMPY_RCOND, &mut w).unwrap();
        assert_eq!(w.as_slice(), &solution.x[..2]);
    }

    #[test]
    fn apply_step_normalises_only_when_asked_and_non_zero() {
        let normalised = EnacParams { normalise: true, ..EnacParams::goal() };
        let mut theta = [1.0, 1.0];
        assert_eq!(apply_step(&mut theta, &[3.0, 4.0], &normalised), 0.1);
        assert_relative_eq!(theta.as_slice(), [1.06, 1.08].as_slice(), epsilon = 1e-15);
        assert_eq!(apply_step(&mut theta, &[0.0, 0.0], &normalised), 0.0);
        assert_relative_eq!(theta.as_slice(), [1.06, 1.08].as_slice(), epsilon = 1e-15);
        let raw = EnacParams { step_size: 2.0, ..EnacParams::platform() };
        let mut theta = [1.0, 1.0];
        assert_eq!(apply_step(&mut theta, &[3.0, 4.0], &raw), 10.0);
        assert_eq!(theta, [7.0, 9.0]);
    }

    #[test]
    fn params_validation_names_the_field() {
        assert_eq!(EnacParams::goal().validate(), Ok(()));
        assert_eq!(EnacParams::platform().validate(), Ok(()));
        let field = |p: EnacParams| p.validate().unwrap_err().field;
        assert_eq!(field(EnacParams { rollouts: 0, ..EnacParams::goal() }), "rollouts");
        for beta in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            assert_eq!(field(EnacParams { step_size: beta, ..EnacParams::goal() }), "step_size");
        }
        for rcond in [-1e-15, 1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(field(EnacParams { rcond, ..EnacParams::goal() }), "rcond");
        }
    }

    #[test]
    fn params_and_baselines_use_their_config_names() {
        let json = r#"{"rollouts":50,"step_size":0.1,"normalise":true,"rcond":1e-15}"#;
        let params: EnacParams = serde_json::from_str(json).unwrap();
        assert_eq!(params, EnacParams::goal());
        assert!(serde_json::from_str::<EnacParams>(&json.replace("rcond", "ridge")).is_err());
        let baseline: BaselineFeatures = serde_json::from_str(r#""goal-player-y""#).unwrap();
        assert_eq!(baseline, BaselineFeatures::GoalPlayerY);
        assert_eq!(serde_json::to_string(&BaselineFeatures::Constant).unwrap(), r#""constant""#);
    }

    #[test]
    fn baseline_features_hand_values() {
        let mut out = [0.0; 3];
        BaselineFeatures::GoalPlayerY.eval(&[4.0, -1.5, 9.0], &mut out);
        assert_eq!(out, [1.0, -1.5, 2.25]);
        let mut one = [0.0];
        BaselineFeatures::Constant.eval(&[], &mut one);
        assert_eq!(one, [1.0]);
    }
}

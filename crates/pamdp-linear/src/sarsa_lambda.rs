//! Gradient-descent Sarsa(λ) with linear features and accumulating traces: the paper's
//! Q-LEARN (`docs/algorithms.md` §4; bare § in this file are sections of that document).
//!
//! One [`SarsaLambda::update`] per decision, in the references' order:
//! `Γ ← γ^k` (SMDP) or `γ`; `δ ← r − ω_a·φ + [bootstrap] Γ ω_{a'}·φ'` with the pre-update
//! weights; `e_b ← λγ e_b` for every `b` (plain γ), `e_a ← e_a + φ`; the adaptive-α bound, if
//! any; `ω_b ← ω_b + (α δ) e_b / ν` for every `b`. Both checks (a finite δ, a finite bound) come
//! before anything changes, so a failed update leaves the weights, the traces and α as they were.

use pamdp_core::ParamError;
use serde::{Deserialize, Serialize};

use crate::linear_q::LinearQ;
#[cfg(doc)]
use crate::linear_q::dot;
use crate::traces::AccumulatingTraces;

/// The step size α of the weight update (§4.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum StepSize {
    /// α fixed for the whole run (Goal: 0.01).
    Fixed {
        /// α.
        alpha: f64,
    },
    /// `α_t = α0 · h / (h + t)` with `t` the 0-based Sarsa episode index (ORIG Goal's
    /// fixed-parameter Sarsa baseline: α0 = 0.01, h = 100; §8).
    Decaying {
        /// α0.
        alpha0: f64,
        /// The horizon `h`.
        horizon: f64,
    },
    /// Start at α0 and shrink by the Dabney & Barto (2012) bound; α persists for the whole
    /// run, never reset between phases (Platform: α0 = 1.0).
    Adaptive {
        /// α0.
        alpha0: f64,
        /// The form of the bound.
        bound: AlphaBound,
    },
}

/// The two forms of the adaptive-α bound (§4.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlphaBound {
    /// ORIG: `β = γ (e_{a'}·φ') − e_a·φ` (plain γ, no ν, next term also at terminal states);
    /// `α ← min(α, 1/|β|)` whatever the sign of β.
    Orig,
    /// MPDQN: `β = −e_a·(φ/ν) + [not terminal] Γ e_{a'}·(φ'/ν)`; only when `β < 0`,
    /// `α ← min(α, 1/|β|)`.
    Mpdqn,
}

/// How a transition that a step limit cut off (truncated, not terminated) is learned from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TruncationRule {
    /// As a terminal transition (every reference: a timeout ends the episode like any other
    /// end, so whether it bootstraps follows `bootstrap_terminal`). Every preset's value.
    #[default]
    AsTerminal,
    /// As a non-terminal one: bootstrap from `ω_{a'}·φ'` (the textbook treatment of a time limit
    /// that is not part of the task).
    Bootstrap,
}

/// The hyper-parameters of Sarsa(λ) (§4, tables of §10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SarsaParams {
    /// The step size (§4.3).
    pub alpha: StepSize,
    /// The trace decay λ ∈ [0, 1] (§4.4: Goal 0.1, Platform 0.5).
    pub lambda: f64,
    /// The discount γ ∈ [0, 1] (§4.2: Goal 0.9 per decision, Platform 0.999 per frame).
    pub gamma: f64,
    /// Discount the bootstrap term by `γ^k`, `k` the frames the decision took (§4.2: Platform).
    pub smdp_discount: bool,
    /// Bootstrap even on the terminal transition (§4.1: ORIG Goal's bug, reproduced).
    pub bootstrap_terminal: bool,
    /// How a truncated transition is treated (§4.1; default and every preset: as terminal).
    #[serde(default)]
    pub truncation: TruncationRule,
}

impl SarsaParams {
    /// Checks every field once; `prefix` names the parameters in errors (e.g. `sarsa`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParamError::new(format!("{prefix}.{name}"), format!("must be finite and > 0, got {v}")))
            }
        };
        match self.alpha {
            StepSize::Fixed { alpha } => positive("alpha.alpha", alpha)?,
            StepSize::Decaying { alpha0, horizon } => {
                positive("alpha.alpha0", alpha0)?;
                positive("alpha.horizon", horizon)?;
            }
            StepSize::Adaptive { alpha0, .. } => positive("alpha.alpha0", alpha0)?,
        }
        for (name, v) in [("lambda", self.lambda), ("gamma", self.gamma)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(ParamError::new(format!("{prefix}.{name}"), format!("must lie in [0, 1], got {v}")));
            }
        }
        Ok(())
    }
}

/// One decision as Sarsa sees it: `(φ, a, r, φ', a')`, how it ended the episode (if it did) and
/// the frames it took.
#[derive(Debug, Clone, Copy)]
pub struct Transition<'a> {
    /// φ(s).
    pub phi: &'a [f64],
    /// The action taken in `s`.
    pub action: usize,
    /// The reward.
    pub reward: f64,
    /// φ(s').
    pub phi_next: &'a [f64],
    /// The action chosen in `s'` (sampled before the update, §1.1).
    pub action_next: usize,
    /// Whether the dynamics ended the episode.
    pub terminated: bool,
    /// Whether a step limit ended it (never together with `terminated`).
    pub truncated: bool,
    /// The simulator frames the decision took (`k` of γ^k).
    pub frames: u32,
}

/// What one update computed (for diagnostics and conformance tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateInfo {
    /// The TD error δ.
    pub delta: f64,
    /// The α used in the weight update (after this step's bound).
    pub alpha: f64,
    /// The adaptive bound's β, when the step size is adaptive.
    pub bound: Option<f64>,
}

/// Why an update was refused; the weights, the traces and α were left unchanged.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SarsaUpdateError {
    /// The TD error δ is NaN or infinite (e.g. from a non-finite reward or weights).
    #[error("the TD error δ = {delta} is not finite")]
    NonFiniteTdError {
        /// The offending δ.
        delta: f64,
    },
    /// The adaptive step size's bound β is NaN or infinite (traces or features out of range).
    #[error("the adaptive step-size bound β = {beta} is not finite")]
    NonFiniteBound {
        /// The offending β.
        beta: f64,
    },
}

/// Sarsa(λ)'s own state: the traces and the α in force. The action values ω it updates belong
/// to the agent and are passed to [`SarsaLambda::update`].
#[derive(Debug, Clone)]
pub struct SarsaLambda {
    params: SarsaParams,
    traces: AccumulatingTraces,
    inv_nu: Vec<f64>,
    alpha: f64,
}

impl SarsaLambda {
    /// Sarsa(λ) for `n_actions` actions over features whose learning-rate divisors are `nu`
    /// (§3.3). `params` must have been validated.
    pub fn new(params: SarsaParams, n_actions: usize, nu: &[f64]) -> Self {
        let alpha = match params.alpha {
            StepSize::Fixed { alpha } => alpha,
            StepSize::Decaying { alpha0, .. } | StepSize::Adaptive { alpha0, .. } => alpha0,
        };
        Self {
            params,
            traces: AccumulatingTraces::zeros(n_actions, nu.len()),
            inv_nu: nu.iter().map(|v| 1.0 / v).collect(),
            alpha,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &SarsaParams {
        &self.params
    }

    /// The α in force.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Sets the α in force (to continue a run, or to start an adaptive α elsewhere than α0).
    pub fn set_alpha(&mut self, alpha: f64) {
        self.alpha = alpha;
    }

    /// Starts Sarsa episode `episode` (0-based count of Sarsa episodes so far): zeroes the
    /// traces and, for a decaying step size, sets `α = α0 h / (h + t)`.
    pub fn begin_episode(&mut self, episode: u64) {
        self.traces.clear();
        if let StepSize::Decaying { alpha0, horizon } = self.params.alpha {
            self.alpha = alpha0 * horizon / (horizon + episode as f64);
        }
    }

    /// One Sarsa(λ) update of the action values `q`. Fails, changing nothing, if δ or the
    /// adaptive bound is not finite.
    pub fn update(&mut self, q: &mut LinearQ, t: &Transition<'_>) -> Result<UpdateInfo, SarsaUpdateError> {
        let q_next = q.value(t.action_next, t.phi_next);
        self.update_with_next_value(q, t, q_next)
    }

    /// [`SarsaLambda::update`] given `q_next = ω_{a'}·φ'` under the current weights, which the
    /// episode loop already computed to choose a' (so it is not computed twice per step).
    pub fn update_with_next_value(
        &mut self,
        q: &mut LinearQ,
        t: &Transition<'_>,
        q_next: f64,
    ) -> Result<UpdateInfo, SarsaUpdateError> {
        let p = self.params;
        let discount = if p.smdp_discount { libm::pow(p.gamma, f64::from(t.frames)) } else { p.gamma };
        let terminal = t.terminated || (t.truncated && p.truncation == TruncationRule::AsTerminal);
        let q_sa = q.value(t.action, t.phi);
        let mut delta = t.reward - q_sa;
        if !terminal || p.bootstrap_terminal {
            delta += discount * q_next;
        }
        if !delta.is_finite() {
            return Err(SarsaUpdateError::NonFiniteTdError { delta });
        }
        let decay = p.lambda * p.gamma;
        let bounded = match p.alpha {
            StepSize::Adaptive { bound, .. } => {
                let beta = self.bound(bound, decay, discount, terminal, t);
                if !beta.is_finite() {
                    return Err(SarsaUpdateError::NonFiniteBound { beta });
                }
                if bound == AlphaBound::Orig || beta < 0.0 {
                    self.alpha = self.alpha.min(1.0 / beta.abs());
                }
                Some(beta)
            }
            _ => None,
        };
        let step = self.alpha * delta;
        self.traces.decay_accumulate_and_apply(decay, t.action, t.phi, q.omega_mut(), step, &self.inv_nu);
        Ok(UpdateInfo { delta, alpha: self.alpha, bound: bounded })
    }

    /// The adaptive bound's β of `form`, from the traces as this step's decay and accumulation
    /// will leave them, `e'_a = λγ e_a + φ` and `e'_{a'}` (`λγ e_{a'}`, or `e'_a` if `a' = a`),
    /// computed on the fly (nothing is changed):
    /// ORIG `γ (e'_{a'}·φ') − e'_a·φ`; MPDQN `−e'_a·(φ/ν) + [not terminal] Γ e'_{a'}·(φ'/ν)`.
    /// Each product sums its terms in [`dot`]'s lane order, so β is bit for bit that of the dot
    /// products of the updated traces.
    fn bound(&self, form: AlphaBound, decay: f64, discount: f64, terminal: bool, t: &Transition<'_>) -> f64 {
        let (phi, phi_next) = (t.phi, t.phi_next);
        let old_a = self.traces.trace(t.action);
        // Σ e'_a,i · y_i · s_i and Σ e'_{a'},i · y_i · s_i, the updated traces formed term by term.
        let updated_a = |y: &[f64], s: &[f64]| lane_sum(old_a, phi, y, s, |o, p, y, s| (o * decay + p) * (y * s));
        let updated_next = |y: &[f64], s: &[f64]| {
            if t.action_next == t.action {
                updated_a(y, s)
            } else {
                lane_sum(self.traces.trace(t.action_next), phi, y, s, |o, _, y, s| (o * decay) * (y * s))
            }
        };
        match form {
            AlphaBound::Orig => {
                // Unscaled: s = y and the term is e·y, as `dot` forms it.
                let a = lane_sum(old_a, phi, phi, phi, |o, p, y, _| (o * decay + p) * y);
                let next = if t.action_next == t.action {
                    lane_sum(old_a, phi, phi_next, phi_next, |o, p, y, _| (o * decay + p) * y)
                } else {
                    lane_sum(self.traces.trace(t.action_next), phi, phi_next, phi_next, |o, _, y, _| (o * decay) * y)
                };
                self.params.gamma * next - a
            }
            AlphaBound::Mpdqn => {
                let mut beta = -updated_a(phi, &self.inv_nu);
                if !terminal {
                    beta += discount * updated_next(phi_next, &self.inv_nu);
                }
                beta
            }
        }
    }
}

/// `Σ_i term(old_i, p_i, y_i, s_i)` over four equally long slices, summed as [`dot`] sums its
/// products: four interleaved lanes over the complete groups of four, then the rest in order.
#[inline]
fn lane_sum(old: &[f64], p: &[f64], y: &[f64], s: &[f64], term: impl Fn(f64, f64, f64, f64) -> f64) -> f64 {
    debug_assert!(old.len() == p.len() && p.len() == y.len() && y.len() == s.len());
    let mut lanes = [0.0; 4];
    let (oc, or) = old.as_chunks::<4>();
    let (pc, pr) = p.as_chunks::<4>();
    let (yc, yr) = y.as_chunks::<4>();
    let (sc, sr) = s.as_chunks::<4>();
    for (((o, p), y), s) in oc.iter().zip(pc).zip(yc).zip(sc) {
        for k in 0..4 {
            lanes[k] += term(o[k], p[k], y[k], s[k]);
        }
    }
    let tail: f64 = or.iter().zip(pr).zip(yr).zip(sr).map(|(((&o, &p), &y), &s)| term(o, p, y, s)).sum();
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_sum_adds_in_the_order_of_dot() {
        use crate::linear_q::{dot, dot_scaled};
        for n in 0..13 {
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() * 1e3 + 0.1).collect();
            let y: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos() / 3.0).collect();
            let s: Vec<f64> = (0..n).map(|i| 1.0 / (i as f64 + 1.5)).collect();
            let plain = lane_sum(&x, &x, &y, &y, |o, _, y, _| o * y);
            assert_eq!(plain.to_bits(), dot(&x, &y).to_bits(), "n = {n}");
            let scaled = lane_sum(&x, &x, &y, &s, |o, _, y, s| o * (y * s));
            assert_eq!(scaled.to_bits(), dot_scaled(&x, &y, &s).to_bits(), "n = {n}");
        }
    }

    fn params(alpha: StepSize) -> SarsaParams {
        SarsaParams {
            alpha,
            lambda: 0.5,
            gamma: 0.9,
            smdp_discount: false,
            bootstrap_terminal: false,
            truncation: TruncationRule::AsTerminal,
        }
    }

    fn fresh(params: SarsaParams, n_actions: usize, nu: &[f64]) -> (SarsaLambda, LinearQ) {
        (SarsaLambda::new(params, n_actions, nu), LinearQ::zeros(n_actions, nu.len()))
    }

    fn transition<'a>(phi: &'a [f64], a: usize, r: f64, phi_next: &'a [f64], a_next: usize) -> Transition<'a> {
        Transition {
            phi,
            action: a,
            reward: r,
            phi_next,
            action_next: a_next,
            terminated: false,
            truncated: false,
            frames: 1,
        }
    }

    #[test]
    fn one_update_by_hand() {
        // Two actions, features (1, 0.5), ν = (1, 2); ω = 0 so δ = r.
        let (mut s, mut q) = fresh(params(StepSize::Fixed { alpha: 0.1 }), 2, &[1.0, 2.0]);
        let info = s.update(&mut q, &transition(&[1.0, 0.5], 1, 2.0, &[1.0, 1.0], 0)).unwrap();
        assert_eq!(info.delta, 2.0);
        // e_1 = φ, ω_1 = 0.1 · 2 · (1, 0.5) / (1, 2) = (0.2, 0.05).
        assert_eq!(q.weights(1), &[0.2, 0.05]);
        assert_eq!(q.weights(0), &[0.0, 0.0]);
        // Next: δ = 0 − ω_0·φ + 0.9 ω_1·φ' with a' = 1: 0.9 · 0.25 = 0.225.
        let info = s.update(&mut q, &transition(&[1.0, 1.0], 0, 0.0, &[1.0, 1.0], 1)).unwrap();
        assert!((info.delta - 0.225).abs() < 1e-15);
        // e_1 = 0.45 (1, 0.5), e_0 = (1, 1).
        let w1 = [0.2 + 0.1 * 0.225 * 0.45, 0.05 + 0.1 * 0.225 * 0.225 / 2.0];
        assert!((q.weights(1)[0] - w1[0]).abs() < 1e-15 && (q.weights(1)[1] - w1[1]).abs() < 1e-15);
        assert!((q.weights(0)[0] - 0.0225).abs() < 1e-15 && (q.weights(0)[1] - 0.01125).abs() < 1e-15);
    }

    #[test]
    fn terminal_transitions_bootstrap_only_when_asked() {
        let t = Transition { terminated: true, ..transition(&[1.0], 0, 1.0, &[1.0], 0) };
        for (boot, expected) in [(false, 1.0), (true, 1.0 + 0.9 * 0.5)] {
            let (mut s, mut q) =
                fresh(SarsaParams { bootstrap_terminal: boot, ..params(StepSize::Fixed { alpha: 0.1 }) }, 1, &[1.0]);
            q.omega_mut()[0] = 0.5;
            assert!((s.update(&mut q, &t).unwrap().delta - (expected - 0.5)).abs() < 1e-15);
        }
    }

    #[test]
    fn smdp_discount_uses_gamma_to_the_frames() {
        let (mut s, mut q) =
            fresh(SarsaParams { smdp_discount: true, ..params(StepSize::Fixed { alpha: 0.1 }) }, 1, &[1.0]);
        q.omega_mut()[0] = 1.0;
        let t = Transition { frames: 3, ..transition(&[0.0], 0, 0.0, &[1.0], 0) };
        assert!((s.update(&mut q, &t).unwrap().delta - 0.9f64.powi(3)).abs() < 1e-15);
    }

    #[test]
    fn the_orig_bound_shrinks_alpha_whatever_the_sign() {
        let (mut s, mut q) = fresh(params(StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Orig }), 1, &[1.0, 1.0]);
        // e = φ = (2, 2); β = 0.9 e·φ' − e·φ = 0.9·4 − 8 = −4.4 → α = 1/4.4.
        let info = s.update(&mut q, &transition(&[2.0, 2.0], 0, 0.0, &[1.0, 1.0], 0)).unwrap();
        assert!((info.bound.unwrap() + 4.4).abs() < 1e-12);
        assert!((info.alpha - 1.0 / 4.4).abs() < 1e-15);
        // A positive β = 0.9·(e·φ') − e·φ with e = 0.45·(2,2) + (0.1, 0.1) = (1, 1), φ' = (3, 3):
        // 0.9·6 − 0.2 = 5.2 > 0 still bounds α (1/5.2 < 1/4.4).
        let info = s.update(&mut q, &transition(&[0.1, 0.1], 0, 0.0, &[3.0, 3.0], 0)).unwrap();
        assert!(info.bound.unwrap() > 0.0);
        assert!((info.alpha - 1.0 / info.bound.unwrap()).abs() < 1e-15);
    }

    #[test]
    fn the_mpdqn_bound_applies_only_to_negative_beta() {
        let (mut s, mut q) = fresh(params(StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Mpdqn }), 1, &[2.0]);
        // e = φ = 0.5; β = −e·φ/ν + 0.9 e·φ'/ν = −0.125 + 0.9·0.5·3/2 = 0.55 > 0: α unchanged.
        let info = s.update(&mut q, &transition(&[0.5], 0, 0.0, &[3.0], 0)).unwrap();
        assert!((info.bound.unwrap() - 0.55).abs() < 1e-15);
        assert_eq!(info.alpha, 1.0);
        // At a terminal transition only −e·φ/ν counts: e = 0.45·0.5 + 4 = 4.225, β = −4.225·2 = −8.45.
        let t = Transition { terminated: true, ..transition(&[4.0], 0, 0.0, &[3.0], 0) };
        let info = s.update(&mut q, &t).unwrap();
        assert!((info.bound.unwrap() + 8.45).abs() < 1e-12);
        assert!((info.alpha - 1.0 / 8.45).abs() < 1e-15);
    }

    #[test]
    fn decaying_alpha_follows_the_episode_count() {
        let (mut s, _) = fresh(params(StepSize::Decaying { alpha0: 0.01, horizon: 100.0 }), 1, &[1.0]);
        s.begin_episode(100);
        assert!((s.alpha() - 0.005).abs() < 1e-18);
    }

    #[test]
    fn a_nan_reward_is_an_error_and_changes_nothing() {
        let (mut s, mut q) = fresh(params(StepSize::Fixed { alpha: 0.1 }), 1, &[1.0]);
        let err = s.update(&mut q, &transition(&[1.0], 0, f64::NAN, &[1.0], 0)).unwrap_err();
        assert!(matches!(err, SarsaUpdateError::NonFiniteTdError { .. }), "{err}");
        assert_eq!(q.omega(), &[0.0]);
    }

    #[test]
    fn a_non_finite_bound_is_an_error_that_leaves_traces_and_alpha_unchanged() {
        let adaptive = params(StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Orig });
        let (mut s, mut q) = fresh(adaptive, 2, &[1.0, 1.0]);
        s.update(&mut q, &transition(&[1.0, 0.5], 0, 0.0, &[0.5, 0.5], 1)).unwrap();
        let (traces, alpha, omega) = (s.traces.clone(), s.alpha(), q.clone());
        // φ' = ±inf makes β infinite while δ stays finite (ω_{a'}·φ' = 0·inf is NaN, so use a' with
        // zero weights through the given q_next).
        let wild = [f64::INFINITY, 1.0];
        let t = transition(&[1.0, 1.0], 1, 0.0, &wild, 0);
        let err = s.update_with_next_value(&mut q, &t, 0.0).unwrap_err();
        assert!(matches!(err, SarsaUpdateError::NonFiniteBound { .. }), "{err}");
        assert_eq!((s.traces.clone(), s.alpha(), q), (traces, alpha, omega));
    }

    #[test]
    fn a_truncated_transition_bootstraps_only_when_the_rule_says_so() {
        let t = Transition { truncated: true, ..transition(&[1.0], 0, 1.0, &[1.0], 0) };
        for (rule, expected) in [(TruncationRule::AsTerminal, 1.0), (TruncationRule::Bootstrap, 1.0 + 0.9 * 0.5)] {
            let (mut s, mut q) =
                fresh(SarsaParams { truncation: rule, ..params(StepSize::Fixed { alpha: 0.1 }) }, 1, &[1.0]);
            q.omega_mut()[0] = 0.5;
            assert!((s.update(&mut q, &t).unwrap().delta - (expected - 0.5)).abs() < 1e-15, "{rule:?}");
        }
    }

    #[test]
    fn invalid_parameters_name_the_field() {
        let bad = SarsaParams { lambda: 1.5, ..params(StepSize::Fixed { alpha: 0.1 }) };
        assert_eq!(bad.validate("sarsa").unwrap_err().field, "sarsa.lambda");
        let bad = params(StepSize::Fixed { alpha: -0.1 });
        assert_eq!(bad.validate("sarsa").unwrap_err().field, "sarsa.alpha.alpha");
    }
}

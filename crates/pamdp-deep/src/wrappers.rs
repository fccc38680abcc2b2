//! How the deep agents see a domain: the reference's wrapper chain (`docs/deep.md` §1).
//!
//! cycraig/MP-DQN never feeds an environment's observation or takes its action space as they
//! are. A chain of gym wrappers sits between the two, and this module is that chain:
//!
//! * [`StateScaler`] — the `ScaledStateWrapper`: `s' = 2·(s − low)/(high − low) − 1`, elementwise,
//!   unclipped. The bounds are float32 (gym's `Box` casts them), the state is float64, so the
//!   arithmetic is float64 with the widened bounds; the run scripts then cast to float32, which is
//!   what the agent sees and stores.
//! * [`goal_features`] — Goal's `GoalObservationWrapper`: three features appended to the raw
//!   14-value state (the unit ball − keeper vector and the keeper's projection on the goal line).
//! * [`ParamScaler`] — the `ScaledParameterisedActionWrapper`: the agents act in `[-1, 1]` and
//!   only the chosen action's parameters are mapped back, `range·(p + 1)/2 + low`, in float32 with
//!   float32 bound arrays; no clipping (the environment clips).
//! * [`DeepView`] — the whole chain for one domain: the observation the agent sees, the raw
//!   parameters the environment gets, and the initial weights of the parameter network's frozen
//!   passthrough layer (the scripts' `initialise_params`).
//!
//! Orders of operations follow the reference exactly, because the results are checked bit for
//! bit against its recordings: a different association changes the last bit.

use thiserror::Error;

/// Platform's agent-side observation dimension (the gym port's 9 features).
pub const PLATFORM_STATE_DIM: usize = 9;
/// Goal's raw state dimension (what the environment returns).
pub const GOAL_RAW_STATE_DIM: usize = 14;
/// Goal's agent-side observation dimension: 14 raw values and 3 added features.
pub const GOAL_STATE_DIM: usize = 17;

/// Half the goal width, the bounds of a shot's target y (`GOAL_WIDTH / 2` = 7.01).
const GOAL_HALF_WIDTH: f64 = 7.01;
/// The upper clip bound of the keeper projection: the full goal width, as the reference codes it.
const GOAL_WIDTH: f64 = 14.02;

/// A wrapper that cannot be built, or an input of the wrong shape.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WrapperError {
    /// Two arrays that must have the same length do not.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// What was measured.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A bound pair that cannot be scaled by: NaN or infinite, or `high <= low`.
    #[error("{what} bound {index} is invalid: low = {low}, high = {high} (need finite low < high)")]
    InvalidBound {
        /// Which bounds (`state` or `parameter`).
        what: &'static str,
        /// The flat index of the bound.
        index: usize,
        /// Its lower bound.
        low: f32,
        /// Its upper bound.
        high: f32,
    },
    /// An action index outside the action space.
    #[error("unknown action index {index}: the view has {actions} actions")]
    UnknownAction {
        /// The index given.
        index: usize,
        /// The number of actions.
        actions: usize,
    },
    /// A view without actions.
    #[error("a view needs at least one action")]
    NoActions,
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), WrapperError> {
    if expected == got { Ok(()) } else { Err(WrapperError::LengthMismatch { what, expected, got }) }
}

fn check_bounds(what: &'static str, low: &[f32], high: &[f32]) -> Result<(), WrapperError> {
    check_len(what, low.len(), high.len())?;
    for (index, (&l, &h)) in low.iter().zip(high).enumerate() {
        if !(l.is_finite() && h.is_finite() && l < h && (h - l).is_finite()) {
            return Err(WrapperError::InvalidBound { what, index, low: l, high: h });
        }
    }
    Ok(())
}

/// The reference's `ScaledStateWrapper`: maps a box `[low, high]` onto `[-1, 1]`.
///
/// `s' = 2·(s − low)/(high − low) − 1` per dimension, no clipping. `low` and `high` are float32
/// (as gym's `Box` stores them); `high − low` is a float32 difference (two float32 arrays), the
/// rest is float64 arithmetic on the float64 state with the widened bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct StateScaler {
    low: Vec<f32>,
    high: Vec<f32>,
    /// `high − low` in float32, widened.
    range: Vec<f64>,
}

impl StateScaler {
    /// A scaler for the box `[low, high]`.
    ///
    /// # Errors
    /// [`WrapperError::LengthMismatch`] if the lengths differ, [`WrapperError::InvalidBound`] for
    /// a non-finite bound or `high <= low`.
    pub fn new(low: Vec<f32>, high: Vec<f32>) -> Result<Self, WrapperError> {
        check_bounds("state", &low, &high)?;
        let range = low.iter().zip(&high).map(|(&l, &h)| f64::from(h - l)).collect();
        Ok(Self { low, high, range })
    }

    /// The state dimension.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// The lower bounds.
    pub fn low(&self) -> &[f32] {
        &self.low
    }

    /// The upper bounds.
    pub fn high(&self) -> &[f32] {
        &self.high
    }

    /// Scales dimension `i`'s value `v` (float64, as the wrapper's output).
    #[inline]
    fn scale_one(&self, i: usize, v: f64) -> f64 {
        2.0 * (v - f64::from(self.low[i])) / self.range[i] - 1.0
    }

    /// The wrapper's float64 output for the state `s`, into `out`.
    ///
    /// # Errors
    /// [`WrapperError::LengthMismatch`] if `s` or `out` is not [`dim`](Self::dim) long.
    pub fn scale(&self, s: &[f64], out: &mut [f64]) -> Result<(), WrapperError> {
        check_len("state to scale", self.dim(), s.len())?;
        check_len("scaled state output", self.dim(), out.len())?;
        for (i, (o, &v)) in out.iter_mut().zip(s).enumerate() {
            *o = self.scale_one(i, v);
        }
        Ok(())
    }

    /// What the agent sees: the float64 output cast to float32 (as the run scripts cast it).
    ///
    /// # Errors
    /// As [`scale`](Self::scale).
    pub fn scale_f32(&self, s: &[f64], out: &mut [f32]) -> Result<(), WrapperError> {
        check_len("state to scale", self.dim(), s.len())?;
        check_len("scaled state output", self.dim(), out.len())?;
        for (i, (o, &v)) in out.iter_mut().zip(s).enumerate() {
            *o = self.scale_one(i, v) as f32;
        }
        Ok(())
    }

    /// The inverse map (the wrapper's `_unscale_state`): `(high − low)·(s' + 1)/2 + low`.
    ///
    /// # Errors
    /// As [`scale`](Self::scale).
    pub fn unscale(&self, scaled: &[f64], out: &mut [f64]) -> Result<(), WrapperError> {
        check_len("state to unscale", self.dim(), scaled.len())?;
        check_len("unscaled state output", self.dim(), out.len())?;
        for (i, (o, &v)) in out.iter_mut().zip(scaled).enumerate() {
            *o = self.range[i] * (v + 1.0) / 2.0 + f64::from(self.low[i]);
        }
        Ok(())
    }
}

pub use pamdp_domains::goal::goal_features;

/// The reference's `ScaledParameterisedActionWrapper` for every action's parameters.
///
/// The agents' parameters live in `[-1, 1]`; the environment's in the per-parameter float32 box
/// `[low, high]`. Both directions are float32 arithmetic with float32 bound arrays, exactly as
/// the reference evaluates them (the range `high − low` is itself a float32 difference).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamScaler {
    low: Vec<f32>,
    high: Vec<f32>,
    range: Vec<f32>,
    offsets: Vec<usize>,
}

impl ParamScaler {
    /// A scaler for actions whose parameter boxes are `low[k]`..`high[k]` (one inner vector per
    /// discrete action, possibly empty).
    ///
    /// # Errors
    /// [`WrapperError::NoActions`] for an empty list, [`WrapperError::LengthMismatch`] if the
    /// outer or an inner pair of lengths differ, [`WrapperError::InvalidBound`] for a non-finite
    /// bound or `high <= low`.
    pub fn new(low: Vec<Vec<f32>>, high: Vec<Vec<f32>>) -> Result<Self, WrapperError> {
        if low.is_empty() {
            return Err(WrapperError::NoActions);
        }
        check_len("parameter bounds per action", low.len(), high.len())?;
        let mut offsets = Vec::with_capacity(low.len() + 1);
        offsets.push(0);
        for (l, h) in low.iter().zip(&high) {
            check_len("parameter bounds of one action", l.len(), h.len())?;
            offsets.push(offsets[offsets.len() - 1] + l.len());
        }
        let low: Vec<f32> = low.into_iter().flatten().collect();
        let high: Vec<f32> = high.into_iter().flatten().collect();
        check_bounds("parameter", &low, &high)?;
        let range = low.iter().zip(&high).map(|(&l, &h)| h - l).collect();
        Ok(Self { low, high, range, offsets })
    }

    /// The number of discrete actions.
    pub fn num_actions(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Where each action's parameters start in the concatenation of all parameters, with the
    /// total as the last entry (`num_actions + 1` values).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// The total parameter dimension P.
    pub fn param_dim(&self) -> usize {
        self.low.len()
    }

    /// All parameters' raw lower bounds, concatenated.
    pub fn low(&self) -> &[f32] {
        &self.low
    }

    /// All parameters' raw upper bounds, concatenated.
    pub fn high(&self) -> &[f32] {
        &self.high
    }

    fn slot(&self, k: usize, len: usize, what: &'static str) -> Result<std::ops::Range<usize>, WrapperError> {
        if k >= self.num_actions() {
            return Err(WrapperError::UnknownAction { index: k, actions: self.num_actions() });
        }
        let range = self.offsets[k]..self.offsets[k + 1];
        check_len(what, range.len(), len)?;
        Ok(range)
    }

    /// Parameter `j` (flat index) scaled → raw.
    #[inline]
    fn unscale_one(&self, j: usize, p: f32) -> f32 {
        self.range[j] * (p + 1.0) / 2.0 + self.low[j]
    }

    /// Scaled → raw for action `k`'s parameters: `range·(p + 1)/2 + low` in float32, unclipped.
    ///
    /// # Errors
    /// [`WrapperError::UnknownAction`], or [`WrapperError::LengthMismatch`] if `scaled` or `raw`
    /// is not action `k`'s parameter count long.
    pub fn unscale(&self, k: usize, scaled: &[f32], raw: &mut [f32]) -> Result<(), WrapperError> {
        let slot = self.slot(k, scaled.len(), "scaled parameters")?;
        check_len("raw parameter output", slot.len(), raw.len())?;
        for ((r, &p), j) in raw.iter_mut().zip(scaled).zip(slot) {
            *r = self.unscale_one(j, p);
        }
        Ok(())
    }

    /// Raw → scaled for action `k`'s parameters: `2·(raw − low)/(high − low) − 1`, in float32
    /// (the raw value is first rounded to float32, as numpy does for a scalar against a float32
    /// array).
    ///
    /// # Errors
    /// As [`unscale`](Self::unscale).
    pub fn scale(&self, k: usize, raw: &[f64], out: &mut [f32]) -> Result<(), WrapperError> {
        let slot = self.slot(k, raw.len(), "raw parameters")?;
        check_len("scaled parameter output", slot.len(), out.len())?;
        for ((o, &r), j) in out.iter_mut().zip(raw).zip(slot) {
            *o = 2.0 * (r as f32 - self.low[j]) / (self.high[j] - self.low[j]) - 1.0;
        }
        Ok(())
    }
}

/// Which observation chain a [`DeepView`] applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Features {
    /// Platform: the environment's 9-vector is scaled as it is.
    Platform,
    /// Goal: 3 features appended to the raw 14-vector, then scaled.
    Goal,
    /// A user's environment: scaled as it is.
    Plain,
    /// The later literature's domains as HyAR's scripts feed them: the observation as the
    /// environment gives it, not scaled.
    Unscaled,
}

/// A domain as the deep agents see it: the reference's wrapper chain in one value.
///
/// * [`observe`](Self::observe) turns the environment's observation (pamdp-domains' gym-port
///   variant: Platform's 9-vector, Goal's raw 14-state) into the float32 state of dimension
///   [`state_dim`](Self::state_dim) that the agent acts on and stores;
/// * [`unscale`](Self::unscale) turns the chosen action's `[-1, 1]` parameters into the raw
///   parameters the environment takes (unclipped: the environment clips);
/// * [`initial_passthrough`](Self::initial_passthrough) gives the parameter network's frozen
///   passthrough layer as the run scripts initialise it.
#[derive(Debug, Clone, PartialEq)]
pub struct DeepView {
    features: Features,
    /// The observation scaler; `None` for an unscaled view.
    state: Option<StateScaler>,
    /// The agent-side state dimension S.
    state_dim: usize,
    params: ParamScaler,
}

impl DeepView {
    /// Platform (`run_platform_*.py`): the 9 features scaled from `[0, 1]`, three actions run,
    /// hop, leap with raw parameter boxes `[0, 30]`, `[0, 720]`, `[0, 430]`.
    pub fn platform() -> Self {
        let state = StateScaler::new(vec![0.0; PLATFORM_STATE_DIM], vec![1.0; PLATFORM_STATE_DIM])
            .expect("Platform's observation box is well-formed");
        let params =
            ParamScaler::new(vec![vec![0.0], vec![0.0], vec![0.0]], vec![vec![30.0], vec![720.0], vec![430.0]])
                .expect("Platform's parameter boxes are well-formed");
        Self { features: Features::Platform, state_dim: state.dim(), state: Some(state), params }
    }

    /// Goal (`run_goal_*.py`): the raw 14-state with [`goal_features`] appended, scaled from the
    /// float32 box `[-SHIFT, SCALE − SHIFT]` (and `[-1, 1]`, `[-1, 1]`, `[-7.01, 14.02]` for the
    /// added features); three actions kick-to `(x ∈ [0, 40], y ∈ [-15, 15])`, shoot-goal-left
    /// and shoot-goal-right `(y ∈ [-7.01, 7.01])`.
    pub fn goal() -> Self {
        use std::f32::consts::PI;
        let h = GOAL_HALF_WIDTH as f32;
        #[rustfmt::skip]
        let low = vec![
            -0.0, -15.0, -1.0, -1.0, -PI, -0.0, -15.0, -1.0, -1.0, -PI, -0.0, -15.0, -3.0, -3.0,
            -1.0, -1.0, -h,
        ];
        #[rustfmt::skip]
        let high = vec![
            20.0, 15.0, 1.0, 1.0, PI, 20.0, 15.0, 1.0, 1.0, PI, 20.0, 15.0, 3.0, 3.0,
            1.0, 1.0, GOAL_WIDTH as f32,
        ];
        let state = StateScaler::new(low, high).expect("Goal's observation box is well-formed");
        let params =
            ParamScaler::new(vec![vec![0.0, -15.0], vec![-h], vec![-h]], vec![vec![40.0, 15.0], vec![h], vec![h]])
                .expect("Goal's parameter boxes are well-formed");
        Self { features: Features::Goal, state_dim: state.dim(), state: Some(state), params }
    }

    /// A view of a user's environment: its observation scaled from `[obs_low, obs_high]` (no
    /// extra features), action `k`'s parameters from `[param_low[k], param_high[k]]`. The
    /// passthrough layer starts at zero.
    ///
    /// # Errors
    /// As [`StateScaler::new`] and [`ParamScaler::new`].
    pub fn from_bounds(
        obs_low: Vec<f32>,
        obs_high: Vec<f32>,
        param_low: Vec<Vec<f32>>,
        param_high: Vec<Vec<f32>>,
    ) -> Result<Self, WrapperError> {
        let state = StateScaler::new(obs_low, obs_high)?;
        let params = ParamScaler::new(param_low, param_high)?;
        Ok(Self { features: Features::Plain, state_dim: state.dim(), state: Some(state), params })
    }

    /// A view that passes the environment's `obs_dim` observation values on as they are (as
    /// HyAR's scripts feed the later domains' raw states, `docs/deep.md` §14) and scales action
    /// `k`'s parameters from `[param_low[k], param_high[k]]`. The passthrough layer starts at
    /// zero.
    ///
    /// # Errors
    /// As [`ParamScaler::new`].
    pub fn unscaled(obs_dim: usize, param_low: Vec<Vec<f32>>, param_high: Vec<Vec<f32>>) -> Result<Self, WrapperError> {
        let params = ParamScaler::new(param_low, param_high)?;
        Ok(Self { features: Features::Unscaled, state: None, state_dim: obs_dim, params })
    }

    /// The agent-side state dimension S (Platform 9, Goal 17).
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// The environment's observation dimension (Platform 9, Goal 14).
    pub fn env_obs_dim(&self) -> usize {
        match self.features {
            Features::Goal => GOAL_RAW_STATE_DIM,
            Features::Platform | Features::Plain | Features::Unscaled => self.state_dim,
        }
    }

    /// The number of discrete actions K.
    pub fn num_actions(&self) -> usize {
        self.params.num_actions()
    }

    /// Each action's first index in the concatenated parameters, then P (Platform `[0, 1, 2, 3]`,
    /// Goal `[0, 2, 3, 4]`).
    pub fn param_offsets(&self) -> &[usize] {
        self.params.offsets()
    }

    /// The total parameter dimension P (Platform 3, Goal 4).
    pub fn param_dim(&self) -> usize {
        self.params.param_dim()
    }

    /// The observation scaler (over the agent-side state, Goal's added features included);
    /// `None` for an [`unscaled`](Self::unscaled) view.
    pub fn state_scaler(&self) -> Option<&StateScaler> {
        self.state.as_ref()
    }

    /// The parameter scaler.
    pub fn param_scaler(&self) -> &ParamScaler {
        &self.params
    }

    /// Applies the observation chain, calling `sink(i, scaled_i)` for each agent-side dimension.
    #[inline]
    fn apply(&self, env_obs: &[f64], mut sink: impl FnMut(usize, f64)) -> Result<(), WrapperError> {
        check_len("environment observation", self.env_obs_dim(), env_obs.len())?;
        let Some(state) = &self.state else {
            env_obs.iter().enumerate().for_each(|(i, &v)| sink(i, v));
            return Ok(());
        };
        for (i, &v) in env_obs.iter().enumerate() {
            sink(i, state.scale_one(i, v));
        }
        if self.features == Features::Goal {
            for (j, v) in goal_features(env_obs).into_iter().enumerate() {
                let i = GOAL_RAW_STATE_DIM + j;
                sink(i, state.scale_one(i, v));
            }
        }
        Ok(())
    }

    /// The state the agent sees (float32) for the environment's observation `env_obs`.
    ///
    /// # Errors
    /// [`WrapperError::LengthMismatch`] if `env_obs` is not [`env_obs_dim`](Self::env_obs_dim)
    /// long or `out` not [`state_dim`](Self::state_dim).
    pub fn observe(&self, env_obs: &[f64], out: &mut [f32]) -> Result<(), WrapperError> {
        check_len("agent state output", self.state_dim(), out.len())?;
        self.apply(env_obs, |i, v| out[i] = v as f32)
    }

    /// The outermost wrapper's float64 output (before the scripts' float32 cast).
    ///
    /// # Errors
    /// As [`observe`](Self::observe).
    pub fn observe_f64(&self, env_obs: &[f64], out: &mut [f64]) -> Result<(), WrapperError> {
        check_len("agent state output", self.state_dim(), out.len())?;
        self.apply(env_obs, |i, v| out[i] = v)
    }

    /// Action `k`'s raw parameters for the environment from its scaled parameters `scaled`
    /// (float32 arithmetic, widened to f64; unclipped).
    ///
    /// # Errors
    /// [`WrapperError::UnknownAction`], or [`WrapperError::LengthMismatch`] if `scaled` or `raw`
    /// is not action `k`'s parameter count long.
    pub fn unscale(&self, k: usize, scaled: &[f32], raw: &mut [f64]) -> Result<(), WrapperError> {
        let slot = self.params.slot(k, scaled.len(), "scaled parameters")?;
        check_len("raw parameter output", slot.len(), raw.len())?;
        for ((r, &p), j) in raw.iter_mut().zip(scaled).zip(slot) {
            *r = f64::from(self.params.unscale_one(j, p));
        }
        Ok(())
    }

    /// Action `k`'s scaled parameters from raw ones (float32 arithmetic).
    ///
    /// # Errors
    /// As [`unscale`](Self::unscale).
    pub fn scale(&self, k: usize, raw: &[f64], out: &mut [f32]) -> Result<(), WrapperError> {
        self.params.scale(k, raw, out)
    }

    /// The frozen passthrough layer's initial weights `[P, S]` (row-major) and bias `[P]`, as the
    /// run scripts' `initialise_params` sets them (with scaled actions, the default):
    ///
    /// * Platform: W = 0, b = the scaled initial parameters `[3, 10, 400]`;
    /// * Goal: kick-to x = `0.5·s₁₀ + 0.0625·s₁₄ − 0.375`, kick-to y = `(5/6)·s₁₁ + (1/9)·s₁₅`
    ///   (raw: `2.5 + bx + 1.25·dx` and `(5/6)·by + (5/3)·dy`), and the shoots' biases
    ///   `±6.01/7.01` (raw ±6.01), every other weight 0;
    /// * a [`from_bounds`](Self::from_bounds) or [`unscaled`](Self::unscaled) view: zeros.
    pub fn initial_passthrough(&self) -> (Vec<f32>, Vec<f32>) {
        let (p, s) = (self.param_dim(), self.state_dim());
        let mut w = vec![0.0f32; p * s];
        let mut b = vec![0.0f32; p];
        match self.features {
            Features::Platform => {
                for (k, raw) in [3.0, 10.0, 400.0].into_iter().enumerate() {
                    self.params.scale(k, &[raw], &mut b[k..k + 1]).expect("one parameter per Platform action");
                }
            }
            Features::Goal => {
                // The scripts' float64 values, stored (as torch stores them) in float32.
                let weights: [(usize, usize, f64); 4] =
                    [(0, 10, 0.5), (0, 14, 0.0625), (1, 11, 5.0 / 6.0), (1, 15, 1.0 / 9.0)];
                for (row, col, v) in weights {
                    w[row * s + col] = v as f32;
                }
                let shoot = (GOAL_HALF_WIDTH - 1.0) / GOAL_HALF_WIDTH;
                let bias: [f64; 4] = [-0.375, 0.0, shoot, -shoot];
                for (o, v) in b.iter_mut().zip(bias) {
                    *o = v as f32;
                }
            }
            Features::Plain | Features::Unscaled => {}
        }
        (w, b)
    }
}

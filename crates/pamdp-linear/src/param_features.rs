//! The parameter-policy features ψ_a(s) (`docs/algorithms.md` §6) and the reference Gaussian
//! parameter policies built on them, with their initial weights θ0 (§6.1, §6.2). Bare § in this
//! file are sections of `docs/algorithms.md`.
//!
//! Observations are read as the environments give them: Goal the 14-d raw state
//! `px py pvx pvy pθ kx ky kvx kvy kθ bx by bvx bvy` (a longer observation, such as MPDQN's 17-d
//! wrapper, is read through its first 14 entries), Platform ORIG the 4-d raw `(x, ẋ, ex, ėx)`,
//! Platform MPDQN the 9-d gym observation (already scaled).

use pamdp_domains::goal::constants::{GOAL_HALF_WIDTH, GOAL_LINE_X, GOAL_WIDTH};
use pamdp_domains::platform::{GYM_OBS_DIM, OBS_SCALE, OBS_SHIFT, ORIGINAL_OBS_DIM, platform_features};
use serde::{Deserialize, Serialize};

use crate::gaussian::{ActionPolicySpec, GaussianSpec, NoiseConstant, ScoreForm};

/// Goal state indices of the keeper's and the ball's positions (`docs/algorithms.md` §3.1).
const KX: usize = 5;
const KY: usize = 6;
const BX: usize = 10;
const BY: usize = 11;
/// The Goal raw state's length.
const GOAL_INPUT_DIM: usize = pamdp_domains::goal::STATE_DIM;
/// The number of Platform "platform features" (w1, w2, gap, pos, dh), §6.2.
const PLATFORM_FEATURES: usize = 5;

/// ψ_a(s) of one action (`docs/algorithms.md` §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParamFeatures {
    /// Goal kick-to as both code bases compute it: `(1, bx, by, dx, dy)`, with `(dx, dy)` the unit
    /// vector from the keeper to the ball (§6.1).
    GoalKick5,
    /// Goal kick-to as the paper lists it: `(1, bx, by, bx², by², dx, dy)` (§6.1, §11.3).
    GoalKick7,
    /// Goal shoot-goal: `(1, g)`, `g` the keeper's projection onto the goal line
    /// ([`keeper_projection`]).
    GoalShoot,
    /// Platform ORIG, from the 4-d raw observation: the bias, the 4 scaled state variables and the
    /// 5 platform features with Python 2 integer division, so nearly binary (§6.2, §11.11).
    PlatformOrig,
    /// Platform MPDQN: `(1, obs[0..9])` of the 9-d gym observation.
    PlatformGym,
}

impl ParamFeatures {
    /// The largest [`dim`](Self::dim) of any kind: a stack buffer of this size holds any ψ_a(s).
    pub const MAX_DIM: usize = 10;

    /// The number of features, the length of ψ_a(s).
    pub fn dim(self) -> usize {
        match self {
            Self::GoalKick5 => 5,
            Self::GoalKick7 => 7,
            Self::GoalShoot => 2,
            Self::PlatformOrig => 1 + ORIGINAL_OBS_DIM + PLATFORM_FEATURES,
            Self::PlatformGym => 1 + GYM_OBS_DIM,
        }
    }

    /// The observation length read: 14 (Goal), 4 (Platform ORIG) or 9 (Platform gym).
    pub fn input_dim(self) -> usize {
        match self {
            Self::GoalKick5 | Self::GoalKick7 | Self::GoalShoot => GOAL_INPUT_DIM,
            Self::PlatformOrig => ORIGINAL_OBS_DIM,
            Self::PlatformGym => GYM_OBS_DIM,
        }
    }

    /// Writes ψ_a(obs) into `out`. Allocates nothing.
    ///
    /// When the ball and the keeper are at the same point the kick-to direction `(dx, dy)` is
    /// 0/0 = NaN, as in both code bases (`docs/algorithms.md` §6.1).
    ///
    /// # Panics
    /// If `obs.len() < self.input_dim()` or `out.len() != self.dim()`.
    pub fn eval(self, obs: &[f64], out: &mut [f64]) {
        assert!(obs.len() >= self.input_dim(), "observation of length {} for {self:?}", obs.len());
        assert_eq!(out.len(), self.dim(), "ψ output length for {self:?}");
        match self {
            Self::GoalKick5 => kick5(obs, out),
            Self::GoalKick7 => kick7(obs, out),
            Self::GoalShoot => {
                out[0] = 1.0;
                out[1] = keeper_projection(obs);
            }
            Self::PlatformOrig => platform_orig(obs, out),
            Self::PlatformGym => {
                out[0] = 1.0;
                out[1..].copy_from_slice(&obs[..GYM_OBS_DIM]);
            }
        }
    }
}

/// The unit vector `(b − k)/‖b − k‖` from the keeper to the ball (NaN when they coincide).
fn keeper_to_ball(state: &[f64]) -> (f64, f64) {
    let ex = state[BX] - state[KX];
    let ey = state[BY] - state[KY];
    let norm = (ex * ex + ey * ey).sqrt();
    (ex / norm, ey / norm)
}

/// `(1, bx, by, dx, dy)`.
fn kick5(state: &[f64], out: &mut [f64]) {
    let (dx, dy) = keeper_to_ball(state);
    out.copy_from_slice(&[1.0, state[BX], state[BY], dx, dy]);
}

/// `(1, bx, by, bx², by², dx, dy)`.
fn kick7(state: &[f64], out: &mut [f64]) {
    let (bx, by) = (state[BX], state[BY]);
    let (dx, dy) = keeper_to_ball(state);
    out.copy_from_slice(&[1.0, bx, by, bx * bx, by * by, dx, dy]);
}

/// The keeper's projection onto the goal line (`docs/algorithms.md` §6.1): the
/// y-value at `x = 20` of the line through keeper and ball,
/// `g = by + (ky − by)/(kx − bx) · (20 − bx)`, clipped to `[−7.01, 14.02]` (sic, both code bases);
/// if `kx == bx`, `−7.01` when `ky < by`, else `+7.01`, without the clip.
///
/// # Panics
/// If `state` is shorter than 12 entries (it is a Goal state, read at `kx ky bx by`).
pub fn keeper_projection(state: &[f64]) -> f64 {
    let (kx, ky, bx, by) = (state[KX], state[KY], state[BX], state[BY]);
    if kx == bx {
        return if ky < by { -GOAL_HALF_WIDTH } else { GOAL_HALF_WIDTH };
    }
    let g = by + (ky - by) / (kx - bx) * (GOAL_LINE_X - bx);
    g.clamp(-GOAL_HALF_WIDTH, GOAL_WIDTH)
}

/// ORIG's 5 platform features: the raw integers divided by (275, 275, 235, 1035, 1) with Python 2
/// integer division (floor), e.g. platform 1 → (0, 1, 0, 0, 0).
fn orig_platform_features(x: f64) -> [f64; PLATFORM_FEATURES] {
    let scale = &OBS_SCALE[ORIGINAL_OBS_DIM..];
    let mut out = platform_features(x);
    for (v, s) in out.iter_mut().zip(scale) {
        *v = (*v / s).floor();
    }
    out
}

/// ORIG Platform: `(1, (x + 20)/1055, ẋ/100, ex/1035, (ėx + 30)/60, ⌊w1/275⌋, ⌊w2/275⌋,
/// ⌊gap/235⌋, ⌊pos/1035⌋, ⌊dh/1⌋)`.
fn platform_orig(obs: &[f64], out: &mut [f64]) {
    out[0] = 1.0;
    for i in 0..ORIGINAL_OBS_DIM {
        out[1 + i] = (obs[i] + OBS_SHIFT[i]) / OBS_SCALE[i];
    }
    out[1 + ORIGINAL_OBS_DIM..].copy_from_slice(&orig_platform_features(obs[0]));
}

/// Goal's reference parameter policy (§6.1): action 0 kick-to with `kick` features (θ0: target
/// `x = 2.5 + bx + 1.25·dx`, `y = (5/6)·by + (5/3)·dy`, covariance 0.01·I), actions 1 and 2
/// shoot-goal on `(1, g)` (θ0 bias +6.01 and −6.01, std 0.01); [`ScoreForm::Code`].
///
/// # Panics
/// If `kick` is not [`ParamFeatures::GoalKick5`] or [`ParamFeatures::GoalKick7`].
pub fn goal_policy(kick: ParamFeatures) -> GaussianSpec {
    let shoot_h = GOAL_HALF_WIDTH - 1.0;
    let kick_spec =
        ActionPolicySpec { features: kick, param_dim: 2, constant: 0.01, constant_is: NoiseConstant::Variance };
    let shoot = ActionPolicySpec {
        features: ParamFeatures::GoalShoot,
        param_dim: 1,
        constant: 0.01,
        constant_is: NoiseConstant::Std,
    };
    let mut theta0 = goal_kick_theta0(kick);
    theta0.extend([shoot_h, 0.0, -shoot_h, 0.0]);
    GaussianSpec { actions: vec![kick_spec, shoot.clone(), shoot], score: ScoreForm::Code, theta0 }
}

/// θ0 of kick-to, target-x weights then target-y weights (§6.1): xfear = 50/40, yfear = 50/30,
/// caution = 5/30.
fn goal_kick_theta0(kick: ParamFeatures) -> Vec<f64> {
    let x_fear = 50.0 / 40.0;
    let y_fear = 50.0 / 30.0;
    let keep = 1.0 - 5.0 / 30.0;
    match kick {
        ParamFeatures::GoalKick5 => vec![2.5, 1.0, 0.0, x_fear, 0.0, 0.0, 0.0, keep, 0.0, y_fear],
        ParamFeatures::GoalKick7 => {
            vec![2.5, 1.0, 0.0, 0.0, 0.0, x_fear, 0.0, 0.0, 0.0, keep, 0.0, 0.0, 0.0, y_fear]
        }
        other => panic!("goal_policy needs GoalKick5 or GoalKick7 features, not {other:?}"),
    }
}

/// Platform's reference parameter policy (§6.2): run, hop and leap on the same `features`, 1-d
/// parameters sampled with std 0.1, 0.1 and 0.01, θ0 zero except the bias weights 3, 10 and 400;
/// [`ScoreForm::Code`].
///
/// # Panics
/// If `features` is not [`ParamFeatures::PlatformOrig`] or [`ParamFeatures::PlatformGym`].
pub fn platform_policy(features: ParamFeatures) -> GaussianSpec {
    assert!(
        matches!(features, ParamFeatures::PlatformOrig | ParamFeatures::PlatformGym),
        "platform_policy needs PlatformOrig or PlatformGym features, not {features:?}"
    );
    let k = features.dim();
    let mut theta0 = vec![0.0; 3 * k];
    let mut actions = Vec::with_capacity(3);
    for (a, (bias, std)) in [(3.0, 0.1), (10.0, 0.1), (400.0, 0.01)].into_iter().enumerate() {
        theta0[a * k] = bias;
        actions.push(ActionPolicySpec { features, param_dim: 1, constant: std, constant_is: NoiseConstant::Std });
    }
    GaussianSpec { actions, score: ScoreForm::Code, theta0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Goal state with the keeper at `k` and the ball at `b`, everything else 0.
    fn goal_state(k: (f64, f64), b: (f64, f64)) -> [f64; 14] {
        let mut s = [0.0; 14];
        (s[KX], s[KY], s[BX], s[BY]) = (k.0, k.1, b.0, b.1);
        s
    }

    fn eval(f: ParamFeatures, obs: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; f.dim()];
        f.eval(obs, &mut out);
        out
    }

    #[test]
    fn dims_fit_the_stack_buffer() {
        use ParamFeatures::*;
        let all = [GoalKick5, GoalKick7, GoalShoot, PlatformOrig, PlatformGym];
        assert_eq!(all.map(ParamFeatures::dim), [5, 7, 2, 10, 10]);
        assert_eq!(all.map(ParamFeatures::input_dim), [14, 14, 14, 4, 9]);
        assert_eq!(all.iter().map(|f| f.dim()).max(), Some(ParamFeatures::MAX_DIM));
    }

    #[test]
    fn keeper_projection_by_hand() {
        // g = by + (ky − by)/(kx − bx)·(20 − bx)
        assert_eq!(keeper_projection(&goal_state((12.0, -3.0), (16.0, 4.0))), 11.0);
        assert_eq!(keeper_projection(&goal_state((18.0, 8.0), (10.0, 0.0))), 10.0, "kept above 7.01");
        assert_eq!(keeper_projection(&goal_state((18.0, 14.0), (10.0, 0.0))), 14.02, "17.5 clipped");
        assert_eq!(keeper_projection(&goal_state((18.0, -10.0), (10.0, 0.0))), -7.01, "−12.5 clipped");
        assert_eq!(keeper_projection(&goal_state((14.0, 1.0), (10.0, 1.0))), 1.0, "flat line");
    }

    #[test]
    fn keeper_projection_vertical_line() {
        assert_eq!(keeper_projection(&goal_state((15.0, 2.0), (15.0, 5.0))), -7.01, "ky < by");
        assert_eq!(keeper_projection(&goal_state((15.0, 8.0), (15.0, 5.0))), 7.01, "ky > by");
        assert_eq!(keeper_projection(&goal_state((15.0, 5.0), (15.0, 5.0))), 7.01, "ky == by");
    }

    #[test]
    fn kick_features_by_hand() {
        // keeper (1, 1) → ball (4, 5): (3, 4)/5.
        let s = goal_state((1.0, 1.0), (4.0, 5.0));
        assert_eq!(eval(ParamFeatures::GoalKick5, &s), [1.0, 4.0, 5.0, 0.6, 0.8]);
        assert_eq!(eval(ParamFeatures::GoalKick7, &s), [1.0, 4.0, 5.0, 16.0, 25.0, 0.6, 0.8]);
        // g = 5 + (4/3)·16 = 26.3 → clipped to 14.02.
        assert_eq!(eval(ParamFeatures::GoalShoot, &s), [1.0, 14.02]);
    }

    #[test]
    fn kick_direction_is_nan_when_ball_is_on_keeper() {
        let s = goal_state((10.0, 0.0), (10.0, 0.0));
        let psi = eval(ParamFeatures::GoalKick5, &s);
        assert_eq!(psi[..3], [1.0, 10.0, 0.0]);
        assert!(psi[3].is_nan() && psi[4].is_nan());
        assert_eq!(eval(ParamFeatures::GoalShoot, &s), [1.0, 7.01]);
    }

    #[test]
    fn goal_features_read_only_the_first_14_entries() {
        let mut obs = [0.0; 17];
        obs[..14].copy_from_slice(&goal_state((1.0, 1.0), (4.0, 5.0)));
        obs[14..].copy_from_slice(&[9.0, 9.0, 9.0]);
        assert_eq!(eval(ParamFeatures::GoalKick5, &obs), [1.0, 4.0, 5.0, 0.6, 0.8]);
    }

    #[test]
    fn platform_orig_integer_division() {
        assert_eq!(orig_platform_features(0.0), [0.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(orig_platform_features(474.999), [0.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(orig_platform_features(475.0), [1.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(orig_platform_features(984.9), [1.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(orig_platform_features(985.0), [0.0; 5]);
    }

    #[test]
    fn platform_orig_by_hand() {
        let psi = eval(ParamFeatures::PlatformOrig, &[500.0, 50.0, 600.0, 0.0]);
        let expected = [1.0, 520.0 / 1055.0, 0.5, 600.0 / 1035.0, 0.5, 1.0, 0.0, 1.0, 0.0, 0.0];
        assert_eq!(psi, expected);
    }

    #[test]
    fn platform_gym_prepends_the_bias() {
        let obs = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];
        assert_eq!(eval(ParamFeatures::PlatformGym, &obs), [1.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]);
    }

    #[test]
    #[should_panic(expected = "observation of length 3")]
    fn short_observation_panics() {
        eval(ParamFeatures::PlatformOrig, &[0.0; 3]);
    }

    #[test]
    fn reference_definitions_are_valid() {
        for spec in [
            goal_policy(ParamFeatures::GoalKick5),
            goal_policy(ParamFeatures::GoalKick7),
            platform_policy(ParamFeatures::PlatformOrig),
            platform_policy(ParamFeatures::PlatformGym),
        ] {
            spec.validate().unwrap();
        }
        assert_eq!(goal_policy(ParamFeatures::GoalKick7).theta_len(), 7 * 2 + 2 + 2);
        assert_eq!(platform_policy(ParamFeatures::PlatformGym).theta_len(), 30);
    }

    #[test]
    #[should_panic(expected = "GoalKick5 or GoalKick7")]
    fn goal_policy_needs_kick_features() {
        goal_policy(ParamFeatures::GoalShoot);
    }

    #[test]
    #[should_panic(expected = "PlatformOrig or PlatformGym")]
    fn platform_policy_needs_platform_features() {
        platform_policy(ParamFeatures::GoalKick5);
    }

    #[test]
    fn kick7_theta0_gives_the_same_mean_as_kick5() {
        let s = goal_state((3.0, -2.0), (7.0, 4.0));
        let mean = |kick: ParamFeatures| {
            let spec = goal_policy(kick);
            let psi = eval(kick, &s);
            let k = kick.dim();
            [0, 1].map(|d| psi.iter().zip(&spec.theta0[d * k..]).map(|(p, t)| p * t).sum::<f64>())
        };
        assert_eq!(mean(ParamFeatures::GoalKick5), mean(ParamFeatures::GoalKick7));
    }

    #[test]
    fn serde_names_are_kebab_case() {
        let json = serde_json::to_string(&ParamFeatures::GoalKick5).unwrap();
        assert_eq!(json, "\"goal-kick5\"");
        let back: ParamFeatures = serde_json::from_str("\"platform-orig\"").unwrap();
        assert_eq!(back, ParamFeatures::PlatformOrig);
    }
}

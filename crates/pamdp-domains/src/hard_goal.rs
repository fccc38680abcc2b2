//! HyAR's Hard Goal (Li et al., ICLR 2022; `docs/hybrid-domains.md` §2): Robot Soccer Goal (the gym
//! port, [`crate::goal`]) behind HyAR's interface of 11 actions, with the shot split into ten
//! shots at segments of the goal line, and HyAR's scaled 17-value observation.
//!
//! Action 0 is kick-to with two parameters; actions 1–5 and 6–10 are shots at segment j = k − 1
//! and k − 6 (Goal's shoot-left and shoot-right, which behave alike), one parameter x each. All
//! parameters are nominally in [-1, 1] and are not clipped until Goal's own clip. A shot aims at
//! `t = x·m_j + o_j` on the normalised goal line, with HyAR's segment table (whose medians are
//! negative, so x = +1 aims at a segment's first bound, and whose third segment `[0.2, 0.2]` is
//! degenerate: actions 3 and 8 always aim at t = 0.2); then the scaling of HyAR's wrappers,
//! with float32-derived constants, gives Goal's kick target `(40·(x₀+1)/2, 30·(x₁+1)/2 − 15)` and
//! shot height `14.02…·(t+1)/2 − 7.01…`, which Goal clips to its bounds.
//!
//! The observation is Goal's 14 raw values, the unit vector from keeper to ball and the
//! keeper's projection onto the goal line (clipped to [-7.01, 14.02], as the reference), each
//! mapped by `2(v − low)/(high − low) − 1` with the reference's float32 bounds (not clipped).

use pamdp_core::{BoxSpace, Env, EnvError, Noise, NoiseState, Outcome, ParamAction, ParamActionSpace, Step};

use crate::goal::{GoalEnv, GoalParams, GoalState, KICK_TO, SHOOT_GOAL_LEFT, SHOOT_GOAL_RIGHT, goal_features};

/// The number of actions: kick-to and ten shots.
pub const NUM_ACTIONS: usize = 11;
/// The length of the observation.
pub const OBS_DIM: usize = 17;

/// HyAR's segment table `c_rate` (five segments per side; the third is HyAR's `[0.2, 0.2]`).
const SEGMENTS: [[f64; 2]; 5] = [[-1.0, -0.6], [-0.6, -0.2], [0.2, 0.2], [0.2, 0.6], [0.6, 1.0]];

/// The observation's lower bounds (float32 values of the reference's boxes).
const LOW: [f64; OBS_DIM] = [
    -0.0,
    -15.0,
    -1.0,
    -1.0,
    -3.1415927410125732,
    -0.0,
    -15.0,
    -1.0,
    -1.0,
    -3.1415927410125732,
    -0.0,
    -15.0,
    -3.0,
    -3.0,
    -1.0,
    -1.0,
    -7.010000228881836,
];
/// The observation's box widths, `high − low` computed in float32.
const DEN: [f64; OBS_DIM] = [
    20.0,
    30.0,
    2.0,
    2.0,
    6.2831854820251465,
    20.0,
    30.0,
    2.0,
    2.0,
    6.2831854820251465,
    20.0,
    30.0,
    6.0,
    6.0,
    2.0,
    2.0,
    21.030000686645508,
];
/// The kick target's scaling: width and lower bound of x and of y.
const KICK_X: (f64, f64) = (40.0, 0.0);
const KICK_Y: (f64, f64) = (30.0, -15.0);
/// The shot height's scaling (float32 bounds ±7.01).
const SHOT_H: (f64, f64) = (14.020000457763672, -7.010000228881836);
/// Hard Goal with the randomness of `N`.
#[derive(Debug, Clone)]
pub struct HardGoalEnv<N: Noise> {
    goal: GoalEnv<N>,
    goal_action: ParamAction,
    executed: [f64; 2],
    executed_len: usize,
    obs: [f64; OBS_DIM],
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
}

impl<N: Noise> HardGoalEnv<N> {
    /// A fresh environment; no episode runs until `reset`.
    pub fn new(noise: N) -> Self {
        let inf = f64::INFINITY;
        let mut low = vec![-inf; OBS_DIM];
        let mut high = vec![inf; OBS_DIM];
        for i in 14..OBS_DIM {
            (low[i], high[i]) = (-1.0, 1.0);
        }
        let unit = |n: usize| BoxSpace::new(vec![-1.0; n], vec![1.0; n]).expect("valid bounds");
        let mut actions = vec![("kick-to".to_owned(), unit(2))];
        for side in ["left", "right"] {
            actions.extend((0..SEGMENTS.len()).map(|j| (format!("shoot-{side}-{j}"), unit(1))));
        }
        Self {
            goal: GoalEnv::new(GoalParams::default(), noise),
            goal_action: ParamAction::new(KICK_TO, Vec::with_capacity(2)),
            executed: [0.0; 2],
            executed_len: 0,
            obs: [0.0; OBS_DIM],
            observation_space: BoxSpace::new(low, high).expect("valid bounds"),
            action_space: ParamActionSpace::new(actions).expect("valid action space"),
        }
    }

    /// The Goal environment underneath.
    pub fn goal(&self) -> &GoalEnv<N> {
        &self.goal
    }

    /// Starts an episode from a complete Goal state (no draws).
    pub fn reset_to(&mut self, state: GoalState) -> Result<&[f64], EnvError> {
        self.goal.reset_to(state)?;
        self.refresh();
        Ok(&self.obs)
    }

    /// The Goal action and its (unclipped) parameters that Hard Goal's action `action` becomes.
    pub fn goal_action(action: &ParamAction, out: &mut ParamAction) {
        let k = action.index;
        if k == KICK_TO {
            let x = scale(KICK_X, action.params[0]);
            let y = scale(KICK_Y, action.params[1]);
            out.set(KICK_TO, &[x, y]);
        } else {
            let (goal_action, j) = if k <= 5 { (SHOOT_GOAL_LEFT, k - 1) } else { (SHOOT_GOAL_RIGHT, k - 6) };
            let [c0, c1] = SEGMENTS[j];
            let median = (c0 - c1) / 2.0;
            let offset = c0 - 1.0 * median;
            let t = action.params[0] * median + offset;
            out.set(goal_action, &[scale(SHOT_H, t)]);
        }
    }

    fn refresh(&mut self) {
        let s = self.goal.state();
        let mut v = [0.0; OBS_DIM];
        v[..14].copy_from_slice(&s[..14]);
        v[14..].copy_from_slice(&goal_features(s));
        for (o, ((v, low), den)) in self.obs.iter_mut().zip(v.iter().zip(&LOW).zip(&DEN)) {
            *o = 2.0 * (v - low) / den - 1.0;
        }
    }
}

/// HyAR's `range·(v + 1)/2 + low`, in that order.
fn scale((range, low): (f64, f64), v: f64) -> f64 {
    range * (v + 1.0) / 2.0 + low
}

impl<N: Noise> Env for HardGoalEnv<N> {
    fn name(&self) -> &'static str {
        "hard-goal"
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        self.goal.max_episode_steps()
    }

    fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        self.goal.reset(seed);
        self.refresh();
        &self.obs
    }

    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        self.action_space.check(action)?;
        Self::goal_action(action, &mut self.goal_action);
        let step = self.goal.step(&self.goal_action)?;
        let (reward, terminated, truncated, frames) = (step.reward, step.terminated, step.truncated, step.frames);
        self.executed_len = step.executed.len();
        self.executed[..self.executed_len].copy_from_slice(step.executed);
        self.refresh();
        let executed = &self.executed[..self.executed_len];
        Ok(Step { obs: &self.obs, reward, terminated, truncated, frames, executed })
    }

    fn observation(&self) -> &[f64] {
        &self.obs
    }

    fn state(&self) -> &[f64] {
        self.goal.state()
    }

    fn outcome(&self) -> Option<Outcome> {
        self.goal.outcome()
    }

    fn record_frames(&mut self, on: bool) -> bool {
        self.goal.record_frames(on)
    }

    fn recorded_frames(&self) -> &[f64] {
        self.goal.recorded_frames()
    }

    fn noise_state(&self) -> Option<NoiseState> {
        self.goal.noise_state()
    }

    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        self.goal.restore_noise(state)
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::ReplayNoise;

    use super::*;

    fn goal_params_of(k: usize, params: Vec<f64>) -> ParamAction {
        let mut out = ParamAction::default();
        HardGoalEnv::<ReplayNoise>::goal_action(&ParamAction::new(k, params), &mut out);
        out
    }

    #[test]
    fn the_documented_shots_and_kick() {
        assert_eq!(goal_params_of(5, vec![1.0]), ParamAction::new(SHOOT_GOAL_LEFT, vec![4.206000137329102]));
        for x in [-1.0, 0.3, 1.0] {
            assert_eq!(goal_params_of(3, vec![x]), ParamAction::new(SHOOT_GOAL_LEFT, vec![1.4020000457763668]));
            assert_eq!(goal_params_of(8, vec![x]).index, SHOOT_GOAL_RIGHT);
        }
        assert_eq!(goal_params_of(0, vec![0.3, 2.0]), ParamAction::new(KICK_TO, vec![26.0, 30.0]));
    }
}

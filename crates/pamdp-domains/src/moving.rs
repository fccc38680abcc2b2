//! gym-hybrid's `Moving-v0` and `Sliding-v0` (Hirtz 2022, `thomashirtz/gym-hybrid`;
//! `docs/hybrid-domains.md` §1): drive a point agent on the square field [-1, 1]² into a circular
//! target of radius 0.1 and stop there (speed exactly 0).
//!
//! Three actions: accelerate by `0.5·clip(p, 0, 1)`, turn by `(π/2)·clip(p, -1, 1)`, or brake
//! (speed − 0.1, or 0 below 0.1); every action then moves the agent once,
//! `x += (0.005·speed)·cos(angle)`. In Moving the agent moves along its heading θ; in Sliding it
//! keeps a separate direction of travel φ, to which acceleration adds the vector (value, θ)
//! (inertia), and turning changes θ but not φ.
//!
//! The reward is the step's decrease of the distance to the target minus 0.001, plus 1 for
//! stopping inside it; leaving the field or the 201st step ends the episode with −1. The
//! reference returns one `done` flag for all three endings; so does this environment
//! (`terminated`), naming the ending in [`Env::outcome`] (`goal`, `out`, `timeout`).
//!
//! The only random draws are the six unit draws of a reset, in the reference's order: target
//! x, y, radius (a consumed draw that leaves the radius at 0.1), agent x, y, heading.

use std::f64::consts::PI;

use pamdp_core::{BoxSpace, Env, EnvError, Noise, NoiseState, Outcome, ParamAction, ParamActionSpace, Step};

use crate::state_values::check_state_values;

/// Which of gym-hybrid's two agents moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kinematics {
    /// `Moving-v0`: the agent always moves along its heading θ.
    Moving,
    /// `Sliding-v0`: the agent moves along its own direction of travel φ (inertia).
    Sliding,
}

impl Kinematics {
    /// The domain's name (`moving`, `sliding`).
    pub fn name(self) -> &'static str {
        match self {
            Kinematics::Moving => "moving",
            Kinematics::Sliding => "sliding",
        }
    }
}

/// The index of ACCELERATE (parameter p ∈ [0, 1]).
pub const ACCELERATE: usize = 0;
/// The index of TURN (parameter p ∈ [-1, 1]).
pub const TURN: usize = 1;
/// The index of BREAK (no parameter), the reference's name for braking.
pub const BREAK: usize = 2;

/// The most a turn rotates the heading: π/2.
const MAX_TURN: f64 = PI / 2.0;
/// The most one acceleration adds to the speed.
const MAX_ACCELERATION: f64 = 0.5;
/// The time step of one move.
const DT: f64 = 0.005;
/// The cost of every step.
const PENALTY: f64 = 0.001;
/// What one brake takes off the speed.
const BREAK_VALUE: f64 = 0.1;
/// The field is [-FIELD, FIELD]².
const FIELD: f64 = 1.0;
/// The target's radius.
const TARGET_RADIUS: f64 = 0.1;
/// Steps after which the next one times out: the 201st step ends the episode.
const MAX_STEP: u32 = 200;
/// 2π, the heading's period.
const TWO_PI: f64 = 2.0 * PI;

/// The length of the observation.
pub const OBS_DIM: usize = 10;
/// The length of the raw state: `[x, y, speed, theta, phi, target x, target y, step]`.
pub const STATE_DIM: usize = 8;

/// The complete state of an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingState {
    /// The agent's position.
    pub x: f64,
    /// The agent's position.
    pub y: f64,
    /// The agent's speed (≥ 0).
    pub speed: f64,
    /// The agent's heading θ, in [0, 2π].
    pub theta: f64,
    /// Sliding's direction of travel φ (0 and unused in Moving).
    pub phi: f64,
    /// The target's centre.
    pub target_x: f64,
    /// The target's centre.
    pub target_y: f64,
    /// Steps taken in the episode.
    pub step: u32,
}

impl MovingState {
    /// The raw state, [`STATE_DIM`] values (the step count as a real).
    pub fn to_raw(&self) -> [f64; STATE_DIM] {
        [self.x, self.y, self.speed, self.theta, self.phi, self.target_x, self.target_y, f64::from(self.step)]
    }

    /// A state from its raw values, checked: finite values within ±1e6, a non-negative speed, a
    /// non-negative whole step count of at most 200.
    pub fn from_raw(domain: &'static str, raw: &[f64]) -> Result<Self, EnvError> {
        if raw.len() != STATE_DIM {
            return Err(EnvError::StateLength { domain, expected: STATE_DIM, got: raw.len() });
        }
        const FIELDS: [&str; STATE_DIM] = ["x", "y", "speed", "theta", "phi", "target_x", "target_y", "step"];
        let invalid = |i: usize, reason| EnvError::InvalidState { domain, field: FIELDS[i], value: raw[i], reason };
        check_state_values(domain, &FIELDS, raw)?;
        if raw[2] < 0.0 {
            return Err(invalid(2, "must not be negative"));
        }
        let step = raw[7];
        if step < 0.0 || step.fract() != 0.0 || step > f64::from(MAX_STEP) {
            return Err(invalid(7, "must be a whole number of steps from 0 to 200"));
        }
        Ok(Self {
            x: raw[0],
            y: raw[1],
            speed: raw[2],
            theta: raw[3],
            phi: raw[4],
            target_x: raw[5],
            target_y: raw[6],
            step: step as u32,
        })
    }

    /// The distance from the agent to the target's centre.
    fn distance(&self) -> f64 {
        let (dx, dy) = (self.x - self.target_x, self.y - self.target_y);
        libm::sqrt(dx * dx + dy * dy)
    }
}

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ending {
    Goal,
    Out,
    Timeout,
}

impl Ending {
    fn label(self) -> &'static str {
        match self {
            Ending::Goal => "goal",
            Ending::Out => "out",
            Ending::Timeout => "timeout",
        }
    }
}

/// Moving or Sliding with the randomness of `N`.
#[derive(Debug, Clone)]
pub struct MovingEnv<N> {
    kinematics: Kinematics,
    noise: N,
    state: MovingState,
    raw: [f64; STATE_DIM],
    obs: [f64; OBS_DIM],
    executed: [f64; 1],
    executed_len: usize,
    running: bool,
    ending: Option<Ending>,
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
}

impl<N: Noise> MovingEnv<N> {
    /// A fresh environment; no episode runs until `reset`.
    pub fn new(kinematics: Kinematics, noise: N) -> Self {
        let inf = f64::INFINITY;
        let observation_space = BoxSpace::new(
            vec![-inf, -inf, 0.0, -1.0, -1.0, -0.9, -0.9, 0.0, 0.0, 0.0],
            vec![inf, inf, inf, 1.0, 1.0, 0.9, 0.9, inf, 1.0, 1.005],
        )
        .expect("valid observation bounds");
        let action_space = ParamActionSpace::new([
            ("accelerate", BoxSpace::new(vec![0.0], vec![1.0]).expect("valid bounds")),
            ("turn", BoxSpace::new(vec![-1.0], vec![1.0]).expect("valid bounds")),
            ("break", BoxSpace::empty()),
        ])
        .expect("valid action space");
        let state =
            MovingState { x: 0.0, y: 0.0, speed: 0.0, theta: 0.0, phi: 0.0, target_x: 0.0, target_y: 0.0, step: 0 };
        Self {
            kinematics,
            noise,
            state,
            raw: state.to_raw(),
            obs: [0.0; OBS_DIM],
            executed: [0.0],
            executed_len: 0,
            running: false,
            ending: None,
            observation_space,
            action_space,
        }
    }

    /// Which agent moves.
    pub fn kinematics(&self) -> Kinematics {
        self.kinematics
    }

    /// Starts an episode from `state` (no draws).
    pub fn reset_to(&mut self, state: MovingState) -> &[f64] {
        self.start(state);
        &self.obs
    }

    fn start(&mut self, state: MovingState) {
        self.state = state;
        self.running = true;
        self.ending = None;
        self.executed_len = 0;
        self.refresh();
    }

    /// The six reset draws: target x, y, radius (consumed, the radius stays 0.1), agent x, y, θ.
    fn initial_state(&mut self) -> MovingState {
        let inner = FIELD - TARGET_RADIUS;
        let mut uniform = |low: f64, high: f64| low + (high - low) * self.noise.unit_uniform();
        let target_x = uniform(-inner, inner);
        let target_y = uniform(-inner, inner);
        let _radius = uniform(TARGET_RADIUS, TARGET_RADIUS);
        let x = uniform(-FIELD, FIELD);
        let y = uniform(-FIELD, FIELD);
        let theta = uniform(0.0, TWO_PI);
        MovingState { x, y, speed: 0.0, theta, phi: 0.0, target_x, target_y, step: 0 }
    }

    fn refresh(&mut self) {
        let s = &self.state;
        let d = s.distance();
        let (sin_theta, cos_theta) = libm::sincos(s.theta);
        let flag = if d > TARGET_RADIUS { 0.0 } else { 1.0 };
        self.obs =
            [s.x, s.y, s.speed, cos_theta, sin_theta, s.target_x, s.target_y, d, flag, f64::from(s.step) / 200.0];
        self.raw = s.to_raw();
    }

    /// Applies action `index` with the clipped parameter `p` and moves once.
    fn apply(&mut self, index: usize, p: f64) {
        let s = &mut self.state;
        match index {
            ACCELERATE => {
                let value = MAX_ACCELERATION * p;
                match self.kinematics {
                    Kinematics::Moving => s.speed += value,
                    Kinematics::Sliding => {
                        let (sin_d, cos_d) = libm::sincos(s.phi - s.theta);
                        let speed = libm::sqrt((value * value + s.speed * s.speed) + ((2.0 * value) * s.speed) * cos_d);
                        s.phi = s.theta + libm::atan2(s.speed * sin_d, value + s.speed * cos_d);
                        s.speed = speed;
                    }
                }
            }
            TURN => s.theta = floor_mod(s.theta + MAX_TURN * p, TWO_PI),
            _ => {
                s.speed = if s.speed < BREAK_VALUE { 0.0 } else { s.speed - BREAK_VALUE };
                if self.kinematics == Kinematics::Sliding && s.speed == 0.0 {
                    s.phi = s.theta;
                }
            }
        }
        let angle = match self.kinematics {
            Kinematics::Moving => s.theta,
            Kinematics::Sliding => s.phi,
        };
        let (sin_a, cos_a) = libm::sincos(angle);
        s.x += (DT * s.speed) * cos_a;
        s.y += (DT * s.speed) * sin_a;
    }
}

/// numpy's floating-point `a mod b` for b > 0: `fmod`, moved into [0, b) when negative.
fn floor_mod(a: f64, b: f64) -> f64 {
    let r = libm::fmod(a, b);
    if r < 0.0 {
        r + b
    } else if r == 0.0 {
        0.0
    } else {
        r
    }
}

impl<N: Noise> Env for MovingEnv<N> {
    fn name(&self) -> &'static str {
        self.kinematics.name()
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        Some(MAX_STEP + 1)
    }

    fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        if let Some(seed) = seed {
            self.noise.reseed(seed);
        }
        let state = self.initial_state();
        self.start(state);
        &self.obs
    }

    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        if !self.running {
            return Err(EnvError::NeedsReset);
        }
        self.action_space.check(action)?;
        let p = match action.index {
            ACCELERATE => action.params[0].clamp(0.0, 1.0),
            TURN => action.params[0].clamp(-1.0, 1.0),
            _ => 0.0,
        };
        self.executed = [p];
        self.executed_len = action.params.len();
        let last_distance = self.state.distance();
        self.state.step += 1;
        self.apply(action.index, p);
        let s = &self.state;
        let d = s.distance();
        let (reward, ending) = if d < TARGET_RADIUS && s.speed == 0.0 {
            (((last_distance - d) - PENALTY) + 1.0, Some(Ending::Goal))
        } else if s.x.abs() > FIELD || s.y.abs() > FIELD {
            (-1.0, Some(Ending::Out))
        } else if s.step > MAX_STEP {
            (-1.0, Some(Ending::Timeout))
        } else {
            ((last_distance - d) - PENALTY, None)
        };
        self.refresh();
        self.ending = ending;
        self.running = ending.is_none();
        if let Err(err) = self.noise.end_step() {
            self.running = false;
            return Err(err.into());
        }
        Ok(Step {
            obs: &self.obs,
            reward,
            terminated: ending.is_some(),
            truncated: false,
            frames: 1,
            executed: &self.executed[..self.executed_len],
        })
    }

    fn observation(&self) -> &[f64] {
        &self.obs
    }

    fn state(&self) -> &[f64] {
        &self.raw
    }

    fn outcome(&self) -> Option<Outcome> {
        self.ending.map(|e| Outcome { label: e.label(), success: e == Ending::Goal })
    }

    fn noise_state(&self) -> Option<NoiseState> {
        self.noise.snapshot()
    }

    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        if self.noise.restore(state) { Ok(()) } else { Err(EnvError::NoiseNotRestorable { env: self.name() }) }
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::{ReplayNoise, ZeroNoise};

    use super::*;

    /// The reset draws of golden `Moving-v0` episode 0 (seed 1000) rebuild the documented start.
    fn documented_start() -> MovingState {
        MovingState {
            x: -0.5935041149106424,
            y: 0.05751805124010523,
            speed: 0.0,
            theta: 1.2003163481418562,
            phi: 0.0,
            target_x: 0.038494328355112906,
            target_y: 0.18691532461139337,
            step: 0,
        }
    }

    #[test]
    fn a_turn_at_rest_rotates_without_moving_and_costs_the_penalty() {
        let mut env = MovingEnv::new(Kinematics::Moving, ZeroNoise);
        env.reset_to(documented_start());
        let step = env.step(&ParamAction::new(TURN, vec![-0.6355785007892831])).unwrap();
        assert_eq!(step.reward, -0.001);
        assert!(!step.done());
        let raw = env.state();
        assert_eq!((raw[0], raw[1], raw[3]), (-0.5935041149106424, 0.05751805124010523, 0.20195197371224294));
    }

    #[test]
    fn reset_maps_its_six_draws_in_the_reference_order() {
        let draws = vec![0.25, 0.75, 0.5, 0.0, 0.5, 0.5];
        let mut env = MovingEnv::new(Kinematics::Sliding, ReplayNoise::new(vec![draws]));
        let obs = env.reset(None).to_vec();
        assert_eq!(&obs[..3], &[-1.0, 0.0, 0.0]);
        assert_eq!((obs[5], obs[6]), (-0.9 + 1.8 * 0.25, -0.9 + 1.8 * 0.75));
        assert_eq!(env.state()[3], PI);
        assert_eq!(obs[9], 0.0);
    }

    #[test]
    fn stopping_inside_the_target_scores_and_braking_stops_below_the_brake_value() {
        let start = MovingState {
            x: 0.0,
            y: 0.0,
            speed: 0.05,
            theta: 0.0,
            target_x: 0.02,
            target_y: 0.0,
            ..documented_start()
        };
        let mut env = MovingEnv::new(Kinematics::Moving, ZeroNoise);
        env.reset_to(start);
        let step = env.step(&ParamAction::new(BREAK, vec![])).unwrap();
        assert!(step.terminated && !step.truncated);
        assert_eq!(step.reward, ((0.02 - 0.02) - 0.001) + 1.0);
        assert_eq!(env.outcome().map(|o| (o.label, o.success)), Some(("goal", true)));
        assert!(matches!(env.step(&ParamAction::new(BREAK, vec![])), Err(EnvError::NeedsReset)));
    }

    #[test]
    fn the_201st_step_times_out_and_leaving_the_field_ends_with_minus_one() {
        let mut env = MovingEnv::new(Kinematics::Moving, ZeroNoise);
        env.reset_to(MovingState { step: 200, ..documented_start() });
        let step = env.step(&ParamAction::new(BREAK, vec![])).unwrap();
        assert_eq!((step.reward, step.terminated, step.obs[9]), (-1.0, true, 1.005));
        assert_eq!(env.outcome().map(|o| o.label), Some("timeout"));
        env.reset_to(MovingState { x: 0.9999, speed: 1.0, theta: 0.0, ..documented_start() });
        let step = env.step(&ParamAction::new(ACCELERATE, vec![0.0])).unwrap();
        assert_eq!((step.reward, step.terminated), (-1.0, true));
        assert_eq!(env.outcome().map(|o| o.label), Some("out"));
    }

    #[test]
    fn parameters_are_clipped_and_bad_actions_change_nothing() {
        let mut env = MovingEnv::new(Kinematics::Moving, ZeroNoise);
        env.reset_to(documented_start());
        let step = env.step(&ParamAction::new(ACCELERATE, vec![7.0])).unwrap();
        assert_eq!(step.executed, &[1.0]);
        assert_eq!(env.state()[2], 0.5);
        let before = env.state().to_vec();
        assert!(matches!(env.step(&ParamAction::new(TURN, vec![f64::NAN])), Err(EnvError::Action(_))));
        assert!(matches!(env.step(&ParamAction::new(3, vec![])), Err(EnvError::Action(_))));
        assert!(matches!(env.step(&ParamAction::new(BREAK, vec![1.0])), Err(EnvError::Action(_))));
        assert_eq!(env.state(), before.as_slice());
    }

    #[test]
    fn sliding_keeps_its_direction_of_travel_through_a_turn() {
        let start = MovingState { x: 0.0, y: 0.0, theta: 0.0, phi: 0.0, ..documented_start() };
        let mut env = MovingEnv::new(Kinematics::Sliding, ZeroNoise);
        env.reset_to(start);
        env.step(&ParamAction::new(ACCELERATE, vec![1.0])).unwrap();
        env.step(&ParamAction::new(TURN, vec![1.0])).unwrap();
        let raw = env.state();
        assert_eq!((raw[2], raw[3], raw[4]), (0.5, MAX_TURN, 0.0));
        assert_eq!((raw[0], raw[1]), (2.0 * (DT * 0.5), 0.0));
        // Accelerating along the new heading adds the two vectors: (0.5, 0) + (0.5, π/2).
        env.step(&ParamAction::new(ACCELERATE, vec![1.0])).unwrap();
        let raw = env.state();
        assert!((raw[2] - 0.5 * 2f64.sqrt()).abs() < 1e-15 && (raw[4] - PI / 4.0).abs() < 1e-15);
    }

    #[test]
    fn the_heading_wraps_into_zero_to_two_pi() {
        assert_eq!(floor_mod(-0.5, TWO_PI), -0.5 + TWO_PI);
        assert_eq!(floor_mod(TWO_PI + 0.25, TWO_PI), libm::fmod(TWO_PI + 0.25, TWO_PI));
        assert_eq!(floor_mod(-TWO_PI, TWO_PI).to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn raw_states_round_trip_and_bad_ones_are_refused() {
        let s = documented_start();
        assert_eq!(MovingState::from_raw("moving", &s.to_raw()).unwrap(), s);
        assert!(matches!(MovingState::from_raw("moving", &[0.0; 3]), Err(EnvError::StateLength { .. })));
        let mut raw = s.to_raw();
        raw[7] = 2.5;
        assert!(matches!(MovingState::from_raw("moving", &raw), Err(EnvError::InvalidState { field: "step", .. })));
        raw[7] = 0.0;
        raw[2] = -1.0;
        assert!(matches!(MovingState::from_raw("moving", &raw), Err(EnvError::InvalidState { field: "speed", .. })));
    }
}

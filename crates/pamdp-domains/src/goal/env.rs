//! [`GoalEnv`]: the Robot Soccer Goal environment (`docs/domains.md` §1.4, §1.9, §1.12).

use pamdp_core::{BoxSpace, Env, EnvError, LiveNoise, Noise, NoiseState, Outcome, ParamAction, ParamActionSpace, Step};

use super::angles::angle_between;
use super::constants::{
    BALL, CATCH_PROBABILITY, CATCHABLE, GOAL_HALF_WIDTH, GOAL_LINE_X, GOAL_REWARD, HALF_PITCH_WIDTH, KICKABLE,
    MAX_TIME, PITCH_LENGTH, PLAYER, SETTLED_BALL_SPEED,
};
use super::keeper::{keeper_move, keeper_target};
use super::params::{GoalParams, KickTarget};
use super::physics::{advance, collide};
use super::player::{can_kick, kick_to, shoot_goal};
use super::scoring::{GoalOutcome, goal_distance, in_field, in_net};
use super::state::{Ball, GoalState, Player, STATE_DIM};
use crate::recorder::FrameRecorder;
use crate::variant::Variant;
use crate::vec2::Vec2;

/// Index of the kick-to action.
pub const KICK_TO: usize = 0;
/// Index of the shoot-goal-left action.
pub const SHOOT_GOAL_LEFT: usize = 1;
/// Index of the shoot-goal-right action (the same dynamics as shoot-goal-left).
pub const SHOOT_GOAL_RIGHT: usize = 2;

/// What the player does in every frame of a decision.
#[derive(Debug, Clone, Copy)]
enum Behaviour {
    KickTo(Vec2),
    Shoot(f64),
}

/// Robot Soccer Goal: a striker with the ball against a goalkeeper.
///
/// Actions (`docs/domains.md` §1.5): `0` kick-to(x, y) with `x ∈ [0, 40]`, `y ∈ [-15, 15]`;
/// `1` shoot-goal-left(h) and `2` shoot-goal-right(h) with `h ∈ [-7.01, 7.01]` (identical
/// dynamics). A kick-to decision lasts until the ball is kickable and slow; a shot lasts until
/// the episode ends. The observation is the raw 14-value state in both variants
/// ([`GoalState::to_raw`]). Reward: +50 for a goal, minus the ball's distance to the goal
/// for a catch, the ball leaving the field, or the timeout — the 100th decision, which
/// simulates nothing. Randomness comes only from `N`.
#[derive(Debug, Clone)]
pub struct GoalEnv<N: Noise = LiveNoise> {
    params: GoalParams,
    noise: N,
    state: GoalState,
    obs: [f64; STATE_DIM],
    executed: ParamAction,
    running: bool,
    outcome: Option<GoalOutcome>,
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
    recorder: FrameRecorder,
}

/// The action space of both variants (the paper's domain; the original does not clip to it).
pub fn goal_action_space() -> ParamActionSpace {
    let h = || BoxSpace::new(vec![-GOAL_HALF_WIDTH], vec![GOAL_HALF_WIDTH]);
    let kick = BoxSpace::new(vec![0.0, -HALF_PITCH_WIDTH], vec![PITCH_LENGTH, HALF_PITCH_WIDTH]);
    let spaces = [("kick-to", kick), ("shoot-goal-left", h()), ("shoot-goal-right", h())];
    ParamActionSpace::new(spaces.map(|(name, space)| (name, space.expect("constant bounds are valid"))))
        .expect("the Goal action space is well-formed")
}

/// The observation space: what a reset-started episode can reach. Positions and the striker's
/// unwrapped orientation are unbounded; speeds are capped per component (1 for the players,
/// 2.7 for the ball); the keeper's orientation is an `atan2`. (The gym port declares tighter
/// bounds that its states leave; see [`super::constants::STATE_SCALE`].)
fn goal_observation_space() -> BoxSpace {
    use std::f64::consts::PI;
    let inf = f64::INFINITY;
    let (p, b) = (PLAYER.speed_max, BALL.speed_max);
    let low = vec![-inf, -inf, -p, -p, -inf, -inf, -inf, -p, -p, -PI, -inf, -inf, -b, -b];
    let high = vec![inf, inf, p, p, inf, inf, inf, p, p, PI, inf, inf, b, b];
    BoxSpace::new(low, high).expect("the Goal observation space is well-formed")
}

impl GoalEnv<LiveNoise> {
    /// A Goal environment with live noise seeded by `seed`.
    pub fn from_seed(params: GoalParams, seed: u64) -> Self {
        Self::new(params, LiveNoise::new(seed))
    }
}

impl<N: Noise> GoalEnv<N> {
    /// A Goal environment drawing its randomness from `noise`. No episode runs until `reset`.
    pub fn new(params: GoalParams, noise: N) -> Self {
        Self {
            params,
            noise,
            state: GoalState::default(),
            obs: [0.0; STATE_DIM],
            executed: ParamAction::new(KICK_TO, Vec::with_capacity(2)),
            running: false,
            outcome: None,
            observation_space: goal_observation_space(),
            action_space: goal_action_space(),
            recorder: FrameRecorder::default(),
        }
    }

    /// The environment's options.
    pub fn params(&self) -> &GoalParams {
        &self.params
    }

    /// The complete simulator state.
    pub fn goal_state(&self) -> &GoalState {
        &self.state
    }

    /// Starts an episode from an arbitrary complete state (e.g. a recorded or hand-made one).
    pub fn reset_to(&mut self, state: GoalState) -> Result<&[f64], EnvError> {
        state.validate()?;
        self.start(state);
        Ok(&self.obs)
    }

    /// How the finished episode ended.
    pub fn goal_outcome(&self) -> Option<GoalOutcome> {
        self.outcome
    }

    fn start(&mut self, state: GoalState) {
        self.state = state;
        self.obs = state.to_raw();
        self.running = true;
        self.outcome = None;
        self.executed.params.clear();
        self.recorder.clear();
    }

    /// The initial state of `docs/domains.md` §1.4: the player on the half-way line at a uniform
    /// height, facing the goal centre with the ball at its feet; the keeper on the ball's line
    /// to the goal.
    fn initial_state(&mut self) -> GoalState {
        let y0 = (-HALF_PITCH_WIDTH) + (HALF_PITCH_WIDTH - (-HALF_PITCH_WIDTH)) * self.noise.unit_uniform();
        let pos = Vec2::new(0.0, y0);
        let orientation = angle_between(pos, Vec2::new(GOAL_LINE_X, 0.0));
        let offset = match self.params.variant {
            Variant::GymPort => KICKABLE - 1e-12,
            Variant::Original => KICKABLE,
        };
        let ball = pos + offset * Vec2::from_angle(orientation);
        let keeper = keeper_target(ball);
        GoalState {
            player: Player { pos, vel: Vec2::ZERO, orientation },
            keeper: Player { pos: keeper, vel: Vec2::ZERO, orientation: angle_between(keeper, ball) },
            ball: Ball { pos: ball, vel: Vec2::ZERO },
            time: 0,
        }
    }

    /// Checks `action` and applies the variant's parameter handling, leaving the executed
    /// parameters in `self.executed`: the gym port clips every action to its box; the original
    /// leaves kick-to unbounded, and its shoot clips `h` itself (to the same box).
    fn behaviour(&mut self, action: &ParamAction) -> Result<Behaviour, EnvError> {
        self.executed.set(action.index, &action.params);
        if self.params.variant == Variant::Original && action.index == KICK_TO {
            self.action_space.check(&self.executed)?;
        } else {
            self.action_space.clip(&mut self.executed)?;
        }
        let x = &self.executed.params;
        Ok(match action.index {
            KICK_TO => match self.params.kick_target {
                KickTarget::Diagonal => Behaviour::KickTo(Vec2::new(x[0], x[0])),
                KickTarget::Point => Behaviour::KickTo(Vec2::new(x[0], x[1])),
            },
            _ => Behaviour::Shoot(x[0]),
        })
    }

    /// One simulator frame; returns the reward and, if the episode ended, how.
    #[inline]
    fn frame(&mut self, behaviour: Behaviour) -> (f64, Option<GoalOutcome>) {
        let GoalState { player, keeper, ball, .. } = &mut self.state;
        match behaviour {
            Behaviour::KickTo(target) => kick_to(&mut self.noise, player, ball, target),
            Behaviour::Shoot(h) => shoot_goal(&mut self.noise, player, ball, h),
        }
        keeper_move(&mut self.noise, keeper, ball);
        advance(&mut player.pos, &mut player.vel, PLAYER.decay);
        advance(&mut keeper.pos, &mut keeper.vel, PLAYER.decay);
        advance(&mut ball.pos, &mut ball.vel, BALL.decay);
        collide(player.disc(), keeper.disc());
        collide(player.disc(), ball.disc());
        collide(keeper.disc(), ball.disc());
        if in_net(ball.pos) {
            return (GOAL_REWARD, Some(GoalOutcome::Goal));
        }
        // The catch draw is consumed whenever the catch is tested, even though it always passes.
        let caught = self.noise.unit_uniform() <= CATCH_PROBABILITY && (keeper.pos - ball.pos).norm() < CATCHABLE;
        if caught {
            (-goal_distance(ball.pos), Some(GoalOutcome::Caught))
        } else if !in_field(ball.pos) {
            (-goal_distance(ball.pos), Some(GoalOutcome::Out))
        } else {
            (0.0, None)
        }
    }

    /// Runs the frames of one decision; returns (reward, frames, outcome).
    fn simulate(&mut self, kick: bool, behaviour: Behaviour) -> (f64, u32, Option<GoalOutcome>) {
        let mut frames = 0;
        loop {
            frames += 1;
            let (reward, outcome) = self.frame(behaviour);
            let state = &self.state;
            self.recorder.push(|| state.to_raw());
            if outcome.is_some() {
                return (reward, frames, outcome);
            }
            // A kick-to decision ends once the ball is at the player's feet and nearly still.
            let (player, ball) = (&self.state.player, &self.state.ball);
            if kick && can_kick(player, ball) && ball.vel.norm() <= SETTLED_BALL_SPEED {
                return (reward, frames, None);
            }
            if frames >= self.params.frame_limit {
                return (reward, frames, Some(GoalOutcome::FrameLimit));
            }
        }
    }
}

impl<N: Noise> Env for GoalEnv<N> {
    fn name(&self) -> &'static str {
        "goal"
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        Some(MAX_TIME)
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
        let behaviour = self.behaviour(action)?;
        self.recorder.clear();
        self.state.time += 1;
        let (reward, frames, outcome) = if self.state.time == MAX_TIME {
            (-goal_distance(self.state.ball.pos), 0, Some(GoalOutcome::Timeout))
        } else {
            self.simulate(action.index == KICK_TO, behaviour)
        };
        self.obs = self.state.to_raw();
        self.outcome = outcome;
        self.running = outcome.is_none();
        if let Err(err) = self.noise.end_step() {
            self.running = false;
            return Err(err.into());
        }
        let truncated = outcome == Some(GoalOutcome::FrameLimit);
        Ok(Step {
            obs: &self.obs,
            reward,
            terminated: outcome.is_some() && !truncated,
            truncated,
            frames,
            executed: &self.executed.params,
        })
    }

    fn observation(&self) -> &[f64] {
        &self.obs
    }

    fn state(&self) -> &[f64] {
        &self.obs
    }

    fn outcome(&self) -> Option<Outcome> {
        self.outcome.map(|o| Outcome { label: o.label(), success: o == GoalOutcome::Goal })
    }

    /// Records the raw state ([`Env::state`] layout) after every simulated frame of each step;
    /// off by default, when it costs nothing. Empty after a reset and after a step that simulated
    /// nothing.
    fn record_frames(&mut self, on: bool) -> bool {
        self.recorder.set(on);
        true
    }

    fn recorded_frames(&self) -> &[f64] {
        self.recorder.frames()
    }

    fn noise_state(&self) -> Option<NoiseState> {
        self.noise.snapshot()
    }

    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        if self.noise.restore(state) { Ok(()) } else { Err(EnvError::NoiseNotRestorable { env: self.name() }) }
    }
}

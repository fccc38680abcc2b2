//! The Goal domain's constants (`docs/domains.md` §1.1), as the expressions the reference
//! evaluates — `1 - 0.94` is `0.06000000000000005`, not `0.06`.

/// Length of the full pitch; the field used is `x ∈ [0, PITCH_LENGTH/2]`.
pub const PITCH_LENGTH: f64 = 40.0;
/// Width of the pitch, `y ∈ [-15, 15]`.
pub const PITCH_WIDTH: f64 = 30.0;
/// Width of the goal mouth.
pub const GOAL_WIDTH: f64 = 14.02;
/// Depth of the net behind the goal line.
pub const GOAL_DEPTH: f64 = 2.44;
/// Length of the goal area (only places the keeper at reset).
pub const GOAL_AREA_LENGTH: f64 = 5.5;
/// Width of the goal area (only places the keeper at reset).
pub const GOAL_AREA_WIDTH: f64 = 18.32;
/// Lowest dash and kick power.
pub const MIN_POWER: f64 = -100.0;
/// Highest dash and kick power.
pub const MAX_POWER: f64 = 100.0;
/// Player-to-ball centre distance at which the player may kick (`<=`).
pub const KICKABLE: f64 = 0.9 + 0.7;
/// Keeper-to-ball centre distance at which the keeper catches (`<`).
pub const CATCHABLE: f64 = 2.0;
/// Probability of a catch within reach (a draw is made anyway).
pub const CATCH_PROBABILITY: f64 = 1.0;
/// Turn damping: a turn is divided by `1 + INERTIA_MOMENT·|v|`.
pub const INERTIA_MOMENT: f64 = 5.0;
/// The `MAX_TIME`-th call of `step` is the timeout.
pub const MAX_TIME: u32 = 100;

/// The goal line, `x = PITCH_LENGTH / 2 = 20`.
pub const GOAL_LINE_X: f64 = PITCH_LENGTH / 2.0;
/// Half the pitch width, 15.
pub const HALF_PITCH_WIDTH: f64 = PITCH_WIDTH / 2.0;
/// Half the goal width, 7.01: the goal mouth is `|y| ≤ GOAL_HALF_WIDTH`.
pub const GOAL_HALF_WIDTH: f64 = GOAL_WIDTH / 2.0;
/// The back of the net, `x = 20 + 2.44`.
pub const NET_BACK_X: f64 = GOAL_LINE_X + GOAL_DEPTH;
/// The front of the goal area, `x = 20 - 5.5 = 14.5`.
pub const GOAL_AREA_X: f64 = GOAL_LINE_X - GOAL_AREA_LENGTH;
/// Half the goal-area width, 9.16.
pub const GOAL_AREA_HALF_WIDTH: f64 = GOAL_AREA_WIDTH / 2.0;
/// The keeper intercepts balls heading within `|y| ≤ 7.01 + 2.0` of the goal centre.
pub const INTERCEPT_HALF_WIDTH: f64 = GOAL_HALF_WIDTH + CATCHABLE;
/// The x of a shot's target, `20 + BALL.size = 20.4`.
pub const SHOT_TARGET_X: f64 = GOAL_LINE_X + BALL.size;
/// The reward of a goal.
pub const GOAL_REWARD: f64 = 50.0;
/// A kick-to decision ends once the ball is kickable and its speed is at most this.
pub const SETTLED_BALL_SPEED: f64 = 0.1;
/// The keeper's dash power when intercepting a shot.
pub const KEEPER_INTERCEPT_POWER: f64 = 20.0;
/// The keeper's dash power when following the ball.
pub const KEEPER_FOLLOW_POWER: f64 = 8.0;
/// The player's dash power when running to the ball.
pub const TO_BALL_POWER: f64 = 10.0;

/// Physical parameters of an entity (`docs/domains.md` §1.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntityConfig {
    /// Acceleration per unit of power.
    pub power_rate: f64,
    /// Radius.
    pub size: f64,
    /// Noise amplitude of `accelerate`.
    pub rand: f64,
    /// Per-component acceleration bound.
    pub accel_max: f64,
    /// Per-component speed bound.
    pub speed_max: f64,
    /// Velocity decay per frame.
    pub decay: f64,
}

/// The player and the keeper.
pub const PLAYER: EntityConfig =
    EntityConfig { power_rate: 0.006, size: 0.9, rand: 0.1, accel_max: 1.0, speed_max: 1.0, decay: 0.4 };

/// The ball.
pub const BALL: EntityConfig =
    EntityConfig { power_rate: 0.027, size: 0.4, rand: 0.05, accel_max: 2.7, speed_max: 2.7, decay: 0.94 };

/// The gym port's `SCALE_VECTOR` (`docs/domains.md` §1.13): the declared observation box is
/// `[-SHIFT, SCALE - SHIFT]` and `(s + SHIFT) / SCALE` maps a state into about `[0, 1]`.
pub const STATE_SCALE: [f64; 14] = {
    use std::f64::consts::PI;
    [20.0, 30.0, 2.0, 2.0, 2.0 * PI, 20.0, 30.0, 2.0, 2.0, 2.0 * PI, 20.0, 30.0, 6.0, 6.0]
};

/// The gym port's `SHIFT_VECTOR` (see [`STATE_SCALE`]).
pub const STATE_SHIFT: [f64; 14] = {
    use std::f64::consts::PI;
    [0.0, 15.0, 1.0, 1.0, PI, 0.0, 15.0, 1.0, 1.0, PI, 0.0, 15.0, 3.0, 3.0]
};

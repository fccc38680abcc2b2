//! The striker's behaviours (`docs/domains.md` §1.7): turning, dashing, kicking.

use std::f64::consts::PI;

use pamdp_core::Noise;

use super::angles::{angle_between, angle_close, angle_difference, norm_angle};
use super::constants::{
    BALL, GOAL_HALF_WIDTH, INERTIA_MOMENT, KICKABLE, MAX_POWER, MIN_POWER, PLAYER, SHOT_TARGET_X, TO_BALL_POWER,
};
use super::physics::accelerate;
use super::state::{Ball, Player};
use crate::vec2::Vec2;

/// Whether the ball is within kicking distance (`<=`).
#[inline]
pub fn can_kick(player: &Player, ball: &Ball) -> bool {
    in_kick_range((player.pos - ball.pos).norm())
}

#[inline]
fn in_kick_range(distance: f64) -> bool {
    distance <= KICKABLE
}

/// The fraction of a kick's power that reaches the ball at `distance`: less when the ball is
/// off to the side or far.
#[inline]
fn kick_power(player: &Player, ball: &Ball, distance: f64) -> f64 {
    let dir_diff = angle_difference(angle_between(player.pos, ball.pos), player.orientation);
    1.0 - 0.25 * dir_diff.abs() / PI - 0.25 * distance / KICKABLE
}

/// Turns towards the ball if not facing it, else dashes to it if it is out of reach.
#[inline]
fn to_ball<N: Noise>(noise: &mut N, player: &mut Player, ball: &Ball, distance: f64) {
    let ball_angle = angle_between(player.pos, ball.pos);
    if !angle_close(player.orientation, ball_angle) {
        let moment = norm_angle(ball_angle - player.orientation);
        player.orientation += moment / (1.0 + INERTIA_MOMENT * player.vel.norm());
    } else if !in_kick_range(distance) {
        let power = TO_BALL_POWER.clamp(MIN_POWER, MAX_POWER);
        accelerate(noise, &PLAYER, &mut player.vel, power, player.orientation);
    }
}

/// `kick_to(ball, target)`: if the ball is kickable, kick it with the velocity change that
/// makes its decaying travel end at `target`; otherwise move towards the ball.
#[inline]
pub fn kick_to<N: Noise>(noise: &mut N, player: &mut Player, ball: &mut Ball, target: Vec2) {
    let distance = (player.pos - ball.pos).norm();
    if !in_kick_range(distance) {
        to_ball(noise, player, ball, distance);
        return;
    }
    let fraction = kick_power(player, ball, distance);
    let accel = (1.0 - BALL.decay) * (target - player.pos) - ball.vel;
    let power = accel.norm() / (fraction * BALL.power_rate);
    let theta = libm::atan2(accel.y, accel.x);
    let direction = theta - player.orientation;
    let power = power.clamp(MIN_POWER, MAX_POWER) * fraction;
    accelerate(noise, &BALL, &mut ball.vel, power, player.orientation + direction);
}

/// `shoot_goal(ball, h)`: a kick towards `(20.4, h)`, with `h` clipped to the goal mouth.
#[inline]
pub fn shoot_goal<N: Noise>(noise: &mut N, player: &mut Player, ball: &mut Ball, h: f64) {
    let h = h.clamp(-GOAL_HALF_WIDTH, GOAL_HALF_WIDTH);
    kick_to(noise, player, ball, Vec2::new(SHOT_TARGET_X, h));
}

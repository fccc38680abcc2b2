//! The goalkeeper's fixed policy and its starting place (`docs/domains.md` §1.4, §1.8).

use pamdp_core::Noise;

use super::angles::angle_between;
use super::constants::{
    BALL, GOAL_AREA_HALF_WIDTH, GOAL_AREA_X, GOAL_LINE_X, INTERCEPT_HALF_WIDTH, KEEPER_FOLLOW_POWER,
    KEEPER_INTERCEPT_POWER, PITCH_LENGTH, PLAYER,
};
use super::physics::accelerate;
use super::state::{Ball, Player};
use crate::vec2::Vec2;

/// The keeper's move in one frame: if the ball's predicted resting point is past the goal
/// line on a line through the goal mouth (widened by the catch distance), run to the foot of
/// the perpendicular from the keeper to the ball's line; otherwise walk towards the predicted
/// resting point. Always one `accelerate` (three draws).
#[inline]
pub fn keeper_move<N: Noise>(noise: &mut N, keeper: &mut Player, ball: &Ball) {
    let ball_end = ball.pos + ball.vel / (1.0 - BALL.decay);
    let diff = ball_end - ball.pos;
    // The original divides unguarded; a zero `diff.x` then gives ±inf or NaN, which fails
    // the test below exactly as `grad = 0` does.
    let grad = if diff.x != 0.0 { diff.y / diff.x } else { 0.0 };
    let yint = ball.pos.y - grad * ball.pos.x;
    let goal_y = grad * PITCH_LENGTH / 2.0 + yint;
    let heading_for_goal =
        ball_end.x > GOAL_LINE_X && (-INTERCEPT_HALF_WIDTH..=INTERCEPT_HALF_WIDTH).contains(&goal_y) && grad != 0.0;
    if heading_for_goal {
        let grad2 = -1.0 / grad;
        let yint2 = keeper.pos.y - grad2 * keeper.pos.x;
        let bx = (yint2 - yint) / (grad - grad2);
        let by = grad * bx + yint;
        let angle = angle_between(keeper.pos, Vec2::new(bx, by));
        accelerate(noise, &PLAYER, &mut keeper.vel, KEEPER_INTERCEPT_POWER, angle);
        keeper.orientation = angle;
    } else {
        let angle = angle_between(keeper.pos, ball_end);
        keeper.orientation = angle;
        accelerate(noise, &PLAYER, &mut keeper.vel, KEEPER_FOLLOW_POWER, angle);
    }
}

/// Where the keeper starts: on the line from the ball to the goal centre, at the front of the
/// goal area (`x ≥ 14.5`), clipped to the goal area's width.
pub fn keeper_target(ball: Vec2) -> Vec2 {
    let grad = -ball.y / (GOAL_LINE_X - ball.x);
    let yint = ball.y - grad * ball.x;
    let x = if ball.x < GOAL_AREA_X {
        ball.x
    } else if ball.y < -GOAL_AREA_HALF_WIDTH {
        (-GOAL_AREA_HALF_WIDTH - yint) / grad
    } else {
        (GOAL_AREA_HALF_WIDTH - yint) / grad
    };
    let x = x.clamp(GOAL_AREA_X, GOAL_LINE_X);
    let y = (grad * x + yint).clamp(-GOAL_AREA_HALF_WIDTH, GOAL_AREA_HALF_WIDTH);
    Vec2::new(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pamdp_core::ZeroNoise;

    #[test]
    fn keeper_starts_at_the_goal_area_on_the_ball_goal_line() {
        let k = keeper_target(Vec2::new(1.0, -9.5));
        assert_eq!(k.x, 14.5);
        let expected_y = -9.5 + (9.5 / 19.0) * (14.5 - 1.0);
        assert!((k.y - expected_y).abs() < 1e-12);
        let clipped = keeper_target(Vec2::new(0.5, 15.0));
        assert!(clipped.y <= 9.16);
    }

    #[test]
    fn a_still_ball_draws_the_keeper_towards_it() {
        let mut keeper = Player { pos: Vec2::new(14.5, 0.0), ..Player::default() };
        let ball = Ball { pos: Vec2::new(10.0, 0.0), vel: Vec2::ZERO };
        keeper_move(&mut ZeroNoise, &mut keeper, &ball);
        assert_eq!(keeper.orientation, std::f64::consts::PI);
        assert!(keeper.vel.x < 0.0 && keeper.vel.x == -8.0 * 0.006);
    }

    #[test]
    fn a_shot_on_goal_is_intercepted_on_its_line() {
        let mut keeper = Player { pos: Vec2::new(18.0, 3.0), ..Player::default() };
        let ball = Ball { pos: Vec2::new(10.0, 0.0), vel: Vec2::new(1.0, 0.0001) };
        keeper_move(&mut ZeroNoise, &mut keeper, &ball);
        assert!(keeper.orientation < -1.5, "runs down to the ball's line: {}", keeper.orientation);
    }
}

//! How a Goal frame ends the episode, and its reward (`docs/domains.md` §1.11).

use super::constants::{GOAL_HALF_WIDTH, GOAL_LINE_X, HALF_PITCH_WIDTH, NET_BACK_X};
use crate::vec2::Vec2;

/// Whether the ball is in the net: `20 ≤ x ≤ 22.44` and `|y| ≤ 7.01`, inclusive.
#[inline]
pub fn in_net(ball: Vec2) -> bool {
    GOAL_LINE_X <= ball.x && ball.x <= NET_BACK_X && -GOAL_HALF_WIDTH <= ball.y && ball.y <= GOAL_HALF_WIDTH
}

/// Whether the ball is on the field: `0 ≤ x ≤ 20` and `|y| ≤ 15`, inclusive.
#[inline]
pub fn in_field(ball: Vec2) -> bool {
    0.0 <= ball.x && ball.x <= GOAL_LINE_X && -HALF_PITCH_WIDTH <= ball.y && ball.y <= HALF_PITCH_WIDTH
}

/// The reference's distance from the ball to the goal mouth; the (negated) reward of every
/// failure. Keeps the reference's quirk: behind the goal line and below the mouth it is
/// `7.01 - y`, not `-7.01 - y`, overstating the distance by 14.02.
pub fn goal_distance(ball: Vec2) -> f64 {
    if ball.x < GOAL_LINE_X {
        if ball.y < -GOAL_HALF_WIDTH {
            (ball - Vec2::new(GOAL_LINE_X, -GOAL_HALF_WIDTH)).norm()
        } else if ball.y > GOAL_HALF_WIDTH {
            (ball - Vec2::new(GOAL_LINE_X, GOAL_HALF_WIDTH)).norm()
        } else {
            GOAL_LINE_X - ball.x
        }
    } else if ball.y < -GOAL_HALF_WIDTH {
        GOAL_HALF_WIDTH - ball.y
    } else if ball.y > GOAL_HALF_WIDTH {
        ball.y - GOAL_HALF_WIDTH
    } else {
        0.0
    }
}

/// How a Goal episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GoalOutcome {
    /// The ball went into the net (+50).
    Goal,
    /// The keeper caught the ball.
    Caught,
    /// The ball left the field.
    Out,
    /// The 100th decision, which simulates nothing.
    Timeout,
    /// A decision exceeded the environment's frame limit (a safety net; the reference has
    /// none, and its decisions never come near it).
    FrameLimit,
}

impl GoalOutcome {
    /// The outcome's name in the golden files.
    pub fn label(self) -> &'static str {
        match self {
            GoalOutcome::Goal => "goal",
            GoalOutcome::Caught => "caught",
            GoalOutcome::Out => "out",
            GoalOutcome::Timeout => "timeout",
            GoalOutcome::FrameLimit => "frame-limit",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn net_and_field_bounds_are_inclusive() {
        assert!(in_net(Vec2::new(20.0, 7.01)));
        assert!(in_net(Vec2::new(22.44, -7.01)));
        assert!(!in_net(Vec2::new(19.999, 0.0)));
        assert!(in_field(Vec2::new(20.0, 15.0)));
        assert!(in_field(Vec2::new(0.0, -15.0)));
        assert!(!in_field(Vec2::new(-0.001, 0.0)));
    }

    #[test]
    fn goal_distance_matches_the_reference_including_its_quirk() {
        assert_eq!(goal_distance(Vec2::new(15.0, 0.0)), 5.0);
        assert_eq!(goal_distance(Vec2::new(17.0, 11.01)), 5.0);
        assert_eq!(goal_distance(Vec2::new(21.0, 9.01)), 9.01 - 7.01);
        assert_eq!(goal_distance(Vec2::new(21.0, -9.0)), 7.01 + 9.0, "sic: 7.01 - y");
        assert_eq!(goal_distance(Vec2::new(21.0, 0.0)), 0.0);
    }
}

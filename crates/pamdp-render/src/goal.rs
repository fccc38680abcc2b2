//! Drawing Robot Soccer Goal and Hard Goal (Goal behind HyAR's eleven actions,
//! `docs/hybrid-domains.md` §2): the attacking half pitch with its lines, goal mouth and net; the
//! striker (blue), keeper (red) and ball (white); and a whole episode's paths and decisions, Hard
//! Goal's mapped to the Goal actions they execute.

use std::f64::consts::FRAC_PI_2;

use plotters::prelude::DrawingBackend;
use plotters::style::Color;

use pamdp_core::{ParamAction, ZeroNoise};
use pamdp_domains::Domain;
use pamdp_domains::goal::constants::{
    BALL, CATCHABLE, GOAL_AREA_HALF_WIDTH, GOAL_AREA_X, GOAL_HALF_WIDTH, GOAL_LINE_X, HALF_PITCH_WIDTH, NET_BACK_X,
    PLAYER, SHOT_TARGET_X,
};
use pamdp_domains::goal::{KICK_TO, KickTarget, SHOOT_GOAL_RIGHT};
use pamdp_domains::hard_goal::{self, HardGoalEnv};

use crate::paint::{
    BALL_WHITE, GRASS, INK, LINE_WHITE, MARKER_YELLOW, NET_MESH, NET_SHADE, OPPONENT_RED, PLAYER_BLUE, PaintResult,
    Painter,
};
use crate::trajectory::{Decision, Trajectory};

/// The centre circle's radius (only its right half lies on the attacking half).
const CENTRE_CIRCLE_RADIUS: f64 = 9.15;
/// Width of a mowing stripe, in world units.
const STRIPE: f64 = 2.5;

/// Where the entities are in a raw Goal state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalPositions {
    /// The striker's position.
    pub player: (f64, f64),
    /// The striker's orientation.
    pub orientation: f64,
    /// The keeper's position.
    pub keeper: (f64, f64),
    /// The ball's position.
    pub ball: (f64, f64),
}

impl GoalPositions {
    /// Reads a raw 14-value state (the caller checks its length).
    pub fn from_raw(s: &[f64]) -> Self {
        Self { player: (s[0], s[1]), orientation: s[4], keeper: (s[5], s[6]), ball: (s[10], s[11]) }
    }
}

/// The static scene: grass, lines, goal and net.
pub fn draw_pitch<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    p.fill(GRASS[0])?;
    let mut x = -1.0;
    let mut k = 0;
    while x < NET_BACK_X + 1.0 {
        p.rect((x, HALF_PITCH_WIDTH + 1.0), (x + STRIPE, -HALF_PITCH_WIDTH - 1.0), GRASS[k % 2].filled())?;
        x += STRIPE;
        k += 1;
    }
    draw_net(p)?;
    let line = LINE_WHITE.stroke_width(2);
    p.rect((0.0, HALF_PITCH_WIDTH), (GOAL_LINE_X, -HALF_PITCH_WIDTH), line)?;
    p.rect((GOAL_AREA_X, GOAL_AREA_HALF_WIDTH), (GOAL_LINE_X, -GOAL_AREA_HALF_WIDTH), line)?;
    let arc = (0..=48).map(|i| {
        let t = -FRAC_PI_2 + std::f64::consts::PI * f64::from(i) / 48.0;
        (CENTRE_CIRCLE_RADIUS * t.cos(), CENTRE_CIRCLE_RADIUS * t.sin())
    });
    p.path(arc, line)?;
    p.disc((0.0, 0.0), 0.2, 2, LINE_WHITE)?;
    for y in [GOAL_HALF_WIDTH, -GOAL_HALF_WIDTH] {
        p.disc((GOAL_LINE_X, y), 0.25, 3, LINE_WHITE)?;
    }
    Ok(())
}

/// The net behind the goal mouth: a shaded box with a mesh.
fn draw_net<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    p.rect((GOAL_LINE_X, GOAL_HALF_WIDTH), (NET_BACK_X, -GOAL_HALF_WIDTH), NET_SHADE.filled())?;
    let mesh = NET_MESH.stroke_width(1);
    let mut y = -GOAL_HALF_WIDTH;
    while y <= GOAL_HALF_WIDTH {
        p.path([(GOAL_LINE_X, y), (NET_BACK_X, y)], mesh)?;
        y += 0.7;
    }
    let mut x = GOAL_LINE_X;
    while x <= NET_BACK_X + 1e-9 {
        p.path([(x, -GOAL_HALF_WIDTH), (x, GOAL_HALF_WIDTH)], mesh)?;
        x += GOAL_DEPTH_STEP;
    }
    p.rect((GOAL_LINE_X, GOAL_HALF_WIDTH), (NET_BACK_X, -GOAL_HALF_WIDTH), LINE_WHITE.stroke_width(2))
}

/// Spacing of the net's vertical mesh lines.
const GOAL_DEPTH_STEP: f64 = (NET_BACK_X - GOAL_LINE_X) / 4.0;

/// The keeper (with its catch radius), the striker (with a nose showing its orientation) and
/// the ball. Each entity's centre pixel is its solid colour.
pub fn draw_entities<DB: DrawingBackend>(p: &Painter<'_, DB>, state: &GoalPositions) -> PaintResult {
    p.circle(state.keeper, CATCHABLE, 4, OPPONENT_RED.mix(0.6).stroke_width(1))?;
    p.disc(state.keeper, PLAYER.size, 3, OPPONENT_RED)?;
    p.disc(state.player, PLAYER.size, 3, PLAYER_BLUE)?;
    let (x, y) = state.player;
    let (c, s) = (state.orientation.cos(), state.orientation.sin());
    let nose_from = (x + 0.55 * PLAYER.size * c, y + 0.55 * PLAYER.size * s);
    p.line(nose_from, (x + 1.5 * PLAYER.size * c, y + 1.5 * PLAYER.size * s), LINE_WHITE.stroke_width(2))?;
    p.circle(state.ball, BALL.size * 1.25, 3, INK.filled())?;
    p.disc(state.ball, BALL.size, 2, BALL_WHITE)
}

/// A whole episode: the pitch, the keeper's, striker's and ball's paths, a numbered marker at
/// each decision with its kick-to target or shot, and everyone's final positions.
pub fn draw_still<DB: DrawingBackend>(p: &Painter<'_, DB>, t: &Trajectory) -> PaintResult {
    draw_pitch(p)?;
    let states: Vec<GoalPositions> = t.frame_states().map(GoalPositions::from_raw).collect();
    p.path(states.iter().map(|s| s.keeper), OPPONENT_RED.stroke_width(2))?;
    p.path(states.iter().map(|s| s.player), PLAYER_BLUE.stroke_width(2))?;
    for s in states.iter().step_by(2) {
        p.disc(s.ball, 0.12, 1, BALL_WHITE)?;
    }
    for (i, d) in t.decisions.iter().enumerate() {
        draw_decision(p, t.spec.kick_target, i, goal_action(t.domain(), d.action), d)?;
    }
    if let Some(last) = states.last() {
        draw_entities(p, last)?;
    }
    p.caption(&t.summary())
}

/// The Goal action (kick-to, shoot-goal-left or shoot-goal-right) that action `a` of `domain`
/// executes: Goal's own; Hard Goal's through its mapping (`HardGoalEnv::goal_action`: 0
/// kick-to, 1–5 shoot-left, 6–10 shoot-right); `None` for an index the domain does not have.
pub fn goal_action(domain: Domain, a: usize) -> Option<usize> {
    match domain {
        Domain::Goal => (a <= SHOOT_GOAL_RIGHT).then_some(a),
        Domain::HardGoal if a < hard_goal::NUM_ACTIONS => {
            // Hard Goal's action 0 (kick-to) reads two parameters, its shots one; their values do
            // not change the action they become.
            let arity = if a == 0 { 2 } else { 1 };
            let mut executed = ParamAction::default();
            HardGoalEnv::<ZeroNoise>::goal_action(&ParamAction::new(a, vec![0.0; arity]), &mut executed);
            Some(executed.index)
        }
        _ => None,
    }
}

/// One decision's marker, at the ball where it was taken, and where its Goal action
/// `goal_action` aimed the ball.
fn draw_decision<DB: DrawingBackend>(
    p: &Painter<'_, DB>,
    rule: KickTarget,
    i: usize,
    goal_action: Option<usize>,
    d: &Decision,
) -> PaintResult {
    let Some(action) = goal_action else { return Ok(()) };
    let Some(target) = aim(rule, action, &d.params) else { return Ok(()) };
    if d.state_before.len() < 14 {
        return Ok(());
    }
    let from = GoalPositions::from_raw(&d.state_before).ball;
    let guide = MARKER_YELLOW.mix(0.9).stroke_width(1);
    p.path([from, target], guide)?;
    if action == KICK_TO {
        p.cross(target, 5, MARKER_YELLOW.stroke_width(2))?;
    } else {
        p.disc(target, 0.3, 3, MARKER_YELLOW)?;
    }
    p.circle(from, 0.7, 6, MARKER_YELLOW.stroke_width(2))?;
    let number = (i + 1).to_string();
    p.label(&number, from, (9, -21), 15.0, INK)?;
    p.label(&number, from, (8, -22), 15.0, MARKER_YELLOW)
}

/// Where Goal action `goal_action` with its executed `params` aimed the ball: the kick-to
/// target (`(x, x)` under the reference's rule) or the shot's point on the goal line; `None`
/// without parameters.
pub fn aim(rule: KickTarget, goal_action: usize, params: &[f64]) -> Option<(f64, f64)> {
    let first = *params.first()?;
    Some(match (goal_action, rule) {
        (KICK_TO, KickTarget::Diagonal) => (first, first),
        (KICK_TO, KickTarget::Point) => (first, params.get(1).copied().unwrap_or(0.0)),
        _ => (SHOT_TARGET_X, first),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    use pamdp_domains::goal::SHOOT_GOAL_LEFT;

    #[test]
    fn the_reference_rule_aims_kicks_at_the_diagonal_and_shots_at_the_goal_line() {
        assert_eq!(aim(KickTarget::Diagonal, KICK_TO, &[8.0, -3.0]), Some((8.0, 8.0)));
        assert_eq!(aim(KickTarget::Point, KICK_TO, &[8.0, -3.0]), Some((8.0, -3.0)));
        assert_eq!(aim(KickTarget::Diagonal, SHOOT_GOAL_LEFT, &[2.0]), Some((SHOT_TARGET_X, 2.0)));
        assert_eq!(aim(KickTarget::Diagonal, SHOOT_GOAL_LEFT, &[]), None);
    }

    #[test]
    fn hard_goal_actions_map_to_kick_to_and_both_shots() {
        assert_eq!(goal_action(Domain::HardGoal, 0), Some(KICK_TO));
        assert!((1..=5).all(|a| goal_action(Domain::HardGoal, a) == Some(SHOOT_GOAL_LEFT)));
        assert!((6..=10).all(|a| goal_action(Domain::HardGoal, a) == Some(SHOOT_GOAL_RIGHT)));
        assert_eq!(goal_action(Domain::HardGoal, 11), None);
        assert_eq!(goal_action(Domain::Goal, 2), Some(SHOOT_GOAL_RIGHT));
        assert_eq!(goal_action(Domain::Goal, 3), None);
        assert_eq!(goal_action(Domain::Platform, 0), None);
    }
}

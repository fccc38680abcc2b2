//! Drawing Moving and Sliding (`docs/hybrid-domains.md` §1): the square field [-1, 1]² with the
//! ground beyond its bounds, the target circle, the agent (blue) with its heading θ and its
//! velocity (the direction of travel: θ in Moving, φ in Sliding), and a whole episode's path
//! coloured by action.

use plotters::prelude::DrawingBackend;
use plotters::style::Color;

use pamdp_domains::Domain;
use pamdp_domains::moving::Kinematics;

use crate::paint::{
    ACTION_COLOURS, FLOOR, GRID, INK, OPPONENT_RED, OUT_OF_BOUNDS, PLAYER_BLUE, PaintResult, Painter, TARGET_TEAL,
    VELOCITY_MAGENTA,
};
use crate::trajectory::Trajectory;

/// The field is [-FIELD_HALF_SIDE, FIELD_HALF_SIDE]²; leaving it ends the episode (`out`).
pub const FIELD_HALF_SIDE: f64 = 1.0;
/// The target circle's radius, inside which the agent must stop.
pub const TARGET_RADIUS: f64 = 0.1;
/// The drawn agent's radius (the simulated agent is a point).
const AGENT_RADIUS: f64 = 0.035;
/// The spacing of the field's grid lines.
const GRID_STEP: f64 = 0.5;
/// World length of the velocity arrow per unit of speed.
const ARROW_PER_SPEED: f64 = 0.2;
/// The longest velocity arrow (speeds grow without bound).
const MAX_ARROW: f64 = 0.5;

/// Where the entities are in a raw Moving or Sliding state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldPositions {
    /// The agent's position.
    pub agent: (f64, f64),
    /// The agent's speed.
    pub speed: f64,
    /// The agent's heading θ.
    pub heading: f64,
    /// The direction the agent travels: θ in Moving, φ in Sliding.
    pub travel: f64,
    /// The target's centre.
    pub target: (f64, f64),
}

impl FieldPositions {
    /// Reads a raw 8-value state `[x, y, speed, theta, phi, target_x, target_y, step]` (the
    /// caller checks its length).
    pub fn from_raw(s: &[f64], kinematics: Kinematics) -> Self {
        let travel = match kinematics {
            Kinematics::Moving => s[3],
            Kinematics::Sliding => s[4],
        };
        Self { agent: (s[0], s[1]), speed: s[2], heading: s[3], travel, target: (s[5], s[6]) }
    }
}

/// How the agent of `domain` moves (Sliding's, or Moving's for any other domain).
pub fn kinematics_of(domain: Domain) -> Kinematics {
    if domain == Domain::Sliding { Kinematics::Sliding } else { Kinematics::Moving }
}

/// The static scene: the ground beyond the bounds, the field with its grid, and its border.
pub fn draw_field<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    let (low, high) = (-FIELD_HALF_SIDE, FIELD_HALF_SIDE);
    p.fill(OUT_OF_BOUNDS)?;
    p.rect((low, high), (high, low), FLOOR.filled())?;
    let mut k = low + GRID_STEP;
    while k < high {
        p.line((k, low), (k, high), GRID.stroke_width(1))?;
        p.line((low, k), (high, k), GRID.stroke_width(1))?;
        k += GRID_STEP;
    }
    p.rect((low, high), (high, low), INK.stroke_width(2))
}

/// The target circle, shaded, with its centre marked.
fn draw_target<DB: DrawingBackend>(p: &Painter<'_, DB>, centre: (f64, f64)) -> PaintResult {
    p.circle(centre, TARGET_RADIUS, 3, TARGET_TEAL.mix(0.3).filled())?;
    p.circle(centre, TARGET_RADIUS, 3, TARGET_TEAL.stroke_width(2))?;
    p.disc(centre, 0.0, 2, TARGET_TEAL)
}

/// The agent: its velocity arrow from its rim (length growing with the speed), the agent, and a
/// nose showing its heading. The agent's centre pixel is its solid colour; an agent beyond the
/// picture is marked on its edge.
fn draw_agent<DB: DrawingBackend>(p: &Painter<'_, DB>, s: &FieldPositions) -> PaintResult {
    let (x, y) = s.agent;
    let along = |angle: f64, r: f64| (x + r * angle.cos(), y + r * angle.sin());
    if s.speed > 0.0 {
        let length = (s.speed * ARROW_PER_SPEED).min(MAX_ARROW);
        let arrow = VELOCITY_MAGENTA.stroke_width(2);
        p.arrow(along(s.travel, AGENT_RADIUS), along(s.travel, AGENT_RADIUS + length), 6.0, arrow)?;
    }
    p.disc(s.agent, AGENT_RADIUS, 4, PLAYER_BLUE)?;
    p.line(along(s.heading, AGENT_RADIUS), along(s.heading, 2.2 * AGENT_RADIUS), INK.stroke_width(2))?;
    p.mark_if_outside(s.agent, PLAYER_BLUE)
}

/// The target and the agent.
pub fn draw_entities<DB: DrawingBackend>(p: &Painter<'_, DB>, s: &FieldPositions) -> PaintResult {
    draw_target(p, s.target)?;
    draw_agent(p, s)
}

/// A whole episode: the field, the target, the agent's path coloured by action (accelerate,
/// turn, break), a ring where it started, its final position and heading, and the outcome (a
/// cross where it left the field, a ring around the target where it stopped in it).
pub fn draw_still<DB: DrawingBackend>(p: &Painter<'_, DB>, t: &Trajectory) -> PaintResult {
    draw_field(p)?;
    let kinematics = kinematics_of(t.domain());
    let states: Vec<FieldPositions> = t.frame_states().map(|s| FieldPositions::from_raw(s, kinematics)).collect();
    let (Some(first), Some(last)) = (states.first(), states.last()) else {
        return p.caption(&t.summary());
    };
    draw_target(p, first.target)?;
    for (d, span) in t.decision_spans() {
        let colour = ACTION_COLOURS.get(d.action).copied().unwrap_or(INK);
        p.path(states[span].iter().map(|s| s.agent), colour.stroke_width(2))?;
    }
    p.circle(first.agent, AGENT_RADIUS, 4, INK.stroke_width(2))?;
    draw_agent(p, last)?;
    match t.outcome.as_deref() {
        Some("goal") => p.circle(last.target, 1.4 * TARGET_RADIUS, 6, TARGET_TEAL.stroke_width(3))?,
        Some("out") => p.cross(p.view.clamp_to_world(last.agent), 8, OPPONENT_RED.stroke_width(3))?,
        _ => {}
    }
    let key: Vec<(&str, _)> = ACTION_COLOURS.iter().enumerate().map(|(a, &c)| (t.action_name(a), c)).collect();
    p.caption_with_key(&t.summary(), &key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliding_travels_along_phi_and_moving_along_theta() {
        let raw = [0.1, 0.2, 0.5, 1.0, 2.0, -0.3, 0.4, 7.0];
        let sliding = FieldPositions::from_raw(&raw, kinematics_of(Domain::Sliding));
        assert_eq!((sliding.heading, sliding.travel, sliding.target), (1.0, 2.0, (-0.3, 0.4)));
        assert_eq!(FieldPositions::from_raw(&raw, kinematics_of(Domain::Moving)).travel, 1.0);
    }
}

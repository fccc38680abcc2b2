//! Drawing the particle world of Catch Point and Hard Move (`docs/hybrid-domains.md` §3): the
//! plane with a grid and the square [-1, 1]² where resets place the agent and the target, the
//! target with its reach (radius 0.2), the agent (blue) with its velocity, Catch Point's failed
//! catches, and a whole episode's path, pushes and catch attempts.
//!
//! Frames show [-1.5, 1.5]² and mark an agent beyond it on the edge; a still shows as much of
//! the plane as the episode covered, with a margin of 0.3, up to [-20, 20]².

use std::f64::consts::PI;

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use pamdp_domains::catch_point::{CATCH, MOVE};
use pamdp_domains::hard_move::HardMove;
use pamdp_domains::{Domain, HARD_MOVE_ACTUATORS};

use crate::paint::{
    ACTION_COLOURS, GRID, INK, OPPONENT_RED, PLANE, PLAYER_BLUE, PaintResult, Painter, RESET_SQUARE, TARGET_TEAL,
    VELOCITY_MAGENTA,
};
use crate::trajectory::{Decision, Trajectory};
use crate::view::WorldRect;

/// Frames show [-FRAME_HALF_SIDE, FRAME_HALF_SIDE]²: the reset square and a margin around it.
pub const FRAME_HALF_SIDE: f64 = 1.5;
/// The distance within which the agent is at the target: the square root of
/// `pamdp_domains::particle::REACH2`.
pub const REACH_RADIUS: f64 = 0.2;
/// Resets place the agent and the target in [-RESET_HALF_SIDE, RESET_HALF_SIDE]².
const RESET_HALF_SIDE: f64 = 1.0;
/// The drawn agent's radius (the simulated agent is a point).
const AGENT_RADIUS: f64 = 0.05;
/// The drawn target's radius.
const TARGET_RADIUS: f64 = 0.03;
/// The velocity arrow's length per unit of velocity: the way five undamped steps of 0.1 carry
/// the agent.
const ARROW_PER_VELOCITY: f64 = 0.5;
/// The longest velocity arrow.
const MAX_ARROW: f64 = 1.0;
/// The length of a full-strength push's arrow in a still.
const PUSH_ARROW: f64 = 0.25;
/// The margin a still leaves around everything the episode visited.
const STILL_MARGIN: f64 = 0.3;
/// A still shows at most [-MAX_STILL_HALF_SIDE, MAX_STILL_HALF_SIDE]², however far the agent
/// flew.
const MAX_STILL_HALF_SIDE: f64 = 20.0;
/// Catch Point's failed catches that can be shown: after the 11th every step returns 0 and the
/// episode ends (`exhausted`).
const FAILED_CATCHES_SHOWN: u16 = 11;
/// The side of a failed-catch box in pixels, and the gap after it.
const CATCH_BOX_PX: i32 = 8;
const CATCH_GAP_PX: i32 = 3;
/// The colour of the pushes in a still.
const PUSH_COLOUR: RGBColor = ACTION_COLOURS[2];

/// Where the entities are in a raw particle-world state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticlePositions {
    /// The agent's position.
    pub agent: (f64, f64),
    /// The agent's velocity.
    pub velocity: (f64, f64),
    /// The target's (the landmark's) position.
    pub target: (f64, f64),
    /// Catch Point's failed catches so far (`None` in Hard Move).
    pub failed_catches: Option<f64>,
}

impl ParticlePositions {
    /// Reads a raw state `[p_x, p_y, v_x, v_y, L_x, L_y]`, with Catch Point's failed catches as
    /// a seventh value (the caller checks its length).
    pub fn from_raw(s: &[f64]) -> Self {
        Self { agent: (s[0], s[1]), velocity: (s[2], s[3]), target: (s[4], s[5]), failed_catches: s.get(6).copied() }
    }
}

/// The plane: a grid over the whole view (lines 0.5 apart, wider for a wider view) and the
/// reset square.
pub fn draw_plane<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    p.fill(PLANE)?;
    let world = p.view.world();
    let step = grid_step(world.x_max - world.x_min);
    let mut k = (world.x_min / step).ceil() * step;
    while k <= world.x_max {
        p.line((k, world.y_min), (k, world.y_max), GRID.stroke_width(1))?;
        k += step;
    }
    let mut k = (world.y_min / step).ceil() * step;
    while k <= world.y_max {
        p.line((world.x_min, k), (world.x_max, k), GRID.stroke_width(1))?;
        k += step;
    }
    let r = RESET_HALF_SIDE;
    p.rect((-r, r), (r, -r), RESET_SQUARE.stroke_width(2))
}

/// Grid spacing for a view `width` world units wide: 0.5, doubled until at most 16 lines fit.
fn grid_step(width: f64) -> f64 {
    let mut step = 0.5;
    while width / step > 16.0 && step < 1e6 {
        step *= 2.0;
    }
    step
}

/// The target, shaded over its reach.
fn draw_target<DB: DrawingBackend>(p: &Painter<'_, DB>, target: (f64, f64)) -> PaintResult {
    p.circle(target, REACH_RADIUS, 4, TARGET_TEAL.mix(0.25).filled())?;
    p.circle(target, REACH_RADIUS, 4, TARGET_TEAL.stroke_width(2))?;
    p.disc(target, TARGET_RADIUS, 3, TARGET_TEAL)
}

/// The agent and its velocity arrow from its rim. Its centre pixel is its solid colour; an
/// agent beyond the picture is marked on its edge.
fn draw_agent<DB: DrawingBackend>(p: &Painter<'_, DB>, s: &ParticlePositions) -> PaintResult {
    let (vx, vy) = s.velocity;
    let speed = vx.hypot(vy);
    if speed > 0.0 && speed.is_finite() {
        let (ux, uy) = (vx / speed, vy / speed);
        let length = (speed * ARROW_PER_VELOCITY).min(MAX_ARROW);
        let at = |r: f64| (s.agent.0 + r * ux, s.agent.1 + r * uy);
        p.arrow(at(AGENT_RADIUS), at(AGENT_RADIUS + length), 6.0, VELOCITY_MAGENTA.stroke_width(2))?;
    }
    p.disc(s.agent, AGENT_RADIUS, 4, PLAYER_BLUE)?;
    p.mark_if_outside(s.agent, PLAYER_BLUE)
}

/// Catch Point's failed catches: a row of boxes in the top-left corner, one filled per failure.
fn draw_failed_catches<DB: DrawingBackend>(p: &Painter<'_, DB>, failed: f64) -> PaintResult {
    let filled = if failed.is_finite() { failed.clamp(0.0, f64::from(FAILED_CATCHES_SHOWN)) } else { 0.0 };
    let mut x = CATCH_GAP_PX * 2;
    for i in 0..FAILED_CATCHES_SHOWN {
        let (a, b) = ((x, CATCH_GAP_PX * 2), (x + CATCH_BOX_PX, CATCH_GAP_PX * 2 + CATCH_BOX_PX));
        if f64::from(i) < filled {
            p.pixel_rect(a, b, OPPONENT_RED.filled())?;
        }
        p.pixel_rect(a, b, INK.stroke_width(1))?;
        x += CATCH_BOX_PX + CATCH_GAP_PX;
    }
    Ok(())
}

/// The target with its reach, the agent with its velocity, and Catch Point's failed catches.
pub fn draw_entities<DB: DrawingBackend>(p: &Painter<'_, DB>, s: &ParticlePositions) -> PaintResult {
    draw_target(p, s.target)?;
    draw_agent(p, s)?;
    s.failed_catches.map_or(Ok(()), |failed| draw_failed_catches(p, failed))
}

/// What a still of the particle world shows: the frames' square, grown to everything the agent
/// and the target visited with a margin, at most [-20, 20]².
pub(crate) fn still_world(t: &Trajectory) -> WorldRect {
    let mut world = WorldRect::square(FRAME_HALF_SIDE - STILL_MARGIN);
    for s in t.frame_states().map(ParticlePositions::from_raw) {
        for (x, y) in [s.agent, s.target] {
            if x.is_finite() && y.is_finite() {
                world = WorldRect {
                    x_min: world.x_min.min(x),
                    x_max: world.x_max.max(x),
                    y_min: world.y_min.min(y),
                    y_max: world.y_max.max(y),
                };
            }
        }
    }
    let grow = |v: f64, margin: f64| (v + margin).clamp(-MAX_STILL_HALF_SIDE, MAX_STILL_HALF_SIDE);
    WorldRect {
        x_min: grow(world.x_min, -STILL_MARGIN),
        x_max: grow(world.x_max, STILL_MARGIN),
        y_min: grow(world.y_min, -STILL_MARGIN),
        y_max: grow(world.y_max, STILL_MARGIN),
    }
}

/// The direction and strength (at most 1) of a decision's push: Catch Point's move along
/// `θ = p·π` from +y at full strength (a catch pushes nothing); Hard Move's action motion
/// times its strength a.
fn push(domain: Domain, hard_move: Option<&HardMove>, d: &Decision) -> Option<(f64, f64)> {
    let p = *d.params.first()?;
    match (domain, hard_move) {
        (Domain::CatchPoint, _) if d.action == MOVE => Some(((p * PI).sin(), (p * PI).cos())),
        (Domain::HardMove, Some(table)) if 1usize.checked_shl(table.n_actuators()).is_some_and(|n| d.action < n) => {
            let [mx, my] = table.motion(d.action);
            Some((mx * p, my * p))
        }
        _ => None,
    }
}

/// A whole episode: the plane, the target and its reach, the agent's path (Catch Point's
/// coloured by move and catch), an arrow of each decision's push from where it was taken, each
/// catch attempt (a ring where one succeeded, a cross where one failed), a ring where the agent
/// started and its final position and velocity.
pub fn draw_still<DB: DrawingBackend>(p: &Painter<'_, DB>, t: &Trajectory) -> PaintResult {
    draw_plane(p)?;
    let domain = t.domain();
    let states: Vec<ParticlePositions> = t.frame_states().map(ParticlePositions::from_raw).collect();
    let (Some(first), Some(last)) = (states.first(), states.last()) else {
        return p.caption(&t.summary());
    };
    draw_target(p, first.target)?;
    let hard_move = if domain == Domain::HardMove {
        HardMove::new(t.spec.n_actuators.unwrap_or(HARD_MOVE_ACTUATORS)).ok()
    } else {
        None
    };
    let decisions = t.decisions.len();
    for (i, (d, span)) in t.decision_spans().enumerate() {
        let (before, after) = (states[*span.start()], states[*span.end()]);
        let colour = if domain == Domain::CatchPoint { path_colour(d.action) } else { PLAYER_BLUE };
        p.line(before.agent, after.agent, colour.stroke_width(2))?;
        if let Some((dx, dy)) = push(domain, hard_move.as_ref(), d) {
            let (x, y) = before.agent;
            p.arrow(before.agent, (x + PUSH_ARROW * dx, y + PUSH_ARROW * dy), 5.0, PUSH_COLOUR.stroke_width(1))?;
        }
        if domain == Domain::CatchPoint && d.action == CATCH {
            let caught = i + 1 == decisions && t.outcome.as_deref() == Some("caught");
            draw_catch(p, after.agent, caught)?;
        }
    }
    p.circle(first.agent, AGENT_RADIUS, 4, INK.stroke_width(2))?;
    draw_agent(p, last)?;
    let mut key: Vec<(&str, RGBColor)> = Vec::new();
    if domain == Domain::CatchPoint {
        key.extend([MOVE, CATCH].map(|a| (t.action_name(a), path_colour(a))));
    }
    key.push(("push", PUSH_COLOUR));
    p.caption_with_key(&t.summary(), &key)
}

/// The path colour of Catch Point's action `a`.
fn path_colour(a: usize) -> RGBColor {
    if a == CATCH { ACTION_COLOURS[1] } else { PLAYER_BLUE }
}

/// A catch attempt where the agent was after it: a ring if it caught the target, else a cross.
fn draw_catch<DB: DrawingBackend>(p: &Painter<'_, DB>, at: (f64, f64), caught: bool) -> PaintResult {
    if caught {
        p.circle(at, 1.6 * AGENT_RADIUS, 7, TARGET_TEAL.stroke_width(3))
    } else {
        p.cross(at, 5, OPPONENT_RED.stroke_width(2))
    }
}

#[cfg(test)]
mod tests {
    use pamdp_domains::particle::REACH2;

    use super::*;

    #[test]
    fn the_reach_radius_is_the_domains() {
        assert_eq!(REACH_RADIUS * REACH_RADIUS, REACH2);
    }

    #[test]
    fn the_grid_widens_with_the_view() {
        assert_eq!(grid_step(3.0), 0.5);
        assert_eq!(grid_step(40.0), 4.0);
        assert_eq!(grid_step(f64::INFINITY), 1_048_576.0);
    }

    #[test]
    fn pushes_follow_the_documented_directions() {
        let d = Decision { action: MOVE, params: vec![0.5], reward: 0.0, frames: 1, state_before: vec![] };
        let (x, y) = push(Domain::CatchPoint, None, &d).unwrap();
        assert!((x - 1.0).abs() < 1e-15 && y.abs() < 1e-15);
        assert_eq!(push(Domain::CatchPoint, None, &Decision { action: CATCH, ..d.clone() }), None);
        let table = HardMove::new(4).unwrap();
        let right = Decision { action: 8, params: vec![-1.0], ..d.clone() };
        assert_eq!(push(Domain::HardMove, Some(&table), &right), Some((-table.motion(8)[0], -0.0)));
        assert_eq!(push(Domain::HardMove, Some(&table), &Decision { action: 16, ..right }), None);
    }
}

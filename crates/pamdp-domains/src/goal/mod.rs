//! # Robot Soccer Goal
//!
//! The paper's first domain (Masson et al. 2016, §Experiments; `docs/domains.md` §1): a striker
//! with the ball on the attacking half of a scaled RoboCup pitch (`x ∈ [0, 20]`,
//! `y ∈ [-15, 15]`) must score past a goalkeeper with a fixed policy. Three parameterized
//! actions: kick-to(x, y), shoot-goal-left(h), shoot-goal-right(h). Reproduces
//! `cycraig/gym-goal` (the default [`crate::Variant::GymPort`]) and the paper author's
//! `WarwickMasson/aaai-goal` ([`crate::Variant::Original`]) to floating-point tolerance,
//! quirks included (the kick-to target is `(x, x)`, see [`KickTarget`]).
//!
//! Rooms: [`constants`] (every constant as the reference's expression), `state` (the raw
//! 14-value state), `angles`, `physics` (noisy acceleration, motion, collisions), `player`
//! (kicking, turning, dashing), `keeper` (the keeper's policy), `scoring` (goal, catch, out,
//! reward), `features` (the later agents' three extra observation features) and `env` (one decision = the frames until the action's stop rule holds).

mod angles;
pub mod constants;
mod env;
mod features;
mod keeper;
mod params;
mod physics;
mod player;
mod scoring;
mod state;

pub use env::{GoalEnv, KICK_TO, SHOOT_GOAL_LEFT, SHOOT_GOAL_RIGHT, goal_action_space};
pub use features::goal_features;
pub use params::{GoalParams, KickTarget};
pub use scoring::GoalOutcome;
pub use state::{Ball, GoalState, Player, STATE_DIM, STATE_FIELDS};

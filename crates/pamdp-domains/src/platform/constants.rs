//! The Platform domain's constants (`docs/domains.md` §2.1), as the reference's expressions.

use crate::vec2::Vec2;

/// Width of platform 1.
pub const WIDTH1: f64 = 250.0;
/// Width of platform 2.
pub const WIDTH2: f64 = 275.0;
/// Width of platform 3.
pub const WIDTH3: f64 = 50.0;
/// Width of gap 1.
pub const GAP1: f64 = 225.0;
/// Width of gap 2.
pub const GAP2: f64 = 235.0;
/// The platforms' y positions.
pub const HEIGHTS: [f64; 3] = [0.0, 0.0, 0.0];
/// The platforms' thickness; their top surface is at `y = 40`.
pub const PLATFORM_HEIGHT: f64 = 40.0;
/// The length of the level, 1035.
pub const TOTAL_WIDTH: f64 = WIDTH1 + WIDTH2 + WIDTH3 + GAP1 + GAP2;
/// The widest platform (scales the observation).
pub const MAX_PLATFORM_WIDTH: f64 = 275.0;
/// The widest gap (scales the observation).
pub const MAX_GAP: f64 = 235.0;
/// `max(1.0, heights)` (scales the observation).
pub const MAX_HEIGHT: f64 = 1.0;
/// An enemy's top speed.
pub const ENEMY_SPEED: f64 = 30.0;
/// Standard deviation per second of an enemy's speed noise.
pub const ENEMY_NOISE: f64 = 0.5;
/// An enemy's (width, height).
pub const ENEMY_SIZE: Vec2 = Vec2::new(20.0, 30.0);
/// The player's (width, height); its position is its lower-left corner.
pub const PLAYER_SIZE: Vec2 = Vec2::new(20.0, 30.0);
/// Standard deviation per second of the player's (one-sided) speed noise.
pub const PLAYER_NOISE: f64 = ENEMY_NOISE;
/// The frame duration in seconds.
pub const DT: f64 = 0.05;
/// Horizontal speed bound.
pub const MAX_DX: f64 = 100.0;
/// Vertical speed bound.
pub const MAX_DY: f64 = 200.0;
/// Horizontal speed bound on the ground.
pub const MAX_DX_ON: f64 = 70.0;
/// Horizontal acceleration bound, `(100 - 70) / 0.05 = 600`.
pub const MAX_DDX: f64 = (MAX_DX - MAX_DX_ON) / DT;
/// Vertical acceleration bound, `200 / 0.05 = 4000`.
pub const MAX_DDY: f64 = MAX_DY / DT;
/// Standard deviation of a leap's take-off noise.
pub const LEAP_DEV: f64 = 1.0;
/// Standard deviation of a hop's take-off noise.
pub const HOP_DEV: f64 = 1.0;
/// Horizontal velocity decay per frame.
pub const VELOCITY_DECAY: f64 = 0.99;
/// Gravity.
pub const GRAVITY: f64 = 9.8;
/// Take-off vertical speed of a hop.
pub const HOP_DY: f64 = 35.0;
/// Take-off vertical speed of a leap.
pub const LEAP_DY: f64 = 25.0;
/// Lower parameter bounds of (run, hop, leap).
pub const PARAMETERS_MIN: [f64; 3] = [0.0, 0.0, 0.0];
/// Upper parameter bounds of (run, hop, leap).
pub const PARAMETERS_MAX: [f64; 3] = [30.0, 720.0, 430.0];
/// A run lasts `1.0 / DT = 20` frames.
pub const RUN_SECONDS: f64 = 1.0;

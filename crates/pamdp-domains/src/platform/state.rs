//! The complete Platform simulator state and its raw 8-value layout (`docs/domains.md` §2.2).

use pamdp_core::EnvError;

use super::constants::{ENEMY_SPEED, PLATFORM_HEIGHT};
use super::world::PLATFORMS;
use crate::state_values::check_state_values;
use crate::vec2::Vec2;

/// The number of values of the raw state.
pub const STATE_DIM: usize = 8;

/// Names of the raw state's values, in order.
pub const STATE_FIELDS: [&str; STATE_DIM] =
    ["player x", "player y", "player vx", "player vy", "enemy1 x", "enemy1 dx", "enemy2 x", "enemy2 dx"];

/// An enemy patrolling its platform at `y = 40`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Enemy {
    /// Left edge.
    pub x: f64,
    /// Velocity, per second.
    pub dx: f64,
}

/// Everything the Platform simulator evolves.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlatformState {
    /// The player's lower-left corner.
    pub pos: Vec2,
    /// The player's velocity, per second.
    pub vel: Vec2,
    /// Enemy 1 (platform 1) and enemy 2 (platform 2).
    pub enemies: [Enemy; 2],
}

impl PlatformState {
    /// The deterministic start (`docs/domains.md` §2.3): the player at (0, 40) at rest, each enemy
    /// at the right end of its platform moving left at full speed.
    pub fn initial() -> Self {
        Self {
            pos: Vec2::new(0.0, PLATFORM_HEIGHT),
            vel: Vec2::ZERO,
            enemies: [0, 1].map(|i| Enemy { x: PLATFORMS[i].patrol_right(), dx: -ENEMY_SPEED }),
        }
    }

    /// The state with raw values `[x, y, vx, vy, enemy1 x, enemy1 dx, enemy2 x, enemy2 dx]`;
    /// every value must be finite.
    pub fn from_raw(raw: &[f64]) -> Result<Self, EnvError> {
        let raw: &[f64; STATE_DIM] = raw.try_into().map_err(|_| EnvError::StateLength {
            domain: "platform",
            expected: STATE_DIM,
            got: raw.len(),
        })?;
        let state = Self {
            pos: Vec2::new(raw[0], raw[1]),
            vel: Vec2::new(raw[2], raw[3]),
            enemies: [0, 1].map(|i| Enemy { x: raw[4 + 2 * i], dx: raw[5 + 2 * i] }),
        };
        state.validate()?;
        Ok(state)
    }

    /// Checks what [`PlatformState::from_raw`] requires of a state.
    pub fn validate(&self) -> Result<(), EnvError> {
        check_state_values("platform", &STATE_FIELDS, &self.to_raw())
    }

    /// The raw 8 values.
    pub fn to_raw(&self) -> [f64; STATE_DIM] {
        let [e1, e2] = self.enemies;
        [self.pos.x, self.pos.y, self.vel.x, self.vel.y, e1.x, e1.dx, e2.x, e2.dx]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_state_is_the_specified_one() {
        assert_eq!(PlatformState::initial().to_raw(), [0.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0]);
    }

    #[test]
    fn raw_layout_round_trips_and_rejects_bad_values() {
        let raw = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        assert_eq!(PlatformState::from_raw(&raw).unwrap().to_raw(), raw);
        assert!(PlatformState::from_raw(&raw[..7]).is_err());
        let mut bad = raw;
        bad[6] = f64::INFINITY;
        let err = PlatformState::from_raw(&bad).unwrap_err();
        assert!(err.to_string().contains("enemy2 x"), "{err}");
    }
}

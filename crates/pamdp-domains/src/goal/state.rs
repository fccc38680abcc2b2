//! The complete Goal simulator state and its raw 14-value layout (`docs/domains.md` §1.2).

use pamdp_core::EnvError;

use super::constants::{BALL, MAX_TIME, PLAYER};
use super::physics::Disc;
use crate::state_values::check_state_values;
use crate::vec2::Vec2;

/// The number of values of the raw state.
pub const STATE_DIM: usize = 14;

/// The striker or the keeper (the keeper is a player with a fixed policy).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Player {
    /// Centre position.
    pub pos: Vec2,
    /// Velocity, in field units per frame.
    pub vel: Vec2,
    /// Facing direction in radians (the striker's is unbounded; the keeper's is an `atan2`).
    pub orientation: f64,
}

impl Player {
    /// The player as a collision disc.
    pub(super) fn disc(&mut self) -> Disc<'_> {
        Disc { pos: &mut self.pos, vel: &mut self.vel, size: PLAYER.size }
    }
}

/// The ball.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ball {
    /// Centre position.
    pub pos: Vec2,
    /// Velocity, in field units per frame.
    pub vel: Vec2,
}

impl Ball {
    /// The ball as a collision disc.
    pub(super) fn disc(&mut self) -> Disc<'_> {
        Disc { pos: &mut self.pos, vel: &mut self.vel, size: BALL.size }
    }
}

/// Everything the Goal simulator evolves: the three entities and the step counter `time`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GoalState {
    /// The striker.
    pub player: Player,
    /// The goalkeeper.
    pub keeper: Player,
    /// The ball.
    pub ball: Ball,
    /// Calls of `step` so far in this episode; the `MAX_TIME`-th call is the timeout.
    pub time: u32,
}

/// Names of the raw state's values, in order.
pub const STATE_FIELDS: [&str; STATE_DIM] = [
    "player x",
    "player y",
    "player vx",
    "player vy",
    "player orientation",
    "keeper x",
    "keeper y",
    "keeper vx",
    "keeper vy",
    "keeper orientation",
    "ball x",
    "ball y",
    "ball vx",
    "ball vy",
];

impl GoalState {
    /// The state with raw values
    /// `[px, py, pvx, pvy, pθ, kx, ky, kvx, kvy, kθ, bx, by, bvx, bvy]` and step counter `time`.
    ///
    /// Every value must be finite and within ±[`MAX_STATE_MAGNITUDE`](crate::MAX_STATE_MAGNITUDE) (the player's orientation
    /// is never wrapped, so the bound also keeps the reference's loop-based angle normalisation
    /// short), and `time` below [`MAX_TIME`].
    pub fn from_raw(raw: &[f64], time: u32) -> Result<Self, EnvError> {
        let raw: &[f64; STATE_DIM] = raw.try_into().map_err(|_| EnvError::StateLength {
            domain: "goal",
            expected: STATE_DIM,
            got: raw.len(),
        })?;
        let player = |o: usize| Player {
            pos: Vec2::new(raw[o], raw[o + 1]),
            vel: Vec2::new(raw[o + 2], raw[o + 3]),
            orientation: raw[o + 4],
        };
        let state = Self {
            player: player(0),
            keeper: player(5),
            ball: Ball { pos: Vec2::new(raw[10], raw[11]), vel: Vec2::new(raw[12], raw[13]) },
            time,
        };
        state.validate()?;
        Ok(state)
    }

    /// Checks what [`GoalState::from_raw`] requires of a state.
    pub fn validate(&self) -> Result<(), EnvError> {
        let raw = self.to_raw();
        check_state_values("goal", &STATE_FIELDS, &raw)?;
        if self.time >= MAX_TIME {
            return Err(EnvError::InvalidState {
                domain: "goal",
                field: "time",
                value: f64::from(self.time),
                reason: "must be below 100, the timeout step",
            });
        }
        Ok(())
    }

    /// The raw 14 values (the observation of both variants).
    pub fn to_raw(&self) -> [f64; STATE_DIM] {
        let (p, k, b) = (&self.player, &self.keeper, &self.ball);
        [
            p.pos.x,
            p.pos.y,
            p.vel.x,
            p.vel.y,
            p.orientation,
            k.pos.x,
            k.pos.y,
            k.vel.x,
            k.vel.y,
            k.orientation,
            b.pos.x,
            b.pos.y,
            b.vel.x,
            b.vel.y,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_layout_round_trips() {
        let raw: Vec<f64> = (0..14).map(|i| i as f64 * 0.5 - 3.0).collect();
        let state = GoalState::from_raw(&raw, 7).unwrap();
        assert_eq!(state.to_raw().to_vec(), raw);
        assert_eq!(state.time, 7);
        assert_eq!(state.keeper.orientation, raw[9]);
        assert_eq!(state.ball.vel, Vec2::new(raw[12], raw[13]));
    }

    #[test]
    fn bad_raw_states_are_refused_with_the_field_named() {
        let mut raw = [0.0; 14];
        assert!(matches!(GoalState::from_raw(&raw[..13], 0), Err(EnvError::StateLength { expected: 14, got: 13, .. })));
        raw[11] = f64::NAN;
        let err = GoalState::from_raw(&raw, 0).unwrap_err();
        assert!(err.to_string().contains("ball y"), "{err}");
        raw[11] = 0.0;
        raw[4] = 1e9;
        assert!(GoalState::from_raw(&raw, 0).is_err());
        raw[4] = 0.0;
        assert!(GoalState::from_raw(&raw, 100).is_err());
    }
}

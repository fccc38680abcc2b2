//! Platform physics: the player's moves and an enemy's patrol (`docs/domains.md` §2.5, §2.6),
//! as functions of the state and the frame's standard normal draws ([`FrameDraws`]).

use pamdp_core::Noise;

use super::constants::{
    DT, ENEMY_NOISE, ENEMY_SPEED, GRAVITY, MAX_DDX, MAX_DDY, MAX_DX, MAX_DX_ON, MAX_DY, PLAYER_NOISE, TOTAL_WIDTH,
    VELOCITY_DECAY,
};
use super::world::Platform;
use crate::vec2::Vec2;

/// The standard normal draws of one frame, in the order the reference makes them: a take-off's
/// two (when the frame is a jump's take-off with a positive deviation), the player's one, then
/// the patrolling enemy's one. Drawn together before the frame's physics, which then runs
/// without calls.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameDraws {
    /// A take-off's (x, y) jitter draws.
    pub jitter: Option<[f64; 2]>,
    /// The player's speed-noise draw.
    pub player: f64,
    /// The enemy's speed-noise draw.
    pub enemy: f64,
}

impl FrameDraws {
    /// The frame's draws from `noise`; `take_off` when the frame starts a jump with a positive
    /// deviation.
    #[inline(always)]
    pub fn draw<N: Noise>(noise: &mut N, take_off: bool) -> Self {
        let jitter = take_off.then(|| {
            let x = noise.std_normal();
            [x, noise.std_normal()]
        });
        let player = noise.std_normal();
        Self { jitter, player, enemy: noise.std_normal() }
    }
}

/// Applies `accel` for one frame, with one-sided speed noise (the player's draw `z`): the
/// player can only be slowed, and never moves left.
#[inline]
pub fn accelerate(vel: &mut Vec2, accel: Vec2, z: f64) {
    let accel = Vec2::new(accel.x.clamp(-MAX_DDX, MAX_DDX), accel.y.clamp(-MAX_DDY, MAX_DDY));
    *vel = *vel + accel * DT;
    vel.x -= (0.0 + (PLAYER_NOISE * DT) * z).abs();
    *vel = Vec2::new(vel.x.clamp(-MAX_DX, MAX_DX), vel.y.clamp(-MAX_DY, MAX_DY));
    // Python's `max(v, 0.0)`: returns `v` unless `0.0 > v`.
    if 0.0 > vel.x {
        vel.x = 0.0;
    }
}

/// `run(power)`: accelerates by `power / DT` for one frame.
#[inline]
pub fn run(vel: &mut Vec2, power: f64, z: f64) {
    accelerate(vel, Vec2::new(power / DT, 0.0), z);
}

/// `jump_to(diffx, dy0, dev)`: takes off with vertical speed `dy0` and the horizontal speed
/// change that would cover `diffx` over the jump, both lowered by a one-sided normal noise of
/// deviation `dev` (the `jitter` draws, present when dev > 0), then accelerates (the draw `z`).
#[inline]
pub fn jump_to(vel: &mut Vec2, diffx: f64, dy0: f64, dev: f64, jitter: Option<[f64; 2]>, z: f64) {
    let time = 2.0 * dy0 / GRAVITY + 1.0;
    let dx0 = (diffx / time - vel.x).clamp(-MAX_DDX, MAX_DY - dy0);
    let jitter = match jitter {
        Some([zx, zy]) => Vec2::new(-(0.0 + dev * zx).abs(), -(0.0 + dev * zy).abs()),
        None => Vec2::ZERO,
    };
    accelerate(vel, (Vec2::new(dx0, dy0) + jitter) / DT, z);
}

/// One airborne frame: gravity (the draw `z`).
#[inline]
pub fn fall(vel: &mut Vec2, z: f64) {
    accelerate(vel, Vec2::new(0.0, -GRAVITY), z);
}

/// The ground speed bound: `vx ∈ [0, 70]`.
#[inline]
pub fn ground_bound(vel: &mut Vec2) {
    vel.x = vel.x.clamp(0.0, MAX_DX_ON);
}

/// The player's motion over one frame; only `vx` decays.
#[inline]
pub fn advance(pos: &mut Vec2, vel: &mut Vec2) {
    *pos = *pos + *vel * DT;
    pos.x = pos.x.clamp(0.0, TOTAL_WIDTH);
    vel.x *= VELOCITY_DECAY;
}

/// An enemy's patrol step on `platform` (the enemy's draw `z`): it turns back at either end
/// (the test is strict, so it also turns at its start position), its speed jitters, and it
/// stays on the platform.
#[inline]
pub fn enemy_update(x: &mut f64, dx: &mut f64, platform: &Platform, z: f64) {
    let left = platform.pos.x;
    let right = platform.patrol_right();
    if !(left < *x && *x < right) {
        *dx = -*dx;
    }
    *dx += 0.0 + (ENEMY_NOISE * DT) * z;
    *dx = dx.clamp(-ENEMY_SPEED, ENEMY_SPEED);
    *x += *dx * DT;
    *x = x.clamp(left, right);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platform::world::PLATFORMS;
    use pamdp_core::ReplayNoise;

    #[test]
    fn jump_constants_match_the_spec() {
        assert_eq!(2.0 * 35.0 / GRAVITY + 1.0, 8.142857142857142);
        assert_eq!(2.0 * 25.0 / GRAVITY + 1.0, 6.1020408163265305);
        assert_eq!(MAX_DDX, 600.0);
        assert_eq!(MAX_DDY, 4000.0);
    }

    #[test]
    fn a_run_frame_is_capped_by_the_acceleration_bound() {
        let mut vel = Vec2::ZERO;
        run(&mut vel, 30.0, 0.0);
        assert_eq!(vel, Vec2::new(30.0, 0.0), "600 · 0.05");
    }

    #[test]
    fn the_player_never_moves_left() {
        let mut vel = Vec2::new(5.0, 0.0);
        run(&mut vel, -1000.0, 0.0);
        assert_eq!(vel.x, 0.0);
    }

    #[test]
    fn an_enemy_bounces_in_place_at_its_start() {
        let (mut x, mut dx) = (230.0, -30.0);
        enemy_update(&mut x, &mut dx, &PLATFORMS[0], 0.0);
        assert_eq!((x, dx), (230.0, 30.0), "flips to +30, clipped back to the end");
        enemy_update(&mut x, &mut dx, &PLATFORMS[0], 0.0);
        assert_eq!((x, dx), (228.5, -30.0));
    }

    #[test]
    fn a_frame_draws_take_off_player_then_enemy() {
        let mut noise = ReplayNoise::new(vec![vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]]);
        let take_off = FrameDraws::draw(&mut noise, true);
        assert_eq!(take_off, FrameDraws { jitter: Some([1.0, 2.0]), player: 3.0, enemy: 4.0 });
        let plain = FrameDraws::draw(&mut noise, false);
        assert_eq!(plain, FrameDraws { jitter: None, player: 5.0, enemy: 6.0 });
    }
}

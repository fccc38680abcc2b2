//! Platform physics: the player's moves and an enemy's patrol (`docs/domains.md` §2.5, §2.6).

use pamdp_core::Noise;

use super::constants::{
    DT, ENEMY_NOISE, ENEMY_SPEED, GRAVITY, MAX_DDX, MAX_DDY, MAX_DX, MAX_DX_ON, MAX_DY, PLAYER_NOISE, TOTAL_WIDTH,
    VELOCITY_DECAY,
};
use super::world::Platform;
use crate::vec2::Vec2;

/// Applies `accel` for one frame, with one-sided speed noise (one normal draw): the player
/// can only be slowed, and never moves left.
#[inline]
pub fn accelerate<N: Noise>(noise: &mut N, vel: &mut Vec2, accel: Vec2) {
    let accel = Vec2::new(accel.x.clamp(-MAX_DDX, MAX_DDX), accel.y.clamp(-MAX_DDY, MAX_DDY));
    *vel = *vel + accel * DT;
    vel.x -= (0.0 + (PLAYER_NOISE * DT) * noise.std_normal()).abs();
    *vel = Vec2::new(vel.x.clamp(-MAX_DX, MAX_DX), vel.y.clamp(-MAX_DY, MAX_DY));
    // Python's `max(v, 0.0)`: returns `v` unless `0.0 > v`.
    if 0.0 > vel.x {
        vel.x = 0.0;
    }
}

/// `run(power)`: accelerates by `power / DT` for one frame.
#[inline]
pub fn run<N: Noise>(noise: &mut N, vel: &mut Vec2, power: f64) {
    accelerate(noise, vel, Vec2::new(power / DT, 0.0));
}

/// `jump_to(diffx, dy0, dev)`: takes off with vertical speed `dy0` and the horizontal speed
/// change that would cover `diffx` over the jump, both lowered by a one-sided normal noise
/// (two draws), then accelerates (one more draw).
#[inline]
pub fn jump_to<N: Noise>(noise: &mut N, vel: &mut Vec2, diffx: f64, dy0: f64, dev: f64) {
    let time = 2.0 * dy0 / GRAVITY + 1.0;
    let dx0 = (diffx / time - vel.x).clamp(-MAX_DDX, MAX_DY - dy0);
    let jitter = if dev > 0.0 {
        let nx = -(0.0 + dev * noise.std_normal()).abs();
        let ny = -(0.0 + dev * noise.std_normal()).abs();
        Vec2::new(nx, ny)
    } else {
        Vec2::ZERO
    };
    accelerate(noise, vel, (Vec2::new(dx0, dy0) + jitter) / DT);
}

/// One airborne frame: gravity (one draw).
#[inline]
pub fn fall<N: Noise>(noise: &mut N, vel: &mut Vec2) {
    accelerate(noise, vel, Vec2::new(0.0, -GRAVITY));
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

/// An enemy's patrol step on `platform` (one normal draw): it turns back at either end (the
/// test is strict, so it also turns at its start position), its speed jitters, and it stays
/// on the platform.
#[inline]
pub fn enemy_update<N: Noise>(noise: &mut N, x: &mut f64, dx: &mut f64, platform: &Platform) {
    let left = platform.pos.x;
    let right = platform.patrol_right();
    if !(left < *x && *x < right) {
        *dx = -*dx;
    }
    *dx += 0.0 + (ENEMY_NOISE * DT) * noise.std_normal();
    *dx = dx.clamp(-ENEMY_SPEED, ENEMY_SPEED);
    *x += *dx * DT;
    *x = x.clamp(left, right);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::platform::world::PLATFORMS;
    use pamdp_core::ZeroNoise;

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
        run(&mut ZeroNoise, &mut vel, 30.0);
        assert_eq!(vel, Vec2::new(30.0, 0.0), "600 · 0.05");
    }

    #[test]
    fn the_player_never_moves_left() {
        let mut vel = Vec2::new(5.0, 0.0);
        run(&mut ZeroNoise, &mut vel, -1000.0);
        assert_eq!(vel.x, 0.0);
    }

    #[test]
    fn an_enemy_bounces_in_place_at_its_start() {
        let (mut x, mut dx) = (230.0, -30.0);
        enemy_update(&mut ZeroNoise, &mut x, &mut dx, &PLATFORMS[0]);
        assert_eq!((x, dx), (230.0, 30.0), "flips to +30, clipped back to the end");
        enemy_update(&mut ZeroNoise, &mut x, &mut dx, &PLATFORMS[0]);
        assert_eq!((x, dx), (228.5, -30.0));
    }
}

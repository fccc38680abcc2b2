//! Goal physics: noisy acceleration, motion with decay, and collisions (`docs/domains.md` §1.6,
//! §1.9, §1.10).

use pamdp_core::Noise;

use super::angles::angle_between;
use super::constants::EntityConfig;
use crate::vec2::Vec2;

/// `accelerate(entity, power, θ)`: exactly three uniform draws, in this order, even when the
/// noise amplitude is 0 — the multiplicative angle noise, then the two velocity-noise
/// components scaled by the speed *before* this acceleration.
#[inline]
pub fn accelerate<N: Noise>(noise: &mut N, entity: &EntityConfig, vel: &mut Vec2, power: f64, theta: f64) {
    let rand = entity.rand;
    let rrand = (-rand) + (rand - (-rand)) * noise.unit_uniform();
    let theta = (1.0 + rrand) * theta;
    let rmax = rand * vel.norm();
    let nx = (-rmax) + (rmax - (-rmax)) * noise.unit_uniform();
    let ny = (-rmax) + (rmax - (-rmax)) * noise.unit_uniform();
    let rate = power * entity.power_rate;
    let acc = (rate * Vec2::from_angle(theta) + Vec2::new(nx, ny)).clip(-entity.accel_max, entity.accel_max);
    *vel = (*vel + acc).clip(-entity.speed_max, entity.speed_max);
}

/// One frame of motion: `pos += vel`, then `vel *= decay`.
#[inline]
pub fn advance(pos: &mut Vec2, vel: &mut Vec2, decay: f64) {
    *pos = *pos + *vel;
    *vel = *vel * decay;
}

/// A circle taking part in a collision.
pub struct Disc<'a> {
    /// Its centre.
    pub pos: &'a mut Vec2,
    /// Its velocity.
    pub vel: &'a mut Vec2,
    /// Its radius.
    pub size: f64,
}

/// Separates two overlapping circles along the line of centres, half the overlap each, and
/// reverses both velocities. Nothing happens unless `dist < size1 + size2`.
#[inline]
pub fn collide(a: Disc<'_>, b: Disc<'_>) {
    let d = (*a.pos - *b.pos).norm();
    if d < a.size + b.size {
        let overlap = (a.size + b.size - d) / 2.0;
        let theta_ab = angle_between(*a.pos, *b.pos);
        let theta_ba = angle_between(*b.pos, *a.pos);
        *a.pos = *a.pos + overlap * Vec2::from_angle(theta_ba);
        *b.pos = *b.pos + overlap * Vec2::from_angle(theta_ab);
        *a.vel = -*a.vel;
        *b.vel = -*b.vel;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::goal::constants::{BALL, PLAYER};
    use pamdp_core::{ReplayNoise, ZeroNoise};

    #[test]
    fn noise_free_acceleration_is_power_times_rate_along_theta() {
        let mut vel = Vec2::ZERO;
        accelerate(&mut ZeroNoise, &PLAYER, &mut vel, 10.0, 0.0);
        assert_eq!(vel, Vec2::new(10.0 * 0.006, 0.0));
    }

    #[test]
    fn acceleration_and_speed_are_bounded_per_component() {
        let mut vel = Vec2::new(2.0, -2.0);
        accelerate(&mut ZeroNoise, &BALL, &mut vel, 1000.0, std::f64::consts::FRAC_PI_4);
        assert_eq!(vel.x, 2.7, "acc capped at 2.7, then speed capped at 2.7");
        assert!((vel.y - (-2.0 + 2.7)).abs() < 1e-15);
    }

    #[test]
    fn noise_uses_three_draws_scaled_by_the_previous_speed() {
        let mut noise = ReplayNoise::new(vec![vec![1.0, 1.0, 0.0]]);
        let mut vel = Vec2::new(0.5, 0.0);
        accelerate(&mut noise, &PLAYER, &mut vel, 0.0, 1.0);
        // rrand = +0.1 (no effect at zero power); n = (+0.05, -0.05) with rmax = 0.1·0.5.
        assert!((vel.x - 0.55).abs() < 1e-15 && (vel.y + 0.05).abs() < 1e-15, "{vel:?}");
        assert_eq!(noise.end_step(), Ok(()), "exactly three draws");
    }

    #[test]
    fn overlapping_discs_are_pushed_apart_and_bounce() {
        let (mut p1, mut v1) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
        let (mut p2, mut v2) = (Vec2::new(1.0, 0.0), Vec2::new(-0.5, 0.0));
        collide(Disc { pos: &mut p1, vel: &mut v1, size: 0.9 }, Disc { pos: &mut p2, vel: &mut v2, size: 0.4 });
        assert!((p1.x + 0.15).abs() < 1e-15 && (p2.x - 1.15).abs() < 1e-15);
        assert_eq!((v1, v2), (Vec2::new(-1.0, -0.0), Vec2::new(0.5, -0.0)));
        let (mut q1, mut w1) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
        let (mut q2, mut w2) = (Vec2::new(1.3, 0.0), Vec2::ZERO);
        collide(Disc { pos: &mut q1, vel: &mut w1, size: 0.9 }, Disc { pos: &mut q2, vel: &mut w2, size: 0.4 });
        assert_eq!(w1, Vec2::new(1.0, 0.0), "touching is not colliding (strict <)");
    }
}

//! Angle helpers of the Goal simulator (`docs/domains.md` §1.3).

use std::f64::consts::PI;

use crate::vec2::Vec2;

/// The direction from `p` to `q`: `atan2(q.y - p.y, q.x - p.x)`.
#[inline]
pub fn angle_between(p: Vec2, q: Vec2) -> f64 {
    libm::atan2(q.y - p.y, q.x - p.x)
}

/// `a` brought into `[-π, π]` by repeated subtraction or addition of `2π`, as the reference
/// does (bit-for-bit, which a single `rem_euclid` would not be).
#[inline]
pub fn norm_angle(mut a: f64) -> f64 {
    while a > PI {
        a -= 2.0 * PI;
    }
    while a < -PI {
        a += 2.0 * PI;
    }
    a
}

/// `norm_angle(a - b)`.
#[inline]
pub fn angle_difference(a: f64, b: f64) -> f64 {
    norm_angle(a - b)
}

/// Whether `a` and `b` are within π/8 of each other.
#[inline]
pub fn angle_close(a: f64, b: f64) -> bool {
    angle_difference(a, b).abs() < PI / 8.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norm_angle_subtracts_whole_turns() {
        assert_eq!(norm_angle(0.5), 0.5);
        assert_eq!(norm_angle(PI), PI);
        assert_eq!(norm_angle(-PI), -PI);
        assert_eq!(norm_angle(3.0 * PI), 3.0 * PI - 2.0 * PI);
        assert_eq!(norm_angle(-7.0), -7.0 + 2.0 * PI);
        let wound = norm_angle(1000.0);
        assert!((-PI..=PI).contains(&wound));
    }

    #[test]
    fn closeness_is_strict_at_an_eighth_turn() {
        assert!(angle_close(0.0, 0.1));
        assert!(!angle_close(PI / 8.0, 0.0));
        assert!(angle_close(PI - 0.05, -PI + 0.05), "closeness wraps around ±π");
    }

    #[test]
    fn angle_between_points_from_p_to_q() {
        assert_eq!(angle_between(Vec2::new(1.0, 1.0), Vec2::new(2.0, 1.0)), 0.0);
        assert_eq!(angle_between(Vec2::new(0.0, 0.0), Vec2::new(0.0, 3.0)), PI / 2.0);
    }
}

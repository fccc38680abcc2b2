//! A plane vector with the component-wise arithmetic the reference simulators use (numpy
//! arrays of two `float64`).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A 2-vector `(x, y)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vec2 {
    /// The first component.
    pub x: f64,
    /// The second component.
    pub y: f64,
}

impl Vec2 {
    /// `(0, 0)`.
    pub const ZERO: Self = Self { x: 0.0, y: 0.0 };

    /// `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector `(cos θ, sin θ)` (the reference's `angle_position`).
    #[inline]
    pub fn from_angle(theta: f64) -> Self {
        let (sin, cos) = libm::sincos(theta);
        Self { x: cos, y: sin }
    }

    /// `sqrt(x*x + y*y)`, evaluated exactly so.
    #[inline]
    pub fn norm(self) -> f64 {
        (self.x * self.x + self.y * self.y).sqrt()
    }

    /// Both components clipped to `[lo, hi]`.
    #[inline]
    pub fn clip(self, lo: f64, hi: f64) -> Self {
        Self { x: self.x.clamp(lo, hi), y: self.y.clamp(lo, hi) }
    }
}

impl Add for Vec2 {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        Self::new(self.x + rhs.x, self.y + rhs.y)
    }
}

impl Sub for Vec2 {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        Self::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl Neg for Vec2 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.x, -self.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}

impl Mul<Vec2> for f64 {
    type Output = Vec2;
    #[inline]
    fn mul(self, v: Vec2) -> Vec2 {
        Vec2::new(self * v.x, self * v.y)
    }
}

impl Div<f64> for Vec2 {
    type Output = Self;
    #[inline]
    fn div(self, s: f64) -> Self {
        Self::new(self.x / s, self.y / s)
    }
}

//! Which picture each domain is drawn as ([`Scene`]), and the world-to-image transforms.
//!
//! A [`View`] maps a rectangle of the world onto the image above a caption strip of
//! [`CAPTION_HEIGHT`] pixels, with the same scale on both axes, centred, world `x` to the right
//! and world `y` up. A world point `(x, y)` lands on the pixel
//! `(round(left + (x - x_min)·scale), round(top + (y_max - y)·scale))`.

use pamdp_domains::Domain;
use pamdp_domains::goal::constants::{HALF_PITCH_WIDTH, NET_BACK_X};
use pamdp_domains::platform::RIGHT_BOUND;

use crate::field::FIELD_HALF_SIDE;
use crate::particle::FRAME_HALF_SIDE;
use crate::trajectory::Trajectory;

/// Height in pixels of the strip under the scene that holds the caption.
pub const CAPTION_HEIGHT: u32 = 22;

/// The default frame size of Goal and Hard Goal (the half pitch is taller than wide).
pub const GOAL_DEFAULT_SIZE: (u32, u32) = (360, 440);

/// The default frame size of Platform (the level is long and flat).
pub const PLATFORM_DEFAULT_SIZE: (u32, u32) = (720, 200);

/// The default frame size of Moving and Sliding: a square scene over the caption strip.
pub const FIELD_DEFAULT_SIZE: (u32, u32) = (400, 400 + CAPTION_HEIGHT);

/// The default frame size of Catch Point and Hard Move: a square scene over the caption strip.
pub const PARTICLE_DEFAULT_SIZE: (u32, u32) = (400, 400 + CAPTION_HEIGHT);

/// The world rectangle Goal shows: the attacking half, its lines and the net, with a margin.
const GOAL_WORLD: WorldRect =
    WorldRect { x_min: -1.0, x_max: NET_BACK_X + 1.0, y_min: -HALF_PITCH_WIDTH - 1.0, y_max: HALF_PITCH_WIDTH + 1.0 };

/// The world rectangle Platform shows: the level from the start to the goal, the platforms'
/// 40 units of height, the highest hops and a little of the void below.
const PLATFORM_WORLD: WorldRect = WorldRect { x_min: -10.0, x_max: RIGHT_BOUND + 25.0, y_min: -15.0, y_max: 145.0 };

/// The world rectangle Moving and Sliding show: the field [-1, 1]² and a margin beyond its
/// bounds, where an agent that left the field is still seen.
const FIELD_WORLD: WorldRect = WorldRect::square(FIELD_HALF_SIDE + 0.1);

/// The world rectangle the particle world's frames show (stills fit the episode instead,
/// [`View::for_trajectory`]).
const PARTICLE_WORLD: WorldRect = WorldRect::square(FRAME_HALF_SIDE);

/// Which picture a domain is drawn as: each scene has its own world, static background and
/// entities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scene {
    /// Goal and Hard Goal: the attacking half pitch ([`crate::goal`]).
    Pitch,
    /// Platform: the level ([`crate::platform`]).
    Level,
    /// Moving and Sliding: the square field ([`crate::field`]).
    Field,
    /// Catch Point and Hard Move: the particle world ([`crate::particle`]).
    ParticleWorld,
}

impl Scene {
    /// The scene `domain` is drawn as.
    pub fn of(domain: Domain) -> Self {
        match domain {
            Domain::Goal | Domain::HardGoal => Scene::Pitch,
            Domain::Platform => Scene::Level,
            Domain::Moving | Domain::Sliding => Scene::Field,
            Domain::CatchPoint | Domain::HardMove => Scene::ParticleWorld,
        }
    }

    /// The scene's default frame size.
    pub fn default_size(self) -> (u32, u32) {
        match self {
            Scene::Pitch => GOAL_DEFAULT_SIZE,
            Scene::Level => PLATFORM_DEFAULT_SIZE,
            Scene::Field => FIELD_DEFAULT_SIZE,
            Scene::ParticleWorld => PARTICLE_DEFAULT_SIZE,
        }
    }

    /// The world rectangle the scene's frames show.
    fn world(self) -> WorldRect {
        match self {
            Scene::Pitch => GOAL_WORLD,
            Scene::Level => PLATFORM_WORLD,
            Scene::Field => FIELD_WORLD,
            Scene::ParticleWorld => PARTICLE_WORLD,
        }
    }
}

/// An axis-aligned rectangle in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WorldRect {
    pub(crate) x_min: f64,
    pub(crate) x_max: f64,
    pub(crate) y_min: f64,
    pub(crate) y_max: f64,
}

impl WorldRect {
    /// The square [-half, half]².
    pub(crate) const fn square(half: f64) -> Self {
        Self { x_min: -half, x_max: half, y_min: -half, y_max: half }
    }

    /// The point of the rectangle nearest to `(x, y)` (NaN coordinates go to its lower edge).
    pub(crate) fn clamp(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let clamp = |v: f64, low: f64, high: f64| if v.is_nan() { low } else { v.clamp(low, high) };
        (clamp(x, self.x_min, self.x_max), clamp(y, self.y_min, self.y_max))
    }
}

/// The default frame size of `domain`.
pub fn default_size(domain: Domain) -> (u32, u32) {
    Scene::of(domain).default_size()
}

/// A world-to-image transform (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels, caption strip included.
    pub height: u32,
    /// Pixels per world unit.
    pub scale: f64,
    /// The pixel column of the world rectangle's left edge.
    pub left: f64,
    /// The pixel row of the world rectangle's top edge.
    pub top: f64,
    world: WorldRect,
}

impl View {
    /// The view of `domain`'s frames for a `width × height` image.
    pub fn for_domain(domain: Domain, width: u32, height: u32) -> Self {
        Self::fit(Scene::of(domain).world(), width, height)
    }

    /// The view of the still of `t` for a `width × height` image: the frames' view, except in
    /// the particle world, whose still shows as much of the plane as the episode covered
    /// ([`crate::particle`]).
    pub fn for_trajectory(t: &Trajectory, width: u32, height: u32) -> Self {
        match Scene::of(t.domain()) {
            Scene::ParticleWorld => Self::fit(crate::particle::still_world(t), width, height),
            scene => Self::fit(scene.world(), width, height),
        }
    }

    /// The largest centred view of `world` that fits above the caption strip.
    pub(crate) fn fit(world: WorldRect, width: u32, height: u32) -> Self {
        let scene_height = f64::from(height.saturating_sub(CAPTION_HEIGHT).max(1));
        let (world_w, world_h) = (world.x_max - world.x_min, world.y_max - world.y_min);
        let scale = (f64::from(width) / world_w).min(scene_height / world_h);
        let left = (f64::from(width) - world_w * scale) / 2.0;
        let top = (scene_height - world_h * scale) / 2.0;
        Self { width, height, scale, left, top, world }
    }

    /// The pixel of the world point `(x, y)`.
    pub fn to_pixel(&self, x: f64, y: f64) -> (i32, i32) {
        let (px, py) = self.to_image(x, y);
        (round_to_i32(px), round_to_i32(py))
    }

    /// The image coordinates (unrounded) of the world point `(x, y)`.
    pub fn to_image(&self, x: f64, y: f64) -> (f64, f64) {
        (self.left + (x - self.world.x_min) * self.scale, self.top + (self.world.y_max - y) * self.scale)
    }

    /// A world length in pixels, at least `min` (rounded).
    pub fn length(&self, world: f64, min: u32) -> u32 {
        let px = (world * self.scale).round();
        if px.is_finite() && px > f64::from(min) { px.min(f64::from(u16::MAX)) as u32 } else { min }
    }

    /// The world rectangle the view shows (the image may show more around it).
    pub(crate) fn world(&self) -> WorldRect {
        self.world
    }

    /// The point of the world rectangle the view shows nearest to `(x, y)`.
    pub fn clamp_to_world(&self, point: (f64, f64)) -> (f64, f64) {
        self.world.clamp(point)
    }

    /// The top-left pixel of the caption strip.
    pub fn caption_origin(&self) -> (i32, i32) {
        (6, i32::try_from(self.height.saturating_sub(CAPTION_HEIGHT)).unwrap_or(i32::MAX) + 4)
    }
}

/// Rounds to the nearest `i32`, saturating (non-finite values go to 0), so that wild states
/// are drawn off the image instead of failing.
pub(crate) fn round_to_i32(v: f64) -> i32 {
    if v.is_nan() { 0 } else { v.round().clamp(f64::from(i32::MIN / 2), f64::from(i32::MAX / 2)) as i32 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_corners_map_inside_the_scene_with_y_up() {
        let view = View::for_domain(Domain::Goal, 360, 440);
        let (x0, y0) = view.to_pixel(0.0, HALF_PITCH_WIDTH);
        let (x1, y1) = view.to_pixel(20.0, -HALF_PITCH_WIDTH);
        assert!(x0 > 0 && x1 > x0 && x1 < 360, "{x0} {x1}");
        assert!(y0 > 0 && y1 > y0 && y1 < 440 - CAPTION_HEIGHT as i32, "{y0} {y1}");
    }

    #[test]
    fn platform_keeps_the_aspect_ratio() {
        let view = View::for_domain(Domain::Platform, 720, 200);
        let (a, _) = view.to_image(0.0, 0.0);
        let (b, _) = view.to_image(100.0, 0.0);
        let (_, c) = view.to_image(0.0, 0.0);
        let (_, d) = view.to_image(0.0, 100.0);
        assert!((b - a - (c - d)).abs() < 1e-9);
    }

    #[test]
    fn wild_coordinates_saturate() {
        let view = View::for_domain(Domain::Goal, 100, 100);
        assert_eq!(view.to_pixel(f64::NAN, 0.0).0, 0);
        assert!(view.to_pixel(1e300, 0.0).0 > 1_000_000);
        assert_eq!(view.length(f64::INFINITY, 2), 2);
    }
}

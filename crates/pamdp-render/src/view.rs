//! World-to-image transforms, one per domain.
//!
//! A [`View`] maps a rectangle of the world onto the image above a caption strip of
//! [`CAPTION_HEIGHT`] pixels, with the same scale on both axes, centred, world `x` to the right
//! and world `y` up. A world point `(x, y)` lands on the pixel
//! `(round(left + (x - x_min)·scale), round(top + (y_max - y)·scale))`.

use pamdp_domains::Domain;
use pamdp_domains::goal::constants::{HALF_PITCH_WIDTH, NET_BACK_X};
use pamdp_domains::platform::RIGHT_BOUND;

/// Height in pixels of the strip under the scene that holds the caption.
pub const CAPTION_HEIGHT: u32 = 22;

/// The default frame size of Goal (the half pitch is taller than wide).
pub const GOAL_DEFAULT_SIZE: (u32, u32) = (360, 440);

/// The default frame size of Platform (the level is long and flat).
pub const PLATFORM_DEFAULT_SIZE: (u32, u32) = (720, 200);

/// The world rectangle Goal shows: the attacking half, its lines and the net, with a margin.
const GOAL_WORLD: WorldRect =
    WorldRect { x_min: -1.0, x_max: NET_BACK_X + 1.0, y_min: -HALF_PITCH_WIDTH - 1.0, y_max: HALF_PITCH_WIDTH + 1.0 };

/// The world rectangle Platform shows: the level from the start to the goal, the platforms'
/// 40 units of height, the highest hops and a little of the void below.
const PLATFORM_WORLD: WorldRect = WorldRect { x_min: -10.0, x_max: RIGHT_BOUND + 25.0, y_min: -15.0, y_max: 145.0 };

/// An axis-aligned rectangle in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WorldRect {
    x_min: f64,
    x_max: f64,
    y_min: f64,
    y_max: f64,
}

/// The default frame size of `domain`.
pub fn default_size(domain: Domain) -> (u32, u32) {
    match domain {
        Domain::Goal => GOAL_DEFAULT_SIZE,
        Domain::Platform => PLATFORM_DEFAULT_SIZE,
    }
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
    /// The view of `domain` for a `width × height` image.
    pub fn for_domain(domain: Domain, width: u32, height: u32) -> Self {
        let world = match domain {
            Domain::Goal => GOAL_WORLD,
            Domain::Platform => PLATFORM_WORLD,
        };
        Self::fit(world, width, height)
    }

    /// The largest centred view of `world` that fits above the caption strip.
    fn fit(world: WorldRect, width: u32, height: u32) -> Self {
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

    /// The top-left pixel of the caption strip.
    pub fn caption_origin(&self) -> (i32, i32) {
        (6, i32::try_from(self.height.saturating_sub(CAPTION_HEIGHT)).unwrap_or(i32::MAX) + 4)
    }
}

/// Rounds to the nearest `i32`, saturating (non-finite values go to 0), so that wild states
/// are drawn off the image instead of failing.
fn round_to_i32(v: f64) -> i32 {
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

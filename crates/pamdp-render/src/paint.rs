//! [`Painter`]: drawing in world coordinates on any plotters backend through a [`View`], and the
//! colours of every scene.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Polygon, Rectangle, Text};
use plotters::prelude::{DrawingArea, DrawingBackend, IntoFont};
use plotters::style::{Color, RGBColor, ShapeStyle};

use crate::view::{CAPTION_HEIGHT, View, round_to_i32};
use pamdp_font::FONT_FAMILY;

/// The striker, the Platform player and the agent of Moving, Sliding, Catch Point and Hard Move.
pub const PLAYER_BLUE: RGBColor = RGBColor(30, 90, 220);
/// The keeper and the enemies.
pub const OPPONENT_RED: RGBColor = RGBColor(215, 40, 40);
/// The ball.
pub const BALL_WHITE: RGBColor = RGBColor(255, 255, 255);
/// Outlines.
pub const INK: RGBColor = RGBColor(20, 20, 20);
/// The pitch's two mowing stripes.
pub const GRASS: [RGBColor; 2] = [RGBColor(46, 139, 62), RGBColor(54, 152, 70)];
/// The pitch's lines.
pub const LINE_WHITE: RGBColor = RGBColor(240, 240, 240);
/// Behind the net.
pub const NET_SHADE: RGBColor = RGBColor(70, 95, 75);
/// The net's mesh.
pub const NET_MESH: RGBColor = RGBColor(190, 200, 190);
/// Decision markers and action targets.
pub const MARKER_YELLOW: RGBColor = RGBColor(250, 210, 40);
/// The caption strip.
pub const CAPTION_BACKGROUND: RGBColor = RGBColor(28, 30, 40);
/// The caption's text.
pub const CAPTION_TEXT: RGBColor = RGBColor(235, 235, 235);
/// Platform's sky.
pub const SKY: RGBColor = RGBColor(160, 205, 240);
/// The void below the platforms (the gaps).
pub const VOID: RGBColor = RGBColor(55, 45, 70);
/// A platform's body.
pub const EARTH: RGBColor = RGBColor(140, 95, 60);
/// A platform's top.
pub const TURF: RGBColor = RGBColor(90, 170, 70);
/// An enemy's patrol range.
pub const RANGE_RED: RGBColor = RGBColor(235, 140, 140);
/// The path colours of Platform's run, hop and leap.
pub const ACTION_COLOURS: [RGBColor; 3] = [RGBColor(20, 130, 60), RGBColor(235, 130, 20), RGBColor(140, 60, 200)];

/// Moving's and Sliding's field, inside its bounds.
pub const FLOOR: RGBColor = RGBColor(236, 230, 212);
/// Beyond the field's bounds (leaving the field ends the episode).
pub const OUT_OF_BOUNDS: RGBColor = RGBColor(92, 96, 112);
/// The grid lines on Moving's field and the particle world's plane.
pub const GRID: RGBColor = RGBColor(200, 196, 182);
/// The particle world's plane.
pub const PLANE: RGBColor = RGBColor(226, 231, 240);
/// The particle world's square [-1, 1]², where resets place the agent and the target.
pub const RESET_SQUARE: RGBColor = RGBColor(160, 170, 192);
/// The target: Moving's and Sliding's circle, the particle world's landmark and its reach.
pub const TARGET_TEAL: RGBColor = RGBColor(0, 150, 140);
/// An agent's velocity arrow.
pub const VELOCITY_MAGENTA: RGBColor = RGBColor(200, 40, 160);

/// Every flat colour the scenes use (the GIF palette holds them exactly).
pub const SCENE_COLOURS: [RGBColor; 29] = [
    PLAYER_BLUE,
    OPPONENT_RED,
    BALL_WHITE,
    INK,
    GRASS[0],
    GRASS[1],
    LINE_WHITE,
    NET_SHADE,
    NET_MESH,
    MARKER_YELLOW,
    CAPTION_BACKGROUND,
    CAPTION_TEXT,
    SKY,
    VOID,
    EARTH,
    TURF,
    RANGE_RED,
    ACTION_COLOURS[0],
    ACTION_COLOURS[1],
    ACTION_COLOURS[2],
    FLOOR,
    OUT_OF_BOUNDS,
    GRID,
    PLANE,
    RESET_SQUARE,
    TARGET_TEAL,
    VELOCITY_MAGENTA,
    RGBColor(0, 0, 0),
    RGBColor(128, 128, 128),
];

/// Draws in world coordinates on a plotters drawing area.
pub struct Painter<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    /// The world-to-image transform.
    pub view: View,
}

/// Drawing failed; the message is the plotters backend's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct PaintError(String);

impl PaintError {
    /// The error of a plotters backend or drawing area, by its message.
    pub fn new(err: impl std::fmt::Display) -> Self {
        Self(err.to_string())
    }
}

/// What a drawing step returns.
pub type PaintResult = Result<(), PaintError>;

impl<'a, DB: DrawingBackend> Painter<'a, DB> {
    /// A painter on `area` through `view`.
    pub fn new(area: &'a DrawingArea<DB, Shift>, view: View) -> Self {
        Self { area, view }
    }

    /// Fills the whole image.
    pub fn fill(&self, colour: RGBColor) -> PaintResult {
        self.area.fill(&colour).map_err(PaintError::new)
    }

    /// A filled disc of world radius `r` (at least `min_px` pixels) at `(x, y)`.
    pub fn disc(&self, (x, y): (f64, f64), r: f64, min_px: u32, colour: RGBColor) -> PaintResult {
        self.circle((x, y), r, min_px, colour.filled())
    }

    /// A circle of world radius `r` (at least `min_px` pixels) at `(x, y)`.
    pub fn circle(&self, (x, y): (f64, f64), r: f64, min_px: u32, style: impl Into<ShapeStyle>) -> PaintResult {
        let centre = self.view.to_pixel(x, y);
        self.draw(&Circle::new(centre, self.view.length(r, min_px), style))
    }

    /// An axis-aligned rectangle between two world corners.
    pub fn rect(&self, a: (f64, f64), b: (f64, f64), style: impl Into<ShapeStyle>) -> PaintResult {
        let (a, b) = (self.view.to_pixel(a.0, a.1), self.view.to_pixel(b.0, b.1));
        self.draw(&Rectangle::new([a, b], style))
    }

    /// A polyline through world points. Where it leaves the image it is drawn segment by
    /// segment, each cut at the image's edge.
    pub fn path(&self, points: impl IntoIterator<Item = (f64, f64)>, style: impl Into<ShapeStyle>) -> PaintResult {
        let style = style.into();
        let points: Vec<(f64, f64)> = points.into_iter().map(|(x, y)| self.view.to_image(x, y)).collect();
        if points.iter().all(|&p| self.near_image(p)) {
            return self.draw(&PathElement::new(points.iter().map(|&(x, y)| pixel(x, y)).collect::<Vec<_>>(), style));
        }
        points.windows(2).try_for_each(|pair| self.segment(pair[0], pair[1], style))
    }

    /// A straight line between two world points.
    pub fn line(&self, a: (f64, f64), b: (f64, f64), style: impl Into<ShapeStyle>) -> PaintResult {
        self.segment(self.view.to_image(a.0, a.1), self.view.to_image(b.0, b.1), style.into())
    }

    /// An arrow from world point `from` to `to` with a head of two `head_px`-pixel barbs; nothing
    /// when the two are less than a pixel apart.
    pub fn arrow(&self, from: (f64, f64), to: (f64, f64), head_px: f64, style: ShapeStyle) -> PaintResult {
        let (a, b) = (self.view.to_image(from.0, from.1), self.view.to_image(to.0, to.1));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let length = dx.hypot(dy);
        if !(length >= 1.0 && length.is_finite()) {
            return Ok(());
        }
        let (ux, uy) = (dx / length, dy / length);
        let barb = |side: f64| {
            let (c, s) = (ARROW_BARB_ANGLE.cos(), side * ARROW_BARB_ANGLE.sin());
            let (bx, by) = (ux * c - uy * s, ux * s + uy * c);
            (b.0 - head_px * bx, b.1 - head_px * by)
        };
        self.segment(a, b, style)?;
        self.segment(barb(1.0), b, style)?;
        self.segment(barb(-1.0), b, style)
    }

    /// The line between two points in image coordinates, cut at the edges of the image grown by
    /// [`CLIP_MARGIN_PX`] (plotters fills wide lines that reach far beyond the image wrongly);
    /// nothing where no part of it is inside. A line `w` pixels wide is drawn as `w` one-pixel
    /// lines side by side, which plotters draws without building a polygon.
    fn segment(&self, a: (f64, f64), b: (f64, f64), style: ShapeStyle) -> PaintResult {
        let Some((a, b)) = clip_segment(a, b, self.clip_rect()) else { return Ok(()) };
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let length = dx.hypot(dy);
        let (nx, ny) = if length > 0.0 { (-dy / length, dx / length) } else { (0.0, 0.0) };
        let width = style.stroke_width.max(1);
        let thin = ShapeStyle { stroke_width: 1, ..style };
        for k in 0..width {
            let offset = f64::from(k) - f64::from(width - 1) / 2.0;
            let (ox, oy) = (offset * nx, offset * ny);
            self.draw(&PathElement::new([pixel(a.0 + ox, a.1 + oy), pixel(b.0 + ox, b.1 + oy)], thin))?;
        }
        Ok(())
    }

    /// The image grown by [`CLIP_MARGIN_PX`]: `(x_min, x_max, y_min, y_max)`.
    fn clip_rect(&self) -> (f64, f64, f64, f64) {
        let m = CLIP_MARGIN_PX;
        (-m, f64::from(self.view.width) + m, -m, f64::from(self.view.height) + m)
    }

    /// Whether the image point `p` lies within the image grown by [`CLIP_MARGIN_PX`].
    fn near_image(&self, (x, y): (f64, f64)) -> bool {
        let (x_min, x_max, y_min, y_max) = self.clip_rect();
        (x_min..=x_max).contains(&x) && (y_min..=y_max).contains(&y)
    }

    /// An axis-aligned rectangle between two pixel corners.
    pub fn pixel_rect(&self, a: (i32, i32), b: (i32, i32), style: impl Into<ShapeStyle>) -> PaintResult {
        self.draw(&Rectangle::new([a, b], style))
    }

    /// A filled polygon through pixel points.
    pub fn polygon(&self, pixels: Vec<(i32, i32)>, colour: RGBColor) -> PaintResult {
        self.draw(&Polygon::new(pixels, colour.filled()))
    }

    /// A small cross centred on a world point.
    pub fn cross(&self, (x, y): (f64, f64), half_px: i32, style: ShapeStyle) -> PaintResult {
        let (cx, cy) = self.view.to_image(x, y);
        let h = f64::from(half_px);
        self.segment((cx - h, cy - h), (cx + h, cy + h), style)?;
        self.segment((cx - h, cy + h), (cx + h, cy - h), style)
    }

    /// Text with its top-left corner at pixel `at`.
    pub fn text(&self, text: &str, at: (i32, i32), size: f64, colour: RGBColor) -> PaintResult {
        let style = (FONT_FAMILY, size).into_font().color(&colour);
        self.draw(&Text::new(text.to_owned(), at, style))
    }

    /// Text with its top-left corner at a world point shifted by `offset` pixels.
    pub fn label(
        &self,
        text: &str,
        (x, y): (f64, f64),
        offset: (i32, i32),
        size: f64,
        colour: RGBColor,
    ) -> PaintResult {
        let (px, py) = self.view.to_pixel(x, y);
        self.text(text, (px + offset.0, py + offset.1), size, colour)
    }

    /// The caption strip with `text` in it.
    pub fn caption(&self, text: &str) -> PaintResult {
        let top = i32::try_from(self.view.height.saturating_sub(CAPTION_HEIGHT)).unwrap_or(i32::MAX);
        let (w, h) = (to_i32(self.view.width), to_i32(self.view.height));
        self.draw(&Rectangle::new([(0, top), (w, h)], CAPTION_BACKGROUND.filled()))?;
        self.text(text, self.view.caption_origin(), 13.0, CAPTION_TEXT)
    }

    /// The caption strip with `text` on the left and a colour key (a swatch and a name each)
    /// on the right.
    pub fn caption_with_key(&self, text: &str, key: &[(&str, RGBColor)]) -> PaintResult {
        self.caption(text)?;
        let width: i32 = key.iter().map(|(name, _)| key_width(name)).sum();
        let mut x = to_i32(self.view.width).saturating_sub(width.saturating_add(6));
        for (name, colour) in key {
            x = self.caption_key(x, name, *colour)?;
        }
        Ok(())
    }

    /// When `point` lies beyond the world rectangle the view shows: a ring of `colour` on the
    /// rectangle's edge nearest to it, so that an entity that left the picture is still found.
    pub fn mark_if_outside(&self, point: (f64, f64), colour: RGBColor) -> PaintResult {
        let edge = self.view.clamp_to_world(point);
        if edge == point {
            return Ok(());
        }
        self.circle(edge, 0.0, 6, colour.stroke_width(2))
    }

    /// A coloured swatch and a name in the caption strip, starting at column `x`; returns the
    /// column after it.
    pub fn caption_key(&self, x: i32, name: &str, colour: RGBColor) -> Result<i32, PaintError> {
        let (_, y) = self.view.caption_origin();
        self.draw(&Rectangle::new([(x, y + 2), (x + 10, y + 12)], colour.filled()))?;
        self.text(name, (x + 14, y), 12.0, CAPTION_TEXT)?;
        Ok(x.saturating_add(key_width(name)))
    }

    fn draw<E>(&self, element: &E) -> PaintResult
    where
        for<'b> &'b E: plotters::element::PointCollection<'b, (i32, i32)>,
        E: plotters::element::Drawable<DB>,
    {
        self.area.draw(element).map_err(PaintError::new)
    }
}

/// How far beyond the image, in pixels, lines are kept before they are cut.
const CLIP_MARGIN_PX: f64 = 4.0;

/// The part of the segment from `a` to `b` inside `(x_min, x_max, y_min, y_max)`
/// (Liang–Barsky), if any; `None` for non-finite points.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x_min, x_max, y_min, y_max): (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut enter, mut leave) = (0.0_f64, 1.0_f64);
    for (p, q) in [(-dx, a.0 - x_min), (dx, x_max - a.0), (-dy, a.1 - y_min), (dy, y_max - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            enter = enter.max(q / p);
        } else {
            leave = leave.min(q / p);
        }
    }
    (enter <= leave).then_some(((a.0 + enter * dx, a.1 + enter * dy), (a.0 + leave * dx, a.1 + leave * dy)))
}

/// The columns a caption key's swatch and name take.
fn key_width(name: &str) -> i32 {
    i32::try_from(name.len()).map_or(i32::MAX, |n| n.saturating_mul(7).saturating_add(20))
}

/// The angle between an arrow's shaft and each barb of its head.
const ARROW_BARB_ANGLE: f64 = 0.45;

/// The pixel nearest to image coordinates, saturating as [`View::to_pixel`] does.
fn pixel(x: f64, y: f64) -> (i32, i32) {
    (round_to_i32(x), round_to_i32(y))
}

/// `v` as an `i32`, saturating.
pub fn to_i32(v: u32) -> i32 {
    i32::try_from(v).unwrap_or(i32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RECT: (f64, f64, f64, f64) = (0.0, 100.0, 0.0, 50.0);

    #[test]
    fn segments_are_cut_at_the_rectangle() {
        assert_eq!(clip_segment((10.0, 10.0), (20.0, 30.0), RECT), Some(((10.0, 10.0), (20.0, 30.0))));
        assert_eq!(clip_segment((50.0, 25.0), (250.0, 25.0), RECT), Some(((50.0, 25.0), (100.0, 25.0))));
        assert_eq!(clip_segment((-50.0, -25.0), (150.0, 75.0), RECT), Some(((0.0, 0.0), (100.0, 50.0))));
    }

    #[test]
    fn segments_outside_or_not_finite_are_dropped() {
        assert_eq!(clip_segment((150.0, 10.0), (250.0, 10.0), RECT), None);
        assert_eq!(clip_segment((-10.0, 60.0), (60.0, 130.0), RECT), None);
        assert_eq!(clip_segment((10.0, 10.0), (f64::INFINITY, 10.0), RECT), None);
        assert_eq!(clip_segment((f64::NAN, 10.0), (20.0, 10.0), RECT), None);
    }
}

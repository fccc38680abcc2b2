//! [`Painter`]: drawing in world coordinates on any plotters backend through a [`View`], and the
//! colours of both domains' scenes.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Polygon, Rectangle, Text};
use plotters::prelude::{DrawingArea, DrawingBackend, IntoFont};
use plotters::style::{Color, RGBColor, ShapeStyle};

use crate::view::{CAPTION_HEIGHT, View};
use pamdp_font::FONT_FAMILY;

/// The striker, and the Platform player.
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

/// Every flat colour the scenes use (the GIF palette holds them exactly).
pub const SCENE_COLOURS: [RGBColor; 22] = [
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

    /// A polyline through world points.
    pub fn path(&self, points: impl IntoIterator<Item = (f64, f64)>, style: impl Into<ShapeStyle>) -> PaintResult {
        let pixels: Vec<(i32, i32)> = points.into_iter().map(|(x, y)| self.view.to_pixel(x, y)).collect();
        self.draw(&PathElement::new(pixels, style))
    }

    /// A filled polygon through pixel points.
    pub fn polygon(&self, pixels: Vec<(i32, i32)>, colour: RGBColor) -> PaintResult {
        self.draw(&Polygon::new(pixels, colour.filled()))
    }

    /// A small cross centred on a world point.
    pub fn cross(&self, (x, y): (f64, f64), half_px: i32, style: ShapeStyle) -> PaintResult {
        let (cx, cy) = self.view.to_pixel(x, y);
        self.draw(&PathElement::new(vec![(cx - half_px, cy - half_px), (cx + half_px, cy + half_px)], style))?;
        self.draw(&PathElement::new(vec![(cx - half_px, cy + half_px), (cx + half_px, cy - half_px)], style))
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

    /// A coloured swatch and a name in the caption strip, starting at column `x`; returns the
    /// column after it.
    pub fn caption_key(&self, x: i32, name: &str, colour: RGBColor) -> Result<i32, PaintError> {
        let (_, y) = self.view.caption_origin();
        self.draw(&Rectangle::new([(x, y + 2), (x + 10, y + 12)], colour.filled()))?;
        self.text(name, (x + 14, y), 12.0, CAPTION_TEXT)?;
        Ok(x + 20 + 7 * i32::try_from(name.len()).unwrap_or(0))
    }

    fn draw<E>(&self, element: &E) -> PaintResult
    where
        for<'b> &'b E: plotters::element::PointCollection<'b, (i32, i32)>,
        E: plotters::element::Drawable<DB>,
    {
        self.area.draw(element).map_err(PaintError::new)
    }
}

/// `v` as an `i32`, saturating.
pub fn to_i32(v: u32) -> i32 {
    i32::try_from(v).unwrap_or(i32::MAX)
}

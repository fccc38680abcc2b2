//! [`FrameRenderer`]: one frame of any domain as a packed RGB byte buffer (Gymnasium's
//! `render_mode="rgb_array"`), drawn by the same code as the GIF and the stills.

use plotters::prelude::{BitMapBackend, DrawingBackend, IntoDrawingArea};

use pamdp_domains::Domain;

use crate::error::RenderError;
use crate::field::{self, FieldPositions};
use crate::goal::{self, GoalPositions};
use crate::paint::{PaintError, PaintResult, Painter};
use crate::particle::{self, ParticlePositions};
use crate::platform::{self, PlatformPositions};
use crate::trajectory::state_dim;
use crate::view::{CAPTION_HEIGHT, Scene, View, default_size};
use pamdp_font::ensure_font_registered;

/// The smallest width and scene height (above the caption strip) a frame may have.
const MIN_SIDE: u32 = 32;
/// The largest side a frame may have (GIF sizes are 16-bit).
const MAX_SIDE: u32 = 8192;

/// Draws frames into a reused RGB buffer; each scene's static background is drawn once and
/// copied (drawing another scene's frame replaces it). Drawing a frame allocates a few small
/// blocks, the same at every size: plotters' drawing area and the two ends of each line
/// (`tests/frame_allocations.rs`).
#[derive(Debug, Clone)]
pub struct FrameRenderer {
    width: u32,
    height: u32,
    buffer: Vec<u8>,
    background: Option<(Scene, Vec<u8>)>,
}

impl FrameRenderer {
    /// A renderer of `width × height` frames.
    pub fn new(width: u32, height: u32) -> Result<Self, RenderError> {
        check_size(width, height)?;
        let len = 3 * width as usize * height as usize;
        Ok(Self { width, height, buffer: vec![0; len], background: None })
    }

    /// A renderer at `domain`'s default size.
    pub fn for_domain(domain: Domain) -> Self {
        let (width, height) = default_size(domain);
        Self { width, height, buffer: vec![0; 3 * width as usize * height as usize], background: None }
    }

    /// The frame size, `(width, height)`.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The world-to-image transform of `domain` at this size.
    pub fn view(&self, domain: Domain) -> View {
        View::for_domain(domain, self.width, self.height)
    }

    /// The frame of the raw `state` of `domain` (its environment's `state()`, [`state_dim`]
    /// values; Hard Move's for any number of actuators) as packed RGB bytes, row by row from the
    /// top left (`3 × width × height` bytes; the buffer is reused by the next call). The
    /// caption strip at the bottom is left empty. A state of another length is
    /// [`RenderError::StateLength`].
    pub fn rgb_array(&mut self, domain: Domain, state: &[f64]) -> Result<&[u8], RenderError> {
        self.draw(domain, state, None)
    }

    /// The frame of `state` with `caption` in its caption strip.
    pub fn rgb_array_with_caption(
        &mut self,
        domain: Domain,
        state: &[f64],
        caption: &str,
    ) -> Result<&[u8], RenderError> {
        self.draw(domain, state, Some(caption))
    }

    fn draw(&mut self, domain: Domain, state: &[f64], caption: Option<&str>) -> Result<&[u8], RenderError> {
        let expected = state_dim(domain);
        if state.len() != expected {
            return Err(RenderError::StateLength { domain, expected, got: state.len() });
        }
        self.copy_background(domain)?;
        let view = self.view(domain);
        let area = BitMapBackend::with_buffer(&mut self.buffer, (self.width, self.height)).into_drawing_area();
        let painter = Painter::new(&area, view);
        let drawn = draw_entities(&painter, domain, state);
        let captioned = drawn.and_then(|()| caption.map_or(Ok(()), |text| painter.caption(text)));
        captioned
            .and_then(|()| area.present().map_err(PaintError::new))
            .map_err(|e| RenderError::draw("a frame", e))?;
        drop(area);
        Ok(&self.buffer)
    }

    /// Puts `domain`'s static scene into the buffer, drawing it first if it is not cached.
    fn copy_background(&mut self, domain: Domain) -> Result<(), RenderError> {
        let scene = Scene::of(domain);
        if self.background.as_ref().is_none_or(|(cached, _)| *cached != scene) {
            self.background = Some((scene, self.draw_background(domain)?));
        }
        if let Some((_, background)) = &self.background {
            self.buffer.copy_from_slice(background);
        }
        Ok(())
    }

    fn draw_background(&self, domain: Domain) -> Result<Vec<u8>, RenderError> {
        ensure_font_registered()?;
        let mut buffer = vec![0; self.buffer.len()];
        let area = BitMapBackend::with_buffer(&mut buffer, (self.width, self.height)).into_drawing_area();
        let painter = Painter::new(&area, self.view(domain));
        let drawn = match Scene::of(domain) {
            Scene::Pitch => goal::draw_pitch(&painter),
            Scene::Level => platform::draw_level(&painter),
            Scene::Field => field::draw_field(&painter),
            Scene::ParticleWorld => particle::draw_plane(&painter),
        };
        drawn
            .and_then(|()| painter.caption(""))
            .and_then(|()| area.present().map_err(PaintError::new))
            .map_err(|e| RenderError::draw("the background", e))?;
        drop(area);
        Ok(buffer)
    }
}

/// The moving entities of the raw `state` of `domain` (of its length).
fn draw_entities<DB: DrawingBackend>(painter: &Painter<'_, DB>, domain: Domain, state: &[f64]) -> PaintResult {
    match Scene::of(domain) {
        Scene::Pitch => goal::draw_entities(painter, &GoalPositions::from_raw(state)),
        Scene::Level => platform::draw_entities(painter, &PlatformPositions::from_raw(state)),
        Scene::Field => field::draw_entities(painter, &FieldPositions::from_raw(state, field::kinematics_of(domain))),
        Scene::ParticleWorld => particle::draw_entities(painter, &ParticlePositions::from_raw(state)),
    }
}

/// Checks that a frame of `width × height` can be drawn and encoded.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    let error = |reason| Err(RenderError::Size { width, height, reason });
    if width < MIN_SIDE || height < MIN_SIDE + CAPTION_HEIGHT {
        return error("too small: at least 32 wide and 32 pixels of scene above the 22-pixel caption");
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return error("too large: at most 8192 on a side");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paint::CAPTION_BACKGROUND;

    #[test]
    fn the_buffer_is_packed_rgb_of_the_frame_size() {
        let mut renderer = FrameRenderer::new(100, 90).unwrap();
        let state = [0.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0];
        assert_eq!(renderer.rgb_array(Domain::Platform, &state).unwrap().len(), 3 * 100 * 90);
        let caption_pixel = 3 * (100 * 89 + 50);
        let rgb = renderer.rgb_array(Domain::Platform, &state).unwrap();
        assert_eq!(
            &rgb[caption_pixel..caption_pixel + 3],
            &[CAPTION_BACKGROUND.0, CAPTION_BACKGROUND.1, CAPTION_BACKGROUND.2]
        );
    }

    #[test]
    fn wrong_states_and_sizes_are_refused() {
        let mut renderer = FrameRenderer::for_domain(Domain::Goal);
        assert!(matches!(renderer.rgb_array(Domain::Goal, &[0.0; 8]), Err(RenderError::StateLength { got: 8, .. })));
        assert!(matches!(FrameRenderer::new(10, 10), Err(RenderError::Size { .. })));
        assert!(matches!(FrameRenderer::new(10_000, 100), Err(RenderError::Size { .. })));
    }
}

//! # pamdp-render — episodes people can see
//!
//! Headless pictures of episodes of every domain. A [`Trajectory`] holds an episode's
//! environment, action names, decisions and the raw state of every frame; it is recorded from a
//! policy ([`record_episode`], [`record_policy`]), from a golden-trajectory episode of the
//! paper's domains ([`from_golden`], `docs/domains.md` §4) or from a recorded episode of the
//! later domains ([`from_hybrid`], `docs/hybrid-domains.md` §5). Goal, Hard Goal and Platform
//! hold every simulated frame; the other domains one frame per decision, the state after it.
//! [`render_episode`] writes, into one directory:
//!
//! * `episode.png` and `episode.svg`: a still of the whole episode —
//!   * Goal and Hard Goal: the half pitch, goal and net, the striker's, keeper's and ball's
//!     paths, a marker at each decision with its kick-to target or shot (Hard Goal's eleven
//!     actions mapped to the Goal actions they execute, [`goal::goal_action`]);
//!   * Platform: the level, both enemies' ranges, the player's path coloured by run, hop and
//!     leap, the outcome;
//!   * Moving and Sliding: the field [-1, 1]², the target circle, the agent's path coloured by
//!     accelerate, turn and break, where it started, its final heading and velocity, the outcome
//!     (a cross where it left the field, a ring where it stopped in the target);
//!   * Catch Point and Hard Move: the particle world around everything the episode visited, the
//!     target and its reach, the agent's path (Catch Point's coloured by move and catch), each
//!     decision's push, Catch Point's catch attempts (a ring where one caught, a cross where one
//!     failed), the agent's start and final velocity;
//! * `episode.gif`: every frame at the domain's frame rate ([`frame_delay_cs`]), with a caption
//!   (step, action, parameters, reward);
//! * `trajectory.csv`: one row per frame, the raw state's fields named
//!   ([`trajectory::state_fields`]).
//!
//! [`FrameRenderer::rgb_array`] draws one state into a reused RGB buffer with the same code
//! (Gymnasium's `render_mode="rgb_array"`). Text uses the bundled DejaVu Sans font
//! (`pamdp-font`); GIFs use a fixed palette ([`gif`]). Which picture each domain is drawn as
//! ([`view::Scene`]) and the world-to-image transforms are in [`view`].

pub mod error;
pub mod field;
mod frame;
pub mod gif;
pub mod goal;
mod hybrid;
pub mod paint;
pub mod particle;
pub mod platform;
pub mod policy_episode;
pub mod trajectory;
pub mod view;

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use plotters::prelude::{BitMapBackend, DrawingBackend, IntoDrawingArea, SVGBackend};

use pamdp_domains::Domain;

pub use error::RenderError;
pub use frame::{FrameRenderer, check_size};
pub use hybrid::from_hybrid;
pub use policy_episode::record_policy;
pub use trajectory::{Decision, RecordingEnv, Trajectory, from_golden, record_episode};
pub use view::{Scene, View};

use crate::gif::GifWriter;
use crate::paint::{PaintError, PaintResult, Painter};

/// GIF frame delay of Goal and Hard Goal, in hundredths of a second: one RoboCup server cycle
/// (100 ms), real time.
pub const GOAL_FRAME_DELAY_CS: u16 = 10;
/// GIF frame delay of Platform: the simulator's `DT` of 0.05 s, real time.
pub const PLATFORM_FRAME_DELAY_CS: u16 = 5;
/// GIF frame delay of Moving and Sliding. One frame is one step, which advances the agent by
/// the simulator's time step of 0.005 (`docs/hybrid-domains.md` §1): in real time an episode of
/// up to 201 steps would be over in a second, too fast to follow. Twenty steps a second shows a
/// whole episode in about ten seconds.
pub const FIELD_FRAME_DELAY_CS: u16 = 5;
/// GIF frame delay of Catch Point and Hard Move. One frame is one step, which advances the
/// particle world by its time step of 0.1 (`docs/hybrid-domains.md` §3): ten steps a second
/// plays an episode of at most 25 (Catch Point) or 30 (Hard Move) steps in about three seconds,
/// slow enough to see each push.
pub const PARTICLE_FRAME_DELAY_CS: u16 = 10;
/// How long the GIF holds its last frame, in hundredths of a second.
pub const FINAL_FRAME_DELAY_CS: u16 = 150;

/// The GIF frame delay of `domain`, in hundredths of a second.
pub fn frame_delay_cs(domain: Domain) -> u16 {
    match Scene::of(domain) {
        Scene::Pitch => GOAL_FRAME_DELAY_CS,
        Scene::Level => PLATFORM_FRAME_DELAY_CS,
        Scene::Field => FIELD_FRAME_DELAY_CS,
        Scene::ParticleWorld => PARTICLE_FRAME_DELAY_CS,
    }
}

/// How [`render_episode`] draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// The GIF's frame size (default: the domain's, [`view::default_size`]).
    pub frame_size: Option<(u32, u32)>,
    /// The stills are this many times the frame size (default 2).
    pub still_scale: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self { frame_size: None, still_scale: 2 }
    }
}

impl RenderOptions {
    /// The frame size for `domain`.
    pub fn frame_size(&self, domain: Domain) -> (u32, u32) {
        self.frame_size.unwrap_or_else(|| view::default_size(domain))
    }

    /// The stills' size for `domain`.
    pub fn still_size(&self, domain: Domain) -> (u32, u32) {
        let (w, h) = self.frame_size(domain);
        let k = self.still_scale.max(1);
        (w.saturating_mul(k), h.saturating_mul(k))
    }
}

/// The files [`render_episode`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderedFiles {
    /// The still, as PNG.
    pub png: PathBuf,
    /// The still, as SVG.
    pub svg: PathBuf,
    /// The animation.
    pub gif: PathBuf,
    /// The per-frame trajectory.
    pub csv: PathBuf,
}

impl RenderedFiles {
    /// The files, in the order they are listed.
    pub fn all(&self) -> [&Path; 4] {
        [&self.png, &self.svg, &self.gif, &self.csv]
    }
}

/// Draws `t` into `dir` (created if missing): `episode.png`, `episode.svg`, `episode.gif` and
/// `trajectory.csv`. Errors name the file.
pub fn render_episode(t: &Trajectory, dir: &Path, options: &RenderOptions) -> Result<RenderedFiles, RenderError> {
    if t.frame_count() == 0 {
        return Err(RenderError::Empty);
    }
    std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))?;
    let files = RenderedFiles {
        png: dir.join("episode.png"),
        svg: dir.join("episode.svg"),
        gif: dir.join("episode.gif"),
        csv: dir.join("trajectory.csv"),
    };
    let still = options.still_size(t.domain());
    write_still_png(t, &files.png, still)?;
    write_still_svg(t, &files.svg, still)?;
    write_gif(t, &files.gif, options.frame_size(t.domain()))?;
    t.write_csv(&files.csv)?;
    Ok(files)
}

/// Writes the still of `t` as a PNG of `size`.
pub fn write_still_png(t: &Trajectory, path: &Path, (width, height): (u32, u32)) -> Result<(), RenderError> {
    check_drawable(t, width, height)?;
    let area = BitMapBackend::new(path, (width, height)).into_drawing_area();
    draw_still_on(&area, t, width, height).map_err(|e| RenderError::draw(path.display().to_string(), e))
}

/// Writes the still of `t` as an SVG of `size`.
pub fn write_still_svg(t: &Trajectory, path: &Path, (width, height): (u32, u32)) -> Result<(), RenderError> {
    check_drawable(t, width, height)?;
    let mut text = String::new();
    {
        let area = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
        draw_still_on(&area, t, width, height).map_err(|e| RenderError::draw(path.display().to_string(), e))?;
    }
    std::fs::write(path, text).map_err(|e| RenderError::io(path, e))
}

/// Checks that `t` has a frame and that `width × height` can be drawn.
fn check_drawable(t: &Trajectory, width: u32, height: u32) -> Result<(), RenderError> {
    if t.frame_count() == 0 {
        return Err(RenderError::Empty);
    }
    check_size(width, height)
}

fn draw_still_on<DB: DrawingBackend>(
    area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    t: &Trajectory,
    width: u32,
    height: u32,
) -> PaintResult {
    pamdp_font::ensure_font_registered().map_err(PaintError::new)?;
    let painter = Painter::new(area, View::for_trajectory(t, width, height));
    match Scene::of(t.domain()) {
        Scene::Pitch => goal::draw_still(&painter, t)?,
        Scene::Level => platform::draw_still(&painter, t)?,
        Scene::Field => field::draw_still(&painter, t)?,
        Scene::ParticleWorld => particle::draw_still(&painter, t)?,
    }
    area.present().map_err(PaintError::new)
}

/// Writes every frame of `t` as an animated GIF of `size` frames, at the domain's frame rate
/// ([`frame_delay_cs`]), each with a caption of its decision ([`frame_caption`]).
pub fn write_gif(t: &Trajectory, path: &Path, (width, height): (u32, u32)) -> Result<(), RenderError> {
    check_drawable(t, width, height)?;
    let gif_error = |e: ::gif::EncodingError| RenderError::Gif { path: path.to_owned(), message: e.to_string() };
    let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
    let (w16, h16) = (u16::try_from(width).unwrap_or(u16::MAX), u16::try_from(height).unwrap_or(u16::MAX));
    let mut writer = GifWriter::new(BufWriter::new(file), w16, h16).map_err(gif_error)?;
    let mut renderer = FrameRenderer::new(width, height)?;
    let delay = frame_delay_cs(t.domain());
    let last = t.frame_count() - 1;
    for (i, (state, decision)) in t.frame_states().zip(t.frame_decisions()).enumerate() {
        let caption = frame_caption(t, decision);
        let rgb = renderer.rgb_array_with_caption(t.domain(), state, &caption)?;
        writer.write_rgb(rgb, if i == last { FINAL_FRAME_DELAY_CS } else { delay }).map_err(gif_error)?;
    }
    writer.finish().map_err(gif_error).map(drop)
}

/// A frame's caption: the decision it belongs to (step, the action's name, the executed
/// parameters, reward), or the start.
pub fn frame_caption(t: &Trajectory, decision: Option<usize>) -> String {
    let Some(d) = decision.and_then(|i| t.decisions.get(i).map(|d| (i, d))) else {
        return format!("start · {} decisions", t.decisions.len());
    };
    let (i, d) = d;
    let params = d.params.iter().map(|p| format!("{p:.2}")).collect::<Vec<_>>().join(", ");
    format!("step {}/{} · {}({params}) · reward {:+.3}", i + 1, t.decisions.len(), t.action_name(d.action), d.reward)
}

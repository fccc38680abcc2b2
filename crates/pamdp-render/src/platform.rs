//! Drawing Platform: the sky, the three platforms over the void of the two gaps, both enemies
//! (red) with their patrol ranges, the goal flag, the player (blue), and a whole episode's path
//! coloured by action.

use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor};

use pamdp_domains::platform::constants::{ENEMY_SIZE, PLAYER_SIZE};
use pamdp_domains::platform::{PLATFORMS, RIGHT_BOUND};

use crate::paint::{
    ACTION_COLOURS, EARTH, INK, MARKER_YELLOW, OPPONENT_RED, PLAYER_BLUE, PaintResult, Painter, RANGE_RED, SKY, TURF,
    VOID,
};
use crate::trajectory::Trajectory;

/// The platforms' top surface, where the player stands and the enemies walk.
const GROUND: f64 = 40.0;
/// Height of the turf on top of each platform, in world units.
const TURF_DEPTH: f64 = 5.0;
/// Height above the ground of the bar that shows an enemy's patrol range.
const RANGE_BAR: f64 = ENEMY_SIZE.y + 6.0;

/// Where the entities are in a raw Platform state (positions are lower-left corners).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformPositions {
    /// The player's lower-left corner.
    pub player: (f64, f64),
    /// The enemies' left edges (they stand on the ground).
    pub enemies: [f64; 2],
}

impl PlatformPositions {
    /// Reads a raw 8-value state (the caller checks its length).
    pub fn from_raw(s: &[f64]) -> Self {
        Self { player: (s[0], s[1]), enemies: [s[4], s[6]] }
    }

    /// The centre of the player's box.
    pub fn player_centre(&self) -> (f64, f64) {
        (self.player.0 + PLAYER_SIZE.x / 2.0, self.player.1 + PLAYER_SIZE.y / 2.0)
    }
}

/// The static scene: sky, void, platforms, patrol ranges and the goal flag.
pub fn draw_level<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    p.fill(SKY)?;
    p.rect((-1e3, 0.0), (RIGHT_BOUND + 1e3, -1e3), VOID.filled())?;
    for plat in &PLATFORMS {
        let (x0, x1) = (plat.pos.x, plat.pos.x + plat.size.x);
        p.rect((x0, plat.pos.y + plat.size.y), (x1, -1e3), EARTH.filled())?;
        p.rect((x0, plat.pos.y + plat.size.y), (x1, plat.pos.y + plat.size.y - TURF_DEPTH), TURF.filled())?;
    }
    for plat in &PLATFORMS[..2] {
        let (x0, x1) = (plat.pos.x, plat.patrol_right() + ENEMY_SIZE.x);
        let y = GROUND + RANGE_BAR;
        let bar = RANGE_RED.stroke_width(2);
        p.path([(x0, y), (x1, y)], bar)?;
        p.path([(x0, y - 4.0), (x0, y + 4.0)], bar)?;
        p.path([(x1, y - 4.0), (x1, y + 4.0)], bar)?;
    }
    draw_flag(p)
}

/// The goal flag at the level's right end.
fn draw_flag<DB: DrawingBackend>(p: &Painter<'_, DB>) -> PaintResult {
    let x = RIGHT_BOUND - 3.0;
    p.path([(x, GROUND), (x, GROUND + 60.0)], INK.stroke_width(2))?;
    let flag = [(x, GROUND + 60.0), (x - 22.0, GROUND + 52.0), (x, GROUND + 44.0)];
    let pixels: Vec<(i32, i32)> = flag.iter().map(|&(fx, fy)| p.view.to_pixel(fx, fy)).collect();
    p.polygon(pixels, MARKER_YELLOW)
}

/// Both enemies and the player, as boxes. Each box's centre pixel is its solid colour.
pub fn draw_entities<DB: DrawingBackend>(p: &Painter<'_, DB>, state: &PlatformPositions) -> PaintResult {
    for x in state.enemies {
        p.rect((x, GROUND + ENEMY_SIZE.y), (x + ENEMY_SIZE.x, GROUND), OPPONENT_RED.filled())?;
        p.rect((x + 4.0, GROUND + 24.0), (x + 8.0, GROUND + 20.0), INK.filled())?;
        p.rect((x + 12.0, GROUND + 24.0), (x + 16.0, GROUND + 20.0), INK.filled())?;
    }
    let (x, y) = state.player;
    p.rect((x, y + PLAYER_SIZE.y), (x + PLAYER_SIZE.x, y), PLAYER_BLUE.filled())?;
    p.rect((x, y + PLAYER_SIZE.y), (x + PLAYER_SIZE.x, y), INK.stroke_width(1))
}

/// A whole episode: the level, the player's path coloured by action (run, hop, leap), a marker
/// and label at each decision, the final positions and the outcome.
pub fn draw_still<DB: DrawingBackend>(p: &Painter<'_, DB>, t: &Trajectory) -> PaintResult {
    draw_level(p)?;
    let states: Vec<PlatformPositions> = t.frame_states().map(PlatformPositions::from_raw).collect();
    for (d, span) in t.decision_spans() {
        let colour = ACTION_COLOURS.get(d.action).copied().unwrap_or(INK);
        p.path(states[span].iter().map(PlatformPositions::player_centre), colour.stroke_width(3))?;
    }
    for (i, d) in t.decisions.iter().enumerate() {
        if d.state_before.len() < 8 {
            continue;
        }
        let at = PlatformPositions::from_raw(&d.state_before).player_centre();
        let colour = ACTION_COLOURS.get(d.action).copied().unwrap_or(INK);
        p.circle(at, 4.0, 4, colour.filled())?;
        let text = format!("{} {:.0}", t.action_name(d.action), d.params.first().copied().unwrap_or(0.0));
        let dy = if i % 2 == 0 { -34 } else { 8 };
        p.label(&text, at, (-14, dy), 11.0, INK)?;
    }
    if let Some(last) = states.last() {
        draw_entities(p, last)?;
        if t.outcome.as_deref().is_some_and(|o| o != "goal" && o != "timeout") {
            p.cross(last.player_centre(), 9, OPPONENT_RED.stroke_width(3))?;
        }
    }
    draw_still_caption(p, t)
}

/// The still's caption: the outcome and return, and the colour key of the actions.
fn draw_still_caption<DB: DrawingBackend>(p: &Painter<'_, DB>, t: &Trajectory) -> PaintResult {
    let key: Vec<(&str, RGBColor)> = ACTION_COLOURS.iter().enumerate().map(|(a, &c)| (t.action_name(a), c)).collect();
    p.caption_with_key(&t.summary(), &key)
}

//! The level's fixed geometry and the player's contacts with it (`docs/domains.md` §2.1, §2.8).

use super::constants::{ENEMY_SIZE, GAP1, GAP2, HEIGHTS, PLATFORM_HEIGHT, PLAYER_SIZE, WIDTH1, WIDTH2, WIDTH3};
use crate::vec2::Vec2;

/// A platform: a box with its lower-left corner at `pos` and the given `size`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Platform {
    /// Lower-left corner.
    pub pos: Vec2,
    /// (width, thickness).
    pub size: Vec2,
}

/// The three platforms, left to right: x = 0, 475 and 985.
pub const PLATFORMS: [Platform; 3] = {
    let x2 = GAP1 + WIDTH1;
    let x3 = x2 + GAP2 + WIDTH2;
    [
        Platform { pos: Vec2::new(0.0, HEIGHTS[0]), size: Vec2::new(WIDTH1, PLATFORM_HEIGHT) },
        Platform { pos: Vec2::new(x2, HEIGHTS[1]), size: Vec2::new(WIDTH2, PLATFORM_HEIGHT) },
        Platform { pos: Vec2::new(x3, HEIGHTS[2]), size: Vec2::new(WIDTH3, PLATFORM_HEIGHT) },
    ]
};

/// The goal: the right end of platform 3, `x = 1035`.
pub const RIGHT_BOUND: f64 = PLATFORMS[2].pos.x + PLATFORMS[2].size.x;

/// The player has fallen once its y is below `min(platform y) + 40`.
pub const FLOOR_Y: f64 = extremes(HEIGHTS).0 + PLATFORM_HEIGHT;

/// The y of every enemy (they walk on the platforms' top surface).
pub const ENEMY_Y: f64 = PLATFORM_HEIGHT;

impl Platform {
    /// The right end of an enemy's patrol on this platform, `x + width - 20`.
    pub fn patrol_right(&self) -> f64 {
        self.pos.x + self.size.x - ENEMY_SIZE.x
    }
}

/// The heights strictly between which the player can overlap a platform: below the highest top
/// and above the lowest bottom less the player's height. Outside, no platform is touched.
pub const PLATFORM_BAND: (f64, f64) =
    (extremes(platform_heights(0.0)).0 - PLAYER_SIZE.y, extremes(platform_heights(1.0)).1);

/// The heights strictly between which the player can touch an enemy.
pub const ENEMY_BAND: (f64, f64) = (ENEMY_Y - PLAYER_SIZE.y, ENEMY_Y + ENEMY_SIZE.y);

/// Whether `y` lies strictly inside `band`.
#[inline]
pub fn within(band: (f64, f64), y: f64) -> bool {
    band.0 < y && y < band.1
}

/// Whether the player's box overlaps the box at `pos` of `size` (strict inequalities).
#[inline]
pub fn colliding(player: Vec2, pos: Vec2, size: Vec2) -> bool {
    let pre = pos - PLAYER_SIZE;
    let post = pos + size;
    pre.x < player.x && player.x < post.x && pre.y < player.y && player.y < post.y
}

/// Whether the player touches an enemy standing at `x`.
#[inline]
pub fn touches_enemy(player: Vec2, enemy_x: f64) -> bool {
    colliding(player, Vec2::new(enemy_x, ENEMY_Y), ENEMY_SIZE)
}

/// Whether the player stands on `plat`: exactly on its top, horizontally over it (inclusive).
#[inline]
pub fn on_platform(player: Vec2, plat: &Platform) -> bool {
    let dx = player.x - plat.pos.x;
    player.y - plat.pos.y == plat.size.y && -PLAYER_SIZE.x <= dx && dx <= plat.size.x
}

/// Heights well around every platform's top (1 below the lowest, 1 above the highest): a
/// player standing on a platform is inside, so outside it stands on none.
const STANDING_BAND: (f64, f64) = {
    let (lowest, highest) = extremes(platform_heights(1.0));
    (lowest - 1.0, highest + 1.0)
};

/// The smallest and the largest of `values`.
const fn extremes<const N: usize>(values: [f64; N]) -> (f64, f64) {
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut i = 0;
    while i < N {
        low = if values[i] < low { values[i] } else { low };
        high = if values[i] > high { values[i] } else { high };
        i += 1;
    }
    (low, high)
}

/// Every platform's y plus `fraction` of its thickness: 0 its bottom, 1 its top.
const fn platform_heights(fraction: f64) -> [f64; 3] {
    let mut heights = [0.0; 3];
    let mut i = 0;
    while i < 3 {
        heights[i] = PLATFORMS[i].pos.y + fraction * PLATFORMS[i].size.y;
        i += 1;
    }
    heights
}

/// Whether the player stands on any platform (one height test for an airborne player).
#[inline]
pub fn on_platforms(player: Vec2) -> bool {
    within(STANDING_BAND, player.y) && PLATFORMS.iter().any(|plat| on_platform(player, plat))
}

/// Pushes a player that overlaps `plat` out along the axis of the smaller penetration,
/// stopping its motion along that axis.
pub fn decollide(pos: &mut Vec2, vel: &mut Vec2, plat: &Platform) {
    let pre = plat.pos - PLAYER_SIZE;
    let post = plat.pos + plat.size;
    let mut new = *pos;
    if pos.x < plat.pos.x {
        new.x = pre.x;
    } else if pos.x > post.x - PLAYER_SIZE.x {
        new.x = post.x;
    }
    if pos.y < plat.pos.y {
        new.y = pre.y;
    } else if pos.y > post.y - PLAYER_SIZE.y {
        new.y = post.y;
    }
    // Push out along the axis of the smaller penetration; an axis with none is never chosen.
    if new.x == pos.x {
        vel.y = 0.0;
        pos.y = new.y;
    } else if new.y == pos.y || (pos.x - new.x).abs() < (pos.y - new.y).abs() {
        vel.x = 0.0;
        pos.x = new.x;
    } else {
        vel.y = 0.0;
        pos.y = new.y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_level_has_the_specified_geometry() {
        assert_eq!(PLATFORMS.map(|p| p.pos.x), [0.0, 475.0, 985.0]);
        assert_eq!(RIGHT_BOUND, 1035.0);
        assert_eq!(PLATFORMS[0].patrol_right(), 230.0);
        assert_eq!(PLATFORMS[1].patrol_right(), 730.0);
    }

    #[test]
    fn standing_needs_the_exact_top_and_horizontal_overlap() {
        assert!(on_platform(Vec2::new(0.0, 40.0), &PLATFORMS[0]));
        assert!(on_platform(Vec2::new(-20.0, 40.0), &PLATFORMS[0]));
        assert!(on_platform(Vec2::new(250.0, 40.0), &PLATFORMS[0]));
        assert!(!on_platform(Vec2::new(250.5, 40.0), &PLATFORMS[0]));
        assert!(!on_platform(Vec2::new(10.0, 40.000001), &PLATFORMS[0]));
        assert!(!on_platforms(Vec2::new(300.0, 40.0)), "over gap 1");
    }

    #[test]
    fn a_landing_player_is_put_back_on_top() {
        let (mut pos, mut vel) = (Vec2::new(100.0, 38.0), Vec2::new(50.0, -10.0));
        assert!(colliding(pos, PLATFORMS[0].pos, PLATFORMS[0].size));
        decollide(&mut pos, &mut vel, &PLATFORMS[0]);
        assert_eq!((pos, vel), (Vec2::new(100.0, 40.0), Vec2::new(50.0, 0.0)));
    }

    #[test]
    fn a_player_hitting_a_side_wall_is_pushed_sideways() {
        let (mut pos, mut vel) = (Vec2::new(470.0, 20.0), Vec2::new(50.0, -10.0));
        decollide(&mut pos, &mut vel, &PLATFORMS[1]);
        assert_eq!((pos, vel), (Vec2::new(455.0, 20.0), Vec2::new(0.0, -10.0)));
    }

    #[test]
    fn contact_is_possible_only_inside_the_bands() {
        assert_eq!(PLATFORM_BAND, (-30.0, 40.0));
        assert_eq!(ENEMY_BAND, (10.0, 70.0));
        for y in [-30.0, 40.0, 55.0, -100.0] {
            assert!(!within(PLATFORM_BAND, y));
            assert!(PLATFORMS.iter().all(|p| !colliding(Vec2::new(p.pos.x + 1.0, y), p.pos, p.size)), "y = {y}");
        }
        for y in [10.0, 70.0, 0.0] {
            assert!(!within(ENEMY_BAND, y) && !touches_enemy(Vec2::new(100.0, y), 100.0), "y = {y}");
        }
        assert!(within(ENEMY_BAND, 10.5) && touches_enemy(Vec2::new(100.0, 10.5), 100.0));
    }

    #[test]
    fn enemy_contact_needs_overlap_below_seventy() {
        assert!(touches_enemy(Vec2::new(100.0, 40.0), 110.0));
        assert!(!touches_enemy(Vec2::new(100.0, 70.0), 110.0), "hopping over at y = 70");
        assert!(!touches_enemy(Vec2::new(80.0, 40.0), 100.0), "side by side");
    }
}

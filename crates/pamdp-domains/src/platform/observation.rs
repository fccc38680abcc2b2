//! What the Platform agent observes (`docs/domains.md` §2.11).

use super::constants::{
    ENEMY_SPEED, GAP1, GAP2, MAX_DX, MAX_GAP, MAX_HEIGHT, MAX_PLATFORM_WIDTH, PLAYER_SIZE, TOTAL_WIDTH, WIDTH1, WIDTH2,
    WIDTH3,
};
use super::state::PlatformState;
use super::world::PLATFORMS;

/// The gym port's observation dimension.
pub const GYM_OBS_DIM: usize = 9;
/// The original's observation dimension.
pub const ORIGINAL_OBS_DIM: usize = 4;

/// The gym port's additive shift of the 9 raw features.
pub const OBS_SHIFT: [f64; GYM_OBS_DIM] = [PLAYER_SIZE.x, 0.0, 0.0, ENEMY_SPEED, 0.0, 0.0, 0.0, 0.0, 0.0];
/// The gym port's scale of the 9 raw features (after the shift), mapping them into [0, 1].
pub const OBS_SCALE: [f64; GYM_OBS_DIM] = [
    TOTAL_WIDTH + PLAYER_SIZE.x,
    MAX_DX,
    TOTAL_WIDTH,
    2.0 * ENEMY_SPEED,
    MAX_PLATFORM_WIDTH,
    MAX_PLATFORM_WIDTH,
    MAX_GAP,
    TOTAL_WIDTH,
    MAX_HEIGHT,
];

/// `[x, vx, enemy x, enemy dx]`, the enemy being enemy 2 once the player is past x = 475.
pub fn basic_features(state: &PlatformState) -> [f64; ORIGINAL_OBS_DIM] {
    let enemy = if state.pos.x > PLATFORMS[1].pos.x { state.enemies[1] } else { state.enemies[0] };
    [state.pos.x, state.vel.x, enemy.x, enemy.dx]
}

/// The unscaled platform features of the player's stretch of the level:
/// (this width, next width, next gap, this platform's x, height difference).
pub fn platform_features(x: f64) -> [f64; 5] {
    if x < PLATFORMS[1].pos.x {
        [WIDTH1, WIDTH2, GAP1, PLATFORMS[0].pos.x, 0.0]
    } else if x < PLATFORMS[2].pos.x {
        [WIDTH2, WIDTH3, GAP2, PLATFORMS[1].pos.x, 0.0]
    } else {
        [WIDTH3, 0.0, 0.0, PLATFORMS[2].pos.x, 0.0]
    }
}

/// The gym port's scaled 9-vector `([basic, platform] + SHIFT) / SCALE`, in [0, 1].
pub fn gym_observation(state: &PlatformState, out: &mut [f64; GYM_OBS_DIM]) {
    let basic = basic_features(state);
    let platform = platform_features(state.pos.x);
    for (i, v) in basic.iter().chain(&platform).enumerate() {
        out[i] = (v + OBS_SHIFT[i]) / OBS_SCALE[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_start_observation_is_scaled_into_the_unit_box() {
        let mut obs = [0.0; GYM_OBS_DIM];
        gym_observation(&PlatformState::initial(), &mut obs);
        let expected = [20.0 / 1055.0, 0.0, 230.0 / 1035.0, 0.0, 250.0 / 275.0, 1.0, 225.0 / 235.0, 0.0, 0.0];
        assert_eq!(obs, expected);
    }

    #[test]
    fn the_enemy_and_platform_switch_at_platform_two() {
        let mut state = PlatformState::initial();
        state.pos.x = 475.0;
        assert_eq!(basic_features(&state)[2], 230.0, "at x = 475 the enemy is still enemy 1");
        assert_eq!(platform_features(475.0)[3], 475.0, "but the platform is platform 2");
        state.pos.x = 475.5;
        assert_eq!(basic_features(&state)[2], 730.0);
        assert_eq!(platform_features(1000.0), [50.0, 0.0, 0.0, 985.0, 0.0]);
    }
}

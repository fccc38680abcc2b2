//! Goal's three extra observation features of the later agents' observation wrappers (MP-DQN's
//! `GoalObservationWrapper`, HyAR's Hard Goal).

use super::constants::{GOAL_HALF_WIDTH, GOAL_LINE_X, GOAL_WIDTH};

/// Goal's three extra observation features, computed in float64 from the raw 14-value state
/// `[px, py, pvx, pvy, p_orient, gx, gy, gvx, gvy, g_orient, bx, by, bvx, bvy]`.
///
/// * `[0, 1]` — the unit vector `(ball − keeper)/‖ball − keeper‖` ((0, 0) when they coincide,
///   where the reference divides by zero);
/// * `[2]` — where the keeper-to-ball line crosses the goal line `x = 20`: with
///   `m = (gy − by)/(gx − bx)` and `c = by − m·bx`, `clip(m·20 + c, −7.01, 14.02)` (the upper
///   bound is the full goal width, as the reference codes it); when `gx == bx`, −7.01 if
///   `gy < by`, else +7.01.
///
/// # Panics
/// If `raw` has fewer than 12 values (indices 5, 6, 10 and 11 are read).
pub fn goal_features(raw: &[f64]) -> [f64; 3] {
    let (gx, gy, bx, by) = (raw[5], raw[6], raw[10], raw[11]);
    let (dx, dy) = (bx - gx, by - gy);
    let norm = (dx * dx + dy * dy).sqrt();
    let projection = if gx == bx {
        if gy < by { -GOAL_HALF_WIDTH } else { GOAL_HALF_WIDTH }
    } else {
        let grad = (gy - by) / (gx - bx);
        let y_int = by - grad * bx;
        // As numpy's clip, a NaN passes through.
        (grad * GOAL_LINE_X + y_int).clamp(-GOAL_HALF_WIDTH, GOAL_WIDTH)
    };
    if norm == 0.0 {
        // The reference divides by zero here (NaN); a ball on the keeper has no direction.
        return [0.0, 0.0, projection];
    }
    [dx / norm, dy / norm, projection]
}

//! Fixtures shared by the integration tests and the benches.

/// The gym port's Goal start after `env.seed(3); env.reset()` (`docs/domains.md` §1.14).
pub const GOAL_SEED3_START: [f64; 14] = [
    0.0,
    -7.426420345716935,
    0.0,
    0.0,
    0.35554136604401804,
    14.5,
    -2.042265595072158,
    0.0,
    0.0,
    -2.7860512875457752,
    1.4999330844889456,
    -6.869463666923802,
    0.0,
    0.0,
];

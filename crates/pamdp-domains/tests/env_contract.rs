//! The environment contract (`pamdp_core::testing::check_env`) for every domain, variant and
//! noise source, with each variant's own parameter handling.

use pamdp_core::testing::{CheckOptions, ParamHandling, check_env, clip_to_space};
use pamdp_core::{LiveNoise, ParamAction, ParamActionSpace, ZeroNoise};
use pamdp_domains::Variant;
use pamdp_domains::goal::{GoalEnv, GoalParams, KICK_TO};
use pamdp_domains::platform::{PlatformEnv, PlatformParams, RUN};

/// The original Goal: kick-to unbounded; shoot clips `h` to the goal mouth.
fn goal_original(space: &ParamActionSpace, action: &ParamAction) -> Vec<f64> {
    if action.index == KICK_TO { action.params.clone() } else { clip_to_space(space, action) }
}

/// The original Platform: run uses `|p|`; hop and leap take `p` as given.
fn platform_original(_space: &ParamActionSpace, action: &ParamAction) -> Vec<f64> {
    if action.index == RUN { vec![action.params[0].abs()] } else { action.params.clone() }
}

fn handling(variant: Variant, gym: ParamHandling, original: ParamHandling) -> ParamHandling {
    match variant {
        Variant::GymPort => gym,
        Variant::Original => original,
    }
}

#[test]
fn goal_keeps_the_env_contract() {
    for variant in Variant::ALL {
        let params = GoalParams::for_variant(variant);
        let how = handling(variant, clip_to_space, goal_original);
        let options = CheckOptions { seeds: (0..32).collect(), ..CheckOptions::default() };
        let summary = check_env(|| GoalEnv::new(params, LiveNoise::new(11)), how, &options)
            .unwrap_or_else(|e| panic!("{variant}: {e}"));
        assert!(summary.steps >= 32 && summary.refused_actions > 0, "{summary:?}");
        let deterministic = CheckOptions { stochastic: false, ..CheckOptions::default() };
        check_env(|| GoalEnv::new(params, ZeroNoise), how, &deterministic)
            .unwrap_or_else(|e| panic!("{variant} zero: {e}"));
    }
}

#[test]
fn platform_keeps_the_env_contract() {
    for variant in Variant::ALL {
        let params = PlatformParams::for_variant(variant);
        let how = handling(variant, clip_to_space, platform_original);
        let summary = check_env(|| PlatformEnv::new(params, LiveNoise::new(5)), how, &CheckOptions::default())
            .unwrap_or_else(|e| panic!("{variant}: {e}"));
        assert!(summary.steps > 20 && summary.refused_actions > 0, "{summary:?}");
        let deterministic = CheckOptions { stochastic: false, ..CheckOptions::default() };
        check_env(|| PlatformEnv::new(params, ZeroNoise), how, &deterministic)
            .unwrap_or_else(|e| panic!("{variant} zero: {e}"));
    }
}

#[test]
fn the_checker_catches_a_wrong_parameter_handling() {
    // The gym port clips; claiming it does not must be caught.
    let params = PlatformParams::default();
    let err = check_env(|| PlatformEnv::new(params, LiveNoise::new(1)), platform_original, &CheckOptions::default())
        .unwrap_err();
    assert!(err.to_string().contains("executed"), "{err}");
}

//! The environment contract (`pamdp_core::testing::check_env`) for every domain, variant and
//! noise source, with each variant's own parameter handling.

use pamdp_core::testing::{CheckOptions, ParamHandling, check_env, clip_to_space};
use pamdp_core::{LiveNoise, ParamAction, ParamActionSpace, ZeroNoise};
use pamdp_domains::Variant;
use pamdp_domains::catch_point::CatchPoint;
use pamdp_domains::goal::{GoalEnv, GoalParams, KICK_TO, goal_action_space};
use pamdp_domains::hard_goal::HardGoalEnv;
use pamdp_domains::hard_move::HardMove;
use pamdp_domains::moving::{Kinematics, MovingEnv};
use pamdp_domains::particle::ParticleEnv;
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

/// Parameters executed as given (the particle tasks clip nothing).
fn as_given(_space: &ParamActionSpace, action: &ParamAction) -> Vec<f64> {
    action.params.clone()
}

/// Hard Goal executes Goal's parameters: its own scaled into Goal's, then clipped by Goal.
fn hard_goal_executed(_space: &ParamActionSpace, action: &ParamAction) -> Vec<f64> {
    let mut goal_action = ParamAction::default();
    HardGoalEnv::<ZeroNoise>::goal_action(action, &mut goal_action);
    clip_to_space(&goal_action_space(), &goal_action)
}

#[test]
fn the_hybrid_domains_keep_the_env_contract() {
    let stochastic = CheckOptions { seeds: (0..16).collect(), ..CheckOptions::default() };
    for kinematics in [Kinematics::Moving, Kinematics::Sliding] {
        let summary = check_env(|| MovingEnv::new(kinematics, LiveNoise::new(3)), clip_to_space, &stochastic)
            .unwrap_or_else(|e| panic!("{kinematics:?}: {e}"));
        assert!(summary.steps > 16 && summary.refused_actions > 0, "{summary:?}");
    }
    let summary = check_env(|| ParticleEnv::new(CatchPoint::new(), LiveNoise::new(4)), as_given, &stochastic)
        .unwrap_or_else(|e| panic!("catch point: {e}"));
    assert!(summary.steps > 16 && summary.refused_actions > 0, "{summary:?}");
    for n in [4, 6, 8, 10] {
        let make = || ParticleEnv::new(HardMove::new(n).expect("a valid n"), LiveNoise::new(5));
        let summary = check_env(make, as_given, &stochastic).unwrap_or_else(|e| panic!("hard move {n}: {e}"));
        assert!(summary.steps > 16 && summary.refused_actions > 0, "{summary:?}");
    }
    let summary = check_env(|| HardGoalEnv::new(LiveNoise::new(6)), hard_goal_executed, &stochastic)
        .unwrap_or_else(|e| panic!("hard goal: {e}"));
    assert!(summary.steps > 16 && summary.refused_actions > 0, "{summary:?}");
    let deterministic = CheckOptions { stochastic: false, ..CheckOptions::default() };
    check_env(|| HardGoalEnv::new(ZeroNoise), hard_goal_executed, &deterministic)
        .unwrap_or_else(|e| panic!("hard goal zero: {e}"));
}

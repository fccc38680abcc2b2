//! The worked examples of `docs/domains.md` (§1.14, §2.12) and the time limits (§1.12, §2.10),
//! checked by hand-computed values or those the document gives.

use pamdp_core::{Env, EnvError, ParamAction, ZeroNoise};
use pamdp_domains::Variant;
use pamdp_domains::goal::constants::{KICKABLE, MAX_TIME};
use pamdp_domains::goal::{GoalEnv, GoalOutcome, GoalParams, GoalState, KickTarget};
use pamdp_domains::platform::{HOP, PlatformEnv, PlatformOutcome, PlatformParams, PlatformState, RUN};

mod common;

use common::GOAL_SEED3_START as SEED3_START;

fn goal_zero(params: GoalParams, raw: &[f64], time: u32) -> GoalEnv<ZeroNoise> {
    let mut env = GoalEnv::new(params, ZeroNoise);
    env.reset_to(GoalState::from_raw(raw, time).unwrap()).unwrap();
    env
}

#[test]
fn goal_kick_to_8_runs_123_frames_whatever_y_is() {
    for y in [-15.0, 0.0, 3.7, 15.0] {
        let mut env = goal_zero(GoalParams::default(), &SEED3_START, 0);
        let step = env.step(&ParamAction::new(0, [8.0, y])).unwrap();
        assert_eq!(step.frames, 123, "y = {y}");
        let reward = step.reward;
        // The keeper reaches the ball in that 123rd frame.
        assert_eq!(env.goal_outcome(), Some(GoalOutcome::Caught));
        let s = env.goal_state();
        assert!((s.ball.pos.x - 9.495971982909003).abs() < 1e-9, "{:?}", s.ball.pos);
        assert!((s.ball.pos.y - 8.549318476542592).abs() < 1e-9);
        assert!((s.player.pos.x - 6.9517870715335635).abs() < 1e-9, "{:?}", s.player.pos);
        assert!((s.player.pos.y - 2.0719284578987205).abs() < 1e-9);
        let distance = (s.ball.pos - pamdp_domains::Vec2::new(20.0, 7.01)).norm();
        assert_eq!(reward, -distance, "minus the distance to the near post");
    }
}

#[test]
fn goal_corrected_kick_to_uses_y() {
    let params = GoalParams { kick_target: KickTarget::Point, ..GoalParams::default() };
    let mut a = goal_zero(params, &SEED3_START, 0);
    let mut b = goal_zero(params, &SEED3_START, 0);
    a.step(&ParamAction::new(0, [8.0, -10.0])).unwrap();
    b.step(&ParamAction::new(0, [8.0, 10.0])).unwrap();
    assert!(a.goal_state().ball.pos.y < 0.0 && b.goal_state().ball.pos.y > 0.0);
}

#[test]
fn goal_shoot_left_and_right_are_the_same_action() {
    let mut left = goal_zero(GoalParams::default(), &SEED3_START, 0);
    let mut right = goal_zero(GoalParams::default(), &SEED3_START, 0);
    let l = left.step(&ParamAction::new(1, [2.5])).unwrap().reward;
    let r = right.step(&ParamAction::new(2, [2.5])).unwrap().reward;
    assert_eq!(l, r);
    assert_eq!(left.state(), right.state());
}

#[test]
fn goal_reset_puts_the_ball_at_the_players_feet() {
    for (variant, offset) in [(Variant::GymPort, KICKABLE - 1e-12), (Variant::Original, KICKABLE)] {
        let mut env = GoalEnv::from_seed(GoalParams::for_variant(variant), 9);
        for _ in 0..50 {
            env.reset(None);
            let s = *env.goal_state();
            assert!(((s.player.pos - s.ball.pos).norm() - offset).abs() < 1e-14);
            assert_eq!(s.player.pos.x, 0.0);
            assert!((-15.0..15.0).contains(&s.player.pos.y));
            assert_eq!(s.keeper.pos.x, 14.5);
            assert_eq!([s.player.vel, s.keeper.vel, s.ball.vel], [Default::default(); 3]);
            assert_eq!(s.time, 0);
        }
    }
}

#[test]
fn goal_100th_call_is_a_timeout_that_simulates_nothing() {
    let mut env = goal_zero(GoalParams::default(), &SEED3_START, MAX_TIME - 1);
    let before = env.state().to_vec();
    let step = env.step(&ParamAction::new(0, [8.0, 0.0])).unwrap();
    assert_eq!((step.frames, step.terminated, step.truncated), (0, true, false));
    assert_eq!(step.reward, -(20.0 - SEED3_START[10]), "minus the ball's distance to the goal");
    assert_eq!(env.state(), &before[..]);
    assert_eq!(env.goal_outcome(), Some(GoalOutcome::Timeout));
    assert!(matches!(env.step(&ParamAction::new(1, [0.0])), Err(EnvError::NeedsReset)));
}

#[test]
fn goal_a_shot_runs_until_the_episode_ends() {
    let mut env = goal_zero(GoalParams::default(), &SEED3_START, 0);
    let step = env.step(&ParamAction::new(1, [6.0])).unwrap();
    assert!(step.terminated && step.frames > 1);
    assert!(env.goal_outcome().is_some());
}

fn platform_zero(variant: Variant) -> PlatformEnv<ZeroNoise> {
    let mut env = PlatformEnv::new(PlatformParams::for_variant(variant), ZeroNoise);
    env.reset(None);
    env
}

#[test]
fn platform_run_30_from_the_start() {
    let mut env = platform_zero(Variant::GymPort);
    let step = env.step(&ParamAction::new(RUN, [30.0])).unwrap();
    assert_eq!(step.frames, 20);
    assert_eq!(step.reward, 0.06520289855072464);
    let s = env.platform_state();
    assert!((s.pos.x - 67.485).abs() < 1e-9, "{}", s.pos.x);
    assert!((s.vel.x - 69.3).abs() < 1e-9);
    assert!((s.enemies[0].x - 201.5).abs() < 1e-9, "one bounce frame, then 19 at -1.5");
}

#[test]
fn platform_hop_300_from_the_start() {
    let mut env = platform_zero(Variant::GymPort);
    let step = env.step(&ParamAction::new(HOP, [300.0])).unwrap();
    assert_eq!(step.frames, 144);
    assert_eq!(step.reward, 0.11083816967530284);
    let s = env.platform_state();
    assert_eq!(s.pos.x, 114.71750561393844);
    assert_eq!((s.pos.y, s.vel.x), (40.0, 0.0), "landed on platform 1, stopped");
    assert!((s.enemies[0].x - 15.5).abs() < 1e-9, "the enemy passed underneath");
}

#[test]
fn platform_original_observes_the_raw_four_vector() {
    let mut env = platform_zero(Variant::Original);
    assert_eq!(env.observation(), &[0.0, 0.0, 230.0, -30.0]);
    let step = env.step(&ParamAction::new(RUN, [-30.0])).unwrap();
    assert_eq!(step.executed, &[30.0], "the original runs with |p|");
    assert_eq!(step.reward, 0.06520289855072464);
}

#[test]
fn platform_truncates_at_the_step_limit() {
    let on_platform3 = [990.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0];
    let mut env = PlatformEnv::new(PlatformParams::default(), ZeroNoise);
    env.reset_to(PlatformState::from_raw(&on_platform3).unwrap()).unwrap();
    for t in 1..=200 {
        let step = env.step(&ParamAction::new(RUN, [0.0])).unwrap();
        assert!(!step.terminated);
        assert_eq!(step.truncated, t == 200, "step {t}");
    }
    assert_eq!(env.platform_outcome(), Some(PlatformOutcome::Timeout));
    assert!(matches!(env.step(&ParamAction::new(RUN, [0.0])), Err(EnvError::NeedsReset)));

    let unlimited = PlatformParams { max_steps: None, ..PlatformParams::default() };
    let mut env = PlatformEnv::new(unlimited, ZeroNoise);
    env.reset_to(PlatformState::from_raw(&on_platform3).unwrap()).unwrap();
    for _ in 0..300 {
        assert!(!env.step(&ParamAction::new(RUN, [0.0])).unwrap().done());
    }
}

#[test]
fn platform_walking_off_an_edge_falls_at_once() {
    let at_edge = [249.0, 40.0, 0.0, 0.0, 100.0, -30.0, 730.0, -30.0];
    let mut env = PlatformEnv::new(PlatformParams::default(), ZeroNoise);
    env.reset_to(PlatformState::from_raw(&at_edge).unwrap()).unwrap();
    let step = env.step(&ParamAction::new(RUN, [30.0])).unwrap();
    assert!(step.terminated && step.frames < 20);
    assert_eq!(env.platform_outcome(), Some(PlatformOutcome::Gap1));
}

#[test]
fn platform_reaching_the_end_returns_the_rest_of_the_distance() {
    let near_end = [1030.0, 40.0, 50.0, 0.0, 100.0, -30.0, 600.0, -30.0];
    let mut env = PlatformEnv::new(PlatformParams::default(), ZeroNoise);
    env.reset_to(PlatformState::from_raw(&near_end).unwrap()).unwrap();
    let step = env.step(&ParamAction::new(RUN, [30.0])).unwrap();
    assert!(step.terminated);
    assert_eq!(step.reward, (1035.0 - 1030.0) / 1035.0);
    assert_eq!(env.outcome().map(|o| (o.label, o.success)), Some(("goal", true)));
}

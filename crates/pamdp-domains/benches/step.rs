//! One decision (`Env::step`) of each domain from fixed states and a fixed noise seed, and
//! whole uniform-random episodes.
//!
//! Run with `cargo bench -p pamdp-domains`; the step benches report frames per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pamdp_core::{Env, LiveNoise, ParamAction, UniformPolicy, rollout};
use pamdp_domains::goal::{GoalEnv, GoalParams, GoalState};
use pamdp_domains::platform::{HOP, PlatformEnv, PlatformParams, PlatformState, RUN};
use pamdp_domains::{Domain, Variant, make_env};

/// The gym port's start after `env.seed(3); env.reset()` (`domains.md` §1.14).
const GOAL_START: [f64; 14] = [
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

fn goal_step(c: &mut Criterion) {
    let start = GoalState::from_raw(&GOAL_START, 0).unwrap();
    let mut env = GoalEnv::new(GoalParams::default(), LiveNoise::new(0));
    let mut group = c.benchmark_group("goal/step");
    for (name, action) in [("kick-to(8)", ParamAction::new(0, [8.0, 0.0])), ("shoot(3)", ParamAction::new(1, [3.0]))] {
        env.reset(Some(7));
        env.reset(Some(7));
        env.reset_to(start).unwrap();
        let frames = env.step(&action).unwrap().frames;
        group.throughput(Throughput::Elements(u64::from(frames)));
        group.bench_function(format!("{name}, {frames} frames"), |b| {
            b.iter(|| {
                env.reset(Some(7));
                env.reset_to(start).unwrap();
                black_box(env.step(black_box(&action)).unwrap().reward)
            })
        });
    }
    group.finish();
}

fn platform_step(c: &mut Criterion) {
    let start = PlatformState::initial();
    let mut env = PlatformEnv::new(PlatformParams::default(), LiveNoise::new(0));
    let mut group = c.benchmark_group("platform/step");
    for (name, action) in [("run(30)", ParamAction::new(RUN, [30.0])), ("hop(300)", ParamAction::new(HOP, [300.0]))] {
        env.reset_to(start).unwrap();
        let frames = env.step(&action).unwrap().frames;
        group.throughput(Throughput::Elements(u64::from(frames)));
        group.bench_function(format!("{name}, {frames} frames"), |b| {
            b.iter(|| {
                env.reset(Some(7));
                env.reset_to(start).unwrap();
                black_box(env.step(black_box(&action)).unwrap().reward)
            })
        });
    }
    group.finish();
}

fn random_episode(c: &mut Criterion) {
    let mut group = c.benchmark_group("random-episode");
    for domain in Domain::ALL {
        let mut env = make_env(domain, Variant::GymPort, 1);
        let mut policy = UniformPolicy::new(env.action_space().clone(), 2);
        let mut action = ParamAction::default();
        group.bench_function(domain.as_str(), |b| {
            b.iter(|| black_box(rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a)).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, goal_step, platform_step, random_episode);
criterion_main!(benches);

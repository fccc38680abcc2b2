//! One decision (`Env::step`) of each domain from a fixed state and a fixed noise seed, and
//! whole uniform-random episodes.
//!
//! Run with `cargo bench -p pamdp-domains`; the step benches report frames per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pamdp_core::{Env, LiveNoise, Noise, ParamAction, UniformPolicy, rollout};
use pamdp_domains::goal::{GoalEnv, GoalParams, GoalState};
use pamdp_domains::platform::{HOP, PlatformEnv, PlatformParams, PlatformState, RUN};
use pamdp_domains::{Domain, EnvSpec, Variant};
use rand::RngExt;

#[path = "../tests/common/mod.rs"]
mod common;

/// Benchmarks each `(name, action)` as one decision taken from the state `start` sets, with
/// the noise reseeded first so every iteration simulates the same frames.
fn bench_decisions<E: Env>(
    c: &mut Criterion,
    group: &str,
    env: &mut E,
    start: impl Fn(&mut E),
    actions: &[(&str, ParamAction)],
) {
    let mut group = c.benchmark_group(group);
    for (name, action) in actions {
        let mut decide = || {
            env.reset(Some(7));
            start(env);
            env.step(black_box(action)).unwrap().frames
        };
        let frames = decide();
        group.throughput(Throughput::Elements(u64::from(frames)));
        group.bench_function(format!("{name}, {frames} frames"), |b| b.iter(&mut decide));
    }
    group.finish();
}

fn goal_step(c: &mut Criterion) {
    let start = GoalState::from_raw(&common::GOAL_SEED3_START, 0).unwrap();
    let mut env = GoalEnv::new(GoalParams::default(), LiveNoise::new(0));
    let actions = [("kick-to(8)", ParamAction::new(0, [8.0, 0.0])), ("shoot(3)", ParamAction::new(1, [3.0]))];
    bench_decisions(
        c,
        "goal/step",
        &mut env,
        |env| {
            env.reset_to(start).unwrap();
        },
        &actions,
    );
}

fn platform_step(c: &mut Criterion) {
    let mut env = PlatformEnv::new(PlatformParams::default(), LiveNoise::new(0));
    let actions = [("run(30)", ParamAction::new(RUN, [30.0])), ("hop(300)", ParamAction::new(HOP, [300.0]))];
    bench_decisions(
        c,
        "platform/step",
        &mut env,
        |env| {
            env.reset_to(PlatformState::initial()).unwrap();
        },
        &actions,
    );
}

fn random_episode(c: &mut Criterion) {
    let mut group = c.benchmark_group("random-episode");
    for domain in Domain::PAPER {
        let mut env = EnvSpec::new(domain, Variant::GymPort).live(1);
        let mut policy = UniformPolicy::new(env.action_space().clone(), 2);
        let mut action = ParamAction::default();
        group.bench_function(domain.as_str(), |b| {
            b.iter(|| black_box(rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a)).unwrap()))
        });
    }
    group.finish();
}

/// One uniform-random decision of every domain (a reset when the episode has ended), as the
/// references' step rates are measured: decisions per second, resets included.
fn random_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("random-step");
    group.throughput(Throughput::Elements(1));
    for domain in Domain::ALL {
        let mut env = EnvSpec::new(domain, Variant::default()).live(1);
        let mut policy = UniformPolicy::new(env.action_space().clone(), 2);
        let mut action = ParamAction::new(0, Vec::with_capacity(env.action_space().max_param_dim()));
        let mut obs = env.reset(None).to_vec();
        group.bench_function(domain.as_str(), |b| {
            b.iter(|| {
                policy.act(&obs, &mut action);
                let step = env.step(black_box(&action)).unwrap();
                let done = step.done();
                obs.copy_from_slice(step.obs);
                if done {
                    obs.copy_from_slice(env.reset(None));
                }
            })
        });
    }
    group.finish();
}

/// [`LiveNoise`] as it would be with `rand_distr`'s normal sampler called directly: the
/// benchmark that justifies `pamdp_core::normal`, whose inline draw gives the same numbers.
struct RandDistrNoise(pamdp_core::seed::Rng);

impl Noise for RandDistrNoise {
    fn unit_uniform(&mut self) -> f64 {
        self.0.random()
    }
    fn std_normal(&mut self) -> f64 {
        self.0.sample(rand_distr::StandardNormal)
    }
    fn reseed(&mut self, seed: u64) {
        self.0 = pamdp_core::seed::rng_from_seed(seed);
    }
}

/// Puts a Platform environment at the level's initial state.
fn platform_start<N: Noise>(env: &mut PlatformEnv<N>) {
    env.reset_to(PlatformState::initial()).unwrap();
}

/// Platform's hop(300) with the project's inline normal draw and with `rand_distr`'s, side by
/// side (two draws a frame; the same frames and values either way).
fn platform_normal_draws(c: &mut Criterion) {
    let action = [("hop(300)", ParamAction::new(HOP, [300.0]))];
    let mut inline = PlatformEnv::new(PlatformParams::default(), LiveNoise::new(0));
    bench_decisions(c, "platform/normal-draws/inline", &mut inline, platform_start, &action);
    let mut called = PlatformEnv::new(PlatformParams::default(), RandDistrNoise(pamdp_core::seed::rng_from_seed(0)));
    bench_decisions(c, "platform/normal-draws/rand_distr", &mut called, platform_start, &action);
}

criterion_group!(benches, goal_step, platform_step, platform_normal_draws, random_episode, random_step);
criterion_main!(benches);

//! Rendering speed: `rgb_array` of one frame at the default size, and a 200-frame episode to
//! GIF, for both of the paper's domains; `rgb_array` of a mid-episode frame of Moving and of
//! Hard Move (4 actuators).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use pamdp_core::ParamAction;
use pamdp_domains::moving::ACCELERATE;
use pamdp_domains::{Domain, EnvSpec, Variant};
use pamdp_render::{FrameRenderer, RecordingEnv, Trajectory, record_episode, write_gif};

/// An episode of `domain` cut to its first 200 frames (repeated decisions, seed 7).
fn episode_of_200_frames(domain: Domain) -> Trajectory {
    let mut env = RecordingEnv::live(EnvSpec::new(domain, Variant::GymPort), 7);
    let mut t =
        Trajectory { frames: Vec::new(), ..record_episode(&mut env, Some(7), |_| Ok(first_action(domain))).unwrap() };
    while t.frame_count() < 200 {
        let more = record_episode(&mut env, None, |_| Ok(first_action(domain))).unwrap();
        t.decisions.extend(more.decisions);
        t.frames.extend(more.frames);
    }
    t.frames.truncate(200 * t.state_dim());
    t
}

/// The repeated decision of a paper domain: Goal's kick forward, Platform's run.
fn first_action(domain: Domain) -> ParamAction {
    if domain == Domain::Goal { ParamAction::new(0, vec![12.0, 0.0]) } else { ParamAction::new(0, vec![20.0]) }
}

/// The state of `spec` (one frame per decision) after ten decisions of `action`, seed 7, or
/// the last if the episode ends sooner.
fn mid_episode_state(spec: EnvSpec, action: &ParamAction) -> Vec<f64> {
    let mut env = RecordingEnv::live(spec, 7);
    let t = record_episode(&mut env, Some(7), |_| Ok(action.clone())).unwrap();
    t.frame((t.frame_count() - 1).min(10)).unwrap().to_vec()
}

/// `rgb_array` of a mid-episode state of each later domain measured here.
fn bench_later_domains(c: &mut Criterion) {
    let cases = [
        (EnvSpec::new(Domain::Moving, Variant::default()), ParamAction::new(ACCELERATE, vec![0.3])),
        (EnvSpec::new(Domain::HardMove, Variant::default()), ParamAction::new(3, vec![1.0])),
    ];
    for (spec, action) in cases {
        let domain = spec.domain;
        let state = mid_episode_state(spec, &action);
        let mut renderer = FrameRenderer::for_domain(domain);
        c.bench_function(&format!("{domain}/rgb_array"), |b| {
            b.iter(|| black_box(renderer.rgb_array(domain, black_box(&state)).unwrap()[0]))
        });
    }
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    for domain in Domain::PAPER {
        let t = episode_of_200_frames(domain);
        let mut renderer = FrameRenderer::for_domain(domain);
        let state = t.frame(100).unwrap().to_vec();
        c.bench_function(&format!("{domain}/rgb_array"), |b| {
            b.iter(|| black_box(renderer.rgb_array(domain, black_box(&state)).unwrap()[0]))
        });
        let path = dir.path().join(format!("{domain}.gif"));
        let size = renderer.size();
        c.bench_function(&format!("{domain}/gif_200_frames"), |b| b.iter(|| write_gif(&t, &path, size).unwrap()));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench, bench_later_domains
}
criterion_main!(benches);

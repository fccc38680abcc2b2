//! Drawing a frame allocates nothing of the frame's size: dhat's heap-usage testing watches
//! `FrameRenderer::rgb_array` on a mid-episode state of every domain at two frame sizes, after
//! the first frame (which draws and caches the background). What is left is plotters' own and
//! the same at every size: its drawing area keeps the backend behind a shared pointer (80
//! bytes), and each line is handed to it as a list of its two ends (16 bytes).
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread.

use pamdp_core::{ParamAction, UniformPolicy};
use pamdp_domains::{Domain, EnvSpec, Variant};
use pamdp_render::FrameRenderer;

/// Frames drawn per measurement.
const FRAMES: u64 = 50;
/// The most heap bytes one frame may allocate (all of them freed again): the drawing area and
/// a few dozen lines.
const MAX_BYTES_PER_FRAME: u64 = 512;

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// The raw state of `domain` after up to three uniform-random decisions (seeded).
fn mid_episode_state(domain: Domain) -> Vec<f64> {
    let mut env = EnvSpec::new(domain, Variant::default()).live(5);
    let mut policy = UniformPolicy::new(env.action_space().clone(), 5);
    let mut action = ParamAction::default();
    env.reset(Some(5));
    for _ in 0..3 {
        policy.act(env.observation(), &mut action);
        if env.step(&action).expect("a uniform action").done() {
            break;
        }
    }
    env.state().to_vec()
}

/// The heap blocks and bytes one frame of `state` allocates, on average, at `size`.
fn allocated_per_frame(domain: Domain, state: &[f64], (width, height): (u32, u32)) -> (u64, u64) {
    let mut renderer = FrameRenderer::new(width, height).expect("a valid size");
    renderer.rgb_array(domain, state).expect("a frame");
    let before = dhat::HeapStats::get();
    for _ in 0..FRAMES {
        renderer.rgb_array(domain, state).expect("a frame");
    }
    let after = dhat::HeapStats::get();
    ((after.total_blocks - before.total_blocks) / FRAMES, (after.total_bytes - before.total_bytes) / FRAMES)
}

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for domain in Domain::ALL {
        let state = mid_episode_state(domain);
        let small = allocated_per_frame(domain, &state, (200, 220));
        let large = allocated_per_frame(domain, &state, (800, 880));
        assert_eq!(small, large, "{domain}: blocks and bytes per frame at 200×220 and at 800×880");
        let (blocks, bytes) = small;
        assert!(bytes <= MAX_BYTES_PER_FRAME, "{domain}: {bytes} bytes in {blocks} blocks per frame");
    }
    eprintln!("frame_allocations: every domain's frames allocate at most {MAX_BYTES_PER_FRAME} bytes, at any size");
}

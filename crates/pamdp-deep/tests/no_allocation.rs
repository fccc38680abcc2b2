//! Training allocates nothing once it runs: dhat counts heap allocations while every deep agent
//! trains on every domain (the later domains' presets test-sized), past the warm-up, with one update per step.
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread.

use std::ops::ControlFlow;

use pamdp_core::Learner;
use pamdp_deep::learner::DeepLearner;
use pamdp_deep::preset::{Common, DeepAlgorithm, DeepPreset, NAMES, builtin};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for name in NAMES {
        let preset = test_sized(builtin(name).unwrap());
        let warm_up = if name.starts_with("platform") { 250 } else { 100 };
        // Hard Goal's random episodes are one shot long.
        let measured = if name.starts_with("hard-goal") { 200 } else { 30 };
        let mut learner = DeepLearner::new(preset.clone(), 4).unwrap();
        let mut env = preset.env.live(3);
        let mut steps = 0u64;
        learner.train(env.as_mut(), warm_up, &mut |_, _| ControlFlow::Continue(())).unwrap();
        let before = dhat::HeapStats::get().total_blocks;
        learner
            .train(env.as_mut(), warm_up + measured, &mut |r, _| {
                steps += u64::from(r.decisions);
                ControlFlow::Continue(())
            })
            .unwrap();
        let blocks = dhat::HeapStats::get().total_blocks - before;
        assert!(steps > 30, "{name}");
        assert_eq!(blocks, 0, "{name}: {blocks} allocations in {steps} steps with updates");
    }
}

/// `preset`, test-sized where it is one of the later domains' (HyAR's 256 × 256 networks cost
/// milliseconds an update): one hidden layer of 32 and batches of 32. The code that runs, and so
/// what it allocates, does not depend on the sizes.
fn test_sized(mut preset: DeepPreset) -> DeepPreset {
    if preset.env.domain.has_variants() {
        return preset;
    }
    let common: &mut Common = match &mut preset.algorithm {
        DeepAlgorithm::Pdqn(p) | DeepAlgorithm::Mpdqn(p) | DeepAlgorithm::Spdqn(p) => &mut p.common,
        DeepAlgorithm::Paddpg(p) => &mut p.common,
    };
    common.layers = vec![32];
    common.batch_size = 32;
    common.initial_memory_threshold = 32;
    preset
}

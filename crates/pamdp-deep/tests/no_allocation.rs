//! Training allocates nothing once it runs: dhat counts heap allocations while every deep agent
//! trains on both domains, past the warm-up, with one update per step.
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread.

use std::ops::ControlFlow;

use pamdp_core::Learner;
use pamdp_deep::learner::DeepLearner;
use pamdp_deep::preset::{NAMES, builtin};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for name in NAMES {
        let preset = builtin(name).unwrap();
        let warm_up = if name.starts_with("platform") { 250 } else { 100 };
        let mut learner = DeepLearner::new(preset.clone(), 4).unwrap();
        let mut env = preset.env.live(3);
        let mut steps = 0u64;
        learner.train(env.as_mut(), warm_up, &mut |_, _| ControlFlow::Continue(())).unwrap();
        let before = dhat::HeapStats::get().total_blocks;
        learner
            .train(env.as_mut(), warm_up + 30, &mut |r, _| {
                steps += u64::from(r.decisions);
                ControlFlow::Continue(())
            })
            .unwrap();
        let blocks = dhat::HeapStats::get().total_blocks - before;
        assert!(steps > 30, "{name}");
        assert_eq!(blocks, 0, "{name}: {blocks} allocations in {steps} steps with updates");
    }
}

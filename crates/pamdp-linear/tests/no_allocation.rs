//! Training allocates nothing per step: dhat counts heap allocations while Sarsa(λ) episodes
//! and eNAC rollouts run. The only allocations are each eNAC update's SVD workspace (a handful
//! per 50 rollouts, never per decision).
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread, and nothing else can allocate
//! between the two readings.

use std::ops::ControlFlow;

use pamdp_core::Learner;
use pamdp_linear::{Algorithm, LinearLearner, Phase, presets};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated while training `name` for `episodes` episodes, and the eNAC updates run.
fn allocations(name: &str, episodes: u64) -> (u64, u64) {
    let preset = presets::by_name(name).unwrap();
    let rollouts = match &preset.algorithm {
        Algorithm::QPamdp(p) => p.enac.rollouts as u64,
        Algorithm::DirectEnac(p) => p.enac.rollouts as u64,
        Algorithm::FixedSarsa(_) => u64::MAX,
    };
    let mut learner = LinearLearner::new(preset.clone(), 4).unwrap();
    let mut env = preset.env.live(3);
    let mut enac_episodes = 0;
    let before = dhat::HeapStats::get().total_blocks;
    learner
        .train(env.as_mut(), episodes, &mut |r, _| {
            enac_episodes += u64::from(r.phase == Phase::Enac.as_str());
            ControlFlow::Continue(())
        })
        .unwrap();
    (dhat::HeapStats::get().total_blocks - before, enac_episodes / rollouts.max(1))
}

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for name in ["goal-fixed-sarsa-orig", "platform-fixed-sarsa-orig"] {
        let (blocks, _) = allocations(name, 1000);
        assert_eq!(blocks, 0, "{name}: {blocks} allocations in 1000 Sarsa episodes");
    }
    for (name, episodes) in
        [("goal-qpamdp1-orig", 2500), ("platform-qpamdp-mpdqn", 10_500), ("goal-direct-enac-orig", 500)]
    {
        let (blocks, updates) = allocations(name, episodes);
        assert!(updates > 0, "{name}");
        assert!(blocks <= 32 * updates, "{name}: {blocks} allocations for {updates} eNAC updates");
        eprintln!("{name}: {blocks} allocations for {updates} eNAC updates in {episodes} episodes");
    }
}

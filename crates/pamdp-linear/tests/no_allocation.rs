//! Training allocates nothing per step: dhat counts heap allocations while Sarsa(λ) episodes
//! and eNAC rollouts run. The only allocations are each eNAC update's SVD workspace (a handful
//! per 50 rollouts, never per decision).
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread, and nothing else can allocate
//! between the two readings.

use pamdp_core::seed::rng_from_seed;
use pamdp_linear::{Algorithm, Trainer, presets};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated while training `name` for `episodes` episodes, and the eNAC updates run.
fn allocations(name: &str, episodes: u64) -> (u64, u64) {
    let preset = presets::by_name(name).unwrap();
    let rollouts = match &preset.algorithm {
        Algorithm::Qpamdp(p) => p.enac.rollouts as u64,
        Algorithm::DirectEnac(p) => p.enac.rollouts as u64,
        Algorithm::FixedSarsa(_) => u64::MAX,
    };
    let mut trainer = Trainer::new(preset.clone()).unwrap();
    let mut env = preset.env.build(3);
    let mut rng = rng_from_seed(4);
    let mut enac_episodes = 0;
    let before = dhat::HeapStats::get().total_blocks;
    trainer
        .train(env.as_mut(), episodes, &mut rng, &mut |r, _| {
            enac_episodes += u64::from(r.phase == pamdp_linear::Phase::Enac)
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
    for (name, episodes) in [("goal-qpamdp1-orig", 2500), ("platform-qpamdp-mpdqn", 10_500), ("goal-enac-orig", 500)] {
        let (blocks, updates) = allocations(name, episodes);
        assert!(updates > 0, "{name}");
        assert!(blocks <= 32 * updates, "{name}: {blocks} allocations for {updates} eNAC updates");
        eprintln!("{name}: {blocks} allocations for {updates} eNAC updates in {episodes} episodes");
    }
}

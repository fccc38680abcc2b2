//! Stepping allocates nothing: dhat's heap-usage testing watches thousands of decisions of
//! every domain and variant under a uniform-random policy, resets included.
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread, and nothing else can allocate
//! between the two readings.

use pamdp_core::{ParamAction, UniformPolicy, rollout};
use pamdp_domains::{Domain, EnvSpec, Variant};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for domain in Domain::ALL {
        for variant in Variant::ALL {
            let mut env = EnvSpec::new(domain, variant).live(4);
            let mut policy = UniformPolicy::new(env.action_space().clone(), 5);
            // The reused action buffer is sized once, for the largest parameter vector.
            let mut action = ParamAction::new(0, Vec::with_capacity(env.action_space().max_param_dim()));
            let before = dhat::HeapStats::get().total_blocks;
            let mut decisions = 0;
            for _ in 0..2000 {
                let stats = rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a)).unwrap();
                decisions += stats.decisions;
            }
            let allocations = dhat::HeapStats::get().total_blocks - before;
            assert_eq!(allocations, 0, "{domain} {variant}: {allocations} allocations in {decisions} decisions");
        }
    }
    eprintln!("no_allocation: every domain and variant stepped without allocating");
}

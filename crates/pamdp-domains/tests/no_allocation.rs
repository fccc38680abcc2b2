//! Stepping allocates nothing: dhat's heap-usage testing watches thousands of decisions of
//! every domain and variant under a uniform-random policy, resets included.
//!
//! dhat counts every thread's allocations, so this test runs without libtest's harness
//! (`harness = false`): its `main` is the process's only thread, and nothing else can allocate
//! between the two readings.

use pamdp_core::{Env, LiveNoise, ParamAction, UniformPolicy, rollout};
use pamdp_domains::catch_point::CatchPoint;
use pamdp_domains::hard_goal::HardGoalEnv;
use pamdp_domains::hard_move::HardMove;
use pamdp_domains::moving::{Kinematics, MovingEnv};
use pamdp_domains::particle::ParticleEnv;
use pamdp_domains::{Domain, EnvSpec, Variant};

/// 2000 uniform-random episodes of `env`: the heap blocks allocated, and the decisions taken.
fn allocations_in_episodes(env: &mut dyn Env) -> (u64, u64) {
    let mut policy = UniformPolicy::new(env.action_space().clone(), 5);
    // The reused action buffer is sized once, for the largest parameter vector.
    let mut action = ParamAction::new(0, Vec::with_capacity(env.action_space().max_param_dim()));
    let before = dhat::HeapStats::get().total_blocks;
    let mut decisions = 0u64;
    for _ in 0..2000 {
        let stats = rollout(env, None, &mut action, |obs, a| policy.act(obs, a)).unwrap();
        decisions += u64::from(stats.decisions);
    }
    (dhat::HeapStats::get().total_blocks - before, decisions)
}

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn main() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for domain in Domain::PAPER {
        for variant in Variant::ALL {
            let mut env = EnvSpec::new(domain, variant).live(4);
            let (allocations, decisions) = allocations_in_episodes(env.as_mut());
            assert_eq!(allocations, 0, "{domain} {variant}: {allocations} allocations in {decisions} decisions");
        }
    }
    let mut hybrid: Vec<Box<dyn Env>> = vec![
        Box::new(MovingEnv::new(Kinematics::Moving, LiveNoise::new(4))),
        Box::new(MovingEnv::new(Kinematics::Sliding, LiveNoise::new(4))),
        Box::new(HardGoalEnv::new(LiveNoise::new(4))),
        Box::new(ParticleEnv::new(CatchPoint::new(), LiveNoise::new(4))),
        Box::new(ParticleEnv::new(HardMove::new(8).unwrap(), LiveNoise::new(4))),
    ];
    for env in &mut hybrid {
        let (allocations, decisions) = allocations_in_episodes(env.as_mut());
        assert_eq!(allocations, 0, "{}: {allocations} allocations in {decisions} decisions", env.name());
    }
    eprintln!("no_allocation: every domain and variant stepped without allocating");
}

//! Property tests: arbitrary finite parameters — huge magnitudes included — never panic and
//! never produce a non-finite state, observation or reward; random policies always end an
//! episode within the step limit.

use pamdp_core::{ParamAction, UniformPolicy, rollout};
use pamdp_domains::{Domain, EnvSpec, Variant};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1000.0..1000.0,
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        Just(f64::MAX),
        Just(f64::MIN),
        Just(f64::MIN_POSITIVE),
    ]
}

fn decisions() -> impl Strategy<Value = Vec<(usize, f64, f64)>> {
    prop::collection::vec((0..3_usize, finite(), finite()), 1..12)
}

fn domain_variant() -> impl Strategy<Value = (Domain, Variant)> {
    (prop::sample::select(Domain::PAPER.to_vec()), prop::sample::select(Variant::ALL.to_vec()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn any_finite_parameters_keep_the_simulation_finite(
        (domain, variant) in domain_variant(),
        seed in any::<u64>(),
        plan in decisions(),
    ) {
        let mut env = EnvSpec::new(domain, variant).live(seed);
        env.reset(None);
        let mut action = ParamAction::default();
        for (index, p0, p1) in plan {
            let dim = env.action_space().params(index).unwrap().dim();
            action.set(index, &[p0, p1][..dim]);
            let step = env.step(&action).unwrap();
            prop_assert!(step.reward.is_finite(), "reward {}", step.reward);
            prop_assert!(step.executed.iter().all(|v| v.is_finite()));
            let done = step.done();
            prop_assert!(env.state().iter().all(|v| v.is_finite()), "state {:?}", env.state());
            prop_assert!(env.observation_space().contains(env.observation()), "obs {:?}", env.observation());
            if done {
                prop_assert!(env.outcome().is_some());
                env.reset(None);
            }
        }
    }

    #[test]
    fn random_policies_end_every_episode_within_the_step_limit(
        (domain, variant) in domain_variant(),
        seed in any::<u64>(),
    ) {
        let mut env = EnvSpec::new(domain, variant).live(seed);
        let limit = env.max_episode_steps().unwrap();
        let mut policy = UniformPolicy::new(env.action_space().clone(), seed ^ 1);
        let mut action = ParamAction::default();
        for _ in 0..5 {
            let stats = rollout(env.as_mut(), None, &mut action, |obs, a| policy.act(obs, a)).unwrap();
            prop_assert!(stats.decisions >= 1 && stats.decisions <= limit);
            prop_assert!(stats.ret.is_finite());
            prop_assert!(stats.outcome.is_some());
            if stats.truncated {
                prop_assert_eq!(stats.decisions, limit, "truncation happens only at the step limit");
            }
        }
    }
}

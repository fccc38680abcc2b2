//! The opt-in per-frame recorder of both domains: off by default, and when on it holds exactly
//! the frames of the last step, the last of them the state after the step.

use pamdp_core::{BoxSpace, ParamAction, UniformPolicy};
use pamdp_domains::{BoxedEnv, Domain, EnvSpec, Variant};

fn both_domains(variant: Variant, seed: u64) -> [BoxedEnv; 2] {
    [EnvSpec::new(Domain::Goal, variant).live(seed), EnvSpec::new(Domain::Platform, variant).live(seed)]
}

#[test]
fn recorded_frames_match_each_step() {
    for variant in Variant::ALL {
        for mut env in both_domains(variant, 11) {
            assert!(env.record_frames(true));
            let dim = env.state().len();
            let mut policy = UniformPolicy::new(env.action_space().clone(), 12);
            let mut action = ParamAction::default();
            let mut steps = 0;
            for _ in 0..20 {
                env.reset(None);
                assert!(env.recorded_frames().is_empty());
                loop {
                    policy.act(env.observation(), &mut action);
                    let step = env.step(&action).unwrap();
                    let (frames, done) = (step.frames as usize, step.done());
                    let recorded = env.recorded_frames();
                    assert_eq!(recorded.len(), frames * dim, "{} {variant}: frames of step {steps}", env.name());
                    if frames > 0 {
                        assert_eq!(&recorded[recorded.len() - dim..], env.state());
                    }
                    steps += 1;
                    if done {
                        break;
                    }
                }
            }
            assert!(steps > 20);
        }
    }
}

#[test]
fn recording_is_off_by_default_and_can_be_switched_off() {
    for mut env in both_domains(Variant::GymPort, 3) {
        env.reset(None);
        let dim = env.action_space().params(0).map_or(0, BoxSpace::dim);
        let action = ParamAction::new(0, [10.0, 0.0][..dim].to_vec());
        env.step(&action).unwrap();
        assert!(env.recorded_frames().is_empty());
        env.record_frames(true);
        env.record_frames(false);
        env.reset(None);
        env.step(&action).unwrap();
        assert!(env.recorded_frames().is_empty());
    }
}

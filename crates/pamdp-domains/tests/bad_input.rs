//! Every misuse gets a typed error that names the problem and leaves the environment as it
//! was: the twin that never saw the bad input continues identically.

use pamdp_core::{ActionError, Env, EnvError, NoiseError, ParamAction, ReplayNoise};
use pamdp_domains::goal::{GoalEnv, GoalParams, GoalState};
use pamdp_domains::platform::{PlatformEnv, PlatformParams, PlatformState};
use pamdp_domains::{BoxedEnv, Domain, EnvSpec, Variant};

/// Every domain and variant, each with a twin built from the same seed.
fn envs() -> Vec<(String, BoxedEnv, BoxedEnv)> {
    let mut all = Vec::new();
    for domain in Domain::PAPER {
        for variant in Variant::ALL {
            all.push((
                format!("{domain} {variant}"),
                EnvSpec::new(domain, variant).live(3),
                EnvSpec::new(domain, variant).live(3),
            ));
        }
    }
    all
}

#[test]
fn step_before_reset_needs_a_reset() {
    for (name, mut env, _) in envs() {
        let err = env.step(&ParamAction::new(0, [1.0, 1.0])).unwrap_err();
        assert_eq!(err, EnvError::NeedsReset, "{name}");
        assert!(err.to_string().contains("call reset"), "{name}: {err}");
    }
}

#[test]
fn malformed_actions_are_refused_without_effect() {
    for (name, mut env, mut twin) in envs() {
        env.reset(Some(1));
        twin.reset(Some(1));
        let dim = env.action_space().params(0).unwrap().dim();
        let good = vec![5.0; dim];
        let cases: Vec<(ParamAction, &str)> = vec![
            (
                ParamAction::new(3, good.clone()),
                "unknown action index 3: the action space has 3 actions (indices 0 to 2)",
            ),
            (ParamAction::new(0, vec![5.0; dim + 1]), "takes"),
            (ParamAction::new(0, Vec::new()), "but 0 were given"),
            (ParamAction::new(0, vec![f64::NAN; dim]), "is NaN: parameters must be finite"),
            (ParamAction::new(1, vec![f64::INFINITY]), "is inf: parameters must be finite"),
            (ParamAction::new(2, vec![f64::NEG_INFINITY]), "is -inf"),
        ];
        for (bad, message) in cases {
            let before = env.state().to_vec();
            let err = env.step(&bad).unwrap_err();
            assert!(matches!(err, EnvError::Action(_)), "{name}: {bad:?} gave {err:?}");
            assert!(err.to_string().contains(message), "{name}: '{err}' should say '{message}'");
            assert_eq!(env.state(), &before[..], "{name}: a refused action changed the state");
        }
        let action = ParamAction::new(0, good);
        let (a, b) = (env.step(&action).unwrap().reward, twin.step(&action).unwrap().reward);
        assert_eq!(a.to_bits(), b.to_bits(), "{name}: the noise stream moved");
        assert_eq!(env.state(), twin.state(), "{name}");
    }
}

#[test]
fn action_errors_name_the_action() {
    let mut env = EnvSpec::new(Domain::Goal, Variant::GymPort).live(0);
    env.reset(None);
    let err = env.step(&ParamAction::new(1, vec![0.0, 1.0])).unwrap_err();
    assert_eq!(
        err,
        EnvError::Action(ActionError::WrongParamCount {
            index: 1,
            name: "shoot-goal-left".into(),
            expected: 1,
            got: 2
        })
    );
    assert_eq!(err.to_string(), "action 1 (shoot-goal-left) takes 1 parameter(s), but 2 were given");
}

#[test]
fn a_finished_episode_refuses_steps_until_reset() {
    for (name, mut env, _) in envs() {
        env.reset(Some(2));
        let shot = ParamAction::new(1, vec![400.0]);
        while !env.step(&shot).unwrap().done() {}
        let before = env.state().to_vec();
        assert_eq!(env.step(&shot).unwrap_err(), EnvError::NeedsReset, "{name}");
        assert_eq!(env.state(), &before[..], "{name}");
        env.reset(None);
        assert!(env.step(&shot).is_ok(), "{name}: reset starts a new episode");
    }
}

#[test]
fn invalid_raw_states_are_refused_with_the_field_named() {
    let mut goal = GoalEnv::from_seed(GoalParams::default(), 0);
    let mut raw = [0.0; 14];
    raw[12] = f64::NAN;
    let err = GoalState::from_raw(&raw, 0).unwrap_err();
    assert_eq!(err.to_string(), "invalid goal state: ball vx = NaN (must be finite)");
    let mut state = GoalState::from_raw(&[0.0; 14], 0).unwrap();
    state.player.orientation = f64::INFINITY;
    assert!(goal.reset_to(state).is_err());
    assert!(goal.step(&ParamAction::new(1, [0.0])).is_err(), "a refused state starts no episode");

    let err = PlatformState::from_raw(&[0.0; 9]).unwrap_err();
    assert_eq!(err.to_string(), "a raw platform state has 8 values, but 9 were given");
    let mut platform = PlatformEnv::from_seed(PlatformParams::default(), 0);
    let mut state = PlatformState::initial();
    state.enemies[1].dx = f64::NAN;
    let err = platform.reset_to(state).unwrap_err();
    assert!(err.to_string().contains("enemy2 dx"), "{err}");
}

#[test]
fn replay_noise_that_does_not_fit_is_reported_and_ends_the_episode() {
    // A Platform run takes 20 frames of two normal draws each: 40 draws.
    let mut env = PlatformEnv::new(PlatformParams::default(), ReplayNoise::new(vec![vec![0.0; 39]]));
    env.reset(None);
    let run = ParamAction::new(0, [30.0]);
    let err = env.step(&run).unwrap_err();
    assert_eq!(err, EnvError::Noise(NoiseError::Exhausted { step: 0, requested: 40, recorded: 39 }));
    assert_eq!(env.step(&run).unwrap_err(), EnvError::NeedsReset);

    let mut env = PlatformEnv::new(PlatformParams::default(), ReplayNoise::new(vec![vec![0.0; 41]]));
    env.reset(None);
    let err = env.step(&run).unwrap_err();
    assert!(err.to_string().contains("left over at the end of step 0: 40 of 41"), "{err}");
}

/// The fuzz target `env_step` found Catch Point's reward NaN for a parameter of -1e308 (its
/// angle `x·π` overflows) and Goal's observation -inf from a state value of -1e308: the particle
/// domains refuse parameters beyond ±1e6 and every domain refuses raw states beyond ±1e6.
#[test]
fn fuzz_huge_parameters_and_states_are_refused() {
    for spec in
        [EnvSpec::new(Domain::CatchPoint, Variant::default()), EnvSpec::new(Domain::HardMove, Variant::default())]
    {
        let mut env = spec.live(1);
        env.reset(Some(1));
        let before = env.state().to_vec();
        let err = env.step(&ParamAction::new(0, vec![-1e308])).unwrap_err();
        assert!(
            matches!(err, EnvError::Action(ActionError::ParamTooLarge { limit: 1e6, .. })),
            "{}: {err:?}",
            spec.domain
        );
        assert!(err.to_string().contains("beyond this environment's limit of ±1e6"), "{err}");
        assert_eq!(env.state(), &before[..], "{}: a refused action changed the state", spec.domain);
        assert!(env.step(&ParamAction::new(0, vec![1e6])).unwrap().reward.is_finite());
    }
    let mut state = vec![0.0; 14];
    state[12] = -1e308;
    let err = EnvSpec::new(Domain::Goal, Variant::GymPort).build_at(pamdp_domains::NoiseSource::Zero, &state, 0);
    assert_eq!(err.err().unwrap().to_string(), "invalid goal state: ball vx = -1e308 (must be within ±1e6)");
}

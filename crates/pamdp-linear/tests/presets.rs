//! The presets are the tables of `algorithms.md` §10, they survive a JSON round trip, and bad
//! parameters are refused once, at validation, naming the field.

use pamdp_core::seed::rng_from_seed;
use pamdp_domains::{Domain, Variant};
use pamdp_linear::presets::{self, NAMES};
use pamdp_linear::{
    Algorithm, AlphaBound, BaselineFeatures, BudgetRule, FourierBasis, LearnError, NuForm, Preset, SoftmaxRule,
    StepSize, Temperature, Trainer,
};

fn preset(name: &str) -> Preset {
    presets::by_name(name).unwrap()
}

fn qpamdp(name: &str) -> pamdp_linear::QPamdpParams {
    match preset(name).algorithm {
        Algorithm::Qpamdp(p) => p,
        other => panic!("{name} is not Q-PAMDP: {other:?}"),
    }
}

#[test]
fn the_required_presets_exist_and_validate() {
    for name in [
        "goal-qpamdp1-orig",
        "goal-qpamdp-inf-orig",
        "goal-enac-orig",
        "goal-fixed-sarsa-orig",
        "goal-qpamdp-mpdqn",
        "platform-qpamdp1-orig",
        "platform-qpamdp-inf-orig",
        "platform-enac-orig",
        "platform-fixed-sarsa-orig",
        "platform-qpamdp-mpdqn",
    ] {
        assert!(NAMES.contains(&name), "{name}");
    }
    for p in presets::all() {
        p.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert!(!p.description.is_empty());
        assert_eq!(p.episodes, 20_000);
    }
}

#[test]
fn presets_round_trip_through_json() {
    for p in presets::all() {
        let text = serde_json::to_string(&p).unwrap();
        let back: Preset = serde_json::from_str(&text).unwrap();
        assert_eq!(back, p);
    }
}

#[test]
fn an_unknown_key_in_a_preset_file_is_an_error() {
    let mut value = serde_json::to_value(preset("goal-qpamdp1-orig")).unwrap();
    value["algorithm"]["sarsa"]["lamda"] = serde_json::json!(0.1);
    let err = serde_json::from_value::<Preset>(value).unwrap_err().to_string();
    assert!(err.contains("lamda"), "{err}");
}

#[test]
fn goal_tables_of_section_10_1() {
    for name in ["goal-qpamdp1-orig", "goal-qpamdp-inf-orig", "goal-enac-orig", "goal-fixed-sarsa-orig"] {
        let p = preset(name);
        assert_eq!((p.env.domain, p.env.variant, p.env.max_steps), (Domain::Goal, Variant::Original, None));
        assert_eq!(p.softmax, SoftmaxRule::Orig);
        assert_eq!(FourierBasis::new(p.features.clone()).unwrap().len(), 1057);
        assert_eq!(p.features.nu, NuForm::PiNorm);
        assert_eq!(p.policy.theta0, preset("goal-qpamdp-mpdqn").policy.theta0);
    }
    let theta0 = preset("goal-qpamdp1-orig").policy.theta0;
    assert_eq!(&theta0[..5], &[2.5, 1.0, 0.0, 1.25, 0.0], "kick-to x = 2.5 + bx + 1.25 dx");
    assert_eq!(&theta0[5..10], &[0.0, 0.0, 5.0 / 6.0, 0.0, 5.0 / 3.0], "kick-to y = (5/6) by + (5/3) dy");
    assert_eq!(&theta0[10..], &[6.01, 0.0, -6.01, 0.0], "shoot h = ±6.01");

    let q1 = qpamdp("goal-qpamdp1-orig");
    assert_eq!(q1.sarsa.alpha, StepSize::Fixed { alpha: 0.01 });
    assert_eq!(
        (q1.sarsa.lambda, q1.sarsa.gamma, q1.sarsa.smdp_discount, q1.sarsa.bootstrap_terminal),
        (0.1, 0.9, false, true)
    );
    assert_eq!((q1.schedule.init_episodes, q1.schedule.updates_per_cycle, q1.schedule.relearn_episodes), (2000, 1, 50));
    assert_eq!((q1.enac.rollouts, q1.enac.step_size, q1.enac.normalise), (50, 0.1, true));
    assert_eq!(q1.baseline, BaselineFeatures::GoalPlayerY);
    assert_eq!(q1.exploration.rollout, Temperature::constant(1.0), "ORIG Goal keeps softmax τ = 1 in eNAC rollouts");
    let qi = qpamdp("goal-qpamdp-inf-orig");
    assert_eq!(
        (qi.schedule.init_episodes, qi.schedule.updates_per_cycle, qi.schedule.relearn_episodes),
        (2000, 1000, 2000)
    );

    let m = qpamdp("goal-qpamdp-mpdqn");
    assert_eq!(
        (m.schedule.init_episodes, m.schedule.updates_per_cycle, m.schedule.relearn_episodes),
        (4000, 1000, 2000)
    );
    assert!(!m.sarsa.bootstrap_terminal);
    assert_eq!(m.exploration.rollout, Temperature::GREEDY);
    assert_eq!(m.budget_rule, BudgetRule::Overshoot);
    let mp = preset("goal-qpamdp-mpdqn");
    assert_eq!((mp.env.variant, mp.softmax), (Variant::GymPort, SoftmaxRule::Mpdqn));

    let Algorithm::FixedSarsa(f) = preset("goal-fixed-sarsa-orig").algorithm else { panic!() };
    assert_eq!(f.sarsa.alpha, StepSize::Decaying { alpha0: 0.01, horizon: 100.0 });
    let Algorithm::DirectEnac(e) = preset("goal-enac-orig").algorithm else { panic!() };
    assert_eq!((e.temperature, e.enac.step_size, e.enac.normalise), (1.0, 0.1, true));
}

#[test]
fn platform_tables_of_section_10_2() {
    for name in ["platform-qpamdp1-orig", "platform-qpamdp-inf-orig", "platform-enac-orig", "platform-fixed-sarsa-orig"]
    {
        let p = preset(name);
        let guard = Some(presets::ORIG_PLATFORM_GUARD);
        assert_eq!((p.env.domain, p.env.variant, p.env.max_steps), (Domain::Platform, Variant::Original, guard));
        assert_eq!(FourierBasis::new(p.features.clone()).unwrap().len(), 171);
        assert_eq!(p.features.nu, NuForm::PiNorm);
    }
    let mp = preset("platform-qpamdp-mpdqn");
    assert_eq!((mp.env.variant, mp.env.max_steps, mp.softmax), (Variant::GymPort, Some(200), SoftmaxRule::Mpdqn));
    assert_eq!(FourierBasis::new(mp.features.clone()).unwrap().len(), 2401);
    assert_eq!(mp.features.nu, NuForm::NormF32);
    for p in presets::all().into_iter().filter(|p| p.env.domain == Domain::Platform) {
        let bias: Vec<f64> = p.policy.theta0.chunks(10).map(|b| b[0]).collect();
        assert_eq!(bias, [3.0, 10.0, 400.0], "{}", p.name);
        assert!(p.policy.theta0.chunks(10).all(|b| b[1..].iter().all(|w| *w == 0.0)));
    }

    let q1 = qpamdp("platform-qpamdp1-orig");
    assert_eq!(q1.sarsa.alpha, StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Orig });
    assert_eq!(
        (q1.sarsa.lambda, q1.sarsa.gamma, q1.sarsa.smdp_discount, q1.sarsa.bootstrap_terminal),
        (0.5, 0.999, true, false)
    );
    assert_eq!(
        (q1.schedule.init_episodes, q1.schedule.updates_per_cycle, q1.schedule.relearn_episodes),
        (10_000, 1, 10)
    );
    assert_eq!((q1.enac.rollouts, q1.enac.step_size, q1.enac.normalise), (50, 1.0, false));
    assert_eq!(q1.baseline, BaselineFeatures::Constant);
    assert_eq!(q1.exploration.init, Temperature { start: 1.0, cooling: 0.996 });
    assert_eq!(q1.exploration.rollout, Temperature::GREEDY);
    assert_eq!(q1.exploration.relearn, Temperature { start: 1.0, cooling: 0.95 });
    let qi = qpamdp("platform-qpamdp-inf-orig");
    assert_eq!((qi.schedule.updates_per_cycle, qi.schedule.relearn_episodes), (180, 1000));
    assert_eq!(qi.exploration.relearn, Temperature { start: 1.0, cooling: 0.995 });
    assert_eq!(qpamdp("platform-qpamdp1-orig-2015").schedule.relearn_episodes, 25);
    assert_eq!(qpamdp("platform-qpamdp-inf-orig-2015").exploration.relearn.cooling, 0.99);

    let m = qpamdp("platform-qpamdp-mpdqn");
    assert_eq!(m.sarsa.alpha, StepSize::Adaptive { alpha0: 1.0, bound: AlphaBound::Mpdqn });
    assert_eq!(
        (m.schedule.init_episodes, m.schedule.updates_per_cycle, m.schedule.relearn_episodes),
        (10_000, 180, 1000)
    );
    assert_eq!(m.exploration.init, Temperature { start: 1.0, cooling: 0.995 });
    assert_eq!(m.budget_rule, BudgetRule::Overshoot);

    let Algorithm::DirectEnac(e) = preset("platform-enac-orig").algorithm else { panic!() };
    assert_eq!((e.temperature, e.enac.step_size, e.enac.normalise), (0.01, 1.0, false));
    let Algorithm::FixedSarsa(f) = preset("platform-fixed-sarsa-orig").algorithm else { panic!() };
    assert_eq!(f.exploration, Temperature { start: 1.0, cooling: 0.996 });
}

fn field_of(mut edit: impl FnMut(&mut Preset)) -> String {
    let mut p = preset("goal-qpamdp1-orig");
    edit(&mut p);
    p.validate().unwrap_err().field
}

fn with_qpamdp(p: &mut Preset) -> &mut pamdp_linear::QPamdpParams {
    match &mut p.algorithm {
        Algorithm::Qpamdp(q) => q,
        _ => unreachable!(),
    }
}

#[test]
fn invalid_parameters_are_refused_naming_the_field() {
    assert_eq!(
        field_of(|p| with_qpamdp(p).sarsa.alpha = StepSize::Fixed { alpha: -0.01 }),
        "algorithm.sarsa.alpha.alpha"
    );
    assert_eq!(field_of(|p| with_qpamdp(p).sarsa.lambda = 1.2), "algorithm.sarsa.lambda");
    assert_eq!(field_of(|p| with_qpamdp(p).sarsa.gamma = f64::NAN), "algorithm.sarsa.gamma");
    assert_eq!(field_of(|p| with_qpamdp(p).enac.rollouts = 0), "algorithm.enac.rollouts");
    assert_eq!(field_of(|p| with_qpamdp(p).enac.step_size = 0.0), "algorithm.enac.step_size");
    assert_eq!(field_of(|p| with_qpamdp(p).schedule.updates_per_cycle = 0), "algorithm.schedule.updates_per_cycle");
    assert_eq!(field_of(|p| with_qpamdp(p).exploration.relearn.cooling = 2.0), "algorithm.exploration.relearn.cooling");
    assert_eq!(field_of(|p| p.policy.theta0.pop().map(drop).unwrap()), "policy.theta0");
    assert_eq!(field_of(|p| p.features.order = 0), "features.order");
    assert_eq!(field_of(|p| p.env.max_steps = Some(10)), "env.max_steps");
    assert_eq!(field_of(|p| p.episodes = 100), "episodes");
}

#[test]
fn a_schedule_longer_than_the_budget_is_refused() {
    let p = preset("goal-qpamdp-mpdqn");
    let err = p.validate_episodes(4049).unwrap_err();
    assert_eq!(err.field, "episodes");
    assert!(err.to_string().contains("4050"), "{err}");
    p.validate_episodes(4050).unwrap();
    let mut trainer = Trainer::new(p.clone()).unwrap();
    let mut env = p.env.build(0);
    let err = trainer.train(env.as_mut(), 10, &mut rng_from_seed(0), &mut |_, _| {}).unwrap_err();
    assert!(matches!(err, LearnError::Param(ref e) if e.field == "episodes"), "{err}");
}

#[test]
fn an_unknown_preset_lists_the_known_ones() {
    let err = presets::by_name("goal-qpamdp2").unwrap_err().to_string();
    assert!(err.contains("goal-qpamdp2") && err.contains("platform-qpamdp-mpdqn"), "{err}");
}

#[test]
fn a_mismatched_environment_is_refused() {
    let p = preset("goal-qpamdp1-orig");
    let mut trainer = Trainer::new(p).unwrap();
    let mut platform = preset("platform-qpamdp1-orig").env.build(0);
    let err = trainer.train(platform.as_mut(), 20_000, &mut rng_from_seed(0), &mut |_, _| {}).unwrap_err();
    assert!(matches!(err, LearnError::Param(_) | LearnError::ObservationLength { .. }), "{err}");
}

#[test]
fn a_diverging_run_stops_with_an_error_naming_the_episode() {
    let mut p = preset("goal-fixed-sarsa-orig");
    let Algorithm::FixedSarsa(f) = &mut p.algorithm else { unreachable!() };
    f.sarsa.alpha = StepSize::Fixed { alpha: 1e200 };
    let mut trainer = Trainer::new(p.clone()).unwrap();
    let mut env = p.env.build(0);
    let mut seen = 0;
    let err = trainer.train(env.as_mut(), 1000, &mut rng_from_seed(0), &mut |_, _| seen += 1).unwrap_err();
    match err {
        LearnError::NonFinite { episode, what } => {
            assert_eq!(episode, seen, "the episode that failed is the one after the last reported");
            assert_eq!(what, "TD error");
            assert!(err.to_string().contains(&format!("training episode {episode}")));
        }
        other => panic!("expected a non-finite error, got {other}"),
    }
}

#[test]
fn the_same_seed_gives_bit_identical_episodes() {
    let run = |seed: u64| {
        let p = preset("platform-qpamdp1-orig");
        let mut trainer = Trainer::new(p.clone()).unwrap();
        let mut env = p.env.build(seed);
        let mut out = Vec::new();
        trainer.train(env.as_mut(), 10_200, &mut rng_from_seed(seed + 1), &mut |r, _| out.push(*r)).unwrap();
        (out, trainer.agent().policy().theta().to_vec())
    };
    let (a, theta_a) = run(3);
    let (b, theta_b) = run(3);
    assert!(a.iter().zip(&b).all(|(x, y)| x.ret.to_bits() == y.ret.to_bits() && x == y));
    assert_eq!(
        theta_a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        theta_b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    let (c, _) = run(4);
    assert_ne!(a, c);
}

#[test]
fn the_algorithm_kinds_are_the_serde_tags() {
    for preset in presets::all() {
        let value = serde_json::to_value(preset.algorithm).unwrap();
        assert_eq!(value["kind"], preset.algorithm.kind(), "{}", preset.name);
    }
}

//! The presets: every one is recorded in full as a snapshot (`tests/snapshots/`, so any change of a
//! reference setting shows as a diff), survives a JSON round trip, has the Fourier basis size the
//! references count, and bad parameters are refused once, at validation, naming the field.

mod common;

use pamdp_core::{LearnError, Learner};
use pamdp_domains::{Domain, Variant};
use pamdp_linear::presets::{self, ALIASES, NAMES};
use pamdp_linear::{Algorithm, FourierBasis, LinearLearner, Preset, SarsaUpdateError, StepSize};

fn preset(name: &str) -> Preset {
    presets::by_name(name).unwrap()
}

#[test]
fn every_preset_is_as_recorded() {
    for p in presets::all() {
        insta::assert_snapshot!(p.name.clone(), serde_json::to_string_pretty(&p).unwrap());
    }
}

#[test]
fn every_preset_validates_with_a_description_and_the_default_budget() {
    assert_eq!(presets::all().len(), NAMES.len());
    for p in presets::all() {
        p.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert!(!p.description.is_empty());
        assert_eq!(p.episodes, presets::DEFAULT_EPISODES);
    }
}

#[test]
fn the_fourier_bases_have_the_sizes_the_references_count() {
    for p in presets::all() {
        let n = FourierBasis::new(p.features.clone()).unwrap().len();
        let expected = match (p.env.domain, p.env.variant) {
            // 1 + 8·6 + C(8,2)·6²: 8 variables, order 6, at most 2 non-zeros.
            (Domain::Goal, _) => 1057,
            // 1 + 4·5 + C(4,2)·5²: 4 variables, order 5, at most 2 non-zeros.
            (Domain::Platform, Variant::Original) => 171,
            // (6 + 1)⁴: the full order-6 basis over 4 variables.
            (Domain::Platform, Variant::GymPort) => 2401,
            (other, _) => panic!("{}: the linear presets are on goal and platform, not {other}", p.name),
        };
        assert_eq!(n, expected, "{}", p.name);
    }
}

#[test]
fn earlier_names_keep_working() {
    for (old, new) in ALIASES {
        assert_eq!(preset(old), preset(new), "{old}");
        assert_eq!(presets::canonical_name(old), Some(new));
        assert!(NAMES.contains(&new) && !NAMES.contains(&old));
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

fn field_of(mut edit: impl FnMut(&mut Preset)) -> String {
    let mut p = preset("goal-qpamdp1-orig");
    edit(&mut p);
    p.validate().unwrap_err().field
}

fn with_qpamdp(p: &mut Preset) -> &mut pamdp_linear::QPamdpParams {
    match &mut p.algorithm {
        Algorithm::QPamdp(q) => q,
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
fn a_budget_that_ends_before_the_first_update_is_reported_and_training_stops_there() {
    let p = preset("goal-qpamdp-mpdqn");
    let err = p.validate_episodes(4049).unwrap_err();
    assert_eq!(err.field, "episodes");
    assert!(err.to_string().contains("4050"), "{err}");
    p.validate_episodes(4050).unwrap();
    let mut learner = LinearLearner::new(p.clone(), 0).unwrap();
    let mut env = p.env.live(0);
    // MPDQN's loop: budget + 1 Sarsa episodes, then one eNAC update of 50 rollouts.
    assert_eq!(common::train(&mut learner, env.as_mut(), 10, None).len(), 61);
    assert_eq!(p.algorithm.min_episodes(), 4050);
    let exact = preset("goal-qpamdp1-orig");
    let mut learner = LinearLearner::new(exact.clone(), 0).unwrap();
    assert_eq!(
        common::train(&mut learner, exact.env.live(0).as_mut(), 10, None).len(),
        10,
        "a run may be trained in parts"
    );
}

#[test]
fn an_unknown_preset_lists_the_known_ones() {
    let err = presets::by_name("goal-qpamdp2").unwrap_err().to_string();
    assert!(err.contains("goal-qpamdp2") && err.contains("platform-qpamdp-mpdqn"), "{err}");
}

#[test]
fn a_mismatched_environment_is_refused() {
    let mut learner = LinearLearner::new(preset("goal-qpamdp1-orig"), 0).unwrap();
    let mut platform = preset("platform-qpamdp1-orig").env.live(0);
    let err = learner.train(platform.as_mut(), 20_000, &mut |_, _| std::ops::ControlFlow::Continue(())).unwrap_err();
    assert!(matches!(err, LearnError::Mismatch(_)), "{err}");
    assert!(err.to_string().contains("platform environment does not fit"), "{err}");
}

#[test]
fn a_diverging_run_stops_with_an_error_naming_the_episode_and_the_check() {
    let mut p = preset("goal-fixed-sarsa-orig");
    let Algorithm::FixedSarsa(f) = &mut p.algorithm else { unreachable!() };
    f.sarsa.alpha = StepSize::Fixed { alpha: 1e200 };
    let mut learner = LinearLearner::new(p.clone(), 0).unwrap();
    let mut env = p.env.live(0);
    let mut seen = 0;
    let err = learner
        .train(env.as_mut(), 1000, &mut |_, _| {
            seen += 1;
            std::ops::ControlFlow::Continue(())
        })
        .unwrap_err();
    let LearnError::Update { episode, what, ref cause } = err else { panic!("expected a failed update, got {err}") };
    assert_eq!(episode, seen, "the episode that failed is the one after the last reported");
    assert_eq!(what, "Sarsa(λ) update");
    assert!(matches!(cause.downcast_ref::<SarsaUpdateError>(), Some(SarsaUpdateError::NonFiniteTdError { .. })));
    assert!(err.to_string().contains(&format!("training episode {episode}")));
    assert_eq!(learner.episodes(), seen, "the failed episode is not counted");
}

#[test]
fn the_same_seed_gives_bit_identical_episodes() {
    let run = |seed: u64| {
        let p = preset("platform-qpamdp1-orig");
        let mut learner = LinearLearner::new(p.clone(), seed + 1).unwrap();
        let mut env = p.env.live(seed);
        let records = common::train(&mut learner, env.as_mut(), 10_200, None);
        (records, learner.agent().policy().theta().to_vec())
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

#[test]
fn every_algorithm_finds_its_preset_for_each_environment() {
    for domain in [Domain::Goal, Domain::Platform] {
        let cases = [
            ("qpamdp", Variant::Original, None, "qpamdp1-orig"),
            ("qpamdp", Variant::Original, Some("1"), "qpamdp1-orig"),
            ("qpamdp", Variant::Original, Some("inf"), "qpamdp-inf-orig"),
            ("qpamdp", Variant::GymPort, None, "qpamdp-mpdqn"),
            ("qpamdp", Variant::GymPort, Some("inf"), "qpamdp-mpdqn"),
            ("direct-enac", Variant::Original, None, "direct-enac-orig"),
            ("fixed-sarsa", Variant::Original, None, "fixed-sarsa-orig"),
        ];
        for (algorithm, variant, schedule, stem) in cases {
            let name = presets::preset_for(algorithm, domain, variant, schedule).unwrap();
            assert_eq!(name, format!("{domain}-{stem}"));
            let p = preset(name);
            assert_eq!((p.algorithm.kind(), p.env.domain, p.env.variant), (algorithm, domain, variant));
        }
    }
}

#[test]
fn impossible_choices_say_why() {
    use presets::NoPreset;
    let choose = |algorithm, variant, schedule| presets::preset_for(algorithm, Domain::Goal, variant, schedule);
    let gym_q1 = choose("qpamdp", Variant::GymPort, Some("1")).unwrap_err();
    assert_eq!(gym_q1, NoPreset::NoQPamdp1OnGymPort { domain: Domain::Goal });
    assert!(gym_q1.to_string().contains("no Q-PAMDP(1) preset for the gym port of goal"), "{gym_q1}");
    for algorithm in ["direct-enac", "fixed-sarsa"] {
        let err = choose(algorithm, Variant::GymPort, None).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("the {algorithm} presets are for the original variants, not the gym port of goal")
        );
    }
    assert_eq!(
        choose("fixed-sarsa", Variant::Original, Some("inf")),
        Err(NoPreset::NoScheduleChoice { algorithm: "fixed-sarsa".into() })
    );
    for domain in [Domain::Moving, Domain::HardMove] {
        let err = presets::preset_for("qpamdp", domain, Variant::GymPort, None).unwrap_err();
        assert_eq!(err, NoPreset::NotAPaperDomain { domain });
        assert!(err.to_string().contains(&format!("not {domain}")), "{err}");
    }
    assert_eq!(choose("qpamdp", Variant::Original, Some("2")), Err(NoPreset::UnknownSchedule { schedule: "2".into() }));
    assert_eq!(choose("pdqn", Variant::Original, None), Err(NoPreset::UnknownAlgorithm { algorithm: "pdqn".into() }));
}

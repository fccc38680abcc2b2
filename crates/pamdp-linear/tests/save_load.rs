//! Saved agents act exactly like the agents they were saved from, for every preset, and bad
//! files are refused with clear errors.

use pamdp_core::seed::rng_from_seed;
use pamdp_domains::Domain;
use pamdp_linear::saved::AGENT_FORMAT_VERSION;
use pamdp_linear::{AgentFileError, LinearAgent, SavedAgent, Trainer, presets};
use rand::RngExt;

/// An agent of `name` with every weight changed (so the round trip has something to keep).
fn perturbed(name: &str) -> (pamdp_linear::Preset, LinearAgent) {
    let preset = presets::by_name(name).unwrap();
    let mut agent = Trainer::new(preset.clone()).unwrap().agent().clone();
    let mut rng = rng_from_seed(3);
    for w in agent.omega_mut().omega_mut() {
        *w = rng.random::<f64>() - 0.5;
    }
    for w in agent.policy_mut().theta_mut() {
        *w += 0.1 * (rng.random::<f64>() - 0.5);
    }
    (preset, agent)
}

/// 60 observations of the preset's environment under `agent`'s greedy policy.
fn observations(preset: &pamdp_linear::Preset, agent: &mut LinearAgent) -> Vec<Vec<f64>> {
    let mut env = preset.env.build(9);
    let mut out = Vec::new();
    let mut obs = env.reset(None).to_vec();
    while out.len() < 60 {
        out.push(obs.clone());
        let action = agent.act_greedy(&obs).clone();
        let step = env.step(&action).unwrap();
        let done = step.done();
        obs = step.obs.to_vec();
        if done {
            obs = env.reset(None).to_vec();
        }
    }
    out
}

#[test]
fn every_preset_round_trips_greedy_and_sampled_actions() {
    let dir = tempfile::tempdir().unwrap();
    for name in presets::NAMES {
        let (preset, mut agent) = perturbed(name);
        let path = dir.path().join(format!("{name}.json"));
        SavedAgent::from_agent(&preset, &agent, 123).save(&path).unwrap();
        let loaded = SavedAgent::load(&path).unwrap();
        assert_eq!(loaded.trained_episodes, 123);
        assert_eq!(loaded.preset, preset);
        let mut back = loaded.to_agent().unwrap();
        assert_eq!(back.omega(), agent.omega(), "{name}: ω");
        assert_eq!(back.policy().theta(), agent.policy().theta(), "{name}: θ");
        let states = observations(&preset, &mut agent);
        let (mut rng_a, mut rng_b) = (rng_from_seed(5), rng_from_seed(5));
        for obs in &states {
            assert_eq!(agent.act_greedy(obs).clone(), *back.act_greedy(obs), "{name}: greedy action");
            assert_eq!(
                agent.act(obs, 1.0, &mut rng_a).clone(),
                *back.act(obs, 1.0, &mut rng_b),
                "{name}: sampled action"
            );
        }
    }
}

#[test]
fn a_trained_agent_round_trips() {
    let preset = presets::by_name("goal-qpamdp1-orig").unwrap();
    let mut trainer = Trainer::new(preset.clone()).unwrap();
    let mut env = preset.env.build(1);
    trainer.train(env.as_mut(), 2100, &mut rng_from_seed(2), &mut |_, _| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("agent.json");
    SavedAgent::from_agent(&preset, trainer.agent(), 2100).save(&path).unwrap();
    let back = SavedAgent::load(&path).unwrap().to_agent().unwrap();
    assert_eq!(back.omega(), trainer.agent().omega());
    assert_eq!(back.policy().theta(), trainer.agent().policy().theta());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("{\n  \"format\": \"pamdp-agent\",\n  \"format_version\": 1,"),
        "human-readable: {}",
        &text[..80]
    );
}

fn saved_json(name: &str) -> serde_json::Value {
    let (preset, agent) = perturbed(name);
    serde_json::to_value(SavedAgent::from_agent(&preset, &agent, 0)).unwrap()
}

fn load_text(text: &str) -> AgentFileError {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.json");
    std::fs::write(&path, text).unwrap();
    let err = SavedAgent::load(&path).unwrap_err();
    assert!(err.to_string().contains("bad.json"), "the error names the file: {err}");
    err
}

#[test]
fn bad_files_are_refused_clearly() {
    let mut future = saved_json("goal-qpamdp1-orig");
    future["format_version"] = (AGENT_FORMAT_VERSION + 1).into();
    let err = load_text(&future.to_string());
    assert!(matches!(err, AgentFileError::FutureVersion { found: 2, supported: 1, .. }), "{err}");

    let good = saved_json("platform-qpamdp1-orig").to_string();
    let err = load_text(&good[..good.len() / 2]);
    assert!(matches!(err, AgentFileError::Malformed { .. }), "truncated: {err}");

    let mut short = saved_json("platform-qpamdp1-orig");
    short["omega"][1].as_array_mut().unwrap().pop();
    let err = load_text(&short.to_string());
    assert!(err.to_string().contains("omega[1]"), "{err}");

    let mut typo = saved_json("platform-qpamdp1-orig");
    typo["thetas"] = typo["theta"].clone();
    let err = load_text(&typo.to_string());
    assert!(err.to_string().contains("thetas"), "{err}");

    let err = load_text(r#"{"format": "something-else"}"#);
    assert!(err.to_string().contains("pamdp-agent"), "{err}");
    let err = load_text(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap());
    assert!(matches!(err, AgentFileError::Malformed { .. }), "{err}");

    let mut mixed = saved_json("goal-qpamdp1-orig");
    mixed["domain"] = "platform".into();
    let err = load_text(&mixed.to_string());
    assert!(err.to_string().contains("domain"), "{err}");
}

#[test]
fn an_agent_for_another_domain_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("goal.json");
    let (preset, agent) = perturbed("goal-qpamdp-mpdqn");
    SavedAgent::from_agent(&preset, &agent, 0).save(&path).unwrap();
    let saved = SavedAgent::load(&path).unwrap();
    saved.expect_domain(Domain::Goal, &path).unwrap();
    let err = saved.expect_domain(Domain::Platform, &path).unwrap_err();
    assert_eq!(err.to_string(), format!("{}: the agent was trained on goal, not platform", path.display()));
    let missing = SavedAgent::load(&dir.path().join("missing.json")).unwrap_err();
    assert!(matches!(missing, AgentFileError::Io { .. }) && missing.to_string().contains("missing.json"));
}

//! Agent files: every preset's session round-trips through its file (the same actions, the same
//! training afterwards), version-1 files written before resuming existed still load and act as
//! they did, and bad files are refused with errors naming the file and the problem.

use std::ops::ControlFlow;

mod common;
use std::path::{Path, PathBuf};

use pamdp_agents::agent_file::AGENT_FORMAT_VERSION;
use pamdp_agents::{AgentFile, AgentFileError, AgentPreset, Session, registry};
use pamdp_core::seed::{derive_seed, rng_from_seed};
use pamdp_core::{ActMode, EpisodeRecord, ParamAction, rollout};
use pamdp_domains::Domain;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn records(session: &mut Session, episodes: u64) -> Vec<EpisodeRecord> {
    let mut out = Vec::new();
    session
        .train(episodes, &mut |r, _| {
            out.push(*r);
            ControlFlow::Continue(())
        })
        .unwrap();
    out
}

/// The episode `pamdp render --agent FILE --seed S [--sampled]` draws, as (decisions, frames,
/// outcome, return).
fn render_episode(session: &mut Session, seed: u64, sampled: bool) -> (u32, u64, &'static str, f64) {
    let mut env = session.env_spec().live(seed);
    let mut rng = rng_from_seed(derive_seed(seed, "render-agent", 0));
    let policy = session.policy();
    let stats = rollout(env.as_mut(), None, &mut ParamAction::default(), |obs, action| {
        let mode = if sampled { ActMode::Sampled(&mut rng) } else { ActMode::Greedy };
        policy.act(obs, mode, action).unwrap();
    })
    .unwrap();
    // The picture's frames: the initial state and every simulated frame.
    (stats.decisions, stats.frames + 1, stats.outcome.unwrap().label, stats.ret)
}

#[test]
fn version_1_files_load_and_act_as_they_did() {
    // What `pamdp render --agent FILE --seed S [--sampled]` printed with the release that wrote
    // the files (format version 1).
    let expected = [
        ("agent-v1-platform.json", 3, false, (5, 304, "gap1", 0.39751514370608143)),
        ("agent-v1-platform.json", 3, true, (2, 57, "enemy1", 0.12513941691672653)),
        ("agent-v1-goal.json", 5, false, (1, 12, "caught", -8.437709492759133)),
        ("agent-v1-goal.json", 5, true, (2, 103, "caught", -12.96816533980084)),
    ];
    for (file, seed, sampled, episode) in expected {
        let mut session = Session::load(&fixture(file), None).unwrap();
        assert_eq!(render_episode(&mut session, seed, sampled), episode, "{file} seed {seed} sampled {sampled}");
    }
    let goal = Session::load(&fixture("agent-v1-goal.json"), None).unwrap();
    assert_eq!(goal.preset().name(), "goal-enac-orig", "the preset travels in the file, under its old name");
    assert_eq!((goal.trained_episodes(), goal.episodes()), (150, 0), "a version-1 agent starts its schedule");
    let text: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("agent-v1-goal.json")).unwrap()).unwrap();
    let omega = goal.weights().into_iter().find(|w| w.name == "omega").unwrap();
    let flat: Vec<f64> = text["omega"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()))
        .collect();
    assert_eq!(omega.values, flat);
}

#[test]
fn every_preset_round_trips_and_trains_on_as_if_never_saved() {
    let dir = tempfile::tempdir().unwrap();
    for name in registry::preset_names() {
        let preset = common::test_sized(name);
        let mut session = Session::new(preset.clone(), 4).unwrap();
        let mut twin = Session::new(preset, 4).unwrap();
        records(&mut session, 57);
        records(&mut twin, 57);
        let path = dir.path().join(format!("{name}.json"));
        session.save(&path).unwrap();
        let mut loaded = Session::load(&path, None).unwrap();
        assert_eq!(loaded.to_file().unwrap(), session.to_file().unwrap(), "{name}");
        let mut env = loaded.env_spec().live(9);
        let mut obs = env.reset(None).to_vec();
        let (mut a, mut b) = (ParamAction::default(), ParamAction::default());
        for i in 0..30 {
            let deterministic = i % 2 == 0;
            loaded.act(&obs, deterministic, &mut a).unwrap();
            twin.act(&obs, deterministic, &mut b).unwrap();
            assert_eq!(a, b, "{name}: action {i}");
            let step = env.step(&a).unwrap();
            obs = if step.done() { env.reset(None).to_vec() } else { step.obs.to_vec() };
        }
        assert_eq!(records(&mut loaded, 40), records(&mut twin, 40), "{name}: training goes on exactly");
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("{\n  \"format\": \"pamdp-agent\",\n  \"format_version\": 2,"), "{}", &text[..80]);
    }
}

#[test]
fn a_seed_given_at_loading_starts_every_stream_again() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("agent.json");
    let mut session = Session::new(AgentPreset::builtin("platform-fixed-sarsa-orig").unwrap(), 1).unwrap();
    records(&mut session, 30);
    session.save(&path).unwrap();
    let mut reseeded = Session::load(&path, Some(8)).unwrap();
    assert_eq!((reseeded.seed(), reseeded.trained_episodes(), reseeded.episodes()), (8, 30, 30));
    let mut continued = Session::load(&path, None).unwrap();
    assert_ne!(records(&mut reseeded, 20), records(&mut continued, 20));
}

fn saved_json(name: &str) -> serde_json::Value {
    let mut session = Session::new(AgentPreset::builtin(name).unwrap(), 0).unwrap();
    records(&mut session, 5);
    session.to_file().unwrap().to_json(Path::new("x")).unwrap()
}

fn load_text(text: &str) -> AgentFileError {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.json");
    std::fs::write(&path, text).unwrap();
    let err = Session::load(&path, None).err().unwrap();
    assert!(err.to_string().contains("bad.json"), "the error names the file: {err}");
    err
}

#[test]
fn bad_files_are_refused_clearly() {
    let mut future = saved_json("goal-qpamdp1-orig");
    future["format_version"] = (AGENT_FORMAT_VERSION + 1).into();
    let err = load_text(&future.to_string());
    assert!(matches!(err, AgentFileError::FutureVersion { found: 3, supported: 2, .. }), "{err}");

    let good = saved_json("platform-qpamdp1-orig").to_string();
    let err = load_text(&good[..good.len() / 2]);
    assert!(matches!(err, AgentFileError::Malformed { .. }), "truncated: {err}");

    let mut short = saved_json("platform-qpamdp1-orig");
    short["learner"]["omega"][1].as_array_mut().unwrap().pop();
    let err = load_text(&short.to_string());
    assert!(err.to_string().contains("learner.omega[1]"), "{err}");

    let mut typo = saved_json("platform-qpamdp1-orig");
    typo["sesion"] = typo["session"].clone();
    let err = load_text(&typo.to_string());
    assert!(err.to_string().contains("sesion"), "{err}");

    let err = load_text(r#"{"format": "something-else"}"#);
    assert!(err.to_string().contains("pamdp-agent"), "{err}");
    let err = load_text(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap());
    assert!(matches!(err, AgentFileError::Malformed { .. }), "{err}");

    let mut mixed = saved_json("goal-qpamdp1-orig");
    mixed["domain"] = "platform".into();
    assert!(load_text(&mixed.to_string()).to_string().contains("domain"));
    let mut family = saved_json("goal-qpamdp1-orig");
    family["family"] = "deep".into();
    assert!(load_text(&family.to_string()).to_string().contains("family"));
    let mut stage = saved_json("goal-qpamdp1-orig");
    stage["learner"]["progress"]["stage"] = serde_json::json!({"phase": "relearn", "done": 999});
    assert!(load_text(&stage.to_string()).to_string().contains("learner.progress.stage"));
    let mut v1 =
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(fixture("agent-v1-platform.json")).unwrap())
            .unwrap();
    v1["theta"][0].as_array_mut().unwrap().push(1.0.into());
    assert!(load_text(&v1.to_string()).to_string().contains("theta[0]"));
}

#[test]
fn an_agent_for_another_domain_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("goal.json");
    Session::new(AgentPreset::builtin("goal-qpamdp-mpdqn").unwrap(), 0).unwrap().save(&path).unwrap();
    let saved = AgentFile::load(&path).unwrap();
    saved.expect_domain(Domain::Goal, &path).unwrap();
    let err = saved.expect_domain(Domain::Platform, &path).unwrap_err();
    assert_eq!(err.to_string(), format!("{}: the agent was trained on goal, not platform", path.display()));
    let missing = AgentFile::load(&dir.path().join("missing.json")).unwrap_err();
    assert!(matches!(missing, AgentFileError::Io(_)) && missing.to_string().contains("missing.json"));
}

//! `pamdp presets` and `pamdp train` end to end.

use std::process::{Command, Output};

fn pamdp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamdp")).args(args).output().expect("the pamdp binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn presets_lists_every_preset_with_a_description() {
    let out = pamdp(&["presets"]);
    assert!(out.status.success());
    let stdout = text(&out.stdout);
    for name in ["goal-qpamdp1-orig", "goal-qpamdp-mpdqn", "platform-direct-enac-orig", "platform-fixed-sarsa-orig"] {
        let line = stdout.lines().find(|l| l.starts_with(name)).unwrap_or_else(|| panic!("{name} missing:\n{stdout}"));
        assert!(line.len() > name.len() + 20, "{line}");
    }
}

#[test]
fn train_writes_a_reproducible_csv_and_ends_with_a_json_summary() {
    let dir = tempfile::tempdir().unwrap();
    let run = |file: &str| {
        let path = dir.path().join(file);
        let out = pamdp(&[
            "train",
            "--preset",
            "goal-qpamdp1-orig",
            "--episodes",
            "2200",
            "--seed",
            "5",
            "--out",
            path.to_str().unwrap(),
            "--eval-episodes",
            "30",
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let last = text(&out.stdout).lines().last().unwrap().to_owned();
        (std::fs::read(&path).unwrap(), serde_json::from_str::<serde_json::Value>(&last).unwrap())
    };
    let (csv_a, summary) = run("a.csv");
    let (csv_b, _) = run("b.csv");
    assert_eq!(csv_a, csv_b, "the same seed gives a byte-identical CSV");
    let csv = String::from_utf8(csv_a).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("episode,phase,return,success,distance,decisions,frames"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2200);
    assert!(
        rows[0].starts_with("0,init,")
            && rows[2000].starts_with("2000,enac,")
            && rows[2050].starts_with("2050,relearn,")
    );
    for key in ["preset", "episodes", "seconds", "episodes_per_second", "mean_return", "success_rate_last_1000"] {
        assert!(summary.get(key).is_some(), "{key} missing in {summary}");
    }
    assert_eq!(summary["episodes"], 2200);
    assert_eq!(summary["greedy_episodes"], 30);
    let p = summary["greedy_goal_probability"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p));
}

#[test]
fn a_printed_preset_can_be_edited_and_trained_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = pamdp(&["presets", "platform-fixed-sarsa-orig"]);
    assert!(out.status.success());
    let mut preset: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    preset["name"] = "my-sarsa".into();
    let path = dir.path().join("p.json");
    std::fs::write(&path, preset.to_string()).unwrap();
    let out = pamdp(&["train", "--preset-file", path.to_str().unwrap(), "--episodes", "50"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_str(text(&out.stdout).lines().last().unwrap()).unwrap();
    assert_eq!(summary["preset"], "my-sarsa");
    assert!(summary.get("greedy_goal_probability").is_none());

    preset["algorithm"]["sarsa"]["lambda"] = 1.5.into();
    std::fs::write(&path, preset.to_string()).unwrap();
    let out = pamdp(&["train", "--preset-file", path.to_str().unwrap(), "--episodes", "50"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("algorithm.sarsa.lambda"), "{}", text(&out.stderr));

    std::fs::write(&path, r#"{"name": "x", "bogus": 1}"#).unwrap();
    let out = pamdp(&["train", "--preset-file", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("not a valid preset"), "{}", text(&out.stderr));
}

#[test]
fn train_refuses_bad_requests_readably() {
    let out = pamdp(&["train", "--preset", "goal-qpamdp9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown preset `goal-qpamdp9`"), "{}", text(&out.stderr));
    let out = pamdp(&["train", "--preset", "platform-qpamdp-mpdqn", "--episodes", "100"]);
    assert!(out.status.success(), "a run may be trained in parts");
    let stderr = text(&out.stderr);
    assert!(stderr.contains("warning") && stderr.contains("10050") && stderr.contains("--resume"), "{stderr}");
}

#[test]
fn train_saves_a_loadable_agent() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("agent.json");
    let out = pamdp(&[
        "train",
        "--preset",
        "platform-fixed-sarsa-orig",
        "--episodes",
        "300",
        "--save",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let saved: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        (&saved["format"], &saved["format_version"], &saved["family"]),
        (&"pamdp-agent".into(), &2.into(), &"linear".into())
    );
    assert_eq!(saved["domain"], "platform");
    assert_eq!(saved["trained_episodes"], 300);
    assert_eq!(saved["learner"]["omega"].as_array().unwrap().len(), 3);
    assert_eq!(saved["learner"]["episodes"], 300);
    assert_eq!(saved["preset"]["name"], "platform-fixed-sarsa-orig");
    assert_eq!(saved["session"]["budget"], 300);
}

#[test]
fn the_earlier_preset_names_keep_working() {
    for (old, new) in [("goal-enac-orig", "goal-direct-enac-orig"), ("platform-enac-orig", "platform-direct-enac-orig")]
    {
        let shown = pamdp(&["presets", old]);
        assert!(shown.status.success(), "{}", text(&shown.stderr));
        let preset: serde_json::Value = serde_json::from_slice(&shown.stdout).expect("a preset as JSON");
        assert_eq!(preset["name"], new);
        let trained = pamdp(&["train", "--preset", old, "--episodes", "60"]);
        assert!(trained.status.success(), "{}", text(&trained.stderr));
        let summary: serde_json::Value =
            serde_json::from_str(text(&trained.stdout).lines().last().unwrap_or_default()).expect("a JSON summary");
        assert_eq!(summary["preset"], new);
    }
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("old.toml");
    std::fs::write(&config, "name = \"old\"\npreset = \"goal-enac-orig\"\nruns = 1\n").unwrap();
    let checked = pamdp(&["check-config", config.to_str().unwrap()]);
    assert!(checked.status.success(), "{}", text(&checked.stderr));
    assert!(text(&checked.stdout).contains("goal-direct-enac-orig"), "{}", text(&checked.stdout));
}

//! `pamdp render` end to end: both sources write the four files and list them; bad input
//! fails with a message.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pamdp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamdp")).args(args).output().expect("the pamdp binary runs")
}

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/golden").join(name)
}

fn check_files(out: &Output, dir: &Path) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    for name in ["episode.png", "episode.svg", "episode.gif", "trajectory.csv"] {
        let path = dir.join(name);
        assert!(path.is_file(), "{name} missing");
        assert!(stdout.contains(&path.display().to_string()), "{name} not listed in:\n{stdout}");
    }
}

#[test]
fn render_from_a_replay_writes_and_lists_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let file = golden("platform.jsonl");
    let out = pamdp(&[
        "render",
        "--replay",
        file.to_str().unwrap(),
        "--episode",
        "1",
        "--out",
        dir.path().to_str().unwrap(),
        "--size",
        "360x120",
    ]);
    check_files(&out, dir.path());
    let gif = image::open(dir.path().join("episode.gif")).unwrap();
    assert_eq!((gif.width(), gif.height()), (360, 120));
}

#[test]
fn render_draws_the_later_domains_recordings_and_presets() {
    for (env, title) in [("Moving-v0", "moving"), ("HardGoal", "hard-goal"), ("HardMove-n8", "hard-move")] {
        let dir = tempfile::tempdir().unwrap();
        let file = golden(&format!("hybrid/{env}.jsonl.gz"));
        let out = pamdp(&[
            "render",
            "--replay",
            file.to_str().unwrap(),
            "--episode",
            "2",
            "--out",
            dir.path().to_str().unwrap(),
        ]);
        check_files(&out, dir.path());
        assert!(String::from_utf8_lossy(&out.stdout).starts_with(&format!("{title} episode:")), "{env}");
    }
    let dir = tempfile::tempdir().unwrap();
    let out = pamdp(&["render", "--preset", "catch-point-pdqn", "--out", dir.path().to_str().unwrap()]);
    check_files(&out, dir.path());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("catch-point episode:"));
}

#[test]
fn render_from_a_preset_writes_and_lists_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = pamdp(&[
        "render",
        "--preset",
        "goal-qpamdp1-orig",
        "--seed",
        "2",
        "--sampled",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    check_files(&out, dir.path());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("goal episode:"));
}

#[test]
fn bad_sources_fail_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let file = golden("goal.jsonl");
    let out = pamdp(&[
        "render",
        "--replay",
        file.to_str().unwrap(),
        "--episode",
        "5000",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no episode 5000"));
    let out = pamdp(&["render", "--preset", "no-such-preset", "--out", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let out = pamdp(&["render", "--out", dir.path().to_str().unwrap()]);
    assert!(!out.status.success());
}

#[test]
fn render_from_a_saved_agent_in_both_modes_on_both_domains() {
    for preset in ["goal-fixed-sarsa-orig", "platform-fixed-sarsa-orig"] {
        render_saved_agent(preset);
    }
}

#[test]
fn render_a_saved_deep_agent_in_both_modes_on_both_domains() {
    for preset in ["goal-mpdqn", "platform-paddpg"] {
        render_saved_agent(preset);
    }
}

fn render_saved_agent(preset: &str) {
    let dir = tempfile::tempdir().unwrap();
    let agent = dir.path().join("agent.json");
    let out = pamdp(&["train", "--preset", preset, "--episodes", "200", "--save", agent.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for (mode, extra) in [("greedy", None), ("sampled", Some("--sampled"))] {
        let target = dir.path().join(mode);
        let mut args =
            vec!["render", "--agent", agent.to_str().unwrap(), "--seed", "4", "--out", target.to_str().unwrap()];
        args.extend(extra);
        check_files(&pamdp(&args), &target);
        let again = dir.path().join(format!("{mode}-again"));
        let mut args2 = args.clone();
        let last = args2.len() - usize::from(extra.is_some()) - 1;
        args2[last] = again.to_str().unwrap();
        check_files(&pamdp(&args2), &again);
        assert_eq!(
            std::fs::read(target.join("trajectory.csv")).unwrap(),
            std::fs::read(again.join("trajectory.csv")).unwrap(),
            "{preset} {mode}: the same seed draws the same episode"
        );
    }
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, "{\"format\": \"pamdp-agent\", \"format_version\": 9}").unwrap();
    let out = pamdp(&["render", "--agent", bad.to_str().unwrap(), "--out", dir.path().join("x").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("bad.json") && stderr.contains("newer"), "{stderr}");
}

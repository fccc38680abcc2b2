//! `pamdp train --resume`: for every preset, 10 000 episodes (a deep preset: its short test
//! budget) saved and resumed for as many more give byte for byte the episodes (`--out`), the
//! saved agent (`--save`) and, for a deep agent, its replay memory of the run in one go; and a
//! resume asks for a consistent command line. The later domains' deep presets run test-sized
//! (one hidden layer of 16 instead of HyAR's 256 × 256, which cost milliseconds an update): the
//! code that saves and resumes is the same at any size.

#[macro_use]
mod common;

use std::path::Path;

use common::pamdp;

fn train(dir: &Path, stem: &str, start: &[&str], episodes: u64) {
    let (csv, agent) = (dir.join(format!("{stem}.csv")), dir.join(format!("{stem}.json")));
    let episodes = episodes.to_string();
    let mut args = vec!["train"];
    args.extend_from_slice(start);
    args.extend(["--episodes", &episodes, "--out", csv.to_str().unwrap(), "--save", agent.to_str().unwrap()]);
    let out = pamdp(&args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// The CSV's data rows.
fn rows(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).unwrap().lines().skip(1).map(str::to_owned).collect()
}

/// The later domains' deep preset `preset` with one hidden layer of 16, batches of 16 and a
/// 16-step warm-up, written to `dir/preset.json`; `None` for the other presets.
fn test_sized(dir: &Path, preset: &str) -> Option<std::path::PathBuf> {
    let out = pamdp(&["presets", preset]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut definition: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    if ["goal", "platform"].contains(&definition["env"]["domain"].as_str().unwrap_or_default())
        || definition["algorithm"].get("layers").is_none()
    {
        return None;
    }
    let algorithm = &mut definition["algorithm"];
    algorithm["layers"] = serde_json::json!([16]);
    algorithm["batch_size"] = serde_json::json!(16);
    algorithm["initial_memory_threshold"] = serde_json::json!(16);
    let path = dir.join("preset.json");
    std::fs::write(&path, definition.to_string()).unwrap();
    Some(path)
}

fn check(preset: &str) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let half = common::deep_budget(preset).unwrap_or(10_000);
    let file = test_sized(d, preset);
    let start = match &file {
        Some(path) => vec!["--preset-file", path.to_str().unwrap(), "--seed", "3"],
        None => vec!["--preset", preset, "--seed", "3"],
    };
    train(d, "whole", &start, 2 * half);
    train(d, "first", &start, half);
    let first = d.join("first.json");
    train(d, "second", &["--resume", first.to_str().unwrap()], half);
    let mut halves = rows(&d.join("first.csv"));
    halves.extend(rows(&d.join("second.csv")));
    let whole = rows(&d.join("whole.csv"));
    assert_eq!(halves.len(), whole.len(), "{preset}: episodes");
    assert!(halves == whole, "{preset}: the resumed episodes differ from the run in one go");
    let (second, whole) = (std::fs::read(d.join("second.json")).unwrap(), std::fs::read(d.join("whole.json")).unwrap());
    assert!(second == whole, "{preset}: the resumed agent differs from the run in one go");
    if common::deep_budget(preset).is_some() {
        let replay = |stem: &str| std::fs::read(d.join(format!("{stem}.replay"))).unwrap();
        assert!(replay("second") == replay("whole"), "{preset}: the resumed replay memory differs");
    }
}

for_every_preset!(check);

#[test]
fn a_resume_takes_its_seed_from_the_file_and_refuses_a_missing_one() {
    let out = pamdp(&["train", "--resume", "agent.json", "--seed", "3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--seed"), "{}", String::from_utf8_lossy(&out.stderr));
    let out = pamdp(&["train", "--resume", "no-such-agent.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-agent.json"));
}

#[test]
fn an_experiments_saved_agent_resumes_where_its_run_ended() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let experiment = |name: &str, episodes: u64| {
        let config = d.join(format!("{name}.toml"));
        let text = format!("name = \"{name}\"\npreset = \"goal-qpamdp-mpdqn\"\nruns = 1\nepisodes = {episodes}\n");
        std::fs::write(&config, text).unwrap();
        let out_dir = d.join(name);
        let out = pamdp(&["run", config.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--save-agents"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        out_dir
    };
    let short = experiment("short", 4100);
    let long = experiment("long", 4400);
    let agent = short.join("agents/run-000.json");
    train(d, "resumed", &["--resume", agent.to_str().unwrap()], 300);
    let resumed = rows(&d.join("resumed.csv"));
    let long_rows = rows(&long.join("runs/run-000.csv"));
    let ran = rows(&short.join("runs/run-000.csv")).len();
    assert!(!resumed.is_empty() && ran + resumed.len() == long_rows.len(), "{ran} + {} episodes", resumed.len());
    assert!(resumed == long_rows[ran..], "the resumed episodes are those of the longer run");
}

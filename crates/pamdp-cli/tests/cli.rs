//! The `pamdp` binary end to end: replay against the bundled golden files, its error
//! reporting, bench-env and demo.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pamdp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamdp")).args(args).output().expect("the pamdp binary runs")
}

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/golden").join(name)
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn replay_check_passes_on_the_bundled_golden_files() {
    for (name, domain) in [("goal.jsonl", "goal"), ("platform.jsonl", "platform")] {
        let out = pamdp(&["replay", golden(name).to_str().unwrap(), "--check"]);
        let stdout = text(&out.stdout);
        assert!(out.status.success(), "{name}: {stdout}{}", text(&out.stderr));
        assert!(stdout.contains(&format!("{domain}: 120/120 episodes match")), "{stdout}");
        assert!(stdout.contains("RESULT: PASS"));
    }
}

#[test]
fn replay_check_passes_on_the_later_domains_recordings_and_names_a_difference() {
    let envs = ["Moving-v0", "Sliding-v0", "HardGoal", "CatchPoint", "HardMove-n4", "HardMove-n6", "HardMove-n8"];
    for env in envs.into_iter().chain(["HardMove-n10"]) {
        let file = golden(&format!("hybrid/{env}.jsonl.gz"));
        let out = pamdp(&["replay", file.to_str().unwrap(), "--check"]);
        let stdout = text(&out.stdout);
        assert!(out.status.success(), "{env}: {stdout}{}", text(&out.stderr));
        assert!(stdout.contains(&format!("{env}: 60/60 episodes match")), "{stdout}");
        assert!(stdout.contains("tolerance (later domains): 1e-9") && stdout.contains("RESULT: PASS"), "{stdout}");
    }
    // One reward of the first episode moved by 1e-6: over the tolerance, named with its place.
    let recorded = gunzip(&golden("hybrid/CatchPoint.jsonl.gz"));
    let mut episode: serde_json::Value = serde_json::from_str(recorded.lines().next().unwrap()).unwrap();
    let reward = episode["steps"][0]["reward"].as_f64().unwrap();
    episode["steps"][0]["reward"] = serde_json::json!(reward + 1e-6);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("changed.jsonl");
    std::fs::write(&path, format!("{episode}\n")).unwrap();
    let out = pamdp(&["replay", path.to_str().unwrap(), "--check"]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("CatchPoint: 0/1 episodes match; first mismatch: line 1"), "{stdout}");
    assert!(stdout.contains("step 0 reward: expected") && stdout.contains("RESULT: FAIL"), "{stdout}");
}

#[test]
fn replay_writes_the_later_domains_candidates_in_the_recordings_layout() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("hm.jsonl");
    let file = golden("hybrid/HardMove-n6.jsonl.gz");
    let out = pamdp(&["replay", file.to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let replayed = std::fs::read_to_string(&out_path).unwrap();
    let recorded = gunzip(&file);
    assert_eq!(replayed.lines().count(), 60);
    for (mine, theirs) in replayed.lines().zip(recorded.lines()) {
        let (mine, theirs): (serde_json::Value, serde_json::Value) =
            (serde_json::from_str(mine).unwrap(), serde_json::from_str(theirs).unwrap());
        assert_eq!((&mine["env"], &mine["seed"]), (&theirs["env"], &theirs["seed"]));
        let steps = mine["steps"].as_array().unwrap();
        assert_eq!(steps.len(), theirs["steps"].as_array().unwrap().len());
        for key in ["action", "params", "obs", "reward", "terminated", "truncated", "state"] {
            assert!(steps.iter().all(|s| s.get(key).is_some()), "{key}");
        }
    }
}

/// The text of a gzipped file.
fn gunzip(path: &Path) -> String {
    let mut text = String::new();
    flate2::read::GzDecoder::new(std::fs::File::open(path).unwrap()).read_to_string(&mut text).unwrap();
    text
}

#[test]
fn replay_writes_one_line_per_episode_in_the_golden_layout() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("platform.out.jsonl");
    let out = pamdp(&["replay", golden("platform.jsonl").to_str().unwrap(), "-o", out_path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let replayed = std::fs::read_to_string(&out_path).unwrap();
    let expected = std::fs::read_to_string(golden("platform.jsonl")).unwrap();
    assert_eq!(replayed.lines().count(), 120);
    for (line, theirs) in replayed.lines().zip(expected.lines()) {
        let step_text = &line[line.find("\"steps\":[{").unwrap()..];
        let positions: Vec<usize> = ["action", "params", "state", "obs", "frames", "reward", "terminal", "truncated"]
            .iter()
            .map(|key| step_text.find(&format!("\"{key}\":")).unwrap())
            .collect();
        assert!(positions.is_sorted(), "step fields out of order: {step_text:.200}");
        let ours: serde_json::Value = serde_json::from_str(line).unwrap();
        let theirs: serde_json::Value = serde_json::from_str(theirs).unwrap();
        assert_eq!(ours["domain"], "platform");
        assert_eq!(ours["n_steps"], theirs["n_steps"]);
        assert_eq!(ours["outcome"], theirs["outcome"]);
        // Platform replays bit for bit, and the numbers are written in shortest round-trip
        // form, so every value read back is the reference's exact f64.
        for (a, b) in ours["steps"].as_array().unwrap().iter().zip(theirs["steps"].as_array().unwrap()) {
            for field in ["state", "obs", "params"] {
                let bits = |v: &serde_json::Value| -> Vec<u64> {
                    v[field].as_array().unwrap().iter().map(|x| x.as_f64().unwrap().to_bits()).collect()
                };
                assert_eq!(bits(a), bits(b), "{field}");
            }
            assert_eq!(a["reward"].as_f64().unwrap().to_bits(), b["reward"].as_f64().unwrap().to_bits());
        }
    }
}

#[test]
fn a_malformed_line_is_reported_with_its_number_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let first = std::fs::read_to_string(golden("platform.jsonl")).unwrap().lines().next().unwrap().to_owned();
    let cases = [
        (first[..first.len() / 2].to_owned(), "line 2: field `"),
        (first.replacen("\"action\":0", "\"action\":\"run\"", 1), "line 2: field `steps[0].action`: invalid type"),
        (first.replacen("\"domain\":\"platform\"", "\"domain\":\"golf\"", 1), "field `domain`: unknown variant `golf`"),
    ];
    for (bad, message) in cases {
        let path = dir.path().join("bad.jsonl");
        std::fs::write(&path, format!("{first}\n{bad}\n")).unwrap();
        let out = pamdp(&["replay", path.to_str().unwrap(), "-o", dir.path().join("o.jsonl").to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "one readable line: {stderr}");
        assert!(stderr.starts_with("error: ") && stderr.contains(message), "'{stderr}' should contain '{message}'");
    }
}

#[test]
fn replay_reports_noise_that_does_not_fit() {
    let dir = tempfile::tempdir().unwrap();
    let first = std::fs::read_to_string(golden("platform.jsonl")).unwrap().lines().next().unwrap().to_owned();
    let mut episode: serde_json::Value = serde_json::from_str(&first).unwrap();
    let noise = episode["steps"][0]["noise"].as_array_mut().unwrap();
    noise.pop();
    episode["steps"][0].as_object_mut().unwrap().remove("noise_tags");
    let path = dir.path().join("short.jsonl");
    std::fs::write(&path, serde_json::to_string(&episode).unwrap()).unwrap();
    let out = pamdp(&["replay", path.to_str().unwrap(), "--check"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("line 1: step 0: replay noise ran dry"), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("RESULT: FAIL"));
}

#[test]
fn a_missing_file_is_a_readable_error() {
    let out = pamdp(&["replay", "no/such/file.jsonl"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).starts_with("error: cannot open no/such/file.jsonl"), "{}", text(&out.stderr));
}

#[test]
fn bench_env_prints_one_json_object() {
    for domain in ["goal", "platform"] {
        let out = pamdp(&["bench-env", "--domain", domain, "--variant", "original", "--seconds", "0.2", "--seed", "3"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let report: serde_json::Value = serde_json::from_str(text(&out.stdout).trim()).unwrap();
        assert_eq!(report["domain"], domain);
        assert_eq!(report["variant"], "original");
        for key in
            ["episodes", "decisions", "frames", "episodes_per_second", "decisions_per_second", "frames_per_second"]
        {
            assert!(report[key].as_f64().unwrap() > 0.0, "{key}: {report}");
        }
        assert!(report["seconds"].as_f64().unwrap() >= 0.2);
    }
}

#[test]
fn unknown_names_are_refused_readably() {
    let out = pamdp(&["bench-env", "--domain", "soccer"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown domain 'soccer': expected one of goal, platform"));
    let out = pamdp(&["bench-env", "--domain", "goal", "--variant", "gym"]);
    assert!(text(&out.stderr).contains("unknown variant 'gym'"));
    let out = pamdp(&["bench-env", "--domain", "goal", "--seconds", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--seconds must be a positive number"));
}

#[test]
fn demo_summarises_every_domain_and_variant() {
    let out = pamdp(&["demo", "--episodes", "50"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for row in [
        "goal        gym-port",
        "goal        original",
        "platform    gym-port",
        "platform    original",
        "moving      -",
        "sliding     -",
        "hard-goal   -",
        "catch-point -",
        "hard-move   n=4",
        "hard-move   n=10",
    ] {
        assert!(stdout.contains(row), "{stdout}");
    }
}

#[test]
fn a_missing_file_is_named_once_with_its_reason() {
    for args in
        [&["run", "/nonexistent/x.toml"][..], &["render", "--agent", "/nonexistent/a.json", "--out", "/tmp/unused"]]
    {
        let out = pamdp(args);
        assert_eq!(out.status.code(), Some(2));
        let stderr = text(&out.stderr);
        assert_eq!(stderr.matches("No such file or directory").count(), 1, "{stderr}");
        assert!(stderr.starts_with("error: /nonexistent/"), "{stderr}");
    }
}

/// Output into a pipe whose reader has gone (`pamdp presets | head -1`) ends the process as
/// SIGPIPE ends any Unix tool: no panic, no backtrace (it did panic before).
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::os::unix::process::ExitStatusExt;
    let mut child = Command::new(env!("CARGO_BIN_EXE_pamdp"))
        .args(["presets"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.signal(), Some(13), "{:?}", out.status);
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

/// A replay file with a line longer than the 64 MiB limit is refused with the line's number,
/// before the line is buffered whole.
#[test]
fn a_replay_line_beyond_the_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.jsonl");
    let file = std::fs::File::create(&path).unwrap();
    file.set_len((64 << 20) + 10).unwrap();
    let out = pamdp(&["replay", path.to_str().unwrap(), "--check"]);
    assert!(!out.status.success());
    let stderr = text(&out.stderr);
    assert!(stderr.contains("cannot read line 1") && stderr.contains("longer than 67108864 bytes"), "{stderr}");
}

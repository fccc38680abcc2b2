//! Golden replay: every bundled reference episode (`data/golden/*.jsonl`, copied from the
//! shared golden set: both domains, both variants, recorded and zero noise) replays within
//! 1e-6 on state, obs, reward and params, exactly on frames, terminal, truncated and outcome,
//! and consumes exactly the recorded noise draws of every step.
//!
//! `PAMDP_GOLDEN_DIR` points the test at another directory holding `goal.jsonl` and
//! `platform.jsonl` (e.g. a held-out set).

use std::path::PathBuf;

use pamdp_domains::replay::{Tolerance, compare, parse_episode, replay};

fn golden_file(name: &str) -> PathBuf {
    let dir = std::env::var_os("PAMDP_GOLDEN_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/golden"));
    dir.join(name)
}

fn replay_file(name: &str, expected_episodes: usize) {
    let path = golden_file(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut failures = Vec::new();
    let mut episodes = 0;
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let golden = parse_episode(line, i + 1).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        episodes += 1;
        let result = replay(&golden);
        let problem = match (&result.error, compare(&result.episode, &golden, Tolerance::default())) {
            (Some(err), _) => Some(err.to_string()),
            (None, Err(mismatch)) => Some(mismatch.to_string()),
            (None, Ok(())) => None,
        };
        if let Some(problem) = problem {
            failures.push(format!(
                "line {} ({} {} {} seed {:?}): {problem}",
                i + 1,
                golden.variant,
                serde_json::to_string(&golden.noise_mode).unwrap(),
                golden.policy.as_deref().unwrap_or("?"),
                golden.seed
            ));
        }
    }
    if std::env::var_os("PAMDP_GOLDEN_DIR").is_none() {
        assert_eq!(episodes, expected_episodes, "{name}: bundled episode count");
    }
    assert!(failures.is_empty(), "{name}: {}/{episodes} episodes mismatch:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn goal_golden_episodes_replay_exactly() {
    replay_file("goal.jsonl", 120);
}

#[test]
fn platform_golden_episodes_replay_exactly() {
    replay_file("platform.jsonl", 120);
}

//! Golden replay: every bundled reference episode (`data/golden/*.jsonl`: both domains, both
//! variants, recorded and zero noise) replays within 1e-6 on state, obs, reward and params,
//! exactly on frames, terminal, truncated and outcome, and consumes exactly the recorded noise
//! draws of every step.
//!
//! `PAMDP_GOLDEN_DIR` points the test at another directory holding `goal.jsonl` and
//! `platform.jsonl` (e.g. a held-out set): then every line of those files must be an episode that
//! replays, and there must be at least one.

use std::path::PathBuf;

use pamdp_core::Tolerance;
use pamdp_domains::Domain;
use pamdp_domains::replay::{GoldenCheck, parse_episode};

fn replay_file(domain: Domain, bundled_episodes: usize) {
    let external = std::env::var_os("PAMDP_GOLDEN_DIR").map(PathBuf::from);
    let dir = external.clone().unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/golden"));
    let path = dir.join(format!("{domain}.jsonl"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut check = GoldenCheck::new(Tolerance::TRAJECTORIES);
    let mut lines = 0;
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let golden = parse_episode(line, i + 1).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(golden.domain, domain, "{}: line {} is not a {domain} episode", path.display(), i + 1);
        check.check(i + 1, &golden);
        lines += 1;
    }
    match external {
        None => assert_eq!(check.episodes(), bundled_episodes, "{}: the bundled episodes", path.display()),
        Some(_) => assert!(check.episodes() > 0, "{}: no episodes", path.display()),
    }
    let failures: Vec<&str> = check.failures().iter().map(|f| f.message.as_str()).collect();
    assert!(check.passed(), "{}: {}/{} episodes fail:\n{}", path.display(), failures.len(), lines, failures.join("\n"));
}

#[test]
fn goal_golden_episodes_replay_exactly() {
    replay_file(Domain::Goal, 120);
}

#[test]
fn platform_golden_episodes_replay_exactly() {
    replay_file(Domain::Platform, 120);
}

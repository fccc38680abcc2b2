//! Checking golden files: every episode replayed and compared with what the reference recorded,
//! tallied per domain — what `pamdp replay --check` prints and the golden tests assert.

use std::collections::BTreeMap;

use pamdp_core::Tolerance;

use super::compare::compare;
use super::format::GoldenEpisode;
use super::run::{Replay, replay};
use crate::variant::Domain;

/// The episodes of one domain checked so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Tally {
    /// Episodes checked.
    pub episodes: usize,
    /// Episodes that replayed to the end and matched every recorded value.
    pub matching: usize,
}

/// An episode that did not replay to the end, or differed from its recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// The 1-based line of the episode in its file.
    pub line: usize,
    /// Its domain.
    pub domain: Domain,
    /// The episode (variant, noise mode, policy, seed) and the first problem.
    pub message: String,
}

/// Accumulates the checks of golden episodes.
#[derive(Debug, Clone, PartialEq)]
pub struct GoldenCheck {
    tolerance: Tolerance,
    tallies: BTreeMap<Domain, Tally>,
    failures: Vec<Failure>,
}

impl GoldenCheck {
    /// An empty check comparing numbers within `tolerance`.
    pub fn new(tolerance: Tolerance) -> Self {
        Self { tolerance, tallies: BTreeMap::new(), failures: Vec::new() }
    }

    /// The tolerance.
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// Replays `golden` (line `line` of its file), compares it and counts it; returns the replay.
    pub fn check(&mut self, line: usize, golden: &GoldenEpisode) -> Replay {
        let result = replay(golden);
        let problem = match (&result.error, compare(&result.episode, golden, self.tolerance)) {
            (Some(err), _) => Some(err.to_string()),
            (None, Err(mismatch)) => Some(mismatch.to_string()),
            (None, Ok(())) => None,
        };
        let tally = self.tallies.entry(golden.domain).or_default();
        tally.episodes += 1;
        match problem {
            None => tally.matching += 1,
            Some(problem) => self.failures.push(Failure {
                line,
                domain: golden.domain,
                message: format!(
                    "line {line} ({} {} noise, policy {}, seed {}): {problem}",
                    golden.variant,
                    serde_json::to_value(golden.noise_mode)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_owned))
                        .unwrap_or_default(),
                    golden.policy.as_deref().unwrap_or("?"),
                    golden.seed.map_or_else(|| "?".to_owned(), |s| s.to_string()),
                ),
            }),
        }
        result
    }

    /// The tallies, by domain.
    pub fn tallies(&self) -> impl Iterator<Item = (Domain, Tally)> + '_ {
        self.tallies.iter().map(|(d, t)| (*d, *t))
    }

    /// The episodes checked, over all domains.
    pub fn episodes(&self) -> usize {
        self.tallies.values().map(|t| t.episodes).sum()
    }

    /// Every failure, in file order.
    pub fn failures(&self) -> &[Failure] {
        &self.failures
    }

    /// The first failure of `domain`.
    pub fn first_failure(&self, domain: Domain) -> Option<&Failure> {
        self.failures.iter().find(|f| f.domain == domain)
    }

    /// Whether at least one episode was checked and every one matched.
    pub fn passed(&self) -> bool {
        self.episodes() > 0 && self.failures.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::parse_episode;

    const EPISODE: &str = r#"{"domain":"platform","variant":"gym-port","noise_mode":"zero","initial_state":{"state":[0,40,0,0,230,-30,730,-30]},"steps":[{"action":0,"params_in":[30],"frames":20,"reward":0.06520289855072464}]}"#;

    #[test]
    fn matching_and_differing_episodes_are_tallied() {
        let mut check = GoldenCheck::new(Tolerance::TRAJECTORIES);
        assert!(!check.passed(), "nothing checked is not a pass");
        check.check(1, &parse_episode(EPISODE, 1).unwrap());
        assert!(check.passed());
        check.check(2, &parse_episode(&EPISODE.replace("\"frames\":20", "\"frames\":21"), 2).unwrap());
        assert!(!check.passed());
        assert_eq!(check.tallies().collect::<Vec<_>>(), [(Domain::Platform, Tally { episodes: 2, matching: 1 })]);
        let failure = check.first_failure(Domain::Platform).unwrap();
        assert_eq!(failure.line, 2);
        assert!(
            failure.message.starts_with("line 2 (gym-port zero noise, policy ?, seed ?): step 0 field frames"),
            "{}",
            failure.message
        );
    }
}

//! The training-episode budget and how an algorithm's schedule stops at it (`algorithms.md` §2).

use serde::{Deserialize, Serialize};

/// How a schedule of phases meets the episode budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BudgetRule {
    /// Exactly the budget: every phase is cut off when the budget is used up. An eNAC batch
    /// cut short still counts its rollouts as training episodes but updates nothing (the run
    /// ends there). The default: learning curves of equal length.
    #[default]
    Exact,
    /// MPDQN's loop (§2 notes): a Sarsa phase ends early once the count *exceeds* the budget,
    /// and the run stops after the first eNAC update at which it exceeds it, so a run
    /// overshoots by up to N_roll + 1 episodes (a 20 000 budget gives 20 050).
    Overshoot,
}

/// The budget and the number of training episodes run so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    episodes: u64,
    used: u64,
    rule: BudgetRule,
    stopped: bool,
}

impl Budget {
    /// A fresh budget of `episodes` training episodes.
    pub fn new(episodes: u64, rule: BudgetRule) -> Self {
        Self { episodes, used: 0, rule, stopped: false }
    }

    /// The budget.
    pub fn episodes(&self) -> u64 {
        self.episodes
    }

    /// The training episodes run so far.
    pub fn used(&self) -> u64 {
        self.used
    }

    /// The rule.
    pub fn rule(&self) -> BudgetRule {
        self.rule
    }

    pub(crate) fn count_one(&mut self) {
        self.used += 1;
    }

    /// Ends the budget now, whatever is left: no further episode starts, and a batch cut
    /// short updates nothing (the caller asked training to stop).
    pub fn stop(&mut self) {
        self.stopped = true;
    }

    /// Whether [`Budget::stop`] ended it.
    pub fn stopped(&self) -> bool {
        self.stopped
    }

    /// Whether another episode may start (always, under `Overshoot`, until stopped).
    pub fn may_start(&self) -> bool {
        if self.stopped {
            return false;
        }
        match self.rule {
            BudgetRule::Exact => self.used < self.episodes,
            BudgetRule::Overshoot => true,
        }
    }

    /// Whether the budget is used up: `used ≥ budget` (`Exact`) or `used > budget`
    /// (`Overshoot`), or stopped.
    pub fn exhausted(&self) -> bool {
        if self.stopped {
            return true;
        }
        match self.rule {
            BudgetRule::Exact => self.used >= self.episodes,
            BudgetRule::Overshoot => self.used > self.episodes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_stops_at_the_budget_and_overshoot_after_it() {
        let mut exact = Budget::new(2, BudgetRule::Exact);
        let mut over = Budget::new(2, BudgetRule::Overshoot);
        for _ in 0..2 {
            assert!(exact.may_start() && !exact.exhausted());
            exact.count_one();
            over.count_one();
        }
        assert!(!exact.may_start() && exact.exhausted());
        assert!(over.may_start() && !over.exhausted());
        over.count_one();
        assert!(over.exhausted());
    }

    #[test]
    fn a_stopped_budget_starts_nothing_under_either_rule() {
        for rule in [BudgetRule::Exact, BudgetRule::Overshoot] {
            let mut budget = Budget::new(10, rule);
            budget.count_one();
            budget.stop();
            assert!(budget.stopped() && !budget.may_start() && budget.exhausted(), "{rule:?}");
            assert_eq!(budget.used(), 1);
        }
    }
}

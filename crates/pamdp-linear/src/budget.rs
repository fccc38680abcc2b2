//! How a run meets its episode budget (`docs/algorithms.md` §2.4): the one place that decides,
//! before every training episode, whether the run goes on, ends, or (under MPDQN's rule) cuts the
//! Sarsa phase in progress short. The algorithms' schedules know nothing of budgets.

use serde::{Deserialize, Serialize};

/// How a schedule of phases meets the episode budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BudgetRule {
    /// Exactly the budget: the run ends when it has had the budget's episodes, wherever the
    /// schedule stands. An eNAC batch left incomplete has updated nothing. The default: learning
    /// curves of equal length.
    #[default]
    Exact,
    /// MPDQN's loop: once the count *exceeds* the budget, a Sarsa phase in progress ends, and the
    /// run ends after the next eNAC update, so a run overshoots by up to N_roll + 1 episodes (a
    /// 20 000 budget gives 20 050).
    Overshoot,
}

/// Where a schedule stands, as far as the budget rule needs to know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Position {
    /// The next episode would be a Sarsa(λ) learning episode.
    pub in_sarsa_phase: bool,
    /// The last episode completed an eNAC update.
    pub just_updated: bool,
}

/// What the run does before its next training episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Decision {
    /// Play the next episode of the schedule.
    Continue,
    /// End the Sarsa phase in progress, then play the next episode (MPDQN's rule).
    EndSarsaPhase,
    /// The run has met its budget.
    Stop,
}

impl BudgetRule {
    /// The decision before the next episode, after `used` training episodes of a run with
    /// budget `budget`.
    pub(crate) fn decide(self, used: u64, budget: u64, position: Position) -> Decision {
        match self {
            BudgetRule::Exact if used >= budget => Decision::Stop,
            BudgetRule::Exact => Decision::Continue,
            BudgetRule::Overshoot if used <= budget => Decision::Continue,
            BudgetRule::Overshoot if position.just_updated => Decision::Stop,
            BudgetRule::Overshoot if position.in_sarsa_phase => Decision::EndSarsaPhase,
            BudgetRule::Overshoot => Decision::Continue,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SARSA: Position = Position { in_sarsa_phase: true, just_updated: false };
    const ROLLOUT: Position = Position { in_sarsa_phase: false, just_updated: false };
    const UPDATED: Position = Position { in_sarsa_phase: false, just_updated: true };

    #[test]
    fn exact_stops_at_the_budget_wherever_the_schedule_stands() {
        for position in [SARSA, ROLLOUT, UPDATED] {
            assert_eq!(BudgetRule::Exact.decide(9, 10, position), Decision::Continue);
            assert_eq!(BudgetRule::Exact.decide(10, 10, position), Decision::Stop);
        }
    }

    #[test]
    fn overshoot_ends_sarsa_phases_and_stops_after_an_update_past_the_budget() {
        for position in [SARSA, ROLLOUT, UPDATED] {
            assert_eq!(BudgetRule::Overshoot.decide(10, 10, position), Decision::Continue);
        }
        assert_eq!(BudgetRule::Overshoot.decide(11, 10, SARSA), Decision::EndSarsaPhase);
        assert_eq!(BudgetRule::Overshoot.decide(11, 10, ROLLOUT), Decision::Continue);
        assert_eq!(BudgetRule::Overshoot.decide(11, 10, UPDATED), Decision::Stop);
    }
}

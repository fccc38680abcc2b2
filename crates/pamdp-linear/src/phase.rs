//! The parts of the paper's algorithms a training episode can belong to.

use serde::{Deserialize, Serialize};

/// Which part of an algorithm a training episode belonged to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Q-PAMDP's initial Sarsa(λ) episodes (N_init).
    Init,
    /// An eNAC rollout (Q-PAMDP's P-phase, or direct eNAC policy search).
    Enac,
    /// Q-PAMDP's re-learn Sarsa(λ) episodes (N_relearn).
    Relearn,
    /// An episode of the fixed-parameter Sarsa(λ) baseline.
    FixedSarsa,
}

impl Phase {
    /// Every phase.
    pub const ALL: [Phase; 4] = [Phase::Init, Phase::Enac, Phase::Relearn, Phase::FixedSarsa];

    /// Every phase's label, in the order of [`Phase::ALL`].
    pub const LABELS: [&'static str; 4] = ["init", "enac", "relearn", "fixed-sarsa"];

    /// The phase's label in records and CSV files: `init`, `enac`, `relearn` or `fixed-sarsa`.
    pub const fn as_str(self) -> &'static str {
        Self::LABELS[self as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_the_serde_names() {
        for phase in Phase::ALL {
            assert_eq!(serde_json::to_value(phase).unwrap(), phase.as_str());
        }
    }
}

//! The seed tree of an experiment: master seed → run → training env, agent, evaluation env, by
//! the fixed mixer `pamdp_core::seed::derive_seed`. A run's seeds depend only on the master seed
//! and the run's index, so its results do not depend on `--jobs` or `--shard`.

use pamdp_core::seed::derive_seed;
use serde::{Deserialize, Serialize};

/// The seeds of one run. Run `i` of an experiment equals `pamdp train --seed <seed>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSeeds {
    /// The run's index.
    pub run: usize,
    /// The run's seed, `derive_seed(master, "run", i)`.
    pub seed: u64,
    /// The training environment's noise, `derive_seed(seed, "env", 0)`.
    pub env: u64,
    /// The agent's exploration, `derive_seed(seed, "agent", 0)`.
    pub agent: u64,
    /// The evaluation environment's noise, `derive_seed(seed, "eval-env", 0)`.
    pub eval_env: u64,
}

impl RunSeeds {
    /// The seeds of run `run` under the master seed `master`.
    pub fn new(master: u64, run: usize) -> Self {
        let seed = derive_seed(master, "run", run as u64);
        Self::from_run_seed(run, seed)
    }

    /// The seeds derived from a run's own seed (as `pamdp train --seed` does).
    pub fn from_run_seed(run: usize, seed: u64) -> Self {
        Self {
            run,
            seed,
            env: derive_seed(seed, "env", 0),
            agent: derive_seed(seed, "agent", 0),
            eval_env: derive_seed(seed, "eval-env", 0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_get_distinct_fixed_seeds() {
        let a = RunSeeds::new(7, 0);
        assert_eq!(a, RunSeeds::new(7, 0));
        assert_ne!(a.seed, RunSeeds::new(7, 1).seed);
        assert_ne!(a.seed, RunSeeds::new(8, 0).seed);
        assert!(a.env != a.agent && a.agent != a.eval_env && a.env != a.eval_env);
        assert_eq!(RunSeeds::from_run_seed(0, a.seed), a);
    }
}

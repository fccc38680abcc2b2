//! The seeds every run of an experiment records in its manifest: the run's own seed and the
//! streams derived from it ([`pamdp_agents::Seeds`]). A run's seeds depend only on the master
//! seed and the run's index, so its results do not depend on `--jobs` or `--shard`.

use pamdp_agents::Seeds;
use serde::{Deserialize, Serialize};

/// The seeds of one run, as the manifest lists them. Run `i` of an experiment equals
/// `pamdp train --seed <seed>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSeeds {
    /// The run's index.
    pub run: usize,
    /// The run's seed, `derive_seed(master, "run", i)`.
    pub seed: u64,
    /// The training environment's noise.
    pub env: u64,
    /// The learner's exploration.
    pub agent: u64,
    /// The evaluation environment's noise.
    pub eval_env: u64,
}

impl RunSeeds {
    /// The seeds of run `run` under the master seed `master`.
    pub fn new(master: u64, run: usize) -> Self {
        let seeds = Seeds::of_run(master, run);
        Self { run, seed: seeds.seed, env: seeds.env, agent: seeds.agent, eval_env: seeds.eval_env }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_manifest_lists_the_seed_tree_of_each_run() {
        let run = RunSeeds::new(7, 3);
        let tree = Seeds::of_run(7, 3);
        assert_eq!(
            (run.run, run.seed, run.env, run.agent, run.eval_env),
            (3, tree.seed, tree.env, tree.agent, tree.eval_env)
        );
        assert_eq!(Seeds::new(run.seed), tree, "run i is `pamdp train --seed <its seed>`");
    }
}

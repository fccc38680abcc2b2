//! The seed tree of a training run: one seed → the streams of the training environment, the
//! learner's exploration, the evaluation environment and sampled actions outside training, by the
//! fixed mixer [`derive_seed`]. Run `i` of an experiment with master seed `m` has the seed
//! `derive_seed(m, "run", i)`, which is what `pamdp train --seed` takes, so an experiment's run is
//! the same whatever `--jobs` or `--shard`.

use pamdp_core::seed::derive_seed;

/// The seeds of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seeds {
    /// The run's seed.
    pub seed: u64,
    /// The training environment's noise, `derive_seed(seed, "env", 0)`.
    pub env: u64,
    /// The learner's exploration, `derive_seed(seed, "agent", 0)`.
    pub agent: u64,
    /// The evaluation environment's noise, `derive_seed(seed, "eval-env", 0)`.
    pub eval_env: u64,
    /// Actions sampled outside training (e.g. Python's `predict(deterministic=False)`),
    /// `derive_seed(seed, "predict", 0)`.
    pub sampling: u64,
}

impl Seeds {
    /// The seeds derived from a run's own seed.
    pub fn new(seed: u64) -> Self {
        Self {
            seed,
            env: derive_seed(seed, "env", 0),
            agent: derive_seed(seed, "agent", 0),
            eval_env: derive_seed(seed, "eval-env", 0),
            sampling: derive_seed(seed, "predict", 0),
        }
    }

    /// The seeds of run `run` of an experiment with master seed `master`.
    pub fn of_run(master: u64, run: usize) -> Self {
        Self::new(derive_seed(master, "run", run as u64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_get_distinct_fixed_seeds() {
        let a = Seeds::of_run(7, 0);
        assert_eq!(a, Seeds::of_run(7, 0));
        assert_ne!(a.seed, Seeds::of_run(7, 1).seed);
        assert_ne!(a.seed, Seeds::of_run(8, 0).seed);
        let streams = [a.env, a.agent, a.eval_env, a.sampling];
        assert!(streams.iter().enumerate().all(|(i, s)| !streams[..i].contains(s)), "{streams:?}");
        assert_eq!(Seeds::new(a.seed), a);
    }
}

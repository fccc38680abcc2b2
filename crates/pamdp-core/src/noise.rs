//! The one door through which a simulator receives randomness.
//!
//! A domain asks only for unit draws — a uniform `U ∈ [0, 1)` and a standard normal `Z` — and
//! maps them itself as `low + (high − low)·U` and `loc + scale·Z`, exactly as numpy does. That
//! is what makes recorded reference trajectories replayable (`docs/domains.md` §4.1): [`LiveNoise`]
//! draws from a seeded generator, [`ReplayNoise`] returns recorded draws and checks that each
//! step consumes exactly what was recorded, and [`ZeroNoise`] gives the noise-free dynamics
//! (`U = 0.5` makes every symmetric uniform exactly 0, `Z = 0`).

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::error::NoiseError;
use crate::seed::{Rng, rng_from_seed};

/// A source of unit draws for a simulator.
pub trait Noise {
    /// A uniform draw `U ∈ [0, 1)`.
    fn unit_uniform(&mut self) -> f64;
    /// A standard normal draw `Z ~ N(0, 1)`.
    fn std_normal(&mut self) -> f64;
    /// Restarts the stream from `seed` (a no-op for sources that are not generators).
    fn reseed(&mut self, seed: u64);
    /// Called by the environment at the end of every step: a replay source checks here that
    /// the step consumed exactly its recorded draws. Live and zero sources always succeed.
    fn end_step(&mut self) -> Result<(), NoiseError> {
        Ok(())
    }
    /// Where a generator-backed stream stands, so that it can be continued elsewhere with
    /// [`Noise::restore`] (`None` for sources that are not generators).
    fn snapshot(&self) -> Option<NoiseState> {
        None
    }
    /// Continues the stream from `state`; false (and nothing changed) for sources that are not
    /// generators.
    fn restore(&mut self, _state: &NoiseState) -> bool {
        false
    }
}

/// The complete state of a [`LiveNoise`] stream (xoshiro256++'s 256 bits), as saved agents record
/// it so that a resumed training session draws exactly what an uninterrupted one would.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct NoiseState(Rng);

/// Draws from a seeded [`Rng`] (xoshiro256++): the source of every live run.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveNoise {
    rng: Rng,
}

impl LiveNoise {
    /// A stream started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { rng: rng_from_seed(seed) }
    }
}

impl Noise for LiveNoise {
    #[inline]
    fn unit_uniform(&mut self) -> f64 {
        self.rng.random()
    }

    #[inline]
    fn std_normal(&mut self) -> f64 {
        crate::normal::std_normal(&mut self.rng)
    }

    fn reseed(&mut self, seed: u64) {
        self.rng = rng_from_seed(seed);
    }

    fn snapshot(&self) -> Option<NoiseState> {
        Some(NoiseState(self.rng.clone()))
    }

    fn restore(&mut self, state: &NoiseState) -> bool {
        self.rng = state.0.clone();
        true
    }
}

/// The noise-free source: `U = 0.5` and `Z = 0` for every draw (the golden files' `zero` mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ZeroNoise;

impl Noise for ZeroNoise {
    #[inline]
    fn unit_uniform(&mut self) -> f64 {
        0.5
    }

    #[inline]
    fn std_normal(&mut self) -> f64 {
        0.0
    }

    fn reseed(&mut self, _seed: u64) {}
}

/// Recorded draws, one list per environment step, returned in order.
///
/// The source does not know whether a draw is uniform or normal: it returns the next recorded
/// value for either request. When a step asks for more draws than were recorded it returns
/// neutral values (0.5, 0) and [`Noise::end_step`] reports [`NoiseError::Exhausted`]; when a
/// step leaves draws unused, `end_step` reports [`NoiseError::LeftOver`]. Either way the step
/// moves on to the next recorded list. Draws made by `reset` count towards the first step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReplayNoise {
    steps: Vec<Vec<f64>>,
    step: usize,
    used: usize,
    requested: usize,
}

impl ReplayNoise {
    /// A source that replays `steps[i]` during the `i`-th step.
    pub fn new(steps: Vec<Vec<f64>>) -> Self {
        Self { steps, step: 0, used: 0, requested: 0 }
    }

    /// The index of the step now being replayed.
    pub fn current_step(&self) -> usize {
        self.step
    }

    #[inline]
    fn next(&mut self, neutral: f64) -> f64 {
        self.requested += 1;
        match self.steps.get(self.step).and_then(|draws| draws.get(self.used)) {
            Some(&draw) => {
                self.used += 1;
                draw
            }
            None => neutral,
        }
    }
}

impl Noise for ReplayNoise {
    #[inline]
    fn unit_uniform(&mut self) -> f64 {
        self.next(0.5)
    }

    #[inline]
    fn std_normal(&mut self) -> f64 {
        self.next(0.0)
    }

    fn reseed(&mut self, _seed: u64) {}

    fn end_step(&mut self) -> Result<(), NoiseError> {
        let step = self.step;
        let recorded = self.steps.get(step).map_or(0, Vec::len);
        let (used, requested) = (self.used, self.requested);
        self.step += 1;
        self.used = 0;
        self.requested = 0;
        if requested > recorded {
            Err(NoiseError::Exhausted { step, requested, recorded })
        } else if used < recorded {
            Err(NoiseError::LeftOver { step, used, recorded })
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_noise_makes_symmetric_uniforms_exactly_zero() {
        let mut noise = ZeroNoise;
        let r = 0.1_f64;
        let u = noise.unit_uniform();
        assert_eq!((-r) + (r - (-r)) * u, 0.0);
        assert_eq!(noise.std_normal(), 0.0);
        assert_eq!(noise.end_step(), Ok(()));
    }

    #[test]
    fn live_noise_is_determined_by_its_seed() {
        let draw = |seed| {
            let mut noise = LiveNoise::new(seed);
            [noise.unit_uniform(), noise.std_normal(), noise.unit_uniform()]
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
        let mut noise = LiveNoise::new(1);
        let first = noise.unit_uniform();
        noise.unit_uniform();
        noise.reseed(1);
        assert_eq!(noise.unit_uniform(), first);
    }

    #[test]
    fn a_restored_live_stream_continues_where_its_snapshot_was_taken() {
        let mut noise = LiveNoise::new(5);
        noise.unit_uniform();
        let state = noise.snapshot().unwrap();
        let json = serde_json::to_string(&state).unwrap();
        let ahead = [noise.unit_uniform(), noise.std_normal()];
        let mut other = LiveNoise::new(99);
        assert!(other.restore(&serde_json::from_str(&json).unwrap()));
        assert_eq!([other.unit_uniform(), other.std_normal()], ahead);
        assert_eq!(ZeroNoise.snapshot(), None);
        assert!(!ReplayNoise::default().restore(&state));
    }

    #[test]
    fn live_uniforms_lie_in_the_unit_interval() {
        let mut noise = LiveNoise::new(3);
        for _ in 0..10_000 {
            let u = noise.unit_uniform();
            assert!((0.0..1.0).contains(&u));
            assert!(noise.std_normal().is_finite());
        }
    }

    #[test]
    fn replay_returns_recorded_draws_in_order() {
        let mut noise = ReplayNoise::new(vec![vec![0.25, -1.5], vec![0.75]]);
        assert_eq!(noise.unit_uniform(), 0.25);
        assert_eq!(noise.std_normal(), -1.5);
        assert_eq!(noise.end_step(), Ok(()));
        assert_eq!(noise.current_step(), 1);
        assert_eq!(noise.unit_uniform(), 0.75);
        assert_eq!(noise.end_step(), Ok(()));
    }

    #[test]
    fn replay_reports_a_dry_stream() {
        let mut noise = ReplayNoise::new(vec![vec![0.25]]);
        noise.unit_uniform();
        assert_eq!(noise.unit_uniform(), 0.5, "a dry stream answers with the neutral draw");
        assert_eq!(noise.std_normal(), 0.0);
        assert_eq!(noise.end_step(), Err(NoiseError::Exhausted { step: 0, requested: 3, recorded: 1 }));
        noise.unit_uniform();
        assert_eq!(
            noise.end_step(),
            Err(NoiseError::Exhausted { step: 1, requested: 1, recorded: 0 }),
            "steps beyond the recording have no draws"
        );
    }

    #[test]
    fn replay_reports_left_over_draws() {
        let mut noise = ReplayNoise::new(vec![vec![0.1, 0.2, 0.3], vec![]]);
        noise.unit_uniform();
        let err = noise.end_step().unwrap_err();
        assert_eq!(err, NoiseError::LeftOver { step: 0, used: 1, recorded: 3 });
        assert!(err.to_string().contains("left over"));
        assert_eq!(noise.end_step(), Ok(()), "an empty recorded step with no draws is fine");
    }
}

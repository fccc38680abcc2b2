//! Exploration as cycraig/MP-DQN does it (`docs/deep.md` §2.2): the per-episode ε schedule,
//! Ornstein–Uhlenbeck parameter noise and the action selection of the agents' `act()`.
//!
//! All randomness goes through [`Draws`], so the selection can be driven by the project's
//! generator ([`pamdp_core::seed::Rng`]) or by recorded draws. The networks are plugged in by a
//! closure ([`select_pdqn`]) or by their outputs ([`select_paddpg`]).
//!
//! Draw order per `act()` call, as in the reference: one uniform draw always (evaluation
//! included); if it is below ε, the exploration draw (P-DQN family: one action index; PA-DDPG:
//! one uniform per discrete action); then, if the noise is on, one OU step (one standard normal
//! per parameter dimension, all P dimensions).

use rand::RngExt;
use thiserror::Error;

/// The source of exploration randomness (the reference's `np_random` calls).
pub trait Draws {
    /// A uniform draw in `[0, 1)`.
    fn uniform(&mut self) -> f64;
    /// A uniform index in `0..n` (`n > 0`).
    fn index(&mut self, n: usize) -> usize;
    /// A standard normal draw.
    fn normal(&mut self) -> f64;
}

impl<D: Draws + ?Sized> Draws for &mut D {
    #[inline]
    fn uniform(&mut self) -> f64 {
        (**self).uniform()
    }
    #[inline]
    fn index(&mut self, n: usize) -> usize {
        (**self).index(n)
    }
    #[inline]
    fn normal(&mut self) -> f64 {
        (**self).normal()
    }
}

/// The project's generator (xoshiro256++). Its stream is not numpy's: runs are reproducible,
/// not draw-for-draw equal to the reference.
impl Draws for pamdp_core::seed::Rng {
    #[inline]
    fn uniform(&mut self) -> f64 {
        self.random::<f64>()
    }
    #[inline]
    fn index(&mut self, n: usize) -> usize {
        self.random_range(0..n)
    }
    #[inline]
    fn normal(&mut self) -> f64 {
        pamdp_core::normal::std_normal(self)
    }
}

/// The linear per-episode ε schedule: after `e` completed episodes,
/// `ε = initial − (initial − final_value)·(e/episodes)` while `e < episodes`, then `final_value`
/// (float64, in this order of operations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpsilonSchedule {
    /// ε of the first episode.
    pub initial: f64,
    /// ε from episode `episodes` on.
    pub final_value: f64,
    /// The number of episodes over which ε decreases.
    pub episodes: u64,
}

impl EpsilonSchedule {
    /// The reference scripts' schedule (all four): 1 → 0.01 over 1000 episodes.
    pub const REFERENCE: EpsilonSchedule = EpsilonSchedule { initial: 1.0, final_value: 0.01, episodes: 1000 };

    /// ε after `completed_episodes` calls of the agent's `end_episode()`.
    pub fn value(&self, completed_episodes: u64) -> f64 {
        if completed_episodes < self.episodes {
            self.initial - (self.initial - self.final_value) * (completed_episodes as f64 / self.episodes as f64)
        } else {
            self.final_value
        }
    }
}

/// An Ornstein–Uhlenbeck process over P dimensions, in float64:
/// `X ← X + (θ·(μ − X) + σ·Z)` with `Z` one standard normal per dimension, `X₀ = μ`.
///
/// The reference's defaults are μ = 0, θ = 0.15 and σ = 1e-4 ([`new`](Self::new)). Its agents
/// never reset the process, not even between episodes; [`reset`](Self::reset) exists for other
/// uses.
#[derive(Debug, Clone, PartialEq)]
pub struct OrnsteinUhlenbeck {
    mu: f64,
    theta: f64,
    sigma: f64,
    x: Vec<f64>,
}

impl OrnsteinUhlenbeck {
    /// The reference's default mean.
    pub const MU: f64 = 0.0;
    /// The reference's default mean reversion.
    pub const THETA: f64 = 0.15;
    /// The reference's (hard-coded) noise scale.
    pub const SIGMA: f64 = 0.0001;

    /// The process over `dim` dimensions with the reference's μ, θ and σ.
    pub fn new(dim: usize) -> Self {
        Self::with_params(dim, Self::MU, Self::THETA, Self::SIGMA)
    }

    /// The process over `dim` dimensions with the given μ, θ and σ, started at μ.
    pub fn with_params(dim: usize, mu: f64, theta: f64, sigma: f64) -> Self {
        Self { mu, theta, sigma, x: vec![mu; dim] }
    }

    /// The number of dimensions.
    pub fn dim(&self) -> usize {
        self.x.len()
    }

    /// The current state X (the last sample).
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Overwrites the state (e.g. to continue a saved run).
    ///
    /// # Errors
    /// [`ExploreError::NoiseDim`] if `x` has the wrong length.
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), ExploreError> {
        if x.len() != self.x.len() {
            return Err(ExploreError::NoiseDim { noise: self.x.len(), params: x.len() });
        }
        self.x.copy_from_slice(x);
        Ok(())
    }

    /// Puts the state back to μ.
    pub fn reset(&mut self) {
        self.x.fill(self.mu);
    }

    /// One step of the process (one normal draw per dimension, in order); returns the new state.
    pub fn sample(&mut self, draws: &mut (impl Draws + ?Sized)) -> &[f64] {
        for x in &mut self.x {
            let dx = self.theta * (self.mu - *x) + self.sigma * draws.normal();
            *x += dx;
        }
        &self.x
    }
}

/// Action selection given inputs that do not fit together.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ExploreError {
    /// The offsets are not a non-decreasing list starting at 0 and ending at P, of at least two
    /// entries.
    #[error("parameter offsets must rise from 0 to the parameter count {params}, with at least one action")]
    BadOffsets {
        /// The parameter count P.
        params: usize,
    },
    /// The noise process has a different dimension than the parameters.
    #[error("the noise has {noise} dimensions but there are {params} parameters")]
    NoiseDim {
        /// The noise dimension.
        noise: usize,
        /// The parameter count.
        params: usize,
    },
    /// The greedy choice is not an action.
    #[error("the greedy choice {index} is not an action (there are {actions})")]
    GreedyOutOfRange {
        /// The index returned.
        index: usize,
        /// The number of actions.
        actions: usize,
    },
    /// PA-DDPG's action scores do not have one entry per action.
    #[error("{scores} action scores for {actions} actions")]
    ScoreCount {
        /// The number of scores.
        scores: usize,
        /// The number of actions.
        actions: usize,
    },
}

fn check_offsets(offsets: &[usize], params: usize) -> Result<usize, ExploreError> {
    let ok = offsets.len() >= 2
        && offsets[0] == 0
        && offsets[offsets.len() - 1] == params
        && offsets.windows(2).all(|w| w[0] <= w[1]);
    if ok { Ok(offsets.len() - 1) } else { Err(ExploreError::BadOffsets { params }) }
}

fn check_noise(ou: Option<&OrnsteinUhlenbeck>, params: usize) -> Result<(), ExploreError> {
    match ou {
        Some(ou) if ou.dim() != params => Err(ExploreError::NoiseDim { noise: ou.dim(), params }),
        _ => Ok(()),
    }
}

/// Advances the noise and adds its chosen-slot entries to the float32 parameters: the reference
/// adds the float64 noise in place into the float32 array, i.e. `f32(f64(x) + n)`.
fn add_noise(
    draws: &mut (impl Draws + ?Sized),
    ou: &mut OrnsteinUhlenbeck,
    offsets: &[usize],
    k: usize,
    params: &mut [f32],
) {
    let slot = offsets[k]..offsets[k + 1];
    let n = ou.sample(draws);
    for (x, &n) in params[slot.clone()].iter_mut().zip(&n[slot]) {
        *x = (f64::from(*x) + n) as f32;
    }
}

/// The index of the first maximum; a NaN counts as the maximum (numpy's and torch's `argmax`).
///
/// # Panics
/// If `values` is empty.
pub fn argmax<T: PartialOrd + Copy>(values: &[T]) -> usize {
    assert!(!values.is_empty(), "argmax of nothing");
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if v.partial_cmp(&v).is_none() {
            return i;
        }
        if v > values[best] {
            best = i;
        }
    }
    best
}

/// The P-DQN family's `act()` (P-DQN, MP-DQN, SP-DQN) after the parameter network has written
/// all P parameters into `params`.
///
/// One uniform draw `u`. If `u < epsilon`, the action is a uniform index draw over the
/// `offsets.len() − 1` actions and the parameters stay the network's (the reference's default
/// with OU noise on); otherwise it is `greedy(params)` (the Q-network's first argmax, on the
/// noise-free parameters). Then, if `ou` is given, one OU step is drawn and its entries for the
/// chosen action's slot `offsets[k]..offsets[k+1]` are added to `params` (the other slots keep
/// the network's values). Evaluation passes `epsilon = 0` and no noise (the uniform is still
/// drawn). Returns the action; `params` is then what the reference stores in replay.
///
/// The reference's non-default mode without OU noise (exploratory parameters redrawn from
/// numpy's global generator) is not covered.
///
/// # Errors
/// [`ExploreError::BadOffsets`], [`ExploreError::NoiseDim`] or
/// [`ExploreError::GreedyOutOfRange`]; nothing is drawn for the first two.
pub fn select_pdqn(
    epsilon: f64,
    draws: &mut (impl Draws + ?Sized),
    ou: Option<&mut OrnsteinUhlenbeck>,
    offsets: &[usize],
    params: &mut [f32],
    greedy: impl FnOnce(&[f32]) -> usize,
) -> Result<usize, ExploreError> {
    let actions = check_offsets(offsets, params.len())?;
    check_noise(ou.as_deref(), params.len())?;
    let k = if draws.uniform() < epsilon {
        draws.index(actions)
    } else {
        let k = greedy(params);
        if k >= actions {
            return Err(ExploreError::GreedyOutOfRange { index: k, actions });
        }
        k
    };
    if let Some(ou) = ou {
        add_noise(draws, ou, offsets, k, params);
    }
    Ok(k)
}

/// PA-DDPG's `act()` after the actor has written its action scores into `scores` (A values)
/// and its parameters into `params` (P values).
///
/// One uniform draw `u`. If `u < epsilon`, the scores are replaced by A uniform draws; the
/// reference keeps those as float64, so the action is the first argmax of the float64 draws,
/// and `scores` receives their float32 values (what the replay memory stores). Otherwise the
/// action is the first argmax of the actor's scores. Then, if `ou` is given, one OU step is
/// drawn and added to the chosen action's parameter slot, as in [`select_pdqn`].
///
/// # Errors
/// [`ExploreError::BadOffsets`], [`ExploreError::ScoreCount`] or [`ExploreError::NoiseDim`];
/// nothing is drawn then.
pub fn select_paddpg(
    epsilon: f64,
    draws: &mut (impl Draws + ?Sized),
    ou: Option<&mut OrnsteinUhlenbeck>,
    offsets: &[usize],
    scores: &mut [f32],
    params: &mut [f32],
) -> Result<usize, ExploreError> {
    let actions = check_offsets(offsets, params.len())?;
    if scores.len() != actions {
        return Err(ExploreError::ScoreCount { scores: scores.len(), actions });
    }
    check_noise(ou.as_deref(), params.len())?;
    let k = if draws.uniform() < epsilon {
        let (mut best, mut best_value) = (0, f64::NEG_INFINITY);
        for (i, s) in scores.iter_mut().enumerate() {
            let u = draws.uniform();
            *s = u as f32;
            if u > best_value {
                (best, best_value) = (i, u);
            }
        }
        best
    } else {
        argmax(scores)
    };
    if let Some(ou) = ou {
        add_noise(draws, ou, offsets, k, params);
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pamdp_core::seed::rng_from_seed;

    #[test]
    fn argmax_takes_the_first_maximum_and_nan_wins() {
        assert_eq!(argmax(&[1.0f32, 3.0, 3.0, 2.0]), 1);
        assert_eq!(argmax(&[1.0f64, f64::NAN, 5.0]), 1);
        assert_eq!(argmax(&[-1.0f32]), 0);
    }

    /// Draws that give one recorded value per kind, for hand-built cases.
    struct Fixed {
        u: f64,
        z: f64,
    }

    impl Draws for Fixed {
        fn uniform(&mut self) -> f64 {
            self.u
        }
        fn index(&mut self, _n: usize) -> usize {
            0
        }
        fn normal(&mut self) -> f64 {
            self.z
        }
    }

    #[test]
    fn the_noise_is_added_in_float64_then_rounded_once() {
        // n = 2⁻²⁴ + 2⁻⁵⁰: 1 + n lies just above the midpoint between 1 and the next float32,
        // so the float64 sum rounds up; rounding n to float32 first (2⁻²⁴) would land exactly on
        // the midpoint and round to even, i.e. to 1.
        let n = 2f64.powi(-24) + 2f64.powi(-50);
        let mut ou = OrnsteinUhlenbeck::with_params(1, 0.0, 0.0, 1.0);
        let mut params = [1.0f32];
        let k = select_pdqn(0.0, &mut Fixed { u: 0.5, z: n }, Some(&mut ou), &[0, 1], &mut params, |_| 0).unwrap();
        assert_eq!(k, 0);
        assert_eq!(params[0], 1.0 + f32::EPSILON);
        assert_eq!(1.0f32 + n as f32, 1.0, "the single-precision sum would differ");
    }

    #[test]
    fn schedule_ends_at_its_final_value() {
        let s = EpsilonSchedule::REFERENCE;
        assert_eq!(s.value(0), 1.0);
        assert_eq!(s.value(1000), 0.01);
        assert_eq!(s.value(u64::MAX), 0.01);
        let flat = EpsilonSchedule { initial: 0.3, final_value: 0.3, episodes: 0 };
        assert_eq!(flat.value(0), 0.3);
    }

    #[test]
    fn bad_inputs_are_refused_before_drawing() {
        let mut rng = rng_from_seed(1);
        let mut twin = rng.clone();
        let mut p = [0.0f32; 3];
        assert_eq!(
            select_pdqn(1.0, &mut rng, None, &[0, 1, 2], &mut p, |_| 0),
            Err(ExploreError::BadOffsets { params: 3 })
        );
        let mut ou = OrnsteinUhlenbeck::new(2);
        assert_eq!(
            select_pdqn(1.0, &mut rng, Some(&mut ou), &[0, 1, 2, 3], &mut p, |_| 0),
            Err(ExploreError::NoiseDim { noise: 2, params: 3 })
        );
        let mut scores = [0.0f32; 2];
        assert_eq!(
            select_paddpg(1.0, &mut rng, None, &[0, 1, 2, 3], &mut scores, &mut p),
            Err(ExploreError::ScoreCount { scores: 2, actions: 3 })
        );
        assert_eq!(rng.uniform(), twin.uniform(), "nothing was drawn");
        assert_eq!(
            select_pdqn(0.0, &mut rng, None, &[0, 1, 2, 3], &mut p, |_| 3),
            Err(ExploreError::GreedyOutOfRange { index: 3, actions: 3 })
        );
    }

    #[test]
    fn live_draws_are_in_range_and_the_noise_touches_only_the_chosen_slot() {
        let mut rng = rng_from_seed(7);
        let mut ou = OrnsteinUhlenbeck::with_params(4, 0.0, 0.15, 0.5);
        for _ in 0..200 {
            let u = rng.uniform();
            assert!((0.0..1.0).contains(&u));
            assert!(rng.index(3) < 3);
            let mut p = [0.25f32; 4];
            let k = select_pdqn(0.5, &mut rng, Some(&mut ou), &[0, 2, 3, 4], &mut p, |_| 1).unwrap();
            let slot = [0..2, 2..3, 3..4][k].clone();
            for (i, &v) in p.iter().enumerate() {
                assert_eq!(v != 0.25, slot.contains(&i), "parameter {i}, action {k}");
            }
        }
    }
}

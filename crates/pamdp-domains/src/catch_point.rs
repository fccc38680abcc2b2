//! HyAR's Catch Point (Li et al., ICLR 2022, after Fan et al. 2019; `docs/hybrid-domains.md` §3) on
//! the particle world of [`crate::particle`]: move in a direction, or try to catch the landmark.
//!
//! Both actions take one parameter p, nominally in [-1, 1] and never clipped, read as the
//! angle `θ = p·π` measured from +y. *Move* pushes with `F = (2 sin θ, 2 cos θ)`; *catch* pushes
//! with nothing (the agent drifts). Every step costs the squared distance d² to the landmark; a
//! catch within 0.2 earns `20 − d²` and ends the episode (`caught`); a catch farther away counts
//! as a failure. After 11 failures every later step returns exactly 0, which also ends the
//! episode (`exhausted`), as HyAR's loop ends it on a reward of 0. The 25th step truncates.

use std::f64::consts::PI;

use pamdp_core::{BoxSpace, EnvError, ParamAction, ParamActionSpace};

use crate::particle::{Ending, Particle, ParticleTask, REACH2};

/// The index of *move*.
pub const MOVE: usize = 0;
/// The index of *catch*.
pub const CATCH: usize = 1;
/// The force of a move.
const FORCE_GAIN: f64 = 2.0;
/// Failed catches allowed: the step after the 11th failure returns 0.
const CATCH_BUDGET: u32 = 10;
/// The reward of a successful catch before the distance is subtracted.
const CATCH_REWARD: f64 = 20.0;
/// HyAR's loop: the episode ends on a reward above this (a catch).
const SUCCESS_ABOVE: f64 = 4.0;
/// HyAR's loop: the 25th step ends the episode.
const MAX_STEPS: u32 = 25;

/// Catch Point's task state: the failed catches so far (`valid_time` in the reference).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CatchPoint {
    failures: u32,
    extra: [f64; 1],
}

impl CatchPoint {
    /// A task with no failed catches.
    pub fn new() -> Self {
        Self::default()
    }

    /// The failed catches so far.
    pub fn failures(&self) -> u32 {
        self.failures
    }

    fn set_failures(&mut self, failures: u32) {
        self.failures = failures;
        self.extra = [f64::from(failures)];
    }
}

impl ParticleTask for CatchPoint {
    fn name(&self) -> &'static str {
        "catch-point"
    }

    fn action_space(&self) -> ParamActionSpace {
        let angle = || BoxSpace::new(vec![-1.0], vec![1.0]).expect("valid bounds");
        ParamActionSpace::new([("move", angle()), ("catch", angle())]).expect("valid action space")
    }

    fn max_steps(&self) -> u32 {
        MAX_STEPS
    }

    fn extra_state(&self) -> &[f64] {
        &self.extra
    }

    fn set_extra_state(&mut self, domain: &'static str, extra: &[f64]) -> Result<(), EnvError> {
        let v = extra[0];
        if !(v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX)) {
            return Err(EnvError::InvalidState {
                domain,
                field: "valid_time",
                value: v,
                reason: "must be a whole number ≥ 0",
            });
        }
        self.set_failures(v as u32);
        Ok(())
    }

    fn reset(&mut self) {
        self.set_failures(0);
    }

    fn force(&self, action: &ParamAction) -> [f64; 2] {
        if action.index == MOVE {
            let (sin, cos) = libm::sincos(action.params[0] * PI);
            [sin * FORCE_GAIN, cos * FORCE_GAIN]
        } else {
            [0.0, 0.0]
        }
    }

    fn reward(&mut self, action: &ParamAction, particle: &Particle) -> (f64, Option<Ending>) {
        let dist2 = particle.dist2();
        let reward = if self.failures > CATCH_BUDGET {
            0.0
        } else if action.index == CATCH && dist2 <= REACH2 {
            -(dist2 - CATCH_REWARD)
        } else {
            if action.index == CATCH {
                self.set_failures(self.failures + 1);
            }
            -dist2
        };
        let ending = if reward > SUCCESS_ABOVE {
            Some(Ending { label: "caught", success: true, terminated: true })
        } else if reward == 0.0 {
            Some(Ending { label: "exhausted", success: false, terminated: true })
        } else {
            None
        };
        (reward, ending)
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::{Env, ReplayNoise, ZeroNoise};

    use super::*;
    use crate::particle::ParticleEnv;

    #[test]
    fn the_documented_first_move_of_golden_episode_zero() {
        let draws = vec![0.943327444852578, 0.4198999163909526, 0.6765093731915678, 0.1505784437632779];
        let mut env = ParticleEnv::new(CatchPoint::new(), ReplayNoise::new(vec![draws]));
        env.reset(None);
        assert_eq!(&env.state()[..2], &[0.886654889705156, -0.16020016721809482]);
        assert_eq!(&env.state()[4..6], &[0.3530187463831356, -0.6988431124734442]);
        let step = env.step(&ParamAction::new(MOVE, vec![-0.48011596543871304])).unwrap();
        assert_eq!(step.reward, -0.5553449764462124);
        // numpy's sine differs from libm's in the last bit here (the reference's SIMD sine).
        let want = [0.8666938989492122, -0.15895162885619898, -0.1996099075594382, 0.012485383618958339];
        for (got, want) in env.state()[..4].iter().zip(want) {
            assert!((got - want).abs() <= 1e-16, "{got} vs {want}");
        }
    }

    #[test]
    fn eleven_failed_catches_then_zero_ends_the_episode() {
        let mut env = ParticleEnv::new(CatchPoint::new(), ZeroNoise);
        env.reset_to(&[0.0, 0.0, 0.0, 0.0, 0.9, 0.0, 0.0]).unwrap();
        for failure in 1..=11 {
            let step = env.step(&ParamAction::new(CATCH, vec![0.0])).unwrap();
            assert!(step.reward < 0.0 && !step.done(), "failure {failure}");
        }
        assert_eq!(env.task().failures(), 11);
        let step = env.step(&ParamAction::new(MOVE, vec![0.5])).unwrap();
        assert_eq!((step.reward, step.terminated), (0.0, true));
        assert_eq!(env.outcome().map(|o| o.label), Some("exhausted"));
    }

    #[test]
    fn a_catch_within_reach_scores_and_the_25th_step_truncates() {
        let mut env = ParticleEnv::new(CatchPoint::new(), ZeroNoise);
        env.reset_to(&[0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.0]).unwrap();
        let step = env.step(&ParamAction::new(CATCH, vec![3.0])).unwrap();
        assert_eq!((step.reward, step.terminated), (-(0.02 - 20.0), true));
        assert_eq!(env.outcome().map(|o| (o.label, o.success)), Some(("caught", true)));
        env.reset_to(&[0.0, 0.0, 0.0, 0.0, 5.0, 5.0, 0.0]).unwrap();
        for t in 1..=25 {
            let step = env.step(&ParamAction::new(MOVE, vec![-1.0])).unwrap();
            assert_eq!((step.truncated, step.terminated), (t == 25, false), "step {t}");
        }
        assert_eq!(env.outcome().map(|o| o.label), Some("timeout"));
    }

    #[test]
    fn bad_states_and_actions_are_refused() {
        let mut env = ParticleEnv::new(CatchPoint::new(), ZeroNoise);
        assert!(matches!(env.reset_to(&[0.0; 6]), Err(EnvError::StateLength { expected: 7, .. })));
        let bad = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5];
        assert!(matches!(env.reset_to(&bad), Err(EnvError::InvalidState { field: "valid_time", .. })));
        env.reset_to(&[0.0; 7]).unwrap();
        assert!(matches!(env.step(&ParamAction::new(CATCH, vec![f64::INFINITY])), Err(EnvError::Action(_))));
        assert!(matches!(env.step(&ParamAction::new(2, vec![0.0])), Err(EnvError::Action(_))));
    }
}

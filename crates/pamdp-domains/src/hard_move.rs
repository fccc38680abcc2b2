//! HyAR's Hard Move (Li et al., ICLR 2022; `docs/hybrid-domains.md` §3) on the particle world of
//! [`crate::particle`]: n actuators evenly spaced in direction, 2ⁿ discrete actions, each
//! switching a subset of them on, with one continuous strength a.
//!
//! Actuator j points along `(round₃ cos(2πj/n), round₃ sin(2πj/n))` (rounded to three decimals,
//! half to even). Action k switches on actuator j when bit `n − 1 − j` of k is set (the least
//! significant bit is the *last* actuator). Its motion is the sum of its actuators' directions
//! divided by the longest such sum over all actions; the force is `2·a·motion` (a not clipped:
//! a negative strength pushes backwards). Every step costs the squared distance d² to the
//! landmark; within 0.2 the reward is `20 − d²` and the episode ends (`reached`, also when the
//! agent is only passing through); the 30th step truncates.

use std::f64::consts::PI;

use pamdp_core::{BoxSpace, EnvError, ParamAction, ParamActionSpace, ParamError};

use crate::particle::{Ending, Particle, ParticleTask, REACH2};

/// The numbers of actuators HyAR evaluates; others from 1 to [`MAX_ACTUATORS`] work too.
pub const PAPER_ACTUATORS: [u32; 4] = [4, 6, 8, 10];
/// The most actuators (2¹² = 4096 discrete actions).
pub const MAX_ACTUATORS: u32 = 12;
/// The force per unit strength.
const FORCE_GAIN: f64 = 2.0;
/// The reward within reach before the distance is subtracted.
const REACH_REWARD: f64 = 20.0;
/// HyAR's loop: the episode ends on a reward above this.
const SUCCESS_ABOVE: f64 = 4.0;
/// HyAR's loop: the 30th step ends the episode.
const MAX_STEPS: u32 = 30;

/// Hard Move with its actuator table.
#[derive(Debug, Clone, PartialEq)]
pub struct HardMove {
    n_actuators: u32,
    /// The longest sum of actuator directions over all actions.
    max_dist: f64,
    /// `motion[k]` of every action k.
    motion: Vec<[f64; 2]>,
}

impl HardMove {
    /// Hard Move with `n_actuators` actuators (1 to [`MAX_ACTUATORS`]).
    pub fn new(n_actuators: u32) -> Result<Self, ParamError> {
        if !(1..=MAX_ACTUATORS).contains(&n_actuators) {
            return Err(ParamError::new(
                "n_actuators",
                format!("must be from 1 to {MAX_ACTUATORS}, not {n_actuators}"),
            ));
        }
        let n = n_actuators as usize;
        let movement: Vec<[f64; 2]> = (0..n)
            .map(|j| {
                let angle = j as f64 * (2.0 * PI / n as f64);
                [round3(libm::cos(angle)), round3(libm::sin(angle))]
            })
            .collect();
        let raw: Vec<[f64; 2]> = (0..1usize << n)
            .map(|k| {
                let active = (0..n).filter(|&j| k >> (n - 1 - j) & 1 == 1);
                active.fold([0.0, 0.0], |sum, j| [sum[0] + movement[j][0], sum[1] + movement[j][1]])
            })
            .collect();
        let max_dist = raw.iter().map(|r| libm::sqrt(r[0] * r[0] + r[1] * r[1])).fold(0.0, f64::max);
        let motion = raw.iter().map(|r| [r[0] / max_dist, r[1] / max_dist]).collect();
        Ok(Self { n_actuators, max_dist, motion })
    }

    /// The number of actuators n.
    pub fn n_actuators(&self) -> u32 {
        self.n_actuators
    }

    /// The longest sum of actuator directions over all actions, by which they are divided.
    pub fn max_dist(&self) -> f64 {
        self.max_dist
    }

    /// The normalised motion of action k.
    pub fn motion(&self, k: usize) -> [f64; 2] {
        self.motion[k]
    }
}

/// numpy's `around(v, 3)`: `rint(v·1000)/1000`, halves to even.
fn round3(v: f64) -> f64 {
    libm::rint(v * 1000.0) / 1000.0
}

impl ParticleTask for HardMove {
    fn name(&self) -> &'static str {
        "hard-move"
    }

    fn action_space(&self) -> ParamActionSpace {
        let n = self.n_actuators as usize;
        let actions = (0..self.motion.len()).map(|k| {
            let bits: String = (0..n).map(|j| if k >> (n - 1 - j) & 1 == 1 { '1' } else { '0' }).collect();
            (format!("move-{bits}"), BoxSpace::new(vec![-1.0], vec![1.0]).expect("valid bounds"))
        });
        ParamActionSpace::new(actions).expect("valid action space")
    }

    fn max_steps(&self) -> u32 {
        MAX_STEPS
    }

    fn set_extra_state(&mut self, _domain: &'static str, _extra: &[f64]) -> Result<(), EnvError> {
        Ok(())
    }

    fn reset(&mut self) {}

    fn force(&self, action: &ParamAction) -> [f64; 2] {
        let (m, a) = (self.motion[action.index], action.params[0]);
        [(m[0] * a) * FORCE_GAIN, (m[1] * a) * FORCE_GAIN]
    }

    fn reward(&mut self, _action: &ParamAction, particle: &Particle) -> (f64, Option<Ending>) {
        let dist2 = particle.dist2();
        let reward = if dist2 <= REACH2 { -(dist2 - REACH_REWARD) } else { -dist2 };
        let ending = (reward > SUCCESS_ABOVE).then_some(Ending { label: "reached", success: true, terminated: true });
        (reward, ending)
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::{Env, ReplayNoise, ZeroNoise};

    use super::*;
    use crate::particle::ParticleEnv;

    #[test]
    fn the_documented_tables_and_bit_order() {
        let four = HardMove::new(4).unwrap();
        assert_eq!(four.motion(3), [-0.7071067811865475, -0.7071067811865475]);
        assert_eq!(four.motion(8), [1.0 / std::f64::consts::SQRT_2, 0.0]);
        assert_eq!(four.motion(0), [0.0, 0.0]);
        let documented = [(4, std::f64::consts::SQRT_2), (6, 2.0), (8, 2.6129286251254547), (10, 3.236368953008912)];
        for (n, max_dist) in documented {
            let task = HardMove::new(n).unwrap();
            assert!((task.max_dist() - max_dist).abs() <= 4e-16, "n = {n}: {} vs {max_dist}", task.max_dist());
            let longest = task.motion.iter().map(|m| libm::sqrt(m[0] * m[0] + m[1] * m[1])).fold(0.0, f64::max);
            assert!((longest - 1.0).abs() < 1e-15, "n = {n}: longest motion {longest}");
            assert_eq!(task.motion.len(), 1 << n);
        }
        assert_eq!(four.action_space().name(1), Some("move-0001"));
    }

    #[test]
    fn the_documented_first_step_of_golden_episode_zero() {
        let draws = vec![0.7188285264458613, 0.22123604375923545, 0.16844455115318946, 0.12145495706734155];
        let mut env = ParticleEnv::new(HardMove::new(4).unwrap(), ReplayNoise::new(vec![draws]));
        env.reset(None);
        assert_eq!(&env.state()[..2], &[0.4376570528917225, -0.5575279124815291]);
        let step = env.step(&ParamAction::new(3, vec![1.0])).unwrap();
        assert_eq!(step.reward, -1.2151362521439295);
        let raw = env.state();
        assert_eq!(&raw[..4], &[0.42351491726799156, -0.57167004810526, -0.1414213562373095, -0.1414213562373095]);
    }

    #[test]
    fn reaching_ends_the_episode_and_the_30th_step_truncates() {
        let mut env = ParticleEnv::new(HardMove::new(6).unwrap(), ZeroNoise);
        env.reset_to(&[0.0, 0.0, 0.0, 0.0, 0.1, 0.0]).unwrap();
        let step = env.step(&ParamAction::new(0, vec![0.0])).unwrap();
        assert_eq!((step.reward, step.terminated), (-(0.010000000000000002 - 20.0), true));
        env.reset_to(&[0.0, 0.0, 0.0, 0.0, 3.0, 3.0]).unwrap();
        for t in 1..=30 {
            let step = env.step(&ParamAction::new(0, vec![0.0])).unwrap();
            assert_eq!(step.truncated, t == 30);
        }
        assert!(HardMove::new(0).is_err() && HardMove::new(13).is_err());
    }
}

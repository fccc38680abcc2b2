//! The one-agent particle world of HyAR's Catch Point and Hard Move (Li et al., ICLR 2022; a
//! trimmed copy of the multi-agent particle environment; `docs/hybrid-domains.md` §3): an agent of
//! mass 1 and a fixed landmark on the plane, no collisions, no motor noise.
//!
//! A step pushes the agent with the task's force F: `v ← 0.75·v`, `v ← v + F·0.1`,
//! `p ← p + 0.1·v`; the observation is `[v_x, v_y, L_x − p_x, L_y − p_y]`. A reset draws four
//! units: the agent's position, then the landmark's, each uniform on [-1, 1]². The task
//! ([`ParticleTask`]) defines the actions, the force, the reward and the endings.

use pamdp_core::{BoxSpace, Env, EnvError, Noise, NoiseState, Outcome, ParamAction, ParamActionSpace, Step};

use crate::state_values::check_state_values;

/// The time step.
const DT: f64 = 0.1;
/// What is left of the velocity after one step's damping (1 − 0.25).
const KEEP: f64 = 1.0 - 0.25;
/// The agent's mass.
const MASS: f64 = 1.0;
/// The squared distance within which the agent is at the landmark: `0.2**2` as the reference
/// computes it (0.04000000000000001).
pub const REACH2: f64 = 0.2 * 0.2;

/// The largest parameter magnitude a step accepts. The references do not clip: Hard Move's force
/// grows with the parameter and Catch Point's angle `x·π` overflows near 5.7e307, so a finite but
/// huge parameter would turn the state, the reward or the observation into infinities or NaN.
/// Within ±1e6 every value of an episode stays finite (HyAR's agents give parameters in [-1, 1]).
pub const PARAM_LIMIT: f64 = 1e6;

/// The length of the observation.
pub const OBS_DIM: usize = 4;
/// The largest raw state: `[p_x, p_y, v_x, v_y, L_x, L_y]` and the task's own values.
const MAX_STATE_DIM: usize = 8;

/// The physical state: the agent's position and velocity and the landmark's position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    /// The agent's position `p`.
    pub pos: [f64; 2],
    /// The agent's velocity `v`.
    pub vel: [f64; 2],
    /// The landmark's position `L` (it never moves).
    pub landmark: [f64; 2],
}

impl Particle {
    /// One step under the force `force`.
    fn push(&mut self, force: [f64; 2]) {
        for ((v, p), f) in self.vel.iter_mut().zip(&mut self.pos).zip(force) {
            *v *= KEEP;
            *v += (f / MASS) * DT;
            *p += *v * DT;
        }
    }

    /// The squared distance from the agent to the landmark.
    pub fn dist2(&self) -> f64 {
        let (dx, dy) = (self.pos[0] - self.landmark[0], self.pos[1] - self.landmark[1]);
        dx * dx + dy * dy
    }

    fn observation(&self) -> [f64; OBS_DIM] {
        [self.vel[0], self.vel[1], self.landmark[0] - self.pos[0], self.landmark[1] - self.pos[1]]
    }
}

/// How an episode of a particle task ended, in the golden files' words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ending {
    /// `caught`, `exhausted`, `reached` or `timeout`.
    pub label: &'static str,
    /// Whether it is the task's success.
    pub success: bool,
    /// Whether the dynamics ended it (`terminated`) rather than the step limit.
    pub terminated: bool,
}

/// A task on the particle world: its actions, force, reward and endings.
pub trait ParticleTask {
    /// The domain's name.
    fn name(&self) -> &'static str;
    /// The parameterized action space.
    fn action_space(&self) -> ParamActionSpace;
    /// The decisions after which an episode is truncated.
    fn max_steps(&self) -> u32;
    /// The values the task keeps beside the particle, appended to the raw state.
    fn extra_state(&self) -> &[f64] {
        &[]
    }
    /// Sets the task's own values from the raw state's tail (`extra_state` layout).
    fn set_extra_state(&mut self, domain: &'static str, extra: &[f64]) -> Result<(), EnvError>;
    /// Starts an episode.
    fn reset(&mut self);
    /// The force of a well-formed `action`.
    fn force(&self, action: &ParamAction) -> [f64; 2];
    /// The reward of `action` after the push, and whether it ended the episode.
    fn reward(&mut self, action: &ParamAction, particle: &Particle) -> (f64, Option<Ending>);
}

/// A particle task with the randomness of `N`.
#[derive(Debug, Clone)]
pub struct ParticleEnv<T, N> {
    task: T,
    noise: N,
    particle: Particle,
    steps: u32,
    obs: [f64; OBS_DIM],
    raw: [f64; MAX_STATE_DIM],
    raw_len: usize,
    executed: [f64; 1],
    running: bool,
    ending: Option<Ending>,
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
}

impl<T: ParticleTask, N: Noise> ParticleEnv<T, N> {
    /// A fresh environment; no episode runs until `reset`.
    pub fn new(task: T, noise: N) -> Self {
        let inf = f64::INFINITY;
        let observation_space = BoxSpace::new(vec![-inf; OBS_DIM], vec![inf; OBS_DIM]).expect("valid bounds");
        let action_space = task.action_space().with_param_limit(PARAM_LIMIT);
        let particle = Particle { pos: [0.0; 2], vel: [0.0; 2], landmark: [0.0; 2] };
        let mut env = Self {
            task,
            noise,
            particle,
            steps: 0,
            obs: [0.0; OBS_DIM],
            raw: [0.0; MAX_STATE_DIM],
            raw_len: 0,
            executed: [0.0],
            running: false,
            ending: None,
            observation_space,
            action_space,
        };
        env.refresh();
        env
    }

    /// The task.
    pub fn task(&self) -> &T {
        &self.task
    }

    /// The length of the raw state: the particle's six values and the task's own.
    pub fn state_dim(&self) -> usize {
        6 + self.task.extra_state().len()
    }

    /// Starts an episode from the raw state `[p_x, p_y, v_x, v_y, L_x, L_y, task values…]` (no
    /// draws); fails, changing nothing, if it has the wrong length or a value is not finite (or beyond ±1e6) or
    /// not acceptable to the task.
    pub fn reset_to(&mut self, raw: &[f64]) -> Result<&[f64], EnvError> {
        let domain = self.task.name();
        if raw.len() != self.state_dim() {
            return Err(EnvError::StateLength { domain, expected: self.state_dim(), got: raw.len() });
        }
        const FIELDS: [&str; 6] = ["agent_x", "agent_y", "velocity_x", "velocity_y", "landmark_x", "landmark_y"];
        check_state_values(domain, &FIELDS, &raw[..6])?;
        self.task.set_extra_state(domain, &raw[6..])?;
        self.particle = Particle { pos: [raw[0], raw[1]], vel: [raw[2], raw[3]], landmark: [raw[4], raw[5]] };
        self.start();
        Ok(&self.obs)
    }

    fn start(&mut self) {
        self.steps = 0;
        self.running = true;
        self.ending = None;
        self.refresh();
    }

    fn refresh(&mut self) {
        self.obs = self.particle.observation();
        let p = &self.particle;
        let extra = self.task.extra_state();
        self.raw[..6].copy_from_slice(&[p.pos[0], p.pos[1], p.vel[0], p.vel[1], p.landmark[0], p.landmark[1]]);
        self.raw[6..6 + extra.len()].copy_from_slice(extra);
        self.raw_len = 6 + extra.len();
    }
}

impl<T: ParticleTask, N: Noise> Env for ParticleEnv<T, N> {
    fn name(&self) -> &'static str {
        self.task.name()
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        Some(self.task.max_steps())
    }

    fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        if let Some(seed) = seed {
            self.noise.reseed(seed);
        }
        let mut uniform = || -1.0 + 2.0 * self.noise.unit_uniform();
        let pos = [uniform(), uniform()];
        let landmark = [uniform(), uniform()];
        self.particle = Particle { pos, vel: [0.0; 2], landmark };
        self.task.reset();
        self.start();
        &self.obs
    }

    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        if !self.running {
            return Err(EnvError::NeedsReset);
        }
        self.action_space.check(action)?;
        self.executed = [action.params[0]];
        self.particle.push(self.task.force(action));
        self.steps += 1;
        let (reward, mut ending) = self.task.reward(action, &self.particle);
        if ending.is_none() && self.steps == self.task.max_steps() {
            ending = Some(Ending { label: "timeout", success: false, terminated: false });
        }
        self.refresh();
        self.ending = ending;
        self.running = ending.is_none();
        if let Err(err) = self.noise.end_step() {
            self.running = false;
            return Err(err.into());
        }
        let terminated = ending.is_some_and(|e| e.terminated);
        Ok(Step {
            obs: &self.obs,
            reward,
            terminated,
            truncated: ending.is_some() && !terminated,
            frames: 1,
            executed: &self.executed,
        })
    }

    fn observation(&self) -> &[f64] {
        &self.obs
    }

    fn state(&self) -> &[f64] {
        &self.raw[..self.raw_len]
    }

    fn outcome(&self) -> Option<Outcome> {
        self.ending.map(|e| Outcome { label: e.label, success: e.success })
    }

    fn noise_state(&self) -> Option<NoiseState> {
        self.noise.snapshot()
    }

    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        if self.noise.restore(state) { Ok(()) } else { Err(EnvError::NoiseNotRestorable { env: self.name() }) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_push_damps_then_accelerates_then_moves() {
        let mut p = Particle { pos: [1.0, -1.0], vel: [0.4, 0.0], landmark: [0.0; 2] };
        p.push([2.0, -1.0]);
        assert_eq!(p.vel, [0.4 * 0.75 + 2.0 * 0.1, -0.1]);
        assert_eq!(p.pos, [1.0 + p.vel[0] * 0.1, -1.0 + -0.1 * 0.1]);
        assert_eq!(p.observation(), [p.vel[0], p.vel[1], -p.pos[0], -p.pos[1]]);
    }

    #[test]
    fn the_reach_radius_is_the_references_rounded_square() {
        assert_eq!(REACH2, 0.04000000000000001);
    }
}

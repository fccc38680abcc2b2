//! The one environment factory: an environment described as data ([`EnvSpec`]: domain, variant,
//! step limit, Goal's kick-to rule), built with a noise source ([`NoiseSource`]) and started by
//! `reset` or from a complete raw state. Every environment of the project is built here.

use pamdp_core::{Env, EnvError, LiveNoise, Noise, ParamError, ReplayNoise, ZeroNoise};
use serde::{Deserialize, Serialize};

use crate::catch_point::CatchPoint;
use crate::goal::{GoalEnv, GoalParams, GoalState, KickTarget};
use crate::hard_goal::HardGoalEnv;
use crate::hard_move::{HardMove, MAX_ACTUATORS};
use crate::moving::{Kinematics, MovingEnv, MovingState};
use crate::particle::ParticleEnv;
use crate::platform::{PlatformEnv, PlatformParams, PlatformState};
use crate::variant::{Domain, Variant};

/// An environment that can move between threads: what the factory builds.
pub type BoxedEnv = Box<dyn Env + Send + Sync>;

/// Where an environment's randomness comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum NoiseSource {
    /// A live stream seeded by the value (xoshiro256++); also what the first `reset(None)` draws.
    Live(u64),
    /// Noise-free dynamics: every unit uniform is 0.5, every standard normal 0.
    Zero,
    /// Recorded unit draws, one list per step, each step checked to consume exactly its own.
    Recorded(Vec<Vec<f64>>),
}

/// A domain in one variant with its step limit: everything needed to build the environment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvSpec {
    /// The domain.
    pub domain: Domain,
    /// The reference implementation it follows.
    pub variant: Variant,
    /// Platform only: the decision limit after which an episode is truncated (`None`: no limit,
    /// as the original code). Goal's episodes end at the domain's own 100th decision, so it must
    /// be absent there.
    #[serde(default)]
    pub max_steps: Option<u32>,
    /// Goal only: where kick-to sends the ball (default: the references' `(x, x)`).
    #[serde(default, skip_serializing_if = "is_default")]
    pub kick_target: KickTarget,
    /// Hard Move only: the number of actuators n (2ⁿ discrete actions; HyAR uses 4, 6, 8, 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_actuators: Option<u32>,
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// Platform's default decision limit: the gym registration's `max_episode_steps`.
pub const PLATFORM_MAX_STEPS: u32 = 200;

/// Hard Move's default number of actuators (HyAR's scripts' default).
pub const HARD_MOVE_ACTUATORS: u32 = 4;

impl EnvSpec {
    /// `domain` in `variant` with the domain's default limit: none for Goal (its own 100th
    /// decision ends every episode), [`PLATFORM_MAX_STEPS`] for Platform (both variants, as in
    /// the golden trajectories), none for the later domains (their reference loops' limits are
    /// part of them); Hard Move with [`HARD_MOVE_ACTUATORS`] actuators. The later domains have
    /// no variants: give them [`Variant::default`].
    pub fn new(domain: Domain, variant: Variant) -> Self {
        let max_steps = match domain {
            Domain::Platform => Some(PLATFORM_MAX_STEPS),
            _ => None,
        };
        let n_actuators = (domain == Domain::HardMove).then_some(HARD_MOVE_ACTUATORS);
        Self { domain, variant, max_steps, kick_target: KickTarget::default(), n_actuators }
    }

    /// Checks the fields (errors name them: `variant`, `max_steps`, `kick_target`,
    /// `n_actuators`).
    pub fn validate(&self) -> Result<(), ParamError> {
        let name = self.domain.as_str();
        if !self.domain.has_variants() && self.variant != Variant::default() {
            return Err(ParamError::new("variant", format!("only goal and platform have variants, not {name}")));
        }
        match (self.domain, self.max_steps) {
            (Domain::Platform, Some(0)) => return Err(ParamError::new("max_steps", "must be at least 1")),
            (Domain::Platform, _) | (_, None) => {}
            (Domain::Goal, Some(_)) => {
                return Err(ParamError::new(
                    "max_steps",
                    "Goal episodes end at the domain's own 100th decision; leave max_steps out",
                ));
            }
            (_, Some(_)) => {
                return Err(ParamError::new(
                    "max_steps",
                    format!("{name} episodes end at its reference's own step limit; leave max_steps out"),
                ));
            }
        }
        if self.domain != Domain::Goal && self.kick_target != KickTarget::default() {
            return Err(ParamError::new("kick_target", "only Goal has a kick-to action"));
        }
        match (self.domain, self.n_actuators) {
            (Domain::HardMove, Some(n)) if (1..=MAX_ACTUATORS).contains(&n) => Ok(()),
            (Domain::HardMove, Some(n)) => {
                Err(ParamError::new("n_actuators", format!("must be from 1 to {MAX_ACTUATORS}, not {n}")))
            }
            (Domain::HardMove, None) => Err(ParamError::new("n_actuators", "Hard Move needs its number of actuators")),
            (_, Some(_)) => Err(ParamError::new("n_actuators", "only Hard Move has actuators")),
            (_, None) => Ok(()),
        }
    }

    /// A fresh environment drawing from `noise`. No episode runs until `reset`.
    pub fn build(&self, noise: NoiseSource) -> BoxedEnv {
        match noise {
            NoiseSource::Live(seed) => self.boxed(LiveNoise::new(seed)),
            NoiseSource::Zero => self.boxed(ZeroNoise),
            NoiseSource::Recorded(steps) => self.boxed(ReplayNoise::new(steps)),
        }
    }

    /// A fresh environment with live noise seeded by `seed`.
    pub fn live(&self, seed: u64) -> BoxedEnv {
        self.build(NoiseSource::Live(seed))
    }

    /// A fresh environment drawing from `noise`, with an episode started from the raw `state`
    /// (Goal and Hard Goal: 14 values, and `time` the decisions already taken; Platform: 8;
    /// Moving and Sliding: 8, the step count among them; Catch Point: 7; Hard Move: 6).
    pub fn build_at(&self, noise: NoiseSource, state: &[f64], time: u32) -> Result<BoxedEnv, EnvError> {
        match noise {
            NoiseSource::Live(seed) => self.boxed_at(LiveNoise::new(seed), state, time),
            NoiseSource::Zero => self.boxed_at(ZeroNoise, state, time),
            NoiseSource::Recorded(steps) => self.boxed_at(ReplayNoise::new(steps), state, time),
        }
    }

    fn goal_params(&self) -> GoalParams {
        GoalParams { variant: self.variant, kick_target: self.kick_target, ..GoalParams::default() }
    }

    fn platform_params(&self) -> PlatformParams {
        PlatformParams { variant: self.variant, max_steps: self.max_steps }
    }

    fn hard_move(&self) -> HardMove {
        HardMove::new(self.n_actuators.unwrap_or(HARD_MOVE_ACTUATORS))
            .expect("EnvSpec::validate checks n_actuators before an environment is built")
    }

    fn boxed<N: Noise + Send + Sync + 'static>(&self, noise: N) -> BoxedEnv {
        match self.domain {
            Domain::Goal => Box::new(GoalEnv::new(self.goal_params(), noise)),
            Domain::Platform => Box::new(PlatformEnv::new(self.platform_params(), noise)),
            Domain::Moving => Box::new(MovingEnv::new(Kinematics::Moving, noise)),
            Domain::Sliding => Box::new(MovingEnv::new(Kinematics::Sliding, noise)),
            Domain::HardGoal => Box::new(HardGoalEnv::new(noise)),
            Domain::CatchPoint => Box::new(ParticleEnv::new(CatchPoint::new(), noise)),
            Domain::HardMove => Box::new(ParticleEnv::new(self.hard_move(), noise)),
        }
    }

    fn boxed_at<N: Noise + Send + Sync + 'static>(
        &self,
        noise: N,
        state: &[f64],
        time: u32,
    ) -> Result<BoxedEnv, EnvError> {
        Ok(match self.domain {
            Domain::Goal => {
                let mut env = GoalEnv::new(self.goal_params(), noise);
                env.reset_to(GoalState::from_raw(state, time)?)?;
                Box::new(env)
            }
            Domain::Platform => {
                let mut env = PlatformEnv::new(self.platform_params(), noise);
                env.reset_to(PlatformState::from_raw(state)?)?;
                Box::new(env)
            }
            Domain::Moving | Domain::Sliding => {
                let kinematics = if self.domain == Domain::Moving { Kinematics::Moving } else { Kinematics::Sliding };
                let mut env = MovingEnv::new(kinematics, noise);
                env.reset_to(MovingState::from_raw(self.domain.as_str(), state)?);
                Box::new(env)
            }
            Domain::HardGoal => {
                let mut env = HardGoalEnv::new(noise);
                env.reset_to(GoalState::from_raw(state, time)?)?;
                Box::new(env)
            }
            Domain::CatchPoint => {
                let mut env = ParticleEnv::new(CatchPoint::new(), noise);
                env.reset_to(state)?;
                Box::new(env)
            }
            Domain::HardMove => {
                let mut env = ParticleEnv::new(self.hard_move(), noise);
                env.reset_to(state)?;
                Box::new(env)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use pamdp_core::ParamAction;

    use super::*;

    const PLATFORM_START: [f64; 8] = [0.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0];

    #[test]
    fn the_defaults_follow_the_domain() {
        assert_eq!(EnvSpec::new(Domain::Goal, Variant::Original).max_steps, None);
        assert_eq!(EnvSpec::new(Domain::Platform, Variant::Original).max_steps, Some(200));
        assert_eq!(EnvSpec::new(Domain::Platform, Variant::GymPort).live(1).max_episode_steps(), Some(200));
        assert_eq!(EnvSpec::new(Domain::Goal, Variant::GymPort).live(1).max_episode_steps(), Some(100));
    }

    #[test]
    fn the_platform_cap_is_applied_and_goal_refuses_one() {
        let spec = EnvSpec { max_steps: Some(7), ..EnvSpec::new(Domain::Platform, Variant::GymPort) };
        spec.validate().unwrap();
        assert_eq!(spec.live(1).max_episode_steps(), Some(7));
        let goal = EnvSpec { max_steps: Some(7), ..EnvSpec::new(Domain::Goal, Variant::Original) };
        assert_eq!(goal.validate().unwrap_err().field, "max_steps");
        let kick = EnvSpec { kick_target: KickTarget::Point, ..EnvSpec::new(Domain::Platform, Variant::Original) };
        assert_eq!(kick.validate().unwrap_err().field, "kick_target");
    }

    #[test]
    fn a_spec_reads_and_writes_the_preset_files_layout() {
        let spec: EnvSpec = serde_json::from_str(r#"{"domain":"goal","variant":"original","max_steps":null}"#).unwrap();
        assert_eq!(spec, EnvSpec::new(Domain::Goal, Variant::Original));
        assert_eq!(serde_json::to_string(&spec).unwrap(), r#"{"domain":"goal","variant":"original","max_steps":null}"#);
        let point = EnvSpec { kick_target: KickTarget::Point, ..spec };
        assert!(serde_json::to_string(&point).unwrap().contains(r#""kick_target":"point""#));
    }

    #[test]
    fn zero_noise_from_a_state_reproduces_the_documented_platform_step() {
        let spec = EnvSpec::new(Domain::Platform, Variant::GymPort);
        let mut env = spec.build_at(NoiseSource::Zero, &PLATFORM_START, 0).unwrap();
        let step = env.step(&ParamAction::new(0, vec![30.0])).unwrap();
        assert_eq!((step.frames, step.reward), (20, 0.06520289855072464));
    }

    #[test]
    fn recorded_noise_that_does_not_fit_a_step_is_an_error_and_a_bad_state_is_refused() {
        let spec = EnvSpec::new(Domain::Platform, Variant::GymPort);
        let mut env = spec.build_at(NoiseSource::Recorded(vec![vec![0.1]]), &PLATFORM_START, 0).unwrap();
        assert!(matches!(env.step(&ParamAction::new(0, vec![30.0])), Err(EnvError::Noise(_))));
        let goal = EnvSpec::new(Domain::Goal, Variant::Original);
        assert!(matches!(goal.build_at(NoiseSource::Zero, &[0.0; 3], 0), Err(EnvError::StateLength { .. })));
    }

    #[test]
    fn a_live_stream_continues_after_its_state_is_restored() {
        let spec = EnvSpec::new(Domain::Goal, Variant::GymPort);
        let mut env = spec.live(3);
        env.reset(None);
        let state = env.noise_state().unwrap();
        let next = env.reset(None).to_vec();
        let mut other = spec.live(11);
        other.restore_noise(&state).unwrap();
        assert_eq!(other.reset(None), next.as_slice());
        let mut replayed = spec.build(NoiseSource::Zero);
        assert!(matches!(replayed.restore_noise(&state), Err(EnvError::NoiseNotRestorable { .. })));
    }
}

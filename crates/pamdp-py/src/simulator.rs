//! The simulator behind one Python environment: a live, seeded environment, and — while a
//! replayed episode runs — a second one started from a given state with given noise.

use pamdp_core::{Env, EnvError, ParamAction, Step};
use pamdp_domains::{BoxedEnv, EnvSpec, NoiseSource};

/// A live environment plus an optional replayed episode that temporarily takes its place.
///
/// `reset` always returns to the live environment and continues (or reseeds) its random
/// stream; a replayed episode never consumes the live stream.
pub struct Simulator {
    spec: EnvSpec,
    live: BoxedEnv,
    replayed: Option<BoxedEnv>,
}

impl Simulator {
    /// A simulator of `spec` (checked by [`EnvSpec::validate`]) whose live noise starts from
    /// `seed`. No episode runs until a reset.
    pub fn new(spec: EnvSpec, seed: u64) -> Self {
        Self { spec, live: spec.live(seed), replayed: None }
    }

    /// The environment's description.
    pub fn spec(&self) -> EnvSpec {
        self.spec
    }

    /// The environment now answering calls (the replayed one while it exists).
    pub fn env(&self) -> &dyn Env {
        match &self.replayed {
            Some(env) => env.as_ref(),
            None => self.live.as_ref(),
        }
    }

    /// Starts a live episode; `Some(seed)` reseeds the live noise first.
    pub fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        self.replayed = None;
        self.live.reset(seed)
    }

    /// Starts an episode at decision 0 from the raw `state` (the golden files' layout) with
    /// the noise `noise` (zero or recorded); it runs until the next `reset`.
    pub fn reset_to_state(&mut self, state: &[f64], noise: NoiseSource) -> Result<&[f64], EnvError> {
        let env = self.spec.build_at(noise, state, 0)?;
        Ok(self.replayed.insert(env).observation())
    }

    /// Carries out one decision in the active environment.
    pub fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        match &mut self.replayed {
            Some(env) => env.step(action),
            None => self.live.step(action),
        }
    }
}

#[cfg(test)]
mod tests {
    use pamdp_domains::{Domain, Variant};

    use super::*;

    const PLATFORM_START: [f64; 8] = [0.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0];

    fn first_step(sim: &mut Simulator, action: &ParamAction) -> (Vec<f64>, f64) {
        let step = sim.step(action).unwrap();
        (step.obs.to_vec(), step.reward)
    }

    #[test]
    fn equal_seeds_give_equal_episodes_and_an_unseeded_reset_continues_the_stream() {
        let mut sim = Simulator::new(EnvSpec::new(Domain::Goal, Variant::GymPort), 7);
        let first = sim.reset(Some(3)).to_vec();
        let second_episode = sim.reset(None).to_vec();
        assert_eq!(sim.reset(Some(3)), first.as_slice());
        assert_ne!(second_episode, first, "an unseeded reset must continue the stream, not restart it");
    }

    #[test]
    fn a_replayed_episode_does_not_consume_the_live_stream() {
        let action = ParamAction::new(0, vec![20.0]);
        let mut reference = Simulator::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 1);
        reference.reset(Some(5));
        reference.reset(None);
        let expected = first_step(&mut reference, &action);

        let mut sim = Simulator::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 1);
        sim.reset(Some(5));
        sim.reset_to_state(&PLATFORM_START, NoiseSource::Zero).unwrap();
        first_step(&mut sim, &action);
        sim.reset(None);
        assert_eq!(first_step(&mut sim, &action), expected);
    }

    #[test]
    fn zero_noise_replay_reproduces_the_documented_platform_step() {
        let mut sim = Simulator::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 0);
        sim.reset_to_state(&PLATFORM_START, NoiseSource::Zero).unwrap();
        let step = sim.step(&ParamAction::new(0, vec![30.0])).unwrap();
        assert_eq!((step.frames, step.reward), (20, 0.06520289855072464));
    }

    #[test]
    fn recorded_noise_that_does_not_fit_the_step_is_an_error() {
        let mut sim = Simulator::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 0);
        sim.reset_to_state(&PLATFORM_START, NoiseSource::Recorded(vec![vec![0.1]])).unwrap();
        let err = sim.step(&ParamAction::new(0, vec![30.0])).unwrap_err();
        assert!(matches!(err, EnvError::Noise(_)), "{err}");
    }

    #[test]
    fn the_spec_builds_the_later_domains_with_their_actuators() {
        let spec = EnvSpec { n_actuators: Some(6), ..EnvSpec::new(Domain::HardMove, Variant::default()) };
        let mut sim = Simulator::new(spec, 3);
        assert_eq!(sim.env().action_space().num_actions(), 64);
        assert_eq!(sim.reset(Some(1)).len(), 4);
        let state = sim.env().state().to_vec();
        sim.reset_to_state(&state, NoiseSource::Zero).unwrap();
        assert_eq!(sim.env().action_space().num_actions(), 64, "a replayed episode keeps the actuators");
        let moving = Simulator::new(EnvSpec::new(Domain::Moving, Variant::default()), 0);
        assert_eq!(moving.env().observation_space().dim(), 10);
    }

    #[test]
    fn a_state_of_the_wrong_length_is_refused() {
        let mut sim = Simulator::new(EnvSpec::new(Domain::Goal, Variant::Original), 0);
        assert!(matches!(sim.reset_to_state(&[0.0; 3], NoiseSource::Zero), Err(EnvError::StateLength { .. })));
    }
}

//! An episode of any policy (a trained agent's, a preset's initial one), recorded frame by frame
//! for drawing.

use pamdp_core::seed::{derive_seed, rng_from_seed};
use pamdp_core::{ActMode, ParamAction, Policy};
use pamdp_domains::EnvSpec;

use crate::error::RenderError;
use crate::trajectory::{RecordingEnv, Trajectory, record_episode};

/// One episode of `policy` on the environment `spec` with live noise seeded by `seed`: its
/// greedy actions, or with `sampled` actions drawn from the policy with a generator seeded by
/// `derive_seed(seed, "render-agent", 0)`.
pub fn record_policy(
    policy: &mut dyn Policy,
    spec: EnvSpec,
    seed: u64,
    sampled: bool,
) -> Result<Trajectory, RenderError> {
    let mut env = RecordingEnv::live(spec, seed);
    policy.check_env(env.env_mut()).map_err(RenderError::Mismatch)?;
    let mut rng = rng_from_seed(derive_seed(seed, "render-agent", 0));
    let mut action = ParamAction::default();
    let mut step = 0;
    record_episode(&mut env, None, |obs| {
        let mode = if sampled { ActMode::Sampled(&mut rng) } else { ActMode::Greedy };
        policy.act(obs, mode, &mut action).map_err(|cause| RenderError::Policy { step, cause })?;
        step += 1;
        Ok(action.clone())
    })
}

#[cfg(test)]
mod tests {
    use pamdp_core::{BoxSpace, ObservationError, ParamActionSpace};
    use pamdp_domains::{Domain, Variant};

    use super::*;

    /// Runs as far as `dx` says, hops when told to sample.
    struct Runner {
        dx: f64,
    }

    impl Policy for Runner {
        fn observation_dim(&self) -> usize {
            9
        }

        fn num_actions(&self) -> usize {
            3
        }

        fn param_dim(&self, _: usize) -> usize {
            1
        }

        fn act(&mut self, _: &[f64], mode: ActMode<'_>, action: &mut ParamAction) -> Result<(), ObservationError> {
            match mode {
                ActMode::Greedy => action.set(0, &[self.dx]),
                ActMode::Sampled(rng) => {
                    let space =
                        ParamActionSpace::new([("hop", BoxSpace::new(vec![0.0], vec![720.0]).unwrap())]).unwrap();
                    space.sample_into(rng, action);
                    action.index = 1;
                }
            }
            Ok(())
        }
    }

    #[test]
    fn the_same_seed_records_the_same_episode_and_sampling_differs_from_greedy() {
        let spec = EnvSpec::new(Domain::Platform, Variant::GymPort);
        let mut policy = Runner { dx: 30.0 };
        let greedy = record_policy(&mut policy, spec, 3, false).unwrap();
        assert_eq!(record_policy(&mut policy, spec, 3, false).unwrap(), greedy);
        let sampled = record_policy(&mut policy, spec, 3, true).unwrap();
        assert_eq!(record_policy(&mut policy, spec, 3, true).unwrap(), sampled);
        assert_ne!(sampled, greedy);
        assert!(greedy.frame_count() > 0 && greedy.outcome.is_some());
        assert!(greedy.decisions.iter().all(|d| d.action == 0) && sampled.decisions[0].action == 1);
    }

    #[test]
    fn a_policy_for_another_environment_is_refused() {
        let goal = EnvSpec::new(Domain::Goal, Variant::GymPort);
        let err = record_policy(&mut Runner { dx: 1.0 }, goal, 0, false).unwrap_err();
        assert!(matches!(err, RenderError::Mismatch(_)), "{err}");
    }
}

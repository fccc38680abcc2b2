//! An episode of one of the paper's linear agents, recorded frame by frame for drawing.

use pamdp_core::ParamAction;
use pamdp_core::seed::{derive_seed, rng_from_seed};
use pamdp_linear::{EnvSpec, LinearAgent};

use crate::error::RenderError;
use crate::trajectory::{RecordingEnv, Trajectory, record_episode};

/// One episode of `agent` on the environment `spec` with live noise seeded by `seed`: its
/// greedy policy (τ = 0, Σ = 0), or with `sampled` its stochastic policy at τ = 1, drawn from a
/// generator seeded by `derive_seed(seed, "render-agent", 0)`.
pub fn record_agent(
    agent: &mut LinearAgent,
    spec: &EnvSpec,
    seed: u64,
    sampled: bool,
) -> Result<Trajectory, RenderError> {
    let mut env = RecordingEnv::from_seed(spec.domain, spec.variant, spec.max_steps, seed);
    let mut rng = rng_from_seed(derive_seed(seed, "render-agent", 0));
    let policy = |obs: &[f64]| -> ParamAction {
        if sampled { agent.act(obs, 1.0, &mut rng).clone() } else { agent.act_greedy(obs).clone() }
    };
    record_episode(&mut env, None, policy)
}

#[cfg(test)]
mod tests {
    use pamdp_linear::presets;

    use super::*;

    #[test]
    fn the_same_seed_records_the_same_episode_and_sampling_differs_from_greedy() {
        let preset = presets::by_name("platform-qpamdp1-orig").unwrap();
        let mut agent = LinearAgent::new(preset.features.clone(), preset.policy.clone(), preset.softmax).unwrap();
        let greedy = record_agent(&mut agent, &preset.env, 3, false).unwrap();
        assert_eq!(record_agent(&mut agent, &preset.env, 3, false).unwrap(), greedy);
        let sampled = record_agent(&mut agent, &preset.env, 3, true).unwrap();
        assert_eq!(record_agent(&mut agent, &preset.env, 3, true).unwrap(), sampled);
        assert_ne!(sampled, greedy);
        assert!(greedy.frame_count() > 0 && greedy.outcome.is_some());
    }
}

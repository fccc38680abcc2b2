//! [`from_hybrid`]: a recorded episode of the later domains (`docs/hybrid-domains.md` §5) replayed
//! into a [`Trajectory`].
//!
//! The episode is replayed as `pamdp_domains::replay::replay_hybrid` replays it, with that
//! module's pieces: the environment of its id ([`spec_of`]) with the recorded draws
//! ([`step_draws`]), started by its reset or, for a hand-made start, from its `initial_state`
//! ([`recorded_start`]); then every recorded action, its parameters read from the recorded list
//! as the reference reads them ([`recorded_action`]).

use pamdp_domains::replay::{HybridEpisode, HybridReplayError, recorded_action, recorded_start, spec_of, step_draws};
use pamdp_domains::{EnvSpec, NoiseSource};

use crate::error::RenderError;
use crate::trajectory::{RecordingEnv, Trajectory, record_from_current};

/// Replays `episode` (one line of `data/golden/hybrid/<env>.jsonl.gz`, or of a candidate file in
/// that format) into a trajectory of every frame. Fails, with the step, when the environment id
/// is unknown, the hand-made start does not have the domain's layout, a step lacks the
/// parameter its action reads, the environment refuses a step or its draws, or the episode ends
/// before its recorded steps do.
pub fn from_hybrid(episode: &HybridEpisode) -> Result<Trajectory, RenderError> {
    let spec = spec_of(&episode.env)?;
    let mut env = start(spec, episode)?;
    let mut steps = episode.steps.iter().enumerate();
    let trajectory = record_from_current(&mut env, |_| {
        steps.next().map(|(t, step)| Ok(recorded_action(spec.domain, t, step.action, &step.params)?)).transpose()
    })?;
    if trajectory.decisions.len() < episode.steps.len() {
        let (ended, recorded) = (trajectory.decisions.len(), episode.steps.len());
        return Err(HybridReplayError::EndedEarly { ended, recorded }.into());
    }
    Ok(trajectory)
}

/// The environment of `spec` at the episode's start, drawing the recorded draws.
fn start(spec: EnvSpec, episode: &HybridEpisode) -> Result<RecordingEnv, RenderError> {
    let draws = step_draws(episode);
    if episode.crafted.is_some() {
        let (raw, time) = recorded_start(spec.domain, &episode.initial_state)?;
        return RecordingEnv::at(spec, NoiseSource::Recorded(draws), &raw, time);
    }
    let mut env = RecordingEnv::new(spec, NoiseSource::Recorded(draws));
    env.env_mut().reset(None);
    Ok(env)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pamdp_domains::moving::TURN;
    use pamdp_domains::replay::HybridStep;
    use serde_json::Value;

    fn episode(env: &str, steps: Vec<HybridStep>) -> HybridEpisode {
        HybridEpisode {
            env: env.to_owned(),
            seed: None,
            crafted: None,
            reset_draws: vec![0.5; 6],
            initial_state: Value::Null,
            steps,
        }
    }

    #[test]
    fn reset_draws_start_the_episode_and_lists_are_read_as_the_reference_reads_them() {
        let steps = vec![HybridStep { action: TURN, params: vec![0.9, -0.25], draws: vec![] }];
        let t = from_hybrid(&episode("Moving-v0", steps)).unwrap();
        assert_eq!(t.frame(0).map(|s| (s[0], s[1], s[5], s[6])), Some((0.0, 0.0, 0.0, 0.0)));
        assert_eq!(t.decisions[0].params, [-0.25]);
        assert_eq!(t.frame_count(), 2);
    }

    #[test]
    fn bad_episodes_are_typed_errors() {
        let unknown = from_hybrid(&episode("Pong-v0", vec![])).unwrap_err();
        assert!(matches!(unknown, RenderError::Hybrid(HybridReplayError::UnknownEnv(_))), "{unknown}");
        let short = vec![HybridStep { action: 3, params: vec![0.1, 0.2], draws: vec![] }];
        let missing = from_hybrid(&episode("HardGoal", short)).unwrap_err();
        assert!(matches!(missing, RenderError::Hybrid(HybridReplayError::MissingParam { index: 4, .. })), "{missing}");
        let crafted = HybridEpisode { crafted: Some(Value::Bool(true)), ..episode("CatchPoint", vec![]) };
        let bad_start = from_hybrid(&crafted).unwrap_err();
        assert!(matches!(bad_start, RenderError::Hybrid(HybridReplayError::InitialState(_))), "{bad_start}");
    }
}

//! Replays a golden episode through the domains.

use serde::Serialize;
use thiserror::Error;

use pamdp_core::{Env, EnvError, ParamAction};

use super::format::{GoldenEpisode, GoldenStep, NoiseMode};
use crate::spec::EnvSpec;
use crate::variant::{Domain, Variant};

/// One replayed step, in the order the replay output writes its fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayedStep {
    /// The discrete action.
    pub action: usize,
    /// The parameters as executed.
    pub params: Vec<f64>,
    /// The raw state after the step.
    pub state: Vec<f64>,
    /// The observation after the step.
    pub obs: Vec<f64>,
    /// Simulator frames run.
    pub frames: u32,
    /// The step reward.
    pub reward: f64,
    /// Whether the episode ended (terminated or truncated).
    pub terminal: bool,
    /// Whether a step limit ended it.
    pub truncated: bool,
}

/// A replayed episode: the golden file's header and the steps as our simulator ran them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayedEpisode {
    /// The domain.
    pub domain: Domain,
    /// The variant.
    pub variant: Variant,
    /// The golden episode's seed, if it had one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<i64>,
    /// The noise mode.
    pub noise_mode: NoiseMode,
    /// How the episode ended, if it did.
    pub outcome: Option<&'static str>,
    /// The number of steps replayed.
    pub n_steps: usize,
    /// The sum of the replayed rewards.
    #[serde(rename = "return")]
    pub ret: f64,
    /// The replayed steps.
    pub steps: Vec<ReplayedStep>,
}

/// Why a replay stopped before the end of the recording.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReplayError {
    /// The initial state cannot be loaded.
    #[error("initial_state: {0}")]
    InitialState(EnvError),
    /// The environment refused a step, or the recorded noise did not fit it.
    #[error("step {step}: {cause}")]
    Step {
        /// The step.
        step: usize,
        /// Why.
        cause: EnvError,
    },
    /// The episode ended before the recording did.
    #[error("the episode ended after {ended} steps, but {recorded} are recorded")]
    EndedEarly {
        /// Steps replayed.
        ended: usize,
        /// Steps recorded.
        recorded: usize,
    },
}

/// The result of [`replay`]: the steps replayed, and why it stopped early if it did.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The replayed episode (all steps up to any error).
    pub episode: ReplayedEpisode,
    /// Why the replay stopped before the recording's end.
    pub error: Option<ReplayError>,
}

/// Replays `golden` from its initial state with its parameters and its recorded (or zero)
/// noise, checking that every step consumes exactly its recorded draws. The environment is the
/// golden episode's domain and variant with the domain's default step limit
/// ([`EnvSpec::new`]).
pub fn replay(golden: &GoldenEpisode) -> Replay {
    let mut episode = ReplayedEpisode {
        domain: golden.domain,
        variant: golden.variant,
        seed: golden.seed,
        noise_mode: golden.noise_mode,
        outcome: None,
        n_steps: 0,
        ret: 0.0,
        steps: Vec::with_capacity(golden.steps.len()),
    };
    let initial = &golden.initial_state;
    let spec = EnvSpec::new(golden.domain, golden.variant);
    let error = match spec.build_at(golden.noise_source(), &initial.state, initial.time) {
        Ok(mut env) => run_steps(env.as_mut(), &golden.steps, &mut episode).err(),
        Err(cause) => Some(ReplayError::InitialState(cause)),
    };
    episode.n_steps = episode.steps.len();
    episode.ret = episode.steps.iter().map(|s| s.reward).sum();
    Replay { episode, error }
}

fn run_steps(env: &mut dyn Env, steps: &[GoldenStep], out: &mut ReplayedEpisode) -> Result<(), ReplayError> {
    let mut action = ParamAction::default();
    for (i, step) in steps.iter().enumerate() {
        action.set(step.action, step.input_params().unwrap_or_default());
        let result = match env.step(&action) {
            Ok(result) => result,
            Err(EnvError::NeedsReset) => {
                return Err(ReplayError::EndedEarly { ended: i, recorded: steps.len() });
            }
            Err(cause) => return Err(ReplayError::Step { step: i, cause }),
        };
        // Copy what the step lent out before reading the state from the environment.
        let (params, obs) = (result.executed.to_vec(), result.obs.to_vec());
        let (frames, reward, terminal, truncated) = (result.frames, result.reward, result.done(), result.truncated);
        let state = env.state().to_vec();
        out.steps.push(ReplayedStep { action: step.action, params, state, obs, frames, reward, terminal, truncated });
        out.outcome = env.outcome().map(|o| o.label);
    }
    Ok(())
}

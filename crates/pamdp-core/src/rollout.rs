//! The one shared episode loop.

use crate::action::ParamAction;
use crate::env::{Env, Outcome};
use crate::error::EnvError;

/// Summary of one episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeStats {
    /// The undiscounted return, the sum of the step rewards.
    pub ret: f64,
    /// The number of decisions (steps).
    pub decisions: u32,
    /// The number of simulator frames.
    pub frames: u64,
    /// Whether the last step was a truncation rather than a termination.
    pub truncated: bool,
    /// How the episode ended.
    pub outcome: Option<Outcome>,
}

/// Runs one episode from `reset(seed)` to its end, asking `policy` for each decision.
///
/// `policy(obs, action)` writes the decision into `action`, which is reused across steps so
/// the loop allocates nothing.
pub fn rollout<E, P>(
    env: &mut E,
    seed: Option<u64>,
    action: &mut ParamAction,
    mut policy: P,
) -> Result<EpisodeStats, EnvError>
where
    E: Env + ?Sized,
    P: FnMut(&[f64], &mut ParamAction),
{
    policy(env.reset(seed), action);
    let mut stats = EpisodeStats { ret: 0.0, decisions: 0, frames: 0, truncated: false, outcome: None };
    loop {
        let step = env.step(action)?;
        stats.ret += step.reward;
        stats.decisions += 1;
        stats.frames += u64::from(step.frames);
        if step.done() {
            stats.truncated = step.truncated;
            break;
        }
        policy(step.obs, action);
    }
    stats.outcome = env.outcome();
    Ok(stats)
}

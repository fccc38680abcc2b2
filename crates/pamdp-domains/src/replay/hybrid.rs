//! Replay of the later domains' recorded episodes (`docs/hybrid-domains.md` §5): one episode per
//! JSON line, keyed by the reference's environment id (`Moving-v0`, `Sliding-v0`, `HardGoal`,
//! `CatchPoint`, `HardMove-n<n>`), with the parameters exactly as they were passed to the
//! reference and every unit draw of the reset and of each step.
//!
//! [`replay_hybrid`] starts each episode from its reset draws (or, for a hand-made start, runs
//! the reset and then loads `initial_state`), applies the recorded actions with their draws, and
//! returns what a candidate file holds: the first observation and, per step, the action and
//! parameters as given, the observation, reward, flags and the state in the recording's layout
//! (Hard Goal adding frames and Goal's action and parameters).

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use thiserror::Error;

use pamdp_core::{EnvError, ParamAction, ZeroNoise};

use crate::hard_goal::HardGoalEnv;
use crate::moving::{ACCELERATE, BREAK, TURN};
use crate::spec::{EnvSpec, NoiseSource};
use crate::variant::{Domain, Variant};

/// One recorded episode, as far as a replay reads it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct HybridEpisode {
    /// The reference's environment id.
    pub env: String,
    /// The seed the recording used (informational; kept for pairing).
    #[serde(default)]
    pub seed: Option<i64>,
    /// Present for a hand-made start: replay from `initial_state`, not from the reset.
    #[serde(default)]
    pub crafted: Option<Value>,
    /// The unit draws of the reset, in order.
    pub reset_draws: Vec<f64>,
    /// The state at t = 0, in the recording's layout.
    pub initial_state: Value,
    /// The recorded steps.
    pub steps: Vec<HybridStep>,
}

/// One recorded step, as far as a replay reads it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct HybridStep {
    /// The discrete action k.
    pub action: usize,
    /// The parameters exactly as passed to the reference.
    pub params: Vec<f64>,
    /// The unit draws of the step, in order.
    #[serde(default)]
    pub draws: Vec<f64>,
}

/// What a replay of one episode produced, in the candidate layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HybridReplay {
    /// The environment id, copied.
    pub env: String,
    /// The seed, copied.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<i64>,
    /// The first observation.
    pub obs0: Vec<f64>,
    /// How the episode ended (`None` if it did not).
    pub outcome: Option<&'static str>,
    /// The number of steps replayed.
    pub n_steps: usize,
    /// The sum of the rewards.
    #[serde(rename = "return")]
    pub ret: f64,
    /// The replayed steps.
    pub steps: Vec<Value>,
}

/// Why an episode could not be replayed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HybridReplayError {
    /// The environment id is not one of the recorded domains.
    #[error("unknown environment '{0}': expected Moving-v0, Sliding-v0, HardGoal, CatchPoint or HardMove-n<N>")]
    UnknownEnv(String),
    /// `initial_state` does not have the domain's layout.
    #[error("initial_state: {0}")]
    InitialState(String),
    /// A step's parameters do not have what its action reads.
    #[error("step {step}: action {action} reads parameter {index}, but only {len} were given")]
    MissingParam {
        /// The step.
        step: usize,
        /// Its action.
        action: usize,
        /// The parameter index the reference reads.
        index: usize,
        /// The number given.
        len: usize,
    },
    /// The environment refused a step.
    #[error("step {step}: {cause}")]
    Step {
        /// The step.
        step: usize,
        /// The environment's error.
        cause: EnvError,
    },
    /// The episode ended before its recorded steps did.
    #[error("the episode ended after {ended} steps, but {recorded} are recorded")]
    EndedEarly {
        /// Steps replayed.
        ended: usize,
        /// Steps recorded.
        recorded: usize,
    },
}

/// The environment of a recorded id: its domain and, for Hard Move, the number of actuators.
pub fn spec_of(env: &str) -> Result<EnvSpec, HybridReplayError> {
    let unknown = || HybridReplayError::UnknownEnv(env.to_owned());
    let domain = match env {
        "Moving-v0" => Domain::Moving,
        "Sliding-v0" => Domain::Sliding,
        "HardGoal" => Domain::HardGoal,
        "CatchPoint" => Domain::CatchPoint,
        _ => {
            let n: u32 = env.strip_prefix("HardMove-n").and_then(|n| n.parse().ok()).ok_or_else(unknown)?;
            let spec = EnvSpec { n_actuators: Some(n), ..EnvSpec::new(Domain::HardMove, Variant::default()) };
            spec.validate().map_err(|_| unknown())?;
            return Ok(spec);
        }
    };
    Ok(EnvSpec::new(domain, Variant::default()))
}

/// The action the environment takes for a recorded `(k, params)`, as the reference reads them:
/// gym-hybrid `params[k]` from a list of two, else `params[0]` (BREAK none); Hard Goal
/// `params[0..2]` for kick-to and `params[k + 1]` for shot k; Catch Point `params[0]`; Hard Move
/// `params[k]` from the full vector (or the one value of a one-element list).
pub fn recorded_action(
    domain: Domain,
    step: usize,
    k: usize,
    params: &[f64],
) -> Result<ParamAction, HybridReplayError> {
    let read = |index: usize| {
        params.get(index).copied().ok_or(HybridReplayError::MissingParam { step, action: k, index, len: params.len() })
    };
    Ok(match domain {
        Domain::Moving | Domain::Sliding => match k {
            BREAK => ParamAction::new(k, vec![]),
            ACCELERATE | TURN if params.len() == 2 => ParamAction::new(k, vec![read(k)?]),
            _ => ParamAction::new(k, vec![read(0)?]),
        },
        Domain::HardGoal if k == 0 => ParamAction::new(k, vec![read(0)?, read(1)?]),
        Domain::HardGoal => ParamAction::new(k, vec![read(k + 1)?]),
        Domain::HardMove if params.len() != 1 => ParamAction::new(k, vec![read(k)?]),
        _ => ParamAction::new(k, vec![read(0)?]),
    })
}

/// The raw start of a hand-made episode from its recorded `initial_state`, and Goal's time:
/// gym-hybrid `{agent: {x, y, speed, theta, phi}, target: {x, y}, current_step}` (`phi` null in
/// Moving), Hard Goal `{state, time}`, the particle world `{agent_pos, agent_vel, landmark_pos}`
/// and Catch Point's `valid_time`.
pub fn recorded_start(domain: Domain, initial: &Value) -> Result<(Vec<f64>, u32), HybridReplayError> {
    let bad = |what: &str| HybridReplayError::InitialState(format!("{what} is missing or not a number"));
    let number = |v: &Value, what: &str| v.as_f64().ok_or_else(|| bad(what));
    let numbers = |v: &Value, what: &str| -> Result<Vec<f64>, HybridReplayError> {
        v.as_array().ok_or_else(|| bad(what))?.iter().map(|x| x.as_f64().ok_or_else(|| bad(what))).collect()
    };
    Ok(match domain {
        Domain::Moving | Domain::Sliding => {
            let (agent, target) = (&initial["agent"], &initial["target"]);
            let phi = if agent["phi"].is_null() { 0.0 } else { number(&agent["phi"], "agent.phi")? };
            let raw = vec![
                number(&agent["x"], "agent.x")?,
                number(&agent["y"], "agent.y")?,
                number(&agent["speed"], "agent.speed")?,
                number(&agent["theta"], "agent.theta")?,
                phi,
                number(&target["x"], "target.x")?,
                number(&target["y"], "target.y")?,
                number(&initial["current_step"], "current_step")?,
            ];
            (raw, 0)
        }
        Domain::HardGoal => {
            let time = initial["time"].as_u64().and_then(|t| u32::try_from(t).ok()).ok_or_else(|| bad("time"))?;
            (numbers(&initial["state"], "state")?, time)
        }
        _ => {
            let mut raw = numbers(&initial["agent_pos"], "agent_pos")?;
            raw.extend(numbers(&initial["agent_vel"], "agent_vel")?);
            raw.extend(numbers(&initial["landmark_pos"], "landmark_pos")?);
            if domain == Domain::CatchPoint {
                raw.push(number(&initial["valid_time"], "valid_time")?);
            }
            (raw, 0)
        }
    })
}

/// The state in the recording's layout: gym-hybrid an object (`phi` null for Moving), the others
/// the raw values.
fn recorded_state(domain: Domain, raw: &[f64]) -> Value {
    match domain {
        Domain::Moving => json!({"x": raw[0], "y": raw[1], "speed": raw[2], "theta": raw[3], "phi": null}),
        Domain::Sliding => json!({"x": raw[0], "y": raw[1], "speed": raw[2], "theta": raw[3], "phi": raw[4]}),
        _ => json!(raw),
    }
}

/// The unit draws of each step as the environment consumes them: for an episode started by its
/// reset, the reset's draws count towards the first step (`ReplayNoise`); a hand-made start
/// replays from its state, so its reset's draws are not consumed.
pub fn step_draws(episode: &HybridEpisode) -> Vec<Vec<f64>> {
    let mut draws: Vec<Vec<f64>> = episode.steps.iter().map(|s| s.draws.clone()).collect();
    if episode.crafted.is_none() {
        match draws.first_mut() {
            Some(first) => first.splice(0..0, episode.reset_draws.iter().copied()).for_each(drop),
            None => draws.push(episode.reset_draws.clone()),
        }
    }
    draws
}

/// Replays `episode`; the replay so far comes back with the error that stopped it, if any.
pub fn replay_hybrid(episode: &HybridEpisode) -> (HybridReplay, Option<HybridReplayError>) {
    let mut out = HybridReplay {
        env: episode.env.clone(),
        seed: episode.seed,
        obs0: Vec::new(),
        outcome: None,
        n_steps: 0,
        ret: 0.0,
        steps: Vec::with_capacity(episode.steps.len()),
    };
    let error = run(episode, &mut out).err();
    out.n_steps = out.steps.len();
    (out, error)
}

fn run(episode: &HybridEpisode, out: &mut HybridReplay) -> Result<(), HybridReplayError> {
    let spec = spec_of(&episode.env)?;
    let domain = spec.domain;
    let draws = step_draws(episode);
    let mut env = if episode.crafted.is_some() {
        // The recorded reset ran before the state was loaded; the replay starts from the state.
        let (raw, time) = recorded_start(domain, &episode.initial_state)?;
        let env = spec
            .build_at(NoiseSource::Recorded(draws), &raw, time)
            .map_err(|e| HybridReplayError::InitialState(e.to_string()))?;
        out.obs0 = env.observation().to_vec();
        env
    } else {
        let mut env = spec.build(NoiseSource::Recorded(draws));
        out.obs0 = env.reset(None).to_vec();
        env
    };
    for (t, step) in episode.steps.iter().enumerate() {
        if env.outcome().is_some() {
            return Err(HybridReplayError::EndedEarly { ended: t, recorded: episode.steps.len() });
        }
        let action = recorded_action(domain, t, step.action, &step.params)?;
        let result = env.step(&action).map_err(|cause| HybridReplayError::Step { step: t, cause })?;
        let mut record = json!({
            "action": step.action,
            "params": step.params,
            "obs": result.obs,
            "reward": result.reward,
            "terminated": result.terminated,
            "truncated": result.truncated,
        });
        if domain == Domain::HardGoal {
            let mut goal_action = ParamAction::default();
            HardGoalEnv::<ZeroNoise>::goal_action(&action, &mut goal_action);
            record["frames"] = json!(result.frames);
            record["goal_action"] = json!(goal_action.index);
            record["goal_params"] = json!(result.executed);
        }
        out.ret += result.reward;
        record["state"] = recorded_state(domain, env.state());
        out.steps.push(record);
        out.outcome = env.outcome().map(|o| o.label);
    }
    Ok(())
}

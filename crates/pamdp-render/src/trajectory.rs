//! [`Trajectory`]: an episode's decisions and the raw state of every simulated frame, recorded
//! from a policy ([`record_episode`]) or from a golden-trajectory episode ([`from_golden`],
//! `docs/domains.md` §4), and written as CSV ([`Trajectory::write_csv`]).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use pamdp_core::{Env, ParamAction};
use pamdp_domains::goal::{self, KickTarget};
use pamdp_domains::platform;
use pamdp_domains::replay::GoldenEpisode;
use pamdp_domains::{BoxedEnv, Domain, EnvSpec, NoiseSource, Variant};

use crate::error::RenderError;

/// The most decisions [`record_episode`] runs when the environment sets no limit.
pub const MAX_DECISIONS: usize = 10_000;

/// An environment built from its [`EnvSpec`], which says how to draw its episodes.
pub struct RecordingEnv {
    spec: EnvSpec,
    env: BoxedEnv,
}

impl RecordingEnv {
    /// The environment of `spec` drawing its randomness from `noise`.
    pub fn new(spec: EnvSpec, noise: NoiseSource) -> Self {
        Self { spec, env: spec.build(noise) }
    }

    /// The environment of `spec` with live noise seeded by `seed`.
    pub fn live(spec: EnvSpec, seed: u64) -> Self {
        Self::new(spec, NoiseSource::Live(seed))
    }

    /// The environment of `spec` drawing from `noise`, with an episode started from the raw
    /// `state` (Goal: 14 values and `time`; Platform: 8).
    pub fn at(spec: EnvSpec, noise: NoiseSource, state: &[f64], time: u32) -> Result<Self, RenderError> {
        let env = spec.build_at(noise, state, time).map_err(|cause| RenderError::Env { step: 0, cause })?;
        Ok(Self { spec, env })
    }

    /// What the environment is.
    pub fn spec(&self) -> EnvSpec {
        self.spec
    }

    /// The environment.
    pub fn env_mut(&mut self) -> &mut dyn Env {
        self.env.as_mut()
    }
}

/// One decision of a recorded episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The discrete action.
    pub action: usize,
    /// The parameters as the simulator executed them.
    pub params: Vec<f64>,
    /// The step's reward.
    pub reward: f64,
    /// Simulator frames the step ran.
    pub frames: u32,
    /// The raw state before the step.
    pub state_before: Vec<f64>,
}

/// A recorded episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The domain.
    pub domain: Domain,
    /// The variant.
    pub variant: Variant,
    /// Goal's kick-to target rule (how to draw kick-to targets).
    pub kick_target: KickTarget,
    /// The decisions, in order.
    pub decisions: Vec<Decision>,
    /// The raw state of every frame, flattened: the initial state (frame 0), then the state
    /// after each simulated frame of each decision in order.
    pub frames: Vec<f64>,
    /// How the episode ended (`goal`, `caught`, `gap1`, …), if it did.
    pub outcome: Option<String>,
}

impl Trajectory {
    /// Values per frame (the domain's raw state length).
    pub fn state_dim(&self) -> usize {
        state_dim(self.domain)
    }

    /// The number of frames: the initial state plus every simulated frame.
    pub fn frame_count(&self) -> usize {
        self.frames.len() / self.state_dim()
    }

    /// The raw state of frame `i`.
    pub fn frame(&self, i: usize) -> Option<&[f64]> {
        let dim = self.state_dim();
        self.frames.get(i * dim..(i + 1) * dim)
    }

    /// Every frame's raw state, in order.
    pub fn frame_states(&self) -> impl Iterator<Item = &[f64]> {
        self.frames.chunks_exact(self.state_dim())
    }

    /// For every frame, the index of the decision that produced it (`None` for frame 0).
    pub fn frame_decisions(&self) -> impl Iterator<Item = Option<usize>> + '_ {
        let per_decision = self.decisions.iter().enumerate().flat_map(|(i, d)| (0..d.frames).map(move |_| Some(i)));
        std::iter::once(None).chain(per_decision)
    }

    /// The sum of the rewards.
    pub fn total_return(&self) -> f64 {
        self.decisions.iter().map(|d| d.reward).sum()
    }

    /// The name of action `a` in this domain.
    pub fn action_name(&self, a: usize) -> &'static str {
        action_name(self.domain, a)
    }

    /// Writes one CSV row per frame to `path`: `frame,step,action,reward`, then the raw state's
    /// fields (`player_x`, …). Frame 0 is the initial state, with empty step, action and reward;
    /// the reward is given on the last frame of each decision only.
    pub fn write_csv(&self, path: &Path) -> Result<(), RenderError> {
        let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
        let mut out = BufWriter::new(file);
        self.write_csv_to(&mut out).and_then(|()| out.flush()).map_err(|e| RenderError::io(PathBuf::from(path), e))
    }

    fn write_csv_to(&self, out: &mut impl Write) -> std::io::Result<()> {
        let fields = state_fields(self.domain).iter().map(|f| f.replace(' ', "_")).collect::<Vec<_>>();
        writeln!(out, "frame,step,action,reward,{}", fields.join(","))?;
        let mut states = self.frame_states();
        if let Some(initial) = states.next() {
            write_csv_row(out, 0, ",,", initial)?;
        }
        let mut frame = 1;
        for (i, d) in self.decisions.iter().enumerate() {
            for k in 1..=d.frames {
                let Some(state) = states.next() else { return Ok(()) };
                let reward = if k == d.frames { d.reward.to_string() } else { String::new() };
                write_csv_row(out, frame, &format!("{i},{},{reward}", self.action_name(d.action)), state)?;
                frame += 1;
            }
        }
        Ok(())
    }
}

/// One CSV row: the frame number, the decision columns (already joined) and the state.
fn write_csv_row(out: &mut impl Write, frame: usize, decision: &str, state: &[f64]) -> std::io::Result<()> {
    write!(out, "{frame},{decision}")?;
    for v in state {
        write!(out, ",{v}")?;
    }
    writeln!(out)
}

/// The raw state length of `domain`.
pub fn state_dim(domain: Domain) -> usize {
    match domain {
        Domain::Goal => goal::STATE_DIM,
        Domain::Platform => platform::STATE_DIM,
    }
}

/// The raw state's field names of `domain`.
pub fn state_fields(domain: Domain) -> &'static [&'static str] {
    match domain {
        Domain::Goal => &goal::STATE_FIELDS,
        Domain::Platform => &platform::STATE_FIELDS,
    }
}

/// The name of action `a` of `domain` (`?` for an unknown index).
pub fn action_name(domain: Domain, a: usize) -> &'static str {
    const GOAL: [&str; 3] = ["kick-to", "shoot-goal-left", "shoot-goal-right"];
    const PLATFORM: [&str; 3] = ["run", "hop", "leap"];
    let names = match domain {
        Domain::Goal => &GOAL,
        Domain::Platform => &PLATFORM,
    };
    names.get(a).copied().unwrap_or("?")
}

/// Resets `env` with `seed` (or continuing its stream, if `None`) and records one episode,
/// acting with `policy` on each observation, until the episode ends or [`MAX_DECISIONS`].
pub fn record_episode(
    env: &mut RecordingEnv,
    seed: Option<u64>,
    mut policy: impl FnMut(&[f64]) -> Result<ParamAction, RenderError>,
) -> Result<Trajectory, RenderError> {
    env.env_mut().reset(seed);
    record_from_current(env, |obs| policy(obs).map(Some))
}

/// Records the episode of `golden` (a golden-trajectory episode, `docs/domains.md` §4, or one of
/// `pamdp replay`'s output): from its initial state, with its recorded parameters and its
/// recorded (or zero) noise, on its domain and variant with the domain's default step limit.
pub fn from_golden(golden: &GoldenEpisode) -> Result<Trajectory, RenderError> {
    let spec = EnvSpec::new(golden.domain, golden.variant);
    let initial = &golden.initial_state;
    let mut env = RecordingEnv::at(spec, golden.noise_source(), &initial.state, initial.time)?;
    let mut steps = golden.steps.iter();
    record_from_current(&mut env, |_| {
        Ok(steps.next().map(|s| ParamAction::new(s.action, s.input_params().unwrap_or_default().to_vec())))
    })
}

/// Records from the current state until the episode ends or `policy` returns `None`.
fn record_from_current(
    recording: &mut RecordingEnv,
    mut policy: impl FnMut(&[f64]) -> Result<Option<ParamAction>, RenderError>,
) -> Result<Trajectory, RenderError> {
    let spec = recording.spec;
    let env = recording.env.as_mut();
    env.record_frames(true);
    let limit = env.max_episode_steps().map_or(MAX_DECISIONS, |n| n as usize).min(MAX_DECISIONS);
    let mut trajectory = Trajectory {
        domain: spec.domain,
        variant: spec.variant,
        kick_target: spec.kick_target,
        decisions: Vec::new(),
        frames: env.state().to_vec(),
        outcome: None,
    };
    for step in 0..limit {
        let Some(action) = policy(env.observation())? else { break };
        let state_before = env.state().to_vec();
        let result = env.step(&action).map_err(|cause| RenderError::Env { step, cause })?;
        let (reward, frames, done, params) = (result.reward, result.frames, result.done(), result.executed.to_vec());
        trajectory.decisions.push(Decision { action: action.index, params, reward, frames, state_before });
        trajectory.frames.extend_from_slice(env.recorded_frames());
        if done {
            break;
        }
    }
    trajectory.outcome = env.outcome().map(|o| o.label.to_owned());
    env.record_frames(false);
    Ok(trajectory)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn platform_runs() -> Trajectory {
        let mut env = RecordingEnv::live(EnvSpec::new(Domain::Platform, Variant::GymPort), 1);
        record_episode(&mut env, Some(1), |_| Ok(ParamAction::new(0, vec![30.0]))).unwrap()
    }

    #[test]
    fn frames_are_the_initial_state_plus_every_simulated_frame() {
        let t = platform_runs();
        let simulated: u32 = t.decisions.iter().map(|d| d.frames).sum();
        assert_eq!(t.frame_count(), 1 + simulated as usize);
        assert_eq!(t.frame(0).unwrap(), &[0.0, 40.0, 0.0, 0.0, 230.0, -30.0, 730.0, -30.0]);
        assert_eq!(t.frame_decisions().count(), t.frame_count());
        assert_eq!(t.decisions[0].frames, 20);
        assert!(t.outcome.is_some());
    }

    #[test]
    fn csv_has_one_row_per_frame_and_rewards_on_last_frames() {
        let t = platform_runs();
        let mut out = Vec::new();
        t.write_csv_to(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), t.frame_count() + 1);
        assert!(lines[0].starts_with("frame,step,action,reward,player_x,player_y"));
        assert_eq!(lines[1], "0,,,,0,40,0,0,230,-30,730,-30");
        assert!(lines[2].starts_with("1,0,run,,"));
        let reward = t.decisions[0].reward.to_string();
        assert!(lines[21].starts_with(&format!("20,0,run,{reward},")), "{}", lines[21]);
    }

    #[test]
    fn action_names_cover_both_domains() {
        assert_eq!(action_name(Domain::Goal, 0), "kick-to");
        assert_eq!(action_name(Domain::Platform, 2), "leap");
        assert_eq!(action_name(Domain::Platform, 7), "?");
    }
}

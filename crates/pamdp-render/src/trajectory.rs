//! [`Trajectory`]: an episode's decisions and the raw state of every frame, recorded from a
//! policy ([`record_episode`]), from a golden-trajectory episode of the paper's domains
//! ([`from_golden`], `docs/domains.md` §4) or from a recorded episode of the later domains
//! ([`crate::from_hybrid`], `docs/hybrid-domains.md` §5), and written as CSV
//! ([`Trajectory::write_csv`]).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

use pamdp_core::{Env, ParamAction};
use pamdp_domains::replay::GoldenEpisode;
use pamdp_domains::{BoxedEnv, Domain, EnvSpec, HARD_MOVE_ACTUATORS, NoiseSource, goal, moving, platform};

use crate::error::RenderError;

/// The most decisions [`record_episode`] runs when the environment sets no limit.
pub const MAX_DECISIONS: usize = 10_000;

/// The raw state length of the particle world: `[p_x, p_y, v_x, v_y, L_x, L_y]`
/// (`docs/hybrid-domains.md` §3); Hard Move's whole state.
pub const PARTICLE_STATE_DIM: usize = 6;

/// The raw state length of Catch Point: the particle world's and the count of failed catches.
pub const CATCH_POINT_STATE_DIM: usize = PARTICLE_STATE_DIM + 1;

/// The names of Moving's and Sliding's raw state (`pamdp_domains::moving::MovingState`).
const MOVING_FIELDS: [&str; moving::STATE_DIM] = ["x", "y", "speed", "theta", "phi", "target_x", "target_y", "step"];

/// The names of Catch Point's raw state, the particle world's named as the domain's errors name
/// them; `valid_time` is the reference's name for the failed catches.
const CATCH_POINT_FIELDS: [&str; CATCH_POINT_STATE_DIM] =
    ["agent_x", "agent_y", "velocity_x", "velocity_y", "landmark_x", "landmark_y", "valid_time"];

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
    /// `state` and `time` (see [`EnvSpec::build_at`]: Goal and Hard Goal 14 values and the
    /// decisions already taken; Platform, Moving and Sliding 8; Catch Point 7; Hard Move 6).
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
    /// The discrete action, an index into [`Trajectory::action_names`].
    pub action: usize,
    /// The parameters as the simulator executed them (Hard Goal: Goal's).
    pub params: Vec<f64>,
    /// The step's reward.
    pub reward: f64,
    /// The frames the trajectory holds for the step: every simulated frame where the
    /// environment records them (Goal, Hard Goal, Platform), else one, the state after the step.
    pub frames: u32,
    /// The raw state before the step.
    pub state_before: Vec<f64>,
}

/// A recorded episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The environment the episode ran on (domain, variant, Goal's kick-to rule, Hard Move's
    /// actuators).
    pub spec: EnvSpec,
    /// The name of every discrete action, by index, from the environment's action space.
    pub action_names: Vec<String>,
    /// The decisions, in order.
    pub decisions: Vec<Decision>,
    /// The raw state of every frame, flattened: the initial state (frame 0), then the frames of
    /// each decision in order ([`Decision::frames`]).
    pub frames: Vec<f64>,
    /// How the episode ended (`goal`, `caught`, `gap1`, …), if it did.
    pub outcome: Option<String>,
}

impl Trajectory {
    /// The domain.
    pub fn domain(&self) -> Domain {
        self.spec.domain
    }

    /// Values per frame (the domain's raw state length, [`state_dim`]).
    pub fn state_dim(&self) -> usize {
        state_dim(self.spec.domain)
    }

    /// The number of frames: the initial state plus every decision's frames.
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

    /// Every decision with the frames it spans: from the frame before it to its last frame
    /// (the two are one frame for a step that holds none), cut to the frames there are; none
    /// without frames.
    pub fn decision_spans(&self) -> impl Iterator<Item = (&Decision, RangeInclusive<usize>)> + '_ {
        let count = self.frame_count();
        let decisions = if count == 0 { &[] } else { self.decisions.as_slice() };
        let last = count.saturating_sub(1);
        let mut start = 0usize;
        decisions.iter().map(move |d| {
            let end = start.saturating_add(d.frames as usize).min(last);
            let span = start..=end;
            start = end;
            (d, span)
        })
    }

    /// The sum of the rewards.
    pub fn total_return(&self) -> f64 {
        self.decisions.iter().map(|d| d.reward).sum()
    }

    /// The name of action `a` (`?` for an index the action space does not have).
    pub fn action_name(&self, a: usize) -> &str {
        self.action_names.get(a).map_or("?", String::as_str)
    }

    /// The environment's name for captions: `Goal (gym-port)`, `Sliding`, `Hard Move (n = 4)`, …
    pub fn title(&self) -> String {
        let spec = &self.spec;
        match spec.domain {
            Domain::Goal => format!("Goal ({})", spec.variant),
            Domain::Platform => format!("Platform ({})", spec.variant),
            Domain::Moving => "Moving".to_owned(),
            Domain::Sliding => "Sliding".to_owned(),
            Domain::HardGoal => "Hard Goal".to_owned(),
            Domain::CatchPoint => "Catch Point".to_owned(),
            Domain::HardMove => format!("Hard Move (n = {})", spec.n_actuators.unwrap_or(HARD_MOVE_ACTUATORS)),
        }
    }

    /// A one-line summary for a still's caption: the title, the outcome, the return and the
    /// episode's length.
    pub fn summary(&self) -> String {
        format!(
            "{}: {} · return {:.3} · {} decisions, {} frames",
            self.title(),
            self.outcome.as_deref().unwrap_or("unfinished"),
            self.total_return(),
            self.decisions.len(),
            self.frame_count()
        )
    }

    /// Writes one CSV row per frame to `path`: `frame,step,action,reward`, then the raw state's
    /// fields ([`state_fields`], spaces written as `_`). Frame 0 is the initial state, with
    /// empty step, action and reward; the reward is given on the last frame of each decision
    /// only.
    pub fn write_csv(&self, path: &Path) -> Result<(), RenderError> {
        let file = File::create(path).map_err(|e| RenderError::io(path, e))?;
        let mut out = BufWriter::new(file);
        self.write_csv_to(&mut out).and_then(|()| out.flush()).map_err(|e| RenderError::io(PathBuf::from(path), e))
    }

    fn write_csv_to(&self, out: &mut impl Write) -> std::io::Result<()> {
        let fields = state_fields(self.domain()).iter().map(|f| f.replace(' ', "_")).collect::<Vec<_>>();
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

/// The raw state length of `domain` (what its environment's `state()` holds): Goal and Hard
/// Goal 14, Platform 8, Moving and Sliding 8, Catch Point 7, Hard Move 6.
pub fn state_dim(domain: Domain) -> usize {
    match domain {
        Domain::Goal | Domain::HardGoal => goal::STATE_DIM,
        Domain::Platform => platform::STATE_DIM,
        Domain::Moving | Domain::Sliding => moving::STATE_DIM,
        Domain::CatchPoint => CATCH_POINT_STATE_DIM,
        Domain::HardMove => PARTICLE_STATE_DIM,
    }
}

/// The raw state's field names of `domain`, [`state_dim`] of them: Goal's (`player x`, …) for
/// Goal and Hard Goal; Platform's (`player_x`, …); `x, y, speed, theta, phi, target_x,
/// target_y, step` for Moving and Sliding (`phi` is 0 in Moving); `agent_x, agent_y,
/// velocity_x, velocity_y, landmark_x, landmark_y` for the particle world, Catch Point adding
/// `valid_time`, its failed catches.
pub fn state_fields(domain: Domain) -> &'static [&'static str] {
    match domain {
        Domain::Goal | Domain::HardGoal => &goal::STATE_FIELDS,
        Domain::Platform => &platform::STATE_FIELDS,
        Domain::Moving | Domain::Sliding => &MOVING_FIELDS,
        Domain::CatchPoint => &CATCH_POINT_FIELDS,
        Domain::HardMove => &CATCH_POINT_FIELDS[..PARTICLE_STATE_DIM],
    }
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

/// Records from the current state until the episode ends or `policy` returns `None`. Where the
/// environment records no sub-step frames, each step adds the state after it.
pub(crate) fn record_from_current(
    recording: &mut RecordingEnv,
    mut policy: impl FnMut(&[f64]) -> Result<Option<ParamAction>, RenderError>,
) -> Result<Trajectory, RenderError> {
    let spec = recording.spec;
    let env = recording.env.as_mut();
    let dim = state_dim(spec.domain);
    if env.state().len() != dim {
        return Err(RenderError::StateLength { domain: spec.domain, expected: dim, got: env.state().len() });
    }
    let records_frames = env.record_frames(true);
    let limit = env.max_episode_steps().map_or(MAX_DECISIONS, |n| n as usize).min(MAX_DECISIONS);
    let action_names = env.action_space().actions().iter().map(|a| a.name.clone()).collect();
    let mut trajectory =
        Trajectory { spec, action_names, decisions: Vec::new(), frames: env.state().to_vec(), outcome: None };
    for step in 0..limit {
        let Some(action) = policy(env.observation())? else { break };
        let state_before = env.state().to_vec();
        let result = env.step(&action).map_err(|cause| RenderError::Env { step, cause })?;
        let (reward, done, params) = (result.reward, result.done(), result.executed.to_vec());
        let stored = trajectory.frames.len();
        trajectory.frames.extend_from_slice(if records_frames { env.recorded_frames() } else { env.state() });
        let frames = u32::try_from((trajectory.frames.len() - stored) / dim).unwrap_or(u32::MAX);
        trajectory.decisions.push(Decision { action: action.index, params, reward, frames, state_before });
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
    use pamdp_domains::Variant;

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
    fn action_names_come_from_the_action_space() {
        let t = platform_runs();
        assert_eq!(t.action_names, ["run", "hop", "leap"]);
        assert_eq!(t.action_name(2), "leap");
        assert_eq!(t.action_name(7), "?");
        let spec = EnvSpec { n_actuators: Some(3), ..EnvSpec::new(Domain::HardMove, Variant::default()) };
        let mut env = RecordingEnv::live(spec, 2);
        let t = record_episode(&mut env, Some(2), |_| Ok(ParamAction::new(5, vec![0.5]))).unwrap();
        assert_eq!(t.action_names.len(), 8);
        assert_eq!(t.action_name(5), "move-101");
        assert_eq!(t.title(), "Hard Move (n = 3)");
    }

    #[test]
    fn every_domain_has_its_state_length_and_field_names() {
        for domain in Domain::ALL {
            let mut env = EnvSpec::new(domain, Variant::default()).live(1);
            env.reset(Some(1));
            assert_eq!(state_dim(domain), env.state().len(), "{domain}");
            assert_eq!(state_fields(domain).len(), state_dim(domain), "{domain}");
        }
    }

    #[test]
    fn an_environment_without_sub_step_frames_adds_the_state_after_each_step() {
        let mut env = RecordingEnv::live(EnvSpec::new(Domain::Moving, Variant::default()), 4);
        let t = record_episode(&mut env, Some(4), |_| Ok(ParamAction::new(moving::ACCELERATE, vec![1.0]))).unwrap();
        assert!(t.decisions.iter().all(|d| d.frames == 1));
        assert_eq!(t.frame_count(), 1 + t.decisions.len());
        let second = t.decisions.get(1).map(|d| d.state_before.as_slice());
        assert_eq!(t.frame(1), second);
        assert_eq!(t.outcome.as_deref(), Some("out"));
        let spans: Vec<_> = t.decision_spans().map(|(_, span)| span).collect();
        assert_eq!(spans.first(), Some(&(0..=1)));
        assert_eq!(spans.last(), Some(&(t.decisions.len() - 1..=t.decisions.len())));
    }
}

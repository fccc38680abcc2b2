//! [`PlatformEnv`]: the Platform environment (`docs/domains.md` §2.7, §2.9, §2.10).

use pamdp_core::{BoxSpace, Env, EnvError, LiveNoise, Noise, NoiseState, Outcome, ParamAction, ParamActionSpace, Step};

use super::constants::{
    DT, ENEMY_SPEED, HOP_DEV, HOP_DY, LEAP_DEV, LEAP_DY, MAX_DX, PARAMETERS_MAX, PARAMETERS_MIN, RUN_SECONDS,
    TOTAL_WIDTH,
};
use super::observation::{GYM_OBS_DIM, ORIGINAL_OBS_DIM, basic_features, gym_observation};
use super::params::PlatformParams;
use super::physics::{FrameDraws, advance, enemy_update, fall, ground_bound, jump_to, run};
use super::state::{PlatformState, STATE_DIM};
use super::world::{
    ENEMY_BAND, FLOOR_Y, PLATFORM_BAND, PLATFORMS, RIGHT_BOUND, colliding, decollide, on_platforms, touches_enemy,
    within,
};
use crate::recorder::FrameRecorder;
use crate::variant::Variant;

/// Index of the run action.
pub const RUN: usize = 0;
/// Index of the hop action.
pub const HOP: usize = 1;
/// Index of the leap action.
pub const LEAP: usize = 2;

/// How a Platform episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlatformOutcome {
    /// The player reached the right end of platform 3.
    Goal,
    /// The player touched enemy 1.
    Enemy1,
    /// The player touched enemy 2.
    Enemy2,
    /// The player fell into gap 1 (x < 475).
    Gap1,
    /// The player fell into gap 2.
    Gap2,
    /// The step limit was reached.
    Timeout,
}

impl PlatformOutcome {
    /// The outcome's name in the golden files.
    pub fn label(self) -> &'static str {
        match self {
            PlatformOutcome::Goal => "goal",
            PlatformOutcome::Enemy1 => "enemy1",
            PlatformOutcome::Enemy2 => "enemy2",
            PlatformOutcome::Gap1 => "gap1",
            PlatformOutcome::Gap2 => "gap2",
            PlatformOutcome::Timeout => "timeout",
        }
    }
}

/// Platform: run, hop and leap over two enemies and two gaps to the end of the level.
///
/// Actions (`docs/domains.md` §2.4): `0` run(p), `p ∈ [0, 30]`, for exactly 20 frames; `1` hop(d),
/// `d ∈ [0, 720]`, and `2` leap(d), `d ∈ [0, 430]`, which fly until landing. Each step's
/// reward is its x displacement divided by 1035, so the return is the fraction of the level
/// covered; there is no death penalty. Observation: the gym port's scaled 9-vector, or the
/// original's raw `[x, vx, enemy x, enemy dx]`. Randomness comes only from `N`.
#[derive(Debug, Clone)]
pub struct PlatformEnv<N: Noise = LiveNoise> {
    params: PlatformParams,
    noise: N,
    state: PlatformState,
    steps: u32,
    raw: [f64; STATE_DIM],
    obs: [f64; GYM_OBS_DIM],
    executed: [f64; 1],
    running: bool,
    outcome: Option<PlatformOutcome>,
    observation_space: BoxSpace,
    action_space: ParamActionSpace,
    recorder: FrameRecorder,
}

/// The action space of both variants (the original does not clip to it).
pub fn platform_action_space() -> ParamActionSpace {
    let names = ["run", "hop", "leap"];
    ParamActionSpace::new((0..3).map(|a| {
        let bounds = BoxSpace::new(vec![PARAMETERS_MIN[a]], vec![PARAMETERS_MAX[a]]);
        (names[a], bounds.expect("constant bounds are valid"))
    }))
    .expect("the Platform action space is well-formed")
}

/// The observation space of `variant`.
fn platform_observation_space(variant: Variant) -> BoxSpace {
    let space = match variant {
        Variant::GymPort => BoxSpace::new(vec![0.0; GYM_OBS_DIM], vec![1.0; GYM_OBS_DIM]),
        Variant::Original => BoxSpace::new(
            vec![0.0, 0.0, 0.0, -ENEMY_SPEED],
            vec![TOTAL_WIDTH, MAX_DX, PLATFORMS[1].patrol_right(), ENEMY_SPEED],
        ),
    };
    space.expect("the Platform observation space is well-formed")
}

impl PlatformEnv<LiveNoise> {
    /// A Platform environment with live noise seeded by `seed`.
    pub fn from_seed(params: PlatformParams, seed: u64) -> Self {
        Self::new(params, LiveNoise::new(seed))
    }
}

impl<N: Noise> PlatformEnv<N> {
    /// A Platform environment drawing its randomness from `noise`. No episode runs until
    /// `reset`.
    pub fn new(params: PlatformParams, noise: N) -> Self {
        Self {
            params,
            noise,
            state: PlatformState::initial(),
            steps: 0,
            raw: [0.0; STATE_DIM],
            obs: [0.0; GYM_OBS_DIM],
            executed: [0.0],
            running: false,
            outcome: None,
            observation_space: platform_observation_space(params.variant),
            action_space: platform_action_space(),
            recorder: FrameRecorder::default(),
        }
    }

    /// The environment's options.
    pub fn params(&self) -> &PlatformParams {
        &self.params
    }

    /// The complete simulator state.
    pub fn platform_state(&self) -> &PlatformState {
        &self.state
    }

    /// Starts an episode from an arbitrary complete state (e.g. a recorded or hand-made one).
    pub fn reset_to(&mut self, state: PlatformState) -> Result<&[f64], EnvError> {
        state.validate()?;
        self.start(state);
        Ok(self.observation())
    }

    /// How the finished episode ended.
    pub fn platform_outcome(&self) -> Option<PlatformOutcome> {
        self.outcome
    }

    fn start(&mut self, state: PlatformState) {
        self.state = state;
        self.steps = 0;
        self.running = true;
        self.outcome = None;
        self.recorder.clear();
        self.refresh();
    }

    fn obs_dim(&self) -> usize {
        match self.params.variant {
            Variant::GymPort => GYM_OBS_DIM,
            Variant::Original => ORIGINAL_OBS_DIM,
        }
    }

    /// Rewrites the raw-state and observation buffers from the state.
    fn refresh(&mut self) {
        self.raw = self.state.to_raw();
        match self.params.variant {
            Variant::GymPort => gym_observation(&self.state, &mut self.obs),
            Variant::Original => self.obs[..ORIGINAL_OBS_DIM].copy_from_slice(&basic_features(&self.state)),
        }
    }

    /// The variant's parameter handling.
    fn executed_param(&self, action: &ParamAction) -> f64 {
        let p = action.params[0];
        match self.params.variant {
            Variant::GymPort => p.clamp(PARAMETERS_MIN[action.index], PARAMETERS_MAX[action.index]),
            Variant::Original if action.index == RUN => p.abs(),
            Variant::Original => p,
        }
    }
}

/// One simulator frame (`docs/domains.md` §2.7) of `state`, the player `grounded` (standing on a
/// platform) at its start; returns how the episode ended, if it did.
///
/// A free function on a copy of the state, so that the frame loop keeps it in registers.
#[inline]
fn frame<N: Noise>(
    state: &mut PlatformState,
    noise: &mut N,
    grounded: bool,
    action: usize,
    p: f64,
) -> Option<PlatformOutcome> {
    let PlatformState { pos, vel, enemies } = state;
    let (dy0, dev) = if action == HOP { (HOP_DY, HOP_DEV) } else { (LEAP_DY, LEAP_DEV) };
    let draws = FrameDraws::draw(noise, grounded && action != RUN && dev > 0.0);
    // The reference tests `grounded` twice, before and after the action; the action changes
    // only the velocity, so both tests agree.
    if grounded {
        match action {
            RUN => run(vel, p, draws.player),
            _ => jump_to(vel, p, dy0, dev, draws.jitter, draws.player),
        }
        ground_bound(vel);
    } else {
        fall(vel, draws.player);
    }
    // The enemy of the player's platform patrols; one branch per platform keeps each patrol's
    // bounds constant.
    let past_platform_two = pos.x > PLATFORMS[1].pos.x;
    advance(pos, vel);
    let [first, second] = enemies;
    if past_platform_two {
        enemy_update(&mut second.x, &mut second.dx, &PLATFORMS[1], draws.enemy);
    } else {
        enemy_update(&mut first.x, &mut first.dx, &PLATFORMS[0], draws.enemy);
    }
    // Outside the bands no platform or enemy can be touched: most airborne frames test nothing.
    if within(PLATFORM_BAND, pos.y) {
        for plat in &PLATFORMS {
            if colliding(*pos, plat.pos, plat.size) {
                decollide(pos, vel, plat);
                vel.x = 0.0;
            }
        }
    }
    let fell = pos.y < FLOOR_Y;
    let near_enemies = within(ENEMY_BAND, pos.y);
    if pos.x >= RIGHT_BOUND {
        Some(PlatformOutcome::Goal)
    } else if near_enemies && touches_enemy(*pos, enemies[0].x) {
        Some(PlatformOutcome::Enemy1)
    } else if near_enemies && touches_enemy(*pos, enemies[1].x) {
        Some(PlatformOutcome::Enemy2)
    } else if fell && pos.x < PLATFORMS[1].pos.x {
        Some(PlatformOutcome::Gap1)
    } else if fell {
        Some(PlatformOutcome::Gap2)
    } else {
        None
    }
}

/// A decision's reward: the x displacement over the level's length, counted only up to the
/// goal's x when it reached the goal.
fn decision_reward(xpos: f64, state: &PlatformState, outcome: Option<PlatformOutcome>) -> f64 {
    let x = if outcome == Some(PlatformOutcome::Goal) { RIGHT_BOUND } else { state.pos.x };
    (x - xpos) / TOTAL_WIDTH
}

impl<N: Noise> Env for PlatformEnv<N> {
    fn name(&self) -> &'static str {
        "platform"
    }

    fn observation_space(&self) -> &BoxSpace {
        &self.observation_space
    }

    fn action_space(&self) -> &ParamActionSpace {
        &self.action_space
    }

    fn max_episode_steps(&self) -> Option<u32> {
        self.params.max_steps
    }

    fn reset(&mut self, seed: Option<u64>) -> &[f64] {
        if let Some(seed) = seed {
            self.noise.reseed(seed);
        }
        self.start(PlatformState::initial());
        &self.obs[..self.obs_dim()]
    }

    fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
        if !self.running {
            return Err(EnvError::NeedsReset);
        }
        self.action_space.check(action)?;
        let p = self.executed_param(action);
        self.executed = [p];
        let xpos = self.state.pos.x;
        self.recorder.clear();
        let mut frames = 0;
        let mut remaining = RUN_SECONDS;
        let mut state = self.state;
        let mut grounded = on_platforms(state.pos);
        let mut outcome = loop {
            let outcome = frame(&mut state, &mut self.noise, grounded, action.index, p);
            self.recorder.push(|| state.to_raw());
            frames += 1;
            grounded = on_platforms(state.pos);
            let running = if action.index == RUN {
                remaining -= DT;
                remaining > 0.0
            } else {
                !grounded
            };
            if outcome.is_some() || !running {
                break outcome;
            }
        };
        let reward = decision_reward(xpos, &state, outcome);
        self.state = state;
        self.steps += 1;
        let truncated = outcome.is_none() && self.params.max_steps == Some(self.steps);
        if truncated {
            outcome = Some(PlatformOutcome::Timeout);
        }
        self.refresh();
        self.outcome = outcome;
        self.running = outcome.is_none();
        if let Err(err) = self.noise.end_step() {
            self.running = false;
            return Err(err.into());
        }
        Ok(Step {
            obs: &self.obs[..self.obs_dim()],
            reward,
            terminated: outcome.is_some() && !truncated,
            truncated,
            frames,
            executed: &self.executed,
        })
    }

    fn observation(&self) -> &[f64] {
        &self.obs[..self.obs_dim()]
    }

    fn state(&self) -> &[f64] {
        &self.raw
    }

    fn outcome(&self) -> Option<Outcome> {
        self.outcome.map(|o| Outcome { label: o.label(), success: o == PlatformOutcome::Goal })
    }

    /// Records the raw state ([`Env::state`] layout) after every simulated frame of each step;
    /// off by default, when it costs nothing. Empty after a reset and after a step that simulated
    /// nothing.
    fn record_frames(&mut self, on: bool) -> bool {
        self.recorder.set(on);
        true
    }

    fn recorded_frames(&self) -> &[f64] {
        self.recorder.frames()
    }

    fn noise_state(&self) -> Option<NoiseState> {
        self.noise.snapshot()
    }

    fn restore_noise(&mut self, state: &NoiseState) -> Result<(), EnvError> {
        if self.noise.restore(state) { Ok(()) } else { Err(EnvError::NoiseNotRestorable { env: self.name() }) }
    }
}

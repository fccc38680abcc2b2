//! `check_env`: a Rust analogue of Gymnasium's environment checker, run by every domain's tests.
//!
//! It drives twin instances of an environment with identical random actions — including
//! parameters outside the action space and malformed actions — and checks the contract of
//! [`Env`]: seeding, determinism, observation bounds, the variant's parameter handling,
//! `terminated`/`truncated` semantics, step limits, and that failed steps change nothing.

use std::fmt;

use rand::RngExt;

use crate::action::ParamAction;
use crate::env::Env;
use crate::error::{ActionError, EnvError};
use crate::seed::{Rng, derive_seed, rng_from_seed};
use crate::space::{BoxSpace, ParamActionSpace};

/// What `check_env` exercises.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOptions {
    /// Seeds given to `reset(Some(seed))`; each starts a series of episodes (default 0..4).
    pub seeds: Vec<u64>,
    /// Episodes per seed: the first after `reset(Some(seed))`, the rest after `reset(None)`
    /// (default 3).
    pub episodes_per_seed: usize,
    /// How far sampled parameters may leave the box, as a fraction of its width on each side
    /// (default 0.5), to exercise the variant's clipping.
    pub out_of_range: f64,
    /// Whether the environment's dynamics or resets are random, so that an episode after
    /// `reset(None)` must differ from a reseeded one (default true).
    pub stochastic: bool,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self { seeds: (0..4).collect(), episodes_per_seed: 3, out_of_range: 0.5, stochastic: true }
    }
}

/// The parameters the environment is expected to execute for a well-formed action.
pub type ParamHandling = fn(&ParamActionSpace, &ParamAction) -> Vec<f64>;

/// The gym ports' handling: parameters clipped into the action's box.
pub fn clip_to_space(space: &ParamActionSpace, action: &ParamAction) -> Vec<f64> {
    let mut clipped = action.clone();
    match space.clip(&mut clipped) {
        Ok(()) => clipped.params,
        Err(_) => Vec::new(),
    }
}

/// How much `check_env` ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CheckSummary {
    /// Episodes run (per twin).
    pub episodes: usize,
    /// Steps run (per twin).
    pub steps: usize,
    /// Malformed actions that were correctly refused.
    pub refused_actions: usize,
}

/// A broken promise of the [`Env`] contract.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ContractViolation(pub String);

impl fmt::Display for ContractViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "environment contract violated: {}", self.0)
    }
}

impl std::error::Error for ContractViolation {}

macro_rules! ensure {
    ($cond:expr, $($msg:tt)+) => {
        if !$cond {
            return Err(ContractViolation(format!($($msg)+)));
        }
    };
}

/// One step as seen from outside, compared bit for bit between twins.
#[derive(Debug, Clone, PartialEq)]
struct Record {
    obs: Vec<u64>,
    state: Vec<u64>,
    reward: u64,
    terminated: bool,
    truncated: bool,
    frames: u32,
    executed: Vec<u64>,
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Runs the contract checks on environments built by `make`, expecting `handling` of the
/// parameters; returns what it ran, or the first violation.
pub fn check_env<E, F>(
    mut make: F,
    handling: ParamHandling,
    options: &CheckOptions,
) -> Result<CheckSummary, ContractViolation>
where
    E: Env,
    F: FnMut() -> E,
{
    let mut summary = CheckSummary::default();
    let mut fresh = make();
    let probe = fresh.action_space().sample(&mut rng_from_seed(0));
    ensure!(
        matches!(fresh.step(&probe), Err(EnvError::NeedsReset)),
        "step before the first reset must fail with NeedsReset"
    );
    for &seed in &options.seeds {
        let (mut a, mut b) = (make(), make());
        let mut first: Option<(Vec<u64>, Vec<ParamAction>, Vec<Record>)> = None;
        for episode in 0..options.episodes_per_seed {
            let reset_seed = (episode == 0).then_some(seed);
            let obs_a = bits(a.reset(reset_seed));
            let obs_b = bits(b.reset(reset_seed));
            ensure!(obs_a == obs_b, "seed {seed} episode {episode}: twin resets gave different observations");
            check_observation(&a, "reset")?;
            let mut policy = rng_from_seed(derive_seed(seed, "check-env-policy", episode as u64));
            let (actions, records) = twin_episode(&mut a, &mut b, &mut policy, handling, options, &mut summary)?;
            summary.episodes += 1;
            match &first {
                None => first = Some((obs_a, actions, records)),
                Some((first_obs, _, first_records)) if options.stochastic => {
                    let mut c = make();
                    let obs_c = bits(c.reset(Some(seed)));
                    let replayed = replay(&mut c, &actions)?;
                    ensure!(
                        obs_c != obs_a || replayed != records,
                        "seed {seed} episode {episode}: reset(None) repeated the reseeded episode; it must continue the stream"
                    );
                    ensure!(
                        first_obs != &obs_a || first_records != &records,
                        "seed {seed} episode {episode}: reset(None) repeated the first episode"
                    );
                }
                Some(_) => {}
            }
        }
        if let Some((first_obs, actions, records)) = &first {
            ensure!(
                &bits(a.reset(Some(seed))) == first_obs,
                "seed {seed}: reset(Some(seed)) on a used environment did not reproduce the first observation"
            );
            ensure!(
                &replay(&mut a, actions)? == records,
                "seed {seed}: reseeding did not reproduce the first episode for the same actions"
            );
        }
    }
    Ok(summary)
}

/// Replays `actions` from the current state until they run out or the episode ends,
/// recording each step.
fn replay<E: Env>(env: &mut E, actions: &[ParamAction]) -> Result<Vec<Record>, ContractViolation> {
    let mut records: Vec<Record> = Vec::with_capacity(actions.len());
    for (i, action) in actions.iter().enumerate() {
        let record =
            record_step(env, action).map_err(|e| ContractViolation(format!("replayed step {i} failed: {e}")))?;
        let done = record.terminated || record.truncated;
        records.push(record);
        if done {
            break;
        }
    }
    Ok(records)
}

fn record_step<E: Env>(env: &mut E, action: &ParamAction) -> Result<Record, EnvError> {
    let step = env.step(action)?;
    let (obs, reward, terminated, truncated, frames, executed) =
        (bits(step.obs), step.reward.to_bits(), step.terminated, step.truncated, step.frames, bits(step.executed));
    Ok(Record { obs, state: bits(env.state()), reward, terminated, truncated, frames, executed })
}

fn check_observation<E: Env>(env: &E, when: &str) -> Result<(), ContractViolation> {
    let obs = env.observation();
    ensure!(
        env.observation_space().contains(obs),
        "observation after {when} is outside the observation space: {obs:?}"
    );
    ensure!(env.state().iter().all(|v| v.is_finite()), "state after {when} is not finite: {:?}", env.state());
    Ok(())
}

/// `space` with every parameter box widened by `out_of_range` of its width on each side.
fn widened(space: &ParamActionSpace, out_of_range: f64) -> Result<ParamActionSpace, ContractViolation> {
    let wide = space.actions().iter().map(|spec| {
        let (low, high) = spec
            .params
            .low()
            .iter()
            .zip(spec.params.high())
            .map(|(&lo, &hi)| {
                let margin = (hi - lo) * out_of_range;
                (lo - margin, hi + margin)
            })
            .unzip();
        BoxSpace::new(low, high).map(|b| (spec.name.clone(), b))
    });
    wide.collect::<Result<Vec<_>, _>>()
        .and_then(ParamActionSpace::new)
        .map_err(|e| ContractViolation(format!("cannot widen the action space by {out_of_range}: {e}")))
}

/// The malformed variants of `action` that every environment must refuse.
fn malformed(space: &ParamActionSpace, action: &ParamAction) -> Vec<ParamAction> {
    let mut bad =
        vec![ParamAction::new(space.num_actions(), action.params.clone()), ParamAction::new(usize::MAX, Vec::new())];
    let mut longer = action.clone();
    longer.params.push(0.0);
    bad.push(longer);
    if !action.params.is_empty() {
        let mut shorter = action.clone();
        shorter.params.pop();
        bad.push(shorter);
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut non_finite = action.clone();
            non_finite.params[0] = value;
            bad.push(non_finite);
        }
        if let Some(limit) = space.param_limit() {
            let mut too_large = action.clone();
            too_large.params[0] = -2.0 * limit;
            bad.push(too_large);
        }
    }
    bad
}

fn twin_episode<E: Env>(
    a: &mut E,
    b: &mut E,
    policy: &mut Rng,
    handling: ParamHandling,
    options: &CheckOptions,
    summary: &mut CheckSummary,
) -> Result<(Vec<ParamAction>, Vec<Record>), ContractViolation> {
    let space = a.action_space().clone();
    let wide = widened(&space, options.out_of_range)?;
    let limit = a.max_episode_steps();
    let mut actions = Vec::new();
    let mut records = Vec::new();
    loop {
        let t = records.len();
        let action = wide.sample(policy);
        if policy.random_bool(0.3) {
            for bad in malformed(&space, &action) {
                let before = (bits(a.observation()), bits(a.state()));
                match a.step(&bad) {
                    Err(EnvError::Action(
                        ActionError::UnknownAction { .. }
                        | ActionError::WrongParamCount { .. }
                        | ActionError::NonFiniteParam { .. }
                        | ActionError::ParamTooLarge { .. },
                    )) => summary.refused_actions += 1,
                    other => {
                        return Err(ContractViolation(format!(
                            "step {t}: malformed action {bad:?} was not refused with an action error: {other:?}"
                        )));
                    }
                }
                ensure!(
                    before == (bits(a.observation()), bits(a.state())),
                    "step {t}: a refused action changed the environment"
                );
            }
        }
        let ra =
            record_step(a, &action).map_err(|e| ContractViolation(format!("step {t} of {action:?} failed: {e}")))?;
        let rb = record_step(b, &action).map_err(|e| ContractViolation(format!("twin step {t} failed: {e}")))?;
        ensure!(ra == rb, "step {t}: twins diverged for the same seed and action {action:?}");
        check_observation(a, &format!("step {t}"))?;
        ensure!(ra.obs.len() == a.observation_space().dim(), "step {t}: observation has the wrong length");
        ensure!(f64::from_bits(ra.reward).is_finite(), "step {t}: reward is not finite");
        let expected = bits(&handling(&space, &action));
        ensure!(
            ra.executed == expected,
            "step {t}: parameters {:?} were executed as {:?}, expected {:?}",
            action.params,
            ra.executed.iter().map(|&v| f64::from_bits(v)).collect::<Vec<_>>(),
            expected.iter().map(|&v| f64::from_bits(v)).collect::<Vec<_>>()
        );
        ensure!(!(ra.terminated && ra.truncated), "step {t}: both terminated and truncated");
        let steps = t + 1;
        if let Some(max) = limit {
            ensure!(steps <= max as usize, "episode exceeded max_episode_steps = {max}");
            ensure!(!ra.truncated || steps == max as usize, "step {t}: truncated before the step limit {max}");
        }
        let done = ra.terminated || ra.truncated;
        actions.push(action.clone());
        records.push(ra);
        summary.steps += 1;
        if done {
            ensure!(a.outcome().is_some(), "a finished episode has no outcome");
            let before = (bits(a.observation()), bits(a.state()));
            ensure!(
                matches!(a.step(&action), Err(EnvError::NeedsReset)),
                "stepping a finished episode must fail with NeedsReset"
            );
            ensure!(
                before == (bits(a.observation()), bits(a.state())),
                "stepping a finished episode changed the environment"
            );
            return Ok((actions, records));
        }
        ensure!(a.outcome().is_none(), "step {t}: a running episode has an outcome");
    }
}

#[cfg(test)]
mod tests {
    //! The checker itself must catch broken environments.

    use super::*;
    use crate::env::{Outcome, Step};
    use crate::noise::{LiveNoise, Noise};
    use crate::space::BoxSpace;

    /// A one-dimensional walk: `move(dx)` adds `dx + 0.1·Z` to the position; the episode
    /// terminates beyond ±3 and is truncated after 10 steps. `bug` breaks one promise.
    struct Walk {
        bug: Option<&'static str>,
        noise: LiveNoise,
        x: [f64; 1],
        steps: u32,
        running: bool,
        executed: [f64; 1],
        obs_space: BoxSpace,
        space: ParamActionSpace,
    }

    impl Walk {
        fn new(bug: Option<&'static str>) -> Self {
            Self {
                bug,
                noise: LiveNoise::new(0),
                x: [0.0],
                steps: 0,
                running: false,
                executed: [0.0],
                obs_space: BoxSpace::new(vec![-5.0], vec![5.0]).unwrap(),
                space: ParamActionSpace::new([("move", BoxSpace::new(vec![-1.0], vec![1.0]).unwrap())]).unwrap(),
            }
        }
    }

    impl Env for Walk {
        fn name(&self) -> &'static str {
            "walk"
        }
        fn observation_space(&self) -> &BoxSpace {
            &self.obs_space
        }
        fn action_space(&self) -> &ParamActionSpace {
            &self.space
        }
        fn max_episode_steps(&self) -> Option<u32> {
            Some(10)
        }
        fn reset(&mut self, seed: Option<u64>) -> &[f64] {
            match (seed, self.bug) {
                (Some(seed), _) => self.noise.reseed(seed),
                (None, Some("reseeds")) => self.noise.reseed(0),
                (None, _) => {}
            }
            self.x = [self.noise.std_normal()];
            self.steps = 0;
            self.running = true;
            &self.x
        }
        fn step(&mut self, action: &ParamAction) -> Result<Step<'_>, EnvError> {
            if self.bug == Some("mutates on error") {
                self.x[0] += 0.5;
            }
            if !self.running {
                return Err(EnvError::NeedsReset);
            }
            self.space.check(action)?;
            let dx =
                if self.bug == Some("does not clip") { action.params[0] } else { action.params[0].clamp(-1.0, 1.0) };
            self.executed = [dx];
            self.x[0] += dx + 0.1 * self.noise.std_normal();
            if self.bug == Some("leaves its space") {
                self.x[0] *= 10.0;
            }
            self.steps += 1;
            let terminated = self.x[0].abs() > 3.0;
            let truncated = !terminated && self.steps == 10;
            self.running = !(terminated || truncated);
            Ok(Step {
                obs: &self.x,
                reward: -self.x[0].abs(),
                terminated,
                truncated,
                frames: 1,
                executed: &self.executed,
            })
        }
        fn observation(&self) -> &[f64] {
            &self.x
        }
        fn state(&self) -> &[f64] {
            &self.x
        }
        fn outcome(&self) -> Option<Outcome> {
            (!self.running).then_some(Outcome { label: "end", success: false })
        }
    }

    #[test]
    fn a_correct_environment_passes() {
        let summary = check_env(|| Walk::new(None), clip_to_space, &CheckOptions::default()).unwrap();
        assert!(summary.episodes == 12 && summary.steps > 12 && summary.refused_actions > 0, "{summary:?}");
    }

    #[test]
    fn broken_environments_are_caught() {
        for (bug, symptom) in [
            ("reseeds", "reset(None) repeated"),
            ("mutates on error", "changed the environment"),
            ("does not clip", "were executed as"),
            ("leaves its space", "outside the observation space"),
        ] {
            let err = check_env(|| Walk::new(Some(bug)), clip_to_space, &CheckOptions::default()).unwrap_err();
            assert!(err.to_string().contains(symptom), "{bug}: {err}");
        }
    }
}

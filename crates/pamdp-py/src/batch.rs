//! N live simulators stepped together, with Gymnasium's vector-environment semantics: a time
//! limit counted per copy (as `TimeLimit` counts it) and next-step autoreset (a copy whose
//! episode ended in the previous call is reset instead of stepped, and reports reward 0).
//!
//! Pure Rust, so it is tested without an interpreter; `vector.rs` exposes it to Python.

use numpy::ndarray::ArrayView2;
use pamdp_core::{ActionError, EnvError, ParamAction, ParamActionSpace, unknown_action};
use pamdp_domains::{BoxedEnv, Domain, EnvSpec};
use rayon::prelude::*;

use crate::actions::shape_text;

/// The parameters of a batch of actions, as Gymnasium lays them out.
#[derive(Debug, Clone)]
pub enum BatchParams<'a> {
    /// The batched `Tuple` action space's layout: one `(n, d_a)` array per discrete action `a`,
    /// of which row `i` of the chosen action's array is read.
    PerAction(Vec<ArrayView2<'a, f64>>),
    /// One `(n, max_d)` array: row `i` holds copy `i`'s parameters, padded at the end.
    Compact(ArrayView2<'a, f64>),
}

impl BatchParams<'_> {
    /// Checks the arrays' shapes against `n` copies of `space`.
    fn check_shapes(&self, n: usize, space: &ParamActionSpace) -> Result<(), BatchError> {
        let shape_error = |what: String, expected: (usize, usize), got: &[usize]| {
            Err(BatchError::Shape(format!("{what} must have shape {expected:?}, got {}", shape_text(got))))
        };
        match self {
            BatchParams::PerAction(arrays) => {
                if arrays.len() != space.num_actions() {
                    return Err(BatchError::Shape(format!(
                        "the parameters must be one array per action ({}), got {}",
                        space.num_actions(),
                        arrays.len()
                    )));
                }
                for (a, array) in arrays.iter().enumerate() {
                    let expected = (n, space.actions()[a].params.dim());
                    if array.dim() != expected {
                        return shape_error(format!("the parameters of action {a}"), expected, array.shape());
                    }
                }
            }
            BatchParams::Compact(array) => {
                let expected = (n, space.max_param_dim());
                if array.dim() != expected {
                    return shape_error("the parameter array".into(), expected, array.shape());
                }
            }
        }
        Ok(())
    }

    /// Sets `action` to `a` with copy `i`'s parameters for it (of dimension `dim`).
    fn load_into(&self, i: usize, a: usize, dim: usize, action: &mut ParamAction) {
        action.index = a;
        let out = &mut action.params;
        out.clear();
        let row = match self {
            BatchParams::PerAction(arrays) => arrays[a].row(i),
            BatchParams::Compact(array) => array.row(i),
        };
        out.extend(row.iter().take(dim));
    }
}

/// Why a batch could not be stepped or built. Nothing was stepped when one is returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// An array's length or shape does not fit the batch.
    #[error("{0}")]
    Shape(String),
    /// Copy `copy`'s action index is not one of the actions.
    #[error("environment {copy}: {}", unknown_action(index, *count))]
    Index {
        /// The copy's index.
        copy: usize,
        /// The index given.
        index: i64,
        /// The number of actions.
        count: usize,
    },
    /// Copy `copy`'s action does not fit the action space.
    #[error("environment {copy}: {cause}")]
    Action {
        /// The copy's index.
        copy: usize,
        /// What is wrong with its action.
        cause: ActionError,
    },
    /// `step` before the first `reset`.
    #[error("reset the vector environment before the first step")]
    NeedsReset,
    /// A simulator refused a checked action (not expected to happen).
    #[error("environment {copy}: {cause}")]
    Env {
        /// The copy's index.
        copy: usize,
        /// The simulator's error.
        cause: EnvError,
    },
    /// The thread pool could not be built.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// The threads asked for.
        threads: usize,
        /// The pool's error.
        message: String,
    },
    /// Zero threads were asked for.
    #[error("num_threads must be at least 1")]
    NoThreads,
    /// More copies were asked for than memory can hold.
    #[error("cannot allocate {n} environments (num_envs): not enough memory")]
    TooMany {
        /// The copies asked for.
        n: usize,
    },
}

/// One call's results, one entry per copy (observations row by row).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BatchStep {
    /// The observations, `n × obs_dim`, as float32.
    pub obs: Vec<f32>,
    /// The rewards (0 for a copy that was reset).
    pub rewards: Vec<f64>,
    /// Whether each copy's episode terminated.
    pub terminated: Vec<bool>,
    /// Whether each copy's episode was truncated (its own limit, or the batch's step limit).
    pub truncated: Vec<bool>,
    /// The simulator frames each copy ran (0 for a reset).
    pub frames: Vec<u32>,
    /// The parameters as each copy executed them, `n × max_param_dim`, padded with zeros (all
    /// zeros for a copy that was reset).
    pub executed: Vec<f64>,
    /// Whether each copy was reset in this call instead of stepped.
    pub was_reset: Vec<bool>,
    /// For each copy whose episode ended in this call, its outcome `(label, success)`.
    pub outcomes: Vec<Option<(&'static str, bool)>>,
}

/// One copy's scalar results of a call.
#[derive(Debug, Clone, Copy, Default)]
struct CopyStep {
    reward: f64,
    terminated: bool,
    truncated: bool,
    frames: u32,
    was_reset: bool,
    outcome: Option<(&'static str, bool)>,
}

/// One simulator with its action buffer and its episode's progress.
struct Instance {
    env: BoxedEnv,
    action: ParamAction,
    steps: u32,
    ended: bool,
}

impl Instance {
    /// Steps the copy with its loaded action, or resets it if its episode ended; writes its
    /// observation and executed parameters into its rows.
    fn advance(
        &mut self,
        limit: Option<u32>,
        out: &mut CopyStep,
        obs: &mut [f32],
        executed: &mut [f64],
    ) -> Result<(), EnvError> {
        if self.ended {
            write_f32(obs, self.env.reset(None));
            executed.fill(0.0);
            *out = CopyStep { was_reset: true, ..CopyStep::default() };
            self.steps = 0;
            self.ended = false;
            return Ok(());
        }
        let step = self.env.step(&self.action)?;
        self.steps += 1;
        let truncated = step.truncated || limit.is_some_and(|limit| self.steps >= limit);
        let (reward, terminated, frames) = (step.reward, step.terminated, step.frames);
        write_f32(obs, step.obs);
        executed.fill(0.0);
        executed[..step.executed.len()].copy_from_slice(step.executed);
        self.ended = terminated || truncated;
        let outcome = self.env.outcome().map(|o| (o.label, o.success));
        *out = CopyStep { reward, terminated, truncated, frames, was_reset: false, outcome };
        Ok(())
    }
}

/// One copy with its rows of the outputs, as the stepping loops zip them.
type WorkItem<'a> = (((&'a mut Instance, &'a mut CopyStep), &'a mut [f32]), &'a mut [f64]);

fn write_f32(out: &mut [f32], values: &[f64]) {
    for (o, &v) in out.iter_mut().zip(values) {
        *o = v as f32;
    }
}

/// N live simulators of one environment ([`EnvSpec`]), stepped on one thread or on a pool of them
/// (each copy owns its random stream, so the results do not depend on the number of threads).
pub struct BatchSim {
    copies: Vec<Instance>,
    domain: Domain,
    limit: Option<u32>,
    started: bool,
    obs_dim: usize,
    max_dim: usize,
    pool: Option<rayon::ThreadPool>,
}

impl BatchSim {
    /// `n` copies of `spec` (checked by [`EnvSpec::validate`]), each truncated after `limit`
    /// decisions (`None`: only the simulator's own limit), stepped on `threads` threads (1: the
    /// caller's). No episode runs until [`BatchSim::reset`].
    pub fn new(spec: EnvSpec, n: usize, limit: Option<u32>, threads: usize) -> Result<Self, BatchError> {
        // A number of copies beyond the memory is an error, not an aborted process.
        let mut copies: Vec<Instance> = Vec::new();
        copies.try_reserve_exact(n).map_err(|_| BatchError::TooMany { n })?;
        copies.extend((0..n).map(|i| {
            let env = spec.live(i as u64);
            let action = ParamAction::new(0, Vec::with_capacity(env.action_space().max_param_dim()));
            Instance { env, action, steps: 0, ended: false }
        }));
        let first = copies.first().map(|c| &c.env);
        let pool = match threads {
            0 => return Err(BatchError::NoThreads),
            1 => None,
            _ => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| BatchError::Threads { threads, message: e.to_string() })?,
            ),
        };
        Ok(Self {
            obs_dim: first.map_or(0, |env| env.observation_space().dim()),
            max_dim: first.map_or(0, |env| env.action_space().max_param_dim()),
            copies,
            domain: spec.domain,
            limit,
            started: false,
            pool,
        })
    }

    /// The number of copies.
    pub fn len(&self) -> usize {
        self.copies.len()
    }

    /// Whether there are no copies.
    pub fn is_empty(&self) -> bool {
        self.copies.is_empty()
    }

    /// The domain.
    pub fn domain(&self) -> Domain {
        self.domain
    }

    /// The copies' action space (`None` for an empty batch).
    pub fn action_space(&self) -> Option<&ParamActionSpace> {
        self.copies.first().map(|c| c.env.action_space())
    }

    /// The longest parameter vector of any action.
    pub fn max_param_dim(&self) -> usize {
        self.max_dim
    }

    /// The observation length.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Copy `i`'s raw simulator state.
    pub fn state(&self, i: usize) -> Option<&[f64]> {
        self.copies.get(i).map(|c| c.env.state())
    }

    /// Starts an episode in every copy; `seeds[i] = Some(s)` reseeds copy `i` first, `None`
    /// continues its stream. Returns the observations, `n × obs_dim`.
    pub fn reset(&mut self, seeds: &[Option<u64>]) -> Result<Vec<f32>, BatchError> {
        if seeds.len() != self.len() {
            return Err(BatchError::Shape(format!("{} seeds for {} environments", seeds.len(), self.len())));
        }
        let mut obs = vec![0.0; self.len() * self.obs_dim];
        for ((copy, seed), row) in self.copies.iter_mut().zip(seeds).zip(obs.chunks_mut(self.obs_dim.max(1))) {
            write_f32(row, copy.env.reset(*seed));
            copy.steps = 0;
            copy.ended = false;
        }
        self.started = true;
        Ok(obs)
    }

    /// One decision in every copy: copy `i` carries out `(indices[i], its row of params)`, or
    /// is reset if its episode ended in the previous call (its action is then ignored).
    /// Every action is checked before any copy moves, so an error leaves all copies as they were.
    pub fn step(&mut self, indices: &[i64], params: &BatchParams<'_>) -> Result<BatchStep, BatchError> {
        if !self.started {
            return Err(BatchError::NeedsReset);
        }
        let n = self.len();
        if indices.len() != n {
            return Err(BatchError::Shape(format!("{} action indices for {n} environments", indices.len())));
        }
        if let Some(copy) = self.copies.first() {
            params.check_shapes(n, copy.env.action_space())?;
        }
        self.load_actions(indices, params)?;
        self.step_loaded()
    }

    /// Fills the action of every copy that will step, checking it.
    fn load_actions(&mut self, indices: &[i64], params: &BatchParams<'_>) -> Result<(), BatchError> {
        for (i, (copy, &index)) in self.copies.iter_mut().zip(indices).enumerate() {
            if copy.ended {
                continue;
            }
            let space = copy.env.action_space();
            let count = space.num_actions();
            let a = usize::try_from(index).ok().filter(|&a| a < count).ok_or(BatchError::Index {
                copy: i,
                index,
                count,
            })?;
            params.load_into(i, a, space.actions()[a].params.dim(), &mut copy.action);
            space.check(&copy.action).map_err(|cause| BatchError::Action { copy: i, cause })?;
        }
        Ok(())
    }

    fn step_loaded(&mut self) -> Result<BatchStep, BatchError> {
        let n = self.len();
        let (obs_width, exec_width) = (self.obs_dim.max(1), self.max_dim.max(1));
        let mut results = vec![CopyStep::default(); n];
        let mut obs = vec![0.0f32; n * obs_width];
        let mut executed = vec![0.0; n * exec_width];
        let limit = self.limit;
        let work = |(((copy, out), obs), executed): WorkItem<'_>| copy.advance(limit, out, obs, executed);
        let stepped = match &self.pool {
            None => self
                .copies
                .iter_mut()
                .zip(results.iter_mut())
                .zip(obs.chunks_mut(obs_width))
                .zip(executed.chunks_mut(exec_width))
                .map(work)
                .enumerate()
                .try_for_each(|(copy, r)| r.map_err(|cause| BatchError::Env { copy, cause })),
            Some(pool) => pool.install(|| {
                self.copies
                    .par_iter_mut()
                    .zip(results.par_iter_mut())
                    .zip(obs.par_chunks_mut(obs_width))
                    .zip(executed.par_chunks_mut(exec_width))
                    .map(work)
                    .enumerate()
                    .try_for_each(|(copy, r)| r.map_err(|cause| BatchError::Env { copy, cause }))
            }),
        };
        stepped?;
        Ok(BatchStep {
            obs,
            rewards: results.iter().map(|r| r.reward).collect(),
            terminated: results.iter().map(|r| r.terminated).collect(),
            truncated: results.iter().map(|r| r.truncated).collect(),
            frames: results.iter().map(|r| r.frames).collect(),
            executed,
            was_reset: results.iter().map(|r| r.was_reset).collect(),
            outcomes: results.iter().map(|r| r.outcome).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use numpy::ndarray::Array2;
    use pamdp_domains::Variant;

    use super::*;

    fn compact(rows: &[&[f64]]) -> Array2<f64> {
        let width = rows.iter().map(|r| r.len()).max().unwrap_or(0);
        Array2::from_shape_fn((rows.len(), width), |(i, j)| rows[i].get(j).copied().unwrap_or(0.0))
    }

    #[test]
    fn each_copy_steps_as_a_single_env_with_the_same_seed() {
        let mut batch = BatchSim::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 3, None, 1).unwrap();
        let first = batch.reset(&[Some(10), Some(11), Some(12)]).unwrap();
        let params = compact(&[&[20.0], &[300.0], &[5.0]]);
        let out = batch.step(&[0, 1, 0], &BatchParams::Compact(params.view())).unwrap();
        for (i, (index, x)) in [(0, 20.0), (1, 300.0), (0, 5.0)].into_iter().enumerate() {
            let mut single = EnvSpec::new(Domain::Platform, Variant::GymPort).live(0);
            let obs0: Vec<f32> = single.reset(Some(10 + i as u64)).iter().map(|&v| v as f32).collect();
            assert_eq!(&first[i * 9..(i + 1) * 9], obs0.as_slice());
            let step = single.step(&ParamAction::new(index, vec![x])).unwrap();
            let obs: Vec<f32> = step.obs.iter().map(|&v| v as f32).collect();
            assert_eq!(&out.obs[i * 9..(i + 1) * 9], obs.as_slice(), "copy {i}");
            assert_eq!((out.rewards[i], out.frames[i]), (step.reward, step.frames), "copy {i}");
        }
    }

    #[test]
    fn an_ended_copy_is_reset_on_the_next_call_and_reports_reward_zero() {
        let mut batch = BatchSim::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 2, Some(1), 1).unwrap();
        batch.reset(&[Some(1), Some(2)]).unwrap();
        let params = compact(&[&[10.0], &[10.0]]);
        let ended = batch.step(&[0, 0], &BatchParams::Compact(params.view())).unwrap();
        assert_eq!(ended.truncated, vec![true, true], "the batch's limit of 1 decision");
        // The indices are ignored for copies being reset: even an invalid one.
        let reset = batch.step(&[7, 7], &BatchParams::Compact(params.view())).unwrap();
        assert_eq!(reset.was_reset, vec![true, true]);
        assert_eq!((reset.rewards, reset.frames), (vec![0.0, 0.0], vec![0, 0]));
        let again = batch.step(&[0, 0], &BatchParams::Compact(params.view())).unwrap();
        assert_eq!(again.was_reset, vec![false, false]);
    }

    #[test]
    fn the_per_action_layout_reads_the_chosen_actions_array() {
        let mut a = BatchSim::new(EnvSpec::new(Domain::Goal, Variant::GymPort), 2, None, 1).unwrap();
        let mut b = BatchSim::new(EnvSpec::new(Domain::Goal, Variant::GymPort), 2, None, 1).unwrap();
        a.reset(&[Some(3), Some(4)]).unwrap();
        b.reset(&[Some(3), Some(4)]).unwrap();
        let kick = Array2::from_shape_vec((2, 2), vec![10.0, 1.0, 99.0, 99.0]).unwrap();
        let shoot = Array2::from_shape_vec((2, 1), vec![-1.0, 0.5]).unwrap();
        let per_action = BatchParams::PerAction(vec![kick.view(), shoot.view(), shoot.view()]);
        let same = compact(&[&[10.0, 1.0], &[0.5]]);
        let out_a = a.step(&[0, 2], &per_action).unwrap();
        let out_b = b.step(&[0, 2], &BatchParams::Compact(same.view())).unwrap();
        assert_eq!(out_a.obs, out_b.obs);
        assert_eq!((out_a.rewards, out_a.frames), (out_b.rewards, out_b.frames));
        assert_eq!(&out_a.executed[..3], &[10.0, 1.0, 0.5], "kick-to (10, 1), then shoot(0.5)");
        assert_eq!(out_a.executed[3], 0.0, "shoot's one parameter is padded to two");
    }

    #[test]
    fn a_bad_action_moves_no_copy() {
        let mut batch = BatchSim::new(EnvSpec::new(Domain::Platform, Variant::GymPort), 2, None, 1).unwrap();
        let start = batch.reset(&[Some(1), Some(2)]).unwrap();
        let state0 = batch.state(0).unwrap().to_vec();
        let nan = compact(&[&[10.0], &[f64::NAN]]);
        let err = batch.step(&[0, 0], &BatchParams::Compact(nan.view())).unwrap_err();
        assert!(err.to_string().starts_with("environment 1: parameter 0 of action 0 (run) is NaN"), "{err}");
        let fine = compact(&[&[10.0], &[10.0]]);
        let err = batch.step(&[0, 3], &BatchParams::Compact(fine.view())).unwrap_err();
        assert_eq!(
            err.to_string(),
            "environment 1: unknown action index 3: the action space has 3 actions (indices 0 to 2)"
        );
        let err = batch.step(&[0, -1], &BatchParams::Compact(fine.view())).unwrap_err();
        assert!(matches!(err, BatchError::Index { copy: 1, index: -1, count: 3 }), "{err}");
        assert_eq!(batch.state(0).unwrap(), state0.as_slice(), "copy 0 did not move");
        let err = batch.step(&[0], &BatchParams::Compact(fine.view())).unwrap_err();
        assert_eq!(err.to_string(), "1 action indices for 2 environments");
        let narrow = Array2::<f64>::zeros((2, 0));
        assert!(matches!(batch.step(&[0, 0], &BatchParams::Compact(narrow.view())), Err(BatchError::Shape(_))));
        assert_eq!(start.len(), 18);
    }

    #[test]
    fn stepping_before_reset_is_an_error() {
        let mut batch = BatchSim::new(EnvSpec::new(Domain::Goal, Variant::Original), 1, None, 1).unwrap();
        let params = compact(&[&[0.0, 0.0]]);
        assert_eq!(batch.step(&[0], &BatchParams::Compact(params.view())), Err(BatchError::NeedsReset));
    }

    #[test]
    fn results_do_not_depend_on_the_number_of_threads() {
        let run = |threads| {
            let mut batch = BatchSim::new(EnvSpec::new(Domain::Goal, Variant::GymPort), 37, None, threads).unwrap();
            let mut all = vec![batch.reset(&(0..37).map(|i| Some(100 + i)).collect::<Vec<_>>()).unwrap()];
            let params = Array2::from_shape_fn((37, 2), |(i, j)| (i * 3 + j) as f64 % 7.0 - 2.0);
            for t in 0..40 {
                let indices: Vec<i64> = (0..37).map(|i| (i + t) % 3).collect();
                let out = batch.step(&indices, &BatchParams::Compact(params.view())).unwrap();
                all.push(out.obs);
            }
            all
        };
        assert_eq!(run(1), run(3));
        assert!(matches!(
            BatchSim::new(EnvSpec::new(Domain::Goal, Variant::GymPort), 2, None, 0),
            Err(BatchError::NoThreads)
        ));
    }
}

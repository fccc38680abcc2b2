//! What Python sees of a training run: the callback after every episode, Ctrl-C while training
//! runs with the GIL released, and the episode records as numpy columns.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use numpy::{Element, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use pamdp_linear::{EpisodeRecord, Phase};

/// The phases in the order of their codes in the `phase` column.
const PHASES: [Phase; 4] = [Phase::Init, Phase::Enac, Phase::Relearn, Phase::Sarsa];

/// The sink of a training run started from Python: calls the callback (if any) after every
/// episode and checks for pending signals (Ctrl-C) every so often. The first error, the
/// callback's or a signal handler's, stops training and is kept for [`PySink::finish`].
pub struct PySink {
    callback: Option<Py<PyAny>>,
    first_episode: u64,
    signals: SignalPoll,
    error: Option<PyErr>,
}

impl PySink {
    /// A sink calling `callback(record)`; records number episodes from `first_episode`.
    pub fn new(callback: Option<Py<PyAny>>, first_episode: u64) -> Self {
        Self { callback, first_episode, signals: SignalPoll::new(), error: None }
    }

    /// The trainer's sink: whether training goes on after `record`.
    pub fn after_episode(&mut self, record: &EpisodeRecord) -> ControlFlow<()> {
        match self.goes_on(record) {
            Ok(true) => ControlFlow::Continue(()),
            Ok(false) => ControlFlow::Break(()),
            Err(err) => {
                self.error = Some(err);
                ControlFlow::Break(())
            }
        }
    }

    /// The callback's answer (`False` or another false value but `None` stops), then the
    /// pending signals' handlers.
    fn goes_on(&mut self, record: &EpisodeRecord) -> PyResult<bool> {
        if let Some(callback) = &self.callback {
            let first = self.first_episode;
            let answer = Python::attach(|py| -> PyResult<bool> {
                let answer = callback.bind(py).call1((record_dict(py, record, first)?,))?;
                Ok(answer.is_none() || answer.is_truthy()?)
            })?;
            if !answer {
                return Ok(false);
            }
        }
        self.signals.poll()?;
        Ok(true)
    }

    /// The error that stopped training, if one did.
    pub fn finish(self) -> PyResult<()> {
        self.error.map_or(Ok(()), Err)
    }
}

/// Runs Python's signal handlers about every [`SignalPoll::INTERVAL`] of wall time, looking at
/// the clock only every [`SignalPoll::EPISODES`] episodes so that training without a callback
/// costs next to nothing.
struct SignalPoll {
    episodes: u32,
    last: Instant,
}

impl SignalPoll {
    const EPISODES: u32 = 64;
    const INTERVAL: Duration = Duration::from_millis(100);

    fn new() -> Self {
        Self { episodes: 0, last: Instant::now() }
    }

    /// Counts an episode; now and then runs the handlers, whose exception (`KeyboardInterrupt`
    /// for Ctrl-C) it returns.
    fn poll(&mut self) -> PyResult<()> {
        self.episodes += 1;
        if self.episodes < Self::EPISODES {
            return Ok(());
        }
        self.episodes = 0;
        if self.last.elapsed() < Self::INTERVAL {
            return Ok(());
        }
        self.last = Instant::now();
        Python::attach(|py| py.check_signals())
    }
}

/// The episode number of `record` over the agent's whole training.
fn episode_number(first_episode: u64, record: &EpisodeRecord) -> i64 {
    i64::try_from(first_episode + record.episode).unwrap_or(i64::MAX)
}

/// One record as the callback receives it: the keys of the columns, Python scalars.
fn record_dict<'py>(py: Python<'py>, record: &EpisodeRecord, first_episode: u64) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("episode", episode_number(first_episode, record))?;
    dict.set_item("phase", record.phase.as_str())?;
    dict.set_item("return", record.ret)?;
    dict.set_item("success", record.success)?;
    dict.set_item("decisions", record.decisions)?;
    dict.set_item("frames", record.frames)?;
    Ok(dict)
}

/// The records as numpy columns: `episode` (int64, from `first_episode`), `phase` (str),
/// `return` (float64), `success` (bool), `decisions` and `frames` (int64).
pub fn records_to_columns<'py>(
    py: Python<'py>,
    records: &[EpisodeRecord],
    first_episode: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let columns = PyDict::new(py);
    columns.set_item("episode", column(py, records, |r| episode_number(first_episode, r)))?;
    columns.set_item("phase", phase_column(py, records)?)?;
    columns.set_item("return", column(py, records, |r| r.ret))?;
    columns.set_item("success", column(py, records, |r| r.success))?;
    columns.set_item("decisions", column(py, records, |r| i64::from(r.decisions)))?;
    columns.set_item("frames", column(py, records, |r| i64::try_from(r.frames).unwrap_or(i64::MAX)))?;
    Ok(columns)
}

fn column<'py, T: Element>(
    py: Python<'py>,
    records: &[EpisodeRecord],
    value: impl Fn(&EpisodeRecord) -> T,
) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_iter(py, records.iter().map(value))
}

/// The phases as a numpy array of str: the phase names indexed by one code per record.
fn phase_column<'py>(py: Python<'py>, records: &[EpisodeRecord]) -> PyResult<Bound<'py, PyAny>> {
    let names = py.import("numpy")?.call_method1("array", (PHASES.map(Phase::as_str),))?;
    names.get_item(column(py, records, |r| phase_code(r.phase)))
}

/// The position of `phase` in [`PHASES`].
fn phase_code(phase: Phase) -> u8 {
    PHASES.iter().position(|&p| p == phase).map_or(u8::MAX, |code| code as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_phase_code_indexes_its_phase() {
        for phase in PHASES {
            assert_eq!(PHASES[usize::from(phase_code(phase))], phase);
        }
    }
}

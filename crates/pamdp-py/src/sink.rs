//! What Python sees of a training run: the callback after every episode, a progress line,
//! Ctrl-C while training runs with the GIL released, and the episode records as numpy columns.

use std::io::Write;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use numpy::{Element, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use pamdp_core::EpisodeRecord;

/// The sink of a training run started from Python: calls the callback (if any) after every
/// episode, shows progress if asked, and checks for pending signals (Ctrl-C) every so often. The
/// first error, the callback's or a signal handler's, stops training and is kept for
/// [`PySink::finish`].
pub struct PySink {
    callback: Option<Py<PyAny>>,
    progress: Option<ProgressLine>,
    signals: SignalPoll,
    error: Option<PyErr>,
}

impl PySink {
    /// A sink calling `callback(record)`, with a progress line towards `episodes` if `progress`.
    pub fn new(callback: Option<Py<PyAny>>, progress: bool, episodes: u64) -> Self {
        let progress = progress.then(|| ProgressLine { total: episodes, done: 0, last: Instant::now() });
        Self { callback, progress, signals: SignalPoll::new(), error: None }
    }

    /// The trainer's sink: whether training goes on after `record`.
    pub fn after_episode(&mut self, record: &EpisodeRecord) -> ControlFlow<()> {
        if let Some(progress) = &mut self.progress {
            progress.tick();
        }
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
            let answer = Python::attach(|py| -> PyResult<bool> {
                let answer = callback.bind(py).call1((record_dict(py, record)?,))?;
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
        if let Some(progress) = &self.progress {
            progress.end();
        }
        self.error.map_or(Ok(()), Err)
    }
}

/// `done/total episodes` on standard error, rewritten in place about four times a second.
struct ProgressLine {
    total: u64,
    done: u64,
    last: Instant,
}

impl ProgressLine {
    fn tick(&mut self) {
        self.done += 1;
        if self.last.elapsed() >= Duration::from_millis(250) {
            self.last = Instant::now();
            self.show();
        }
    }

    fn show(&self) {
        let percent = 100.0 * self.done as f64 / self.total.max(1) as f64;
        let mut err = std::io::stderr().lock();
        // A progress line that cannot be written is not worth stopping training for.
        let _ = write!(err, "\r{}/{} episodes ({percent:.0} %)", self.done, self.total);
        let _ = err.flush();
    }

    fn end(&self) {
        self.show();
        let _ = writeln!(std::io::stderr().lock());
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

fn episode_number(record: &EpisodeRecord) -> i64 {
    i64::try_from(record.episode).unwrap_or(i64::MAX)
}

/// One record as the callback receives it: the keys of the columns, Python scalars.
fn record_dict<'py>(py: Python<'py>, record: &EpisodeRecord) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("episode", episode_number(record))?;
    dict.set_item("phase", record.phase)?;
    dict.set_item("return", record.ret)?;
    dict.set_item("success", record.success)?;
    dict.set_item("decisions", record.decisions)?;
    dict.set_item("frames", record.frames)?;
    Ok(dict)
}

/// The records as numpy columns: `episode` (int64), `phase` (str, one of `phases`), `return`
/// (float64), `success` (bool), `decisions` and `frames` (int64).
pub fn records_to_columns<'py>(
    py: Python<'py>,
    records: &[EpisodeRecord],
    phases: &[&'static str],
) -> PyResult<Bound<'py, PyDict>> {
    let columns = PyDict::new(py);
    columns.set_item("episode", column(py, records, episode_number))?;
    columns.set_item("phase", phase_column(py, records, phases)?)?;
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

/// The phases as a numpy array of str: the learner's phase labels indexed by one code per record.
fn phase_column<'py>(
    py: Python<'py>,
    records: &[EpisodeRecord],
    phases: &[&'static str],
) -> PyResult<Bound<'py, PyAny>> {
    let names = py.import("numpy")?.call_method1("array", (phases.to_vec(),))?;
    names.get_item(column(py, records, |r| phase_code(phases, r.phase)))
}

/// The position of `phase` among `phases` (the learner reports only its own labels).
fn phase_code(phases: &[&'static str], phase: &str) -> u8 {
    phases.iter().position(|&p| p == phase).map_or(u8::MAX, |code| u8::try_from(code).unwrap_or(u8::MAX))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_phase_of_every_family_has_a_code() {
        for family in pamdp_agents::registry::families() {
            let phases = family.phases();
            assert!(phases.len() < usize::from(u8::MAX), "{}", family.name());
            for (i, phase) in phases.iter().enumerate() {
                assert_eq!(usize::from(phase_code(phases, phase)), i, "{} {phase}", family.name());
            }
        }
    }
}

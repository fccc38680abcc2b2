//! The Python exceptions the core raises, and how Rust errors map onto them.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

use pamdp_core::EnvError;
use pamdp_linear::{AgentFileError as FileError, LearnError};
use pamdp_render::RenderError;

create_exception!(
    _core,
    Error,
    PyException,
    "The base class of pamdp's own errors (bad input raises ValueError or TypeError instead)."
);
create_exception!(_core, ResetNeeded, Error, "`step` was called before `reset` or after the episode ended.");
create_exception!(
    _core,
    ReplayMismatch,
    Error,
    "A replayed step consumed a different number of noise draws than were recorded for it."
);
create_exception!(
    _core,
    AgentFileError,
    Error,
    "An agent file that cannot be used: not a pamdp agent file, corrupted, or written by a newer pamdp."
);
create_exception!(
    _core,
    TrainingError,
    Error,
    "Training could not go on: a non-finite TD error or gradient, a failed eNAC solve, an environment error."
);

/// The Python exception for an environment error: bad actions and states are `ValueError`s.
pub fn env_error(err: EnvError) -> PyErr {
    let message = err.to_string();
    match err {
        EnvError::NeedsReset => ResetNeeded::new_err(message),
        EnvError::Noise(_) => ReplayMismatch::new_err(message),
        EnvError::Action(_) | EnvError::StateLength { .. } | EnvError::InvalidState { .. } => {
            PyValueError::new_err(message)
        }
    }
}

/// The Python exception for a frame or file that could not be drawn: a bad size is a
/// `ValueError`, a file that could not be written an `OSError`, anything else a [`Error`].
pub fn render_error(err: RenderError) -> PyErr {
    match err {
        RenderError::Io { path, cause } => os_error(&path.display().to_string(), &cause),
        RenderError::Size { .. } => PyValueError::new_err(err.to_string()),
        other => Error::new_err(other.to_string()),
    }
}

/// The Python exception for an agent file that could not be read or written: the operating
/// system's errors are `OSError`s (`FileNotFoundError` for a missing file) with the path as
/// their `filename`; a file that is not a usable agent file is an [`AgentFileError`].
pub fn agent_file_error(err: FileError) -> PyErr {
    match err {
        FileError::Io { path, cause } => os_error(&path.display().to_string(), &cause),
        other => AgentFileError::new_err(other.to_string()),
    }
}

/// An `OSError` (or its subclass for the error number, as Python's own `open` raises) for `path`.
fn os_error(path: &str, cause: &std::io::Error) -> PyErr {
    let text = cause.to_string();
    match cause.raw_os_error() {
        Some(code) => {
            let strerror = text.strip_suffix(&format!(" (os error {code})")).unwrap_or(&text).to_owned();
            if cause.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err((code, strerror, path.to_owned()))
            } else {
                PyOSError::new_err((code, strerror, path.to_owned()))
            }
        }
        None if cause.kind() == std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(format!("{path}: {text}")),
        None => PyOSError::new_err(format!("{path}: {text}")),
    }
}

/// The Python exception for a training run that failed: invalid parameters or budgets are
/// `ValueError`s, a failure during the run is a [`TrainingError`].
pub fn learn_error(err: LearnError) -> PyErr {
    let message = err.to_string();
    match err {
        LearnError::Param(_) | LearnError::ObservationLength { .. } => PyValueError::new_err(message),
        LearnError::Env { .. } | LearnError::NonFinite { .. } | LearnError::LeastSquares { .. } => {
            TrainingError::new_err(message)
        }
    }
}

/// A `ValueError` carrying `err`'s message.
pub fn value_error(err: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(err.to_string())
}

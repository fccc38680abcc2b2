//! The Python exceptions the core raises, and how Rust errors map onto them. A message carries
//! the whole chain of causes (`training episode 7: the Sarsa(λ) update failed: the TD error δ =
//! NaN is not finite`).

use std::error::Error as StdError;
use std::io;
use std::path::Path;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

use pamdp_agents::{AgentFileError as FileError, PresetError};
use pamdp_core::{EnvError, EvalError, LearnError};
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

/// `err`'s message followed by its causes', each after `: `.
pub fn chain(err: &dyn StdError) -> String {
    let mut message = err.to_string();
    let mut source = err.source();
    while let Some(cause) = source {
        message.push_str(": ");
        message.push_str(&cause.to_string());
        source = cause.source();
    }
    message
}

/// The Python exception for an environment error: bad actions and states are `ValueError`s.
pub fn env_error(err: EnvError) -> PyErr {
    let message = chain(&err);
    match err {
        EnvError::NeedsReset => ResetNeeded::new_err(message),
        EnvError::Noise(_) => ReplayMismatch::new_err(message),
        EnvError::Action(_) | EnvError::StateLength { .. } | EnvError::InvalidState { .. } => {
            PyValueError::new_err(message)
        }
        EnvError::NoiseNotRestorable { .. } | EnvError::External { .. } => Error::new_err(message),
    }
}

/// The Python exception for a frame or file that could not be drawn: a bad size is a
/// `ValueError`, a file that could not be written an `OSError`, anything else a [`Error`].
pub fn render_error(err: RenderError) -> PyErr {
    match err {
        RenderError::Io { path, cause } => os_error(&path, &cause),
        RenderError::Size { .. } | RenderError::Mismatch(_) => PyValueError::new_err(chain(&err)),
        other => Error::new_err(chain(&other)),
    }
}

/// The Python exception for an agent file that could not be read or written: the operating
/// system's errors are `OSError`s (`FileNotFoundError` for a missing file) with the path as
/// their `filename`; a file that is not a usable agent file is an [`AgentFileError`].
pub fn agent_file_error(err: FileError) -> PyErr {
    match err {
        // Reading a file that is not UTF-8 text fails as an I/O error, but the file is there: it is
        // just no agent file.
        FileError::Io(io) if io.cause.kind() == io::ErrorKind::InvalidData => {
            AgentFileError::new_err(format!("{}: not a valid pamdp agent file: {}", io.path.display(), io.cause))
        }
        FileError::Io(io) => os_error(&io.path, &io.cause),
        other => AgentFileError::new_err(chain(&other)),
    }
}

/// An `OSError` (or its subclass for the error number, as Python's own `open` raises) for `path`;
/// a path with a NUL byte, which no file can have, is a `ValueError` (as for `open`).
pub fn os_error(path: &Path, cause: &io::Error) -> PyErr {
    let (path, text) = (path.display().to_string(), cause.to_string());
    if cause.kind() == io::ErrorKind::InvalidInput && path.contains('\0') {
        return PyValueError::new_err(format!("embedded null byte in the path {:?}", path));
    }
    match cause.raw_os_error() {
        Some(code) => {
            let strerror = text.strip_suffix(&format!(" (os error {code})")).unwrap_or(&text).to_owned();
            if cause.kind() == io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err((code, strerror, path))
            } else {
                PyOSError::new_err((code, strerror, path))
            }
        }
        None if cause.kind() == io::ErrorKind::NotFound => PyFileNotFoundError::new_err(format!("{path}: {text}")),
        None => PyOSError::new_err(format!("{path}: {text}")),
    }
}

/// The Python exception for a training run that failed: invalid parameters or an environment
/// that does not fit are `ValueError`s, a failure during the run is a [`TrainingError`].
pub fn learn_error(err: LearnError) -> PyErr {
    let message = chain(&err);
    match err {
        LearnError::Param(_) | LearnError::Mismatch(_) => PyValueError::new_err(message),
        LearnError::Env { .. } | LearnError::Update { .. } => TrainingError::new_err(message),
    }
}

/// The Python exception for a failed greedy evaluation.
pub fn eval_error(err: EvalError) -> PyErr {
    let message = chain(&err);
    match err {
        EvalError::Mismatch(_) => PyValueError::new_err(message),
        EvalError::Env { .. } | EvalError::Observation { .. } => TrainingError::new_err(message),
    }
}

/// A preset that cannot be used is a `ValueError`.
pub fn preset_error(err: PresetError) -> PyErr {
    PyValueError::new_err(chain(&err))
}

/// A `ValueError` carrying `err`'s message.
pub fn value_error(err: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(err.to_string())
}

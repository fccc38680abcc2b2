//! The Python exceptions the core raises, and how Rust errors map onto them.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

use pamdp_core::EnvError;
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

/// The Python exception for a frame that could not be drawn.
pub fn render_error(err: RenderError) -> PyErr {
    Error::new_err(err.to_string())
}

//! [`RenderError`]: what can go wrong while recording or drawing an episode.

use std::path::PathBuf;

use pamdp_core::{EnvError, EnvMismatch, ObservationError};
use pamdp_domains::Domain;
use pamdp_domains::replay::HybridReplayError;

use crate::paint::PaintError;

/// Why recording or rendering failed. Errors about a file name it.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The bundled font could not be registered with plotters.
    #[error(transparent)]
    Font(#[from] pamdp_font::FontError),
    /// A file or directory could not be written.
    #[error("cannot write {path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// Drawing failed.
    #[error("cannot draw {target}: {cause}")]
    Draw {
        /// The file or buffer being drawn.
        target: String,
        /// The backend's error.
        cause: PaintError,
    },
    /// The GIF encoder failed.
    #[error("cannot encode the GIF {path}: {message}")]
    Gif {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A state of the wrong length was given to draw.
    #[error("a {domain} state has {expected} values, got {got}")]
    StateLength {
        /// The domain.
        domain: Domain,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// An image size that cannot be drawn.
    #[error("invalid image size {width}×{height}: {reason}")]
    Size {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// Why.
        reason: &'static str,
    },
    /// The environment refused the initial state or a step.
    #[error("step {step}: {cause}")]
    Env {
        /// The step (0 for the initial state).
        step: usize,
        /// Why.
        cause: EnvError,
    },
    /// The policy cannot act in the environment.
    #[error(transparent)]
    Mismatch(EnvMismatch),
    /// The policy refused an observation.
    #[error("step {step}: {cause}")]
    Policy {
        /// The step.
        step: usize,
        /// Why.
        cause: ObservationError,
    },
    /// A recorded episode of the later domains cannot be replayed (its environment id, its
    /// hand-made start, a step's parameters, or its length).
    #[error(transparent)]
    Hybrid(#[from] HybridReplayError),
    /// The trajectory holds no frame.
    #[error("the trajectory is empty")]
    Empty,
}

impl RenderError {
    /// A [`RenderError::Draw`] for `target` from any displayable backend error.
    pub(crate) fn draw(target: impl Into<String>, cause: PaintError) -> Self {
        RenderError::Draw { target: target.into(), cause }
    }

    /// A [`RenderError::Io`] for `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        RenderError::Io { path: path.into(), cause }
    }
}

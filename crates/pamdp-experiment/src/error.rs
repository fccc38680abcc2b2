//! The experiment errors: every one names the file (and where it can, the line or key) and the
//! problem.

use std::path::PathBuf;

use pamdp_linear::{LearnError, ParamError};

/// Why an experiment command failed.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// Reading or writing a file failed.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        cause: std::io::Error,
    },
    /// A CSV file is malformed (a bad field, a missing column, a row cut short).
    #[error("{path}: line {line}: {message}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The 1-based line number (the header is line 1).
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A config file is malformed or has a bad value.
    #[error("{path}: {message}")]
    Config {
        /// The config file.
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// Existing results do not fit the request (a different config, shards that disagree).
    #[error("{path}: {message}")]
    Mismatch {
        /// The results directory or file.
        path: PathBuf,
        /// What disagrees.
        message: String,
    },
    /// A directory holds no results to summarise or plot.
    #[error("{path}: no results ({message})")]
    NoResults {
        /// The directory.
        path: PathBuf,
        /// What is missing.
        message: String,
    },
    /// A figure could not be drawn.
    #[error("plotting {path}: {message}")]
    Plot {
        /// The figure file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A run's parameters are invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The caller asked the experiment to stop ([`crate::Progress::cancelled`]); the runs
    /// completed before are kept, and running the same experiment again resumes.
    #[error("interrupted: the completed runs are kept; run the same experiment again to resume")]
    Interrupted,
    /// A training run failed.
    #[error("run {run}: {cause}")]
    Learn {
        /// The run index.
        run: usize,
        /// The learner's error.
        cause: LearnError,
    },
}

impl ExperimentError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        Self::Io { path: path.into(), cause }
    }
}

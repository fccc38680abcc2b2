//! The experiment errors: every one names the file (and where it can, the line or key) and the
//! problem.

use std::path::PathBuf;

use pamdp_agents::csv_table::CsvError;
use pamdp_agents::files::FileError;
use pamdp_agents::{AgentFileError, PresetError};
use pamdp_core::{EvalError, LearnError, ParamError};

use crate::plot::PlotError;

/// Why an experiment command failed.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// Reading or writing a file failed.
    #[error(transparent)]
    File(#[from] FileError),
    /// A CSV file could not be read or is malformed.
    #[error(transparent)]
    Csv(#[from] CsvError),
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
    /// Another process is writing the results directory.
    #[error(
        "{path}: another pamdp process is writing this results directory; wait for it to finish, or use another --out"
    )]
    Locked {
        /// The directory.
        path: PathBuf,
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
    #[error("plotting {path}: {cause}")]
    Plot {
        /// The figure file.
        path: PathBuf,
        /// What went wrong.
        cause: PlotError,
    },
    /// A run's parameters are invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A preset cannot be used.
    #[error(transparent)]
    Preset(#[from] PresetError),
    /// An agent file or a run's checkpoint could not be written or read.
    #[error(transparent)]
    AgentFile(#[from] AgentFileError),
    /// The caller asked the experiment to stop ([`crate::Progress::cancelled`]); the runs
    /// completed before are kept (and a run in progress keeps its last checkpoint), and running
    /// the same experiment again resumes.
    #[error("interrupted: the completed runs are kept; run the same experiment again to resume")]
    Interrupted,
    /// A training run failed.
    #[error("run {run}")]
    Learn {
        /// The run index.
        run: usize,
        /// The learner's error.
        #[source]
        cause: LearnError,
    },
    /// A greedy evaluation failed.
    #[error("run {run}: {cause}")]
    Eval {
        /// The run index.
        run: usize,
        /// The evaluation's error.
        cause: EvalError,
    },
}

impl ExperimentError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        Self::File(FileError::new(path, cause))
    }
}

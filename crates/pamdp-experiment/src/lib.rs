//! # pamdp-experiment — experiments and the comparisons they reproduce
//!
//! Experiment configs as data ([`config`]), independent seeded runs ([`runner`], [`seeds`]) run
//! in parallel into resumable, shardable results directories ([`experiment`], [`shard`],
//! [`manifest`], [`checkpoint`]), the statistics of the paper's learning curves ([`summary`]),
//! figures ([`plot`], [`figures`]), the Q-PAMDP paper's reproduction with its report
//! ([`reproduce`], [`report`]) and the deep baselines' comparison with its own ([`deep`],
//! [`deep_report`]). Learners are reached only through `pamdp-agents`: a run is a
//! [`pamdp_agents::Session`].

pub mod checkpoint;
pub mod config;
pub mod deep;
pub mod deep_report;
pub mod dir_lock;
mod error;
pub mod experiment;
pub mod figures;
pub mod manifest;
pub mod plot;
pub mod report;
pub mod reproduce;
pub mod run_files;
pub mod runner;
pub mod seeds;
pub mod shard;
pub mod summary;
pub mod sweep;

pub use config::{CliOverrides, ExperimentConfig, ResolvedConfig};
pub use error::ExperimentError;
pub use experiment::{
    NoProgress, OpenedExperiment, Progress, RunReport, RunRequest, close_experiment, default_jobs, merge,
    open_experiment, run_experiment, run_experiments,
};
pub use shard::Shard;
pub use sweep::{Experiment, ResolvedSweep, run_sweep};

//! # pamdp-experiment — experiments and the paper's reproduction
//!
//! Experiment configs as data ([`config`]), independent seeded runs ([`runner`], [`seeds`]) run
//! in parallel into resumable, shardable results directories ([`experiment`], [`shard`],
//! [`manifest`]), the statistics of the paper's learning curves ([`records`], [`summary`]),
//! figures ([`plot`], [`figures`]), and the paper's reproduction with its report
//! ([`reproduce`], [`report`]).

pub mod config;
mod error;
pub mod experiment;
pub mod figures;
pub mod manifest;
pub mod plot;
pub mod records;
pub mod report;
pub mod reproduce;
pub mod runner;
pub mod seeds;
pub mod shard;
pub mod summary;

pub use config::{CliOverrides, ExperimentConfig, ResolvedConfig};
pub use error::ExperimentError;
pub use experiment::{NoProgress, Progress, RunReport, RunRequest, default_jobs, merge, run_experiment};
pub use shard::Shard;

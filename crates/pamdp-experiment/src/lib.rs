//! # pamdp-experiment — experiments and the paper's reproduction
//!
//! Experiment configs as data, independent seeded runs in parallel with resumable, shardable
//! outputs, the statistics of the paper's learning curves, plots and the reproduction report.

mod error;
pub mod plot;

pub use error::ExperimentError;

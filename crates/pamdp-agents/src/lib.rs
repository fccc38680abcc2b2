//! # pamdp-agents — learners of every family behind one interface
//!
//! The layer between the algorithm families (`pamdp-linear`, …) and everything that uses
//! learners (experiments, the command line, rendering, Python):
//!
//! * [`registry`]: every [`registry::Family`], and which one serves a preset name or an
//!   algorithm; [`AgentPreset`], a learner definition of any family, with [`overrides`];
//! * [`Session`]: one training run — the [`seeds`] tree, the training and evaluation
//!   environments, the learner, greedy evaluation — that stops and goes on exactly;
//! * [`agent_file`]: a session saved as a versioned, family-tagged JSON file;
//! * [`records`]: the per-episode and evaluation records of a run and their CSV files, written
//!   through [`files::write_atomically`] and read by [`csv_table`].

pub mod agent_file;
pub mod csv_table;
mod deep_family;
pub mod files;
mod linear_family;
pub mod overrides;
pub mod preset;
pub mod records;
pub mod registry;
pub mod seeds;
pub mod session;

pub use agent_file::{AgentFile, AgentFileError, SavedLearner, SessionState};
pub use linear_family::LinearFamily;
pub use overrides::OverrideError;
pub use preset::{AgentPreset, PresetError};
pub use records::{EpisodeRow, EvalRow, Metric};
pub use seeds::Seeds;
pub use session::{Evaluator, Session};

//! # pamdp-py — the Rust core of the `pamdp` Python package
//!
//! Built by maturin into `pamdp._core`: [`core_env::CoreEnv`], an environment of any domain
//! (Goal, Platform and the later ones, `docs/hybrid-domains.md`) with seeded, zero or recorded
//! noise and RGB rendering; [`vector::CoreVecEnv`], N copies stepped in one call ([`batch`]
//! holds its logic); [`actions`], the one reader of Python actions for both; [`agent::CoreAgent`], a training session of any learner, trained and queried from
//! Python, and [`agent::presets`], the built-in presets; [`env_agent::CoreEnvAgent`], a deep
//! agent training on a user's own Gymnasium environment stepped through Python;
//! [`experiment::run_experiment`], `pamdp run` from Python; [`remote`], its pieces for a driver
//! of many machines (the Ray driver of `pamdp.ray`); the exceptions of [`errors`]; and
//! `HARD_MOVE_ACTUATORS`, Hard Move's default number of actuators.
//! The Gymnasium environments and the stable-baselines3-style agents themselves are pure
//! Python (`python/pamdp/envs.py`, `python/pamdp/agents.py`), because a `#[pyclass]` cannot
//! subclass `gymnasium.Env`.

pub mod actions;
pub mod agent;
pub mod batch;
pub mod core_env;
pub mod env_agent;
pub mod errors;
pub mod experiment;
pub mod remote;
pub mod simulator;
pub mod sink;
pub mod vector;

use pyo3::prelude::*;

/// The `pamdp._core` extension module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<core_env::CoreEnv>()?;
    m.add_class::<vector::CoreVecEnv>()?;
    m.add_function(wrap_pyfunction!(experiment::run_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(remote::resolve_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(remote::open_experiment, m)?)?;
    m.add_class::<remote::DirectoryLock>()?;
    m.add_function(wrap_pyfunction!(remote::compute_run, m)?)?;
    m.add_function(wrap_pyfunction!(remote::store_run, m)?)?;
    m.add_function(wrap_pyfunction!(remote::close_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(remote::open_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(remote::write_sweep_report, m)?)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<agent::CoreAgent>()?;
    m.add_class::<env_agent::CoreEnvAgent>()?;
    m.add_function(wrap_pyfunction!(agent::presets, m)?)?;
    m.add("HARD_MOVE_ACTUATORS", pamdp_domains::HARD_MOVE_ACTUATORS)?;
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("ResetNeeded", py.get_type::<errors::ResetNeeded>())?;
    m.add("ReplayMismatch", py.get_type::<errors::ReplayMismatch>())?;
    m.add("AgentFileError", py.get_type::<errors::AgentFileError>())?;
    m.add("TrainingError", py.get_type::<errors::TrainingError>())?;
    Ok(())
}

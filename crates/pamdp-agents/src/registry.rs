//! The registry: every algorithm family the project has, and the one place that knows which
//! family serves a preset name or an algorithm kind. Adding a family is writing its crate and one
//! [`Family`] entry here (see `docs/architecture.md`).

use pamdp_core::{Learner, ParamError};
use pamdp_domains::EnvSpec;
use serde_json::Value;

use crate::deep_family::DeepFamily;
use crate::linear_family::LinearFamily;
use crate::preset::PresetError;

/// What every family offers the layers above it: its presets as data, and learners built from a
/// definition or restored from a saved state.
///
/// A *definition* is the family's complete description of a learner (environment, features,
/// networks, hyper-parameters) as JSON, the shape of its built-in presets and of `pamdp presets
/// NAME`; its `algorithm.kind` names the algorithm, and thereby the family.
pub trait Family: Sync {
    /// The family's name, as agent files record it (`linear`).
    fn name(&self) -> &'static str;

    /// The algorithm kinds it implements, as definitions write them in `algorithm.kind`.
    fn algorithms(&self) -> &'static [&'static str];

    /// Its built-in presets' names, in listing order.
    fn preset_names(&self) -> &'static [&'static str];

    /// Earlier names of its presets, each with the name it now has.
    fn aliases(&self) -> &'static [(&'static str, &'static str)];

    /// The phase labels its learners' records use.
    fn phases(&self) -> &'static [&'static str];

    /// The name of its built-in preset of `algorithm` on the environment `env` (its domain,
    /// variant and Hard Move's number of actuators), with the family's `schedule` option if the
    /// algorithm has several (e.g. Q-PAMDP's `1` or `inf`); why there is none otherwise.
    fn preset_for(&self, algorithm: &str, env: &EnvSpec, schedule: Option<&str>)
    -> Result<&'static str, NoPresetError>;

    /// The definition of the built-in preset `name` (a current name, not an alias).
    fn builtin(&self, name: &str) -> Option<Value>;

    /// Reads `definition` (types only, no validation): its normalised JSON and what the layers
    /// above need to know of it.
    fn parse(&self, definition: &Value) -> Result<(Value, PresetInfo), PresetError>;

    /// Checks every value of `definition` (which [`Family::parse`] accepted).
    fn validate(&self, definition: &Value) -> Result<(), ParamError>;

    /// Checks that a run of `episodes` training episodes fits the definition's schedule.
    fn check_budget(&self, definition: &Value, episodes: u64) -> Result<(), ParamError>;

    /// A learner at the start of its schedule, exploring with a generator seeded by `seed`.
    fn build(&self, definition: &Value, seed: u64) -> Result<Box<dyn Learner>, PresetError>;

    /// A learner continuing from `state` and `sidecar` (what [`Learner::state`] and
    /// [`Learner::sidecar`] gave) exactly.
    fn restore(
        &self,
        definition: &Value,
        state: &Value,
        sidecar: Option<&[u8]>,
    ) -> Result<Box<dyn Learner>, PresetError>;

    /// A learner at the start of its schedule with the weights of a version-1 agent file (`omega`,
    /// `theta`), for families that had such files.
    fn with_saved_weights(
        &self,
        definition: &Value,
        weights: &Value,
        seed: u64,
    ) -> Result<Box<dyn Learner>, PresetError> {
        let _ = (definition, weights, seed);
        Err(PresetError::Malformed {
            field: "format_version".into(),
            message: format!("{} agents have no version-1 files", self.name()),
        })
    }
}

/// What the layers above a family need to know of a definition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PresetInfo {
    /// The preset's name.
    pub name: String,
    /// One line saying what it is.
    pub description: String,
    /// The environment it trains on.
    pub env: EnvSpec,
    /// Its default number of training episodes.
    pub episodes: u64,
    /// Its algorithm kind.
    pub algorithm: &'static str,
    /// The smallest budget of a run in which the algorithm does what it is for (one update).
    pub min_episodes: u64,
}

/// Why no built-in preset fits a choice of algorithm, environment and schedule.
#[derive(Debug, thiserror::Error)]
pub enum NoPresetError {
    /// No family implements the algorithm.
    #[error("unknown algorithm `{algorithm}`; the algorithms are: {known}")]
    UnknownAlgorithm {
        /// The kind given.
        algorithm: String,
        /// Every algorithm kind, comma-separated.
        known: String,
    },
    /// The family that implements the algorithm has no preset for the choice: its reason.
    #[error(transparent)]
    Family(Box<dyn std::error::Error + Send + Sync>),
}

/// The kernel path the deep family's networks compute with in this process (`PAMDP_KERNEL` or
/// the best this CPU runs), or `None` if `PAMDP_KERNEL` names none this CPU runs (building a deep
/// learner then fails with the reason).
pub fn kernel_path() -> Option<String> {
    pamdp_deep::learner::kernel_from_env().ok().map(|k| k.path().to_string())
}

/// Every family.
static FAMILIES: [&dyn Family; 2] = [&LinearFamily, &DeepFamily];

/// Every family, in listing order.
pub fn families() -> &'static [&'static dyn Family] {
    &FAMILIES
}

/// The family that implements the algorithm kind `kind`.
pub fn family_of_algorithm(kind: &str) -> Option<&'static dyn Family> {
    families().iter().copied().find(|f| f.algorithms().contains(&kind))
}

/// Every built-in preset's name, family by family.
pub fn preset_names() -> impl Iterator<Item = &'static str> {
    families().iter().flat_map(|f| f.preset_names().iter().copied())
}

/// The current name and the family of the built-in preset called `name` (a current or an
/// earlier name).
pub fn lookup(name: &str) -> Option<(&'static str, &'static dyn Family)> {
    families().iter().copied().find_map(|f| {
        let current = f.preset_names().iter().copied().find(|n| *n == name);
        current.or_else(|| f.aliases().iter().find(|(old, _)| *old == name).map(|(_, new)| *new)).map(|n| (n, f))
    })
}

/// The built-in preset of `algorithm` on the environment `env` (see [`Family::preset_for`]).
pub fn preset_for(algorithm: &str, env: &EnvSpec, schedule: Option<&str>) -> Result<&'static str, NoPresetError> {
    let family = family_of_algorithm(algorithm).ok_or_else(|| NoPresetError::UnknownAlgorithm {
        algorithm: algorithm.to_owned(),
        known: algorithms().collect::<Vec<_>>().join(", "),
    })?;
    family.preset_for(algorithm, env, schedule)
}

/// Every phase label of every family.
pub fn phases() -> impl Iterator<Item = &'static str> {
    families().iter().flat_map(|f| f.phases().iter().copied())
}

/// Every algorithm kind of every family.
pub fn algorithms() -> impl Iterator<Item = &'static str> {
    families().iter().flat_map(|f| f.algorithms().iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_name_and_algorithm_belongs_to_exactly_one_family() {
        let names: Vec<&str> = preset_names().collect();
        for name in &names {
            assert_eq!(names.iter().filter(|n| *n == name).count(), 1, "{name}");
            assert_eq!(lookup(name).map(|(n, _)| n), Some(*name));
        }
        for kind in algorithms() {
            assert_eq!(families().iter().filter(|f| f.algorithms().contains(&kind)).count(), 1, "{kind}");
        }
        assert!(lookup("no-such-preset").is_none());
    }

    #[test]
    fn every_family_parses_and_validates_its_own_presets() {
        for family in families() {
            for name in family.preset_names() {
                let definition = family.builtin(name).unwrap();
                let (normalised, info) = family.parse(&definition).unwrap();
                assert_eq!(normalised, definition, "{name}: a built-in definition is already normalised");
                assert_eq!(info.name, *name);
                assert!(family.algorithms().contains(&info.algorithm), "{name}");
                family.validate(&definition).unwrap();
            }
        }
    }
}

//! [`AgentPreset`]: a learner definition of any family — a built-in preset, a preset file, or
//! either with overrides — with what the layers above the families need to know of it.

use std::fmt;

use pamdp_core::{Learner, ParamError};
use pamdp_domains::EnvSpec;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;

use crate::overrides::{OverrideError, merge_overrides};
use crate::registry::{self, Family, PresetInfo};

/// Why a definition cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PresetError {
    /// No built-in preset has this name.
    #[error("unknown preset `{name}`; the presets are: {known}")]
    Unknown {
        /// The name given.
        name: String,
        /// Every built-in preset, comma-separated.
        known: String,
    },
    /// The definition names an algorithm no family implements.
    #[error("field `algorithm.kind`: unknown algorithm `{kind}`; the algorithms are: {known}")]
    UnknownAlgorithm {
        /// The kind given (empty if there was none).
        kind: String,
        /// Every algorithm kind, comma-separated.
        known: String,
    },
    /// A field has the wrong type or is missing or unknown.
    #[error("field `{field}`: {message}")]
    Malformed {
        /// The field's path, e.g. `algorithm.sarsa.lambda` (`.` for the whole).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range.
    #[error(transparent)]
    Invalid(#[from] ParamError),
}

impl PresetError {
    /// The same error with `prefix.` put in front of the field it names.
    pub fn within(self, prefix: &str) -> Self {
        match self {
            PresetError::Malformed { field, message } => {
                PresetError::Malformed { field: format!("{prefix}.{field}"), message }
            }
            PresetError::Invalid(e) => PresetError::Invalid(e.within(prefix)),
            other => other,
        }
    }
}

/// A learner definition of some family, read and normalised by that family.
#[derive(Clone)]
pub struct AgentPreset {
    family: &'static dyn Family,
    definition: Value,
    info: PresetInfo,
}

impl AgentPreset {
    /// The built-in preset `name` (an earlier name gives the preset it now stands for).
    pub fn builtin(name: &str) -> Result<Self, PresetError> {
        let unknown = || PresetError::Unknown {
            name: name.to_owned(),
            known: registry::preset_names().collect::<Vec<_>>().join(", "),
        };
        let (name, family) = registry::lookup(name).ok_or_else(unknown)?;
        Self::of_family(family, &family.builtin(name).ok_or_else(unknown)?)
    }

    /// The definition `definition`, read by the family of its `algorithm.kind` (not validated:
    /// see [`AgentPreset::validate`]).
    pub fn from_definition(definition: &Value) -> Result<Self, PresetError> {
        let kind = definition.get("algorithm").and_then(|a| a.get("kind")).and_then(Value::as_str).unwrap_or_default();
        let family = registry::family_of_algorithm(kind).ok_or_else(|| PresetError::UnknownAlgorithm {
            kind: kind.to_owned(),
            known: registry::algorithms().collect::<Vec<_>>().join(", "),
        })?;
        Self::of_family(family, definition)
    }

    fn of_family(family: &'static dyn Family, definition: &Value) -> Result<Self, PresetError> {
        let (definition, info) = family.parse(definition)?;
        Ok(Self { family, definition, info })
    }

    /// This preset with `patch` (a partial tree of its fields) merged in: every key must name a
    /// field, and every value must have its field's type (not validated: see
    /// [`AgentPreset::validate`]).
    pub fn with_overrides(&self, patch: &Value) -> Result<Self, OverrideError> {
        let merged = merge_overrides(&self.definition, patch)?;
        Self::of_family(self.family, &merged).map_err(|e| match e {
            PresetError::Malformed { field, message } => OverrideError { key: field, message },
            other => OverrideError { key: String::new(), message: other.to_string() },
        })
    }

    /// Checks every value once, naming the field of the first that is out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.family.validate(&self.definition)
    }

    /// Checks that a run of `episodes` training episodes fits the schedule.
    pub fn check_budget(&self, episodes: u64) -> Result<(), ParamError> {
        self.family.check_budget(&self.definition, episodes)
    }

    /// A learner at the start of its schedule, exploring with a generator seeded by `seed`. The
    /// preset is validated first, so that nothing is allocated for values beyond the limits.
    pub fn learner(&self, seed: u64) -> Result<Box<dyn Learner>, PresetError> {
        self.validate()?;
        self.family.build(&self.definition, seed)
    }

    /// The family.
    pub fn family(&self) -> &'static dyn Family {
        self.family
    }

    /// The complete definition, as JSON.
    pub fn definition(&self) -> &Value {
        &self.definition
    }

    /// The preset's name.
    pub fn name(&self) -> &str {
        &self.info.name
    }

    /// One line saying what it is.
    pub fn description(&self) -> &str {
        &self.info.description
    }

    /// The environment it trains on.
    pub fn env(&self) -> EnvSpec {
        self.info.env
    }

    /// Its default number of training episodes.
    pub fn episodes(&self) -> u64 {
        self.info.episodes
    }

    /// The smallest budget of a run in which the algorithm does what it is for (one update).
    pub fn min_episodes(&self) -> u64 {
        self.info.min_episodes
    }

    /// Its algorithm kind (`qpamdp`, `direct-enac`, …).
    pub fn algorithm(&self) -> &'static str {
        self.info.algorithm
    }
}

impl PartialEq for AgentPreset {
    fn eq(&self, other: &Self) -> bool {
        self.family.name() == other.family.name() && self.definition == other.definition
    }
}

impl fmt::Debug for AgentPreset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AgentPreset")
            .field("family", &self.family.name())
            .field("definition", &self.definition)
            .finish()
    }
}

/// A preset is written as its definition.
impl Serialize for AgentPreset {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.definition.serialize(serializer)
    }
}

/// A preset is read from its definition, by the family of its algorithm.
impl<'de> Deserialize<'de> for AgentPreset {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let definition = Value::deserialize(deserializer)?;
        AgentPreset::from_definition(&definition).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    #[test]
    fn built_in_presets_and_earlier_names_are_found() {
        let preset = AgentPreset::builtin("goal-qpamdp1-orig").unwrap();
        assert_eq!(
            (preset.name(), preset.algorithm(), preset.family().name()),
            ("goal-qpamdp1-orig", "qpamdp", "linear")
        );
        assert_eq!(AgentPreset::builtin("goal-enac-orig").unwrap().name(), "goal-direct-enac-orig");
        let err = AgentPreset::builtin("goal-qpamdp2").unwrap_err().to_string();
        assert!(err.contains("unknown preset `goal-qpamdp2`") && err.contains("platform-qpamdp-mpdqn"), "{err}");
    }

    #[test]
    fn a_definition_round_trips_and_finds_its_family_by_its_algorithm() {
        let preset = AgentPreset::builtin("platform-fixed-sarsa-orig").unwrap();
        let text = serde_json::to_string(&preset).unwrap();
        let back: AgentPreset = serde_json::from_str(&text).unwrap();
        assert_eq!(back, preset);
        let mut other = preset.definition().clone();
        other["algorithm"]["kind"] = json!("tabular-q");
        let err = AgentPreset::from_definition(&other).unwrap_err();
        assert!(
            err.to_string().contains("unknown algorithm `tabular-q`") && err.to_string().contains("qpamdp"),
            "{err}"
        );
    }

    #[test]
    fn overrides_name_their_key_when_they_do_not_fit() {
        let preset = AgentPreset::builtin("goal-qpamdp1-orig").unwrap();
        let changed = preset.with_overrides(&json!({"algorithm": {"schedule": {"relearn_episodes": 25}}})).unwrap();
        assert_eq!(changed.definition()["algorithm"]["schedule"]["relearn_episodes"], 25);
        let typo = preset.with_overrides(&json!({"algorithm": {"sarsa": {"lamda": 0.2}}})).unwrap_err();
        assert_eq!(typo.key, "algorithm.sarsa.lamda");
        let wrong = preset.with_overrides(&json!({"episodes": "many"})).unwrap_err();
        assert_eq!(wrong.key, "episodes", "{wrong}");
        let invalid = preset.with_overrides(&json!({"algorithm": {"sarsa": {"lambda": 2.0}}})).unwrap();
        assert_eq!(invalid.validate().unwrap_err().field, "algorithm.sarsa.lambda");
    }
}

//! The registry entry of the linear family (`pamdp-linear`): the paper's Q-PAMDP, direct eNAC
//! and fixed-parameter Sarsa learners.

use pamdp_core::{Learner, ParamError};
use pamdp_domains::EnvSpec;
use pamdp_linear::presets::{self, ALIASES, NAMES};
use pamdp_linear::{Algorithm, LinearLearner, LinearState, Phase, Preset};
use serde::Deserialize;
use serde_json::Value;

use crate::preset::PresetError;
use crate::registry::{Family, NoPresetError, PresetInfo};

/// The linear family.
#[derive(Debug, Clone, Copy)]
pub struct LinearFamily;

/// The weights of a version-1 agent file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Weights {
    omega: Vec<Vec<f64>>,
    theta: Vec<Vec<f64>>,
}

/// `value` read as `T`, an error naming the offending field's path.
pub(crate) fn read<T: serde::de::DeserializeOwned>(value: &Value) -> Result<T, PresetError> {
    serde_path_to_error::deserialize(value)
        .map_err(|e| PresetError::Malformed { field: e.path().to_string(), message: e.inner().to_string() })
}

fn preset(definition: &Value) -> Result<Preset, PresetError> {
    read(definition)
}

impl Family for LinearFamily {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn algorithms(&self) -> &'static [&'static str] {
        Algorithm::KINDS
    }

    fn preset_names(&self) -> &'static [&'static str] {
        &NAMES
    }

    fn aliases(&self) -> &'static [(&'static str, &'static str)] {
        &ALIASES
    }

    fn phases(&self) -> &'static [&'static str] {
        &Phase::LABELS
    }

    fn preset_for(
        &self,
        algorithm: &str,
        env: &EnvSpec,
        schedule: Option<&str>,
    ) -> Result<&'static str, NoPresetError> {
        presets::preset_for(algorithm, env.domain, env.variant, schedule)
            .map_err(|e| NoPresetError::Family(Box::new(e)))
    }

    fn builtin(&self, name: &str) -> Option<Value> {
        let preset = presets::by_name(name).ok().filter(|p| p.name == name)?;
        serde_json::to_value(preset).ok()
    }

    fn parse(&self, definition: &Value) -> Result<(Value, PresetInfo), PresetError> {
        let preset = preset(definition)?;
        let normalised = serde_json::to_value(&preset)
            .map_err(|e| PresetError::Malformed { field: ".".into(), message: e.to_string() })?;
        let info = PresetInfo {
            name: preset.name.clone(),
            description: preset.description.clone(),
            env: preset.env,
            episodes: preset.episodes,
            algorithm: preset.algorithm.kind(),
            min_episodes: preset.algorithm.min_episodes(),
        };
        Ok((normalised, info))
    }

    fn validate(&self, definition: &Value) -> Result<(), ParamError> {
        preset(definition).map_err(|e| ParamError::new(".", e.to_string()))?.validate()
    }

    fn check_budget(&self, definition: &Value, episodes: u64) -> Result<(), ParamError> {
        preset(definition).map_err(|e| ParamError::new(".", e.to_string()))?.validate_episodes(episodes)
    }

    fn build(&self, definition: &Value, seed: u64) -> Result<Box<dyn Learner>, PresetError> {
        Ok(Box::new(LinearLearner::new(preset(definition)?, seed)?))
    }

    fn restore(
        &self,
        definition: &Value,
        state: &Value,
        sidecar: Option<&[u8]>,
    ) -> Result<Box<dyn Learner>, PresetError> {
        if sidecar.is_some() {
            return Err(PresetError::Malformed {
                field: "sidecar".into(),
                message: "linear learners have none".into(),
            });
        }
        let state: LinearState = read(state).map_err(|e| e.within("learner"))?;
        let learner = LinearLearner::restore(preset(definition)?, &state).map_err(|e| e.within("learner"))?;
        Ok(Box::new(learner))
    }

    fn with_saved_weights(
        &self,
        definition: &Value,
        weights: &Value,
        seed: u64,
    ) -> Result<Box<dyn Learner>, PresetError> {
        let Weights { omega, theta } = read(weights)?;
        Ok(Box::new(LinearLearner::with_weights(preset(definition)?, &omega, &theta, seed)?))
    }
}

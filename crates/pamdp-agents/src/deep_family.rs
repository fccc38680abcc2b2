//! The registry entry of the deep family (`pamdp-deep`): P-DQN, MP-DQN, SP-DQN and PA-DDPG as
//! cycraig/MP-DQN implements them.

use pamdp_core::{Learner, ParamError};
use pamdp_deep::learner::{DeepLearner, DeepState, PHASE};
use pamdp_deep::preset::{self, DeepAlgorithm, DeepPreset, NAMES};
use pamdp_deep::replay::ReplayMemory;
use pamdp_domains::{Domain, EnvSpec, HARD_MOVE_ACTUATORS, Variant};
use serde_json::Value;

use crate::linear_family::read;
use crate::preset::PresetError;
use crate::registry::{Family, NoPresetError, PresetInfo};

/// The deep family.
#[derive(Debug, Clone, Copy)]
pub struct DeepFamily;

/// Why the deep family has no preset for a choice.
#[derive(Debug, thiserror::Error)]
#[error("the deep agents run on the gym ports only (variant gym-port), not {0}")]
struct NoDeepPreset(Variant);

fn preset(definition: &Value) -> Result<DeepPreset, PresetError> {
    read(definition)
}

fn build_error(e: pamdp_deep::error::DeepError) -> PresetError {
    PresetError::Malformed { field: "learner".into(), message: e.to_string() }
}

impl Family for DeepFamily {
    fn name(&self) -> &'static str {
        "deep"
    }

    fn algorithms(&self) -> &'static [&'static str] {
        DeepAlgorithm::KINDS
    }

    fn preset_names(&self) -> &'static [&'static str] {
        &NAMES
    }

    fn aliases(&self) -> &'static [(&'static str, &'static str)] {
        &[]
    }

    fn phases(&self) -> &'static [&'static str] {
        &[PHASE]
    }

    fn preset_for(
        &self,
        algorithm: &str,
        env: &EnvSpec,
        schedule: Option<&str>,
    ) -> Result<&'static str, NoPresetError> {
        if env.variant != Variant::GymPort {
            return Err(NoPresetError::Family(Box::new(NoDeepPreset(env.variant))));
        }
        let fixed = matches!(schedule, Some("fixed"));
        // Hard Move's presets are per number of actuators (`hard-move4-…`, …).
        let stem = match env.domain {
            Domain::HardMove => format!("hard-move{}", env.n_actuators.unwrap_or(HARD_MOVE_ACTUATORS)),
            other => other.as_str().to_owned(),
        };
        let name = if fixed { format!("{stem}-{algorithm}-fixed") } else { format!("{stem}-{algorithm}") };
        NAMES.iter().copied().find(|n| *n == name).ok_or_else(|| {
            let others: Vec<&str> =
                NAMES.iter().copied().filter(|n| n.strip_prefix(&stem).is_some_and(|r| r.starts_with('-'))).collect();
            NoPresetError::Family(
                format!(
                    "no deep preset `{name}` (schedule `fixed` exists for paddpg on goal and platform only; \
                     MP-DQN and SP-DQN have presets up to 16 discrete actions); the deep presets for {}: {}",
                    env.domain.title(),
                    others.join(", ")
                )
                .into(),
            )
        })
    }

    fn builtin(&self, name: &str) -> Option<Value> {
        serde_json::to_value(preset::builtin(name)?).ok()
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
            algorithm: DeepAlgorithm::KINDS.iter().copied().find(|k| *k == preset.algorithm.kind()).unwrap_or("pdqn"),
            min_episodes: 1,
        };
        Ok((normalised, info))
    }

    fn validate(&self, definition: &Value) -> Result<(), ParamError> {
        preset(definition).map_err(|e| ParamError::new(".", e.to_string()))?.validate()
    }

    fn check_budget(&self, definition: &Value, episodes: u64) -> Result<(), ParamError> {
        preset(definition).map_err(|e| ParamError::new(".", e.to_string()))?;
        if episodes == 0 { Err(ParamError::new("episodes", "must be at least 1")) } else { Ok(()) }
    }

    fn build(&self, definition: &Value, seed: u64) -> Result<Box<dyn Learner>, PresetError> {
        Ok(Box::new(DeepLearner::new(preset(definition)?, seed).map_err(build_error)?))
    }

    fn restore(
        &self,
        definition: &Value,
        state: &Value,
        sidecar: Option<&[u8]>,
    ) -> Result<Box<dyn Learner>, PresetError> {
        let state: DeepState = read(state).map_err(|e| e.within("learner"))?;
        let bytes = sidecar.ok_or_else(|| PresetError::Malformed {
            field: "sidecar".into(),
            message: "a deep agent's replay memory file is missing".into(),
        })?;
        let memory = ReplayMemory::read_from(&mut &bytes[..])
            .map_err(|e| PresetError::Malformed { field: "sidecar".into(), message: e.to_string() })?;
        Ok(Box::new(DeepLearner::restore(preset(definition)?, state, memory).map_err(build_error)?))
    }
}

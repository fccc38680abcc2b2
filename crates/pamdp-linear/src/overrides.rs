//! Changes to a preset given as a partial tree of its fields (`{"algorithm": {"sarsa":
//! {"lambda": 0.2}}}`): how experiment configs' `[overrides]` tables and the Python agents'
//! keyword arguments adjust a built-in preset.

use crate::presets::Preset;

/// An override that names no field of the preset, or gives a field a value of the wrong type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct OverrideError {
    /// The path of the offending key, e.g. `algorithm.sarsa.lamda`.
    pub key: String,
    /// What is wrong with it.
    pub message: String,
}

/// `preset` with `patch` merged into its fields: objects recursively, every other value
/// replaced. Every key of the patch must name an existing field (a typo is an error, never a
/// silently ignored setting). The result is not validated: call [`Preset::validate`].
pub fn apply_overrides(preset: &Preset, patch: &serde_json::Value) -> Result<Preset, OverrideError> {
    let mut value =
        serde_json::to_value(preset).map_err(|e| OverrideError { key: String::new(), message: e.to_string() })?;
    if !patch.is_object() {
        return Err(OverrideError { key: String::new(), message: "overrides must be a table of fields".into() });
    }
    if let Some(key) = unknown_key(&value, patch, "") {
        return Err(OverrideError { key, message: "the preset has no such field".into() });
    }
    merge(&mut value, patch.clone());
    serde_path_to_error::deserialize(value)
        .map_err(|e| OverrideError { key: e.path().to_string(), message: e.inner().to_string() })
}

/// The first key path of `patch` that `target` does not have, descending through objects.
fn unknown_key(target: &serde_json::Value, patch: &serde_json::Value, prefix: &str) -> Option<String> {
    let (serde_json::Value::Object(t), serde_json::Value::Object(p)) = (target, patch) else { return None };
    p.iter().find_map(|(key, value)| {
        let path = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
        match t.get(key) {
            None => Some(path),
            Some(existing) => unknown_key(existing, value, &path),
        }
    })
}

/// Merges `patch` into `target`: objects recursively, every other value replaced.
fn merge(target: &mut serde_json::Value, patch: serde_json::Value) {
    match (target, patch) {
        (serde_json::Value::Object(t), serde_json::Value::Object(p)) => {
            for (key, value) in p {
                match t.get_mut(&key) {
                    Some(existing) => merge(existing, value),
                    None => {
                        t.insert(key, value);
                    }
                }
            }
        }
        (target, patch) => *target = patch,
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;
    use crate::presets;
    use crate::{Algorithm, Preset};

    fn base() -> Preset {
        presets::by_name("goal-qpamdp1-orig").unwrap()
    }

    #[test]
    fn an_override_changes_only_the_named_field() {
        let changed = apply_overrides(&base(), &json!({"algorithm": {"schedule": {"relearn_episodes": 25}}})).unwrap();
        let Algorithm::Qpamdp(p) = &changed.algorithm else { unreachable!() };
        assert_eq!(p.schedule.relearn_episodes, 25);
        let mut expected = base();
        let Algorithm::Qpamdp(q) = &mut expected.algorithm else { unreachable!() };
        q.schedule.relearn_episodes = 25;
        assert_eq!(changed, expected);
        assert_eq!(apply_overrides(&base(), &json!({})).unwrap(), base());
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_their_path() {
        let typo = apply_overrides(&base(), &json!({"algorithm": {"sarsa": {"lamda": 0.2}}})).unwrap_err();
        assert_eq!(typo.key, "algorithm.sarsa.lamda");
        let wrong = apply_overrides(&base(), &json!({"episodes": "many"})).unwrap_err();
        assert_eq!(wrong.key, "episodes", "{wrong}");
        assert!(apply_overrides(&base(), &json!(3)).is_err());
    }
}

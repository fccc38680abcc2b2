//! Changes to a preset given as a partial tree of its fields (`{"algorithm": {"sarsa":
//! {"lambda": 0.2}}}`): how experiment configs' `[overrides]` tables and the Python agents'
//! keyword arguments adjust a built-in preset, whatever its family.

/// An override that names no field of the preset, or gives a field a value of the wrong type.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{key}`: {message}")]
pub struct OverrideError {
    /// The path of the offending key, e.g. `algorithm.sarsa.lamda`.
    pub key: String,
    /// What is wrong with it.
    pub message: String,
}

/// `definition` with `patch` merged into its fields: objects recursively, every other value
/// replaced. Every key of the patch must name an existing field (a typo is an error, never a
/// silently ignored setting).
pub fn merge_overrides(
    definition: &serde_json::Value,
    patch: &serde_json::Value,
) -> Result<serde_json::Value, OverrideError> {
    if !patch.is_object() {
        return Err(OverrideError { key: String::new(), message: "overrides must be a table of fields".into() });
    }
    if let Some(key) = unknown_key(definition, patch, "") {
        return Err(OverrideError { key, message: "the preset has no such field".into() });
    }
    let mut value = definition.clone();
    merge(&mut value, patch.clone());
    Ok(value)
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

    #[test]
    fn an_override_changes_only_the_named_field() {
        let base = json!({"a": {"b": 1, "c": [1, 2]}, "d": "x"});
        let merged = merge_overrides(&base, &json!({"a": {"c": [3]}})).unwrap();
        assert_eq!(merged, json!({"a": {"b": 1, "c": [3]}, "d": "x"}));
        assert_eq!(merge_overrides(&base, &json!({})).unwrap(), base);
    }

    #[test]
    fn unknown_keys_and_non_tables_are_refused() {
        let base = json!({"algorithm": {"sarsa": {"lambda": 0.1}}});
        let typo = merge_overrides(&base, &json!({"algorithm": {"sarsa": {"lamda": 0.2}}})).unwrap_err();
        assert_eq!(typo.key, "algorithm.sarsa.lamda");
        assert!(merge_overrides(&base, &json!(3)).is_err());
    }
}

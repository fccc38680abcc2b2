//! A preset file (`pamdp train --preset-file`, JSON) and a patch of overrides (`--set`, an
//! experiment's `[overrides]`): the input is the preset, then optionally a NUL byte and the
//! patch. The preset is parsed, patched, validated and its learner built.
//!
//! Properties: nothing panics or allocates without bound; each stage gives a typed error or a
//! preset whose learner builds or is refused.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamdp_agents::AgentPreset;
use serde_json::Value;

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(2, |&b| b == 0);
    let Ok(definition) = serde_json::from_slice::<Value>(parts.next().unwrap_or_default()) else { return };
    let Ok(mut preset) = AgentPreset::from_definition(&definition) else { return };
    if let Some(patch) = parts.next().and_then(|p| serde_json::from_slice::<Value>(p).ok()) {
        match preset.with_overrides(&patch) {
            Ok(patched) => preset = patched,
            Err(err) => {
                assert!(!err.to_string().is_empty());
                return;
            }
        }
    }
    if preset.validate().is_err() {
        return;
    }
    if preset.check_budget(preset.episodes()).is_ok() {
        let _ = preset.learner(0);
    }
});

//! What the tests that go through every built-in preset share.

use pamdp_agents::AgentPreset;
use serde_json::json;

/// The built-in preset `name`, test-sized where it is one of the later domains' deep presets:
/// HyAR's 256 × 256 networks cost milliseconds an update, so those presets run with one hidden
/// layer of 16 and batches of 16. What these tests check —
/// files that round-trip, training that goes on exactly, the phases used — does not depend on
/// the sizes; the paper's presets run as they are.
pub fn test_sized(name: &str) -> AgentPreset {
    let preset = AgentPreset::builtin(name).unwrap();
    if preset.env().domain.has_variants() {
        return preset;
    }
    let patch = json!({
        "algorithm": {"layers": [16], "batch_size": 16, "initial_memory_threshold": 16}
    });
    preset.with_overrides(&patch).unwrap()
}

//! Files from elsewhere: sizes are checked against the documented limits before anything is
//! allocated, so a hostile preset, agent file or replay memory gets a clear error instead of
//! aborting the process on a failed allocation (both did before).

use std::ops::ControlFlow;

use pamdp_agents::files::{MAX_AGENT_BYTES, read_limited};
use pamdp_agents::{AgentFile, AgentPreset, Session};
use serde_json::json;

fn patched(name: &str, patch: serde_json::Value) -> AgentPreset {
    AgentPreset::builtin(name).unwrap().with_overrides(&patch).unwrap()
}

#[test]
fn deep_networks_and_replay_memories_beyond_the_limits_are_refused() {
    for (patch, field, message) in [
        (
            json!({"algorithm": {"layers": [1_000_000_000]}}),
            "layers",
            "at most 8 hidden layers, each at most 4096 wide",
        ),
        (json!({"algorithm": {"layers": vec![8; 9]}}), "layers", "at most 8 hidden layers"),
        (
            json!({"algorithm": {"replay_memory_size": 1_000_000_000_000_000u64}}),
            "replay_memory_size",
            "from 1 to 10000000",
        ),
        (json!({"algorithm": {"batch_size": 1u64 << 40}}), "batch_size", "from 1 to 65536"),
    ] {
        let preset = patched("platform-pdqn", patch);
        let err = preset.validate().unwrap_err().to_string();
        assert!(err.contains(field) && err.contains(message), "{err}");
        assert!(preset.learner(0).is_err(), "{field}: a learner was built");
    }
    patched("platform-pdqn", json!({"algorithm": {"layers": [4096, 4096], "replay_memory_size": 10_000_000}}))
        .validate()
        .unwrap();
}

#[test]
fn an_agent_file_beyond_the_size_limit_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.json");
    std::fs::File::create(&path).unwrap().set_len(MAX_AGENT_BYTES + 1).unwrap();
    let err = AgentFile::load(&path).unwrap_err().to_string();
    assert!(err.contains("huge.json") && err.contains("more than the 1073741824 such a file may have"), "{err}");
}

#[test]
fn reads_stop_at_the_limit_when_the_size_is_not_known() {
    let err = read_limited(std::path::Path::new("/dev/zero"), 1000).unwrap_err();
    assert_eq!(err.kind(), std::io::ErrorKind::FileTooLarge);
    assert!(err.to_string().contains("at least 1001 bytes"), "{err}");
}

/// A small deep agent of the built-in preset `name`, trained three episodes and saved in `dir`.
fn saved_deep_agent(dir: &std::path::Path, name: &str) -> std::path::PathBuf {
    let preset = patched(
        name,
        json!({"algorithm": {"layers": [4], "replay_memory_size": 40, "initial_memory_threshold": 8, "batch_size": 4}}),
    );
    let mut session = Session::new(preset, 1).unwrap();
    session.train(3, &mut |_, _| ControlFlow::Continue(())).unwrap();
    let path = dir.join("deep.json");
    session.save(&path).unwrap();
    path
}

#[test]
fn a_replay_memory_file_larger_than_its_agent_file_says_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let path = saved_deep_agent(dir.path(), "platform-pdqn");
    let sidecar = AgentFile::sidecar_path(&path);
    let size = std::fs::metadata(&sidecar).unwrap().len();
    std::fs::File::options().write(true).open(&sidecar).unwrap().set_len(size + (1 << 30)).unwrap();
    let err = AgentFile::load(&path).unwrap_err().to_string();
    assert!(err.contains(&format!("more than the {size} such a file may have")), "{err}");
}

/// A named edit of a saved learner's networks and the error it must get.
type Edit = (&'static str, fn(&mut serde_json::Value), &'static str);

/// The Python fuzzing of agent loading found saved deep networks whose sizes disagree with their
/// preset (a `state_dim` of 1000, other offsets, no layers) loading, then panicking or aborting
/// in `predict`: they are refused when the session is built.
#[test]
fn saved_deep_networks_of_other_sizes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = saved_deep_agent(dir.path(), "platform-mpdqn");
    let good = AgentFile::load(&path).unwrap();
    Session::from_file(good.clone(), None).unwrap();
    let sizes = "the saved networks' sizes";
    let edits: [Edit; 4] = [
        ("state_dim", |nets| nets["q"]["state_dim"] = json!(1000), sizes),
        ("offsets", |nets| nets["q"]["offsets"] = json!([0, 2, 3, 4]), sizes),
        ("no layers", |nets| nets["param"]["mlp"]["layers"] = json!([]), sizes),
        // Caught as the layer is read: its weights do not have the size it claims.
        ("inputs", |nets| nets["param"]["mlp"]["layers"][0]["inputs"] = json!(1usize << 40), "weight has 36 values"),
    ];
    for (what, edit, message) in edits {
        let mut file = good.clone();
        let pamdp_agents::SavedLearner::State { learner, .. } = &mut file.learner else { panic!("a v2 file") };
        edit(&mut learner["nets"]);
        let err = Session::from_file(file, None).err().unwrap_or_else(|| panic!("{what}: loaded")).to_string();
        assert!(err.contains(message), "{what}: {err}");
    }
}

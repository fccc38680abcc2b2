//! A saved agent (`pamdp train --save` / `--resume`, `pamdp.load_agent`): the agent file's JSON,
//! then optionally a NUL byte and the bytes of its sidecar (a deep agent's replay memory). The
//! file is read, and a session built from it, with its own streams and with a new seed.
//!
//! Properties: nothing panics or allocates without bound; a malformed file gets a typed error.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use pamdp_agents::{AgentFile, Session};
use serde_json::Value;

fuzz_target!(|data: &[u8]| {
    let mut parts = data.splitn(2, |&b| b == 0);
    let Ok(mut value) = serde_json::from_slice::<Value>(parts.next().unwrap_or_default()) else { return };
    let sidecar = parts.next();
    if sidecar.is_some() {
        // The sidecar comes from the input, not from beside the (absent) file.
        value.as_object_mut().map(|fields| fields.remove("sidecar"));
    }
    let path = Path::new("fuzz-agent.json");
    let mut file = match AgentFile::from_json(value, path) {
        Ok(file) => file,
        Err(err) => {
            assert!(err.to_string().contains("fuzz-agent.json"), "{err}");
            return;
        }
    };
    if let Some(sidecar) = sidecar {
        file.sidecar = Some(sidecar.to_vec());
    }
    if let Err(err) = Session::from_file(file.clone(), None) {
        assert!(!err.to_string().is_empty());
    }
    let _ = Session::from_file(file, Some(7));
});

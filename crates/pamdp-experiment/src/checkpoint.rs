//! Checkpoints: `checkpoints/run-NNN.json`, a run's complete session (learner, streams) with its
//! records so far, written atomically every `checkpoint_every` training episodes. A run killed
//! mid-way resumes from its last checkpoint and ends with the same files as an uninterrupted
//! run; the checkpoint is removed once the run's files are written.

use std::path::Path;

use pamdp_agents::files::{MAX_AGENT_BYTES, read_text_limited, write_atomically};
use pamdp_agents::records::{EpisodeRow, EvalRow, parse_episodes, parse_evals, write_episodes_to, write_evals_to};
use pamdp_agents::{AgentFile, AgentFileError, Session};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::ExperimentError;

/// The value of a checkpoint's `format` field.
const FORMAT: &str = "pamdp-checkpoint";

/// A checkpoint on disk: the session's agent file and the records, as the run's CSV files would
/// hold them.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OnDisk {
    format: String,
    run: usize,
    agent: Value,
    episodes: String,
    evals: String,
}

/// A run as its last checkpoint left it.
pub struct Checkpoint {
    /// The session, ready to go on.
    pub session: Session,
    /// The training episodes so far.
    pub episodes: Vec<EpisodeRow>,
    /// The greedy evaluations so far.
    pub evals: Vec<EvalRow>,
}

/// Writes run `run`'s checkpoint to `path` (atomically).
pub fn write(
    path: &Path,
    run: usize,
    session: &Session,
    episodes: &[EpisodeRow],
    evals: &[EvalRow],
) -> Result<(), ExperimentError> {
    let file = session.to_file().map_err(|e| AgentFileError::malformed(path, e))?;
    file.write_sidecar(path)?;
    let agent = file.to_json(path)?;
    let csv = |write: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| -> Result<String, ExperimentError> {
        let mut bytes = Vec::new();
        write(&mut bytes).map_err(|e| ExperimentError::io(path, e))?;
        String::from_utf8(bytes).map_err(|e| ExperimentError::io(path, std::io::Error::other(e)))
    };
    let on_disk = OnDisk {
        format: FORMAT.to_owned(),
        run,
        agent,
        episodes: csv(&|out| write_episodes_to(out, episodes))?,
        evals: csv(&|out| write_evals_to(out, evals))?,
    };
    let text = serde_json::to_string(&on_disk).map_err(|e| AgentFileError::malformed(path, e))?;
    Ok(write_atomically(path, |out| out.write_all(text.as_bytes()))?)
}

/// Run `run`'s checkpoint at `path`, if there is one.
pub fn read(path: &Path, run: usize) -> Result<Option<Checkpoint>, ExperimentError> {
    let text = match read_text_limited(path, MAX_AGENT_BYTES) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(ExperimentError::io(path, e)),
    };
    let bad = |message: String| ExperimentError::Mismatch {
        path: path.to_path_buf(),
        message: format!("not a usable checkpoint ({message}); delete it to start the run again"),
    };
    let on_disk: OnDisk = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if on_disk.format != FORMAT || on_disk.run != run {
        return Err(bad(format!("it is not run {run}'s checkpoint")));
    }
    let file = AgentFile::from_json(on_disk.agent, path)?;
    let session = Session::from_file(file, None).map_err(|e| bad(e.to_string()))?;
    let episodes = parse_episodes(on_disk.episodes.as_bytes(), path)?;
    let evals = parse_evals(on_disk.evals.as_bytes(), path)?;
    if episodes.len() as u64 != session.episodes() {
        return Err(bad(format!("{} records for {} training episodes", episodes.len(), session.episodes())));
    }
    Ok(Some(Checkpoint { session, episodes, evals }))
}

//! Agent files: a training session saved as versioned, human-readable JSON — the preset it was
//! built with, the learner's complete state (weights, step sizes, schedule position, pending
//! updates, generator) and the session's streams — so that a loaded agent acts identically and
//! goes on training exactly as if it had never stopped.
//!
//! ```text
//! format            "pamdp-agent"
//! format_version    2 (version 1, written before resuming existed, is still read)
//! family            the learner family, e.g. "linear"
//! pamdp_version     the version that wrote the file
//! domain, variant   what the agent acts in (also in the preset)
//! trained_episodes  the training episodes behind the weights
//! preset            the complete definition (`pamdp presets NAME` shape)
//! learner           the family's learner state (linear: omega, theta, episodes, rng, progress)
//! session           seed, budget, and the training env's, evaluation env's and sampling streams
//! sidecar           only for learners with bulk state (the deep agents' replay memory): the
//!                   size and FNV-1a 64 checksum of the binary file saved beside this one
//!                   (same name, extension `replay`)
//! ```
//! Version 1 held `omega` and `theta` instead of `learner` and `session`: such a file loads as
//! its weights at the start of the preset's schedule.

use std::path::{Path, PathBuf};

use pamdp_core::NoiseState;
use pamdp_core::seed::Rng;
use pamdp_domains::{Domain, Variant};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::files::{FileError, MAX_AGENT_BYTES, read_limited, read_text_limited, write_atomically};
use crate::preset::AgentPreset;

/// The value of the `format` field of every agent file.
pub const AGENT_FORMAT: &str = "pamdp-agent";
/// The newest agent-file format version this build writes and reads.
pub const AGENT_FORMAT_VERSION: u32 = 2;

/// What an agent file holds of its learner.
#[derive(Debug, Clone, PartialEq)]
pub enum SavedLearner {
    /// A version-1 file: the weights only (`{"omega": …, "theta": …}`).
    Weights(Value),
    /// The learner's complete state and the session's streams.
    State {
        /// The family's learner state.
        learner: Value,
        /// The session's streams.
        session: SessionState,
    },
}

/// A session's streams and budget, as an agent file records them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SessionState {
    /// The seed the session's streams were derived from.
    pub seed: u64,
    /// The budget the current run has met.
    pub budget: u64,
    /// The training environment's stream.
    pub env: NoiseState,
    /// The evaluation environment's stream.
    pub eval_env: NoiseState,
    /// The generator of sampled actions outside training.
    pub sampling: Rng,
}

/// An agent file's contents.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentFile {
    /// The pamdp version that wrote the file.
    pub pamdp_version: String,
    /// The learner family.
    pub family: String,
    /// The domain.
    pub domain: Domain,
    /// The variant.
    pub variant: Variant,
    /// The training episodes behind the weights.
    pub trained_episodes: u64,
    /// The complete preset definition.
    pub preset: Value,
    /// The learner.
    pub learner: SavedLearner,
    /// The learner's bulk state in its family's binary format ([`pamdp_core::Learner::sidecar`]),
    /// saved beside the agent file.
    pub sidecar: Option<Vec<u8>>,
}

/// What an agent file records of the binary file beside it ([`AgentFile::sidecar_path`]), so
/// that a stale or foreign one is refused. The name is not recorded: it follows the agent file's,
/// so equal runs give equal agent files whatever they are called.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SidecarRef {
    /// Its size.
    bytes: u64,
    /// Its FNV-1a 64 checksum, in hexadecimal.
    fnv1a64: String,
}

/// FNV-1a, 64 bits.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// Version 2 on disk.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Version2 {
    format: String,
    format_version: u32,
    family: String,
    pamdp_version: String,
    domain: Domain,
    variant: Variant,
    trained_episodes: u64,
    preset: Value,
    learner: Value,
    session: SessionState,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sidecar: Option<SidecarRef>,
}

/// Version 1 on disk.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Version1 {
    #[serde(rename = "format")]
    _format: String,
    #[serde(rename = "format_version")]
    _format_version: u32,
    pamdp_version: String,
    domain: Domain,
    variant: Variant,
    trained_episodes: u64,
    preset: Value,
    omega: Value,
    theta: Value,
}

/// Why an agent file could not be written or used.
#[derive(Debug, thiserror::Error)]
pub enum AgentFileError {
    /// Reading or writing failed.
    #[error(transparent)]
    Io(#[from] FileError),
    /// The file is not a usable agent file (corrupted, truncated, edited, another kind of file).
    #[error("{path}: not a valid pamdp agent file: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the field's path.
        message: String,
    },
    /// The file was written by a newer pamdp.
    #[error("{path}: agent format version {found} is newer than this pamdp reads (up to {supported}); upgrade pamdp")]
    FutureVersion {
        /// The file.
        path: PathBuf,
        /// Its version.
        found: u32,
        /// The newest this build reads.
        supported: u32,
    },
    /// The agent is for another domain than the one asked for.
    #[error("{path}: the agent was trained on {found}, not {expected}")]
    WrongDomain {
        /// The file.
        path: PathBuf,
        /// The domain asked for.
        expected: Domain,
        /// The file's domain.
        found: Domain,
    },
}

impl AgentFileError {
    /// A [`AgentFileError::Malformed`] for `path` saying `message`.
    pub fn malformed(path: &Path, message: impl std::fmt::Display) -> Self {
        AgentFileError::Malformed { path: path.to_path_buf(), message: message.to_string() }
    }
}

impl AgentFile {
    /// The file of a session of `preset` after `trained_episodes` training episodes.
    pub fn new(preset: &AgentPreset, trained_episodes: u64, learner: SavedLearner) -> Self {
        Self {
            pamdp_version: env!("CARGO_PKG_VERSION").to_owned(),
            family: preset.family().name().to_owned(),
            domain: preset.env().domain,
            variant: preset.env().variant,
            trained_episodes,
            preset: preset.definition().clone(),
            learner,
            sidecar: None,
        }
    }

    /// The file with the learner's bulk state `sidecar`.
    pub fn with_sidecar(mut self, sidecar: Option<Vec<u8>>) -> Self {
        self.sidecar = sidecar;
        self
    }

    /// Where the bulk state of the agent file `path` is saved: beside it, extension `replay`.
    pub fn sidecar_path(path: &Path) -> PathBuf {
        path.with_extension("replay")
    }

    /// Writes the bulk state, if any, to [`AgentFile::sidecar_path`] of `path` (atomically).
    pub fn write_sidecar(&self, path: &Path) -> Result<(), AgentFileError> {
        match &self.sidecar {
            Some(bytes) => {
                write_atomically(&Self::sidecar_path(path), |out| out.write_all(bytes)).map_err(AgentFileError::from)
            }
            None => Ok(()),
        }
    }

    fn read_sidecar(reference: &SidecarRef, path: &Path) -> Result<Vec<u8>, AgentFileError> {
        let file = Self::sidecar_path(path);
        // Never more than the agent file says it has: a larger file is refused unread.
        let bytes = read_limited(&file, reference.bytes).map_err(|cause| FileError::new(&file, cause))?;
        let checksum = format!("{:016x}", fnv1a64(&bytes));
        if bytes.len() as u64 != reference.bytes || checksum != reference.fnv1a64 {
            return Err(AgentFileError::malformed(
                path,
                format!(
                    "{} is not the file saved with this agent ({} bytes, checksum {checksum}; the agent file expects {} bytes, checksum {})",
                    file.display(),
                    bytes.len(),
                    reference.bytes,
                    reference.fnv1a64
                ),
            ));
        }
        Ok(bytes)
    }

    /// Reads an agent file and checks its format and version (a newer one is refused) and that it
    /// has the fields of its version. Whether its contents fit together is checked when a session
    /// is built from it.
    pub fn load(path: &Path) -> Result<Self, AgentFileError> {
        let text = read_text_limited(path, MAX_AGENT_BYTES).map_err(|cause| FileError::new(path, cause))?;
        let value: Value = serde_json::from_str(&text).map_err(|e| AgentFileError::malformed(path, e))?;
        Self::from_json(value, path)
    }

    /// An agent file's JSON `value` (see [`AgentFile::load`]); `path` names it in errors.
    pub fn from_json(value: Value, path: &Path) -> Result<Self, AgentFileError> {
        let malformed = |message: String| AgentFileError::malformed(path, message);
        if value.get("format").and_then(Value::as_str) != Some(AGENT_FORMAT) {
            return Err(malformed(format!("its `format` is not \"{AGENT_FORMAT}\"")));
        }
        let version = value.get("format_version").and_then(Value::as_u64);
        let field_error = |e: serde_path_to_error::Error<serde_json::Error>| {
            malformed(format!("field `{}`: {}", e.path(), e.inner()))
        };
        match version {
            Some(v) if v > u64::from(AGENT_FORMAT_VERSION) => Err(AgentFileError::FutureVersion {
                path: path.to_path_buf(),
                found: u32::try_from(v).unwrap_or(u32::MAX),
                supported: AGENT_FORMAT_VERSION,
            }),
            Some(1) => {
                let v1: Version1 = serde_path_to_error::deserialize(value).map_err(field_error)?;
                Ok(Self {
                    pamdp_version: v1.pamdp_version,
                    family: "linear".to_owned(),
                    domain: v1.domain,
                    variant: v1.variant,
                    trained_episodes: v1.trained_episodes,
                    preset: v1.preset,
                    learner: SavedLearner::Weights(serde_json::json!({"omega": v1.omega, "theta": v1.theta})),
                    sidecar: None,
                })
            }
            Some(2) => {
                let v2: Version2 = serde_path_to_error::deserialize(value).map_err(field_error)?;
                let sidecar = v2.sidecar.as_ref().map(|r| Self::read_sidecar(r, path)).transpose()?;
                Ok(Self {
                    pamdp_version: v2.pamdp_version,
                    family: v2.family,
                    domain: v2.domain,
                    variant: v2.variant,
                    trained_episodes: v2.trained_episodes,
                    preset: v2.preset,
                    learner: SavedLearner::State { learner: v2.learner, session: v2.session },
                    sidecar,
                })
            }
            Some(v) => Err(malformed(format!("`format_version` {v} does not exist (the versions are 1 and 2)"))),
            None => Err(malformed("`format_version` is missing or not an integer".into())),
        }
    }

    /// Writes the file atomically, pretty-printed, in the current format version, and its bulk
    /// state beside it ([`AgentFile::write_sidecar`]) first. A file loaded from version 1 (weights
    /// only) cannot be written: build a session from it and save that.
    pub fn save(&self, path: &Path) -> Result<(), AgentFileError> {
        self.write_sidecar(path)?;
        let bytes = self.encode(path)?;
        write_atomically(path, |out| out.write_all(&bytes)).map_err(AgentFileError::from)
    }

    /// The bytes [`AgentFile::save`] writes to `path` (pretty-printed JSON and a newline); the
    /// bulk state beside it is [`AgentFile::sidecar`].
    pub fn encode(&self, path: &Path) -> Result<Vec<u8>, AgentFileError> {
        let mut bytes =
            serde_json::to_vec_pretty(&self.to_json(path)?).map_err(|e| AgentFileError::malformed(path, e))?;
        bytes.push(b'\n');
        Ok(bytes)
    }

    /// The learner's bulk state (a replay memory), saved beside the file; `None` if it has none.
    pub fn sidecar(&self) -> Option<&[u8]> {
        self.sidecar.as_deref()
    }

    /// The file's contents in the current format version, as JSON; `path` names the file in
    /// errors.
    pub fn to_json(&self, path: &Path) -> Result<Value, AgentFileError> {
        let SavedLearner::State { learner, session } = &self.learner else {
            return Err(AgentFileError::malformed(path, "a version-1 file's weights are saved through a session"));
        };
        let v2 = Version2 {
            format: AGENT_FORMAT.to_owned(),
            format_version: AGENT_FORMAT_VERSION,
            family: self.family.clone(),
            pamdp_version: self.pamdp_version.clone(),
            domain: self.domain,
            variant: self.variant,
            trained_episodes: self.trained_episodes,
            preset: self.preset.clone(),
            learner: learner.clone(),
            session: session.clone(),
            sidecar: self
                .sidecar
                .as_ref()
                .map(|bytes| SidecarRef { bytes: bytes.len() as u64, fnv1a64: format!("{:016x}", fnv1a64(bytes)) }),
        };
        serde_json::to_value(v2).map_err(|e| AgentFileError::malformed(path, e))
    }

    /// Checks that the agent is for `domain`; `path` names the file in the error.
    pub fn expect_domain(&self, domain: Domain, path: &Path) -> Result<(), AgentFileError> {
        if self.domain == domain {
            Ok(())
        } else {
            Err(AgentFileError::WrongDomain { path: path.to_path_buf(), expected: domain, found: self.domain })
        }
    }
}

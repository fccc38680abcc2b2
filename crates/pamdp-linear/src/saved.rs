//! Trained agents that last: the complete learned state of an agent — ω per action, θ per
//! action, and the preset it was built with (environment, feature definitions, policies,
//! hyper-parameters) — as a versioned, human-readable JSON file. Loading rebuilds an agent that
//! acts identically: the same greedy actions, and the same sampled actions for the same seed.

use std::io::Write;
use std::path::{Path, PathBuf};

use pamdp_domains::{Domain, Variant};
use serde::{Deserialize, Serialize};

use crate::agent::LinearAgent;
use crate::error::ParamError;
use crate::presets::Preset;

/// The value of the `format` field of every agent file.
pub const AGENT_FORMAT: &str = "pamdp-agent";
/// The newest agent-file format version this build writes and reads.
pub const AGENT_FORMAT_VERSION: u32 = 1;

/// An agent file's contents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedAgent {
    /// Always [`AGENT_FORMAT`].
    pub format: String,
    /// The format version ([`AGENT_FORMAT_VERSION`] when written by this build).
    pub format_version: u32,
    /// The pamdp version that wrote the file.
    pub pamdp_version: String,
    /// The domain (also in the preset; kept at the top so the file says what it is for).
    pub domain: Domain,
    /// The variant.
    pub variant: Variant,
    /// How many training episodes produced the weights (0: the preset's initial agent).
    pub trained_episodes: u64,
    /// The complete learner definition the agent was built with.
    pub preset: Preset,
    /// ω: for each discrete action, its weights on the Fourier features.
    pub omega: Vec<Vec<f64>>,
    /// θ: for each discrete action, its parameter-policy weights in the references' layout (one
    /// parameter dimension after another, the features inside).
    pub theta: Vec<Vec<f64>>,
}

/// Why an agent file could not be written or used.
#[derive(Debug, thiserror::Error)]
pub enum AgentFileError {
    /// Reading or writing failed.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        cause: std::io::Error,
    },
    /// The file is not valid JSON of an agent file (corrupted, truncated, another kind of file).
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

impl SavedAgent {
    /// The learned state of `agent`, built from `preset`, after `trained_episodes` episodes.
    pub fn from_agent(preset: &Preset, agent: &LinearAgent, trained_episodes: u64) -> Self {
        let k = agent.num_actions();
        let omega = (0..k).map(|b| agent.omega().weights(b).to_vec()).collect();
        let theta = (0..k).map(|b| agent.policy().theta()[agent.policy().block(b)].to_vec()).collect();
        Self {
            format: AGENT_FORMAT.to_owned(),
            format_version: AGENT_FORMAT_VERSION,
            pamdp_version: env!("CARGO_PKG_VERSION").to_owned(),
            domain: preset.env.domain,
            variant: preset.env.variant,
            trained_episodes,
            preset: preset.clone(),
            omega,
            theta,
        }
    }

    /// Rebuilds the agent: the preset's features and policies with the saved ω and θ.
    pub fn to_agent(&self) -> Result<LinearAgent, ParamError> {
        if self.domain != self.preset.env.domain || self.variant != self.preset.env.variant {
            return Err(ParamError::new(
                "domain",
                "the file's domain or variant differs from its preset's environment",
            ));
        }
        let mut agent =
            LinearAgent::new(self.preset.features.clone(), self.preset.policy.clone(), self.preset.softmax)?;
        let (k, n) = (agent.num_actions(), agent.basis().len());
        check_rows("omega", &self.omega, k, |_| n)?;
        let policy = agent.policy();
        let blocks: Vec<usize> = (0..k).map(|a| policy.block(a).len()).collect();
        check_rows("theta", &self.theta, k, |a| blocks[a])?;
        agent.omega_mut().omega_mut().copy_from_slice(&self.omega.concat());
        agent.policy_mut().set_theta(&self.theta.concat())?;
        Ok(agent)
    }

    /// Writes the file atomically (a temporary file beside it, then a rename), pretty-printed.
    pub fn save(&self, path: &Path) -> Result<(), AgentFileError> {
        let io = |cause| AgentFileError::Io { path: path.to_path_buf(), cause };
        let text = serde_json::to_string_pretty(self).map_err(|e| io(std::io::Error::other(e)))?;
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let mut file = std::fs::File::create(&tmp).map_err(io)?;
        file.write_all(text.as_bytes())
            .and_then(|()| file.write_all(b"\n"))
            .and_then(|()| file.sync_all())
            .map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Reads and checks an agent file: its format, its version (a newer one is refused) and its
    /// contents (the lengths of ω and θ against the preset, finite values).
    pub fn load(path: &Path) -> Result<Self, AgentFileError> {
        let text =
            std::fs::read_to_string(path).map_err(|cause| AgentFileError::Io { path: path.to_path_buf(), cause })?;
        let malformed = |message: String| AgentFileError::Malformed { path: path.to_path_buf(), message };
        let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| malformed(e.to_string()))?;
        if value.get("format").and_then(serde_json::Value::as_str) != Some(AGENT_FORMAT) {
            return Err(malformed(format!("its `format` is not \"{AGENT_FORMAT}\"")));
        }
        let version = value.get("format_version").and_then(serde_json::Value::as_u64);
        match version {
            Some(v) if v > u64::from(AGENT_FORMAT_VERSION) => {
                let found = u32::try_from(v).unwrap_or(u32::MAX);
                return Err(AgentFileError::FutureVersion {
                    path: path.to_path_buf(),
                    found,
                    supported: AGENT_FORMAT_VERSION,
                });
            }
            Some(_) => {}
            None => return Err(malformed("`format_version` is missing or not an integer".into())),
        }
        let saved: SavedAgent = serde_path_to_error::deserialize(value)
            .map_err(|e| malformed(format!("field `{}`: {}", e.path(), e.inner())))?;
        saved.to_agent().map_err(|e| malformed(e.to_string()))?;
        Ok(saved)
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

/// Checks `rows` has `k` rows, row `a` of length `len(a)`, all finite.
fn check_rows(name: &str, rows: &[Vec<f64>], k: usize, len: impl Fn(usize) -> usize) -> Result<(), ParamError> {
    if rows.len() != k {
        return Err(ParamError::new(name, format!("has {} rows, the agent has {k} actions", rows.len())));
    }
    for (a, row) in rows.iter().enumerate() {
        if row.len() != len(a) {
            return Err(ParamError::new(
                format!("{name}[{a}]"),
                format!("has {} weights, expected {}", row.len(), len(a)),
            ));
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(ParamError::new(format!("{name}[{a}][{j}]"), "is not finite"));
        }
    }
    Ok(())
}

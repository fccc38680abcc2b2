//! `manifest.json`: what a results directory holds — the resolved config, every run's seeds,
//! the software version and git revision, the shard and the times.

use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use crate::config::ResolvedConfig;
use crate::error::ExperimentError;
use crate::seeds::RunSeeds;
use crate::shard::Shard;
use pamdp_agents::files::{MAX_TEXT_BYTES, read_text_limited, write_atomically};
use pamdp_agents::records::Metric;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// The contents of `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The pamdp version that wrote the results.
    pub pamdp_version: String,
    /// The git revision it was built from, if known.
    pub git_revision: Option<String>,
    /// The kernel path the networks' products ran on (`avx512`, `avx2-fma` or `portable`; see
    /// `pamdp_nn::KernelPath`): recorded for information, as every path gives the same bits.
    #[serde(default)]
    pub kernel: Option<String>,
    /// The resolved config: with the version, all a run's results depend on.
    pub config: ResolvedConfig,
    /// The paper's per-episode metric for this domain.
    pub metric: Metric,
    /// Every run's seeds.
    pub seeds: Vec<RunSeeds>,
    /// The shard last run into this directory (absent for whole and merged experiments).
    pub shard: Option<Shard>,
    /// The directories merged into this one, if it was made by `pamdp merge`.
    #[serde(default)]
    pub merged_from: Vec<String>,
    /// When the last command writing this directory started (seconds since the Unix epoch).
    pub started_unix_s: u64,
    /// When it finished, once it has.
    pub finished_unix_s: Option<u64>,
    /// The wall-clock seconds spent computing this directory's runs, over every command that
    /// ran or resumed it.
    #[serde(default)]
    pub wall_seconds: f64,
    /// The runs a sweep's scheduler stopped early in the last command (Ray Tune's ASHA, say):
    /// they have no files, so the summaries leave them out, and a later run computes them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stopped: Vec<StoppedRun>,
}

/// A run stopped before its budget by a scheduler.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoppedRun {
    /// The run's index.
    pub run: usize,
    /// The training episodes it had completed at its last evaluation.
    pub at_episode: u64,
}

impl Manifest {
    /// A fresh manifest for `config`, started now.
    pub fn new(config: &ResolvedConfig, shard: Option<Shard>) -> Self {
        Self {
            pamdp_version: env!("CARGO_PKG_VERSION").to_owned(),
            git_revision: option_env!("PAMDP_GIT_REVISION").map(str::to_owned),
            kernel: pamdp_agents::registry::kernel_path(),
            metric: Metric::for_domain(config.preset.env().domain),
            seeds: (0..config.runs).map(|i| RunSeeds::new(config.seed, i)).collect(),
            config: config.clone(),
            shard,
            merged_from: Vec::new(),
            started_unix_s: now(),
            finished_unix_s: None,
            wall_seconds: 0.0,
            stopped: Vec::new(),
        }
    }

    /// Reads `dir/manifest.json`; `Ok(None)` if there is none.
    pub fn read(dir: &Path) -> Result<Option<Self>, ExperimentError> {
        let path = dir.join(MANIFEST);
        let text = match read_text_limited(&path, MAX_TEXT_BYTES) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(ExperimentError::io(path, e)),
        };
        let mut de = serde_json::Deserializer::from_str(&text);
        serde_path_to_error::deserialize(&mut de)
            .map(Some)
            .map_err(|e| ExperimentError::Mismatch { path, message: format!("not a pamdp manifest: {e}") })
    }

    /// Writes `dir/manifest.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<(), ExperimentError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| ExperimentError::Mismatch {
            path: dir.join(MANIFEST),
            message: format!("cannot serialise the manifest: {e}"),
        })?;
        Ok(write_atomically(&dir.join(MANIFEST), |w| writeln!(w, "{text}"))?)
    }

    /// Marks the manifest finished now.
    pub fn finish(&mut self) {
        self.finished_unix_s = Some(now());
    }
}

fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs())
}

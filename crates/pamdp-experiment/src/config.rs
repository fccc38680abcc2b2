//! Experiment configs as data (TOML): which preset, with which overrides, how many runs, how many
//! episodes, the evaluation schedule and the master seed. Parsed strictly (unknown keys are
//! errors) and validated once into a [`ResolvedConfig`].

use std::path::{Path, PathBuf};

use pamdp_agents::files::{MAX_TEXT_BYTES, read_text_limited};
use pamdp_agents::{AgentPreset, OverrideError};
use pamdp_domains::{Domain, Variant};
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;

/// An experiment config file, as written.
///
/// ```toml
/// name = "goal-qpamdp1"            # the results' name
/// label = "Q-PAMDP(1)"             # the method's name in figures and the report
/// preset = "goal-qpamdp1-orig"     # a built-in preset (`pamdp presets`)
/// domain = "goal"                  # optional: checked against the preset
/// variant = "original"             # optional: checked against the preset
/// runs = 20
/// episodes = 20000                 # optional: the preset's default
/// seed = 1                         # the master seed
/// checkpoint_every = 5000          # optional: save each run's session every N episodes
///
/// [evaluation]                     # greedy evaluations (τ = 0, Σ = 0) on a separate env
/// every = 2000                     # every N training episodes (0: only at the end)
/// episodes = 100                   # episodes per evaluation
/// final_episodes = 1000            # optional: the one after training (default: `episodes`)
///
/// [summary]
/// window = 1000                    # the sliding-window mean's width
///
/// [overrides]                      # any preset field, by its path
/// algorithm.schedule.relearn_episodes = 25
///
/// [sweep]                          # optional: a grid of preset fields (`crate::sweep`)
/// algorithm.sarsa.lambda = [0.2, 0.5]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    /// The experiment's name (its results directory under `reproduce`).
    pub name: String,
    /// The method's name in figures and tables (default: the name).
    #[serde(default)]
    pub label: Option<String>,
    /// The built-in preset the learner starts from.
    pub preset: String,
    /// The domain, if given: must be the preset's.
    #[serde(default)]
    pub domain: Option<Domain>,
    /// The variant, if given: must be the preset's (after overrides).
    #[serde(default)]
    pub variant: Option<Variant>,
    /// The number of independent runs.
    pub runs: usize,
    /// Training episodes per run (default: the preset's).
    #[serde(default)]
    pub episodes: Option<u64>,
    /// The master seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Save every run's complete session to `checkpoints/run-NNN.json` after every this many
    /// training episodes, so that a run killed mid-way resumes from its last checkpoint (default
    /// 0: no checkpoints, a killed run starts again; the paper's runs take seconds).
    #[serde(default)]
    pub checkpoint_every: u64,
    /// The greedy-evaluation schedule.
    #[serde(default)]
    pub evaluation: EvaluationConfig,
    /// The summary's settings.
    #[serde(default)]
    pub summary: SummaryConfig,
    /// Changes to the preset, as a table of its fields (`algorithm.sarsa.lambda = 0.2`).
    #[serde(default)]
    pub overrides: toml::Table,
    /// A grid of preset fields to sweep, each a list of values (`algorithm.q_optimiser.lr =
    /// [0.001, 0.0001]`): the config is then one experiment per point (`crate::sweep`).
    #[serde(default, skip_serializing_if = "toml::Table::is_empty")]
    pub sweep: toml::Table,
}

/// When and how long the greedy policy is evaluated (MP-DQN's protocol, `docs/algorithms.md`
/// §9.2; the defaults are those of §9.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationConfig {
    /// Evaluate after every `every` training episodes (0: only after training); always also at
    /// the end (default 2000).
    #[serde(default = "EvaluationConfig::default_every")]
    pub every: u64,
    /// Episodes per evaluation (default 100, MP-DQN's Q-PAMDP scripts).
    #[serde(default = "EvaluationConfig::default_episodes")]
    pub episodes: u64,
    /// Episodes of the evaluation after the last training episode (default: `episodes`; 1000 in
    /// MP-DQN's deep-agent scripts, whose reported number it is).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_episodes: Option<u64>,
}

impl EvaluationConfig {
    fn default_every() -> u64 {
        2000
    }

    fn default_episodes() -> u64 {
        100
    }
}

impl EvaluationConfig {
    /// Episodes of the evaluation made after `at_episode` training episodes of a run of
    /// `episodes`: `final_episodes` for the last one, `episodes` for the others.
    pub fn length_at(&self, at_episode: u64, episodes: u64) -> u64 {
        if at_episode >= episodes { self.final_episodes.unwrap_or(self.episodes) } else { self.episodes }
    }
}

impl Default for EvaluationConfig {
    fn default() -> Self {
        Self { every: Self::default_every(), episodes: Self::default_episodes(), final_episodes: None }
    }
}

/// How the learning curves are summarised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummaryConfig {
    /// The sliding-window mean's width in episodes (default 1000).
    #[serde(default = "SummaryConfig::default_window")]
    pub window: usize,
}

impl SummaryConfig {
    fn default_window() -> usize {
        1000
    }
}

impl Default for SummaryConfig {
    fn default() -> Self {
        Self { window: Self::default_window() }
    }
}

/// Run-level settings given on the command line, which take precedence over the file's.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CliOverrides {
    /// `--runs`.
    pub runs: Option<usize>,
    /// `--episodes`.
    pub episodes: Option<u64>,
    /// `--seed`.
    pub seed: Option<u64>,
}

/// The most runs an experiment may have.
pub const MAX_RUNS: usize = 100_000;

/// A config with everything resolved and checked: the complete preset (overrides applied) and
/// every default filled in. It is what a results directory records and compares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolvedConfig {
    /// The experiment's name.
    pub name: String,
    /// The method's name in figures and tables.
    pub label: String,
    /// The number of runs.
    pub runs: usize,
    /// Training episodes per run.
    pub episodes: u64,
    /// The master seed.
    pub seed: u64,
    /// Checkpoint every N training episodes (0: never). Results do not depend on it.
    #[serde(default)]
    pub checkpoint_every: u64,
    /// The evaluation schedule.
    pub evaluation: EvaluationConfig,
    /// The summary settings.
    pub summary: SummaryConfig,
    /// The learner, complete.
    pub preset: AgentPreset,
}

impl ResolvedConfig {
    /// Whether results of `other` are results of this config: every field but
    /// `checkpoint_every` (which decides only how often a run saves itself) is equal.
    pub fn same_results_as(&self, other: &Self) -> bool {
        let Self { name, label, runs, episodes, seed, checkpoint_every: _, evaluation, summary, preset } = self;
        (name, label, runs, episodes, seed, evaluation, summary, preset)
            == (
                &other.name,
                &other.label,
                &other.runs,
                &other.episodes,
                &other.seed,
                &other.evaluation,
                &other.summary,
                &other.preset,
            )
    }

    /// The config as TOML, the format it is written in. A preset field without a value (JSON's
    /// `null`, e.g. `max_steps` for no step limit) is left out, as TOML has no null.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        let value = serde_json::to_value(self).map_err(<toml::ser::Error as serde::ser::Error>::custom)?;
        toml::to_string(&without_nulls(value))
    }

    /// Where `pamdp run` writes the results when no directory is given: `results/NAME`.
    pub fn default_dir(&self) -> PathBuf {
        Path::new("results").join(&self.name)
    }

    /// Reads, resolves and validates the config file `path`.
    pub fn load(path: &Path, cli: CliOverrides) -> Result<Self, ExperimentError> {
        let text = read_text_limited(path, MAX_TEXT_BYTES).map_err(|e| ExperimentError::io(path, e))?;
        Self::from_toml(&text, path, cli)
    }

    /// Parses, resolves and validates a config given as TOML text; `path` names it in errors.
    pub fn from_toml(text: &str, path: &Path, cli: CliOverrides) -> Result<Self, ExperimentError> {
        let config: ExperimentConfig = toml::from_str(text).map_err(|e| config_error(path, e.to_string()))?;
        config.resolve(path, cli)
    }
}

impl ExperimentConfig {
    /// Applies the overrides to the preset, fills the defaults and checks every value.
    pub fn resolve(self, path: &Path, cli: CliOverrides) -> Result<ResolvedConfig, ExperimentError> {
        let err = |message: String| config_error(path, message);
        if !self.sweep.is_empty() {
            return Err(err("key `sweep`: this config is a sweep, one experiment per point; run it with `pamdp run` \
                            (or `pamdp.ray.run_experiment`)"
                .into()));
        }
        let base = AgentPreset::builtin(&self.preset).map_err(|e| err(format!("key `preset`: {e}")))?;
        let preset = merge_overrides(&base, &self.overrides)
            .map_err(|e| err(format!("key `overrides.{}`: {}", e.key, e.message)))?;
        let env = preset.env();
        if let Some(domain) = self.domain.filter(|d| *d != env.domain) {
            return Err(err(format!(
                "key `domain`: {domain} does not match preset `{}` ({})",
                self.preset, env.domain
            )));
        }
        if let Some(variant) = self.variant.filter(|v| *v != env.variant) {
            return Err(err(format!("key `variant`: {variant} does not match the preset's {}", env.variant)));
        }
        let runs = cli.runs.unwrap_or(self.runs);
        if !(1..=MAX_RUNS).contains(&runs) {
            return Err(err(format!("key `runs`: must be from 1 to {MAX_RUNS}")));
        }
        if self.evaluation.episodes == 0 {
            return Err(err("key `evaluation.episodes`: must be at least 1".into()));
        }
        if self.evaluation.final_episodes == Some(0) {
            return Err(err("key `evaluation.final_episodes`: must be at least 1".into()));
        }
        if self.summary.window == 0 {
            return Err(err("key `summary.window`: must be at least 1".into()));
        }
        let episodes = cli.episodes.or(self.episodes).unwrap_or(preset.episodes());
        preset.validate().map_err(|e| err(format!("preset `{}` after overrides: {e}", self.preset)))?;
        preset.check_budget(episodes).map_err(|e| err(format!("key `episodes`: {}", e.message)))?;
        Ok(ResolvedConfig {
            label: self.label.unwrap_or_else(|| self.name.clone()),
            name: self.name,
            runs,
            episodes,
            seed: cli.seed.unwrap_or(self.seed),
            checkpoint_every: self.checkpoint_every,
            evaluation: self.evaluation,
            summary: self.summary,
            preset,
        })
    }
}

/// A config error on `path`: `message`, without trailing whitespace.
pub(crate) fn config_error(path: &Path, message: String) -> ExperimentError {
    ExperimentError::Config { path: path.to_path_buf(), message: message.trim_end().to_owned() }
}

/// The preset with `overrides` merged into its fields; on error, the path of the offending key
/// (`algorithm.sarsa.lamda`) and the problem.
fn merge_overrides(preset: &AgentPreset, overrides: &toml::Table) -> Result<AgentPreset, OverrideError> {
    let patch =
        serde_json::to_value(overrides).map_err(|e| OverrideError { key: String::new(), message: e.to_string() })?;
    preset.with_overrides(&patch)
}

/// `value` with every null object member removed, recursively.
fn without_nulls(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            Value::Object(map.into_iter().filter(|(_, v)| !v.is_null()).map(|(k, v)| (k, without_nulls(v))).collect())
        }
        Value::Array(items) => Value::Array(items.into_iter().map(without_nulls).collect()),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(text: &str) -> Result<ResolvedConfig, ExperimentError> {
        ResolvedConfig::from_toml(text, Path::new("test.toml"), CliOverrides::default())
    }

    const BASE: &str = "name = \"x\"\npreset = \"goal-qpamdp1-orig\"\nruns = 3\n";

    #[test]
    fn defaults_are_filled_in() {
        let c = resolve(BASE).unwrap();
        assert_eq!((c.label.as_str(), c.runs, c.episodes, c.seed), ("x", 3, 20_000, 0));
        assert_eq!(c.evaluation, EvaluationConfig { every: 2000, episodes: 100, final_episodes: None });
        assert_eq!(c.summary.window, 1000);
        assert_eq!(c.preset, AgentPreset::builtin("goal-qpamdp1-orig").unwrap());
        assert_eq!(c.checkpoint_every, 0);
    }

    #[test]
    fn overrides_change_only_the_named_fields() {
        let c = resolve(&format!("{BASE}[overrides]\nalgorithm.schedule.relearn_episodes = 25\n")).unwrap();
        let schedule = &c.preset.definition()["algorithm"]["schedule"];
        assert_eq!((schedule["relearn_episodes"].as_u64(), schedule["init_episodes"].as_u64()), (Some(25), Some(2000)));
    }

    #[test]
    fn command_line_values_win() {
        let cli = CliOverrides { runs: Some(2), episodes: Some(3000), seed: Some(9) };
        let c = ResolvedConfig::from_toml(BASE, Path::new("t.toml"), cli).unwrap();
        assert_eq!((c.runs, c.episodes, c.seed), (2, 3000, 9));
    }

    fn message(text: &str) -> String {
        resolve(text).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_the_file_the_key_and_the_problem() {
        let typo = message(&BASE.replace("runs", "rusn"));
        assert!(typo.starts_with("test.toml") && typo.contains("rusn"), "{typo}");
        let wrong_type = message(&BASE.replace("runs = 3", "runs = \"three\""));
        assert!(wrong_type.contains("runs") && wrong_type.contains("expected usize"), "{wrong_type}");
        let preset = message(&BASE.replace("goal-qpamdp1-orig", "goal-qpamdp7"));
        assert!(preset.contains("key `preset`") && preset.contains("goal-qpamdp7"), "{preset}");
        let zero = message(&BASE.replace("runs = 3", "runs = 0"));
        assert!(zero.contains("key `runs`: must be from 1 to 100000"), "{zero}");
        let huge = message(&BASE.replace("runs = 3", "runs = 1000000000"));
        assert!(huge.contains("key `runs`: must be from 1 to 100000"), "{huge}");
        let override_typo = message(&format!("{BASE}[overrides]\nalgorithm.sarsa.lamda = 0.2\n"));
        assert!(
            override_typo.contains("overrides.algorithm.sarsa") && override_typo.contains("lamda"),
            "{override_typo}"
        );
        let bad_value = message(&format!("{BASE}[overrides]\nalgorithm.sarsa.lambda = 2.0\n"));
        assert!(bad_value.contains("algorithm.sarsa.lambda"), "{bad_value}");
        let domain = message(&format!("domain = \"platform\"\n{BASE}"));
        assert!(domain.contains("key `domain`"), "{domain}");
        let short = message(&format!("{BASE}episodes = 100\n"));
        assert!(short.contains("key `episodes`") && short.contains("2050"), "{short}");
    }
}

//! The golden trajectory format (`docs/domains.md` §4.2–§4.4): one episode per JSON line.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::spec::NoiseSource;
use crate::variant::{Domain, Variant};

/// Where a golden episode's noise comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NoiseMode {
    /// Every unit draw is listed per step in `noise`.
    Recorded,
    /// Noise-free dynamics: `U = 0.5`, `Z = 0` for every draw.
    Zero,
}

/// The complete state an episode starts from.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct InitialState {
    /// The raw state (Goal 14 values, Platform 8).
    pub state: Vec<f64>,
    /// Goal's step counter (default 0).
    #[serde(default)]
    pub time: u32,
}

/// One recorded `env.step` call: its input and, optionally, what the reference produced.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct GoldenStep {
    /// The discrete action index.
    pub action: usize,
    /// The parameters as passed to the simulator (possibly out of range).
    #[serde(default)]
    pub params_in: Option<Vec<f64>>,
    /// The parameters as executed after the variant's handling.
    #[serde(default)]
    pub params: Option<Vec<f64>>,
    /// Every unit draw consumed in the step (`recorded` mode).
    #[serde(default)]
    pub noise: Option<Vec<f64>>,
    /// One tag letter per draw (informational).
    #[serde(default)]
    pub noise_tags: Option<String>,
    /// The raw state after the step.
    #[serde(default)]
    pub state: Option<Vec<f64>>,
    /// The observation after the step.
    #[serde(default)]
    pub obs: Option<Vec<f64>>,
    /// Simulator frames run.
    #[serde(default)]
    pub frames: Option<u32>,
    /// The step reward.
    #[serde(default)]
    pub reward: Option<f64>,
    /// Whether the episode ended with this step (time limits included).
    #[serde(default)]
    pub terminal: Option<bool>,
    /// Whether a step limit ended the episode (absent means false).
    #[serde(default)]
    pub truncated: Option<bool>,
}

impl GoldenStep {
    /// The parameters to replay: `params_in`, else `params`.
    pub fn input_params(&self) -> Option<&[f64]> {
        self.params_in.as_deref().or(self.params.as_deref())
    }
}

/// One golden episode.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct GoldenEpisode {
    /// The domain.
    pub domain: Domain,
    /// Which reference produced it.
    pub variant: Variant,
    /// The generator's seed (informational).
    #[serde(default)]
    pub seed: Option<i64>,
    /// Recorded or zero noise.
    pub noise_mode: NoiseMode,
    /// The behaviour policy (informational).
    #[serde(default)]
    pub policy: Option<String>,
    /// How the episode ended.
    #[serde(default)]
    pub outcome: Option<String>,
    /// The state at t = 0.
    pub initial_state: InitialState,
    /// The steps, in order.
    pub steps: Vec<GoldenStep>,
}

impl GoldenEpisode {
    /// The noise to replay the episode with: its recorded draws, or the noise-free dynamics.
    pub fn noise_source(&self) -> NoiseSource {
        match self.noise_mode {
            NoiseMode::Zero => NoiseSource::Zero,
            NoiseMode::Recorded => {
                NoiseSource::Recorded(self.steps.iter().map(|s| s.noise.clone().unwrap_or_default()).collect())
            }
        }
    }
}

/// A line that is not a well-formed golden episode.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}: field `{field}`: {message}")]
pub struct FormatError {
    /// The 1-based line number.
    pub line: usize,
    /// The path of the offending field, e.g. `steps[3].params_in[0]` (`.` for the whole line).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// Parses line number `line` (1-based) of a golden file, checking what serde cannot: that
/// every step has parameters, and noise when the noise is recorded.
pub fn parse_episode(text: &str, line: usize) -> Result<GoldenEpisode, FormatError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let episode: GoldenEpisode = serde_path_to_error::deserialize(&mut de).map_err(|err| {
        let path = err.path().to_string();
        let inner = err.into_inner();
        let message = strip_position(&inner.to_string());
        FormatError { line, field: path, message }
    })?;
    de.end().map_err(|err| FormatError { line, field: ".".into(), message: strip_position(&err.to_string()) })?;
    let invalid = |field: String, message: &str| FormatError { line, field, message: message.into() };
    for (i, step) in episode.steps.iter().enumerate() {
        if step.input_params().is_none() {
            return Err(invalid(format!("steps[{i}].params_in"), "missing (and no `params` either)"));
        }
        match (&step.noise, &step.noise_tags) {
            (None, _) if episode.noise_mode == NoiseMode::Recorded => {
                return Err(invalid(format!("steps[{i}].noise"), "missing, but noise_mode is \"recorded\""));
            }
            (Some(noise), Some(tags)) if tags.chars().count() != noise.len() => {
                return Err(invalid(
                    format!("steps[{i}].noise_tags"),
                    &format!("has {} tags for {} draws", tags.chars().count(), noise.len()),
                ));
            }
            _ => {}
        }
    }
    Ok(episode)
}

/// serde_json appends " at line 1 column 517" to its messages; within one line only the
/// column is useful.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(at) => match message[at..].rfind(" column ") {
            Some(col) => format!("{} (column {})", &message[..at], &message[at + col + 8..]),
            None => message.to_owned(),
        },
        None => message.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{"domain":"platform","variant":"gym-port","noise_mode":"zero",
        "initial_state":{"state":[0,40,0,0,230,-30,730,-30]},"steps":[{"action":0,"params_in":[30]}]}"#;

    #[test]
    fn a_minimal_episode_parses() {
        let ep = parse_episode(&MINIMAL.replace('\n', ""), 1).unwrap();
        assert_eq!(ep.domain, Domain::Platform);
        assert_eq!(ep.steps[0].input_params(), Some(&[30.0][..]));
        assert_eq!(ep.initial_state.time, 0);
    }

    #[test]
    fn a_wrongly_typed_field_is_named_with_its_path() {
        let text = MINIMAL.replace('\n', "").replace("[30]", "[\"fast\"]");
        let err = parse_episode(&text, 7).unwrap_err();
        assert_eq!(err.line, 7);
        assert_eq!(err.field, "steps[0].params_in[0]");
        assert!(err.to_string().starts_with("line 7: field `steps[0].params_in[0]`: invalid type"), "{err}");
    }

    #[test]
    fn a_truncated_line_is_reported() {
        let text = MINIMAL.replace('\n', "");
        let err = parse_episode(&text[..text.len() - 20], 3).unwrap_err();
        assert_eq!(err.line, 3);
        assert!(err.message.contains("EOF"), "{err}");
    }

    #[test]
    fn unknown_domains_and_missing_fields_are_reported() {
        let text = MINIMAL.replace('\n', "").replace("platform", "tennis");
        let err = parse_episode(&text, 1).unwrap_err();
        assert_eq!(err.field, "domain");
        assert!(err.message.contains("unknown variant `tennis`"), "{err}");
        let text = MINIMAL.replace('\n', "").replace("\"noise_mode\":\"zero\",", "");
        let err = parse_episode(&text, 1).unwrap_err();
        assert!(err.message.contains("missing field `noise_mode`"), "{err}");
    }

    #[test]
    fn recorded_episodes_need_noise_per_step() {
        let text = MINIMAL.replace('\n', "").replace("zero", "recorded");
        let err = parse_episode(&text, 2).unwrap_err();
        assert_eq!(err.field, "steps[0].noise");
    }

    #[test]
    fn trailing_garbage_is_an_error() {
        let text = MINIMAL.replace('\n', "") + " {";
        assert!(parse_episode(&text, 1).is_err());
    }
}

//! A run's results as bytes: the files a run writes into a results directory, made where the run
//! is computed (a worker thread here, or another process or machine) and stored where the
//! results live. `pamdp run` and the Python package's Ray driver both go through them, so a run
//! gives the same bytes wherever it was computed.

use std::path::Path;

use pamdp_agents::AgentFileError;
use pamdp_agents::files::write_atomically;
use pamdp_agents::records::{write_episodes_to, write_evals_to};

use crate::error::ExperimentError;
use crate::experiment::{agent_path, episodes_path, evals_path};
use crate::runner::RunOutput;

/// One file of a run: its path relative to the results directory (with `/` separators) and its
/// contents.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunFile {
    /// `runs/run-NNN.csv`, `eval/run-NNN.csv`, `agents/run-NNN.json` or `agents/run-NNN.replay`.
    pub path: String,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

/// A run's files in the order they are stored: the saved agent's (if any; its bulk state first),
/// the training episodes, then the evaluations, whose presence marks the run complete.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunFiles {
    /// The run's index.
    pub run: usize,
    /// The files, in storing order.
    pub files: Vec<RunFile>,
}

impl RunFiles {
    /// The files of run `run`'s output, with its trained agent if `save_agents`.
    pub fn of(run: usize, output: &RunOutput, save_agents: bool) -> Result<Self, ExperimentError> {
        let names = RunNames::of(run);
        let mut files = Vec::with_capacity(4);
        if save_agents {
            let agent = output.session.to_file().map_err(|e| AgentFileError::malformed(&names.agent_path, e))?;
            if let Some(sidecar) = agent.sidecar() {
                files.push(RunFile { path: names.sidecar, bytes: sidecar.to_vec() });
            }
            files.push(RunFile { path: names.agent, bytes: agent.encode(&names.agent_path)? });
        }
        let csv = |path: String, write: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| {
            let mut bytes = Vec::new();
            write(&mut bytes).map_err(|e| ExperimentError::io(&path, e))?;
            Ok::<_, ExperimentError>(RunFile { path, bytes })
        };
        files.push(csv(names.episodes, &|out| write_episodes_to(out, &output.episodes))?);
        files.push(csv(names.evals, &|out| write_evals_to(out, &output.evals))?);
        Ok(Self { run, files })
    }

    /// Writes the files into the results directory `dir`, each atomically and in order, after
    /// checking that they are this run's files of a run (files from elsewhere are not trusted to
    /// name their own paths): at most the agent's two, then the episodes, then the evaluations.
    pub fn store(&self, dir: &Path) -> Result<(), ExperimentError> {
        self.check(dir)?;
        for file in &self.files {
            let path = dir.join(&file.path);
            write_atomically(&path, |out| out.write_all(&file.bytes))?;
        }
        Ok(())
    }

    fn check(&self, dir: &Path) -> Result<(), ExperimentError> {
        let run = self.run;
        let names = RunNames::of(run);
        let paths: Vec<&str> = self.files.iter().map(|f| f.path.as_str()).collect();
        let (head, tail) = paths.split_at(paths.len().saturating_sub(2));
        let head_ok = match head {
            [] => true,
            [agent] => *agent == names.agent,
            [sidecar, agent] => *sidecar == names.sidecar && *agent == names.agent,
            _ => false,
        };
        if head_ok && tail == [names.episodes.as_str(), names.evals.as_str()] {
            return Ok(());
        }
        Err(ExperimentError::Mismatch {
            path: dir.to_path_buf(),
            message: format!(
                "not the files of run {run}: got [{}], expected [{}, {}] after the agent's optional [{}, {}]",
                paths.join(", "),
                names.episodes,
                names.evals,
                names.sidecar,
                names.agent
            ),
        })
    }
}

/// The relative paths of a run's files, as [`RunFile::path`] holds them.
struct RunNames {
    /// The saved agent, as a path (it names the file in errors).
    agent_path: std::path::PathBuf,
    agent: String,
    sidecar: String,
    episodes: String,
    evals: String,
}

impl RunNames {
    fn of(run: usize) -> Self {
        let root = Path::new("");
        let agent_path = agent_path(root, run);
        Self {
            agent: relative(&agent_path),
            sidecar: relative(&pamdp_agents::AgentFile::sidecar_path(&agent_path)),
            episodes: relative(&episodes_path(root, run)),
            evals: relative(&evals_path(root, run)),
            agent_path,
        }
    }
}

/// `path` (relative) with `/` separators.
fn relative(path: &Path) -> String {
    path.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(run: usize, names: &[&str]) -> RunFiles {
        RunFiles { run, files: names.iter().map(|n| RunFile { path: (*n).to_owned(), bytes: b"x".to_vec() }).collect() }
    }

    #[test]
    fn only_a_runs_own_files_are_stored() {
        let dir = Path::new("d");
        assert!(files(3, &["runs/run-003.csv", "eval/run-003.csv"]).check(dir).is_ok());
        assert!(files(3, &["agents/run-003.json", "runs/run-003.csv", "eval/run-003.csv"]).check(dir).is_ok());
        let with_sidecar = ["agents/run-003.replay", "agents/run-003.json", "runs/run-003.csv", "eval/run-003.csv"];
        assert!(files(3, &with_sidecar).check(dir).is_ok());
        for bad in [
            &["eval/run-003.csv", "runs/run-003.csv"][..],
            &["runs/run-003.csv"],
            &["runs/run-004.csv", "eval/run-004.csv"],
            &["../escape.csv", "runs/run-003.csv", "eval/run-003.csv"],
            &["agents/run-003.replay", "runs/run-003.csv", "eval/run-003.csv"],
            &[],
        ] {
            let err = files(3, bad).check(dir).unwrap_err().to_string();
            assert!(err.contains("not the files of run 3"), "{bad:?}: {err}");
        }
    }
}

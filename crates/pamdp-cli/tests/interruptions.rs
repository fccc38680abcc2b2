//! Hard stops: `pamdp run` killed with SIGKILL at random moments and resumed, and a full disk
//! (the file-writing layer's test hook), must end in results byte-identical to an uninterrupted
//! run's.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Six runs of a quick linear method, checkpointed often and with their agents saved, so that
/// kills land in training, in checkpoints, in run files, in agents and in the summaries.
const CONFIG: &str = r#"
name = "hard-stops"
preset = "goal-fixed-sarsa-orig"
runs = 6
episodes = 2500
seed = 11
checkpoint_every = 250

[evaluation]
every = 500
episodes = 20
"#;

/// The files a kill must not change: everything but the manifest (which records times).
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    for sub in ["runs", "eval", "agents"] {
        for entry in std::fs::read_dir(dir.join(sub)).unwrap() {
            let path = entry.unwrap().path();
            files.insert(
                format!("{sub}/{}", path.file_name().unwrap().to_str().unwrap()),
                std::fs::read(&path).unwrap(),
            );
        }
    }
    for name in ["summary.csv", "eval_summary.csv"] {
        files.insert(name.to_owned(), std::fs::read(dir.join(name)).unwrap());
    }
    files
}

fn run_command(config: &Path, out: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_pamdp"));
    command.args(["run", "--jobs", "2", "--save-agents", "--out"]).arg(out).arg(config);
    command.stdout(Stdio::null()).stderr(Stdio::piped());
    command
}

fn run_to_end(config: &Path, out: &Path) {
    let output = run_command(config, out).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
}

/// The temporary files (`*.tmp`) a kill left behind, anywhere under `dir`.
fn leftovers(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    entries
        .map(|e| e.unwrap().path())
        .map(|p| if p.is_dir() { leftovers(&p) } else { usize::from(p.extension().is_some_and(|e| e == "tmp")) })
        .sum()
}

/// A small deterministic generator of kill delays (xorshift64*).
struct Delays(u64);

impl Delays {
    fn next(&mut self, max: Duration) -> Duration {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let unit = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        max.mul_f64(unit)
    }
}

fn setup() -> (tempfile::TempDir, PathBuf, BTreeMap<String, Vec<u8>>, Duration) {
    let root = tempfile::tempdir().unwrap();
    let config = root.path().join("hard-stops.toml");
    std::fs::write(&config, CONFIG).unwrap();
    let reference = root.path().join("reference");
    let start = Instant::now();
    run_to_end(&config, &reference);
    let whole = start.elapsed();
    let expected = results(&reference);
    assert_eq!(expected.len(), 6 * 3 + 2, "six runs' episodes, evaluations and agents, and two summaries");
    (root, config, expected, whole)
}

#[test]
fn fifty_kills_at_random_moments_change_no_result() {
    let (root, config, expected, whole) = setup();
    let mut delays = Delays(0x9e37_79b9_7f4a_7c15);
    let (mut landed, mut mid_write, mut rounds) = (0, 0, 0);
    while landed < 50 {
        rounds += 1;
        let out = root.path().join(format!("killed-{rounds}"));
        // Kill the run again and again until one finishes before its kill.
        loop {
            let mut child = run_command(&config, &out).spawn().unwrap();
            std::thread::sleep(delays.next(whole));
            if child.try_wait().unwrap().is_some() {
                assert!(child.wait().unwrap().success(), "a run that was not killed failed");
                break;
            }
            child.kill().unwrap();
            child.wait().unwrap();
            landed += 1;
            mid_write += usize::from(leftovers(&out) > 0);
        }
        assert_eq!(leftovers(&out), 0, "round {rounds}: a temporary file outlived the run that completed");
        let got = results(&out);
        assert_eq!(got.keys().collect::<Vec<_>>(), expected.keys().collect::<Vec<_>>(), "round {rounds}");
        for (name, bytes) in &expected {
            assert!(got[name] == *bytes, "round {rounds}: {name} differs from the uninterrupted run's");
        }
    }
    println!(
        "{landed} kills in {rounds} rounds ({mid_write} left a file half-written; an uninterrupted run takes {whole:?}); \
         every round's results identical"
    );
}

#[test]
fn a_full_disk_names_the_file_leaves_nothing_half_written_and_resumes() {
    let (root, config, expected, _) = setup();
    let total: usize = expected.values().map(Vec::len).sum();
    for (i, budget) in [0, total / 7, total / 3, total / 2, total * 9 / 10].into_iter().enumerate() {
        let out = root.path().join(format!("full-{i}"));
        let output = run_command(&config, &out).env("PAMDP_TEST_DISK_FULL_AFTER", budget.to_string()).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "budget {budget}: the run succeeded on a full disk");
        assert!(stderr.contains("No space left on device"), "budget {budget}: {stderr}");
        assert!(stderr.contains(out.to_str().unwrap()), "budget {budget}: the error names no file: {stderr}");
        assert!(!stderr.contains("panicked"), "budget {budget}: {stderr}");
        assert_eq!(leftovers(&out), 0, "budget {budget}: a temporary file was left");
        for sub in ["runs", "eval", "agents"] {
            for entry in std::fs::read_dir(out.join(sub)).into_iter().flatten() {
                let path = entry.unwrap().path();
                let name = format!("{sub}/{}", path.file_name().unwrap().to_str().unwrap());
                assert!(std::fs::read(&path).unwrap() == expected[&name], "budget {budget}: {name} is half-written");
            }
        }
        run_to_end(&config, &out);
        assert!(results(&out) == expected, "budget {budget}: the resumed run differs from the uninterrupted one");
    }
}

//! Sweeps and runs computed elsewhere: a sweep's points are the experiments their overrides
//! make, run into their own directories and compared; a directory filled run by run through
//! `open_experiment`, `RunFiles` and `close_experiment` (the Ray driver's way) holds the bytes
//! `run_experiment` writes.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pamdp_experiment::manifest::{Manifest, StoppedRun};
use pamdp_experiment::run_files::RunFiles;
use pamdp_experiment::runner::run_one;
use pamdp_experiment::sweep::{SWEEP_CSV, SWEEP_FILE, SWEEP_REPORT, point_dirs};
use pamdp_experiment::{
    CliOverrides, Experiment, ExperimentError, NoProgress, ResolvedConfig, ResolvedSweep, RunRequest, Shard,
    close_experiment, open_experiment, run_experiment, run_sweep,
};

const BASE: &str = r#"
    name = "lambdas"
    preset = "goal-fixed-sarsa-orig"
    runs = 2
    episodes = 300
    seed = 3
    [evaluation]
    every = 100
    episodes = 10
"#;

const SWEEP: &str = "[sweep]\nalgorithm.sarsa.lambda = [0.1, 0.5]\nalgorithm.sarsa.gamma = [0.9, 0.99]\n";

fn sweep() -> ResolvedSweep {
    match Experiment::from_toml(&format!("{BASE}{SWEEP}"), Path::new("sweep.toml"), CliOverrides::default()).unwrap() {
        Experiment::Sweep(sweep) => sweep,
        Experiment::Single(_) => panic!("a config with [sweep] is a sweep"),
    }
}

fn request(jobs: usize) -> RunRequest {
    RunRequest { jobs, shard: Shard::ALL, force: false, save_agents: false }
}

/// Every result file of `dir` (not the manifest, whose times differ), by relative path.
fn results(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    common::result_files(dir, &["runs", "eval", "agents"])
}

#[test]
fn a_grid_expands_into_named_points_whose_overrides_are_the_points_values() {
    let sweep = sweep();
    let names: Vec<&str> = sweep.points.iter().map(|(p, _)| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "algorithm.sarsa.gamma=0.9,algorithm.sarsa.lambda=0.1",
            "algorithm.sarsa.gamma=0.9,algorithm.sarsa.lambda=0.5",
            "algorithm.sarsa.gamma=0.99,algorithm.sarsa.lambda=0.1",
            "algorithm.sarsa.gamma=0.99,algorithm.sarsa.lambda=0.5",
        ]
    );
    let (point, config) = &sweep.points[1];
    assert_eq!(config.name, format!("lambdas/{}", point.name));
    assert_eq!(config.label, point.name);
    let sarsa = &config.preset.definition()["algorithm"]["sarsa"];
    assert_eq!((sarsa["gamma"].as_f64(), sarsa["lambda"].as_f64()), (Some(0.9), Some(0.5)));
    assert_eq!((config.runs, config.episodes, config.seed), (2, 300, 3));
}

#[test]
fn a_sweep_runs_each_point_as_the_experiment_its_overrides_make_and_compares_them() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("lambdas");
    let sweep = sweep();
    let reports = run_sweep(&sweep, &dir, &request(2), &NoProgress).unwrap();
    assert!(reports.iter().all(|r| r.computed == [0, 1]), "every point's two runs computed");
    let (point, _) = &sweep.points[2];
    let alone = format!(
        "{}\n[overrides]\nalgorithm.sarsa.gamma = 0.99\nalgorithm.sarsa.lambda = 0.1\n",
        BASE.replace("name = \"lambdas\"", &format!("name = \"lambdas/{}\"\nlabel = \"{}\"", point.name, point.name))
    );
    let alone = ResolvedConfig::from_toml(&alone, Path::new("alone.toml"), CliOverrides::default()).unwrap();
    assert_eq!(&alone, &sweep.points[2].1, "the point is the config with its values as overrides");
    run_experiment(&alone, &tmp.path().join("alone"), &request(1), &NoProgress).unwrap();
    assert_eq!(results(&ResolvedSweep::point_dir(&dir, point)), results(&tmp.path().join("alone")));

    let csv = std::fs::read_to_string(dir.join(SWEEP_CSV)).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 5, "{csv}");
    assert!(lines[0].starts_with("point,algorithm.sarsa.gamma,algorithm.sarsa.lambda,runs,stopped,greedy_mean_return"));
    assert!(lines[3].starts_with("\"algorithm.sarsa.gamma=0.99,algorithm.sarsa.lambda=0.1\",0.99,0.1,2,0,"), "{csv}");
    let report = std::fs::read_to_string(dir.join(SWEEP_REPORT)).unwrap();
    assert!(report.contains("4 points over `algorithm.sarsa.gamma`, `algorithm.sarsa.lambda`"), "{report}");
    assert!(report.contains("![cumulative.png](cumulative.png)") && dir.join("greedy-success.svg").is_file());
    assert_eq!(point_dirs(&dir).unwrap().unwrap().len(), 4);
    assert_eq!(point_dirs(&ResolvedSweep::point_dir(&dir, point)).unwrap(), None, "a point is no sweep");

    let again = run_sweep(&sweep, &dir, &request(2), &NoProgress).unwrap();
    assert!(again.iter().all(|r| r.computed.is_empty() && r.skipped == [0, 1]), "a second run resumes");
}

#[test]
fn another_sweep_in_the_same_directory_is_refused_unless_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    sweep().open(&dir, false).unwrap();
    sweep().open(&dir, false).unwrap();
    let other = match Experiment::from_toml(
        &format!("{BASE}[sweep]\nalgorithm.sarsa.lambda = [0.2, 0.3]\n"),
        Path::new("other.toml"),
        CliOverrides::default(),
    )
    .unwrap()
    {
        Experiment::Sweep(sweep) => sweep,
        Experiment::Single(_) => unreachable!(),
    };
    let err = other.open(&dir, false).unwrap_err().to_string();
    assert!(err.contains(SWEEP_FILE) && err.contains("holds another sweep") && err.contains("--force"), "{err}");
    other.open(&dir, true).unwrap();
}

#[test]
fn sweep_configs_are_checked_with_the_key_named() {
    let load = |text: &str| Experiment::from_toml(text, Path::new("x.toml"), CliOverrides::default()).map(drop);
    let overlap = load(&format!("{BASE}[overrides]\nalgorithm.sarsa.lambda = 0.2\n{SWEEP}")).unwrap_err().to_string();
    assert!(overlap.contains("key `sweep.algorithm.sarsa.lambda`") && overlap.contains("also set in `overrides`"));
    let bad_value = load(&format!("{BASE}[sweep]\nalgorithm.sarsa.lambda = [0.5, 2.0]\n")).unwrap_err().to_string();
    assert!(
        bad_value.contains("sweep point `algorithm.sarsa.lambda=2.0`") && bad_value.contains("lambda"),
        "{bad_value}"
    );
    let typo = load(&format!("{BASE}[sweep]\nalgorithm.sarsa.lamda = [0.5]\n")).unwrap_err().to_string();
    assert!(typo.contains("lamda"), "{typo}");
    let single = ResolvedConfig::from_toml(&format!("{BASE}{SWEEP}"), Path::new("x.toml"), CliOverrides::default());
    let single = single.unwrap_err().to_string();
    assert!(single.contains("key `sweep`") && single.contains("this config is a sweep"), "{single}");
}

#[test]
fn runs_computed_elsewhere_and_stored_give_the_bytes_of_a_local_run() {
    let tmp = tempfile::tempdir().unwrap();
    let config = match Experiment::from_toml(BASE, Path::new("base.toml"), CliOverrides::default()).unwrap() {
        Experiment::Single(config) => config,
        Experiment::Sweep(_) => unreachable!(),
    };
    let local = tmp.path().join("local");
    run_experiment(&config, &local, &RunRequest { save_agents: true, ..request(2) }, &NoProgress).unwrap();
    let remote = tmp.path().join("remote");
    let opened = open_experiment(&config, &remote, false, true).unwrap();
    assert_eq!(opened.pending, [0, 1]);
    // While it is open, no other writer gets the directory.
    let err = run_experiment(&config, &remote, &request(1), &NoProgress).unwrap_err();
    assert!(matches!(err, ExperimentError::Locked { .. }), "{err}");
    drop(opened);
    // Run 1 first, as a cluster may finish them, and run 1 again: a retried task stores the same bytes.
    for run in [1, 0, 1] {
        let files = RunFiles::of(run, &run_one(&config, run).unwrap(), true).unwrap();
        files.store(&remote).unwrap();
    }
    assert_eq!(open_experiment(&config, &remote, false, true).unwrap().pending, Vec::<usize>::new(), "both complete");
    let stopped = [StoppedRun { run: 1, at_episode: 100 }];
    assert_eq!(close_experiment(&config, &remote, 1.5, &stopped).unwrap(), 2);
    assert_eq!(results(&remote), results(&local));
    let manifest = Manifest::read(&remote).unwrap().unwrap();
    assert_eq!(manifest.stopped, stopped);
    assert!(manifest.finished_unix_s.is_some() && manifest.wall_seconds >= 1.5);
    let plain = Manifest::read(&local).unwrap().unwrap();
    assert_eq!((manifest.config, manifest.seeds, manifest.metric), (plain.config, plain.seeds, plain.metric));
    let err = close_experiment(&sweep().points[0].1, &remote, 0.0, &[]).unwrap_err().to_string();
    assert!(err.contains("was not opened for this config"), "{err}");
}

#[test]
fn the_shipped_sweeps_resolve() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/sweeps");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let Experiment::Sweep(sweep) = Experiment::load(&path, CliOverrides::default()).unwrap() else {
            panic!("{} is not a sweep", path.display());
        };
        assert!(sweep.points.len() >= 2, "{}", path.display());
        seen += 1;
    }
    assert!(seen >= 1);
}

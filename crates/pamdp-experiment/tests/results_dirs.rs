//! Results directories: byte-identical whatever `--jobs` or `--shard`, merged shards equal an
//! unsharded run, an interrupted experiment resumes to the same outputs, and results of another
//! config are never overwritten silently.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use pamdp_experiment::{
    CliOverrides, ExperimentError, NoProgress, ResolvedConfig, RunRequest, Shard, merge, run_experiment,
    run_experiments,
};

/// A small Q-PAMDP experiment: 4 runs of 2150 Goal episodes (Sarsa, eNAC updates and re-learn
/// phases), greedy evaluations every 500 episodes.
fn config() -> ResolvedConfig {
    let text = r#"
        name = "small"
        preset = "goal-qpamdp1-orig"
        runs = 4
        episodes = 2150
        seed = 11
        [evaluation]
        every = 500
        episodes = 10
    "#;
    ResolvedConfig::from_toml(text, Path::new("small.toml"), CliOverrides::default()).unwrap()
}

fn request(jobs: usize, shard: Shard) -> RunRequest {
    RunRequest { jobs, shard, force: false, save_agents: false }
}

/// Every result file of `dir` (not the manifest, whose times differ), by relative path.
fn results(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    common::result_files(dir, &["runs", "eval"])
}

#[test]
fn a_batch_on_one_pool_writes_what_each_experiment_writes_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let first = config();
    let mut second = config();
    (second.name, second.runs, second.seed) = ("other".into(), 3, 12);
    let alone: Vec<PathBuf> = ["first-alone", "second-alone"].iter().map(|d| tmp.path().join(d)).collect();
    run_experiment(&first, &alone[0], &request(1, Shard::ALL), &NoProgress).unwrap();
    run_experiment(&second, &alone[1], &request(1, Shard::ALL), &NoProgress).unwrap();
    let batch: Vec<PathBuf> = ["first", "second"].iter().map(|d| tmp.path().join(d)).collect();
    let pairs = [(&first, batch[0].as_path()), (&second, batch[1].as_path())];
    let started = std::time::Instant::now();
    let reports = run_experiments(&pairs, &request(2, Shard::ALL), &NoProgress).unwrap();
    let wall = started.elapsed().as_secs_f64();
    assert_eq!(reports.iter().map(|r| (r.computed.len(), r.complete)).collect::<Vec<_>>(), [(4, 4), (3, 3)]);
    for (dir, alone) in batch.iter().zip(&alone) {
        assert_eq!(results(dir), results(alone), "{}", dir.display());
    }
    // The experiments' wall times partition the batch's.
    let charged: f64 = reports.iter().map(|r| r.seconds).sum();
    assert!(reports.iter().all(|r| r.seconds > 0.0) && charged <= wall, "{charged} s of {wall} s");
    // Resumed, the batch computes nothing and charges nothing.
    let again = run_experiments(&pairs, &request(2, Shard::ALL), &NoProgress).unwrap();
    assert!(again.iter().all(|r| r.computed.is_empty() && r.seconds == 0.0));
    assert_eq!(results(&batch[1]), results(&alone[1]));
}

#[test]
fn results_do_not_depend_on_jobs_or_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let config = config();
    let one = tmp.path().join("jobs1");
    let two = tmp.path().join("jobs2");
    let report = run_experiment(&config, &one, &request(1, Shard::ALL), &NoProgress).unwrap();
    assert_eq!((report.computed.len(), report.complete), (4, 4));
    run_experiment(&config, &two, &request(2, Shard::ALL), &NoProgress).unwrap();
    let expected = results(&one);
    assert_eq!(expected.len(), 4 + 4 + 2);
    assert_eq!(results(&two), expected, "--jobs 1 and --jobs 2 differ");

    let shards: Vec<PathBuf> = (0..2).map(|i| tmp.path().join(format!("shard{i}"))).collect();
    for (i, dir) in shards.iter().enumerate() {
        let report = run_experiment(&config, dir, &request(2, Shard { index: i, count: 2 }), &NoProgress).unwrap();
        assert_eq!(report.computed, if i == 0 { vec![0, 2] } else { vec![1, 3] });
    }
    let merged = tmp.path().join("merged");
    let report = merge(&merged, &shards, false).unwrap();
    assert_eq!((report.complete, report.total), (4, 4));
    assert_eq!(results(&merged), expected, "merged shards differ from the unsharded run");
}

#[test]
fn saved_agents_are_byte_identical_whatever_the_jobs_and_act_like_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let config = config();
    let with = |jobs| RunRequest { save_agents: true, ..request(jobs, Shard::ALL) };
    let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
    run_experiment(&config, &one, &with(1), &NoProgress).unwrap();
    run_experiment(&config, &two, &with(2), &NoProgress).unwrap();
    for run in 0..4 {
        let name = format!("agents/run-{run:03}.json");
        assert_eq!(std::fs::read(one.join(&name)).unwrap(), std::fs::read(two.join(&name)).unwrap(), "{name}");
    }
    let saved = pamdp_agents::AgentFile::load(&one.join("agents/run-001.json")).unwrap();
    assert_eq!(saved.trained_episodes, 2150);
    let out = pamdp_experiment::runner::run_one(&config, 1).unwrap();
    assert_eq!(saved, out.session.to_file().unwrap());
    // Asking for agents afterwards recomputes the runs that lack one.
    let plain = tmp.path().join("plain");
    run_experiment(&config, &plain, &request(2, Shard::ALL), &NoProgress).unwrap();
    let report = run_experiment(&config, &plain, &with(2), &NoProgress).unwrap();
    assert_eq!(report.computed, vec![0, 1, 2, 3]);
}

#[test]
fn an_interrupted_experiment_resumes_to_the_same_results() {
    let tmp = tempfile::tempdir().unwrap();
    let config = config();
    let whole = tmp.path().join("whole");
    run_experiment(&config, &whole, &request(2, Shard::ALL), &NoProgress).unwrap();

    // Interrupted: runs 0 and 2 finished, run 1 had written its episodes but not its evaluations,
    // and a temporary file of run 3 was left behind.
    let resumed = tmp.path().join("resumed");
    run_experiment(&config, &resumed, &request(1, Shard { index: 0, count: 2 }), &NoProgress).unwrap();
    std::fs::copy(whole.join("runs/run-001.csv"), resumed.join("runs/run-001.csv")).unwrap();
    std::fs::write(resumed.join("runs/run-003.csv.tmp"), "episode,phase,ret").unwrap();
    let report = run_experiment(&config, &resumed, &request(2, Shard::ALL), &NoProgress).unwrap();
    assert_eq!(report.skipped, vec![0, 2]);
    assert_eq!(report.computed, vec![1, 3]);
    assert!(!resumed.join("runs/run-003.csv.tmp").exists(), "the stale temporary file is removed");
    assert_eq!(results(&resumed), results(&whole));
}

/// Asks for a stop once `after` runs have finished.
struct StopAfter {
    after: usize,
    finished: std::sync::atomic::AtomicUsize,
}

impl pamdp_experiment::Progress for StopAfter {
    fn begin(&self, _: &str, _: usize, _: usize, _: u64) {}
    fn run_finished(&self, _: usize, _: u64, _: f64) {
        self.finished.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    }
    fn end(&self) {}
    fn cancelled(&self) -> bool {
        self.finished.load(std::sync::atomic::Ordering::SeqCst) >= self.after
    }
}

#[test]
fn a_cancelled_experiment_stops_keeps_its_finished_runs_and_resumes_to_the_same_results() {
    let tmp = tempfile::tempdir().unwrap();
    let config = config();
    let whole = tmp.path().join("whole");
    run_experiment(&config, &whole, &request(1, Shard::ALL), &NoProgress).unwrap();
    let stopped = tmp.path().join("stopped");
    let stop = StopAfter { after: 1, finished: 0.into() };
    let err = run_experiment(&config, &stopped, &request(1, Shard::ALL), &stop).unwrap_err();
    assert!(matches!(err, ExperimentError::Interrupted), "{err}");
    assert!(stopped.join("runs/run-000.csv").is_file());
    assert!(!stopped.join("runs/run-001.csv").exists(), "the run in progress is abandoned, not written");
    let report = run_experiment(&config, &stopped, &request(2, Shard::ALL), &NoProgress).unwrap();
    assert_eq!((report.skipped, report.computed), (vec![0], vec![1, 2, 3]));
    assert_eq!(results(&stopped), results(&whole));
}

#[test]
fn results_of_another_config_are_refused_unless_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let config = config();
    run_experiment(&config, &dir, &request(2, Shard::ALL), &NoProgress).unwrap();
    let before = results(&dir);
    let other = ResolvedConfig { seed: 12, ..config.clone() };
    let err = run_experiment(&other, &dir, &request(2, Shard::ALL), &NoProgress).unwrap_err();
    assert!(matches!(err, ExperimentError::Mismatch { .. }), "{err}");
    assert!(err.to_string().contains("different config") && err.to_string().contains("--force"), "{err}");
    assert_eq!(results(&dir), before, "refused results stay as they were");
    let forced =
        run_experiment(&other, &dir, &RunRequest { force: true, ..request(2, Shard::ALL) }, &NoProgress).unwrap();
    assert_eq!(forced.computed.len(), 4);
    assert_ne!(results(&dir), before);

    let stray = tmp.path().join("stray");
    std::fs::create_dir_all(&stray).unwrap();
    std::fs::write(stray.join("notes.txt"), "mine").unwrap();
    let err = run_experiment(&config, &stray, &request(1, Shard::ALL), &NoProgress).unwrap_err();
    assert!(err.to_string().contains("no manifest.json"), "{err}");
}

#[test]
fn shards_of_different_experiments_are_not_merged() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    let config = config();
    run_experiment(&config, &a, &request(1, Shard { index: 0, count: 2 }), &NoProgress).unwrap();
    let other = ResolvedConfig { episodes: 2200, ..config };
    run_experiment(&other, &b, &request(1, Shard { index: 1, count: 2 }), &NoProgress).unwrap();
    let err = merge(&tmp.path().join("m"), &[a, b.clone()], false).unwrap_err();
    assert!(matches!(&err, ExperimentError::Mismatch { path, .. } if *path == b), "{err}");
    let err = merge(&tmp.path().join("m2"), &[tmp.path().join("nothing")], false).unwrap_err();
    assert!(err.to_string().contains("no manifest.json"), "{err}");
}

#[test]
fn a_damaged_run_file_is_reported_with_its_path_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let config = config();
    run_experiment(&config, &dir, &request(2, Shard::ALL), &NoProgress).unwrap();
    let path = dir.join("runs/run-002.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, &text[..text.len() - 7]).unwrap();
    let err = run_experiment(&config, &dir, &request(2, Shard::ALL), &NoProgress).unwrap_err();
    let message = err.to_string();
    assert!(message.contains("run-002.csv") && message.contains("line"), "{message}");
}

#[test]
fn a_run_is_abandoned_mid_training_when_cancelled() {
    let asked = std::cell::Cell::new(0);
    let cancel_at_100 = || {
        asked.set(asked.get() + 1);
        asked.get() > 100
    };
    let err = pamdp_experiment::runner::run_one_until(&config(), 0, None, &cancel_at_100).map(drop).unwrap_err();
    assert!(matches!(err, ExperimentError::Interrupted), "{err}");
    assert_eq!(asked.get(), 101, "asked after every episode, and training stopped at once");
}

/// Cancels once the runs together have had `after` training episodes.
struct StopAtEpisode {
    after: usize,
    asked: std::sync::atomic::AtomicUsize,
}

impl pamdp_experiment::Progress for StopAtEpisode {
    fn begin(&self, _: &str, _: usize, _: usize, _: u64) {}
    fn run_finished(&self, _: usize, _: u64, _: f64) {}
    fn end(&self) {}
    fn cancelled(&self) -> bool {
        self.asked.fetch_add(1, std::sync::atomic::Ordering::SeqCst) >= self.after
    }
}

#[test]
fn a_run_killed_mid_way_resumes_from_its_last_checkpoint_to_the_same_files() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = config();
    let checkpointed = ResolvedConfig { checkpoint_every: 300, ..plain.clone() };
    let with_agents = |jobs| RunRequest { save_agents: true, ..request(jobs, Shard::ALL) };
    let whole = tmp.path().join("whole");
    run_experiment(&plain, &whole, &with_agents(1), &NoProgress).unwrap();
    let agents = |dir: &Path| -> Vec<Vec<u8>> {
        (0..4).map(|run| std::fs::read(dir.join(format!("agents/run-{run:03}.json"))).unwrap()).collect()
    };
    // One run at a time; `cancelled` is asked before each run and after every episode. Stopped in
    // run 0 near episode 1370 (checkpoints at 300, 600, …, 1200), then, resumed from 1200, after
    // 5000 more questions: run 0's last 950 episodes, run 1's 2150, and about 1900 of run 2 (its
    // last checkpoint at 1800). Counting from scratch instead, the second stop would fall near
    // episode 700 of run 2, and the last run would go on from 600.
    let killed = tmp.path().join("killed");
    for after in [1370, 950 + 2150 + 1900] {
        let stop = StopAtEpisode { after, asked: 0.into() };
        let err = run_experiment(&checkpointed, &killed, &with_agents(1), &stop).unwrap_err();
        assert!(matches!(err, ExperimentError::Interrupted), "{err}");
        let checkpoints: Vec<_> = std::fs::read_dir(killed.join("checkpoints")).unwrap().collect();
        assert_eq!(checkpoints.len(), 1, "the run in progress left its last checkpoint");
    }
    let text = std::fs::read_to_string(killed.join("checkpoints/run-002.json")).unwrap();
    assert!(text.contains("\"run\":2") && text.contains("episode,phase,return"), "{}", &text[..200]);
    let rest = StopAtEpisode { after: usize::MAX, asked: 0.into() };
    run_experiment(&checkpointed, &killed, &with_agents(2), &rest).unwrap();
    let trained = rest.asked.load(std::sync::atomic::Ordering::SeqCst);
    assert_eq!(trained, 2 + 350 + 2150, "run 2 goes on from its checkpoint at 1800, run 3 from the start");
    assert_eq!(results(&killed), results(&whole), "the same files as an uninterrupted run");
    assert_eq!(agents(&killed), agents(&whole), "the same agents as an uninterrupted run");
    assert_eq!(
        std::fs::read_dir(killed.join("checkpoints")).unwrap().count(),
        0,
        "finished runs drop their checkpoints"
    );
}

#[test]
fn checkpointing_or_not_is_the_same_experiment() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = ResolvedConfig { runs: 2, ..config() };
    let checkpointed = ResolvedConfig { checkpoint_every: 500, ..plain.clone() };
    let dir = tmp.path().join("d");
    run_experiment(&checkpointed, &dir, &request(1, Shard::ALL), &NoProgress).unwrap();
    let again = run_experiment(&plain, &dir, &request(1, Shard::ALL), &NoProgress).unwrap();
    assert_eq!((again.computed.len(), again.skipped), (0, vec![0, 1]), "the runs are kept, not refused");
}

#[test]
fn a_deep_experiment_resumes_from_checkpoints_with_their_replay_memories() {
    let tmp = tempfile::tempdir().unwrap();
    let text = r#"
        name = "deep"
        preset = "goal-mpdqn"
        runs = 2
        episodes = 160
        seed = 5
        [evaluation]
        every = 80
        episodes = 5
    "#;
    let plain = ResolvedConfig::from_toml(text, Path::new("deep.toml"), CliOverrides::default()).unwrap();
    let checkpointed = ResolvedConfig { checkpoint_every: 50, ..plain.clone() };
    let with_agents = RunRequest { save_agents: true, ..request(1, Shard::ALL) };
    let whole = tmp.path().join("whole");
    run_experiment(&plain, &whole, &with_agents, &NoProgress).unwrap();
    let saved = |dir: &Path| -> Vec<Vec<u8>> {
        (0..2)
            .flat_map(|run| ["json", "replay"].map(|ext| dir.join(format!("agents/run-{run:03}.{ext}"))))
            .map(|path| std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
            .collect()
    };
    // Stopped in run 0 near episode 120 (checkpoints at 50 and 100, each with its replay memory).
    let killed = tmp.path().join("killed");
    let stop = StopAtEpisode { after: 120, asked: 0.into() };
    let err = run_experiment(&checkpointed, &killed, &with_agents, &stop).unwrap_err();
    assert!(matches!(err, ExperimentError::Interrupted), "{err}");
    let mut left: Vec<String> = std::fs::read_dir(killed.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["run-000.json", "run-000.replay"], "the checkpoint and its replay memory");
    let rest = StopAtEpisode { after: usize::MAX, asked: 0.into() };
    run_experiment(&checkpointed, &killed, &with_agents, &rest).unwrap();
    assert_eq!(rest.asked.load(std::sync::atomic::Ordering::SeqCst), 2 + 60 + 160, "run 0 goes on from episode 100");
    assert_eq!(results(&killed), results(&whole), "the same files as an uninterrupted run");
    assert_eq!(saved(&killed), saved(&whole), "the same agents and replay memories");
    assert_eq!(std::fs::read_dir(killed.join("checkpoints")).unwrap().count(), 0, "nothing is left behind");
}

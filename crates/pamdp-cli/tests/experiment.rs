//! `pamdp check-config`, `run`, `merge`, `plot` and `reproduce --quick` end to end.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pamdp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamdp")).args(args).output().expect("the pamdp binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn paper_config(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper").join(name)
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{}{}", text(&out.stdout), text(&out.stderr));
    text(&out.stdout)
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn assert_figure(stem: &Path) {
    let png = image::open(stem.with_extension("png")).expect("the PNG decodes");
    assert_eq!((png.width(), png.height()), (1000, 600));
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    roxmltree::Document::parse(&svg).expect("the SVG parses");
}

#[test]
fn check_config_prints_the_resolved_config() {
    let stdout = ok(&pamdp(&["check-config", path(&paper_config("platform-qpamdp1.toml"))]));
    for expected in [
        "name = \"platform-qpamdp1\"",
        "runs = 20",
        "episodes = 100000",
        "[preset.algorithm.schedule]",
        "relearn_episodes = 10",
    ] {
        assert!(stdout.contains(expected), "{expected} missing:\n{stdout}");
    }
}

#[test]
fn check_config_prints_every_paper_config_as_toml() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../pamdp-experiment/configs/paper");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let config = entry.unwrap().path();
        let stdout = ok(&pamdp(&["check-config", path(&config)]));
        let table: toml::Table = stdout.parse().unwrap_or_else(|e| panic!("{}: {e}\n{stdout}", config.display()));
        assert!(table["preset"]["env"].get("max_steps").is_none_or(|m| m.as_integer().is_some()), "{stdout}");
        checked += 1;
    }
    assert_eq!(checked, 10, "the paper's ten configs");
}

#[test]
fn config_errors_name_the_file_the_key_and_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("bad.toml");
    for (body, expected) in [
        ("name = \"x\"\npreset = \"goal-qpamdp1-orig\"\nrusn = 2\n", "unknown field `rusn`"),
        ("name = \"x\"\npreset = \"goal-qpamdp1-orig\"\nruns = \"two\"\n", "runs"),
        ("name = \"x\"\npreset = \"goal-qpamdp9\"\nruns = 2\n", "unknown preset `goal-qpamdp9`"),
        ("name = \"x\"\npreset = \"goal-qpamdp1-orig\"\nruns = 0\n", "key `runs`: must be from 1 to 100000"),
    ] {
        std::fs::write(&file, body).unwrap();
        for command in ["check-config", "run"] {
            let out = pamdp(&[command, path(&file)]);
            assert_eq!(out.status.code(), Some(2), "{command} {body}");
            let stderr = text(&out.stderr);
            assert!(stderr.contains("bad.toml") && stderr.contains(expected), "{command}: {stderr}");
        }
    }
}

#[test]
fn run_shard_merge_and_plot() {
    let tmp = tempfile::tempdir().unwrap();
    let config = paper_config("goal-fixed-sarsa.toml");
    let common = ["--runs", "3", "--episodes", "400", "--jobs", "2"];
    let whole = tmp.path().join("whole");
    let stdout = ok(&pamdp(&[&["run", path(&config), "--out", path(&whole)][..], &common].concat()));
    assert!(stdout.contains("3/3 runs complete"), "{stdout}");
    let rerun = ok(&pamdp(&[&["run", path(&config), "--out", path(&whole)][..], &common].concat()));
    assert!(rerun.contains("0 runs computed, 3 already complete"), "{rerun}");
    let agents = tmp.path().join("agents");
    ok(&pamdp(&[&["run", path(&config), "--out", path(&agents), "--save-agents"][..], &common].concat()));
    for run in 0..3 {
        assert!(agents.join(format!("agents/run-{run:03}.json")).is_file());
    }

    let mut shards = Vec::new();
    for i in 0..2 {
        let dir = tmp.path().join(format!("s{i}"));
        let shard = format!("{i}/2");
        ok(&pamdp(&[&["run", path(&config), "--out", path(&dir), "--shard", &shard][..], &common].concat()));
        shards.push(dir);
    }
    let merged = tmp.path().join("merged");
    let stdout = ok(&pamdp(&["merge", "--out", path(&merged), path(&shards[0]), path(&shards[1])]));
    assert!(stdout.contains("3/3 runs complete"), "{stdout}");
    for file in ["summary.csv", "eval_summary.csv", "runs/run-001.csv"] {
        assert_eq!(std::fs::read(whole.join(file)).unwrap(), std::fs::read(merged.join(file)).unwrap(), "{file}");
    }

    let stem = tmp.path().join("curves");
    let stdout = ok(&pamdp(&["plot", path(&whole), path(&merged), "--out", path(&stem)]));
    assert!(stdout.contains("curves.png") && stdout.contains("curves.svg"), "{stdout}");
    assert_figure(&stem);
    ok(&pamdp(&["plot", path(&whole), "--metric", "greedy-success"]));
    assert_figure(&whole.join("greedy-success"));

    let out = pamdp(&["plot", path(tmp.path())]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("no manifest.json"), "{}", text(&out.stderr));
    let out = pamdp(&["run", path(&paper_config("goal-enac.toml")), "--out", path(&whole), "--episodes", "400"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("different config"), "{}", text(&out.stderr));
}

#[test]
fn reproduce_quick_writes_both_figures_and_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let stdout = ok(&pamdp(&["reproduce", "--quick", "--out", path(&out)]));
    assert!(stdout.trim_end().ends_with("report.md"), "{stdout}");
    for stem in ["goal", "platform", "goal-greedy", "platform-greedy"] {
        assert_figure(&out.join(stem));
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for expected in [
        "## Goal",
        "## Platform",
        "Q-PAMDP(1)",
        "Q-PAMDP(∞)",
        "eNAC",
        "Fixed-parameter Sarsa",
        "35 %",
        "65 %",
        "quick version",
    ] {
        assert!(report.contains(expected), "{expected} missing from the report:\n{report}");
    }
}

#[test]
fn reproduce_names_its_suites_and_keeps_the_deep_options_to_deep() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let stdout = ok(&pamdp(&["reproduce", "masson2016", "--quick", "--out", path(&out)]));
    assert!(stdout.trim_end().ends_with("report.md"), "{stdout}");
    let out = pamdp(&["reproduce", "masson2016", "--report-only"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("options of `pamdp reproduce deep`"), "{}", text(&out.stderr));
    let out = pamdp(&["reproduce", "deep", "--report-only", "--out", path(&tmp.path().join("nothing"))]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("platform-pdqn"), "the missing results are named: {}", text(&out.stderr));
    let out = pamdp(&["reproduce", "dep"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("deep"), "the suites are listed: {}", text(&out.stderr));
}

#[test]
fn a_sweep_runs_every_point_plots_them_and_checks_them() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("sweep.toml");
    std::fs::write(
        &config,
        "name = \"gammas\"\npreset = \"goal-fixed-sarsa-orig\"\nruns = 2\nepisodes = 200\nseed = 1\n\
         [evaluation]\nevery = 100\nepisodes = 5\n[sweep]\nalgorithm.sarsa.gamma = [0.9, 0.99]\n",
    )
    .unwrap();
    let checked = ok(&pamdp(&["check-config", path(&config)]));
    assert!(checked.starts_with("# sweep point 1 of 2: algorithm.sarsa.gamma=0.9\n"), "{checked}");
    assert!(checked.contains("# sweep point 2 of 2: algorithm.sarsa.gamma=0.99\n") && checked.contains("gamma = 0.99"));
    let out = tmp.path().join("gammas");
    let stdout = ok(&pamdp(&["run", path(&config), "--out", path(&out), "--jobs", "2"]));
    assert!(stdout.contains("algorithm.sarsa.gamma=0.99: 2 runs computed, 0 already complete"), "{stdout}");
    assert!(stdout.contains("gammas: 2 points compared in"), "{stdout}");
    for point in ["algorithm.sarsa.gamma=0.9", "algorithm.sarsa.gamma=0.99"] {
        assert!(out.join(point).join("summary.csv").is_file(), "{point}");
    }
    assert!(out.join("report.md").is_file() && out.join("sweep.csv").is_file());
    let plotted = ok(&pamdp(&["plot", path(&out), "--metric", "window"]));
    assert!(plotted.contains("window.png"), "{plotted}");
    assert_figure(&out.join("window"));
    let again = ok(&pamdp(&["run", path(&config), "--out", path(&out)]));
    assert!(again.contains("algorithm.sarsa.gamma=0.9: 0 runs computed, 2 already complete"), "{again}");
}

#[test]
fn a_second_writer_is_refused_while_the_first_holds_the_directory_and_a_dead_ones_lock_is_gone() {
    let tmp = tempfile::tempdir().unwrap();
    let config = tmp.path().join("long.toml");
    std::fs::write(&config, "name = \"long\"\npreset = \"goal-fixed-sarsa-orig\"\nruns = 2\nepisodes = 3000000\n")
        .unwrap();
    let out = tmp.path().join("long");
    let mut first = Command::new(env!("CARGO_BIN_EXE_pamdp"))
        .args(["run", path(&config), "--out", path(&out), "--jobs", "1"])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !out.join("manifest.json").is_file() {
        assert!(std::time::Instant::now() < deadline, "the first run never wrote its manifest");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let second = pamdp(&["run", path(&config), "--out", path(&out)]);
    assert!(!second.status.success());
    let message = text(&second.stderr);
    assert!(message.contains("another pamdp process is writing this results directory"), "{message}");
    first.kill().unwrap();
    first.wait().unwrap();
    let resumed = Command::new(env!("CARGO_BIN_EXE_pamdp"))
        .args(["run", path(&config), "--out", path(&out), "--runs", "1", "--episodes", "3000", "--force"])
        .output()
        .unwrap();
    assert!(resumed.status.success(), "the killed process's lock is gone: {}", text(&resumed.stderr));
}

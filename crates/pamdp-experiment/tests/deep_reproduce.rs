//! `pamdp reproduce deep --quick`: every output is written, the report can be rewritten from the
//! results alone, and shards write only their runs, which merged give the results of one machine.

use std::path::Path;

use pamdp_experiment::deep::{DEEP, DeepRequest, DeepResult, deep_configs, published, reproduce_deep};
use pamdp_experiment::{ExperimentError, NoProgress, Shard};

fn request(out: &Path) -> DeepRequest {
    DeepRequest {
        out: out.to_path_buf(),
        quick: true,
        jobs: 2,
        force: false,
        shard: Shard::ALL,
        report_only: false,
        command: "pamdp reproduce deep --quick".into(),
    }
}

#[test]
fn the_quick_comparison_writes_every_result_figure_and_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("deep");
    let report = reproduce_deep(&request(&out), &NoProgress).unwrap().expect("a report");
    assert_eq!(report, out.join("report.md"));
    let text = std::fs::read_to_string(&report).unwrap();
    for config in deep_configs(true).unwrap() {
        let dir = out.join(&config.name);
        for file in ["manifest.json", "summary.csv", "eval_summary.csv", "runs/run-001.csv", "eval/run-001.csv"] {
            assert!(dir.join(file).is_file(), "{}/{file}", config.name);
        }
        assert!(text.contains(&format!("`{}`", config.preset.name())), "the report has a row for {}", config.name);
    }
    for domain in ["platform", "goal"] {
        for figure in ["return", "greedy"] {
            for ext in ["png", "svg"] {
                let path = out.join(format!("{domain}-{figure}.{ext}"));
                assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{}", path.display());
            }
        }
    }
    for p in published().unwrap() {
        assert!(text.contains(&p.source), "the source of {} is cited", p.config);
    }
    assert!(text.contains("## Where we agree and where we differ"));
    assert!(text.contains("PA-DDPG's terminal flags"), "the corrected preset is discussed");

    let again = DeepRequest { report_only: true, ..request(&out) };
    std::fs::remove_file(&report).unwrap();
    reproduce_deep(&again, &NoProgress).unwrap();
    let rewritten = std::fs::read_to_string(&report).unwrap();
    let strip = |t: &str| t.lines().skip(3).collect::<Vec<_>>().join("\n");
    assert_eq!(strip(&rewritten), strip(&text), "the report comes from the results directories alone");
}

#[test]
fn shards_write_their_runs_and_merged_give_the_results_of_one_machine() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    reproduce_deep(&request(&whole), &NoProgress).unwrap();
    let shards: Vec<_> = (0..2).map(|i| tmp.path().join(format!("shard-{i}"))).collect();
    for (index, dir) in shards.iter().enumerate() {
        let shard = DeepRequest { shard: Shard { index, count: 2 }, ..request(dir) };
        assert_eq!(reproduce_deep(&shard, &NoProgress).unwrap(), None, "a shard writes no report");
        assert!(!dir.join("report.md").exists());
        let (mine, other) = (format!("runs/run-00{index}.csv"), format!("runs/run-00{}.csv", 1 - index));
        assert!(dir.join("platform-mpdqn").join(&mine).is_file(), "shard {index} writes {mine}");
        assert!(!dir.join("platform-mpdqn").join(&other).exists(), "{other} is the other shard's");
    }
    let merged = tmp.path().join("merged");
    let configs = deep_configs(true).unwrap();
    for config in &configs {
        let parts: Vec<_> = shards.iter().map(|d| d.join(&config.name)).collect();
        pamdp_experiment::merge(&merged.join(&config.name), &parts, false).unwrap();
    }
    let only = DeepRequest { report_only: true, ..request(&merged) };
    let report = reproduce_deep(&only, &NoProgress).unwrap().expect("a report");
    assert!(report.is_file());
    let published = published().unwrap();
    for config in &configs {
        let a = DeepResult::load(config, &whole.join(&config.name), &published).unwrap();
        let b = DeepResult::load(config, &merged.join(&config.name), &published).unwrap();
        assert_eq!(
            (a.runs, &a.greedy_runs, a.training.mean),
            (b.runs, &b.greedy_runs, b.training.mean),
            "{}",
            config.name
        );
        assert_eq!(a.return_curve, b.return_curve, "{}", config.name);
    }
}

#[test]
fn a_report_without_results_names_the_missing_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let only = DeepRequest { report_only: true, ..request(tmp.path()) };
    let err = reproduce_deep(&only, &NoProgress).unwrap_err();
    assert!(matches!(err, ExperimentError::NoResults { .. }), "{err}");
    assert!(err.to_string().contains(DEEP[0].file.trim_end_matches(".toml")), "{err}");
}

#[test]
fn every_published_number_stands_beside_a_config() {
    let names: Vec<String> = deep_configs(false).unwrap().into_iter().map(|c| c.name).collect();
    let published = published().unwrap();
    assert_eq!(published.len(), 6);
    for p in &published {
        assert!(names.contains(&p.config), "{} is not a deep config", p.config);
    }
}

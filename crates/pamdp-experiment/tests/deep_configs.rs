//! The deep comparison's configs (`configs/deep/`) and the final evaluation's own length.

use std::path::Path;

use pamdp_experiment::{CliOverrides, NoProgress, ResolvedConfig, RunRequest, Shard, run_experiment};

#[test]
fn every_deep_config_resolves_with_the_reference_protocol() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/deep");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let c = ResolvedConfig::load(&path, CliOverrides::default()).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        assert_eq!(c.name, stem, "{}: the name is the file's", path.display());
        assert_eq!((c.runs, c.episodes), (10, 20_000), "{stem}");
        assert_eq!(
            (c.evaluation.every, c.evaluation.episodes, c.evaluation.final_episodes),
            (2000, 100, Some(1000)),
            "{stem}"
        );
        names.push(stem);
    }
    names.sort();
    let mut want: Vec<String> = ["platform", "goal"]
        .iter()
        .flat_map(|d| ["pdqn", "mpdqn", "spdqn", "paddpg", "paddpg-fixed", "qpamdp-mpdqn"].map(|m| format!("{d}-{m}")))
        .collect();
    want.sort();
    assert_eq!(names, want);
}

#[test]
fn every_later_domain_has_a_pdqn_config_on_its_presets_budget() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/hybrid");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let c = ResolvedConfig::load(&path, CliOverrides::default()).unwrap_or_else(|e| panic!("{e}"));
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        assert_eq!((c.name.as_str(), c.preset.name()), (stem.as_str(), stem.as_str()), "{}", path.display());
        assert_eq!((c.runs, c.episodes), (5, c.preset.episodes()), "{stem}: five runs of the preset's budget");
        assert_eq!((c.evaluation.every, c.evaluation.episodes), (0, 1000), "{stem}");
        names.push(stem);
    }
    names.sort();
    let mut want: Vec<String> =
        ["moving", "sliding", "hard-goal", "catch-point", "hard-move4", "hard-move6", "hard-move8", "hard-move10"]
            .map(|d| format!("{d}-pdqn"))
            .to_vec();
    want.sort();
    assert_eq!(names, want);
}

/// The `episodes` column of `eval/run-000.csv`.
fn eval_lengths(dir: &Path) -> Vec<(u64, u64)> {
    let text = std::fs::read_to_string(dir.join("eval/run-000.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("at_episode,episodes,mean_return,success_rate"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].parse().unwrap(), f[1].parse().unwrap())
        })
        .collect()
}

#[test]
fn the_evaluation_after_training_has_its_own_length() {
    let tmp = tempfile::tempdir().unwrap();
    let request = RunRequest { jobs: 1, shard: Shard::ALL, force: false, save_agents: false };
    for (every, want) in [(50, vec![(50, 5), (100, 9)]), (40, vec![(40, 5), (80, 5), (100, 9)])] {
        let text = format!(
            "name = \"final\"\npreset = \"platform-mpdqn\"\nruns = 1\nepisodes = 100\nseed = 3\n\
             [evaluation]\nevery = {every}\nepisodes = 5\nfinal_episodes = 9\n"
        );
        let c = ResolvedConfig::from_toml(&text, Path::new("final.toml"), CliOverrides::default()).unwrap();
        let dir = tmp.path().join(format!("every-{every}"));
        run_experiment(&c, &dir, &request, &NoProgress).unwrap();
        assert_eq!(eval_lengths(&dir), want, "every {every}");
    }
}

#[test]
fn a_final_evaluation_of_no_episodes_is_refused() {
    let text = "name = \"x\"\npreset = \"platform-mpdqn\"\nruns = 1\n[evaluation]\nfinal_episodes = 0\n";
    let err = ResolvedConfig::from_toml(text, Path::new("x.toml"), CliOverrides::default()).unwrap_err();
    assert!(err.to_string().contains("evaluation.final_episodes"), "{err}");
}

#[test]
fn without_final_episodes_a_config_is_written_as_before() {
    let text = "name = \"x\"\npreset = \"goal-qpamdp1-orig\"\nruns = 1\n";
    let c = ResolvedConfig::from_toml(text, Path::new("x.toml"), CliOverrides::default()).unwrap();
    assert!(!c.to_toml().unwrap().contains("final_episodes"), "old results directories keep matching");
}

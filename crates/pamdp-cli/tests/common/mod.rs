//! What the CLI's per-preset tests share: the binary, the list of built-in presets, and one test
//! per preset.

use std::process::{Command, Output};

/// Runs the `pamdp` binary with `args`.
pub fn pamdp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pamdp")).args(args).output().expect("the pamdp binary runs")
}

/// Every built-in preset's name, as `pamdp presets` lists them.
pub fn listed_presets() -> Vec<String> {
    let listed = pamdp(&["presets"]);
    assert!(listed.status.success(), "pamdp presets: {}", String::from_utf8_lossy(&listed.stderr));
    String::from_utf8_lossy(&listed.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect()
}

/// The short budget the per-preset tests give a deep preset (whose default, 20 000 episodes of
/// network updates, is too long for a test): past the warm-up of its replay memory (Platform:
/// 500 steps, Goal: 128), so every run takes hundreds of updates. `None` for the linear presets,
/// which the tests run on their own budgets.
pub fn deep_budget(preset: &str) -> Option<u64> {
    let algorithm = preset.split_once('-').map_or("", |(_, rest)| rest);
    let deep = ["pdqn", "mpdqn", "spdqn", "paddpg", "paddpg-fixed"].contains(&algorithm);
    deep.then(|| if preset.starts_with("platform") { 300 } else { 120 })
}

/// One test per built-in preset, each calling `$check(name)`, and a test that every preset
/// `pamdp presets` lists has one (a preset added without a test fails it).
macro_rules! for_every_preset {
    ($check:ident) => {
        for_every_preset!(@tests $check;
            goal_qpamdp1_orig => "goal-qpamdp1-orig",
            goal_qpamdp_inf_orig => "goal-qpamdp-inf-orig",
            goal_direct_enac_orig => "goal-direct-enac-orig",
            goal_fixed_sarsa_orig => "goal-fixed-sarsa-orig",
            goal_qpamdp_mpdqn => "goal-qpamdp-mpdqn",
            platform_qpamdp1_orig => "platform-qpamdp1-orig",
            platform_qpamdp_inf_orig => "platform-qpamdp-inf-orig",
            platform_direct_enac_orig => "platform-direct-enac-orig",
            platform_fixed_sarsa_orig => "platform-fixed-sarsa-orig",
            platform_qpamdp_mpdqn => "platform-qpamdp-mpdqn",
            platform_qpamdp1_orig_2015 => "platform-qpamdp1-orig-2015",
            platform_qpamdp_inf_orig_2015 => "platform-qpamdp-inf-orig-2015",
            goal_pdqn => "goal-pdqn",
            goal_mpdqn => "goal-mpdqn",
            goal_spdqn => "goal-spdqn",
            goal_paddpg => "goal-paddpg",
            goal_paddpg_fixed => "goal-paddpg-fixed",
            platform_pdqn => "platform-pdqn",
            platform_mpdqn => "platform-mpdqn",
            platform_spdqn => "platform-spdqn",
            platform_paddpg => "platform-paddpg",
            platform_paddpg_fixed => "platform-paddpg-fixed",
        );
    };
    (@tests $check:ident; $($test:ident => $preset:literal),+ $(,)?) => {
        $(
            #[test]
            fn $test() {
                $check($preset);
            }
        )+

        #[test]
        fn every_listed_preset_has_a_test() {
            let mut listed = common::listed_presets();
            listed.sort();
            let mut tested = vec![$($preset.to_owned()),+];
            tested.sort();
            assert_eq!(listed, tested, "one test per preset");
        }
    };
}

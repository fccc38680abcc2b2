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

/// The short budget the per-preset tests give a deep preset (whose default, thousands of
/// episodes of network updates, is too long for a test): past the warm-up of its replay memory
/// (Platform: 500 steps, the others 128), so every run takes updates: hundreds on Goal and
/// Platform; on the later domains, whose 256 × 256 networks cost milliseconds an update, a few
/// dozen — a few episodes where they are long (Moving and Sliding about 140 random decisions,
/// Catch Point and Hard Move up to 25 and 30), 200 on Hard Goal (a random policy shoots at once).
/// `None` for the linear presets, which the tests run on their own budgets.
pub fn deep_budget(preset: &str) -> Option<u64> {
    let stem =
        ["-pdqn", "-mpdqn", "-spdqn", "-paddpg", "-paddpg-fixed"].iter().find_map(|kind| preset.strip_suffix(kind))?;
    match stem {
        "platform" => Some(300),
        "goal" => Some(120),
        "moving" | "sliding" => Some(2),
        "hard-goal" => Some(200),
        "catch-point" | "hard-move4" | "hard-move6" | "hard-move8" | "hard-move10" => Some(8),
        _ => None, // e.g. goal-qpamdp-mpdqn, Q-PAMDP as the MP-DQN repository runs it
    }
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
            moving_pdqn => "moving-pdqn",
            moving_mpdqn => "moving-mpdqn",
            moving_spdqn => "moving-spdqn",
            moving_paddpg => "moving-paddpg",
            sliding_pdqn => "sliding-pdqn",
            sliding_mpdqn => "sliding-mpdqn",
            sliding_spdqn => "sliding-spdqn",
            sliding_paddpg => "sliding-paddpg",
            hard_goal_pdqn => "hard-goal-pdqn",
            hard_goal_mpdqn => "hard-goal-mpdqn",
            hard_goal_spdqn => "hard-goal-spdqn",
            hard_goal_paddpg => "hard-goal-paddpg",
            catch_point_pdqn => "catch-point-pdqn",
            catch_point_mpdqn => "catch-point-mpdqn",
            catch_point_spdqn => "catch-point-spdqn",
            catch_point_paddpg => "catch-point-paddpg",
            hard_move4_pdqn => "hard-move4-pdqn",
            hard_move4_mpdqn => "hard-move4-mpdqn",
            hard_move4_spdqn => "hard-move4-spdqn",
            hard_move4_paddpg => "hard-move4-paddpg",
            hard_move6_pdqn => "hard-move6-pdqn",
            hard_move6_paddpg => "hard-move6-paddpg",
            hard_move8_pdqn => "hard-move8-pdqn",
            hard_move8_paddpg => "hard-move8-paddpg",
            hard_move10_pdqn => "hard-move10-pdqn",
            hard_move10_paddpg => "hard-move10-paddpg",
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

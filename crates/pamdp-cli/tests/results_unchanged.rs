//! What the software computes does not change: `pamdp train --preset P --seed 0` gives, for every
//! built-in preset, the `mean_return` recorded bit for bit in `fixtures/train-seed0.json` (the
//! values of the release that introduced the fixture), over the recorded number of episodes.
//!
//! A refactoring that changes any draw, any floating-point operation order or the schedule of any
//! preset changes these bits. A deliberate change of results regenerates the fixture and says why.

use std::process::Command;

use serde_json::Value;

/// The fixture: preset name → `{episodes, mean_return, mean_return_bits}`.
fn fixture() -> serde_json::Map<String, Value> {
    let text = include_str!("fixtures/train-seed0.json");
    match serde_json::from_str(text).expect("the fixture is JSON") {
        Value::Object(map) => map,
        other => panic!("the fixture is not an object: {other}"),
    }
}

/// Trains `preset` with seed 0 on the default budget and compares with the fixture.
fn check(preset: &str) {
    let expected = fixture().remove(preset).unwrap_or_else(|| panic!("{preset} is not in the fixture"));
    let out = Command::new(env!("CARGO_BIN_EXE_pamdp"))
        .args(["train", "--preset", preset, "--seed", "0"])
        .output()
        .expect("the pamdp binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{preset}: {}", String::from_utf8_lossy(&out.stderr));
    let summary: Value = serde_json::from_str(stdout.lines().last().unwrap_or_default()).expect("a JSON summary");
    let mean_return = summary["mean_return"].as_f64().expect("mean_return");
    let bits = u64::from_str_radix(expected["mean_return_bits"].as_str().expect("bits"), 16).expect("hex bits");
    assert_eq!(summary["episodes"], expected["episodes"], "{preset}: training episodes");
    assert_eq!(
        mean_return.to_bits(),
        bits,
        "{preset}: mean_return {mean_return} differs from the fixture's {}",
        f64::from_bits(bits)
    );
}

macro_rules! unchanged {
    ($($test:ident => $preset:literal),+ $(,)?) => {
        $(
            #[test]
            fn $test() {
                check($preset);
            }
        )+

        #[test]
        fn the_fixture_covers_every_preset() {
            let listed = Command::new(env!("CARGO_BIN_EXE_pamdp")).arg("presets").output().expect("pamdp presets");
            let mut presets: Vec<String> = String::from_utf8_lossy(&listed.stdout)
                .lines()
                .filter_map(|line| line.split_whitespace().next().map(str::to_owned))
                .collect();
            presets.sort();
            let mut tested = vec![$($preset.to_owned()),+];
            tested.sort();
            let mut recorded: Vec<String> = fixture().keys().cloned().collect();
            recorded.sort();
            assert_eq!(presets, tested, "every preset has a test");
            assert_eq!(presets, recorded, "every preset is in the fixture");
        }
    };
}

unchanged! {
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
}

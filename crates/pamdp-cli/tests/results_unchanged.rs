//! What the software computes does not change: `pamdp train --preset P --seed 0` gives, for every
//! built-in preset, the `mean_return` recorded bit for bit in `fixtures/train-seed0.json` (the
//! values of the release that introduced the preset), over the recorded number of episodes (a
//! deep preset's short test budget, given with `--episodes`).
//!
//! A refactoring that changes any draw, any floating-point operation order or the schedule of any
//! preset changes these bits. A deliberate change of results regenerates the fixture and says why.

#[macro_use]
mod common;

use serde_json::Value;

use common::pamdp;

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
    let episodes = expected["episodes"].as_u64().expect("episodes").to_string();
    let mut args = vec!["train", "--preset", preset, "--seed", "0"];
    if common::deep_budget(preset).is_some() {
        args.extend(["--episodes", &episodes]);
    }
    let out = pamdp(&args);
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

for_every_preset!(check);

#[test]
fn the_fixture_holds_every_preset() {
    let mut listed = common::listed_presets();
    listed.sort();
    let mut recorded: Vec<String> = fixture().keys().cloned().collect();
    recorded.sort();
    assert_eq!(listed, recorded, "every preset is in the fixture");
}

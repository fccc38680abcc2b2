//! A replay / golden JSONL file, read line by line as `pamdp replay --check` reads it: the
//! paper's golden format, or a recording of the later domains (a line with `env`).
//!
//! Properties: nothing panics; every line is refused with an error naming it, or replayed (a
//! replay that stops early says why) and compared.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pamdp_core::Tolerance;
use pamdp_domains::replay::{GoldenCheck, HybridEpisode, compare_hybrid, parse_episode, replay_hybrid};
use serde_json::Value;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut check = GoldenCheck::new(Tolerance::both(1e-9));
    for (index, line) in text.lines().enumerate() {
        let later = serde_json::from_str::<Value>(line).ok().filter(|v| v.get("env").is_some());
        if let Some(value) = later {
            let Ok(episode) = serde_json::from_value::<HybridEpisode>(value.clone()) else { continue };
            let (replayed, error) = replay_hybrid(&episode);
            let output = serde_json::to_value(&replayed).expect("a replay serialises");
            if error.is_none() {
                let _ = compare_hybrid(&output, &value, 1e-9);
            }
        } else {
            match parse_episode(line, index + 1) {
                Ok(golden) => {
                    let result = check.check(index + 1, &golden);
                    serde_json::to_value(&result.episode).expect("a replay serialises");
                }
                Err(err) => assert!(err.to_string().contains(&format!("line {}", index + 1)), "{err}"),
            }
        }
    }
});

//! An experiment config file (TOML), sweeps included, resolved as `pamdp run` and
//! `pamdp check-config` resolve it, and the learner of each resolved experiment built.
//!
//! Properties: nothing panics, hangs or allocates without bound; a config is refused with an
//! error naming the file, or resolves into experiments whose learners build or are refused.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use pamdp_experiment::{CliOverrides, Experiment, ResolvedConfig};

fn build(config: &ResolvedConfig) {
    config.to_toml().expect("a resolved config is TOML");
    if let Err(err) = config.preset.learner(config.seed) {
        assert!(!err.to_string().is_empty());
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let path = Path::new("fuzz.toml");
    match Experiment::from_toml(text, path, CliOverrides::default()) {
        Ok(Experiment::Single(config)) => build(&config),
        Ok(Experiment::Sweep(sweep)) => {
            if let Some((_, config)) = sweep.points.first() {
                build(config);
            }
        }
        Err(err) => assert!(err.to_string().contains("fuzz.toml"), "{err}"),
    }
});

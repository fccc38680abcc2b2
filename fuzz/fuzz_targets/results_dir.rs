//! A results directory as resume, `pamdp merge` and `pamdp plot` read it. The input is its files
//! separated by NUL bytes: `manifest.json`, `runs/run-000.csv`, `eval/run-000.csv`,
//! `checkpoints/run-000.json`, `summary.csv`, `eval_summary.csv` (a missing part is a missing
//! file).
//!
//! Properties: nothing panics, hangs or allocates without bound; every reader gives a typed
//! error or a valid result.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use pamdp_experiment::experiment::read_config;
use pamdp_experiment::figures::MethodCurves;
use pamdp_experiment::summary::{read_eval_summary, read_summary};
use pamdp_experiment::{checkpoint, merge, open_experiment};

const FILES: [&str; 6] = [
    "manifest.json",
    "runs/run-000.csv",
    "eval/run-000.csv",
    "checkpoints/run-000.json",
    "summary.csv",
    "eval_summary.csv",
];

fn write(dir: &Path, data: &[u8]) {
    for (name, bytes) in FILES.iter().zip(data.split(|&b| b == 0)) {
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().expect("a file in a directory")).expect("a temporary directory");
        std::fs::write(path, bytes).expect("a temporary file");
    }
}

fuzz_target!(|data: &[u8]| {
    let root = tempfile::tempdir().expect("a temporary directory");
    let dir = root.path().join("results");
    write(&dir, data);
    let _ = read_summary(&dir.join(FILES[4]));
    let _ = read_eval_summary(&dir.join(FILES[5]));
    let _ = MethodCurves::load(&dir);
    let Ok(config) = read_config(&dir) else { return };
    let _ = checkpoint::read(&dir.join(FILES[3]), 0);
    let _ = merge(&root.path().join("merged"), std::slice::from_ref(&dir), false);
    let _ = open_experiment(&config, &dir, false, false);
});

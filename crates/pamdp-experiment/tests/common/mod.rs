//! Helpers shared by the results-directory tests.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Every result file of `dir` in the subdirectories `subs` (those that exist) and its two
/// summaries — not the manifest, whose times differ — by relative path.
pub fn result_files(dir: &Path, subs: &[&str]) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    for sub in subs {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            files.insert(path.strip_prefix(dir).unwrap().to_path_buf(), std::fs::read(&path).unwrap());
        }
    }
    for file in ["summary.csv", "eval_summary.csv"] {
        files.insert(PathBuf::from(file), std::fs::read(dir.join(file)).unwrap());
    }
    files
}

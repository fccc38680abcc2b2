//! One writer per results directory: the process writing a directory holds an advisory lock on
//! the directory itself (`flock`), so a second `pamdp run` (or `merge`) on it is refused at once
//! with a clear message instead of computing the same runs. The operating system releases the
//! lock when the holder exits, however it exits, so a killed process leaves no stale lock; no
//! file is created.

use std::fs::{File, TryLockError};
use std::path::{Path, PathBuf};

use crate::error::ExperimentError;

/// The lock on a results directory, held until dropped.
#[derive(Debug)]
pub struct DirLock {
    /// The open directory the lock is on.
    _dir: File,
    /// The directory.
    path: PathBuf,
}

impl DirLock {
    /// Creates `dir` if needed and locks it; [`ExperimentError::Locked`] if another process (or
    /// another lock in this one) holds it.
    pub fn acquire(dir: &Path) -> Result<Self, ExperimentError> {
        std::fs::create_dir_all(dir).map_err(|e| ExperimentError::io(dir, e))?;
        let handle = File::open(dir).map_err(|e| ExperimentError::io(dir, e))?;
        match handle.try_lock() {
            Ok(()) => Ok(Self { _dir: handle, path: dir.to_path_buf() }),
            Err(TryLockError::WouldBlock) => Err(ExperimentError::Locked { path: dir.to_path_buf() }),
            Err(TryLockError::Error(e)) => Err(ExperimentError::io(dir, e)),
        }
    }

    /// The locked directory.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_a_directory_is_refused_until_the_first_is_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("results");
        let first = DirLock::acquire(&dir).unwrap();
        assert_eq!(first.path(), dir);
        let err = DirLock::acquire(&dir).unwrap_err();
        assert!(matches!(err, ExperimentError::Locked { .. }), "{err}");
        assert!(err.to_string().contains("another pamdp process"), "{err}");
        drop(first);
        DirLock::acquire(&dir).unwrap();
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "no lock file is left behind");
    }
}

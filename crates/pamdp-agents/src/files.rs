//! Writing result files so that a reader never sees half of one: a temporary file beside the
//! target, synced, then renamed over it.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file or directory that could not be read or written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {cause}")]
pub struct FileError {
    /// The file or directory.
    pub path: PathBuf,
    /// The operating system's error.
    pub cause: io::Error,
}

impl FileError {
    /// An error on `path`.
    pub fn new(path: impl Into<PathBuf>, cause: io::Error) -> Self {
        Self { path: path.into(), cause }
    }
}

/// Writes `path` atomically: `write` fills a buffered writer on `<path>.tmp`, which is synced and
/// renamed.
///
/// Creates the parent directory if needed. On any failure (including one of `write`'s) the
/// temporary file is removed and an existing `path` is left untouched.
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), FileError> {
    create_parent_dir(path)?;
    let tmp = tmp_path(path);
    let result = write_synced(&tmp, write).and_then(|()| fs::rename(&tmp, path).map_err(|e| FileError::new(path, e)));
    if result.is_err() {
        // Best-effort clean-up: the error being returned is the one that matters.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `<path>.tmp`, in the same directory as `path`: where [`write_atomically`] writes first.
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".tmp");
    PathBuf::from(name)
}

/// Creates the directory `path` lies in, if it has one and it does not exist.
fn create_parent_dir(path: &Path) -> Result<(), FileError> {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => {
            fs::create_dir_all(parent).map_err(|e| FileError::new(parent, e))
        }
        _ => Ok(()),
    }
}

/// Creates `tmp`, lets `write` fill it through a buffer, flushes and syncs it to disk.
fn write_synced(tmp: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), FileError> {
    let io_error = |e| FileError::new(tmp, e);
    let mut out = BufWriter::new(File::create(tmp).map_err(io_error)?);
    write(&mut out).map_err(io_error)?;
    let file = out.into_inner().map_err(|e| io_error(e.into_error()))?;
    file.sync_all().map_err(io_error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tmp_file_sits_beside_the_target() {
        assert_eq!(tmp_path(Path::new("out/runs/run-001.csv")), PathBuf::from("out/runs/run-001.csv.tmp"));
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub").join("file.txt");
        write_atomically(&path, |out| out.write_all(b"first")).unwrap();
        let err = write_atomically(&path, |out| {
            out.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("disk full"), "{err}");
        assert_eq!(fs::read(&path).unwrap(), b"first");
        assert!(!tmp_path(&path).exists());
    }
}

//! Reading and writing files: result files are written so that a reader never sees half of one
//! (a temporary file beside the target, synced, then renamed over it), and files from elsewhere
//! are read only up to a size limit, checked before anything is allocated.

use std::fs::{self, File};
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The most bytes a text file pamdp reads may have: an experiment config, a preset, a manifest,
/// one line of a replay file (64 MiB; the largest pamdp writes are a few kilobytes).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;
/// The most bytes an agent file or a checkpoint may have (1 GiB: the largest networks a deep
/// preset allows, written as JSON, stay below it).
pub const MAX_AGENT_BYTES: u64 = 1 << 30;
/// The most bytes a results table (`runs/`, `eval/`, the summaries) may have (4 GiB: about 50
/// million episodes).
pub const MAX_TABLE_BYTES: u64 = 4 << 30;

/// Reads the file `path` whole, refusing it (with [`io::ErrorKind::FileTooLarge`]) if it has more
/// than `limit` bytes: the size is checked before the buffer is allocated, and the read stops
/// at the limit for files whose size is not known in advance (pipes, devices).
pub fn read_limited(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let file = File::open(path)?;
    let size = file.metadata()?.len();
    let too_large = |size: &dyn std::fmt::Display| {
        io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!("has {size} bytes, more than the {limit} such a file may have"),
        )
    };
    if size > limit {
        return Err(too_large(&size));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0));
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(&format!("at least {}", limit + 1)));
    }
    Ok(bytes)
}

/// [`read_limited`] of a UTF-8 text file.
pub fn read_text_limited(path: &Path, limit: u64) -> io::Result<String> {
    String::from_utf8(read_limited(path, limit)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, format!("is not UTF-8 text: {e}")))
}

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
/// Creates the parent directory if needed. On any failure (including one of `write`'s, or a full
/// disk) the temporary file is removed, an existing `path` is left untouched, and the error
/// names `path`.
///
/// For tests of a full disk, the environment variable [`DISK_FULL_AFTER`] makes every write
/// fail as a full disk does once the process has written that many bytes through this function.
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), FileError> {
    create_parent_dir(path)?;
    let tmp = tmp_path(path);
    let result = write_synced(&tmp, write).and_then(|()| fs::rename(&tmp, path)).map_err(|e| FileError::new(path, e));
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
fn write_synced(tmp: &Path, write: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let mut out = BufWriter::new(Budgeted(File::create(tmp)?));
    write(&mut out)?;
    let Budgeted(file) = out.into_inner().map_err(io::IntoInnerError::into_error)?;
    file.sync_all()
}

/// The environment variable of the full-disk test hook: a number of bytes after which
/// [`write_atomically`] fails with [`io::ErrorKind::StorageFull`], as on a full disk. Unset (the
/// default), writes are not limited.
pub const DISK_FULL_AFTER: &str = "PAMDP_TEST_DISK_FULL_AFTER";

/// The bytes left before the simulated full disk ([`DISK_FULL_AFTER`]); `None` when unset.
fn disk_budget() -> Option<&'static AtomicU64> {
    static BUDGET: OnceLock<Option<AtomicU64>> = OnceLock::new();
    BUDGET.get_or_init(|| std::env::var(DISK_FULL_AFTER).ok()?.parse().ok().map(AtomicU64::new)).as_ref()
}

/// A file whose writes draw on the [`disk_budget`].
struct Budgeted(File);

impl Write for Budgeted {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if let Some(budget) = disk_budget() {
            let len = buf.len() as u64;
            budget
                .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |left| left.checked_sub(len))
                .map_err(|_| io::Error::new(io::ErrorKind::StorageFull, "No space left on device (simulated)"))?;
        }
        self.0.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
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

//! Strict CSV tables: the result files' common reader and writer helpers.
//!
//! Numbers are written with Rust's `{}` Display (shortest round-trip for `f64`), so a write → read
//! round trip is bit-exact. Reading is strict: a wrong header, a row with too few or too many
//! fields or without its line ending (a file cut off), or an unparsable field is a
//! [`CsvError::Format`] naming the file, the line and the column.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::files::{FileError, MAX_TABLE_BYTES, read_limited};

/// A CSV file that could not be read, or is malformed.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// The file could not be read.
    #[error(transparent)]
    File(#[from] FileError),
    /// A line is malformed (a bad field, a missing column, a row cut short).
    #[error("{path}: line {line}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// The 1-based line number (the header is line 1).
        line: u64,
        /// What is wrong.
        message: String,
    },
}

/// Writes a CSV header line.
pub fn write_header(out: &mut dyn Write, header: &[&str]) -> io::Result<()> {
    writeln!(out, "{}", header.join(","))
}

/// Writes an optional number: its Display, or nothing for `None`.
pub fn write_optional(out: &mut dyn Write, value: Option<f64>) -> io::Result<()> {
    match value {
        Some(value) => write!(out, "{value}"),
        None => Ok(()),
    }
}

/// The fields of one data row of a CSV file with `N` columns, with what error messages need.
pub struct Fields<'a, const N: usize> {
    /// The file.
    path: &'a Path,
    /// The 1-based line number.
    line: u64,
    /// The column names.
    header: &'a [&'a str; N],
    /// The row, with exactly `N` fields.
    record: &'a csv::StringRecord,
}

impl<const N: usize> Fields<'_, N> {
    /// A CSV error on this row.
    pub fn error(&self, message: String) -> CsvError {
        CsvError::Format { path: self.path.to_path_buf(), line: self.line, message }
    }

    /// The name of column `column`.
    pub fn name(&self, column: usize) -> &str {
        self.header[column]
    }

    fn value(&self, column: usize) -> &str {
        self.record.get(column).unwrap_or_default()
    }

    /// Column `column` parsed as a number of type `T`.
    pub fn number<T: FromStr>(&self, column: usize) -> Result<T, CsvError> {
        let value = self.value(column);
        value.parse().map_err(|_| {
            self.error(format!(
                "column `{}`: `{value}` is not a valid {}",
                self.header[column],
                std::any::type_name::<T>()
            ))
        })
    }

    /// Column `column` as an optional number: empty is `None`.
    pub fn optional_number(&self, column: usize) -> Result<Option<f64>, CsvError> {
        if self.value(column).is_empty() { Ok(None) } else { self.number(column).map(Some) }
    }

    /// Column `column` as a flag written `0` or `1`.
    pub fn flag(&self, column: usize) -> Result<bool, CsvError> {
        match self.value(column) {
            "0" => Ok(false),
            "1" => Ok(true),
            other => Err(self.error(format!("column `{}`: `{other}` is neither 0 nor 1", self.header[column]))),
        }
    }

    /// Column `column`, as written.
    pub fn text(&self, column: usize) -> &str {
        self.value(column)
    }
}

/// Reads the CSV file `path` (with the `csv` crate), checks its header is exactly `header` and
/// parses every data row with `parse_row`. Every line, the last included, must end with a line
/// ending, so a file cut off inside its last field is an error too.
pub fn read_table<const N: usize, T, E: From<CsvError>>(
    path: &Path,
    header: &[&str; N],
    parse_row: impl FnMut(&Fields<'_, N>) -> Result<T, E>,
) -> Result<Vec<T>, E> {
    let bytes = read_limited(path, MAX_TABLE_BYTES).map_err(|e| CsvError::File(FileError::new(path, e)))?;
    parse_table(&bytes, path, header, parse_row)
}

/// [`read_table`] of a file's contents `bytes`; `path` names it in errors.
pub fn parse_table<const N: usize, T, E: From<CsvError>>(
    bytes: &[u8],
    path: &Path,
    header: &[&str; N],
    mut parse_row: impl FnMut(&Fields<'_, N>) -> Result<T, E>,
) -> Result<Vec<T>, E> {
    let csv_error = |line, message: String| E::from(CsvError::Format { path: path.to_path_buf(), line, message });
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() as u64;
    if bytes.is_empty() {
        return Err(csv_error(1, "the file is empty (no header)".to_owned()));
    }
    let cut_off = !bytes.ends_with(b"\n");
    let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(bytes);
    let mut rows = Vec::with_capacity(usize::try_from(lines).unwrap_or(0));
    let mut record = csv::StringRecord::new();
    let mut line = 0;
    loop {
        let more = reader.read_record(&mut record).map_err(|e| {
            let at = e.position().map_or(line + 1, |p| p.line());
            csv_error(at, format!("not a valid CSV row: {e}"))
        })?;
        if !more {
            break;
        }
        line = record.position().map_or(line + 1, |p| p.line());
        let hint = if cut_off && line > lines { " (the file is cut off)" } else { "" };
        if line == 1 {
            if record.iter().ne(header.iter().copied()) {
                let found = record.iter().collect::<Vec<_>>().join(",");
                return Err(csv_error(1, format!("expected the header `{}`, found `{found}`{hint}", header.join(","))));
            }
            continue;
        }
        if record.len() != N {
            let message = format!("expected {N} fields ({}), found {}{hint}", header.join(","), record.len());
            return Err(csv_error(line, message));
        }
        if !hint.is_empty() {
            return Err(csv_error(line, "the row has no line ending (the file is cut off)".to_owned()));
        }
        rows.push(parse_row(&Fields { path, line, header, record: &record })?);
    }
    if line == 0 {
        return Err(csv_error(1, "the file is empty (no header)".to_owned()));
    }
    Ok(rows)
}

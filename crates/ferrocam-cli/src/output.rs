//! Output files: an output directory and atomic writes.
//!
//! Every file a command writes (CSV, SVG, PNG, JSON, HTML) goes through [`write_atomic`]:
//! it is written to a temporary file in the same directory and renamed into place only
//! when complete, so a failed run leaves neither a half-written file nor a temporary one.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// The directory a command writes into (`--out DIR`), created on demand.
#[derive(Debug, Clone)]
pub struct OutDir {
    dir: PathBuf,
}

impl OutDir {
    /// Creates `dir` and its parents if needed.
    ///
    /// # Errors
    /// If the directory cannot be created; the message names it.
    pub fn create(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
        })
    }

    /// The path of the file `name` in this directory.
    #[must_use]
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

/// Creates `path` atomically: `produce` is handed a temporary path in the same directory
/// (with the same extension, so encoders that choose the format by extension work) and
/// must write the whole file there; on success the temporary file is renamed to `path`, on
/// failure it is removed and `path` is left as it was.
///
/// # Errors
/// The error of `produce`, or of the rename, naming `path`.
pub fn write_atomic_via(path: &Path, produce: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let temp = temp_path(path);
    let result = produce(&temp).and_then(|()| {
        std::fs::rename(&temp, path)
            .with_context(|| format!("cannot move {} into place", temp.display()))
    });
    if result.is_err() {
        // Best effort: the temporary may not exist if `produce` failed before creating it.
        let _ = std::fs::remove_file(&temp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// Creates `path` atomically with the bytes `write` produces into a buffered writer.
///
/// # Errors
/// The error of `write` or of the file system, naming `path`.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<()> {
    write_atomic_via(path, |temp| {
        let mut out = BufWriter::new(File::create(temp)?);
        write(&mut out)?;
        let file = out
            .into_inner()
            .map_err(std::io::IntoInnerError::into_error)?;
        file.sync_all()?;
        Ok(())
    })
}

/// Writes a CSV file atomically: a header line, then one line per row of numbers
/// (shortest representation that reads back to the same `f64`).
///
/// # Errors
/// If a row's length differs from the header's, or the file cannot be written.
pub fn write_csv<R: AsRef<[f64]>>(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> Result<()> {
    write_atomic(path, |out| {
        writeln!(out, "{}", header.join(","))?;
        for (i, row) in rows.into_iter().enumerate() {
            let row = row.as_ref();
            anyhow::ensure!(
                row.len() == header.len(),
                "row {} has {} values for {} columns",
                i + 1,
                row.len(),
                header.len()
            );
            let line: Vec<String> = row.iter().map(f64::to_string).collect();
            writeln!(out, "{}", line.join(","))?;
        }
        Ok(())
    })
}

/// Writes `text` to stdout, returning an error instead of panicking when stdout is closed
/// (e.g. piped into `head`).
///
/// # Errors
/// If stdout cannot be written.
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .context("cannot write to stdout")
}

/// `dir/.name.tmp-PID.ext`: hidden, unique per process, same extension as `path`.
fn temp_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    path.with_file_name(format!(".{stem}.tmp-{}{ext}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("ferrocam-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_failed_write_leaves_nothing_behind() {
        let dir = scratch("fail");
        let path = dir.join("t.csv");
        let err = write_csv(
            &path,
            &["a", "b"],
            [[1.0, 2.0].as_slice(), [3.0].as_slice()],
        )
        .unwrap_err();
        assert!(format!("{err:#}").contains("row 2 has 1 values"));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let dir = scratch("keep");
        let path = dir.join("t.csv");
        write_csv(&path, &["a"], [[0.5]]).unwrap();
        assert!(write_atomic(&path, |_| anyhow::bail!("boom")).is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a\n0.5\n");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn csv_numbers_read_back_exactly() {
        let dir = scratch("exact");
        let path = dir.join("t.csv");
        let x = 0.1 + 0.2;
        write_csv(&path, &["x", "y"], [[x, -1e-300]]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let values: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(values, [x, -1e-300]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

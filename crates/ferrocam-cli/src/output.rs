//! Output files, written all-or-nothing.
//!
//! A command writes its files (CSV, SVG, PNG, JSON, HTML) through an [`OutDir`]: each file
//! is first written completely to a hidden temporary file in the output directory, and only
//! [`OutDir::commit`] renames them into place. A run that fails before committing — in a
//! computation, in rendering, on a full disk — leaves no file behind, neither a
//! half-written one nor a temporary one (dropping an uncommitted `OutDir` removes them).
//!
//! ```
//! # fn main() -> anyhow::Result<()> {
//! # let dir = std::env::temp_dir().join(format!("ferrocam-doc-out-{}", std::process::id()));
//! use ferrocam_cli::output::OutDir;
//! let out = OutDir::create(&dir)?;
//! out.write_csv("trace.csv", &["t_s", "theta_rad"], [[0.0, 0.0], [0.001, 0.02]])?;
//! assert!(!dir.join("trace.csv").exists()); // staged, not yet visible
//! out.commit()?;
//! assert!(dir.join("trace.csv").exists());
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok(())
//! # }
//! ```

use std::cell::RefCell;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// The directory a command writes into (`--out DIR`), with the files staged so far.
#[derive(Debug)]
pub struct OutDir {
    dir: PathBuf,
    /// (temporary, final) paths of the files written but not yet committed.
    staged: RefCell<Vec<(PathBuf, PathBuf)>>,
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
            staged: RefCell::new(Vec::new()),
        })
    }

    /// The directory.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The final path of the file `name` in this directory.
    #[must_use]
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Stages the file `name`: `produce` is handed a temporary path in the directory (with
    /// the same extension, for encoders that choose the format by it) and must write the
    /// whole file there. On failure the temporary file is removed.
    ///
    /// # Errors
    /// The error of `produce`, naming the file.
    pub fn write_via(&self, name: &str, produce: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
        let path = self.file(name);
        let temp = temp_path(&path);
        match produce(&temp) {
            Ok(()) => {
                self.staged.borrow_mut().push((temp, path));
                Ok(())
            }
            Err(err) => {
                // Best effort: `produce` may have failed before creating the file.
                let _ = std::fs::remove_file(&temp);
                Err(err.context(format!("cannot write {}", path.display())))
            }
        }
    }

    /// Stages the file `name` with the bytes `write` produces into a buffered writer.
    ///
    /// # Errors
    /// The error of `write` or of the file system, naming the file.
    pub fn write_with(
        &self,
        name: &str,
        write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
    ) -> Result<()> {
        self.write_via(name, |temp| {
            let mut out = BufWriter::new(File::create(temp)?);
            write(&mut out)?;
            let file = out
                .into_inner()
                .map_err(std::io::IntoInnerError::into_error)?;
            file.sync_all()?;
            Ok(())
        })
    }

    /// Stages a CSV file: a header line, then one line per row of numbers, each in the
    /// shortest form that reads back to the same `f64` (`1`, `0.25`, `1.8e-14`).
    ///
    /// # Errors
    /// If a row's length differs from the header's, or the file cannot be written.
    pub fn write_csv<R: AsRef<[f64]>>(
        &self,
        name: &str,
        header: &[&str],
        rows: impl IntoIterator<Item = R>,
    ) -> Result<()> {
        self.write_with(name, |out| {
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
                let line: Vec<String> = row.iter().map(|&v| csv_number(v)).collect();
                writeln!(out, "{}", line.join(","))?;
            }
            Ok(())
        })
    }

    /// Moves every staged file into place and returns their paths. Targets are checked
    /// first, so that a directory in the way fails the commit before any file moves.
    ///
    /// # Errors
    /// If a target is a directory or a rename fails; the message names the file.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let staged = self.staged.take();
        let result = (|| {
            for (_, path) in &staged {
                anyhow::ensure!(
                    !path.is_dir(),
                    "cannot write {}: a directory of that name is in the way",
                    path.display()
                );
            }
            for (temp, path) in &staged {
                std::fs::rename(temp, path)
                    .with_context(|| format!("cannot write {}", path.display()))?;
            }
            Ok(staged.iter().map(|(_, path)| path.clone()).collect())
        })();
        if result.is_err() {
            // Put them back, so that `drop` removes the temporaries left.
            *self.staged.borrow_mut() = staged;
        }
        result
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        for (temp, _) in self.staged.get_mut().drain(..) {
            // Best effort; a file already moved into place is no longer at `temp`.
            let _ = std::fs::remove_file(temp);
        }
    }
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

/// `v` in the shortest text that reads back to the same `f64`: whole numbers without a
/// fraction (`1`, flags and counts), others as Rust's `Debug` writes them, which unlike
/// `Display` switches to an exponent for tiny and huge values (`1.8e-14`).
fn csv_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v}")
    } else {
        format!("{v:?}")
    }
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
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn nothing_appears_without_commit() {
        let dir = scratch("drop");
        {
            let out = OutDir::create(&dir).unwrap();
            out.write_csv("a.csv", &["x"], [[1.0]]).unwrap();
            assert_eq!(names(&dir).len(), 1); // the temporary
        }
        assert!(names(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_file_leaves_nothing_and_commit_moves_the_rest() {
        let dir = scratch("fail");
        let out = OutDir::create(&dir).unwrap();
        out.write_csv("good.csv", &["a"], [[0.5]]).unwrap();
        let err = out
            .write_csv(
                "bad.csv",
                &["a", "b"],
                [[1.0, 2.0].as_slice(), [3.0].as_slice()],
            )
            .unwrap_err();
        assert!(
            format!("{err:#}").contains("bad.csv: row 2 has 1 values"),
            "{err:#}"
        );
        assert_eq!(out.commit().unwrap(), [dir.join("good.csv")]);
        assert_eq!(names(&dir), ["good.csv"]);
        assert_eq!(
            std::fs::read_to_string(dir.join("good.csv")).unwrap(),
            "a\n0.5\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_directory_in_the_way_fails_the_commit_before_any_move() {
        let dir = scratch("blocked");
        let out = OutDir::create(&dir).unwrap();
        std::fs::create_dir(dir.join("b.csv")).unwrap();
        out.write_csv("a.csv", &["x"], [[1.0]]).unwrap();
        out.write_csv("b.csv", &["x"], [[2.0]]).unwrap();
        let err = out.commit().unwrap_err();
        assert!(err.to_string().contains("b.csv"), "{err}");
        assert_eq!(names(&dir), ["b.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn csv_numbers_read_back_exactly() {
        let dir = scratch("exact");
        let out = OutDir::create(&dir).unwrap();
        let x = 0.1 + 0.2;
        out.write_csv("t.csv", &["x", "y", "z"], [[x, -1e-300, 2.0]])
            .unwrap();
        out.commit().unwrap();
        let text = std::fs::read_to_string(dir.join("t.csv")).unwrap();
        assert_eq!(text.lines().nth(1), Some("0.30000000000000004,-1e-300,2"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

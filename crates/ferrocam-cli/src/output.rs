//! Output files, written all-or-nothing.
//!
//! A command writes its files (CSV, SVG, PNG, JSON, HTML) through an [`OutDir`]: each file
//! is first written completely to a hidden temporary file in the output directory, and only
//! [`OutDir::commit`] renames them into place. A run that fails before committing — in a
//! computation, in rendering, on a full disk — leaves no file behind, neither a
//! half-written one nor a temporary one (dropping an uncommitted `OutDir` removes them).
//! An interrupted run (Ctrl-C, `kill`) removes them too, once [`remove_temporaries_on_signal`]
//! is installed, and two runs writing into the same directory take turns: an `OutDir`
//! holds an exclusive lock on its directory (where the platform has one) from
//! [`OutDir::create`] until it is dropped, so their files cannot mix.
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
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

/// The temporaries of this process that exist now (written or being written, not yet
/// renamed or removed): what an interrupt removes.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temporaries() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(PoisonError::into_inner)
}

fn forget_temporary(path: &Path) {
    temporaries().retain(|p| p != path);
}

/// Installs a handler for SIGINT, SIGTERM and SIGHUP (Ctrl-C on Windows) that removes the
/// temporaries of every [`OutDir`] of this process and exits with code 130 after one line
/// on stderr. The handler holds the registry while it removes them and exits, so no new
/// temporary appears behind it and a commit in progress completes first.
///
/// # Errors
/// If a handler is already installed or the platform refuses one.
pub fn remove_temporaries_on_signal() -> Result<()> {
    ctrlc::set_handler(|| {
        let pending = temporaries();
        for path in pending.iter() {
            let _ = std::fs::remove_file(path);
        }
        let removed = match pending.len() {
            0 => String::new(),
            1 => "; removed 1 unfinished output file".to_owned(),
            n => format!("; removed {n} unfinished output files"),
        };
        eprintln!("error: interrupted{removed}");
        std::process::exit(130);
    })
    .context("cannot install the interrupt handler")
}

/// How long [`OutDir::create`] waits for another run to release the directory.
const LOCK_WAIT: Duration = Duration::from_secs(30);

/// The directory a command writes into (`--out DIR`), with the files staged so far.
#[derive(Debug)]
pub struct OutDir {
    dir: PathBuf,
    /// (temporary, final) paths of the files written but not yet committed.
    staged: RefCell<Vec<(PathBuf, PathBuf)>>,
    /// The directory, opened and locked for as long as this exists (`None` where the
    /// platform cannot lock a directory).
    _lock: Option<File>,
}

impl OutDir {
    /// Creates `dir` and its parents if needed and locks it against other `ferrocam` runs,
    /// waiting up to 30 s for one that holds it.
    ///
    /// # Errors
    /// If the directory cannot be created, or another run still holds it after 30 s; the
    /// message names it.
    pub fn create(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create output directory {}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staged: RefCell::new(Vec::new()),
            _lock: lock_directory(dir)?,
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
        temporaries().push(temp.clone());
        match produce(&temp) {
            Ok(()) => {
                self.staged.borrow_mut().push((temp, path));
                Ok(())
            }
            Err(err) => {
                // Best effort: `produce` may have failed before creating the file.
                let _ = std::fs::remove_file(&temp);
                forget_temporary(&temp);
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
            // An interrupt waits for the renames: all files appear, or none.
            let mut pending = temporaries();
            for (temp, path) in &staged {
                std::fs::rename(temp, path)
                    .with_context(|| format!("cannot write {}", path.display()))?;
                pending.retain(|p| p != temp);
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
            let _ = std::fs::remove_file(&temp);
            forget_temporary(&temp);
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

/// `v` for a human table: `decimals` decimals, or an exponent with three where fixed
/// notation would spell out more than seven digits before the point (`1.235e18`), padded
/// to `width`.
#[must_use]
pub fn table_number(v: f64, decimals: usize, width: usize) -> String {
    if v.is_finite() && v.abs() >= 1e7 {
        format!("{v:>width$.3e}")
    } else {
        format!("{v:>width$.decimals$}")
    }
}

/// Locks `dir` for this run, waiting up to [`LOCK_WAIT`] for another run that holds it.
#[cfg(unix)]
fn lock_directory(dir: &Path) -> Result<Option<File>> {
    let name = dir.display();
    let handle = File::open(dir).with_context(|| format!("cannot open output directory {name}"))?;
    let start = Instant::now();
    loop {
        match handle.try_lock() {
            Ok(()) => return Ok(Some(handle)),
            Err(std::fs::TryLockError::WouldBlock) if start.elapsed() < LOCK_WAIT => {
                std::thread::sleep(Duration::from_millis(50));
            }
            Err(std::fs::TryLockError::WouldBlock) => anyhow::bail!(
                "output directory {name} is still being written by another ferrocam run after {} s; wait for it or choose another --out",
                LOCK_WAIT.as_secs()
            ),
            // A file system without locks (some network mounts): write unlocked.
            Err(std::fs::TryLockError::Error(_)) => return Ok(None),
        }
    }
}

/// Directories cannot be opened as files here: no lock.
#[cfg(not(unix))]
fn lock_directory(_dir: &Path) -> Result<Option<File>> {
    Ok(None)
}

/// `v` as a CSV field: whole numbers without a fraction (`1`, flags and counts), others
/// rounded to 15 significant digits — the most a decimal keeps through an `f64` — and then
/// written in the shortest form that reads back to that, so that a time of 9 × 0.25 ms is
/// `0.00225`, not the `0.0022500000000000003` its binary product spells out, and tiny or
/// huge values take an exponent (`1.8e-14`, `1e300`). The rounding moves a value by at most
/// 5·10⁻¹⁶ of itself.
pub fn csv_number(v: f64) -> String {
    if !v.is_finite() || (v.fract() == 0.0 && v.abs() < 1e15) {
        return format!("{v}");
    }
    let rounded: f64 = format!("{v:.14e}").parse().unwrap_or(v);
    format!("{rounded:?}")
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
    fn a_second_run_waits_for_the_directory() {
        let dir = scratch("lock");
        let first = OutDir::create(&dir).unwrap();
        first.write_csv("a.csv", &["x"], [[1.0]]).unwrap();
        let waiting = {
            let dir = dir.clone();
            std::thread::spawn(move || {
                let start = Instant::now();
                let second = OutDir::create(&dir).unwrap();
                second.write_csv("a.csv", &["x"], [[2.0]]).unwrap();
                second.commit().unwrap();
                start.elapsed()
            })
        };
        std::thread::sleep(Duration::from_millis(300));
        first.commit().unwrap();
        let waited = waiting.join().unwrap();
        assert!(waited >= Duration::from_millis(250), "{waited:?}");
        // The second run's file replaced the first's, whole.
        assert_eq!(
            std::fs::read_to_string(dir.join("a.csv")).unwrap(),
            "x\n2\n"
        );
        assert_eq!(names(&dir), ["a.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn table_numbers_switch_to_an_exponent_when_huge() {
        assert_eq!(table_number(13.3981, 3, 8), "  13.398");
        assert_eq!(table_number(1.2345e18, 3, 10), "  1.234e18");
        assert_eq!(table_number(-9_999_999.0, 1, 0), "-9999999.0");
        assert_eq!(table_number(-1.5e7, 1, 0), "-1.500e7");
    }

    #[test]
    fn csv_numbers_carry_no_binary_noise() {
        let dir = scratch("exact");
        let out = OutDir::create(&dir).unwrap();
        let (x, t) = (0.1 + 0.2, 9.0 * 0.25e-3);
        out.write_csv(
            "t.csv",
            &["x", "t", "y", "z", "w"],
            [[x, t, -1e-300, 2.0, 1.0 / 3.0]],
        )
        .unwrap();
        out.commit().unwrap();
        let text = std::fs::read_to_string(dir.join("t.csv")).unwrap();
        // Binary noise in the 16th digit is gone; 15 digits are kept.
        assert_eq!(
            text.lines().nth(1),
            Some("0.3,0.00225,-1e-300,2,0.333333333333333")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

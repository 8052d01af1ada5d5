//! Input files as people have them: opened only if they are regular files of a bounded
//! size (a FIFO or a device given as a config would block or never end), text with or
//! without a UTF-8 byte-order mark and with LF or CRLF line ends, CSV headers checked for
//! duplicate columns.
//!
//! ```
//! # fn main() -> anyhow::Result<()> {
//! let path = std::env::temp_dir().join(format!("ferrocam-doc-input-{}.csv", std::process::id()));
//! std::fs::write(&path, "\u{feff}t_s,theta_rad\r\n0,0\r\n")?;
//! let text = ferrocam_cli::input::read_text(&path, "trace", 1 << 20)?;
//! assert_eq!(text, "t_s,theta_rad\r\n0,0\r\n"); // the byte-order mark is gone
//! # std::fs::remove_file(&path)?;
//! # Ok(())
//! # }
//! ```

use std::fs::File;
use std::io::Read;
use std::path::Path;

use anyhow::{Context, Result, bail};

/// The largest config file read \[bytes\].
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;
/// The largest CSV file read (load tables, traces) \[bytes\]: 512 MiB, some 10⁷ rows.
pub const MAX_CSV_BYTES: u64 = 512 << 20;

/// Opens `path` for reading if it is a regular file of at most `max_bytes`; `what` names
/// it in messages ("config file", "load table").
///
/// # Errors
/// If the file cannot be opened, is not a regular file (a directory, FIFO or device), or
/// is larger than `max_bytes`.
pub fn open(path: &Path, what: &str, max_bytes: u64) -> Result<File> {
    let name = path.display();
    // Looked at before opening: opening a FIFO blocks until someone writes to it.
    let meta = std::fs::metadata(path).with_context(|| format!("cannot read {what} {name}"))?;
    if !meta.is_file() {
        bail!(
            "cannot read {what} {name}: not a regular file (a directory, pipe or device); give a file"
        );
    }
    if meta.len() > max_bytes {
        bail!(
            "cannot read {what} {name}: it has {} bytes, more than the {max_bytes} a {what} may have",
            meta.len()
        );
    }
    File::open(path).with_context(|| format!("cannot read {what} {name}"))
}

/// The text of `path` ([`open`]'s checks), without a leading UTF-8 byte-order mark.
///
/// # Errors
/// As [`open`], or if the file is not UTF-8.
pub fn read_text(path: &Path, what: &str, max_bytes: u64) -> Result<String> {
    let mut text = String::new();
    open(path, what, max_bytes)?
        .take(max_bytes + 1)
        .read_to_string(&mut text)
        .with_context(|| format!("cannot read {what} {}", path.display()))?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// A CSV reader over `path` ([`open`]'s checks): fields trimmed, `#` lines as comments when
/// `comments`, any line end (LF, CRLF, CR), a byte-order mark ignored.
///
/// # Errors
/// As [`open`].
pub fn csv_reader(
    path: &Path,
    what: &str,
    comments: bool,
) -> Result<csv::Reader<std::io::BufReader<File>>> {
    let file = open(path, what, MAX_CSV_BYTES)?;
    Ok(csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(comments.then_some(b'#'))
        .from_reader(std::io::BufReader::new(file)))
}

/// The header of `reader`, refusing an empty one and duplicate column names
/// (`name:1: duplicate column ...`); a byte-order mark before the first name is dropped.
///
/// # Errors
/// If the header cannot be read, is empty, or names a column twice.
pub fn csv_header<R: Read>(reader: &mut csv::Reader<R>, name: &str) -> Result<Vec<String>> {
    let header = reader
        .headers()
        .with_context(|| format!("{name}: cannot read the header row"))?;
    let columns: Vec<String> = header
        .iter()
        .enumerate()
        .map(|(i, h)| {
            if i == 0 {
                h.trim_start_matches('\u{feff}').to_owned()
            } else {
                h.to_owned()
            }
        })
        .collect();
    if columns.iter().all(String::is_empty) {
        bail!("{name}:1: the header row is empty (it must name the columns)");
    }
    for (i, column) in columns.iter().enumerate() {
        if columns[..i].contains(column) {
            bail!(
                "{name}:1: duplicate column `{column}` (columns {} and {}); each column must be named once",
                columns[..i].iter().position(|c| c == column).unwrap_or(0) + 1,
                i + 1
            );
        }
    }
    Ok(columns)
}

//! Named numeric columns of a recorded trace (CSV with a header row), with a time column
//! checked for a uniform step. Every error names the file and, where a line is to blame,
//! the line (the header is line 1).
//!
//! ```no_run
//! # fn main() -> anyhow::Result<()> {
//! use ferrocam_cli::columns::{Column, read_columns};
//! let trace = read_columns(
//!     "trace.csv".as_ref(),
//!     Some(Column::new("t", "--time-column")),
//!     &[Column::new("u", "--input-column"), Column::new("y", "--output-column")],
//! )?;
//! let (u, y) = (&trace.values[0], &trace.values[1]);
//! println!("{} samples every {} s", u.len(), trace.sample_time.unwrap_or(0.0));
//! # let _ = y;
//! # Ok(())
//! # }
//! ```

use std::path::Path;

use anyhow::{Context, Result, bail};

/// Largest deviation of one time step from the trace's mean step, relative to it.
pub const STEP_TOLERANCE: f64 = 0.01;

/// A column to read: its name in the header and the flag that chose it (for messages).
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// The header name.
    pub name: &'a str,
    /// The command-line flag that names it, e.g. `--input-column`.
    pub flag: &'a str,
}

impl<'a> Column<'a> {
    /// The column `name`, chosen by `flag`.
    #[must_use]
    pub const fn new(name: &'a str, flag: &'a str) -> Self {
        Self { name, flag }
    }
}

/// The columns read.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The time column, if one was asked for \[s\].
    pub time: Vec<f64>,
    /// The mean time step (t_last − t_first)/(N − 1) \[s\], if there is a time column and
    /// at least two rows.
    pub sample_time: Option<f64>,
    /// The other columns, in the order asked for.
    pub values: Vec<Vec<f64>>,
}

/// Reads `time` (if given) and `columns` from the CSV file `path`: every value a finite
/// number; time strictly increasing in a uniform step (each step within
/// [`STEP_TOLERANCE`] of the mean step).
///
/// # Errors
/// An unreadable file, a missing column (listing the header), a value that is not a
/// finite number, a time that does not increase or a step off the mean; `path:line:`
/// first.
pub fn read_columns(
    path: &Path,
    time: Option<Column<'_>>,
    columns: &[Column<'_>],
) -> Result<Columns> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .with_context(|| format!("cannot read trace {name}"))?;
    let header = reader
        .headers()
        .with_context(|| format!("{name}: cannot read the header row"))?
        .clone();
    let index = |c: &Column<'_>| -> Result<usize> {
        header.iter().position(|h| h == c.name).with_context(|| {
            format!(
                "{name}:1: no column `{}` ({}); the header has: {}",
                c.name,
                c.flag,
                header.iter().collect::<Vec<_>>().join(", ")
            )
        })
    };
    let time_index = time.as_ref().map(index).transpose()?;
    let indices: Vec<usize> = columns.iter().map(index).collect::<Result<_>>()?;
    let mut out = Columns {
        time: Vec::new(),
        sample_time: None,
        values: vec![Vec::new(); columns.len()],
    };
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, csv::Position::line);
            anyhow::anyhow!("{name}:{line}: malformed row ({err})")
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        let value = |i: usize| -> Result<f64> {
            let text = record.get(i).unwrap_or("");
            let v: f64 = text.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{name}:{line}: column `{}` is not a number: `{text}`",
                    &header[i]
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{name}:{line}: column `{}` is {v} (every value must be finite)",
                    &header[i]
                );
            }
            Ok(v)
        };
        if let Some(ti) = time_index {
            let t = value(ti)?;
            if let Some(&previous) = out.time.last()
                && t <= previous
            {
                bail!(
                    "{name}:{line}: time {t} s is not after the previous row's {previous} s (time must increase)"
                );
            }
            out.time.push(t);
        }
        for (column, &i) in out.values.iter_mut().zip(&indices) {
            column.push(value(i)?);
        }
        lines.push(line);
    }
    if lines.is_empty() {
        bail!("{name}: the trace has a header but no rows");
    }
    if out.time.len() >= 2 {
        let n = out.time.len();
        let mean = (out.time[n - 1] - out.time[0]) / (n - 1) as f64;
        for (k, w) in out.time.windows(2).enumerate() {
            let step = w[1] - w[0];
            if (step - mean).abs() > STEP_TOLERANCE * mean {
                bail!(
                    "{name}:{}: time step {step} s from the previous row, but the trace's mean step is {mean} s: the time column must be uniform (within 1 %)",
                    lines[k + 1]
                );
            }
        }
        out.sample_time = Some(mean);
    }
    Ok(out)
}

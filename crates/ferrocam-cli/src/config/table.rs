//! Reading a load table (`[load] kind = "table"`) from CSV.
//!
//! Header `theta_deg,inertia_kgm2` and optionally `load_torque_nm`, in any order; lines
//! starting with `#` are comments. θ is the motor angle from position A [°], J_l the load
//! inertia reflected to the motor [kg·m²], T_l the holding torque [N·m]. Every error names
//! the file and the line.

use std::path::Path;

use anyhow::{Result, anyhow, bail};
use ferrocam::load::{LoadError, TableLoad, TablePoint, TableRowProblem};

const THETA: &str = "theta_deg";
const INERTIA: &str = "inertia_kgm2";
const TORQUE: &str = "load_torque_nm";

/// The most rows a load table may have: 10⁶, a row every 0.0002° over a half turn.
const MAX_ROWS: usize = 1_000_000;

/// One parsed row with the file line it came from.
struct Row {
    line: u64,
    theta_deg: f64,
    point: TablePoint,
}

/// Reads the CSV at `path` into a spline-interpolated [`TableLoad`].
///
/// # Errors
/// An unreadable file, a missing or unknown column, a value that is not a number, or a
/// table the library rejects (unsorted, duplicate θ, fewer than 4 rows, NaN, J_l ≤ 0);
/// each message starts with `path:line:` where a line is to blame.
pub fn read(path: &Path) -> Result<TableLoad> {
    let name = path.display();
    let mut reader = crate::input::csv_reader(path, "load table", true)?;
    let header = crate::input::csv_header(&mut reader, &name.to_string())?;
    let column = |wanted: &str| header.iter().position(|h| h == wanted);
    if let Some(unknown) = header
        .iter()
        .find(|h| ![THETA, INERTIA, TORQUE].contains(&h.as_str()))
    {
        bail!(
            "{name}:1: unknown column `{unknown}` (expected {THETA}, {INERTIA} and optionally {TORQUE})"
        );
    }
    let missing =
        |c| anyhow!("{name}:1: missing column `{c}` (the header must name {THETA} and {INERTIA})");
    let theta_col = column(THETA).ok_or_else(|| missing(THETA))?;
    let inertia_col = column(INERTIA).ok_or_else(|| missing(INERTIA))?;
    let torque_col = column(TORQUE);

    let mut rows = Vec::new();
    for record in reader.records() {
        anyhow::ensure!(
            rows.len() < MAX_ROWS,
            "{name}: more than the {MAX_ROWS} rows a load table may have (the spline needs no more; thin the table)"
        );
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, csv::Position::line);
            anyhow!("{name}:{line}: {}", csv_problem(&err))
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        let value = |col: usize, label: &str| -> Result<f64> {
            let text = record.get(col).unwrap_or("");
            text.parse()
                .map_err(|_| anyhow!("{name}:{line}: {label} `{text}` is not a number"))
        };
        let theta_deg = value(theta_col, THETA)?;
        let point = TablePoint {
            theta: theta_deg.to_radians(),
            inertia: value(inertia_col, INERTIA)?,
            torque: torque_col.map(|c| value(c, TORQUE)).transpose()?,
        };
        rows.push(Row {
            line,
            theta_deg,
            point,
        });
    }
    let points: Vec<TablePoint> = rows.iter().map(|r| r.point).collect();
    TableLoad::new(&points).map_err(|err| match err {
        LoadError::TableRow { row, reason } => {
            let this = &rows[row - 1];
            let previous = row.checked_sub(2).map_or(f64::NAN, |i| rows[i].theta_deg);
            anyhow!(
                "{name}:{}: {}",
                this.line,
                row_problem(reason, this.theta_deg, previous)
            )
        }
        other => anyhow!("{name}: {other}"),
    })
}

/// A CSV reader error without the crate's own position prefix.
fn csv_problem(err: &csv::Error) -> String {
    match err.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("expected {expected_len} fields like the header, found {len}"),
        _ => err.to_string(),
    }
}

/// The library's row problem in the file's units and column names.
fn row_problem(reason: TableRowProblem, theta_deg: f64, previous_deg: f64) -> String {
    match reason {
        TableRowProblem::Unsorted { .. } => format!(
            "{THETA} {theta_deg} is below the previous row's {previous_deg} (rows must be sorted by increasing theta)"
        ),
        TableRowProblem::Duplicate { .. } => {
            format!("duplicate {THETA} {theta_deg} (the previous row has the same angle)")
        }
        TableRowProblem::NotFinite { column, value } => {
            let column = match column {
                "theta" => THETA,
                "inertia" => INERTIA,
                _ => TORQUE,
            };
            format!("{column} must be finite, got {value}")
        }
        TableRowProblem::NegativeInertia { value } => {
            format!("{INERTIA} must be >= 0 kg·m², got {value}")
        }
    }
}

//! Command-line arguments every computing command shares; flatten them into a command's
//! `Args` with `#[command(flatten)]`.

use std::path::PathBuf;

/// `[CONFIG] [--out DIR] [--json]`.
#[derive(Debug, Clone, clap::Args)]
pub struct CommonArgs {
    /// TOML configuration (every key: docs/configuration.md); without it, the built-in reference
    /// mechanism.
    pub config: Option<PathBuf>,
    /// Directory for the output files (CSV, SVG, PNG), created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    pub out: PathBuf,
    /// Print one JSON object with the results instead of the table.
    #[arg(long)]
    pub json: bool,
}

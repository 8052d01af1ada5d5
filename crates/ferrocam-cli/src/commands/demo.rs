//! `ferrocam demo`: the main job on the built-in reference pick-and-place mechanism — the
//! on-line optimization experiment of Vanbecelaere et al. (2022) (§4, Table 1; §5.2), with the simulator's
//! noise preset, at 80 Hz. The same code path as `ferrocam online` without arguments.

use std::path::PathBuf;

use ferrocam_cli::config::Config;

use super::online;

/// Arguments of `ferrocam demo`: where the report goes and the output form (the
/// mechanism and the run are fixed).
#[derive(clap::Args)]
pub struct Args {
    /// Directory for `report.html`, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    pub out: PathBuf,
    /// Print one JSON object with the results instead of the tables (the fields of
    /// `ferrocam online --json`).
    #[arg(long)]
    pub json: bool,
}

/// Runs the on-line experiment on the reference mechanism, prints the tables (or the
/// JSON) and writes `report.html` into `--out`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let job = online::Job::new(&Config::reference(), true, None, None, None)?;
    online::execute(&job, &args.out, args.json)
}

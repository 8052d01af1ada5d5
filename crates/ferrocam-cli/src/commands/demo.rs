//! `ferrocam demo`: the main job on the built-in reference pick-and-place mechanism — the
//! on-line optimization experiment of the paper (§4, Table 1; §5.2), with the simulator's
//! noise preset, at 80 Hz. The same code path as `ferrocam online` without arguments.

use std::path::Path;

use ferrocam_cli::config::Config;

use super::online;

/// `ferrocam demo` takes no arguments.
#[derive(clap::Args)]
pub struct Args {}

/// Runs the on-line experiment on the reference mechanism, prints the tables and writes
/// `ferrocam-out/report.html`.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    let job = online::Job::new(&Config::reference(), true, None, None, None)?;
    online::execute(&job, Path::new("ferrocam-out"), false)
}

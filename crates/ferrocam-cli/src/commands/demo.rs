//! `ferrocam demo`: the main job on the built-in reference mechanism. For now, the
//! off-line optimization of both movements (the same code path as `ferrocam optimize`).

use ferrocam_cli::config::Config;

use super::optimize;

/// `ferrocam demo` takes no arguments.
#[derive(clap::Args)]
pub struct Args {}

/// Optimizes the reference mechanism's cheb7 profiles and prints the table.
pub fn run(_args: &Args) -> anyhow::Result<()> {
    let job = optimize::Job::new(&Config::reference(), None, None)?;
    let results = optimize::solve(&job)?;
    print!("{}", optimize::table(&job, &results));
    println!("Write cam tables and plots with: ferrocam optimize --out DIR");
    Ok(())
}

//! `ferrocam check [CONFIG]`: validates a configuration and prints what it describes.

use std::path::PathBuf;

use ferrocam::freq;
use ferrocam_cli::config::Config;

/// Positions at which the load is scanned for its inertia range.
const INERTIA_SCAN: usize = 1000;

/// Arguments of `ferrocam check`.
#[derive(clap::Args)]
pub struct Args {
    /// TOML configuration; without it, the built-in reference mechanism.
    pub config: Option<PathBuf>,
}

/// Loads and validates the config, then prints the axis, the cycle and the load inertia
/// range over the stroke.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let (axis, cycle) = (machine.axis, machine.cycle);
    let (j_min, j_max) = freq::inertia_range(&*machine.load, cycle.stroke, INERTIA_SCAN);
    ferrocam_cli::output::print(&format!(
        "{}: valid\n  cycle: stroke {:.2}°, t_ab {} s, t_b {} s, t_ba {} s, t_a {} s (period {} s)\n  \
         axis: J_r {} kg·m², peak {} N·m, t_s {} s, k {} N·m/rad, b {} N·m·s/rad\n  \
         load inertia J_l over the stroke: {j_min:.6} .. {j_max:.6} kg·m²\n",
        config.name(),
        cycle.stroke.to_degrees(),
        cycle.t_ab,
        cycle.t_b,
        cycle.t_ba,
        cycle.t_a,
        cycle.period(),
        axis.rotor_inertia,
        axis.peak_torque,
        axis.sample_time,
        axis.stiffness,
        axis.damping
    ))
}

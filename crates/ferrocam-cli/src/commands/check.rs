//! `ferrocam check [CONFIG]`: validates a configuration and prints what it describes.

use std::path::PathBuf;

use anyhow::Context as _;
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

/// Loads and validates the config, including the stability of the controller on the
/// axis along the whole stroke and a `[robot]` section if there is one, then prints the
/// axis, the cycle, the gains, the load inertia range over the stroke and the robot.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let (axis, cycle) = (machine.axis, machine.cycle);
    let gains = config.simulation_config(&machine, false, false)?.gains;
    freq::check_stable_along(&axis, &*machine.load, cycle.stroke, gains)
        .with_context(|| format!("{}: [controller] on [axis] and [load]", config.name()))?;
    let (j_min, j_max) = ferrocam::load::inertia_range(&*machine.load, cycle.stroke, INERTIA_SCAN);
    let robot = config.delta_robot()?;
    let robot_line = config.robot.as_ref().map_or_else(String::new, |_| {
        let p = robot.parameters();
        format!(
            "  robot: delta, r0 {} m, r1 {} m, r2 {} m, r3 {} m, β {}°, gear {}, payload {} kg\n",
            p.r0,
            p.r1,
            p.r2,
            p.r3,
            p.beta.to_degrees(),
            p.gear,
            p.payload_mass
        )
    });
    ferrocam_cli::output::print(&format!(
        "{}: valid\n  cycle: stroke {:.2}°, t_ab {} s, t_b {} s, t_ba {} s, t_a {} s (period {} s)\n  \
         axis: J_r {} kg·m², peak {} N·m, t_s {} s, k {} N·m/rad, b {} N·m·s/rad\n  \
         controller: K_pp {} 1/s, K_ps {} N·m·s/rad, K_is {} 1/s — stable along the stroke, \
         continuous and sampled at t_s\n  \
         load inertia J_l over the stroke: {j_min:.6} .. {j_max:.6} kg·m²\n{robot_line}",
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
        axis.damping,
        gains.position_gain,
        gains.speed_gain,
        gains.integral_gain
    ))
}

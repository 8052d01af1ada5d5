//! `ferrocam check [CONFIG]`: validates a configuration and prints what it describes.

use std::path::PathBuf;

use anyhow::Context as _;
use ferrocam::error::{Approx, Readable};
use ferrocam::freq;
use ferrocam_cli::config::Config;

use super::{online, optimize, simulate};

/// Positions at which the load is scanned for its inertia range.
const INERTIA_SCAN: usize = 1000;

/// Arguments of `ferrocam check`.
#[derive(clap::Args)]
pub struct Args {
    /// TOML configuration; without it, the built-in reference mechanism.
    pub config: Option<PathBuf>,
}

/// Loads and validates the config for every command — the mechanism, the controller's
/// stability on the axis along the whole stroke, `[optimize]` as `optimize` uses it, the
/// simulation of `[simulation]` as `simulate` runs it, the on-line loop of `[online]` with
/// `[estimation]` and `[estimator]` as `online` runs it (and the run sizes of both) — then
/// prints the axis, the cycle, the gains, the load inertia range over the stroke and a
/// `[robot]` section if there is one.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let (axis, cycle) = (machine.axis, machine.cycle);
    let gains = config.simulation_config(&machine, false, false)?.gains;
    freq::check_stable_along(&axis, &*machine.load, cycle.stroke, gains)
        .with_context(|| format!("{}: [controller] on [axis] and [load]", config.name()))?;
    optimize::Job::new(&config, None, None)?;
    simulate::Job::new(&config, None, simulate::ProfileChoice::Cheb5, false, false)?;
    online::Job::new(&config, false, None, None, None)?;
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
    let r = |v: f64| Readable(v).to_string();
    ferrocam_cli::output::print(&format!(
        "{}: valid for optimize, simulate, online, estimate and bode\n  cycle: stroke {:.2}°, t_ab {} s, t_b {} s, t_ba {} s, t_a {} s (period {} s)\n  \
         axis: J_r {} kg·m², peak {} N·m, t_s {} s, k {} N·m/rad, b {} N·m·s/rad\n  \
         controller: K_pp {} 1/s, K_ps {} N·m·s/rad, K_is {} 1/s — stable along the stroke, \
         continuous and sampled at t_s\n  \
         load inertia J_l over the stroke: {} .. {} kg·m²\n{robot_line}",
        config.name(),
        cycle.stroke.to_degrees(),
        r(cycle.t_ab),
        r(cycle.t_b),
        r(cycle.t_ba),
        r(cycle.t_a),
        r(cycle.period()),
        r(axis.rotor_inertia),
        r(axis.peak_torque),
        r(axis.sample_time),
        r(axis.stiffness),
        r(axis.damping),
        r(gains.position_gain),
        r(gains.speed_gain),
        r(gains.integral_gain),
        Approx(j_min),
        Approx(j_max),
    ))
}

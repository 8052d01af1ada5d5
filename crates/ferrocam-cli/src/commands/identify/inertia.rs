//! `ferrocam identify pendulum` and `ferrocam identify oscillation`: inertia from the swing
//! of a pendulum (eq. 2.20–2.23 of Bäckström (2014)) and from the torque of a sinusoidal
//! oscillation (eq. 2.24–2.27).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use ferrocam::identify::inertia::{
    OscillationTest, PendulumTest, STANDARD_GRAVITY, oscillation_inertia, pendulum_inertia,
};
use ferrocam_cli::columns::{Column, read_columns};
use ferrocam_cli::output::print;
use serde::Serialize;

/// Arguments of `ferrocam identify pendulum`.
#[derive(clap::Args)]
pub struct PendulumArgs {
    /// Total time T of the counted swings [s].
    #[arg(long, value_name = "T")]
    pub total_time: f64,
    /// Number N of full oscillations in T.
    #[arg(long, value_name = "N")]
    pub count: f64,
    /// Mass m of the body [kg].
    #[arg(long, value_name = "M")]
    pub mass: f64,
    /// Distance l of the centre of mass from the pivot [m].
    #[arg(long, value_name = "L")]
    pub com: f64,
    /// Gravity g [m/s²].
    #[arg(long, default_value_t = STANDARD_GRAVITY)]
    pub gravity: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct PendulumJson {
    omega: f64,
    inertia_pivot: f64,
    inertia_centre: f64,
}

/// Prints ω_e and the inertias about the pivot and the centre of mass.
pub fn run_pendulum(args: &PendulumArgs) -> Result<()> {
    let r = pendulum_inertia(&PendulumTest {
        total_time: args.total_time,
        oscillations: args.count,
        mass: args.mass,
        com_distance: args.com,
        gravity: args.gravity,
    })
    .context("--total-time, --count, --mass, --com, --gravity")?;
    if args.json {
        let json = PendulumJson {
            omega: r.omega,
            inertia_pivot: r.inertia_pivot,
            inertia_centre: r.inertia_centre,
        };
        return print(&format!("{}\n", serde_json::to_string(&json)?));
    }
    print(&format!(
        "pendulum: ω_e = 2πN/T = {:.4} rad/s\n  inertia about the pivot           {:.6e} kg·m²\n  inertia about the centre of mass  {:.6e} kg·m² (Steiner: − m l²)\n",
        r.omega, r.inertia_pivot, r.inertia_centre
    ))
}

/// Arguments of `ferrocam identify oscillation`.
#[derive(clap::Args)]
pub struct OscillationArgs {
    /// The recorded trace (CSV with a header): time and motor torque while the axis follows
    /// θ* = θ_c + A sin(2πft) from t = 0.
    pub trace: PathBuf,
    /// Amplitude A of the position reference [rad].
    #[arg(long, value_name = "A")]
    pub amplitude: f64,
    /// Frequency f of the position reference [Hz].
    #[arg(long, value_name = "F")]
    pub frequency: f64,
    /// Only samples with |sin 2πft| ≥ α count (eq. 2.27); 0 ≤ α < 1.
    #[arg(long, default_value_t = 0.3)]
    pub alpha: f64,
    /// Seconds at the start of the trace left out (the controller settling).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub skip: f64,
    /// Name of the time column [s].
    #[arg(long, value_name = "NAME", default_value = "t")]
    pub time_column: String,
    /// Name of the torque column [N·m].
    #[arg(long, value_name = "NAME", default_value = "torque_nm")]
    pub torque_column: String,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct OscillationJson {
    inertia: f64,
    variance: f64,
    samples_used: usize,
}

/// Prints the mean and variance of the per-sample inertias.
pub fn run_oscillation(args: &OscillationArgs) -> Result<()> {
    let name = args.trace.display();
    let trace = read_columns(
        &args.trace,
        Some(Column::new(&args.time_column, "--time-column")),
        &[Column::new(&args.torque_column, "--torque-column")],
    )?;
    if !(args.skip >= 0.0 && args.skip.is_finite()) {
        bail!("--skip must be >= 0 s, got {}", args.skip);
    }
    let first = trace
        .time
        .partition_point(|&t| t < trace.time[0] + args.skip);
    let r = oscillation_inertia(
        &OscillationTest {
            amplitude: args.amplitude,
            frequency: args.frequency,
            alpha: args.alpha,
        },
        &trace.time[first..],
        &trace.values[0][first..],
    )
    .with_context(|| format!("{name}: --amplitude, --frequency, --alpha"))?;
    if args.json {
        let json = OscillationJson {
            inertia: r.inertia,
            variance: r.variance,
            samples_used: r.samples_used,
        };
        return print(&format!("{}\n", serde_json::to_string(&json)?));
    }
    print(&format!(
        "oscillation A = {} rad at {} Hz, α = {}: I = {:.6e} kg·m², variance {:.3e}, {} of {} samples\n",
        args.amplitude,
        args.frequency,
        args.alpha,
        r.inertia,
        r.variance,
        r.samples_used,
        trace.time.len() - first
    ))
}

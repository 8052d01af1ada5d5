//! `ferrocam identify arx|pendulum|oscillation|friction`: the axis identification toolkit
//! (ARX least squares and instrumental variables with validation, inertia from a pendulum
//! or an oscillation, friction maps), after A. Bäckström, "Time-Optimal Control by
//! Iterating Forward and Backward in Time", MSc thesis, Lund University, 2014
//! (ISRN LUTFD2/TFRT--5944--SE), §2.4–2.5, §3.1–3.2, §4.1–4.5.

mod arx;
mod friction;
mod inertia;

use anyhow::Result;

/// Arguments of `ferrocam identify`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// ARX models by least squares and instrumental variables, validated on further data.
    Arx(arx::Args),
    /// Inertia of a swinging body from the period of its swing.
    Pendulum(inertia::PendulumArgs),
    /// Inertia of the axis from the torque of a sinusoidal position oscillation.
    Oscillation(inertia::OscillationArgs),
    /// Friction map from constant-speed runs: Coulomb part per position bin and viscous part.
    Friction(friction::Args),
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Command::Arx(a) => arx::run(a),
        Command::Pendulum(a) => inertia::run_pendulum(a),
        Command::Oscillation(a) => inertia::run_oscillation(a),
        Command::Friction(a) => friction::run(a),
    }
}

//! `ferrocam`: the command line of the ferrocam toolkit.

mod commands;

use clap::{Parser, Subcommand};

/// Energy-optimal and time-optimal motion for servo axes whose dynamics change with position.
#[derive(Parser)]
#[command(name = "ferrocam", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The paper's on-line optimization experiment on the built-in reference mechanism.
    Demo(commands::demo::Args),
    /// On-line optimization: cheb5, estimation, optimized cycles, payload change, report.
    Online(commands::online::Args),
    /// Energy-optimal Chebyshev profiles: minimum RMS motor torque, cam tables and plots.
    Optimize(commands::optimize::Args),
    /// Validate a configuration file and print the mechanism it describes.
    Check(commands::check::Args),
    /// Estimate the load inertia from a recorded trace (sliding DFT, two-mass model, fit).
    Estimate(commands::estimate::Args),
    /// Simulate the closed-loop axis over point-to-point cycles (two-mass or one-mass plant).
    Simulate(commands::simulate::Args),
    /// Bode plots of the axis under the cascade controller and the tracking-frequency advisor.
    Bode(commands::bode::Args),
    /// Time-optimal torque-rate-, torque- and speed-limited trajectory of one axis.
    Otg(commands::otg::Args),
    /// The delta robot: inverse and forward kinematics, rigid-body dynamics along a path.
    Delta(commands::delta::Args),
    /// Motor and gear sizing: cycle figures, cycle-time / RMS trade-off, gear ratio, catalogue.
    Size(commands::size::Args),
    /// Cam table and segment list of the whole cycle over a virtual master.
    Cam(commands::cam::Args),
    /// Identify the axis: ARX models, inertia (pendulum, oscillation), friction maps.
    Identify(commands::identify::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(args) => commands::demo::run(&args),
        Command::Online(args) => commands::online::run(&args),
        Command::Check(args) => commands::check::run(&args),
        Command::Optimize(args) => commands::optimize::run(&args),
        Command::Estimate(args) => commands::estimate::run(&args),
        Command::Bode(args) => commands::bode::run(&args),
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Otg(args) => commands::otg::run(&args),
        Command::Delta(args) => commands::delta::run(&args),
        Command::Size(args) => commands::size::run(&args),
        Command::Cam(args) => commands::cam::run(&args),
        Command::Identify(args) => commands::identify::run(&args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

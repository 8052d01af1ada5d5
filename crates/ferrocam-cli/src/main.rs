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
    /// The on-line optimization experiment of Vanbecelaere et al. (2022) on the built-in reference mechanism.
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
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help and version go to stdout with exit 0, as clap prints them.
        Err(err) if !err.use_stderr() => err.exit(),
        // A usage error is an error like any other: one line, exit 1.
        Err(err) => {
            let text = err.to_string();
            let first = text.lines().next().unwrap_or("error: invalid arguments");
            eprintln!("{first} (see `ferrocam --help`)");
            return std::process::ExitCode::FAILURE;
        }
    };
    if let Err(err) = ferrocam_cli::output::remove_temporaries_on_signal() {
        eprintln!("warning: {err:#}");
    }
    silence_stdout_panics();
    // `println!` panics when stdout cannot be written (a full disk, a closed pipe); the
    // unwinding removes the unfinished output files, and the run ends as any error does.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli)));
    let result = match result {
        Ok(result) => result,
        Err(payload) => match stdout_failure(panic_text(&*payload)) {
            Some(reason) => Err(anyhow::anyhow!("cannot write to stdout: {reason}")),
            None => std::panic::resume_unwind(payload),
        },
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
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
    }
}

/// The text of a panic's payload, if it has one.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> Option<&str> {
    payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())
}

/// The reason of the standard library's "failed printing to stdout: REASON" panic.
fn stdout_failure(text: Option<&str>) -> Option<&str> {
    text?.strip_prefix("failed printing to stdout: ")
}

/// Keeps the default panic message for every panic but the stdout one, which `main`
/// reports as an error.
fn silence_stdout_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if stdout_failure(panic_text(info.payload())).is_none() {
            default(info);
        }
    }));
}

//! `ferrocam simulate [CONFIG] [--cycles N] [--profile cheb5|optimized] [--noise]
//! [--estimate] [--out DIR] [--json]`: the closed-loop axis over whole point-to-point
//! cycles.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sim::{
    MovementSummary, OneMass, Plant, Sample, Simulation, SimulationConfig, TwoMass, phase_name,
    summarize,
};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::optimize::Directions;
use ferrocam_cli::config::simulation::PlantKind;
use ferrocam_cli::config::{Config, Machine};
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::progress::Progress;
use serde::Serialize;

/// Which profiles the movements use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileChoice {
    /// The quintic cheb5 profile forward and backward (paper §2.2).
    Cheb5,
    /// The energy-optimal profiles of `[optimize]` (degree, direction) for the configured
    /// load, load torque included; a direction not optimized keeps cheb5.
    Optimized,
}

/// Arguments of `ferrocam simulate`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Number of cycles (default: `[simulation] cycles`, 3).
    #[arg(long, value_name = "N")]
    cycles: Option<u32>,
    /// Profiles of the forward and backward movements.
    #[arg(long, value_enum, default_value = "cheb5")]
    profile: ProfileChoice,
    /// Measurement realism: 2^20-count encoder, speed from encoder differences, σ = 0.1 N·m
    /// torque noise (parts set in `[simulation]`).
    #[arg(long)]
    noise: bool,
    /// Make the backward movement of cycle `[simulation] estimation_cycle` (2) the slowed
    /// estimation movement with torque injection (settings from `[estimation]`).
    #[arg(long)]
    estimate: bool,
}

/// Columns of `trace.csv` (SI units; speed and torque as measured).
const COLUMNS: [&str; 12] = [
    "t",
    "theta_ref",
    "theta",
    "theta_load",
    "speed",
    "torque",
    "torque_inj",
    "x_ab",
    "x_b",
    "x_ba",
    "x_a",
    "x_est",
];

/// Samples between progress-bar updates.
const PROGRESS_STEP: u64 = 4000;

#[derive(Serialize)]
struct MovementJson {
    cycle: u32,
    movement: &'static str,
    duration_s: f64,
    rms_torque: f64,
    max_torque: f64,
    max_tracking_error: f64,
    final_tracking_error: f64,
    saturated_samples: usize,
}

impl From<&MovementSummary> for MovementJson {
    fn from(m: &MovementSummary) -> Self {
        Self {
            cycle: m.cycle,
            movement: phase_name(m.phase),
            duration_s: m.duration,
            rms_torque: m.rms_torque,
            max_torque: m.max_torque,
            max_tracking_error: m.max_tracking_error,
            final_tracking_error: m.final_tracking_error,
            saturated_samples: m.saturated_samples,
        }
    }
}

#[derive(Serialize)]
struct Report {
    samples: usize,
    duration_s: f64,
    movements: Vec<MovementJson>,
}

/// Runs the simulation, writes `trace.csv` and `trace.svg`/`.png`, prints the movements.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    let name = config.name();
    let machine = config.machine()?;
    let section = &config.simulation;
    let cycles = args.cycles.unwrap_or(section.cycles);
    anyhow::ensure!(
        cycles >= 1,
        "{name}: the number of cycles must be >= 1, got {cycles}"
    );
    let sim_config = config.simulation_config(&machine, args.estimate, args.noise)?;
    let load: &dyn Load = &*machine.load;
    let stroke = machine.cycle.stroke;
    let (forward, backward) =
        profiles(&config, &machine, args.profile).with_context(|| format!("{name}: [optimize]"))?;
    let context = || format!("{name}: [simulation], [controller], [estimation] and [cycle]");
    let trace = match section.plant {
        PlantKind::TwoMass => simulate(
            sim_config,
            TwoMass::new(&machine.axis, load, stroke).with_context(context)?,
            load,
            (forward, backward),
            cycles,
        ),
        PlantKind::OneMass => simulate(
            sim_config,
            OneMass::new(&machine.axis, load, stroke).with_context(context)?,
            load,
            (forward, backward),
            cycles,
        ),
    }
    .with_context(context)?;

    let out = OutDir::create(&args.common.out)?;
    out.write_csv("trace.csv", &COLUMNS, trace.iter().map(row))?;
    plot(&out, &trace)?;
    out.commit()?;
    let moves = summarize(&trace, machine.axis.sample_time);
    let duration = trace.len() as f64 * machine.axis.sample_time;
    if args.common.json {
        let report = Report {
            samples: trace.len(),
            duration_s: duration,
            movements: moves.iter().map(MovementJson::from).collect(),
        };
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut text = String::new();
    writeln!(
        text,
        "{name}: {cycles} cycles, {} samples ({duration:.4} s), {} plant{}{}",
        trace.len(),
        section.plant.name(),
        if args.estimate {
            ", estimation movement in cycle "
        } else {
            ""
        },
        if args.estimate {
            section.estimation_cycle.to_string()
        } else {
            String::new()
        },
    )?;
    writeln!(
        text,
        "  cycle  movement        time [ms]  T_RMS [N·m]  T_max [N·m]  max error [mrad]  end error [mrad]  saturated"
    )?;
    for m in &moves {
        writeln!(
            text,
            "  {:5}  {:14}  {:9.2}  {:11.3}  {:11.3}  {:16.3}  {:16.3}  {:9}",
            m.cycle,
            phase_name(m.phase),
            m.duration * 1e3,
            m.rms_torque,
            m.max_torque,
            m.max_tracking_error * 1e3,
            m.final_tracking_error * 1e3,
            m.saturated_samples,
        )?;
    }
    writeln!(
        text,
        "  wrote trace.csv, trace.svg, trace.png to {}",
        args.common.out.display()
    )?;
    print(&text)
}

/// The forward and backward profiles for `choice`.
fn profiles(
    config: &Config,
    machine: &Machine,
    choice: ProfileChoice,
) -> Result<(Chebyshev, Chebyshev)> {
    let cheb5 = (
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    );
    if choice == ProfileChoice::Cheb5 {
        return Ok(cheb5);
    }
    let best = optimize_cycle(
        &*machine.load,
        machine.axis.rotor_inertia,
        &machine.cycle,
        config.optimize.degree,
        config.optimize.load_torque(),
        &OptimizeOptions::default(),
    )?;
    let direction = config.optimize.direction;
    let forward = if direction == Directions::Backward {
        cheb5.0
    } else {
        best.forward.profile
    };
    let backward = if direction == Directions::Forward {
        cheb5.1
    } else {
        best.backward.profile
    };
    Ok((forward, backward))
}

/// The most samples a trace may have (it is kept in memory and written to `trace.csv`):
/// 4·10⁶ samples are 1000 s of machine time at 0.25 ms.
const MAX_TRACE_SAMPLES: u64 = 4_000_000;

/// Runs `cycles` cycles on `plant` with feedforward model `model`, with a progress bar.
fn simulate<P: Plant>(
    config: SimulationConfig,
    plant: P,
    model: &dyn Load,
    (forward, backward): (Chebyshev, Chebyshev),
    cycles: u32,
) -> Result<Vec<Sample>> {
    let mut sim = Simulation::new(config, plant, model, forward, backward)?;
    let nominal: u64 = (1..=cycles)
        .map(|c| sim.sequencer().nominal_cycle_samples(c))
        .sum();
    anyhow::ensure!(
        nominal <= MAX_TRACE_SAMPLES,
        "{cycles} cycles are {nominal} samples, more than the {MAX_TRACE_SAMPLES} a trace may have (use fewer --cycles)"
    );
    let progress = Progress::new(nominal, "simulating");
    let mut trace = Vec::with_capacity(nominal as usize);
    sim.run_cycles_with(cycles, |_, s| {
        trace.push(*s);
        if s.index % PROGRESS_STEP == PROGRESS_STEP - 1 {
            progress.inc(PROGRESS_STEP);
        }
    });
    progress.finish();
    Ok(trace)
}

fn row(s: &Sample) -> [f64; 12] {
    let flag = |b: bool| f64::from(u8::from(b));
    [
        s.time,
        s.theta_ref,
        s.theta,
        s.theta_load,
        s.speed_measured,
        s.torque_measured,
        s.torque_injection,
        flag(s.flags.forward),
        flag(s.flags.rest_b),
        flag(s.flags.backward),
        flag(s.flags.rest_a),
        flag(s.flags.estimation),
    ]
}

/// Position, speed, torque and x_est over time.
fn plot(out: &OutDir, trace: &[Sample]) -> Result<()> {
    let series = |f: fn(&Sample) -> f64| trace.iter().map(move |s| (s.time, f(s)));
    Figure::new("Closed-loop simulation", "time t [s]")
        .panel(
            Panel::new("position [rad]")
                .line("θ* reference", series(|s| s.theta_ref))
                .line("θ motor", series(|s| s.theta))
                .line("θ_l load", series(|s| s.theta_load)),
        )
        .panel(Panel::new("speed θ̇ [rad/s]").line("measured", series(|s| s.speed_measured)))
        .panel(
            Panel::new("torque [N·m]")
                .line("T motor (measured)", series(|s| s.torque_measured))
                .line("T_inj", series(|s| s.torque_injection)),
        )
        .panel(
            Panel::new("x_est").line("x_est", series(|s| f64::from(u8::from(s.flags.estimation)))),
        )
        .save(out, "trace")
}

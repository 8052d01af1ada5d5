//! `ferrocam simulate [CONFIG] [--cycles N] [--profile cheb5|optimized] [--noise]
//! [--estimate] [--out DIR] [--json]`: the closed-loop axis over whole point-to-point
//! cycles.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sim::{
    MovementSummary, OneMass, Plant, Sample, SimError, Simulation, SimulationConfig, TwoMass,
    phase_name, summarize,
};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::optimize::Directions;
use ferrocam_cli::config::simulation::PlantKind;
use ferrocam_cli::config::{Config, Machine};
use ferrocam_cli::output::{OutDir, print, table_number};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::progress::Progress;
use ferrocam_cli::warnings::Warnings;
use serde::Serialize;

/// Which profiles the movements use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileChoice {
    /// The quintic cheb5 profile forward and backward (§2.2 of Vanbecelaere et al. (2022)).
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
    "t_s",
    "theta_ref_rad",
    "theta_rad",
    "theta_load_rad",
    "speed_rad_s",
    "torque_nm",
    "torque_inj_nm",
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
    warnings: Warnings,
}

/// What to simulate: the validated settings, checked against the run budget.
pub struct Job {
    name: String,
    machine: Machine,
    simulation: SimulationConfig,
    plant: PlantKind,
    cycles: u32,
    profiles: (Chebyshev, Chebyshev),
    /// Warnings from preparing the run (the optimized profiles).
    warnings: Vec<String>,
}

impl Job {
    /// The run `config` describes with the command-line overrides; builds the plant and
    /// the closed loop (stability, estimation timing) and checks the run's size, without
    /// running it.
    ///
    /// # Errors
    /// The first invalid value, naming the config, section and key or the option.
    pub fn new(
        config: &Config,
        cycles: Option<u32>,
        profile: ProfileChoice,
        estimate: bool,
        noise: bool,
    ) -> Result<Self> {
        let name = config.name();
        let machine = config.machine()?;
        let section = &config.simulation;
        let cycles = cycles.unwrap_or(section.cycles);
        anyhow::ensure!(
            cycles >= 1,
            "{name}: the number of cycles ([simulation] cycles or --cycles) must be >= 1, got {cycles}"
        );
        anyhow::ensure!(
            !estimate || (1..=cycles).contains(&section.estimation_cycle),
            "{name}: --estimate: [simulation] estimation_cycle = {} is not one of the {cycles} cycles simulated",
            section.estimation_cycle
        );
        let simulation = config.simulation_config(&machine, estimate, noise)?;
        let (profiles, warnings) =
            profiles(config, &machine, profile).with_context(|| format!("{name}: [optimize]"))?;
        let job = Self {
            name,
            machine,
            simulation,
            plant: section.plant,
            cycles,
            profiles,
            warnings,
        };
        job.with_simulation(|sim| sim.check_run(job.cycles).map(|_| ()))?;
        Ok(job)
    }

    /// Calls `f` with the closed loop at its start, on the configured plant.
    fn with_simulation<T>(&self, f: impl FnOnce(&mut dyn Run) -> Result<T, SimError>) -> Result<T> {
        let context = || {
            format!(
                "{}: [simulation], [controller], [estimation] and [cycle]",
                self.name
            )
        };
        let (axis, load, stroke) = (
            &self.machine.axis,
            &*self.machine.load,
            self.machine.cycle.stroke,
        );
        let (forward, backward) = self.profiles;
        let result = match self.plant {
            PlantKind::TwoMass => TwoMass::new(axis, load, stroke)
                .and_then(|p| Simulation::new(self.simulation, p, load, forward, backward))
                .and_then(|mut sim| f(&mut sim)),
            PlantKind::OneMass => OneMass::new(axis, load, stroke)
                .and_then(|p| Simulation::new(self.simulation, p, load, forward, backward))
                .and_then(|mut sim| f(&mut sim)),
        };
        result.with_context(context)
    }
}

/// A closed loop of either plant, as the command drives it.
trait Run {
    /// Runs to the end of cycle `cycles`, calling `each` per sample.
    fn run(&mut self, cycles: u32, each: &mut dyn FnMut(&Sample));
    /// [`Simulation::check_run`].
    fn check_run(&self, cycles: u32) -> Result<u64, SimError>;
}

impl<P: Plant, L: Load> Run for Simulation<P, L, Chebyshev> {
    fn run(&mut self, cycles: u32, each: &mut dyn FnMut(&Sample)) {
        self.run_cycles_with(cycles, |_, s| each(s));
    }
    fn check_run(&self, cycles: u32) -> Result<u64, SimError> {
        Simulation::check_run(self, cycles)
    }
}

/// Runs the simulation, writes `trace.csv` and `trace.svg`/`.png`, prints the movements.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    let mut used = vec!["cycle", "axis", "load", "controller", "simulation"];
    if args.estimate {
        used.push("estimation");
    }
    if args.profile == ProfileChoice::Optimized {
        used.push("optimize");
    }
    config.note_unused("simulate", &used, &[]);
    let job = Job::new(
        &config,
        args.cycles,
        args.profile,
        args.estimate,
        args.noise,
    )?;
    let trace = simulate(&job)?;
    let sample_time = job.machine.axis.sample_time;
    let moves = summarize(&trace, sample_time);
    let mut warnings = Warnings::default();
    warnings.extend(job.warnings.iter().cloned());
    let peak = job.machine.axis.peak_torque;
    for m in moves.iter().filter(|m| m.saturated_samples > 0) {
        warnings.push(format!(
            "the drive saturated at its peak torque of {peak} N·m in {} samples of the {} movement of cycle {} ([axis] peak_torque)",
            m.saturated_samples,
            phase_name(m.phase),
            m.cycle
        ));
    }
    let out = OutDir::create(&args.common.out)?;
    out.write_csv("trace.csv", &COLUMNS, trace.iter().map(row))?;
    plot(&out, &trace)?;
    out.commit()?;
    warnings.emit();
    let duration = trace.len() as f64 * sample_time;
    let name = &job.name;
    if args.common.json {
        let report = Report {
            samples: trace.len(),
            duration_s: duration,
            movements: moves.iter().map(MovementJson::from).collect(),
            warnings,
        };
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut text = String::new();
    writeln!(
        text,
        "{name}: {} cycles, {} samples ({duration:.4} s), {} plant{}",
        job.cycles,
        trace.len(),
        job.plant.name(),
        match job.simulation.estimation {
            Some(e) => format!(", estimation movement in cycle {}", e.cycle),
            None => String::new(),
        },
    )?;
    writeln!(
        text,
        "  cycle  movement        time [ms]  T_RMS [N·m]  T_max [N·m]  max error [mrad]  end error [mrad]  saturated"
    )?;
    for m in &moves {
        writeln!(
            text,
            "  {:5}  {:14}  {}  {}  {}  {}  {}  {:9}",
            m.cycle,
            phase_name(m.phase),
            table_number(m.duration * 1e3, 2, 9),
            table_number(m.rms_torque, 3, 11),
            table_number(m.max_torque, 3, 11),
            table_number(m.max_tracking_error * 1e3, 3, 16),
            table_number(m.final_tracking_error * 1e3, 3, 16),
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

/// The forward and backward profiles for `choice`, with warnings for an optimum that
/// reverses inside the stroke or whose search did not converge.
fn profiles(
    config: &Config,
    machine: &Machine,
    choice: ProfileChoice,
) -> Result<((Chebyshev, Chebyshev), Vec<String>)> {
    let cheb5 = (
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    );
    if choice == ProfileChoice::Cheb5 {
        return Ok((cheb5, Vec::new()));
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
    let mut warnings = Vec::new();
    for (name, optimum, used) in [
        ("forward", &best.forward, direction != Directions::Backward),
        ("backward", &best.backward, direction != Directions::Forward),
    ] {
        if used && optimum.reversal.is_some() {
            warnings.push(format!(
                "the optimized {name} profile is not monotonic: the axis reverses inside the stroke ([optimize] degree)"
            ));
        }
        if used && !optimum.converged {
            warnings.push(format!(
                "the {name} optimization stopped before converging; the profile is approximate"
            ));
        }
    }
    Ok(((forward, backward), warnings))
}

/// Runs the job with a progress bar and records every sample; the run's size was checked
/// by [`Job::new`]. A state that stops being finite ends the run with an error.
fn simulate(job: &Job) -> Result<Vec<Sample>> {
    job.with_simulation(|sim| {
        let bound = sim.check_run(job.cycles)?;
        let progress = Progress::new(bound, "simulating");
        let mut trace = Vec::with_capacity(bound as usize);
        let mut diverged = None;
        sim.run(job.cycles, &mut |s| {
            if diverged.is_none() {
                diverged = ferrocam::sim::divergence(s);
            }
            trace.push(*s);
            if s.index % PROGRESS_STEP == PROGRESS_STEP - 1 {
                progress.inc(PROGRESS_STEP);
            }
        });
        progress.finish();
        diverged.map_or(Ok(trace), Err)
    })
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

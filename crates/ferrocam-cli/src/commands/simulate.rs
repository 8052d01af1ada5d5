//! `ferrocam simulate [CONFIG] [--cycles N] [--profile cheb5|optimized] [--noise]
//! [--estimate] [--out DIR] [--json]`: the closed-loop axis over whole point-to-point
//! cycles; with `--excitation prbs|sine|constant-speed`, an identification experiment
//! instead (see `ferrocam identify`).

use std::fmt::Write as _;

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sim::{
    Excitation, Experiment, ExperimentSample, Friction, MovementSummary, OneMass, Plant, Prbs,
    Sample, SimError, Simulation, SimulationConfig, TwoMass, phase_name, summarize,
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
    #[command(flatten)]
    experiment: ExperimentArgs,
}

/// An identification experiment instead of point-to-point cycles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExcitationChoice {
    /// Open-loop torque T = A·PRBS − K_p (θ − θ_c) − K_d θ̇ (eq. 3.1 of Bäckström (2014),
    /// with a damping term), for ARX identification.
    Prbs,
    /// Position reference θ_c + A sin(2πft) through the controller, for the oscillation
    /// inertia test.
    Sine,
    /// Position reference θ_c + v t through the controller, for the friction map.
    ConstantSpeed,
}

/// `--excitation` and its settings (each used by one excitation only).
#[derive(Debug, Clone, clap::Args)]
struct ExperimentArgs {
    /// Run an identification experiment instead of cycles; writes trace.csv with t,
    /// position_ref_rad, position_rad, speed_rad_s, torque_ref_nm, torque_nm.
    #[arg(long, value_enum)]
    excitation: Option<ExcitationChoice>,
    /// Length of the experiment [s].
    #[arg(long, value_name = "S", default_value_t = 5.0)]
    duration: f64,
    /// Test position (prbs), centre (sine) or start (constant-speed) θ_c [°]. Default: the
    /// middle of the stroke.
    #[arg(long, value_name = "DEG")]
    centre_deg: Option<f64>,
    /// prbs: amplitude A [N·m].
    #[arg(long, value_name = "NM", default_value_t = 0.5)]
    torque_amplitude: f64,
    /// prbs: samples each bit is held.
    #[arg(long, value_name = "K", default_value_t = 8)]
    hold: u32,
    /// prbs: bits of the shift register (period 2^bits − 1), 2..=20.
    #[arg(long, value_name = "BITS", default_value_t = 11)]
    register_bits: u32,
    /// prbs: seed of the shift register.
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    prbs_seed: u32,
    /// prbs: position gain K_p of eq. (3.1) [N·m/rad].
    #[arg(long, value_name = "K", default_value_t = 20.0)]
    position_gain: f64,
    /// prbs: speed gain K_d [N·m·s/rad] (damps what K_p alone leaves undamped).
    #[arg(long, value_name = "K", default_value_t = 0.5)]
    speed_gain: f64,
    /// sine: amplitude A [rad].
    #[arg(long, value_name = "RAD", default_value_t = 0.038)]
    amplitude: f64,
    /// sine: frequency f [Hz].
    #[arg(long, value_name = "HZ", default_value_t = 10.0)]
    frequency: f64,
    /// constant-speed: speed v [rad/s] (negative: backward).
    #[arg(long, value_name = "RAD_S", default_value_t = 0.038)]
    speed: f64,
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
    /// Friction on the motor shaft (`[friction]`), if any.
    friction: Option<Friction>,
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
        let friction = config
            .friction
            .to_friction()
            .with_context(|| format!("{name}: [friction]"))?;
        let (profiles, warnings) =
            profiles(config, &machine, profile).with_context(|| format!("{name}: [optimize]"))?;
        let job = Self {
            name,
            machine,
            simulation,
            plant: section.plant,
            friction,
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
        let friction = self.friction;
        let result = match self.plant {
            PlantKind::TwoMass => TwoMass::new(axis, load, stroke)
                .and_then(|p| match friction {
                    Some(fr) => p.with_friction(fr),
                    None => Ok(p),
                })
                .and_then(|p| Simulation::new(self.simulation, p, load, forward, backward))
                .and_then(|mut sim| f(&mut sim)),
            PlantKind::OneMass => OneMass::new(axis, load, stroke)
                .and_then(|p| match friction {
                    Some(fr) => p.with_friction(fr),
                    None => Ok(p),
                })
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
    if let Some(excitation) = args.experiment.excitation {
        let name = config.name();
        let machine = config.machine()?;
        let friction = config
            .friction
            .to_friction()
            .with_context(|| format!("{name}: [friction]"))?;
        config.note_unused(
            "simulate --excitation",
            &["cycle", "axis", "load", "friction"],
            &[],
        );
        return run_experiment(args, &config, &machine, friction, excitation);
    }
    let mut used = vec![
        "cycle",
        "axis",
        "load",
        "controller",
        "simulation",
        "friction",
    ];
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

/// Columns of the experiment's `trace.csv` (SI units).
const EXPERIMENT_COLUMNS: [&str; 6] = [
    "t",
    "position_ref_rad",
    "position_rad",
    "speed_rad_s",
    "torque_ref_nm",
    "torque_nm",
];

#[derive(Serialize)]
struct ExperimentReport {
    excitation: &'static str,
    samples: usize,
    duration_s: f64,
    sample_time: f64,
    position_min_rad: f64,
    position_max_rad: f64,
    speed_rms: f64,
    torque_rms: f64,
}

/// Runs `--excitation` on the configured plant and writes `trace.csv`, `trace.svg`/`.png`.
fn run_experiment(
    args: &Args,
    config: &Config,
    machine: &Machine,
    friction: Option<ferrocam::sim::Friction>,
    choice: ExcitationChoice,
) -> Result<()> {
    let name = config.name();
    let e = &args.experiment;
    let axis = machine.axis;
    let h = axis.sample_time;
    anyhow::ensure!(
        e.duration > 0.0 && e.duration.is_finite(),
        "--duration must be > 0 s, got {}",
        e.duration
    );
    let samples = (e.duration / h).round();
    anyhow::ensure!(
        samples < super::estimate::MAX_TRACE_ROWS as f64,
        "--duration {} s is {samples} samples, more than the {} rows a trace may have",
        e.duration,
        super::estimate::MAX_TRACE_ROWS
    );
    let samples = samples.max(1.0) as usize;
    let centre = e
        .centre_deg
        .map_or(0.5 * machine.cycle.stroke, f64::to_radians);
    let (excitation, reach, label) = excitation(e, centre, choice)?;
    excitation.validate().context("the --excitation settings")?;
    let load: &dyn Load = &*machine.load;
    ferrocam::load::check_motion(load, axis.rotor_inertia, reach.0, reach.1)
        .with_context(|| format!("{name}: [load] over the experiment's positions"))?;
    let model = config.simulation.feedforward.then_some(load);
    let measurement = config
        .simulation
        .measurement(args.noise)
        .with_context(|| format!("{name}: [simulation]"))?;
    let gains = config
        .controller
        .to_gains()
        .with_context(|| format!("{name}: [controller]"))?;
    let context = || format!("{name}: [axis], [controller], [friction]");
    let stroke = machine.cycle.stroke;
    let trace = match config.simulation.plant {
        PlantKind::TwoMass => {
            let mut plant = TwoMass::new(&axis, load, stroke).with_context(context)?;
            if let Some(f) = friction {
                plant = plant.with_friction(f).with_context(context)?;
            }
            Experiment::new(&axis, gains, measurement, excitation, plant, model)
                .with_context(context)?
                .run(samples)
        }
        PlantKind::OneMass => {
            let mut plant = OneMass::new(&axis, load, stroke).with_context(context)?;
            if let Some(f) = friction {
                plant = plant.with_friction(f).with_context(context)?;
            }
            Experiment::new(&axis, gains, measurement, excitation, plant, model)
                .with_context(context)?
                .run(samples)
        }
    };
    if let Some(bad) = trace.iter().find(|s| !s.true_position.is_finite()) {
        anyhow::bail!("the experiment diverged at t = {} s", bad.time);
    }
    write_experiment(&args.common.out, &trace, label)?;
    let rms = |f: fn(&ExperimentSample) -> f64| {
        (trace.iter().map(|s| f(s) * f(s)).sum::<f64>() / trace.len() as f64).sqrt()
    };
    let report = ExperimentReport {
        excitation: label,
        samples: trace.len(),
        duration_s: trace.len() as f64 * h,
        sample_time: h,
        position_min_rad: trace
            .iter()
            .map(|s| s.true_position)
            .fold(f64::INFINITY, f64::min),
        position_max_rad: trace
            .iter()
            .map(|s| s.true_position)
            .fold(f64::NEG_INFINITY, f64::max),
        speed_rms: rms(|s| s.speed),
        torque_rms: rms(|s| s.torque_ref),
    };
    if args.common.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    print(&format!(
        "{name}: {label} experiment, {} samples ({:.4} s) at {} s, {} plant{}\n  position {:.5} to {:.5} rad, speed RMS {:.4} rad/s, torque RMS {:.4} N·m\n  wrote trace.csv, trace.svg, trace.png to {}\n",
        report.samples,
        report.duration_s,
        h,
        config.simulation.plant.name(),
        if friction.is_some() {
            ", with [friction]"
        } else {
            ""
        },
        report.position_min_rad,
        report.position_max_rad,
        report.speed_rms,
        report.torque_rms,
        args.common.out.display()
    ))
}

/// The excitation `choice` with the settings of `e` around `centre` \[rad\], the positions
/// it reaches (lowest, highest) \[rad\] and its name.
fn excitation(
    e: &ExperimentArgs,
    centre: f64,
    choice: ExcitationChoice,
) -> Result<(Excitation, (f64, f64), &'static str)> {
    Ok(match choice {
        ExcitationChoice::Prbs => (
            Excitation::Prbs {
                amplitude: e.torque_amplitude,
                sequence: Prbs::new(e.register_bits, e.hold, e.prbs_seed)
                    .context("--register-bits, --hold")?,
                position_gain: e.position_gain,
                speed_gain: e.speed_gain,
                test_position: centre,
            },
            (centre, centre),
            "prbs",
        ),
        ExcitationChoice::Sine => (
            Excitation::Sine {
                amplitude: e.amplitude,
                frequency: e.frequency,
                centre,
            },
            (centre - e.amplitude, centre + e.amplitude),
            "sine",
        ),
        ExcitationChoice::ConstantSpeed => (
            Excitation::ConstantSpeed {
                speed: e.speed,
                start: centre,
            },
            (centre, centre + e.speed * e.duration),
            "constant-speed",
        ),
    })
}

/// Writes `trace.csv` and the trace figure of an experiment to `dir`, all together.
fn write_experiment(dir: &std::path::Path, trace: &[ExperimentSample], label: &str) -> Result<()> {
    let out = OutDir::create(dir)?;
    out.write_csv(
        "trace.csv",
        &EXPERIMENT_COLUMNS,
        trace.iter().map(|s| {
            [
                s.time,
                s.position_ref,
                s.position,
                s.speed,
                s.torque_ref,
                s.torque,
            ]
        }),
    )?;
    let series = |f: fn(&ExperimentSample) -> f64| trace.iter().map(move |s| (s.time, f(s)));
    Figure::new(format!("Identification experiment: {label}"), "time t [s]")
        .panel(
            Panel::new("position [rad]")
                .line("θ* reference", series(|s| s.position_ref))
                .line("θ measured", series(|s| s.position)),
        )
        .panel(Panel::new("speed θ̇ [rad/s]").line("measured", series(|s| s.speed)))
        .panel(
            Panel::new("torque [N·m]")
                .line("applied", series(|s| s.torque_ref))
                .line("measured", series(|s| s.torque)),
        )
        .save(&out, "trace")?;
    out.commit()?;
    Ok(())
}

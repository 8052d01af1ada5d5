//! The closed-loop simulation of whole point-to-point cycles as a job: the profiles a config
//! asks for, the plant of `[simulation] plant` (with `[friction]`), the run, and the trace
//! with the columns of `trace.csv`. `ferrocam simulate` and the Python bindings run it.

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sim::{OneMass, Plant, Sample, Simulation, SimulationConfig, TwoMass};

use crate::config::optimize::Directions;
use crate::config::simulation::PlantKind;
use crate::config::{Config, Machine};
use crate::progress::Progress;

/// Which profiles the movements use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileChoice {
    /// The quintic cheb5 profile forward and backward (paper §2.2).
    Cheb5,
    /// The energy-optimal profiles of `[optimize]` (degree, direction) for the configured
    /// load, load torque included; a direction not optimized keeps cheb5.
    Optimized,
}

/// What to run: the command-line choices over the config.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Number of cycles, >= 1.
    pub cycles: u32,
    /// Profiles of the movements.
    pub profile: ProfileChoice,
    /// Make the backward movement of `[simulation] estimation_cycle` the estimation movement.
    pub estimate: bool,
    /// Measurement realism (also `[simulation] noise`).
    pub noise: bool,
}

/// Columns of `trace.csv` (SI units; speed and torque as measured).
pub const COLUMNS: [&str; 12] = [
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

/// Runs `run` on the mechanism `machine` of `config`: the trace, one sample per controller
/// period.
///
/// # Errors
/// The first invalid value (naming the config and section), or a run longer than
/// [`MAX_TRACE_SAMPLES`].
pub fn trace(config: &Config, machine: &Machine, run: &Run) -> Result<Vec<Sample>> {
    let name = config.name();
    let friction = config
        .friction
        .to_friction()
        .with_context(|| format!("{name}: [friction]"))?;
    let section = &config.simulation;
    let cycles = run.cycles;
    anyhow::ensure!(
        cycles >= 1,
        "{name}: the number of cycles must be >= 1, got {cycles}"
    );
    let sim_config = config.simulation_config(machine, run.estimate, run.noise)?;
    let load: &dyn Load = &*machine.load;
    let stroke = machine.cycle.stroke;
    let (forward, backward) =
        profiles(config, machine, run.profile).with_context(|| format!("{name}: [optimize]"))?;
    let context = || format!("{name}: [simulation], [controller], [estimation] and [cycle]");
    match section.plant {
        PlantKind::TwoMass => {
            let mut plant = TwoMass::new(&machine.axis, load, stroke).with_context(context)?;
            if let Some(f) = friction {
                plant = plant.with_friction(f).with_context(context)?;
            }
            simulate(sim_config, plant, load, (forward, backward), cycles)
        }
        PlantKind::OneMass => {
            let mut plant = OneMass::new(&machine.axis, load, stroke).with_context(context)?;
            if let Some(f) = friction {
                plant = plant.with_friction(f).with_context(context)?;
            }
            simulate(sim_config, plant, load, (forward, backward), cycles)
        }
    }
    .with_context(context)
}

/// The forward and backward profiles for `choice`: cheb5, or the optimum of `[optimize]`.
///
/// # Errors
/// If the optimization cannot be set up or fails.
pub fn profiles(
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
pub const MAX_TRACE_SAMPLES: u64 = 4_000_000;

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

/// One trace row in the order of [`COLUMNS`].
#[must_use]
pub fn row(s: &Sample) -> [f64; 12] {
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

//! The closed-loop simulation of whole point-to-point cycles as a job: the profiles a config
//! asks for, the plant of `[simulation] plant` (with `[friction]`), the run checked against
//! the simulator's budget, and the trace with the columns of `trace.csv`. `ferrocam
//! simulate` and the Python bindings run it.

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::sim::{
    Friction, OneMass, Plant, Sample, SimError, Simulation, SimulationConfig, TwoMass,
};

use crate::config::optimize::Directions;
use crate::config::simulation::PlantKind;
use crate::config::{Config, Machine};
use crate::progress::Progress;

/// Which profiles the movements use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileChoice {
    /// The quintic cheb5 profile forward and backward (§2.2 of Vanbecelaere et al. (2022)).
    Cheb5,
    /// The energy-optimal profiles of `[optimize]` (degree, direction) for the configured
    /// load, load torque included; a direction not optimized keeps cheb5.
    Optimized,
}

/// Columns of `trace.csv` (SI units; speed and torque as measured).
pub const COLUMNS: [&str; 12] = [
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

/// What to simulate: the validated settings, checked against the run budget.
pub struct Job {
    /// Where the config came from.
    pub name: String,
    /// The mechanism.
    pub machine: Machine,
    /// The closed loop's settings.
    pub simulation: SimulationConfig,
    /// The plant model.
    pub plant: PlantKind,
    /// Friction on the motor shaft (`[friction]`), if any.
    friction: Option<Friction>,
    /// Number of cycles run, >= 1.
    pub cycles: u32,
    profiles: (Chebyshev, Chebyshev),
    /// Warnings from preparing the run (the optimized profiles).
    pub warnings: Vec<String>,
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
///
/// # Errors
/// If the closed loop cannot be built or its state stops being finite.
pub fn trace(job: &Job) -> Result<Vec<Sample>> {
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

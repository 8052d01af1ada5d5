//! The TOML configuration shared by every command, and how it becomes library values.
//!
//! One typed struct per section, each in its own module: `[cycle]` ([`cycle`]), `[axis]`
//! ([`axis`]), `[load]` ([`load`]), `[optimize]` ([`optimize`]). Every struct denies unknown
//! keys, so a typo is an error that names the key and the file. Every key has a default —
//! the built-in reference mechanism — so a command reads only the sections it needs and a
//! config may leave the rest out. The exception is `[robot]` ([`robot`]): the section is
//! optional (the reference delta robot without it), but when present every key is
//! required.
//!
//! Adding a section is local: write `config/<section>.rs` with a
//! `#[derive(Deserialize)] #[serde(deny_unknown_fields, default)]` struct that implements
//! `Default`, and add one field to [`Config`].
//!
//! ```toml
//! [cycle]
//! stroke_deg = 173.8
//! t_ab = 0.07375
//! [load]
//! kind = "table"
//! path = "inertia.csv"
//! ```

pub mod axes;
pub mod axis;
pub mod controller;
pub mod cycle;
pub mod drive;
pub mod estimation;
pub mod estimator;
pub mod friction;
pub mod load;
pub mod online;
pub mod optimize;
pub mod robot;
pub mod simulation;
mod table;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::machine::{Axis, CycleTimes};
use serde::Deserialize;

/// A whole configuration file. Missing sections take their defaults.
#[derive(Debug, Clone, Default, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// `[cycle]`: stroke and movement/rest times.
    pub cycle: cycle::CycleSection,
    /// `[axis]`: motor, coupling and drive.
    pub axis: axis::AxisSection,
    /// `[load]`: what the axis drives.
    pub load: load::LoadSection,
    /// `[optimize]`: the energy-optimal profile search.
    pub optimize: optimize::OptimizeSection,
    /// `[estimator]`: the on-line inertia estimator (fit degree, root selection).
    pub estimator: estimator::EstimatorSection,
    /// `[controller]`: the cascade controller gains.
    pub controller: controller::ControllerSection,
    /// `[estimation]`: the estimation movement and its torque injection.
    pub estimation: estimation::EstimationSection,
    /// `[simulation]`: plant model, run length, measurement realism.
    pub simulation: simulation::SimulationSection,
    /// `[online]`: the on-line optimization loop, payload change and re-estimation.
    pub online: online::OnlineSection,
    /// `[[axes]]`: the axes of a multi-axis move (`ferrocam otg CONFIG --axes`), read one
    /// by one by [`axes::entries`] so that errors name the axis.
    pub axes: Vec<toml::Value>,
    /// `[robot]`: a delta robot (all keys required); `None` is the reference robot.
    pub robot: Option<robot::RobotSection>,
    /// `[motor]`: the motor to size (overrides `[axis] rotor_inertia, peak_torque`).
    pub motor: Option<drive::MotorSection>,
    /// `[gear]`: the gear between motor and load; with it `[load]` and `stroke_deg` are on
    /// the load side.
    pub gear: Option<drive::GearSection>,
    /// `[units]`: the slave unit of cam tables.
    pub units: drive::UnitsSection,
    /// `[friction]`: friction on the simulated motor shaft (off by default).
    pub friction: friction::FrictionSection,
    /// Where the config came from (`None` for the built-in reference); relative paths in
    /// the config are resolved against its directory.
    #[serde(skip)]
    source: Option<PathBuf>,
    /// The sections the file spells out, each with its keys (empty for the reference).
    #[serde(skip)]
    written: Vec<(String, Vec<String>)>,
}

/// A sizing job a config describes ([`Config::sizing`]).
pub struct Sizing {
    /// The load, on the load side.
    pub load: Box<dyn Load>,
    /// The cycle, stroke on the load side.
    pub cycle: CycleTimes,
    /// The motor.
    pub motor: ferrocam::sizing::Motor,
    /// The gear.
    pub gear: ferrocam::sizing::Gear,
    /// Chebyshev degree of the optimized profile.
    pub degree: usize,
    /// Whether the load torque counts.
    pub load_torque: ferrocam::torque::LoadTorque,
}

/// Every section of a config, in the order of the file format's documentation.
pub const SECTIONS: [&str; 14] = [
    "cycle",
    "axis",
    "load",
    "optimize",
    "controller",
    "estimation",
    "simulation",
    "estimator",
    "online",
    "friction",
    "motor",
    "gear",
    "units",
    "robot",
];

/// The mechanism a config describes, as validated library values.
pub struct Machine {
    /// The servo axis.
    pub axis: Axis,
    /// The point-to-point cycle.
    pub cycle: CycleTimes,
    /// The load, checked over the whole stroke: in its domain, finite, J_r + J_l > 0.
    pub load: Box<dyn Load>,
}

impl Config {
    /// The built-in reference mechanism (every key at its default).
    #[must_use]
    pub fn reference() -> Self {
        Self::default()
    }

    /// Reads `path`, or returns the reference config when `path` is `None`.
    ///
    /// # Errors
    /// If the file cannot be read (the message names the path) or is not valid TOML for
    /// this schema (the message names the file, line and key).
    pub fn from_optional_file(path: Option<&Path>) -> Result<Self> {
        path.map_or_else(|| Ok(Self::reference()), Self::from_file)
    }

    /// Reads and parses the TOML file `path`.
    ///
    /// # Errors
    /// If the file cannot be read or does not match the schema; the message names the path
    /// and, for schema errors, the line and key.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::input::read_text(path, "config file", crate::input::MAX_CONFIG_BYTES)?;
        let mut config: Self = toml::from_str(&text)
            .with_context(|| format!("invalid config file {}", path.display()))?;
        let table: toml::Table = toml::from_str(&text)
            .with_context(|| format!("invalid config file {}", path.display()))?;
        config.written = table
            .iter()
            .map(|(section, value)| {
                let keys = value
                    .as_table()
                    .map(|t| t.keys().cloned().collect())
                    .unwrap_or_default();
                (section.clone(), keys)
            })
            .collect();
        config.source = Some(path.to_path_buf());
        Ok(config)
    }

    /// Notes for what the file spells out but `command` does not read: each section not in
    /// `used`, and each `(section, key)` of `ignored` — e.g. `[simulation] cycles` for
    /// `online`, which runs `[online] cycles` — with `why` said after it.
    #[must_use]
    pub fn unused(
        &self,
        command: &str,
        used: &[&str],
        ignored: &[(&str, &str, &str)],
    ) -> Vec<String> {
        let name = self.name();
        let mut notes = Vec::new();
        let unused: Vec<String> = self
            .written
            .iter()
            .filter(|(section, _)| !used.contains(&section.as_str()))
            .map(|(section, _)| format!("[{section}]"))
            .collect();
        if !unused.is_empty() {
            notes.push(format!(
                "{name}: {} {} ignored by `ferrocam {command}` (it reads {})",
                unused.join(", "),
                if unused.len() == 1 { "is" } else { "are" },
                used.iter()
                    .map(|s| format!("[{s}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        for (section, keys) in &self.written {
            for (s, key, why) in ignored {
                if s == section && keys.iter().any(|k| k == key) {
                    notes.push(format!(
                        "{name}: [{section}] {key} is ignored by `ferrocam {command}` ({why})"
                    ));
                }
            }
        }
        notes
    }

    /// Prints [`Config::unused`] on stderr as notes.
    pub fn note_unused(&self, command: &str, used: &[&str], ignored: &[(&str, &str, &str)]) {
        for note in self.unused(command, used, ignored) {
            eprintln!("note: {note}");
        }
    }

    /// This config as TOML with `[load]` replaced by the polynomial J_l(φ) = Σ a_i φ^i of
    /// `coefficients` [kg·m²] over the stroke, e.g. what `ferrocam estimate` fitted: a
    /// config every command reads, with `[cycle]`, `[axis]`, `[load]` and the sections that
    /// differ from their defaults.
    ///
    /// # Errors
    /// If the config cannot be written as TOML.
    pub fn with_polynomial_load(&self, coefficients: &[f64]) -> Result<String> {
        let config = Self {
            load: load::LoadSection::Polynomial {
                coefficients: coefficients.to_vec(),
            },
            ..self.clone()
        };
        let table = |c: &Self| toml::Table::try_from(c).context("cannot write the config as TOML");
        let (mut written, defaults) = (table(&config)?, table(&Self::reference())?);
        // Only what differs from the defaults, besides the mechanism itself, so that a
        // command reading it is told of no section it ignores without cause.
        written.retain(|section, value| {
            ["cycle", "axis", "load"].contains(&section) || defaults.get(section) != Some(value)
        });
        toml::to_string(&written).context("cannot write the config as TOML")
    }

    /// How error messages name this config: its path, or `built-in reference`.
    #[must_use]
    pub fn name(&self) -> String {
        self.source.as_ref().map_or_else(
            || "built-in reference".to_owned(),
            |p| p.display().to_string(),
        )
    }

    /// The directory relative paths in this config are resolved against.
    fn base_dir(&self) -> &Path {
        self.source
            .as_deref()
            .and_then(Path::parent)
            .unwrap_or_else(|| Path::new("."))
    }

    /// Builds and validates the axis, the cycle and the load. The load is checked over the
    /// whole stroke with [`ferrocam::load::check_motion`].
    ///
    /// # Errors
    /// The first invalid value, naming the config file, the section and key (or the table
    /// file and line) and the rule it broke.
    pub fn machine(&self) -> Result<Machine> {
        let name = self.name();
        let axis = self
            .axis
            .to_axis(self.motor.as_ref())
            .with_context(|| format!("{name}: [axis]"))?;
        let cycle = self
            .cycle
            .to_cycle()
            .and_then(|cycle| cycle.check_sampling(axis.sample_time).map(|()| cycle))
            .with_context(|| format!("{name}: [cycle] with [axis] sample_time"))?;
        let Some(gear) = self.gear()? else {
            let load = self
                .load
                .build(self.base_dir(), &cycle, &axis)
                .with_context(|| format!("{name}: [load]"))?;
            return Ok(Machine { axis, cycle, load });
        };
        // [load] and stroke_deg are on the load side: the other commands see the motor side
        // through a lossless gear.
        let load = self.load_side_load(&cycle, &axis)?;
        let reflected = ferrocam::sizing::Reflected::new(load, gear.ratio)?;
        let motor_cycle = CycleTimes {
            stroke: cycle.stroke * gear.ratio,
            ..cycle
        };
        Ok(Machine {
            axis,
            cycle: motor_cycle,
            load: Box::new(reflected),
        })
    }

    /// The validated `[gear]`, if any.
    ///
    /// # Errors
    /// A key that breaks its rule, naming the config and the section.
    pub fn gear(&self) -> Result<Option<ferrocam::sizing::Gear>> {
        self.gear
            .as_ref()
            .map(|g| g.to_gear())
            .transpose()
            .with_context(|| format!("{}: [gear]", self.name()))
    }

    /// `[load]` as given (on the load side when `[gear]` is present), checked over the
    /// stroke of `cycle` with the rotor inertia of `axis`.
    fn load_side_load(&self, cycle: &CycleTimes, axis: &Axis) -> Result<Box<dyn Load>> {
        self.load
            .build(self.base_dir(), cycle, axis)
            .with_context(|| format!("{}: [load]", self.name()))
    }

    /// What `ferrocam size` and `ferrocam cam` need: the load and the cycle on the load
    /// side, the motor (`[motor]`, or the reference motor of [`drive::reference_motor`] with
    /// `[axis]`'s rotor inertia and peak torque), the gear (direct drive without `[gear]`),
    /// the degree and the load-torque switch of `[optimize]`.
    ///
    /// # Errors
    /// The first invalid section or key, naming the config.
    pub fn sizing(&self) -> Result<Sizing> {
        let name = self.name();
        let axis = self
            .axis
            .to_axis(self.motor.as_ref())
            .with_context(|| format!("{name}: [axis]"))?;
        let section = self.motor.clone().unwrap_or_else(|| drive::MotorSection {
            rotor_inertia: axis.rotor_inertia,
            peak_torque: axis.peak_torque,
            ..drive::reference_motor()
        });
        let motor = section
            .to_motor()
            .with_context(|| format!("{name}: [motor]"))?;
        let cycle = self
            .cycle
            .to_cycle()
            .with_context(|| format!("{name}: [cycle]"))?;
        let gear = self.gear()?.unwrap_or(ferrocam::sizing::Gear::DIRECT);
        let load = self.load_side_load(&cycle, &axis)?;
        ferrocam::profile::Chebyshev::with_degree(
            ferrocam::profile::Direction::Forward,
            self.optimize.degree,
        )
        .with_context(|| format!("{name}: [optimize] degree"))?;
        Ok(Sizing {
            load,
            cycle,
            motor,
            gear,
            degree: self.optimize.degree,
            load_torque: self.optimize.load_torque(),
        })
    }

    /// The delta robot of `[robot]`, or the built-in reference robot without the section.
    ///
    /// # Errors
    /// The first invalid key, naming the config file and `[robot]`.
    pub fn delta_robot(&self) -> Result<ferrocam::robot::delta::DeltaRobot> {
        self.robot.as_ref().map_or_else(
            || Ok(ferrocam::robot::delta::DeltaRobot::reference()),
            |section| {
                section
                    .to_robot()
                    .with_context(|| format!("{}: [robot]", self.name()))
            },
        )
    }

    /// The configured load after a payload change of relative size `fraction` > −1, and
    /// what changed: a slider-crank's sledge mass × (1 + `fraction`), any other load
    /// × (1 + `fraction`) as a whole ([`ferrocam::load::Scaled`]); checked over the stroke.
    ///
    /// # Errors
    /// A fraction ≤ −1 or not finite, or a changed load that cannot carry the motion.
    pub fn changed_load(&self, fraction: f64) -> Result<(Box<dyn Load>, &'static str)> {
        anyhow::ensure!(
            fraction.is_finite() && fraction > -1.0,
            "the mass change must be > -1 (a fraction: 0.2 = +20 %), got {fraction}"
        );
        let name = self.name();
        let machine = self.machine()?;
        let factor = 1.0 + fraction;
        let crank = match &self.load {
            load::LoadSection::Reference {} => Some(load::SliderCrankSection::default()),
            load::LoadSection::SliderCrank(s) => Some(s.clone()),
            _ => None,
        };
        let (section, what) = match crank {
            Some(s) => (
                load::LoadSection::SliderCrank(load::SliderCrankSection {
                    sledge_mass: s.sledge_mass * factor,
                    ..s
                }),
                "sledge mass",
            ),
            None => {
                let scaled = ferrocam::load::Scaled::new(machine.load, factor)?;
                ferrocam::load::check_motion(
                    &scaled,
                    machine.axis.rotor_inertia,
                    0.0,
                    machine.cycle.stroke,
                )
                .with_context(|| format!("{name}: [load] after the mass change"))?;
                return Ok((Box::new(scaled), "load inertia"));
            }
        };
        let changed = section
            .build(self.base_dir(), &machine.cycle, &machine.axis)
            .with_context(|| format!("{name}: [load] after the mass change"))?;
        Ok((changed, what))
    }

    /// The closed loop's settings for `machine` from `[controller]`, `[simulation]` and, if
    /// `estimate`, the estimation movement of `[estimation]` in
    /// `[simulation] estimation_cycle`; measurement realism if `noise` or
    /// `[simulation] noise`.
    ///
    /// # Errors
    /// An invalid gain or measurement part, naming the config and section.
    pub fn simulation_config(
        &self,
        machine: &Machine,
        estimate: bool,
        noise: bool,
    ) -> Result<ferrocam::sim::SimulationConfig> {
        let name = self.name();
        let section = &self.simulation;
        let estimation = estimate.then_some(ferrocam::sim::EstimationSettings {
            cycle: section.estimation_cycle,
            frequency: self.estimation.frequency,
            amplitude: self.estimation.amplitude,
            slowdown: self.estimation.slowdown,
            settle_tolerance: section.settle_tolerance,
            max_settle_time: section.max_settle_time,
        });
        Ok(ferrocam::sim::SimulationConfig {
            axis: machine.axis,
            cycle: machine.cycle,
            gains: self
                .controller
                .to_gains()
                .with_context(|| format!("{name}: [controller]"))?,
            feedforward: section.feedforward,
            estimation,
            measurement: section
                .measurement(noise)
                .with_context(|| format!("{name}: [simulation]"))?,
        })
    }
}

//! The on-line optimization experiment as a job (§4–5 of Vanbecelaere et al. (2022)): a config and the command-line
//! overrides become a validated [`Job`]; [`solve`] runs the on-line loop and the off-line
//! comparisons on the true load; [`Outcome::table1`] and [`Outcome::change_table`] give the
//! reductions of Table 1 and of the payload change. `ferrocam online`, `ferrocam demo` and
//! the Python bindings run it.

use std::time::Instant;

use anyhow::{Context, Result};
use ferrocam::estimate::EstimatorConfig;
use ferrocam::load::Load;
use ferrocam::profile::Phase;
use ferrocam::sim::{
    AdaptiveRun, AdaptiveSettings, CycleRecord, EventTime, MovementSummary, OfflineRun, OneMass,
    Payload, Plant, Reduction, SimError, Simulation, SimulationConfig, TwoMass, offline_comparison,
    phase_name, run_adaptive,
};

use crate::config::simulation::PlantKind;
use crate::config::{Config, Machine};

/// A payload change given on the command line: `F@CYCLE`, e.g. `0.2@4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassChange {
    /// Relative change F (> −1; 0 = none).
    pub fraction: f64,
    /// 1-based cycle.
    pub cycle: u32,
}

/// Parses `F@CYCLE`.
///
/// # Errors
/// A message naming the part that is wrong.
pub fn parse_mass_change(text: &str) -> Result<MassChange, String> {
    let (f, c) = text
        .split_once('@')
        .ok_or_else(|| format!("expected F@CYCLE (e.g. 0.2@4), got `{text}`"))?;
    let fraction: f64 = f
        .trim()
        .parse()
        .map_err(|_| format!("F in F@CYCLE must be a number (0.2 = +20 %), got `{f}`"))?;
    if !(fraction.is_finite() && fraction > -1.0) {
        return Err(format!("F in F@CYCLE must be > -1, got {fraction}"));
    }
    let cycle: u32 = c
        .trim()
        .parse()
        .map_err(|_| format!("CYCLE in F@CYCLE must be a whole number >= 1, got `{c}`"))?;
    if cycle == 0 {
        return Err("CYCLE in F@CYCLE must be >= 1, got 0".to_owned());
    }
    Ok(MassChange { fraction, cycle })
}

/// Arguments of `ferrocam online`.
/// The payload change of a job.
pub struct Change {
    /// When.
    pub event: EventTime,
    /// F.
    pub fraction: f64,
    /// What was scaled ("sledge mass" or "load inertia").
    pub what: &'static str,
    /// The load after it.
    pub load: Box<dyn Load>,
}

/// What to run: the validated settings.
pub struct Job {
    /// Where the config came from.
    pub name: String,
    /// Whether the config is the built-in reference (then the published figures are shown).
    pub reference: bool,
    /// The mechanism.
    pub machine: Machine,
    /// The closed loop, with the first estimation movement.
    pub simulation: SimulationConfig,
    /// The estimator.
    pub estimator: EstimatorConfig,
    /// The loop.
    pub settings: AdaptiveSettings,
    /// The plant model.
    pub plant: PlantKind,
    /// The payload change, if any.
    pub change: Option<Change>,
}

impl Job {
    /// The job `config` describes, with the command-line overrides.
    ///
    /// # Errors
    /// The first invalid value, naming the config, section and key or the option.
    pub fn new(
        config: &Config,
        reference: bool,
        cycles: Option<u32>,
        mass_change: Option<MassChange>,
        degree: Option<usize>,
    ) -> Result<Self> {
        let name = config.name();
        let machine = config.machine()?;
        let section = &config.online;
        let simulation = config.simulation_config(&machine, true, section.noise)?;
        let estimation = simulation
            .estimation
            .unwrap_or_else(ferrocam::reference::estimation);
        let (cycles, source) = match cycles {
            Some(n) => (n, "--cycles".to_owned()),
            None => (section.cycles, format!("{name}: [online] cycles")),
        };
        anyhow::ensure!(
            estimation.cycle >= 2,
            "{name}: [simulation] estimation_cycle must be >= 2 for the on-line loop (cycle 1 \
             runs cheb5 at full speed), got {}",
            estimation.cycle
        );
        anyhow::ensure!(
            cycles > estimation.cycle,
            "{source} must be >= {} (cheb5, the estimation in cycle {}, then an optimized \
             cycle), got {cycles}",
            estimation.cycle + 1,
            estimation.cycle
        );
        let (degree, degree_source) = match (degree, section.degree) {
            (Some(d), _) => (d, "--degree".to_owned()),
            (None, Some(d)) => (d, format!("{name}: [online] degree")),
            (None, None) => (config.optimize.degree, format!("{name}: [optimize] degree")),
        };
        ferrocam::profile::Chebyshev::with_degree(ferrocam::profile::Direction::Forward, degree)
            .context(degree_source)?;
        let settings = section
            .settings(cycles, degree, config.optimize.load_torque())
            .with_context(|| format!("{name}: [online]"))?;
        let estimator = config
            .estimator
            .to_config(
                &machine.axis,
                &machine.cycle,
                &*machine.load,
                estimation.frequency,
                estimation.slowdown,
            )
            .with_context(|| name.clone())?;
        let (fraction, cycle, source) = match mass_change {
            Some(m) => (m.fraction, m.cycle, "--mass-change".to_owned()),
            None => (
                section.mass_change,
                section.mass_change_cycle,
                format!("{name}: [online] mass_change"),
            ),
        };
        let change = if fraction == 0.0 {
            None
        } else {
            anyhow::ensure!(
                (1..=cycles).contains(&cycle),
                "{source}: the change must happen in cycle 1 to {cycles} (the run's cycles), \
                 got cycle {cycle}"
            );
            let (load, what) = config.changed_load(fraction).context(source.clone())?;
            let event = EventTime {
                cycle,
                phase: Phase::from(section.mass_change_phase),
                offset: section.mass_change_offset,
            };
            Some(Change {
                event,
                fraction,
                what,
                load,
            })
        };
        let job = Self {
            name,
            reference,
            machine,
            simulation,
            estimator,
            settings,
            plant: config.simulation.plant,
            change,
        };
        job.check_size()?;
        Ok(job)
    }

    /// Builds the closed loop of the run (plant, stability, estimation timing) and checks
    /// its size against the simulator's budget, without running it.
    fn check_size(&self) -> Result<()> {
        let (axis, stroke) = (self.machine.axis, self.machine.cycle.stroke);
        let load: &dyn Load = &*self.machine.load;
        let cycles = self.settings.cycles;
        let result = match self.plant {
            PlantKind::TwoMass => TwoMass::new(&axis, load, stroke)
                .and_then(|p| Simulation::cheb5(self.simulation, p, load))
                .and_then(|sim| sim.check_run(cycles)),
            PlantKind::OneMass => OneMass::new(&axis, load, stroke)
                .and_then(|p| Simulation::cheb5(self.simulation, p, load))
                .and_then(|sim| sim.check_run(cycles)),
        };
        result.map(|_| ()).with_context(|| {
            format!(
                "{}: [simulation], [controller], [estimation] and [cycle]",
                self.name
            )
        })
    }

    /// The plant's load after the change (the configured one without a change).
    #[must_use]
    pub fn changed_load(&self) -> &dyn Load {
        self.change
            .as_ref()
            .map_or(&*self.machine.load, |c| &*c.load)
    }
}

/// What a job produced.
pub struct Outcome {
    /// The on-line run.
    pub run: AdaptiveRun,
    /// The off-line optimum on the configured load.
    pub offline: OfflineRun,
    /// The off-line optimum on the changed load.
    pub offline_changed: Option<OfflineRun>,
}

/// Runs the on-line loop and the off-line comparisons.
///
/// # Errors
/// If the simulation, the estimator or an optimization cannot run, or a movement's figures
/// are not finite numbers.
pub fn solve(job: &Job) -> Result<Outcome> {
    let (axis, stroke) = (job.machine.axis, job.machine.cycle.stroke);
    let outcome = match job.plant {
        PlantKind::TwoMass => solve_on(job, |load| TwoMass::new(&axis, load, stroke)),
        PlantKind::OneMass => solve_on(job, |load| OneMass::new(&axis, load, stroke)),
    }?;
    check_figures(&outcome).with_context(|| format!("{}: the on-line run", job.name))?;
    Ok(outcome)
}

fn solve_on<'a, P, F>(job: &'a Job, make: F) -> Result<Outcome>
where
    P: Plant<Load = Payload<&'a dyn Load>>,
    F: Fn(Payload<&'a dyn Load>) -> Result<P, SimError>,
{
    let context = || {
        format!(
            "{}: [simulation], [controller], [estimation] and [cycle]",
            job.name
        )
    };
    let j_r = job.machine.axis.rotor_inertia;
    let before: &dyn Load = &*job.machine.load;
    let after = job.changed_load();
    let payload = |a: &'a dyn Load, b: &'a dyn Load| -> Result<Payload<&'a dyn Load>> {
        Payload::new(a, b, j_r, job.machine.cycle.stroke).with_context(context)
    };
    let start = Instant::now();
    let mut clock = || start.elapsed().as_secs_f64();
    let run = run_adaptive(
        job.simulation,
        &job.estimator,
        make(payload(before, after)?).with_context(context)?,
        before,
        &job.settings,
        job.change.as_ref().map(|c| &c.event),
        &mut clock,
    )
    .with_context(context)?;
    let offline = |load: &'a dyn Load| -> Result<OfflineRun> {
        offline_comparison(
            job.simulation,
            make(payload(load, load)?).with_context(context)?,
            load,
            &job.settings,
        )
        .with_context(|| format!("{}: the off-line comparison", job.name))
    };
    Ok(Outcome {
        offline: offline(before)?,
        offline_changed: job.change.as_ref().map(|_| offline(after)).transpose()?,
        run,
    })
}

/// Reductions of an optimized cycle against a reference cycle, on-line and off-line.
pub struct Comparison {
    /// The optimized cycle.
    pub cycle: u32,
    /// On-line (forward, backward).
    pub online: (Reduction, Reduction),
    /// Off-line on the true load (forward, backward).
    pub offline: (Reduction, Reduction),
    /// On-line T_RMS over the off-line optimum's, minus 1 (forward, backward).
    pub gap: (f64, f64),
}

/// The rows of a comparison table: T_RMS, then T_max.
pub const METRICS: [&str; 2] = ["T_RMS", "T_max"];

/// Row `metric` (index into [`METRICS`]) of `r`.
#[must_use]
fn metric(r: &Reduction, metric: usize) -> f64 {
    if metric == 0 { r.rms } else { r.peak }
}

impl Comparison {
    /// On-line A→B, B→A, off-line A→B, B→A of row `m` (index into [`METRICS`]).
    #[must_use]
    pub fn cells(&self, m: usize) -> [String; 4] {
        [
            percent(metric(&self.online.0, m)),
            percent(metric(&self.online.1, m)),
            percent(metric(&self.offline.0, m)),
            percent(metric(&self.offline.1, m)),
        ]
    }

    /// "A→B +0.60 %, B→A +0.72 %": the on-line T_RMS over the off-line optimum.
    #[must_use]
    pub fn gap_text(&self) -> String {
        format!("A→B {}, B→A {}", percent2(self.gap.0), percent2(self.gap.1))
    }
}

/// The mass-change table: the first cycle optimized on an estimate of the changed load
/// against cheb5 on the changed load.
pub struct ChangeTable {
    /// The estimation that produced it.
    pub estimation_cycle: u32,
    /// The reductions.
    pub comparison: Comparison,
}

fn pair(a: &CycleRecord, b: &CycleRecord) -> (Reduction, Reduction) {
    (
        Reduction::between(&a.forward, &b.forward),
        Reduction::between(&a.backward, &b.backward),
    )
}

fn gap(online: &CycleRecord, offline: &CycleRecord) -> (f64, f64) {
    let rel = |a: &MovementSummary, b: &MovementSummary| a.rms_torque / b.rms_torque - 1.0;
    (
        rel(&online.forward, &offline.forward),
        rel(&online.backward, &offline.backward),
    )
}

impl Outcome {
    /// T_RMS of cycle `c` vs cycle 1, forward and backward, as percentages ("—" for the
    /// slowed estimation movement).
    #[must_use]
    pub fn rms_vs_cycle1(&self, c: &CycleRecord) -> (String, String) {
        let dash = || "—".to_owned();
        let Some(first) = self.run.cycle(1) else {
            return (dash(), dash());
        };
        let (f, b) = pair(first, c);
        (
            percent(f.rms),
            if c.estimation { dash() } else { percent(b.rms) },
        )
    }

    /// Table 1 (the first optimized cycle vs cycle 1), if an optimized cycle on the
    /// unchanged load ran.
    #[must_use]
    pub fn table1(&self) -> Option<Comparison> {
        let first = self.run.cycle(1)?;
        let optimized = self.run.first_optimized_cycle(false)?;
        // A change before that cycle ended makes the comparison meaningless.
        if self
            .run
            .payload_changed_in
            .is_some_and(|c| c <= optimized.index)
        {
            return None;
        }
        Some(Comparison {
            cycle: optimized.index,
            online: pair(first, optimized),
            offline: self.offline.reductions(),
            gap: gap(optimized, &self.offline.optimized),
        })
    }

    /// The mass-change table, if a cycle optimized on the changed load ran.
    #[must_use]
    pub fn change_table(&self) -> Option<ChangeTable> {
        let offline = self.offline_changed.as_ref()?;
        let update = self.run.first_applied(true)?;
        let optimized = self.run.first_optimized_cycle(true)?;
        Some(ChangeTable {
            estimation_cycle: update.cycle,
            comparison: Comparison {
                cycle: optimized.index,
                online: pair(&offline.cheb5, optimized),
                offline: offline.reductions(),
                gap: gap(optimized, &offline.optimized),
            },
        })
    }
}

/// A relative change as a signed percentage, e.g. `−37.0 %`.
#[must_use]
pub fn percent(change: f64) -> String {
    let tenths = (1000.0 * change).round();
    let v = if tenths == 0.0 { 0.0 } else { tenths / 10.0 };
    format!("{v:+.1} %").replace('-', "−")
}

/// The same with two decimals (for gaps near zero).
#[must_use]
pub fn percent2(change: f64) -> String {
    format!("{:+.2} %", 100.0 * change).replace('-', "−")
}

/// Every movement's figures must be finite numbers before they are reported.
fn check_figures(outcome: &Outcome) -> Result<()> {
    let runs = [&outcome.offline.cheb5, &outcome.offline.optimized]
        .into_iter()
        .chain(outcome.run.cycles.iter())
        .chain(
            outcome
                .offline_changed
                .iter()
                .flat_map(|o| [&o.cheb5, &o.optimized]),
        );
    for c in runs {
        for m in [&c.forward, &c.backward] {
            anyhow::ensure!(
                m.rms_torque.is_finite() && m.max_torque.is_finite() && m.rms_torque > 0.0,
                "the {} movement of cycle {} has T_RMS = {} N·m, T_max = {} N·m: not a usable figure",
                phase_name(m.phase),
                m.cycle,
                m.rms_torque,
                m.max_torque
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_change_syntax() {
        assert_eq!(
            parse_mass_change("0.2@4"),
            Ok(MassChange {
                fraction: 0.2,
                cycle: 4
            })
        );
        assert_eq!(parse_mass_change("-0.1@ 2").map(|m| m.cycle), Ok(2));
        for (bad, says) in [
            ("0.2", "expected F@CYCLE"),
            ("x@4", "F in F@CYCLE must be a number"),
            ("-1@4", "must be > -1"),
            ("inf@4", "must be > -1"),
            ("0.2@0", "must be >= 1, got 0"),
            ("0.2@two", "whole number"),
        ] {
            let e = parse_mass_change(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn percentages_use_a_true_minus_and_no_negative_zero() {
        assert_eq!(percent(-0.37004), "−37.0 %");
        assert_eq!(percent(-0.00001), "+0.0 %");
        assert_eq!(percent2(0.006), "+0.60 %");
    }
}

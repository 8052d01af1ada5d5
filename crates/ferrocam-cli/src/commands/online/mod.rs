//! `ferrocam online [CONFIG] [--cycles N] [--mass-change F@CYCLE] [--out DIR] [--json]`:
//! on-line motion profile optimization end to end (§4–5 of Vanbecelaere et al. (2022)): cheb5, estimation,
//! optimized cycles, a payload change and the re-optimization, against the off-line
//! optimum on the true load. Prints Table 1 of that work and the mass-change table, writes
//! `report.html`.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context, Result};
use ferrocam::estimate::EstimatorConfig;
use ferrocam::load::Load;
use ferrocam::profile::Phase;
use ferrocam::sim::{
    AdaptiveRun, AdaptiveSettings, Cause, CycleRecord, EstimationSettings, EventTime,
    MovementSummary, OfflineRun, OneMass, Payload, Plant, Reduction, Rejection, SimError,
    Simulation, SimulationConfig, TwoMass, Update, offline_comparison, phase_name, run_adaptive,
};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::simulation::PlantKind;
use ferrocam_cli::config::{Config, Machine};
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::warnings::Warnings;
use serde::Serialize;

mod report;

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
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Number of cycles (default `[online] cycles`, 6), more than the estimation cycle.
    #[arg(long, value_name = "N")]
    cycles: Option<u32>,
    /// Payload change F at cycle CYCLE (phase and offset from `[online]`): the sledge mass
    /// × (1 + F) for a slider-crank, the load × (1 + F) otherwise; `0@1` for none.
    /// Default `[online] mass_change`@`mass_change_cycle` (0.2@4).
    #[arg(long, value_name = "F@CYCLE", value_parser = parse_mass_change)]
    mass_change: Option<MassChange>,
    /// Chebyshev degree of the optimized profiles, 5 to 31 (default `[online] degree`, else
    /// `[optimize] degree`, 7).
    #[arg(long, value_name = "N")]
    degree: Option<usize>,
}

/// The sections `online` (and `demo`) read.
pub const SECTIONS: [&str; 9] = [
    "cycle",
    "axis",
    "load",
    "optimize",
    "controller",
    "estimation",
    "simulation",
    "estimator",
    "online",
];

/// Keys of the sections read that the on-line loop does not use, and why.
pub const IGNORED: [(&str, &str, &str); 3] = [
    ("simulation", "cycles", "it runs [online] cycles"),
    ("simulation", "noise", "it uses [online] noise"),
    ("optimize", "direction", "it optimizes both movements"),
];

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
/// If the simulation, the estimator or an optimization cannot run.
pub fn solve(job: &Job) -> Result<Outcome> {
    let (axis, stroke) = (job.machine.axis, job.machine.cycle.stroke);
    match job.plant {
        PlantKind::TwoMass => solve_on(job, |load| TwoMass::new(&axis, load, stroke)),
        PlantKind::OneMass => solve_on(job, |load| OneMass::new(&axis, load, stroke)),
    }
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

/// Table 1 of Vanbecelaere et al. (2022) (their own pick-and-place unit; not our mechanism): on-line A→B,
/// B→A and off-line A→B, (T_RMS, T_max).
pub const PAPER_TABLE1: [(f64, f64); 3] = [(-0.352, -0.449), (-0.282, -0.161), (-0.386, -0.436)];

/// Why an update happened, in words.
#[must_use]
pub fn cause_text(cause: &Cause) -> String {
    match cause {
        Cause::First => "first estimation".to_owned(),
        Cause::Schedule => "scheduled re-estimation".to_owned(),
        Cause::RmsRise { cycle, phase, rise } => format!(
            "T_RMS of {} in cycle {cycle} rose {}",
            arrow(*phase),
            percent(*rise)
        ),
    }
}

/// `A→B` or `B→A`.
#[must_use]
pub fn arrow(phase: Phase) -> &'static str {
    match phase {
        Phase::Backward => "B→A",
        _ => "A→B",
    }
}

/// What became of an update, in words.
#[must_use]
pub fn outcome_text(u: &Update) -> String {
    match (&u.rejected, u.applied_from) {
        (Some(Rejection::NoEstimate), _) => "rejected: no usable estimate".to_owned(),
        (Some(Rejection::Fit(e)), _) => format!("rejected: the fit is no valid load ({e})"),
        (Some(Rejection::Optimize(e)), _) => format!("rejected: the optimization failed ({e})"),
        (Some(Rejection::Reverses(d)), _) => {
            format!("rejected: the {d:?} optimum reverses inside the stroke")
        }
        (None, Some(c)) => format!("optimized profiles from cycle {c}"),
        (None, None) => "the run ended before the new profiles".to_owned(),
    }
}

/// The human-readable tables: the run's header, the cycle table, the estimations, Table 1
/// and the mass change.
#[must_use]
pub fn text(job: &Job, outcome: &Outcome) -> String {
    let mut s = String::new();
    let est = job
        .simulation
        .estimation
        .unwrap_or_else(ferrocam::reference::estimation);
    header_text(&mut s, job, &est);
    cycles_text(&mut s, job, outcome, &est);
    updates_text(&mut s, outcome);
    table1_text(&mut s, job, outcome);
    change_text(&mut s, job, outcome);
    // No trailing blanks where a row has no event.
    s.lines()
        .map(str::trim_end)
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The title, the plant, the noise and the estimation settings.
fn header_text(s: &mut String, job: &Job, est: &EstimationSettings) {
    let noise = job.simulation.measurement;
    let _ = writeln!(
        s,
        "On-line motion profile optimization (Vanbecelaere et al., 2022, §4–5) — {}",
        job.name
    );
    let _ = writeln!(
        s,
        "  {} plant, {}; estimation: {} Hz, {} N·m injected, B→A slowed ×{}",
        job.plant.name(),
        match noise.encoder_counts {
            Some(counts) => format!(
                "noise preset on ({counts}-count encoder, σ = {} N·m torque noise)",
                noise.torque_noise
            ),
            None => "ideal sensors".to_owned(),
        },
        est.frequency,
        est.amplitude,
        est.slowdown
    );
    let _ = writeln!(s);
}

/// One row per cycle: the RMS and peak torques, the change against cycle 1, the profile's
/// free coefficients and the events.
fn cycles_text(s: &mut String, job: &Job, outcome: &Outcome, est: &EstimationSettings) {
    let _ = writeln!(
        s,
        "  cycle  profile  A→B T_RMS  T_max [N·m]  B→A T_RMS  T_max [N·m]  δRMS A→B  δRMS B→A           p6           p7  event"
    );
    let limit = job.machine.axis.peak_torque;
    let mut saturated = false;
    for c in &outcome.run.cycles {
        let mut star = |m: &MovementSummary| {
            if m.saturated_samples > 0 {
                saturated = true;
                "*"
            } else {
                " "
            }
        };
        let free = c.forward_profile.free_coefficients();
        let coefficient = |i: usize| free.get(i).map_or("—".to_owned(), |p| format!("{p:+.8}"));
        let mut events = Vec::new();
        if c.estimation {
            events.push(format!("estimation (B→A ×{})", est.slowdown));
        }
        if let Some(change) = &job.change
            && change.event.cycle == c.index
        {
            events.push(format!(
                "{} {} ({})",
                change.what,
                percent(change.fraction),
                phase_name(change.event.phase)
            ));
        }
        let (fs, bs) = (star(&c.forward), star(&c.backward));
        let delta = outcome.rms_vs_cycle1(c);
        let _ = writeln!(
            s,
            "  {:5}  cheb{:<3}  {:9.3}  {:10.3}{fs}  {:9.3}  {:10.3}{bs}  {:>8}  {:>8}  {:>11}  {:>11}  {}",
            c.index,
            c.forward_profile.degree(),
            c.forward.rms_torque,
            c.forward.max_torque,
            c.backward.rms_torque,
            c.backward.max_torque,
            delta.0,
            delta.1,
            coefficient(0),
            coefficient(1),
            events.join("; ")
        );
    }
    if saturated {
        let _ = writeln!(
            s,
            "  * the drive saturated at its peak torque of {limit} N·m"
        );
    }
    let _ = writeln!(s);
}

/// One line per estimation and what became of it.
fn updates_text(s: &mut String, outcome: &Outcome) {
    for u in &outcome.run.updates {
        let _ = writeln!(
            s,
            "  Estimation in cycle {} ({}): ε = {} (RMS error of Ĵ_l / mean J_l); solve {:.2} ms of t_A = {:.0} ms{}; {}",
            u.cycle,
            cause_text(&u.cause),
            if u.fit_error.is_finite() {
                format!("{:.2} %", 100.0 * u.fit_error)
            } else {
                "—".to_owned()
            },
            u.solve_time * 1e3,
            u.available_time * 1e3,
            if u.overrun {
                " — OVERRUN, one cycle late"
            } else {
                ""
            },
            outcome_text(u)
        );
    }
    let _ = writeln!(s);
}

/// Table 1 of Vanbecelaere et al. (2022) as computed in this run, beside the published one
/// on the reference mechanism.
fn table1_text(s: &mut String, job: &Job, outcome: &Outcome) {
    match outcome.table1() {
        Some(t) => {
            let _ = writeln!(
                s,
                "Table 1 — optimized cycle {} vs cycle 1 (computed in this run{})",
                t.cycle,
                if job.reference {
                    "; the published figures are Vanbecelaere et al.'s (2022), for their own machine"
                } else {
                    ""
                }
            );
            let published = job.reference;
            let _ = writeln!(
                s,
                "           on-line            off-line (true J_l){}",
                if published {
                    "   published on-line  published off-line"
                } else {
                    ""
                }
            );
            let _ = writeln!(
                s,
                "           A→B       B→A      A→B       B→A{}",
                if published {
                    "        A→B       B→A      A→B"
                } else {
                    ""
                }
            );
            for (m, label) in METRICS.iter().enumerate() {
                let [a, b, c, d] = t.cells(m);
                let _ = write!(s, "  {label}  {a:>8}  {b:>8}  {c:>8}  {d:>8}");
                if published {
                    let [e, f, g] = PAPER_TABLE1.map(|p| percent([p.0, p.1][m]));
                    let _ = write!(s, "     {e:>8}  {f:>8}  {g:>8}");
                }
                let _ = writeln!(s);
            }
            let _ = writeln!(
                s,
                "  on-line T_RMS over the off-line optimum: {}",
                t.gap_text()
            );
        }
        None => {
            let _ = writeln!(
                s,
                "Table 1 — no optimized cycle on the unchanged load in this run (more cycles, or a later mass change)"
            );
        }
    }
}

/// The mass change and the comparison on the changed load.
fn change_text(s: &mut String, job: &Job, outcome: &Outcome) {
    if let Some(change) = &job.change {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "Mass change — {} {} in cycle {}, {}",
            change.what,
            percent(change.fraction),
            change.event.cycle,
            phase_name(change.event.phase)
        );
        match outcome.change_table() {
            Some(t) => {
                let c = &t.comparison;
                let _ = writeln!(
                    s,
                    "  re-estimated in cycle {}; optimized cycle {} vs cheb5 on the changed load",
                    t.estimation_cycle, c.cycle
                );
                let _ = writeln!(s, "           on-line            off-line (true J_l)");
                let _ = writeln!(s, "           A→B       B→A      A→B       B→A");
                for (m, label) in METRICS.iter().enumerate() {
                    let [a, b, c, d] = c.cells(m);
                    let _ = writeln!(s, "  {label}  {a:>8}  {b:>8}  {c:>8}  {d:>8}");
                }
                let _ = writeln!(
                    s,
                    "  on-line T_RMS over the off-line optimum: {}",
                    c.gap_text()
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "  no cycle optimized on an estimate of the changed load in this run (more cycles, or an RMS trigger / schedule in [online])"
                );
            }
        }
    }
}

#[derive(Serialize)]
struct MovementJson<'a> {
    rms: f64,
    peak: f64,
    saturated_samples: usize,
    free_coefficients: &'a [f64],
}

#[derive(Serialize)]
struct CycleJson<'a> {
    index: u32,
    estimation: bool,
    forward: MovementJson<'a>,
    backward: MovementJson<'a>,
}

#[derive(Serialize)]
struct ReductionJson {
    rms_reduction: f64,
    peak_reduction: f64,
}

#[derive(Serialize)]
struct PairJson {
    forward: ReductionJson,
    backward: ReductionJson,
}

#[derive(Serialize)]
struct GapJson {
    forward: f64,
    backward: f64,
}

#[derive(Serialize)]
struct EstimateJson {
    normalized_rms_error: f64,
}

#[derive(Serialize)]
struct UpdateJson {
    cycle: u32,
    cause: String,
    normalized_rms_error: f64,
    solve_time_s: f64,
    available_time_s: f64,
    overrun: bool,
    applied_from: Option<u32>,
    outcome: String,
}

#[derive(Serialize)]
struct ChangeJson {
    fraction: f64,
    what: &'static str,
    cycle: u32,
    phase: &'static str,
    estimation_cycle: Option<u32>,
    optimized_cycle: Option<u32>,
    online_vs_cheb5: Option<PairJson>,
    offline_vs_cheb5: Option<PairJson>,
    online_over_offline_rms: Option<GapJson>,
}

#[derive(Serialize)]
struct Json<'a> {
    cycles: Vec<CycleJson<'a>>,
    optimized_cycle: Option<u32>,
    online_vs_cycle1: Option<PairJson>,
    offline_vs_cycle1: PairJson,
    online_over_offline_rms: Option<GapJson>,
    estimate: Option<EstimateJson>,
    solve_time_s: Option<f64>,
    updates: Vec<UpdateJson>,
    mass_change: Option<ChangeJson>,
    warnings: &'a Warnings,
}

fn pair_json(p: &(Reduction, Reduction)) -> PairJson {
    let one = |r: &Reduction| ReductionJson {
        rms_reduction: r.rms,
        peak_reduction: r.peak,
    };
    PairJson {
        forward: one(&p.0),
        backward: one(&p.1),
    }
}

fn movement_json<'a>(m: &MovementSummary, free: &'a [f64]) -> MovementJson<'a> {
    MovementJson {
        rms: m.rms_torque,
        peak: m.max_torque,
        saturated_samples: m.saturated_samples,
        free_coefficients: free,
    }
}

/// The `--json` record (stable field names; reductions as negative fractions).
///
/// # Errors
/// If serialization fails.
pub fn json(job: &Job, outcome: &Outcome, warnings: &Warnings) -> Result<String> {
    let t1 = outcome.table1();
    let first = outcome.run.updates.first();
    let change_table = outcome.change_table();
    let record = Json {
        cycles: outcome
            .run
            .cycles
            .iter()
            .map(|c| CycleJson {
                index: c.index,
                estimation: c.estimation,
                forward: movement_json(&c.forward, c.forward_profile.free_coefficients()),
                backward: movement_json(&c.backward, c.backward_profile.free_coefficients()),
            })
            .collect(),
        optimized_cycle: t1.as_ref().map(|t| t.cycle),
        online_vs_cycle1: t1.as_ref().map(|t| pair_json(&t.online)),
        offline_vs_cycle1: pair_json(&outcome.offline.reductions()),
        online_over_offline_rms: t1.as_ref().map(|t| GapJson {
            forward: t.gap.0,
            backward: t.gap.1,
        }),
        estimate: first.map(|u| EstimateJson {
            normalized_rms_error: u.fit_error,
        }),
        solve_time_s: first.map(|u| u.solve_time),
        updates: outcome
            .run
            .updates
            .iter()
            .map(|u| UpdateJson {
                cycle: u.cycle,
                cause: cause_text(&u.cause),
                normalized_rms_error: u.fit_error,
                solve_time_s: u.solve_time,
                available_time_s: u.available_time,
                overrun: u.overrun,
                applied_from: u.applied_from,
                outcome: outcome_text(u),
            })
            .collect(),
        mass_change: job.change.as_ref().map(|c| ChangeJson {
            fraction: c.fraction,
            what: c.what,
            cycle: c.event.cycle,
            phase: phase_name(c.event.phase),
            estimation_cycle: change_table.as_ref().map(|t| t.estimation_cycle),
            optimized_cycle: change_table.as_ref().map(|t| t.comparison.cycle),
            online_vs_cheb5: change_table
                .as_ref()
                .map(|t| pair_json(&t.comparison.online)),
            offline_vs_cheb5: outcome
                .offline_changed
                .as_ref()
                .map(|o| pair_json(&o.reductions())),
            online_over_offline_rms: change_table.as_ref().map(|t| GapJson {
                forward: t.comparison.gap.0,
                backward: t.comparison.gap.1,
            }),
        }),
        warnings,
    };
    // NaN (an update without a fit) is not JSON: serde_json writes null for it.
    Ok(serde_json::to_string(&record)?)
}

/// Runs a job: prints the tables (or the JSON) and writes `report.html` into `out`.
///
/// # Errors
/// If the job cannot run or the report cannot be written.
pub fn execute(job: &Job, out: &std::path::Path, as_json: bool) -> Result<()> {
    let outcome = solve(job)?;
    check_figures(&outcome).with_context(|| format!("{}: the on-line run", job.name))?;
    let mut warnings = Warnings::default();
    warnings.extend(saturation_warnings(job, &outcome));
    warnings.extend(fit_warnings(job, &outcome.run));
    warnings.extend(update_warnings(&outcome.run));
    let text = text(job, &outcome);
    let dir = OutDir::create(out)?;
    report::build(job, &outcome, &text)?.save(&dir, "report.html")?;
    dir.commit()?;
    warnings.emit();
    if as_json {
        return print(&format!("{}\n", json(job, &outcome, &warnings)?));
    }
    let report = out.join("report.html");
    print(&format!("{text}\n  wrote {}\n", report.display()))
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

/// One warning per on-line cycle in which the drive saturated.
fn saturation_warnings(job: &Job, outcome: &Outcome) -> Vec<String> {
    let peak = job.machine.axis.peak_torque;
    outcome
        .run
        .cycles
        .iter()
        .flat_map(|c| [(c.index, &c.forward), (c.index, &c.backward)])
        .filter(|(_, m)| m.saturated_samples > 0)
        .map(|(cycle, m)| {
            format!(
                "the drive saturated at its peak torque of {peak} N·m in {} samples of the {} movement of cycle {cycle} ([axis] peak_torque)",
                m.saturated_samples,
                phase_name(m.phase)
            )
        })
        .collect()
}

/// Estimates that were not applied and solves that overran the rest in A.
fn update_warnings(run: &AdaptiveRun) -> Vec<String> {
    let mut warnings = Vec::new();
    for u in &run.updates {
        if u.rejected.is_some() {
            warnings.push(format!(
                "the estimation of cycle {} was not applied: {}",
                u.cycle,
                outcome_text(u)
            ));
        }
        if u.overrun {
            warnings.push(format!(
                "the solve after the estimation of cycle {} took {:.2} ms, longer than t_A = {:.2} ms: its profiles start one cycle late",
                u.cycle,
                u.solve_time * 1e3,
                u.available_time * 1e3
            ));
        }
    }
    warnings
}

/// A fit this far from the plant's true load ([`ferrocam::estimate::fit_error`]) is
/// reported: twice the 3 % Vanbecelaere et al. (2022) found on their machine and the 2.6 % of the reference
/// demo, so the noise preset never raises it, while a model the estimator does not
/// describe (a one-mass plant: 34 %) always does.
pub const FIT_WARNING: f64 = 0.06;

/// Warnings for fits that were applied although they are far from the plant's load — the
/// estimator's conversion (eq. 15–16) assumes the two-mass plant, so a mismatch between
/// model and plant biases the estimate without any other sign.
fn fit_warnings(job: &Job, run: &AdaptiveRun) -> Vec<String> {
    let hint = match job.plant {
        PlantKind::OneMass => {
            ": the plant is one-mass ([simulation] plant), but the estimator converts the \
             measured modulus with the two-mass model of [axis] (eq. 15–16)"
        }
        PlantKind::TwoMass => "",
    };
    run.updates
        .iter()
        .filter(|u| u.fit_error.is_finite() && u.fit_error > FIT_WARNING)
        .map(|u| {
            format!(
                "the inertia estimated in cycle {} is {:.1} % (RMS) off the plant's load{hint}",
                u.cycle,
                100.0 * u.fit_error
            )
        })
        .collect()
}

/// `ferrocam online`.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    config.note_unused("online", &SECTIONS, &IGNORED);
    let job = Job::new(
        &config,
        args.common.config.is_none(),
        args.cycles,
        args.mass_change,
        args.degree,
    )?;
    execute(&job, &args.common.out, args.common.json)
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

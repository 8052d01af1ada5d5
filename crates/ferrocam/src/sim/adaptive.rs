//! On-line motion profile optimization end to end (Vanbecelaere et al. 2022, §4.1 Fig. 12–13, §4.5, §5.2
//! Fig. 24, §6).
//!
//! See [`run_adaptive`] and [`offline_comparison`].

use alloc::vec::Vec;

use super::SimError;
use super::payload::Payload;
use super::plant::Plant;
use super::sequencer::EventTime;
use super::simulation::{
    MovementSummary, Sample, Simulation, SimulationConfig, check_budget, divergence, summarize,
};
use crate::error::InvalidValue;
use crate::estimate::{EstimateError, EstimatorConfig, InertiaEstimator, Measurement, fit_error};
use crate::load::{Load, LoadError, PolynomialLoad, check_motion};
use crate::optimize::{CycleOptimum, OptimizeError, OptimizeOptions, optimize_from};
use crate::profile::{Chebyshev, Direction, Phase};
use crate::torque::{LoadTorque, TorqueProblem};

/// When the loop estimates again after the first estimation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trigger {
    /// Estimate every `every` cycles after the last estimation (≥ 2); `None`: no schedule.
    pub every: Option<u32>,
    /// Estimate in the next cycle when the measured RMS torque of a full-speed movement
    /// exceeds (1 + `rms_rise`) times its value in the first cycle that ran the latest
    /// optimized profiles (> 0; Vanbecelaere et al. 2022, §6); `None`: no such trigger.
    pub rms_rise: Option<f64>,
}

/// Settings of the on-line loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSettings {
    /// Cycles to run; more than the first estimation cycle, so that an optimized cycle
    /// follows it.
    pub cycles: u32,
    /// Degree of the optimized Chebyshev profiles (Vanbecelaere et al. 2022: 7).
    pub degree: usize,
    /// Whether the objective includes the load torque (the estimate carries none).
    pub load_torque: LoadTorque,
    /// Optimizer settings.
    pub options: OptimizeOptions,
    /// Re-estimation policy.
    pub trigger: Trigger,
}

impl AdaptiveSettings {
    /// The loop of Vanbecelaere et al. 2022: degree 7, re-estimation when a movement's RMS torque rises 5 %.
    /// On the reference mechanism a +20 % sledge mass raises the backward RMS torque of the
    /// optimized profile by 6.6 %, while an unchanged machine with the noise preset
    /// scatters by less than 0.1 % from cycle to cycle (`tests/online_loop.rs`).
    #[must_use]
    pub fn reference(cycles: u32) -> Self {
        Self {
            cycles,
            degree: 7,
            load_torque: LoadTorque::Include,
            options: OptimizeOptions::default(),
            trigger: Trigger {
                every: None,
                rms_rise: Some(0.05),
            },
        }
    }
}

/// What the controller's feedforward believes about the load.
#[derive(Debug, Clone, PartialEq)]
pub enum Feedforward<N> {
    /// The nominal load, before the first estimate.
    Nominal(N),
    /// The fitted Ĵ_l(θ) of the latest applied estimation (no load torque).
    Estimated(PolynomialLoad),
}

impl<N: Load> Load for Feedforward<N> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        match self {
            Self::Nominal(n) => n.inertia(theta),
            Self::Estimated(e) => e.inertia(theta),
        }
    }
    fn torque(&self, theta: f64) -> f64 {
        match self {
            Self::Nominal(n) => n.torque(theta),
            Self::Estimated(e) => e.torque(theta),
        }
    }
    fn domain(&self) -> Option<(f64, f64)> {
        match self {
            Self::Nominal(n) => n.domain(),
            Self::Estimated(e) => e.domain(),
        }
    }
}

/// Why an estimation took place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cause {
    /// The first estimation (Vanbecelaere et al. 2022, Fig. 13: cycle 2).
    First,
    /// The fixed schedule ([`Trigger::every`]).
    Schedule,
    /// The RMS torque of a movement rose ([`Trigger::rms_rise`]).
    RmsRise {
        /// Cycle of the movement.
        cycle: u32,
        /// [`Phase::Forward`] or [`Phase::Backward`].
        phase: Phase,
        /// Its measured RMS torque over the baseline, minus 1.
        rise: f64,
    },
}

/// Why an estimate did not become the new profiles (the old ones stay).
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// The estimation interval gave no usable inertia estimate.
    NoEstimate,
    /// The fitted Ĵ_l(θ) is not a valid load on the stroke (e.g. J_r + J_l ≤ 0 somewhere).
    Fit(LoadError),
    /// The optimization failed.
    Optimize(OptimizeError),
    /// The optimum moves against its direction inside the stroke.
    Reverses(Direction),
}

/// One estimation and the optimization at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct Update {
    /// The estimation cycle.
    pub cycle: u32,
    /// Why it took place.
    pub cause: Cause,
    /// The fitted Ĵ_l(θ), if the interval gave estimates.
    pub fit: Option<PolynomialLoad>,
    /// [`fit_error`] of the fit against the plant's load at the fall of x_est (NaN
    /// without a fit).
    pub fit_error: f64,
    /// Whether the plant's payload had changed by then.
    pub payload_changed: bool,
    /// Both optimized movements, if the optimization ran.
    pub optimum: Option<CycleOptimum>,
    /// Time the check and both optimizations took, by the caller's clock \[s\].
    pub solve_time: f64,
    /// Time available for them: the rest in A after x_est falls (t_A) \[s\].
    pub available_time: f64,
    /// `solve_time > available_time`: the profiles start one cycle later.
    pub overrun: bool,
    /// The first cycle that runs the new profiles (`None` if rejected, or if the run
    /// ended first).
    pub applied_from: Option<u32>,
    /// Why the estimate was not used, if it was not.
    pub rejected: Option<Rejection>,
}

/// One cycle of the on-line run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleRecord {
    /// 1-based cycle.
    pub index: u32,
    /// The forward movement's figures (applied torque).
    pub forward: MovementSummary,
    /// The backward movement's figures (slowed down in an estimation cycle).
    pub backward: MovementSummary,
    /// The forward profile that ran.
    pub forward_profile: Chebyshev,
    /// The backward profile that ran.
    pub backward_profile: Chebyshev,
    /// Whether the backward movement was the estimation movement.
    pub estimation: bool,
}

/// Everything an on-line run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveRun {
    /// Every sample.
    pub trace: Vec<Sample>,
    /// One record per cycle.
    pub cycles: Vec<CycleRecord>,
    /// One record per estimation, in order.
    pub updates: Vec<Update>,
    /// The cycle (1-based) during which the payload changed, if it did.
    pub payload_changed_in: Option<u32>,
}

impl AdaptiveRun {
    /// The cycle record of 1-based `index`.
    #[must_use]
    pub fn cycle(&self, index: u32) -> Option<&CycleRecord> {
        self.cycles.iter().find(|c| c.index == index)
    }

    /// The first applied update whose estimate saw the payload in the state `changed`.
    #[must_use]
    pub fn first_applied(&self, changed: bool) -> Option<&Update> {
        self.updates
            .iter()
            .find(|u| u.payload_changed == changed && u.applied_from.is_some())
    }

    /// The first cycle that ran the profiles of [`first_applied`](Self::first_applied)
    /// at full speed.
    #[must_use]
    pub fn first_optimized_cycle(&self, changed: bool) -> Option<&CycleRecord> {
        let from = self.first_applied(changed)?.applied_from?;
        self.cycles
            .iter()
            .find(|c| c.index >= from && !c.estimation)
    }
}

/// Relative changes of T_RMS and T_max, after/before − 1 (−0.371: a 37.1 % reduction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduction {
    /// Of the RMS torque.
    pub rms: f64,
    /// Of the peak torque.
    pub peak: f64,
}

impl Reduction {
    /// From movement `before` to movement `after`.
    #[must_use]
    pub fn between(before: &MovementSummary, after: &MovementSummary) -> Self {
        Self {
            rms: after.rms_torque / before.rms_torque - 1.0,
            peak: after.max_torque / before.max_torque - 1.0,
        }
    }
}

/// Why an on-line run could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AdaptiveError {
    /// A setting broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The simulation could not be set up.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The estimator could not be set up.
    #[error(transparent)]
    Estimate(#[from] EstimateError),
    /// The off-line optimization failed.
    #[error(transparent)]
    Optimize(#[from] OptimizeError),
}

/// The movement figures of one direction over a run.
#[derive(Debug, Clone, Copy, Default)]
struct Meter {
    sum_sq: f64,
    samples: u32,
}

impl Meter {
    fn add(&mut self, torque: f64) {
        self.sum_sq += torque * torque;
        self.samples += 1;
    }
    /// The RMS so far and a fresh start.
    fn take(&mut self) -> Option<f64> {
        let rms =
            (self.samples > 0).then(|| crate::math::sqrt(self.sum_sq / f64::from(self.samples)));
        *self = Self::default();
        rms
    }
}

/// New profiles and model waiting for their first cycle.
struct Queued {
    from: u32,
    forward: Chebyshev,
    backward: Chebyshev,
    model: PolynomialLoad,
}

/// The state of the loop between samples.
struct Loop<'a> {
    settings: &'a AdaptiveSettings,
    estimator: InertiaEstimator,
    clock: &'a mut dyn FnMut() -> f64,
    stroke: f64,
    rotor_inertia: f64,
    cycle_times: crate::machine::CycleTimes,
    was_estimating: bool,
    running: (Chebyshev, Chebyshev),
    /// The profiles of each cycle, recorded at its first sample.
    profiles: Vec<(Chebyshev, Chebyshev, bool)>,
    queued: Option<Queued>,
    /// Next estimation: cycle and cause.
    next: Option<(u32, Cause)>,
    /// RMS baselines (forward, backward) after the last optimization.
    baseline: [Option<f64>; 2],
    /// Whether the next full-speed cycle sets the baselines.
    await_baseline: bool,
    meters: [Meter; 2],
    updates: Vec<Update>,
    payload_changed_in: Option<u32>,
    error: Option<SimError>,
}

impl Loop<'_> {
    fn sample<P, X>(
        &mut self,
        sim: &mut Simulation<P, Feedforward<impl Load>, Chebyshev>,
        s: &Sample,
    ) where
        P: Plant<Load = Payload<X>>,
        X: Load,
    {
        if self.profiles.len() < s.cycle as usize {
            let estimation = sim.sequencer().estimation_cycle() == Some(s.cycle);
            self.profiles
                .push((self.running.0, self.running.1, estimation));
        }
        if self.payload_changed_in.is_none() && sim.plant_mut().load_mut().is_changed() {
            self.payload_changed_in = Some(s.cycle);
        }
        self.estimator.step(Measurement {
            position: s.theta_measured,
            speed: s.speed_measured,
            torque: s.torque_measured,
            estimating: s.flags.estimation,
        });
        if self.was_estimating && !s.flags.estimation {
            self.finish_estimation(sim, s.cycle);
        }
        self.was_estimating = s.flags.estimation;
        self.meter(sim, s);
        if sim.sequencer().upcoming_cycle() > s.cycle {
            self.end_of_cycle(sim, s.cycle);
        }
    }

    /// Measured RMS torque per full-speed movement, for the trigger.
    fn meter<P: Plant, N: Load>(
        &mut self,
        sim: &Simulation<P, Feedforward<N>, Chebyshev>,
        s: &Sample,
    ) {
        let estimation_cycle = sim.sequencer().estimation_cycle() == Some(s.cycle);
        let (index, ended) = match s.phase {
            Phase::Forward => (0, false),
            Phase::Backward => (1, false),
            Phase::RestB => (0, true),
            Phase::RestA => (1, true),
        };
        if !ended {
            self.meters[index].add(s.torque_measured);
            return;
        }
        let Some(rms) = self.meters[index].take() else {
            return;
        };
        if estimation_cycle && index == 1 {
            return; // the slowed movement says nothing about the full-speed torque
        }
        if self.await_baseline {
            self.baseline[index] = Some(rms);
            return;
        }
        let (Some(base), Some(limit)) = (self.baseline[index], self.settings.trigger.rms_rise)
        else {
            return;
        };
        let rise = rms / base - 1.0;
        let due_later = self.next.is_none_or(|(c, _)| c > s.cycle + 1);
        if rise > limit && due_later && self.queued.is_none() {
            let phase = if index == 0 {
                Phase::Forward
            } else {
                Phase::Backward
            };
            self.next = Some((
                s.cycle + 1,
                Cause::RmsRise {
                    cycle: s.cycle,
                    phase,
                    rise,
                },
            ));
        }
    }

    fn end_of_cycle<P: Plant, N: Load>(
        &mut self,
        sim: &mut Simulation<P, Feedforward<N>, Chebyshev>,
        cycle: u32,
    ) {
        let next_cycle = cycle + 1;
        let estimation_cycle = sim.sequencer().estimation_cycle() == Some(cycle);
        if self.await_baseline && !estimation_cycle && self.baseline.iter().all(Option::is_some) {
            self.await_baseline = false;
        }
        if let Some(q) = self.queued.take_if(|q| q.from == next_cycle) {
            sim.set_profiles(q.forward, q.backward);
            *sim.model_mut() = Feedforward::Estimated(q.model);
            self.running = (q.forward, q.backward);
            self.baseline = [None, None];
            self.await_baseline = true;
        }
        if let Some((c, _)) = self.next
            && c == next_cycle
            && sim.sequencer().estimation_cycle() != Some(c)
            && let Err(e) = sim.schedule_estimation(c)
        {
            self.error.get_or_insert(e);
        }
    }

    fn finish_estimation<P, X, N>(
        &mut self,
        sim: &mut Simulation<P, Feedforward<N>, Chebyshev>,
        cycle: u32,
    ) where
        P: Plant<Load = Payload<X>>,
        X: Load,
        N: Load,
    {
        let cause = self.next.take().map_or(Cause::First, |(_, c)| c);
        if let Some(every) = self.settings.trigger.every {
            self.next = Some((cycle.saturating_add(every), Cause::Schedule));
        }
        let payload = sim.plant_mut().load_mut();
        let payload_changed = payload.is_changed();
        let fit = self.estimator.last_load();
        let fit_err = fit
            .as_ref()
            .map_or(f64::NAN, |f| fit_error(f, &*payload, self.stroke));
        let start = (self.clock)();
        let result = fit
            .as_ref()
            .ok_or(Rejection::NoEstimate)
            .and_then(|f| self.optimize(f));
        let solve_time = (self.clock)() - start;
        let available_time = self.cycle_times.t_a;
        let overrun = solve_time > available_time;
        let from = cycle + 1 + u32::from(overrun);
        let (optimum, rejected) = match result {
            Ok(o) => (Some(o), None),
            Err(r) => (None, Some(r)),
        };
        let applied_from = match (&optimum, &fit, &rejected) {
            (Some(o), Some(f), None) => {
                self.queued = Some(Queued {
                    from,
                    forward: o.forward.profile,
                    backward: o.backward.profile,
                    model: *f,
                });
                (from <= self.settings.cycles).then_some(from)
            }
            _ => None,
        };
        self.updates.push(Update {
            cycle,
            cause,
            fit,
            fit_error: fit_err,
            payload_changed,
            optimum,
            solve_time,
            available_time,
            overrun,
            applied_from,
            rejected,
        });
    }

    /// Checks the fit and optimizes both movements on it, from the profiles in use.
    fn optimize(&self, fit: &PolynomialLoad) -> Result<CycleOptimum, Rejection> {
        check_motion(fit, self.rotor_inertia, 0.0, self.stroke).map_err(Rejection::Fit)?;
        let run = |direction, current: &Chebyshev| {
            let problem = TorqueProblem::for_cycle(
                fit,
                self.rotor_inertia,
                &self.cycle_times,
                direction,
                self.settings.load_torque,
            )
            .map_err(|e| Rejection::Optimize(e.into()))?;
            let start = if current.degree() == self.settings.degree {
                *current
            } else {
                Chebyshev::with_degree(direction, self.settings.degree)
                    .map_err(|e| Rejection::Optimize(e.into()))?
            };
            let best = optimize_from(&problem, &start, &self.settings.options)
                .map_err(Rejection::Optimize)?;
            if best.reversal.is_some() {
                return Err(Rejection::Reverses(direction));
            }
            Ok(best)
        };
        Ok(CycleOptimum {
            forward: run(Direction::Forward, &self.running.0)?,
            backward: run(Direction::Backward, &self.running.1)?,
        })
    }
}

/// Runs the on-line loop.
///
/// It runs the closed loop cycle after cycle and does what the controller of
/// Vanbecelaere et al. 2022 does:
///
/// 1. cycle 1 at full speed with cheb5 both ways; the feedforward uses the nominal load
///    (what the machine builder knows);
/// 2. in the estimation cycle (2 by default) the backward movement is slowed down with the
///    torque injection on and the feedforward off; the [`InertiaEstimator`] runs on the
///    measured position, speed and torque;
/// 3. at the falling edge of x_est the forward (eq. 11) and backward (eq. 38) profiles of
///    the configured degree are optimized on the fitted Ĵ_l(θ), warm-started from the
///    profiles in use. The solve is timed with the caller's clock; if it takes longer than
///    the rest in A that follows (t_A), it is an *overrun* and the new profiles start one
///    cycle later, as on a real controller;
/// 4. from then on the optimized profiles run at full speed with the feedforward on Ĵ_l.
///
/// A payload change (§5.2) can hit the plant at any moment; the loop re-estimates on a
/// fixed schedule and/or when the measured RMS torque of a full-speed movement rises more
/// than a set fraction above its value in the first cycle after the last optimization
/// (§6) — the estimation then takes place in the next cycle.
///
/// [`offline_comparison`] runs the same closed loop with the profiles optimized on the
/// *true* load: the off-line optimum the on-line result is measured against.
///
/// The library has no clock: the caller passes one (`FnMut() -> f64`, seconds), e.g.
/// `std::time::Instant` in the CLI, or a fixed one in tests.
///
/// Inputs:
///
/// `config.estimation` sets the first estimation cycle (≥ 2, so that cycle 1 runs cheb5
/// at full speed both ways) and the estimation movement; `plant` carries the true load,
/// with the payload change at `change` if given; `nominal` is the feedforward's model
/// until the first estimate; `clock` returns seconds.
///
/// ```
/// use ferrocam::estimate::{EstimatorConfig, FitConfig, RootSelection};
/// use ferrocam::reference;
/// use ferrocam::sim::{AdaptiveSettings, Payload, SimulationConfig, TwoMass, run_adaptive};
/// let config = SimulationConfig {
///     estimation: Some(reference::estimation()), // cycle 2, 80 Hz, 5 N·m, ×10
///     ..reference::simulation()
/// };
/// let estimator = EstimatorConfig {
///     axis: config.axis,
///     frequency: 80.0,
///     stroke: reference::STROKE,
///     selection: RootSelection::Lower,
///     fit: FitConfig::for_movement(5, 2300.0), // eq. (26): N_BA = 10 t_BA / t_s
/// };
/// let load = reference::load();
/// let payload = Payload::new(load, load, config.axis.rotor_inertia, reference::STROKE)?;
/// let plant = TwoMass::new(&config.axis, payload, reference::STROKE)?;
/// let settings = AdaptiveSettings::reference(3);
/// let run = run_adaptive(config, &estimator, plant, load, &settings, None, &mut || 0.0)?;
/// let (cheb5, cheb7) = (run.cycle(1).unwrap(), run.cycle(3).unwrap());
/// assert!(cheb7.forward.rms_torque < 0.65 * cheb5.forward.rms_torque); // about −37 %
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`AdaptiveError`] for bad settings (no estimation movement, a first estimation in
/// cycle 1, too few cycles, a degree below 5, a trigger period < 2 or a rise ≤ 0), or
/// whatever [`Simulation::new`] and [`InertiaEstimator::new`] reject.
pub fn run_adaptive<P, X, N>(
    config: SimulationConfig,
    estimator: &EstimatorConfig,
    plant: P,
    nominal: N,
    settings: &AdaptiveSettings,
    change: Option<&EventTime>,
    clock: &mut dyn FnMut() -> f64,
) -> Result<AdaptiveRun, AdaptiveError>
where
    P: Plant<Load = Payload<X>>,
    X: Load,
    N: Load,
{
    let Some(estimation) = config.estimation else {
        return Err(InvalidValue::new(
            "estimation",
            "an estimation movement is needed for the on-line loop",
            f64::NAN,
        )
        .into());
    };
    if estimation.cycle < 2 {
        return Err(InvalidValue::new(
            "estimation cycle",
            ">= 2 (cycle 1 runs cheb5 at full speed both ways)",
            f64::from(estimation.cycle),
        )
        .into());
    }
    if settings.cycles <= estimation.cycle {
        return Err(InvalidValue::new(
            "cycles",
            "> the estimation cycle, so that an optimized cycle follows",
            f64::from(settings.cycles),
        )
        .into());
    }
    if settings.degree < 5 {
        return Err(InvalidValue::new("degree", ">= 5", settings.degree as f64).into());
    }
    Chebyshev::with_degree(Direction::Forward, settings.degree).map_err(OptimizeError::from)?;
    if let Some(every) = settings.trigger.every
        && every < 2
    {
        return Err(InvalidValue::new("estimation period", ">= 2 cycles", f64::from(every)).into());
    }
    if let Some(rise) = settings.trigger.rms_rise {
        crate::error::check_positive("rms_rise", "> 0", rise)?;
    }
    let cheb5 = (
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    );
    let mut sim = Simulation::new(
        config,
        plant,
        Feedforward::Nominal(nominal),
        cheb5.0,
        cheb5.1,
    )?;
    let mut state = Loop {
        settings,
        estimator: InertiaEstimator::new(estimator)?,
        clock,
        stroke: config.cycle.stroke,
        rotor_inertia: config.axis.rotor_inertia,
        cycle_times: config.cycle,
        was_estimating: false,
        running: cheb5,
        profiles: Vec::new(),
        queued: None,
        next: Some((estimation.cycle, Cause::First)),
        baseline: [None, None],
        await_baseline: false,
        meters: [Meter::default(); 2],
        updates: Vec::new(),
        payload_changed_in: None,
        error: None,
    };
    // The first estimation is known now; re-estimations are checked cycle by cycle.
    let bound = sim.check_run(settings.cycles)?;
    let mut trace = Vec::with_capacity(bound as usize);
    let (per_sample, sample_time) = (sim.plant().substeps_per_sample(), config.axis.sample_time);
    for cycle in 1..=settings.cycles {
        let samples = trace.len() as f64 + sim.sequencer().run_samples_bound(cycle, cycle);
        check_budget(samples, per_sample, sample_time)?;
        let mut diverged = None;
        let mut each = |sim: &mut Simulation<P, Feedforward<N>, Chebyshev>, s: &Sample| {
            if diverged.is_none() {
                diverged = divergence(s);
            }
            trace.push(*s);
            state.sample(sim, s);
        };
        match change {
            None => sim.run_cycles_with(cycle, &mut each),
            Some(event) => sim.run_cycles_with_payload_change(cycle, event, &mut each)?,
        }
        if let Some(e) = diverged.or_else(|| state.error.take()) {
            return Err(e.into());
        }
    }
    let cycles = cycle_records(&trace, config.axis.sample_time, &state.profiles);
    Ok(AdaptiveRun {
        trace,
        cycles,
        updates: state.updates,
        payload_changed_in: state.payload_changed_in,
    })
}

/// Pairs the movements of `trace` per cycle with the profiles that ran.
fn cycle_records(
    trace: &[Sample],
    sample_time: f64,
    profiles: &[(Chebyshev, Chebyshev, bool)],
) -> Vec<CycleRecord> {
    let moves = summarize(trace, sample_time);
    moves
        .chunks_exact(2)
        .filter(|pair| pair[0].cycle == pair[1].cycle)
        .filter_map(|pair| {
            let &(forward_profile, backward_profile, estimation) =
                profiles.get(pair[0].cycle as usize - 1)?;
            Some(CycleRecord {
                index: pair[0].cycle,
                forward: pair[0],
                backward: pair[1],
                forward_profile,
                backward_profile,
                estimation,
            })
        })
        .collect()
}

/// The off-line reference: both movements optimized on the true load `truth`, then run in
/// the closed loop next to cheb5.
#[derive(Debug, Clone, PartialEq)]
pub struct OfflineRun {
    /// The optimum on the true load.
    pub optimum: CycleOptimum,
    /// Cycle 1: cheb5 both ways.
    pub cheb5: CycleRecord,
    /// Cycle 2: the off-line optimum both ways.
    pub optimized: CycleRecord,
}

impl OfflineRun {
    /// (forward, backward) reductions of the optimized cycle against cheb5.
    #[must_use]
    pub fn reductions(&self) -> (Reduction, Reduction) {
        (
            Reduction::between(&self.cheb5.forward, &self.optimized.forward),
            Reduction::between(&self.cheb5.backward, &self.optimized.backward),
        )
    }
}

/// Optimizes both movements of degree `settings.degree` on `truth` and simulates two
/// cycles on `plant` (which must carry `truth`): cheb5, then the optimum, with the
/// feedforward on `truth` and no estimation.
///
/// # Errors
/// [`AdaptiveError::Optimize`] if the optimization fails; [`AdaptiveError::Sim`] as
/// [`Simulation::new`].
pub fn offline_comparison<P: Plant, L: Load>(
    config: SimulationConfig,
    plant: P,
    truth: L,
    settings: &AdaptiveSettings,
) -> Result<OfflineRun, AdaptiveError> {
    let optimum = crate::optimize::optimize_cycle(
        &truth,
        config.axis.rotor_inertia,
        &config.cycle,
        settings.degree,
        settings.load_torque,
        &settings.options,
    )?;
    let config = SimulationConfig {
        estimation: None,
        ..config
    };
    let cheb5 = (
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    );
    let mut sim = Simulation::new(config, plant, truth, cheb5.0, cheb5.1)?;
    let (forward, backward) = (optimum.forward.profile, optimum.backward.profile);
    sim.set_profiles(forward, backward);
    let trace = sim.run_cycles(2)?;
    let records = cycle_records(
        &trace,
        config.axis.sample_time,
        &[(cheb5.0, cheb5.1, false), (forward, backward, false)],
    );
    let [first, second] = records[..] else {
        unreachable!("two whole cycles give two records");
    };
    Ok(OfflineRun {
        optimum,
        cheb5: first,
        optimized: second,
    })
}

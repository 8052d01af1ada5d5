//! The closed loop: sequencer → controller (+ feedforward, + injection) → plant → sensors.

use super::SimError;
use super::payload::Payload;
use super::plant::Plant;
use super::sensor::{MeasurementConfig, Sensor};
use super::sequencer::{EstimationTiming, EventTime, Flags, Sequencer, Tick};
use crate::control::{Controller, ControllerGains, Injection};
use crate::error::check_non_negative;
use crate::freq::check_stable_along;
use crate::load::{Load, check_motion};
use crate::machine::{Axis, CycleTimes};
use crate::profile::{Chebyshev, Direction, MotionLaw, Phase};

/// The most samples a recorded run ([`Simulation::run_cycles`], the on-line loop) may
/// have: 10⁶ samples are 250 s of machine time at 0.25 ms and about 130 MB of trace.
pub const MAX_RUN_SAMPLES: u64 = 1_000_000;

/// The most RK4 sub-steps (samples × sub-steps per sample) a recorded run may integrate:
/// 5·10⁷, a few seconds of work in a release build.
pub const MAX_RUN_SUBSTEPS: u64 = 50_000_000;

/// Checks a run of `samples` samples (an upper bound, in `f64` so that it cannot overflow)
/// of a plant taking `per_sample` sub-steps per sample against the budget.
///
/// # Errors
/// [`SimError::TooLong`] or [`SimError::TooMuchWork`], with the figure and the limit.
pub(crate) fn check_budget(
    samples: f64,
    per_sample: u32,
    sample_time: f64,
) -> Result<(), SimError> {
    let (max_samples, max_substeps) = (MAX_RUN_SAMPLES as f64, MAX_RUN_SUBSTEPS as f64);
    if !(samples.is_finite() && samples <= max_samples) {
        return Err(SimError::TooLong {
            samples,
            limit: MAX_RUN_SAMPLES,
            sample_time,
        });
    }
    let substeps = samples * f64::from(per_sample);
    if substeps > max_substeps {
        return Err(SimError::TooMuchWork {
            substeps,
            per_sample,
            limit: MAX_RUN_SUBSTEPS,
        });
    }
    Ok(())
}

/// The first quantity of `s` that is not a finite number, as [`SimError::Diverged`]: what a
/// caller of [`Simulation::run_cycles_with`] checks per sample (the recorded runs do).
pub fn divergence(s: &Sample) -> Option<SimError> {
    [
        ("the motor angle", s.theta),
        ("the load angle", s.theta_load),
        ("the motor speed", s.speed),
        ("the measured speed", s.speed_measured),
        ("the motor torque", s.torque),
        ("the measured torque", s.torque_measured),
    ]
    .into_iter()
    .find(|(_, v)| !v.is_finite())
    .map(|(what, value)| SimError::Diverged {
        time: s.time,
        what,
        value,
    })
}

/// The estimation movement: which cycle, how slow, and the injected torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationSettings {
    /// 1-based cycle whose backward movement is slowed down and carries the injection
    /// (Vanbecelaere et al. 2022: 2).
    pub cycle: u32,
    /// Tracking frequency f \[Hz\]; N = 1/(f t_s) must be an integer.
    pub frequency: f64,
    /// Injection amplitude A [N·m].
    pub amplitude: f64,
    /// Slow-down factor of the estimation movement (≥ 1; Vanbecelaere et al. 2022: 10).
    pub slowdown: f64,
    /// Settling tolerance \[rad\] on the tracking error θ* − θ averaged over one injection
    /// period; x_est falls after the first such period within it (see
    /// [`EstimationTiming`]).
    pub settle_tolerance: f64,
    /// The longest settling time \[s\] after the estimation movement; x_est falls then even
    /// if the axis has not settled.
    pub max_settle_time: f64,
}

/// Everything a run needs besides the plant, the feedforward model and the profiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationConfig {
    /// The axis (t_s, peak torque, J_r; k, b for the two-mass plant).
    pub axis: Axis,
    /// The point-to-point cycle.
    pub cycle: CycleTimes,
    /// Controller gains.
    pub gains: ControllerGains,
    /// Speed and torque feedforward on (they are always off while x_est is true).
    pub feedforward: bool,
    /// The estimation movement, if any.
    pub estimation: Option<EstimationSettings>,
    /// Measurement realism.
    pub measurement: MeasurementConfig,
}

/// One recorded controller sample (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Sample index n from the start of the run.
    pub index: u64,
    /// t = n t_s \[s\].
    pub time: f64,
    /// 1-based cycle.
    pub cycle: u32,
    /// Phase.
    pub phase: Phase,
    /// Samples since the start of the phase.
    pub phase_sample: u64,
    /// The booleans x_AB, x_B, x_BA, x_A, x_est.
    pub flags: Flags,
    /// Reference θ* \[rad\].
    pub theta_ref: f64,
    /// Reference speed θ̇* [rad/s].
    pub speed_ref: f64,
    /// True motor angle θ \[rad\].
    pub theta: f64,
    /// True load angle θ_l \[rad\].
    pub theta_load: f64,
    /// True motor speed θ̇ [rad/s].
    pub speed: f64,
    /// Measured motor angle \[rad\].
    pub theta_measured: f64,
    /// Measured motor speed [rad/s].
    pub speed_measured: f64,
    /// Motor torque applied over this sample (after saturation) [N·m].
    pub torque: f64,
    /// Measured motor torque [N·m].
    pub torque_measured: f64,
    /// Injected torque T_inj included in `torque` [N·m].
    pub torque_injection: f64,
    /// True if the controller's demand exceeded the peak torque.
    pub saturated: bool,
}

/// The closed-loop simulation of one axis: plant `P`, feedforward model `L` (what the
/// controller believes, e.g. the one-mass model of the nominal mechanism), profiles `M`.
///
/// Per sample n: the sensors measure the plant, the sequencer gives θ*(n) and the flags,
/// the controller computes T(n) (feedforward off while x_est, injection on while x_est),
/// and the plant integrates T(n) held over [n t_s, (n+1) t_s).
#[derive(Debug, Clone)]
pub struct Simulation<P, L, M> {
    plant: P,
    model: L,
    forward: M,
    backward: M,
    pending: Option<(M, M)>,
    controller: Controller,
    sequencer: Sequencer,
    sensor: Sensor,
    injection: Option<Injection>,
    feedforward: bool,
    rotor_inertia: f64,
    tracking_error: f64,
    index: u64,
    cycle: u32,
}

impl<P: Plant, L: Load, M: MotionLaw> Simulation<P, L, M> {
    /// A simulation starting at rest in A, cycle 1, with profiles `forward` and `backward`.
    ///
    /// Checks before any step: the axis, cycle and gains; the model load on the stroke;
    /// loop stability in continuous time and sampled at t_s ([`check_stable_along`]) at 65 model inertias
    /// along the stroke; the injection window N = 1/(f t_s) is an integer; the lead 1/f fits
    /// into the rest in B; settling settings are valid.
    ///
    /// # Errors
    /// [`SimError`] naming the first problem.
    pub fn new(
        config: SimulationConfig,
        plant: P,
        model: L,
        forward: M,
        backward: M,
    ) -> Result<Self, SimError> {
        let axis = &config.axis;
        axis.validate()?;
        config.cycle.validate()?;
        check_motion(&model, axis.rotor_inertia, 0.0, config.cycle.stroke)?;
        check_stable_along(axis, &model, config.cycle.stroke, config.gains)?;
        let (injection, timing) = match &config.estimation {
            None => (None, None),
            Some(est) => {
                let injection = Injection::new(est.amplitude, est.frequency, axis.sample_time)?;
                check_non_negative("max_settle_time", ">= 0 s", est.max_settle_time)?;
                let timing = EstimationTiming {
                    cycle: est.cycle,
                    slowdown: est.slowdown,
                    window: injection.window(),
                    settle_tolerance: est.settle_tolerance,
                    max_settle_samples: crate::math::ceil(
                        est.max_settle_time / axis.sample_time - 1e-9,
                    ) as u32,
                };
                (Some(injection), Some(timing))
            }
        };
        let sequencer = Sequencer::new(config.cycle, axis.sample_time, timing)?;
        let controller = Controller::new(
            config.gains,
            axis.rotor_inertia,
            axis.peak_torque,
            axis.sample_time,
        )?;
        let sensor = Sensor::new(config.measurement, axis.sample_time)?;
        Ok(Self {
            plant,
            model,
            forward,
            backward,
            pending: None,
            controller,
            sequencer,
            sensor,
            injection,
            feedforward: config.feedforward,
            rotor_inertia: axis.rotor_inertia,
            tracking_error: 0.0,
            index: 0,
            cycle: 1,
        })
    }
}

impl<P: Plant, L: Load> Simulation<P, L, Chebyshev> {
    /// [`Simulation::new`] with the starting profiles of Vanbecelaere et al. 2022, cheb5 both ways (cycle 1 of
    /// the on-line loop, before any estimate or optimization).
    ///
    /// ```
    /// use ferrocam::reference;
    /// use ferrocam::sim::{OneMass, Simulation, SimulationConfig};
    /// let config = reference::simulation();
    /// let plant = OneMass::new(&config.axis, reference::load(), reference::STROKE)?;
    /// let mut sim = Simulation::cheb5(config, plant, reference::load())?;
    /// assert_eq!(sim.run_cycles(1)?.len(), 1200); // 300 ms at 0.25 ms
    /// # Ok::<(), ferrocam::sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Simulation::new`].
    pub fn cheb5(config: SimulationConfig, plant: P, model: L) -> Result<Self, SimError> {
        Self::new(
            config,
            plant,
            model,
            Chebyshev::cheb5(Direction::Forward),
            Chebyshev::cheb5(Direction::Backward),
        )
    }
}

impl<P: Plant, L: Load, M: MotionLaw> Simulation<P, L, M> {
    /// Uses `forward` and `backward` from the next cycle on (the profile of a movement never
    /// changes while it runs).
    pub fn set_profiles(&mut self, forward: M, backward: M) {
        self.pending = Some((forward, backward));
    }

    /// The feedforward model, mutable: the on-line loop replaces the nominal load by the
    /// estimated one. The caller is responsible for a model that keeps J_r + J_l > 0 on the
    /// stroke ([`check_motion`]).
    pub fn model_mut(&mut self) -> &mut L {
        &mut self.model
    }

    /// Makes `cycle` the next estimation cycle ([`Sequencer::schedule_estimation`]).
    ///
    /// # Errors
    /// As [`Sequencer::schedule_estimation`].
    pub fn schedule_estimation(&mut self, cycle: u32) -> Result<(), SimError> {
        self.sequencer.schedule_estimation(cycle)
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, mutable (e.g. to change its payload).
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The sequencer (phase durations, event times).
    #[must_use]
    pub fn sequencer(&self) -> &Sequencer {
        &self.sequencer
    }

    /// The rotor inertia J_r [kg·m²] the controller's feedforward uses.
    #[must_use]
    pub fn rotor_inertia(&self) -> f64 {
        self.rotor_inertia
    }

    /// Advances one controller sample (real-time block: no allocation) and returns it.
    pub fn step(&mut self) -> Sample {
        self.step_with(|_, _| {})
    }

    /// As [`Simulation::step`], calling `before_plant` with the plant and the sequencer's
    /// tick just before the plant integrates the sample (for events).
    fn step_with(&mut self, before_plant: impl FnOnce(&mut P, &Tick)) -> Sample {
        if self.sequencer.upcoming_cycle() != self.cycle {
            self.cycle = self.sequencer.upcoming_cycle();
            if let Some((f, b)) = self.pending.take() {
                self.forward = f;
                self.backward = b;
            }
        }
        let state = self.plant.state();
        let (position, speed) = self.sensor.motion(&state);
        let tick = self
            .sequencer
            .tick(&self.forward, &self.backward, self.tracking_error);
        let setpoint = tick.setpoint;
        let injection = match (tick.estimation_sample, &self.injection) {
            (Some(k), Some(inj)) => inj.torque(k),
            _ => 0.0,
        };
        let model =
            (self.feedforward && !tick.flags.estimation).then_some((&self.model, &tick.midpoint));
        let command = self
            .controller
            .update(&setpoint, position, speed, model, injection);
        before_plant(&mut self.plant, &tick);
        let torque = self.plant.step(command.torque);
        self.tracking_error = setpoint.position - position;
        let sample = Sample {
            index: self.index,
            time: self.index as f64 * self.sequencer.sample_time(),
            cycle: tick.cycle,
            phase: tick.phase,
            phase_sample: tick.phase_sample,
            flags: tick.flags,
            theta_ref: setpoint.position,
            speed_ref: setpoint.velocity,
            theta: state.motor_angle,
            theta_load: state.load_angle,
            speed: state.motor_speed,
            theta_measured: position,
            speed_measured: speed,
            torque,
            torque_measured: self.sensor.torque(torque),
            torque_injection: injection,
            saturated: command.saturated,
        };
        self.index += 1;
        sample
    }

    /// Runs up to the end of cycle `cycles` (from wherever the run stands), calling `each`
    /// after every sample with the simulation and the sample, without allocating.
    pub fn run_cycles_with(&mut self, cycles: u32, mut each: impl FnMut(&mut Self, &Sample)) {
        while self.sequencer.upcoming_cycle() <= cycles {
            let sample = self.step();
            each(self, &sample);
        }
    }

    /// Checks that running from here to the end of cycle `cycles` stays within
    /// [`MAX_RUN_SAMPLES`] and [`MAX_RUN_SUBSTEPS`], and returns the bound of its samples
    /// (nominal cycles plus the longest settling time of an estimation cycle).
    ///
    /// # Errors
    /// [`SimError::TooLong`] or [`SimError::TooMuchWork`], with the figure and the limit.
    pub fn check_run(&self, cycles: u32) -> Result<u64, SimError> {
        let samples = self
            .sequencer
            .run_samples_bound(self.sequencer.upcoming_cycle(), cycles);
        check_budget(
            samples,
            self.plant.substeps_per_sample(),
            self.sequencer.sample_time(),
        )?;
        // Within the budget, so exact and small.
        Ok(samples as u64)
    }

    /// Runs up to the end of cycle `cycles` and records every sample.
    ///
    /// # Errors
    /// [`SimError::TooLong`] or [`SimError::TooMuchWork`] before any step if the run
    /// exceeds the budget ([`Simulation::check_run`]); [`SimError::Diverged`] at the end
    /// of the first cycle in which the state stopped being finite.
    #[cfg(feature = "alloc")]
    pub fn run_cycles(&mut self, cycles: u32) -> Result<alloc::vec::Vec<Sample>, SimError> {
        let bound = self.check_run(cycles)?;
        let mut trace = alloc::vec::Vec::with_capacity(bound as usize);
        let mut diverged = None;
        for cycle in self.sequencer.upcoming_cycle()..=cycles {
            self.run_cycles_with(cycle, |_, s| {
                if diverged.is_none() {
                    diverged = divergence(s);
                }
                trace.push(*s);
            });
            if let Some(e) = diverged {
                return Err(e);
            }
        }
        Ok(trace)
    }
}

impl<P, L, M, X> Simulation<P, L, M>
where
    P: Plant<Load = Payload<X>>,
    L: Load,
    M: MotionLaw,
    X: Load,
{
    /// As [`Simulation::run_cycles_with`], switching the plant's payload at `change`
    /// (Vanbecelaere et al. 2022, §5.2: the sledge mass +20 % after the forward movement of cycle 2); the plant
    /// carries the new load from the sample at `change` on.
    ///
    /// # Errors
    /// [`SimError::DoesNotFit`] if the event lies outside its phase.
    pub fn run_cycles_with_payload_change(
        &mut self,
        cycles: u32,
        change: &EventTime,
        mut each: impl FnMut(&mut Self, &Sample),
    ) -> Result<(), SimError> {
        let offset = self.sequencer.event_offset(change)?;
        while self.sequencer.upcoming_cycle() <= cycles {
            let sample = self.step_with(|plant, tick| {
                if tick.cycle == change.cycle
                    && tick.phase == change.phase
                    && tick.phase_sample == offset
                {
                    plant.load_mut().change();
                }
            });
            each(self, &sample);
        }
        Ok(())
    }
}

/// Torque and tracking figures of one movement of a trace.
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovementSummary {
    /// 1-based cycle.
    pub cycle: u32,
    /// [`Phase::Forward`] or [`Phase::Backward`].
    pub phase: Phase,
    /// Duration of the movement \[s\].
    pub duration: f64,
    /// RMS of the applied motor torque over the movement [N·m].
    pub rms_torque: f64,
    /// Largest |applied torque| [N·m].
    pub max_torque: f64,
    /// Largest |θ* − θ| during the movement \[rad\].
    pub max_tracking_error: f64,
    /// |θ* − θ| at the last sample of the movement \[rad\].
    pub final_tracking_error: f64,
    /// Samples at which the demand exceeded the peak torque.
    pub saturated_samples: usize,
}

/// One [`MovementSummary`] per forward and backward movement in `trace`, in order.
#[cfg(feature = "alloc")]
#[must_use]
pub fn summarize(trace: &[Sample], sample_time: f64) -> alloc::vec::Vec<MovementSummary> {
    let mut out = alloc::vec::Vec::new();
    let moving = |s: &Sample| matches!(s.phase, Phase::Forward | Phase::Backward);
    let mut rest = trace;
    while let Some(start) = rest.iter().position(moving) {
        let first = &rest[start];
        let len = rest[start..]
            .iter()
            .position(|s| s.phase != first.phase || s.cycle != first.cycle)
            .unwrap_or(rest.len() - start);
        let part = &rest[start..start + len];
        let sum_sq: f64 = part.iter().map(|s| s.torque * s.torque).sum();
        let error = |s: &Sample| (s.theta_ref - s.theta).abs();
        out.push(MovementSummary {
            cycle: first.cycle,
            phase: first.phase,
            duration: len as f64 * sample_time,
            rms_torque: crate::math::sqrt(sum_sq / len as f64),
            max_torque: part.iter().map(|s| s.torque.abs()).fold(0.0, f64::max),
            max_tracking_error: part.iter().map(error).fold(0.0, f64::max),
            final_tracking_error: part.last().map_or(0.0, error),
            saturated_samples: part.iter().filter(|s| s.saturated).count(),
        });
        rest = &rest[start + len..];
    }
    out
}

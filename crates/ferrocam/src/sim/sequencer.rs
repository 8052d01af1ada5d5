//! The point-to-point cycle sequencer of §4.2 of the on-line optimization paper: the
//! booleans x_AB, x_B, x_BA, x_A and x_est, the reference θ* of eq. (22), and the slowed
//! estimation movement (real-time block: no allocation).

use super::SimError;
use crate::control::Setpoint;
use crate::error::{InvalidValue, check_non_negative, check_positive};
use crate::machine::CycleTimes;

/// A rest-to-rest movement in scaled coordinates (paper §2.2, eq. 4–6): φ(x) for the scaled
/// time x ∈ [−1, 1], with φ from −1 to 1 (forward) or from 1 to −1 (backward).
pub trait Movement {
    /// [φ, dφ/dx, d²φ/dx²] at scaled time `x` ∈ [−1, 1].
    fn scaled(&self, x: f64) -> [f64; 3];
}

impl<M: Movement + ?Sized> Movement for &M {
    fn scaled(&self, x: f64) -> [f64; 3] {
        (**self).scaled(x)
    }
}

/// The four phases of a point-to-point cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Forward movement A → B (x_AB).
    Forward,
    /// Rest in B (x_B).
    RestB,
    /// Backward movement B → A (x_BA).
    Backward,
    /// Rest in A (x_A).
    RestA,
}

/// The booleans of §4.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Flags {
    /// x_AB: forward movement.
    pub forward: bool,
    /// x_B: rest in B.
    pub rest_b: bool,
    /// x_BA: backward movement.
    pub backward: bool,
    /// x_A: rest in A.
    pub rest_a: bool,
    /// x_est: estimation interval (injection on, feedforward off).
    pub estimation: bool,
}

/// How the estimation movement is timed.
///
/// x_est rises `window` samples (one period 1/f of the injection, so that the SDFT window is
/// full of relevant data) before the slowed backward movement starts, and falls after the
/// settling time: at the first sample after the end of the backward reference at which the
/// tracking error |θ* − θ| has stayed ≤ `settle_tolerance` for `settle_samples` consecutive
/// samples — or, at the latest, at the end of the rest in A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationTiming {
    /// The 1-based cycle whose backward movement is the estimation movement (paper: 2).
    pub cycle: u32,
    /// Slow-down factor of that movement (≥ 1; paper: 10).
    pub slowdown: f64,
    /// The lead of x_est before x_BA: the SDFT window N = 1/(f t_s) [samples].
    pub window: u32,
    /// Settling tolerance on |θ* − θ| [rad].
    pub settle_tolerance: f64,
    /// Samples the error must stay within the tolerance.
    pub settle_samples: u32,
}

/// A moment in the run: `offset` [s] after the start of `phase` in 1-based `cycle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventTime {
    /// 1-based cycle.
    pub cycle: u32,
    /// Phase of that cycle.
    pub phase: Phase,
    /// Time after the start of the phase [s], within the phase.
    pub offset: f64,
}

/// One sample of the sequencer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// 1-based cycle.
    pub cycle: u32,
    /// Phase.
    pub phase: Phase,
    /// The booleans.
    pub flags: Flags,
    /// Reference θ*, θ̇*, θ̈* (eq. 22).
    pub setpoint: Setpoint,
    /// Samples since x_est rose, while it is true (the injection's clock).
    pub estimation_sample: Option<u64>,
    /// True at the sample where x_est fell because the rest in A ended before the axis
    /// settled.
    pub settle_timed_out: bool,
}

/// The cycle sequencer.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequencer {
    times: CycleTimes,
    sample_time: f64,
    estimation: Option<EstimationTiming>,
    cycle: u32,
    sample: u64,
    estimation_start: Option<u64>,
    estimation_done: bool,
    settled_for: u32,
}

/// Slack when comparing a sample time with a phase boundary, in samples: absorbs rounding
/// in k·t_s so that a boundary on the grid belongs to the next phase.
const GRID_SLACK: f64 = 1e-9;

impl Sequencer {
    /// A sequencer for `times` sampled every `sample_time` [s], starting at cycle 1 in A.
    ///
    /// # Errors
    /// [`SimError`] for bad times, a slow-down < 1, a negative tolerance, an estimation
    /// cycle 0, or a lead 1/f longer than the rest in B ("does not fit the cycle").
    pub fn new(
        times: CycleTimes,
        sample_time: f64,
        estimation: Option<EstimationTiming>,
    ) -> Result<Self, SimError> {
        times.validate()?;
        check_positive("sample_time", "> 0 s", sample_time)?;
        if let Some(est) = &estimation {
            if est.cycle == 0 {
                return Err(InvalidValue::new("estimation cycle", ">= 1", 0.0).into());
            }
            if !(est.slowdown.is_finite() && est.slowdown >= 1.0) {
                return Err(InvalidValue::new("slowdown", ">= 1", est.slowdown).into());
            }
            check_non_negative("settle_tolerance", ">= 0 rad", est.settle_tolerance)?;
            let lead = f64::from(est.window) * sample_time;
            if lead > times.t_b + GRID_SLACK * sample_time {
                return Err(SimError::DoesNotFit {
                    what: "the estimation lead 1/f",
                    duration: lead,
                    phase: "the rest in B (t_b)",
                    available: times.t_b,
                });
            }
        }
        Ok(Self {
            times,
            sample_time,
            estimation,
            cycle: 1,
            sample: 0,
            estimation_start: None,
            estimation_done: false,
            settled_for: 0,
        })
    }

    /// Durations [s] of the four phases of 1-based `cycle` (the backward movement slowed
    /// down in the estimation cycle).
    #[must_use]
    pub fn phase_durations(&self, cycle: u32) -> [f64; 4] {
        let t = &self.times;
        let slow = match &self.estimation {
            Some(e) if e.cycle == cycle => e.slowdown,
            _ => 1.0,
        };
        [t.t_ab, t.t_b, slow * t.t_ba, t.t_a]
    }

    /// Number of samples of 1-based `cycle`.
    #[must_use]
    pub fn cycle_samples(&self, cycle: u32) -> u64 {
        let total: f64 = self.phase_durations(cycle).iter().sum();
        crate::math::ceil(total / self.sample_time - GRID_SLACK) as u64
    }

    /// Samples before the first sample of 1-based `cycle`.
    #[must_use]
    pub fn cycle_start_sample(&self, cycle: u32) -> u64 {
        (1..cycle).map(|c| self.cycle_samples(c)).sum()
    }

    /// The global sample index of `event`.
    ///
    /// # Errors
    /// [`SimError::DoesNotFit`] if the offset is negative or beyond its phase;
    /// [`SimError::Invalid`] for cycle 0.
    pub fn event_sample(&self, event: &EventTime) -> Result<u64, SimError> {
        if event.cycle == 0 {
            return Err(InvalidValue::new("event cycle", ">= 1", 0.0).into());
        }
        let d = self.phase_durations(event.cycle);
        let index = phase_index(event.phase);
        if !(event.offset >= 0.0 && event.offset <= d[index]) {
            return Err(SimError::DoesNotFit {
                what: "the event offset",
                duration: event.offset,
                phase: phase_name(event.phase),
                available: d[index],
            });
        }
        let start: f64 = d[..index].iter().sum::<f64>() + event.offset;
        Ok(self.cycle_start_sample(event.cycle)
            + crate::math::ceil(start / self.sample_time - GRID_SLACK) as u64)
    }

    /// The sample time t_s [s].
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The cycle times.
    #[must_use]
    pub fn times(&self) -> &CycleTimes {
        &self.times
    }

    /// The 1-based cycle the next [`Sequencer::tick`] belongs to.
    #[must_use]
    pub fn upcoming_cycle(&self) -> u32 {
        if self.sample >= self.cycle_samples(self.cycle) {
            self.cycle + 1
        } else {
            self.cycle
        }
    }

    /// Advances one sample: evaluates the reference from `forward` or `backward` and the
    /// booleans. `tracking_error` [rad] is the latest |θ* − θ| (for the settling criterion).
    pub fn tick<F: Movement + ?Sized, B: Movement + ?Sized>(
        &mut self,
        forward: &F,
        backward: &B,
        tracking_error: f64,
    ) -> Tick {
        if self.sample >= self.cycle_samples(self.cycle) {
            self.cycle += 1;
            self.sample = 0;
            self.estimation_start = None;
            self.estimation_done = false;
            self.settled_for = 0;
        }
        let k = self.sample as f64;
        let ts = self.sample_time;
        let d = self.phase_durations(self.cycle);
        let bounds = [d[0], d[0] + d[1], d[0] + d[1] + d[2]];
        let before = |b: f64| k < b / ts - GRID_SLACK;
        let stroke = self.times.stroke;
        let (phase, setpoint) = if before(bounds[0]) {
            (Phase::Forward, movement(forward, k * ts, d[0], stroke))
        } else if before(bounds[1]) {
            (Phase::RestB, rest(stroke))
        } else if before(bounds[2]) {
            (
                Phase::Backward,
                movement(backward, k * ts - bounds[1], d[2], stroke),
            )
        } else {
            (Phase::RestA, rest(0.0))
        };

        let mut settle_timed_out = false;
        if let Some(est) = self.estimation.filter(|e| e.cycle == self.cycle) {
            let lead_start = bounds[1] / ts - f64::from(est.window);
            if self.estimation_start.is_none()
                && !self.estimation_done
                && k >= lead_start - GRID_SLACK
            {
                self.estimation_start = Some(self.sample);
            }
            if self.estimation_start.is_some() && phase == Phase::RestA {
                if tracking_error.abs() <= est.settle_tolerance {
                    self.settled_for += 1;
                } else {
                    self.settled_for = 0;
                }
                let last = self.sample + 1 >= self.cycle_samples(self.cycle);
                if self.settled_for >= est.settle_samples || last {
                    settle_timed_out = self.settled_for < est.settle_samples;
                    self.estimation_start = None;
                    self.estimation_done = true;
                }
            }
        }
        let estimation_sample = self.estimation_start.map(|s| self.sample - s);
        self.sample += 1;
        Tick {
            cycle: self.cycle,
            phase,
            flags: Flags {
                forward: phase == Phase::Forward,
                rest_b: phase == Phase::RestB,
                backward: phase == Phase::Backward,
                rest_a: phase == Phase::RestA,
                estimation: estimation_sample.is_some(),
            },
            setpoint,
            estimation_sample,
            settle_timed_out,
        }
    }
}

fn phase_index(phase: Phase) -> usize {
    match phase {
        Phase::Forward => 0,
        Phase::RestB => 1,
        Phase::Backward => 2,
        Phase::RestA => 3,
    }
}

/// The name of `phase` as messages and reports use it.
#[must_use]
pub fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Forward => "forward A→B",
        Phase::RestB => "rest in B",
        Phase::Backward => "backward B→A",
        Phase::RestA => "rest in A",
    }
}

fn rest(position: f64) -> Setpoint {
    Setpoint {
        position,
        speed: 0.0,
        acceleration: 0.0,
    }
}

/// θ* = (Δθ/2)(φ + 1) at time `t` [s] into a movement of `duration` [s] (eq. 4–5):
/// x = 2t/T − 1, θ̇* = (Δθ/T) φ', θ̈* = (2Δθ/T²) φ''.
fn movement<M: Movement + ?Sized>(m: &M, t: f64, duration: f64, stroke: f64) -> Setpoint {
    let x = (2.0 * t / duration - 1.0).clamp(-1.0, 1.0);
    let [phi, d1, d2] = m.scaled(x);
    Setpoint {
        position: 0.5 * stroke * (phi + 1.0),
        speed: stroke / duration * d1,
        acceleration: 2.0 * stroke / (duration * duration) * d2,
    }
}

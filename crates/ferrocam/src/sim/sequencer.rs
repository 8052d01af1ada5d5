//! The point-to-point cycle sequencer of §4.2 of Vanbecelaere et al. 2022: the
//! booleans x_AB, x_B, x_BA, x_A and x_est, the reference θ* of eq. (22), and the slowed
//! estimation movement (real-time block: no allocation).

use super::SimError;
use crate::error::{InvalidValue, check_non_negative};
use crate::machine::CycleTimes;
use crate::profile::{Kinematics, MotionLaw, Movement, Phase};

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
/// settling time t_set. Settling criterion: after the end of the backward reference the
/// tracking error θ* − θ is averaged over consecutive blocks of one injection period
/// (N samples, which cancels the injected ripple exactly); x_est falls after the first block
/// whose mean has a magnitude ≤ `settle_tolerance`, or after `max_settle_samples` at the
/// latest (then [`Tick::settle_timed_out`] is set). The settling time extends the rest in A of the
/// estimation cycle: the full t_A (at least the one sample at which x_est fell) follows the
/// fall of x_est, as the on-line optimizer runs there (Vanbecelaere et al. 2022, §4.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationTiming {
    /// The 1-based cycle whose backward movement is the estimation movement (Vanbecelaere et al. 2022: 2).
    pub cycle: u32,
    /// Slow-down factor of that movement (≥ 1; Vanbecelaere et al. 2022: 10).
    pub slowdown: f64,
    /// The lead of x_est before x_BA: the SDFT window N = 1/(f t_s) \[samples\].
    pub window: u32,
    /// Settling tolerance on the period-averaged |θ* − θ| \[rad\].
    pub settle_tolerance: f64,
    /// Longest settling time \[samples\].
    pub max_settle_samples: u32,
}

/// A moment in the run: `offset` \[s\] after the start of `phase` in 1-based `cycle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventTime {
    /// 1-based cycle.
    pub cycle: u32,
    /// Phase of that cycle.
    pub phase: Phase,
    /// Time after the start of the phase \[s\], within the phase.
    pub offset: f64,
}

/// One sample of the sequencer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// 1-based cycle.
    pub cycle: u32,
    /// Phase.
    pub phase: Phase,
    /// Samples since the start of the phase.
    pub phase_sample: u64,
    /// The booleans.
    pub flags: Flags,
    /// Reference θ*, θ̇*, θ̈*, θ⃛* at the sample (eq. 22).
    pub setpoint: Kinematics,
    /// The reference half a sample later, in the middle of the interval over which the
    /// sample's torque is held: what the torque feedforward should aim at.
    pub midpoint: Kinematics,
    /// Samples since x_est rose, while it is true (the injection's clock).
    pub estimation_sample: Option<u64>,
    /// True at the first sample after x_est fell because the axis did not settle within
    /// the longest settling time.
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
    /// Sample of the estimation cycle at which x_est fell (the settling time ended).
    settle_end: Option<u64>,
    /// Sum and count of the tracking errors of the current settling block.
    settle_sum: f64,
    settle_count: u32,
    /// The current cycle's layout, computed once per cycle.
    layout: Layout,
}

/// Phase durations \[s\] and phase starts \[samples\] of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layout {
    durations: [f64; 4],
    starts: [u64; 4],
    /// Samples of the whole cycle; `None` for an estimation cycle, whose length depends on
    /// the settling time.
    samples: Option<u64>,
    rest_a_samples: u64,
}

/// Slack when comparing a sample time with a phase boundary, in samples: absorbs rounding
/// in k·t_s so that a boundary on the grid belongs to the next phase.
const GRID_SLACK: f64 = 1e-9;

impl Sequencer {
    /// A sequencer for `times` sampled every `sample_time` \[s\], starting at cycle 1 in A.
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
        times.check_sampling(sample_time)?;
        if let Some(est) = &estimation {
            if est.cycle == 0 {
                return Err(InvalidValue::new("estimation cycle", ">= 1", 0.0).into());
            }
            check_slowdown(est.slowdown)?;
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
        let mut sequencer = Self {
            times,
            sample_time,
            estimation,
            cycle: 1,
            sample: 0,
            estimation_start: None,
            settle_end: None,
            settle_sum: 0.0,
            settle_count: 0,
            layout: Layout {
                durations: [0.0; 4],
                starts: [0; 4],
                samples: None,
                rest_a_samples: 0,
            },
        };
        sequencer.layout = sequencer.layout_of(1);
        Ok(sequencer)
    }

    fn layout_of(&self, cycle: u32) -> Layout {
        let ts = self.sample_time;
        let d = self.phase_durations(cycle);
        let estimating = self.estimation.is_some_and(|e| e.cycle == cycle);
        Layout {
            durations: d,
            starts: [
                0,
                to_samples(d[0], ts),
                to_samples(d[0] + d[1], ts),
                to_samples(d[0] + d[1] + d[2], ts),
            ],
            samples: (!estimating).then(|| self.nominal_cycle_samples(cycle)),
            rest_a_samples: to_samples(d[3], ts),
        }
    }

    /// Durations \[s\] of the four phases of 1-based `cycle` (the backward movement slowed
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

    /// Number of samples of 1-based `cycle`, without the settling time of an estimation
    /// cycle (which depends on the run).
    #[must_use]
    pub fn nominal_cycle_samples(&self, cycle: u32) -> u64 {
        let total: f64 = self.phase_durations(cycle).iter().sum();
        to_samples(total, self.sample_time)
    }

    /// An upper bound of the samples from the start of 1-based cycle `from` to the end of
    /// cycle `to` (0 if `to < from`): the nominal cycles, plus the longest settling time of
    /// the estimation cycle if it lies in the range. In `f64`, so that absurd inputs
    /// (10⁹ cycles of 10¹² s) give a figure to refuse instead of an overflow; computed
    /// without a loop over the cycles.
    #[must_use]
    pub fn run_samples_bound(&self, from: u32, to: u32) -> f64 {
        if to < from {
            return 0.0;
        }
        let ts = self.sample_time;
        let t = &self.times;
        let normal = ceil_samples(t.t_ab, ts)
            + ceil_samples(t.t_b, ts)
            + ceil_samples(t.t_ba, ts)
            + ceil_samples(t.t_a, ts);
        let mut total = f64::from(to - from + 1) * normal;
        if let Some(est) = self.estimation.filter(|e| (from..=to).contains(&e.cycle)) {
            total += ceil_samples((est.slowdown - 1.0) * t.t_ba, ts)
                + f64::from(est.max_settle_samples)
                + 1.0;
        }
        total
    }

    /// Length of the current cycle [samples]: nominal, plus the settling time once known;
    /// `u64::MAX` while an estimation cycle is still settling.
    fn current_cycle_samples(&self) -> u64 {
        match (self.layout.samples, self.settle_end) {
            (Some(n), _) => n,
            (None, Some(end)) => end + self.layout.rest_a_samples,
            (None, None) => u64::MAX,
        }
    }

    /// Checks that `event` lies within its phase (nominal durations) and returns its
    /// offset from the start of the phase \[samples\].
    ///
    /// # Errors
    /// [`SimError::DoesNotFit`] if the offset is negative or beyond its phase;
    /// [`SimError::Invalid`] for cycle 0.
    pub fn event_offset(&self, event: &EventTime) -> Result<u64, SimError> {
        if event.cycle == 0 {
            return Err(InvalidValue::new("event cycle", ">= 1", 0.0).into());
        }
        let d = self.phase_durations(event.cycle)[phase_index(event.phase)];
        if !(event.offset >= 0.0 && event.offset <= d) {
            return Err(SimError::DoesNotFit {
                what: "the event offset",
                duration: event.offset,
                phase: phase_name(event.phase),
                available: d,
            });
        }
        Ok(to_samples(event.offset, self.sample_time))
    }

    /// Makes 1-based `cycle` the estimation cycle from now on (a re-estimation: the
    /// on-line loop's trigger or schedule); the previous estimation cycle is forgotten.
    ///
    /// # Errors
    /// [`SimError::Invalid`] if the sequencer has no estimation timing, if `cycle` has
    /// already started, or if the current cycle is an estimation cycle whose x_est has not
    /// fallen yet (its interval would be cut).
    pub fn schedule_estimation(&mut self, cycle: u32) -> Result<(), SimError> {
        let current = self.cycle;
        let estimating_now = self.settle_end.is_none();
        let Some(est) = self.estimation.as_mut() else {
            return Err(InvalidValue::new(
                "estimation cycle",
                "needs an estimation movement configured",
                f64::from(cycle),
            )
            .into());
        };
        if cycle <= current {
            return Err(InvalidValue::new(
                "estimation cycle",
                "> the cycle in progress",
                f64::from(cycle),
            )
            .into());
        }
        if est.cycle == current && estimating_now {
            return Err(InvalidValue::new(
                "estimation cycle",
                "not to be changed before x_est of the current estimation falls",
                f64::from(cycle),
            )
            .into());
        }
        est.cycle = cycle;
        Ok(())
    }

    /// The 1-based cycle whose backward movement is (or was last) the estimation movement.
    #[must_use]
    pub fn estimation_cycle(&self) -> Option<u32> {
        self.estimation.map(|e| e.cycle)
    }

    /// The sample time t_s \[s\].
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
        if self.sample >= self.current_cycle_samples() {
            self.cycle + 1
        } else {
            self.cycle
        }
    }

    /// Advances one sample: evaluates the reference from `forward` or `backward` and the
    /// booleans. `tracking_error` \[rad\] is the latest |θ* − θ| (for the settling criterion).
    pub fn tick<F: MotionLaw + ?Sized, B: MotionLaw + ?Sized>(
        &mut self,
        forward: &F,
        backward: &B,
        tracking_error: f64,
    ) -> Tick {
        if self.sample >= self.current_cycle_samples() {
            self.cycle += 1;
            self.sample = 0;
            self.estimation_start = None;
            self.settle_end = None;
            self.settle_sum = 0.0;
            self.settle_count = 0;
            self.layout = self.layout_of(self.cycle);
        }
        let ts = self.sample_time;
        let (d, starts) = (self.layout.durations, self.layout.starts);
        let k = self.sample;
        let stroke = self.times.stroke;
        // The reference at the sample and half a sample later (the middle of the interval
        // over which the torque is held).
        let (phase, setpoint, midpoint) = if k < starts[1] {
            let t = k as f64 * ts;
            let at = |t| movement(forward, t, d[0], stroke, stroke);
            (Phase::Forward, at(t), at(t + 0.5 * ts))
        } else if k < starts[2] {
            let rest = Kinematics::rest(stroke);
            (Phase::RestB, rest, rest)
        } else if k < starts[3] {
            let t = k as f64 * ts - (d[0] + d[1]);
            let at = |t| movement(backward, t, d[2], stroke, 0.0);
            (Phase::Backward, at(t), at(t + 0.5 * ts))
        } else {
            let rest = Kinematics::rest(0.0);
            (Phase::RestA, rest, rest)
        };
        let phase_sample = k - starts[phase_index(phase)];

        let mut settle_timed_out = false;
        if let Some(est) = self.estimation.filter(|e| e.cycle == self.cycle) {
            let lead_start = starts[2].saturating_sub(u64::from(est.window));
            if k == lead_start {
                self.estimation_start = Some(k);
            }
            if self.estimation_start.is_some() && phase == Phase::RestA {
                // `tracking_error` is that of the previous sample; from the second sample in
                // A on it belongs to the settling time.
                let mut settled = false;
                if phase_sample > 0 {
                    self.settle_sum += tracking_error;
                    self.settle_count += 1;
                    if self.settle_count == est.window {
                        let mean = self.settle_sum / f64::from(est.window);
                        settled = mean.abs() <= est.settle_tolerance;
                        self.settle_sum = 0.0;
                        self.settle_count = 0;
                    }
                }
                if settled || phase_sample >= u64::from(est.max_settle_samples) {
                    settle_timed_out = !settled;
                    self.estimation_start = None;
                    self.settle_end = Some(k);
                }
            }
        }
        let estimation_sample = self.estimation_start.map(|s| k - s);
        self.sample += 1;
        Tick {
            cycle: self.cycle,
            phase,
            phase_sample,
            flags: Flags {
                forward: phase == Phase::Forward,
                rest_b: phase == Phase::RestB,
                backward: phase == Phase::Backward,
                rest_a: phase == Phase::RestA,
                estimation: estimation_sample.is_some(),
            },
            setpoint,
            midpoint,
            estimation_sample,
            settle_timed_out,
        }
    }
}

/// Whole samples in `duration` \[s\] at `sample_time` \[s\], rounding up; a duration on the
/// grid (within 1e-9 samples) is not rounded up further.
fn to_samples(duration: f64, sample_time: f64) -> u64 {
    ceil_samples(duration, sample_time) as u64
}

/// [`to_samples`] as `f64`, for the bounds (no saturation, no overflow).
fn ceil_samples(duration: f64, sample_time: f64) -> f64 {
    crate::math::ceil(duration / sample_time - GRID_SLACK)
}

/// The largest slow-down factor of an estimation movement: 10⁴ (the reference uses 10);
/// beyond it the movement's own frequency, 1/(2 · slow-down · t_BA), underflows the
/// frequency responses.
pub const MAX_SLOWDOWN: f64 = 1e4;

/// The slow-down factor of an estimation movement must be finite, ≥ 1 and ≤
/// [`MAX_SLOWDOWN`].
///
/// # Errors
/// [`InvalidValue`] naming `slowdown`.
pub fn check_slowdown(slowdown: f64) -> Result<f64, InvalidValue> {
    if !(slowdown.is_finite() && slowdown >= 1.0) {
        Err(InvalidValue::new("slowdown", ">= 1", slowdown))
    } else if slowdown > MAX_SLOWDOWN {
        Err(InvalidValue::new("slowdown", "<= 1e4", slowdown))
    } else {
        Ok(slowdown)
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

/// The reference `t` \[s\] into a movement of `law` over `duration` \[s\] (eq. 4–5, by
/// [`Movement`]); at rest at `end` \[rad\] should the duration be invalid, which the checks
/// of [`Sequencer::new`] exclude.
fn movement<M: MotionLaw + ?Sized>(
    law: &M,
    t: f64,
    duration: f64,
    stroke: f64,
    end: f64,
) -> Kinematics {
    Movement::new(law, stroke, duration).map_or(Kinematics::rest(end), |m| m.at(t))
}

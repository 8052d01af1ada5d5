//! One trajectory type for every planner: duration, state at any time, samples on a grid,
//! the phase record, the limit check and the end check.

use super::constant::continuous::ContinuousTrajectory;
#[cfg(feature = "alloc")]
use super::constant::sampled::SampledTrajectory;
#[cfg(feature = "alloc")]
use super::multi::LineProfile;
use super::multi::SyncedProfile;
use super::varying::jerk::VaryingJerkTrajectory;
#[cfg(feature = "alloc")]
use super::varying::sampled::VaryingSampledTrajectory;
use super::varying::trajectory::VaryingTrajectory;
use crate::load::Load;
use crate::otg::{Input, Mode, OtgError, Sample};

/// Which planner produced a [`Trajectory`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planner {
    /// Constant dynamics with a torque-rate limit, continuous time (closed-form switching
    /// instants).
    ConstantContinuous,
    /// Constant dynamics with a torque-rate limit on the sample grid.
    ConstantSampled,
    /// Position-dependent dynamics (or constant ones from rest) without a torque-rate limit,
    /// continuous time: the phase-plane planner.
    VaryingContinuous,
    /// Position-dependent dynamics with a torque-rate limit, continuous time.
    VaryingJerk,
    /// Position-dependent dynamics (or no torque-rate limit) on the sample grid.
    VaryingSampled,
    /// Constant dynamics with a torque-rate limit, one axis of a synchronised multi-axis
    /// move ([`plan_multi`](crate::otg::plan_multi)): a profile of the common duration.
    Synchronised,
    /// One axis of a straight line in joint space ([`Sync::Phase`](crate::otg::Sync::Phase)
    /// with position-dependent dynamics or without a torque-rate limit): the path-constrained
    /// core's parameterisation of the line ([`plan_path`](crate::otg::path::plan_path)).
    #[cfg(feature = "alloc")]
    JointLine,
}

impl Planner {
    /// A short name for reports: `constant continuous`, `varying sampled`, …
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::ConstantContinuous => "constant dynamics, continuous",
            Self::ConstantSampled => "constant dynamics, sampled",
            Self::VaryingContinuous => "varying dynamics, continuous, no torque-rate limit",
            Self::VaryingJerk => "varying dynamics, continuous, torque-rate limit",
            Self::VaryingSampled => "varying dynamics, sampled",
            Self::Synchronised => "constant dynamics, synchronised to the common duration",
            #[cfg(feature = "alloc")]
            Self::JointLine => "straight line in joint space, path-constrained",
        }
    }
}

/// What holds during one phase of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// A constant torque rate u [N·m/s] (0: the torque is held).
    TorqueRate(f64),
    /// The torque held at τ [N·m] (a torque limit; without a torque-rate limit the torque
    /// jumps to it).
    Torque(f64),
    /// A cruise at speed ω [rad/s]: the torque is what holds that speed at each position,
    /// (T_l + ½ J' ω²)/G.
    Cruise(f64),
    /// On a straight line in joint space: the limit of the line's axis that governs
    /// (which axis, from 0, and which of its limits), `None` where none does.
    #[cfg(feature = "alloc")]
    Line(Option<crate::otg::path::Binding>),
}

/// One phase of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Duration \[s\], > 0.
    pub duration: f64,
    /// What holds during it.
    pub control: Control,
}

/// The varying-dynamics continuous trajectory keeps its integrated steps (about 40 kB):
/// with an allocator it lives on the heap so that a [`Trajectory`] (and a multi-axis one
/// holding several) stays small enough to move on a thread's stack; without one it is
/// inline.
#[cfg(feature = "alloc")]
pub(crate) type Held<T> = alloc::boxed::Box<T>;
/// Without an allocator the varying trajectory is held inline.
#[cfg(not(feature = "alloc"))]
pub(crate) type Held<T> = T;

/// Puts `value` where [`Held`] keeps it: on the heap.
#[cfg(feature = "alloc")]
pub(crate) fn hold<T>(value: T) -> Held<T> {
    alloc::boxed::Box::new(value)
}

/// Puts `value` where [`Held`] keeps it: inline.
#[cfg(not(feature = "alloc"))]
pub(crate) fn hold<T>(value: T) -> Held<T> {
    value
}

/// The planner-specific trajectory inside a [`Trajectory`]. The constant-dynamics
/// continuous one stays inline: that path must not allocate.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub(crate) enum Kind<'a, L: Load> {
    Continuous(ContinuousTrajectory),
    #[cfg(feature = "alloc")]
    Sampled(SampledTrajectory),
    Varying(Held<VaryingTrajectory<'a, L>>),
    VaryingJerk(VaryingJerkTrajectory<'a, L>),
    #[cfg(feature = "alloc")]
    VaryingSampled(VaryingSampledTrajectory),
    Synced(SyncedProfile),
    #[cfg(feature = "alloc")]
    Line(LineProfile<'a, L>),
}

/// A planned time-optimal trajectory, whatever planned it: ask it for its duration, its
/// state at any time, samples on any grid, its phases, and check it against its limits and
/// its target. It borrows the [`Input`] it was planned from.
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, plan};
/// // J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, 0 → 0.05 rad.
/// let input = Input {
///     load: ConstantLoad::new(0.1)?,
///     inertia: 0.0,
///     gear: 33.0,
///     start: AxisState::default(),
///     target: OtgTarget { position: 0.05, speed: 0.0 },
///     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
///     mode: Mode::Continuous,
/// };
/// let traj = plan(&input)?;
/// assert!((traj.duration() - 0.042_121_21).abs() < 1e-8);
/// let mid = traj.at(0.5 * traj.duration())?;
/// assert!((mid.position - 0.025).abs() < 1e-12);
/// assert!(traj.limit_violation()? == 0.0 && traj.final_error()? < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Trajectory<'a, L: Load> {
    pub(crate) kind: Kind<'a, L>,
    pub(crate) input: &'a Input<L>,
}

#[cfg(feature = "alloc")]
use super::state::sample_intervals;

/// Points per phase at which [`Trajectory::limit_violation`] evaluates a trajectory of
/// position-dependent dynamics (besides the phase ends).
pub const CHECK_POINTS_PER_PHASE: usize = 32;

impl<'a, L: Load> Trajectory<'a, L> {
    /// The planner that produced it.
    #[must_use]
    pub fn planner(&self) -> Planner {
        match &self.kind {
            Kind::Continuous(_) => Planner::ConstantContinuous,
            #[cfg(feature = "alloc")]
            Kind::Sampled(_) => Planner::ConstantSampled,
            Kind::Varying(_) => Planner::VaryingContinuous,
            Kind::VaryingJerk(_) => Planner::VaryingJerk,
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(_) => Planner::VaryingSampled,
            Kind::Synced(_) => Planner::Synchronised,
            #[cfg(feature = "alloc")]
            Kind::Line(_) => Planner::JointLine,
        }
    }

    /// The input it was planned from.
    #[must_use]
    pub fn input(&self) -> &'a Input<L> {
        self.input
    }

    /// Duration \[s\]: exact in continuous mode, whole samples in sampled mode.
    #[must_use]
    pub fn duration(&self) -> f64 {
        match &self.kind {
            Kind::Continuous(c) => c.duration(),
            #[cfg(feature = "alloc")]
            Kind::Sampled(s) => s.duration(),
            Kind::Varying(v) => v.duration(),
            Kind::VaryingJerk(v) => v.duration(),
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(v) => v.duration(),
            Kind::Synced(p) => p.duration(),
            #[cfg(feature = "alloc")]
            Kind::Line(l) => l.duration(),
        }
    }

    /// The continuous time-optimal duration \[s\]: [`Self::duration`] in continuous mode, the
    /// lower bound a sampled trajectory is measured against in sampled mode.
    ///
    /// # Errors
    /// As [`crate::otg::plan`] for the continuous plan of a sampled constant-dynamics move.
    pub fn continuous_duration(&self) -> Result<f64, OtgError> {
        match &self.kind {
            #[cfg(feature = "alloc")]
            Kind::Sampled(s) => {
                let first = &s.samples()[0];
                let start = crate::otg::AxisState {
                    position: first.position,
                    speed: first.speed,
                    torque: first.torque,
                };
                Ok(ContinuousTrajectory::new(s.axis(), &start, &self.input.target)?.duration())
            }
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(v) => Ok(v.continuous_duration()),
            _ => Ok(self.duration()),
        }
    }

    /// The sample time h \[s\] of a sampled trajectory, `None` in continuous mode.
    #[must_use]
    pub fn sample_time(&self) -> Option<f64> {
        match self.input.mode {
            #[cfg(feature = "alloc")]
            Mode::Sampled { sample_time } => Some(sample_time),
            Mode::Continuous => None,
        }
    }

    /// The state at time `t` \[s\]: position, speed, motor torque and the torque rate applied
    /// from `t` on. Before 0 the start; after the end the target (moving on at its speed).
    /// Sampled trajectories are evaluated between their samples too (the torque rate held
    /// over each sample, the true model integrated for position-dependent loads); without a
    /// torque-rate limit in continuous mode the torque jumps at the switches, and the torque
    /// rate given along a cruise is the derivative of its holding torque.
    ///
    /// # Errors
    /// [`OtgError`] if the integration of a position-dependent model fails (it did not
    /// while planning).
    pub fn at(&self, t: f64) -> Result<Sample, OtgError> {
        let sample = |time: f64, state: crate::otg::AxisState, torque_rate: f64| Sample {
            time,
            torque_rate,
            torque: state.torque,
            position: state.position,
            speed: state.speed,
        };
        match &self.kind {
            Kind::Continuous(c) => {
                let (s, u) = c.at(t);
                Ok(sample(t, s, u))
            }
            #[cfg(feature = "alloc")]
            Kind::Sampled(s) => Ok(s.at(t)),
            Kind::Varying(v) => {
                let (s, u) = v.at_with_rate(t)?;
                Ok(sample(t, s, u))
            }
            Kind::VaryingJerk(v) => {
                let (s, u) = v.at(t)?;
                Ok(sample(t, s, u))
            }
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(v) => v.at(&self.input.load, &self.input.varying_limits(), t),
            Kind::Synced(p) => {
                let (s, u) = p.at(t);
                Ok(sample(t, s, u))
            }
            #[cfg(feature = "alloc")]
            Kind::Line(l) => {
                let (s, u) = l.at(self.input, t)?;
                Ok(sample(t, s, u))
            }
        }
    }

    /// The trajectory on the grid t = 0, h, 2h, … before the end and the end itself at
    /// t = duration (a sampled trajectory on its own grid returns its samples).
    ///
    /// # Errors
    /// [`OtgError::Invalid`] if h is not > 0; [`OtgError::TooManySamples`] beyond
    /// [`MAX_SAMPLES`](crate::otg::MAX_SAMPLES) (checked before allocating); as [`Self::at`].
    #[cfg(feature = "alloc")]
    pub fn samples(&self, sample_time: f64) -> Result<alloc::vec::Vec<Sample>, OtgError> {
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        let duration = self.duration();
        let n = sample_intervals(duration, sample_time)?;
        if self.sample_time() == Some(sample_time) {
            match &self.kind {
                Kind::Sampled(s) => return Ok(s.samples().to_vec()),
                Kind::VaryingSampled(v) => return Ok(v.samples().to_vec()),
                _ => {}
            }
        }
        (0..=n)
            .map(|k| {
                let t = (k as f64 * sample_time).min(duration);
                let mut s = self.at(t)?;
                if k == n {
                    s.torque_rate = 0.0;
                }
                Ok(s)
            })
            .collect()
    }

    /// The phases in order, each of non-zero duration (sampled trajectories: the runs of
    /// samples with the same torque rate).
    #[must_use]
    pub fn phases(&self) -> Phases<'_, 'a, L> {
        Phases {
            trajectory: self,
            next: 0,
        }
    }

    /// Largest violation of the limits along the trajectory, each relative to the limit it
    /// breaks; 0 if all hold. Constant dynamics: exact (phase ends, and the speed's
    /// extremum within a phase or sample). Position-dependent dynamics: at the phase ends
    /// and [`CHECK_POINTS_PER_PHASE`] points inside each phase, and for sampled trajectories
    /// at the samples and the largest speed met between them. A brake pre-phase (a start
    /// whose torque must carry the speed over its limit) shows here by design.
    ///
    /// # Errors
    /// As [`Self::at`].
    pub fn limit_violation(&self) -> Result<f64, OtgError> {
        let l = &self.input.limits;
        let state = |s: &Sample| {
            let rate = l.torque_rate.map_or(0.0, |u| u.violation(s.torque_rate));
            rate.max(l.torque.violation(s.torque))
                .max(l.speed.violation(s.speed))
        };
        match &self.kind {
            Kind::Continuous(c) => Ok(c.limit_violation()),
            Kind::Synced(p) => Ok(p.limit_violation()),
            #[cfg(feature = "alloc")]
            Kind::Sampled(s) => Ok(super::constant::follow::limit_violation(
                s.axis(),
                s.samples(),
            )),
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(v) => {
                let worst = v.samples().iter().map(state).fold(0.0, f64::max);
                let peak = v.peak_speed();
                Ok(worst
                    .max(l.speed.violation(peak))
                    .max(l.speed.violation(-peak)))
            }
            _ => {
                let mut worst = 0.0_f64;
                let mut from = 0.0;
                for phase in self.phases() {
                    for i in 0..=CHECK_POINTS_PER_PHASE {
                        let t = from + phase.duration * i as f64 / CHECK_POINTS_PER_PHASE as f64;
                        let mut s = self.at(t)?;
                        if self.input.limits.torque_rate.is_none() {
                            s.torque_rate = 0.0;
                        }
                        worst = worst.max(state(&s));
                    }
                    from += phase.duration;
                }
                Ok(worst)
            }
        }
    }

    /// How far the end of the trajectory lies from the target: the largest of the position
    /// \[rad\], speed [rad/s] and torque [N·m] errors (the target torque holds the load), with
    /// the end integrated through all phases (constant dynamics, jerk-limited varying
    /// dynamics) or taken from the last sample.
    ///
    /// # Errors
    /// As [`Self::at`].
    pub fn final_error(&self) -> Result<f64, OtgError> {
        let target = &self.input.target;
        let hold = self.input.holding_torque(target.position);
        let end = match &self.kind {
            Kind::Continuous(c) => {
                let e = c.integrated_end();
                Sample {
                    time: c.duration(),
                    torque_rate: 0.0,
                    torque: e.torque,
                    position: e.position,
                    speed: e.speed,
                }
            }
            #[cfg(feature = "alloc")]
            Kind::Sampled(s) => *s.samples().last().ok_or(OtgError::NoPlan)?,
            #[cfg(feature = "alloc")]
            Kind::VaryingSampled(v) => *v.samples().last().ok_or(OtgError::NoPlan)?,
            Kind::Synced(p) => {
                let e = p.integrated_end();
                Sample {
                    time: p.duration(),
                    torque_rate: 0.0,
                    torque: e.torque,
                    position: e.position,
                    speed: e.speed,
                }
            }
            _ => self.at(self.duration())?,
        };
        Ok((end.position - target.position)
            .abs()
            .max((end.speed - target.speed).abs())
            .max((end.torque - hold).abs()))
    }
}

/// The phases of a [`Trajectory`], from [`Trajectory::phases`].
#[derive(Debug, Clone)]
pub struct Phases<'t, 'a, L: Load> {
    trajectory: &'t Trajectory<'a, L>,
    next: usize,
}

impl<L: Load> Iterator for Phases<'_, '_, L> {
    type Item = Phase;

    fn next(&mut self) -> Option<Phase> {
        let rate = |u: f64, duration: f64| Phase {
            duration,
            control: Control::TorqueRate(u),
        };
        loop {
            let i = self.next;
            self.next += 1;
            let phase = match &self.trajectory.kind {
                Kind::Continuous(c) => {
                    let (u, d) = c.phases().nth(i)?;
                    rate(u, d)
                }
                Kind::Synced(p) => {
                    let (u, d) = p.phases().nth(i)?;
                    rate(u, d)
                }
                Kind::Varying(v) => {
                    let l = &self.trajectory.input.limits;
                    let up = self.trajectory.input.target.position
                        > self.trajectory.input.start.position;
                    let (accel, brake, speed) = if up {
                        (l.torque.max, l.torque.min, l.speed.max)
                    } else {
                        (l.torque.min, l.torque.max, l.speed.min)
                    };
                    let d = *v.phases().get(i)?;
                    let control = match i {
                        0 => Control::Torque(accel),
                        1 => Control::Cruise(speed),
                        _ => Control::Torque(brake),
                    };
                    Phase {
                        duration: d,
                        control,
                    }
                }
                Kind::VaryingJerk(v) => {
                    let (u, d) = *v.phases().get(i)?;
                    if i == 3 {
                        let l = &self.trajectory.input.limits;
                        let up = self.trajectory.input.target.position
                            > self.trajectory.input.start.position;
                        Phase {
                            duration: d,
                            control: Control::Cruise(if up { l.speed.max } else { l.speed.min }),
                        }
                    } else {
                        rate(u, d)
                    }
                }
                #[cfg(feature = "alloc")]
                Kind::Sampled(s) => sample_run(s.samples(), i, &mut self.next)?,
                #[cfg(feature = "alloc")]
                Kind::VaryingSampled(v) => sample_run(v.samples(), i, &mut self.next)?,
                #[cfg(feature = "alloc")]
                Kind::Line(l) => {
                    let stretch = *l.stretches().get(i)?;
                    Phase {
                        duration: stretch.t.1 - stretch.t.0,
                        control: Control::Line(stretch.binding),
                    }
                }
            };
            if phase.duration > 0.0 {
                return Some(phase);
            }
        }
    }
}

/// The run of samples from `i` with the same torque rate as sample `i`, as a phase; `next`
/// is set to the sample after the run. `None` past the last interval (the last sample
/// starts none).
#[cfg(feature = "alloc")]
fn sample_run(samples: &[Sample], i: usize, next: &mut usize) -> Option<Phase> {
    let intervals = samples.len().saturating_sub(1);
    if i >= intervals {
        return None;
    }
    let u = samples[i].torque_rate;
    let mut end = i + 1;
    while end < intervals && samples[end].torque_rate == u {
        end += 1;
    }
    *next = end;
    Some(Phase {
        duration: samples[end].time - samples[i].time,
        control: Control::TorqueRate(u),
    })
}

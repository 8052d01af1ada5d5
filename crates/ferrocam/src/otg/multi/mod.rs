//! Several axes moved together: all reach their targets at the same instant (time
//! synchronisation), or additionally stay on the straight line between start and target in
//! joint space (phase synchronisation), or each alone for comparison.
//!
//! A machine with several axes must have them all at their targets at once, or the tool
//! misses its point: A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward
//! in Time", MSc thesis, Department of Automatic Control, Lund University, 2014
//! (ISRN LUTFD2/TFRT--5944--SE), §1.2, proposes to step every axis with its full capacity,
//! compare how far each got as a fraction of its distance and let the slowest govern — which
//! moves the axes along the straight line in joint space. With constant dynamics that line
//! is the one-axis problem of a path parameter s ∈ [0, 1] whose limits are the tightest of
//! the axes' limits divided by their distances ([`Sync::Phase`]). Time synchronisation
//! ([`Sync::Time`]) instead gives every axis its own time-optimal-shaped profile of the
//! common duration: the smallest duration every axis can meet exactly, which with non-zero
//! start or target speeds can be longer than the slowest axis's own minimum, because an
//! axis with a non-zero target speed cannot meet some durations above its minimum (Ruckig's
//! blocked intervals: L. Berscheid and T. Kröger, "Jerk-limited real-time trajectory
//! generation with arbitrary target states", Robotics: Science and Systems, 2021).
//!
//! [`plan_multi`] takes a slice of one-axis [`Input`]s (each axis with its own limits, gear,
//! inertia, load, start and target; one shared [`Mode`]) and a [`Sync`], and returns a
//! [`MultiTrajectory`]: one [`Trajectory`] per axis with one common duration, so every axis
//! answers the same questions as a one-axis plan. Up to [`MAX_AXES`] axes; nothing is
//! allocated for constant dynamics in continuous mode, and the module builds without `std`.
//!
//! | sync | load | what plans each axis |
//! |---|---|---|
//! | `None` | any | [`plan`](crate::otg::plan), alone; the common duration is the longest |
//! | `Time` | constant, torque-rate limit | a profile of the common duration ([`Planner::Synchronised`](crate::otg::Planner::Synchronised)) |
//! | `Phase` | constant, torque-rate limit | the path parameter's time-optimal trajectory, scaled by the axis's distance |
//! | `Phase` | position-dependent, or no torque-rate limit (feature `alloc`) | rest to rest in continuous mode: the path-constrained core on the line ([`joint_line`](crate::otg::path::joint_line), [`plan_path`](crate::otg::path::plan_path); with a torque-rate limit on every axis [`plan_path_rate_limited`](crate::otg::path::plan_path_rate_limited)), [`Planner::JointLine`](crate::otg::Planner::JointLine) |
//! | `Time` | position-dependent, or no torque-rate limit | [`MultiError::Unsupported`] |
//!
//! With position-dependent dynamics every axis's torque limit bounds the path's
//! acceleration s̈ and speed² ṡ² at every point of the line, and the slowest axis governs
//! there (§1.2 of Bäckström 2014): without a torque-rate limit the result is the
//! time-optimal parameterisation of the line, with one a jerk-limited trajectory that keeps
//! every limit (not the time-optimal one under the rate limit). That path is planned from
//! rest to rest only, in continuous mode; a moving start is refused naming its axis.
//!
//! In sampled mode every axis runs on the same controller grid: the common duration is the
//! smallest whole number of samples every axis can meet (above ⌈T/h⌉ only where that lies
//! in a blocked interval), and each axis's profile of that duration ends exactly on a
//! sample; its switching instants stay in continuous time (the sampled one-axis planner's
//! torque rate held over whole samples is not used for synchronised axes).
//!
//! ```
//! use ferrocam::load::ConstantLoad;
//! use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, Sync, plan_multi};
//! // Three kinematic axes (J = G = 1) from rest to rest, of different lengths and limits.
//! let axis = |to: f64, v: f64| -> Result<Input<ConstantLoad>, Box<dyn std::error::Error>> {
//!     Ok(Input {
//!         load: ConstantLoad::new(1.0)?,
//!         inertia: 0.0,
//!         gear: 1.0,
//!         start: AxisState::default(),
//!         target: OtgTarget { position: to, speed: 0.0 },
//!         limits: Limits::symmetric(Some(10.0), 2.0, v),
//!         mode: Mode::Continuous,
//!     })
//! };
//! let axes = [axis(1.0, 1.0)?, axis(-0.5, 2.0)?, axis(2.0, 3.0)?];
//! let time = plan_multi(&axes, Sync::Time)?;
//! let phase = plan_multi(&axes, Sync::Phase)?;
//! // Both end every axis on its target at one instant; the straight line never takes less
//! // (here the same: axis 2 governs both, to rounding).
//! for traj in time.axes().chain(phase.axes()) {
//!     assert!(traj.final_error()? < 1e-9 && traj.limit_violation()? == 0.0);
//! }
//! assert!((time.duration() - 2.209_975_124).abs() < 1e-9);
//! assert!(phase.duration() >= time.duration() * (1.0 - 1e-12));
//! assert!(phase.max_line_deviation()? < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod change;
#[cfg(feature = "alloc")]
mod line;
mod phase;
mod profile;
mod timed;

#[cfg(feature = "alloc")]
pub(crate) use line::LineProfile;
pub(crate) use profile::SyncedProfile;

use crate::load::Load;
use crate::math::sqrt;
use crate::otg::trajectory::Kind;
use crate::otg::{Input, Mode, OtgError, Trajectory, plan};
use timed::{TIMED_PHASES, TimedAxis};

/// The most axes [`plan_multi`] takes.
pub const MAX_AXES: usize = 8;

/// How the axes of a [`plan_multi`] move together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sync {
    /// Each axis alone, on its own time-optimal trajectory (for comparison).
    None,
    /// All axes reach their targets at the same instant, each on its own profile.
    #[default]
    Time,
    /// All axes stay on the straight line from start to target in joint space.
    Phase,
}

impl Sync {
    /// `none`, `time` or `phase`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Time => "time",
            Self::Phase => "phase",
        }
    }
}

/// Why a synchronised move cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MultiError {
    /// No axes were given.
    #[error("no axes given: a multi-axis move needs at least one")]
    NoAxes,
    /// More axes than [`MAX_AXES`].
    #[error("{count} axes given, at most {max} are supported")]
    TooManyAxes {
        /// Axes given.
        count: usize,
        /// The most supported.
        max: usize,
    },
    /// One axis's input or plan failed (index from 0).
    #[error("axis {axis}: {error}")]
    Axis {
        /// Index of the axis, from 0.
        axis: usize,
        /// What failed.
        error: OtgError,
    },
    /// The axes do not share one mode.
    #[error(
        "axis {axis}: its mode differs from axis 0's; all axes run in one mode (continuous, or sampled with one sample time)"
    )]
    ModeMismatch {
        /// Index of the axis, from 0.
        axis: usize,
    },
    /// In phase synchronisation, a start or target that does not lie on the straight line:
    /// its speed (or torque) must be the axis's distance times the path's.
    #[error(
        "axis {axis}: {name} is {value}, but phase synchronisation needs {expected} (its distance times the path speed of the longest axis) to stay on the straight line in joint space"
    )]
    NotCollinear {
        /// Index of the axis, from 0.
        axis: usize,
        /// `start speed`, `start torque` or `target speed`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The value on the line.
        expected: f64,
    },
    /// Phase synchronisation through the path-constrained core failed: the straight line
    /// in joint space cannot be parameterised (its constraint k is axis k − 1).
    #[cfg(feature = "alloc")]
    #[error("the straight line in joint space (constraint k is axis k − 1): {error}")]
    Line {
        /// What the path planner reported.
        error: crate::otg::path::PathError<OtgError>,
    },
    /// A combination not planned here.
    #[error("{what} is not supported")]
    Unsupported {
        /// What was asked.
        what: &'static str,
    },
}

impl MultiError {
    fn axis(axis: usize) -> impl Fn(OtgError) -> Self {
        move |error| Self::Axis { axis, error }
    }
}

/// The axes of a synchronised move: one [`Trajectory`] per axis, one common duration.
#[derive(Debug, Clone)]
pub struct MultiTrajectory<'a, L: Load> {
    axes: [Option<Trajectory<'a, L>>; MAX_AXES],
    count: usize,
    sync: Sync,
    duration: f64,
    continuous_duration: f64,
    /// The axes' own durations, if the synchronisation found them on its way (else they
    /// are planned when asked for).
    own: Option<[f64; MAX_AXES]>,
}

/// Each axis's own time-optimal duration \[s\], axis 0 first: a slice of one value per
/// axis ([`MultiTrajectory::axis_durations`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisDurations {
    values: [f64; MAX_AXES],
    count: usize,
}

impl core::ops::Deref for AxisDurations {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values[..self.count]
    }
}

impl<'a, L: Load> MultiTrajectory<'a, L> {
    /// Number of axes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are no axes (never: [`plan_multi`] refuses that).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// How the axes were synchronised.
    #[must_use]
    pub fn sync(&self) -> Sync {
        self.sync
    }

    /// The trajectory of axis `i` (from 0).
    #[must_use]
    pub fn axis(&self, i: usize) -> Option<&Trajectory<'a, L>> {
        self.axes.get(i)?.as_ref()
    }

    /// The trajectories, axis 0 first.
    pub fn axes(&self) -> impl Iterator<Item = &Trajectory<'a, L>> {
        self.axes.iter().flatten()
    }

    /// The common duration \[s\]: every axis ends then (with [`Sync::None`] the longest of
    /// the axes' own durations; the others have ended before). In sampled mode a whole
    /// number of samples.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The common duration in continuous time \[s\]: [`Self::duration`] in continuous mode,
    /// the bound the sampled duration is measured against in sampled mode.
    #[must_use]
    pub fn continuous_duration(&self) -> f64 {
        self.continuous_duration
    }

    /// Each axis's own time-optimal duration \[s\] (what it would take alone, in
    /// continuous time; with [`Sync::None`] in the mode planned). Time synchronisation and
    /// [`Sync::None`] find them while planning; for a line of the path-constrained core
    /// ([`Planner::JointLine`](crate::otg::Planner::JointLine)) each axis is planned alone
    /// here, when asked (a plan of the line does not need them).
    ///
    /// # Errors
    /// [`MultiError::Axis`] if an axis alone cannot be planned (its one-axis planner
    /// refuses the move, or runs out of its bounded work).
    pub fn axis_durations(&self) -> Result<AxisDurations, MultiError> {
        let mut values = [0.0; MAX_AXES];
        for (i, (v, traj)) in values.iter_mut().zip(self.axes()).enumerate() {
            *v = match &self.own {
                Some(own) => own[i],
                None => own_duration(traj.input()).map_err(MultiError::axis(i))?,
            };
        }
        Ok(AxisDurations {
            values,
            count: self.count,
        })
    }

    /// Largest limit violation over the axes ([`Trajectory::limit_violation`]).
    ///
    /// # Errors
    /// As [`Trajectory::limit_violation`].
    pub fn limit_violation(&self) -> Result<f64, OtgError> {
        self.axes()
            .try_fold(0.0_f64, |w, t| Ok(w.max(t.limit_violation()?)))
    }

    /// Largest distance of an axis's end from its target ([`Trajectory::final_error`]).
    ///
    /// # Errors
    /// As [`Trajectory::final_error`].
    pub fn final_error(&self) -> Result<f64, OtgError> {
        self.axes()
            .try_fold(0.0_f64, |w, t| Ok(w.max(t.final_error()?)))
    }

    /// The distance of the joint position at `t` \[s\] from the straight line through the
    /// start and the target positions, divided by the line's length (0 if every axis
    /// stays).
    ///
    /// # Errors
    /// As [`Trajectory::at`].
    pub fn line_deviation(&self, t: f64) -> Result<f64, OtgError> {
        let mut moved = [(0.0, 0.0); MAX_AXES];
        let (mut along, mut length2) = (0.0, 0.0);
        for (m, traj) in moved.iter_mut().zip(self.axes()) {
            let input = traj.input();
            let delta = input.target.position - input.start.position;
            let d = traj.at(t)?.position - input.start.position;
            *m = (d, delta);
            along += d * delta;
            length2 += delta * delta;
        }
        if length2 == 0.0 {
            return Ok(0.0);
        }
        // The part of the displacement across the line, component by component (the
        // difference of the squares would lose half the digits).
        let k = along / length2;
        let across: f64 = moved
            .iter()
            .map(|&(d, delta)| (d - k * delta) * (d - k * delta))
            .sum();
        Ok(sqrt(across / length2))
    }

    /// The largest [`Self::line_deviation`] at every phase end of every axis and at
    /// [`CHECK_POINTS_PER_PHASE`](crate::otg::CHECK_POINTS_PER_PHASE) points inside each.
    ///
    /// # Errors
    /// As [`Trajectory::at`].
    pub fn max_line_deviation(&self) -> Result<f64, OtgError> {
        let n = crate::otg::CHECK_POINTS_PER_PHASE;
        let mut worst = 0.0_f64;
        for traj in self.axes() {
            let mut from = 0.0;
            for phase in traj.phases() {
                for i in 0..=n {
                    let t = from + phase.duration * i as f64 / n as f64;
                    worst = worst.max(self.line_deviation(t)?);
                }
                from += phase.duration;
            }
        }
        Ok(worst)
    }
}

/// The sample time of `mode`, `None` in continuous mode.
fn sample_time(mode: Mode) -> Option<f64> {
    match mode {
        Mode::Continuous => None,
        #[cfg(feature = "alloc")]
        Mode::Sampled { sample_time } => Some(sample_time),
    }
}

/// Plans the move of every axis in `axes` with the synchronisation `sync`.
///
/// Every axis is validated as [`plan`] validates it; with [`Sync::Time`] each axis needs
/// constant dynamics and a torque-rate limit; [`Sync::Phase`] takes position-dependent
/// dynamics or no torque-rate limit rest to rest in continuous mode (module docs). The result is
/// checked before it is returned: every axis ends on its target (to 1e-9 of its move's
/// scale) at the common duration. [`plan_multi_into`] does the same into a result the
/// caller keeps (as a control loop would: nothing of its size is moved).
///
/// # Errors
/// [`MultiError`]: no axes or too many, the axes in different modes, one axis's invalid
/// input or infeasible start ([`MultiError::Axis`] with its index), a start or target off
/// the straight line in phase mode, the line's path failing ([`MultiError::Line`]), or an
/// unsupported combination.
pub fn plan_multi<L: Load>(
    axes: &[Input<L>],
    sync: Sync,
) -> Result<MultiTrajectory<'_, L>, MultiError> {
    let mut out = MultiTrajectory::new();
    plan_multi_into(axes, sync, &mut out)?;
    Ok(out)
}

impl<L: Load> MultiTrajectory<'_, L> {
    /// A result without axes, to plan into with [`plan_multi_into`].
    #[must_use]
    pub const fn new() -> Self {
        Self {
            axes: [const { None }; MAX_AXES],
            count: 0,
            sync: Sync::Time,
            duration: 0.0,
            continuous_duration: 0.0,
            own: None,
        }
    }
}

impl<L: Load> Default for MultiTrajectory<'_, L> {
    fn default() -> Self {
        Self::new()
    }
}

/// [`plan_multi`] into `out`, which holds the new plan afterwards (and no axes after an
/// error).
///
/// # Errors
/// As [`plan_multi`].
pub fn plan_multi_into<'a, L: Load>(
    axes: &'a [Input<L>],
    sync: Sync,
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    out.count = 0;
    out.axes.iter_mut().for_each(|a| *a = None);
    if axes.is_empty() {
        return Err(MultiError::NoAxes);
    }
    if axes.len() > MAX_AXES {
        return Err(MultiError::TooManyAxes {
            count: axes.len(),
            max: MAX_AXES,
        });
    }
    for (i, input) in axes.iter().enumerate() {
        input.validate().map_err(MultiError::axis(i))?;
        if input.mode != axes[0].mode {
            return Err(MultiError::ModeMismatch { axis: i });
        }
    }
    out.sync = sync;
    out.duration = 0.0;
    out.continuous_duration = 0.0;
    out.own = None;
    let result = plan_axes(axes, sync, out);
    if result.is_ok() {
        out.count = axes.len();
    } else {
        out.axes.iter_mut().for_each(|a| *a = None);
    }
    result
}

/// The synchronisation of validated `axes` into `out`.
fn plan_axes<'a, L: Load>(
    axes: &'a [Input<L>],
    sync: Sync,
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    if sync == Sync::None {
        for (i, input) in axes.iter().enumerate() {
            let traj = out.axes[i].insert(plan(input).map_err(MultiError::axis(i))?);
            out.own.get_or_insert_default()[i] = traj.duration();
            out.duration = out.duration.max(traj.duration());
            let continuous = traj.continuous_duration().map_err(MultiError::axis(i))?;
            out.continuous_duration = out.continuous_duration.max(continuous);
        }
        return Ok(());
    }
    let constant = axes.iter().all(|a| a.load.is_constant());
    let rate_limited = axes.iter().all(|a| a.limits.torque_rate.is_some());
    let h = sample_time(axes[0].mode);
    match sync {
        // The straight line as a path of the path-constrained core: each axis's torque
        // limit a constraint on (s̈, ṡ²) along it.
        Sync::Phase if !(constant && rate_limited) => return line_path(axes, h, out),
        Sync::Time if !constant => {
            return Err(MultiError::Unsupported {
                what: "time synchronisation with a position-dependent load",
            });
        }
        _ if !rate_limited => {
            return Err(MultiError::Unsupported {
                what: "time synchronisation without a torque-rate limit",
            });
        }
        _ => {}
    }
    match sync {
        Sync::Phase => phase::plan(axes, h, out),
        _ => time_profiles(axes, h, out),
    }
}

/// Phase synchronisation through the path-constrained core (continuous mode, rest to
/// rest), into `out`.
fn line_path<'a, L: Load>(
    axes: &'a [Input<L>],
    h: Option<f64>,
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    if h.is_some() {
        return Err(MultiError::Unsupported {
            what: "phase synchronisation in sampled mode with a position-dependent load or without a torque-rate limit",
        });
    }
    #[cfg(feature = "alloc")]
    return line::plan_line(axes, out);
    #[cfg(not(feature = "alloc"))]
    {
        let _ = (axes, out);
        Err(MultiError::Unsupported {
            what: "phase synchronisation with a position-dependent load or without a torque-rate limit (it needs the feature `alloc`)",
        })
    }
}

/// Sets axis `i` of `out` to `profile` of `input`, fitted to the common duration and
/// checked.
fn place<'a, L: Load>(
    out: &mut MultiTrajectory<'a, L>,
    i: usize,
    input: &'a Input<L>,
    profile: SyncedProfile,
) -> Result<(), MultiError> {
    let duration = out.duration;
    let traj = out.axes[i].insert(Trajectory {
        kind: Kind::Synced(profile),
        input,
    });
    if let Kind::Synced(p) = &mut traj.kind {
        p.fit(duration).map_err(MultiError::axis(i))?;
    }
    verify(traj).map_err(MultiError::axis(i))
}

/// The axes of `axes` analysed for prescribed durations, into `timed`.
fn timed_axes<L: Load>(
    axes: &[Input<L>],
    timed: &mut [Option<TimedAxis>; MAX_AXES],
) -> Result<(), MultiError> {
    for (i, input) in axes.iter().enumerate() {
        let axis = input.constant_axis().map_err(MultiError::axis(i))?;
        timed[i] =
            Some(TimedAxis::new(&axis, &input.start, &input.target).map_err(MultiError::axis(i))?);
    }
    Ok(())
}

/// The phases of one axis's profile, (jerk [rad/s³], duration \[s\]) each.
type Phases = [(f64, f64); TIMED_PHASES];

/// The most candidate durations [`search`] tries: each one past the previous one's
/// blocked interval of some axis (the random sets need at most three).
const MAX_CANDIDATES: usize = 64;

/// The smallest duration ≥ `from` \[s\] every axis of `timed` can meet (a whole number of
/// samples of `h` if sampled), with each axis's profile of it in `phases`.
fn search(
    timed: &[Option<TimedAxis>],
    from: f64,
    h: Option<f64>,
    phases: &mut [Phases; MAX_AXES],
) -> Result<f64, MultiError> {
    // A whole number of samples n h, rounded down where n h / h would round above n (a
    // sampled trajectory of it must have exactly n intervals).
    let whole = |t: f64| {
        h.map_or(t, |h| {
            let n = crate::math::ceil(t / h);
            let t = n * h;
            if crate::math::ceil(t / h) > n {
                t.next_down()
            } else {
                t
            }
        })
    };
    let mut t = whole(from);
    'candidates: for _ in 0..MAX_CANDIDATES {
        for (i, axis) in timed.iter().enumerate() {
            let Some(axis) = axis else { continue };
            match axis.profile(t) {
                Ok(p) => phases[i] = p,
                Err(until) if until > t => {
                    t = whole(until);
                    continue 'candidates;
                }
                Err(_) => break 'candidates,
            }
        }
        return Ok(t);
    }
    Err(MultiError::Axis {
        axis: 0,
        error: OtgError::Unverified {
            what: "the last common duration tried",
            value: t,
        },
    })
}

/// Time synchronisation: each axis's profile of the common duration, into `out`.
fn time_profiles<'a, L: Load>(
    axes: &'a [Input<L>],
    h: Option<f64>,
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    let mut timed = [None; MAX_AXES];
    timed_axes(axes, &mut timed)?;
    let mut slowest = 0.0_f64;
    for (i, t) in timed.iter().flatten().enumerate() {
        out.own.get_or_insert_default()[i] = t.min_duration();
        slowest = slowest.max(t.min_duration());
    }
    let mut phases = [[(0.0, 0.0); TIMED_PHASES]; MAX_AXES];
    let continuous = search(&timed, slowest, None, &mut phases)?;
    out.continuous_duration = continuous;
    out.duration = continuous;
    if h.is_some() {
        out.duration = search(&timed, continuous, h, &mut phases)?;
    }
    for (i, (input, t)) in axes.iter().zip(timed.iter().flatten()).enumerate() {
        let profile = SyncedProfile::new(t.axis(), t.start(), &phases[i], t.goal());
        place(out, i, input, profile)?;
    }
    Ok(())
}

/// The time-optimal duration \[s\] of the move of the validated `input` alone in
/// continuous time (0 for an axis that stays): without a torque-rate limit (a line's axis,
/// rest to rest) of the phase-plane plan, whose trajectory is not integrated; else of
/// [`plan`].
fn own_duration<L: Load>(input: &Input<L>) -> Result<f64, OtgError> {
    let (from, to) = (input.start.position, input.target.position);
    if to == from {
        Ok(0.0)
    } else if input.limits.torque_rate.is_none() {
        crate::otg::rest_to_rest_duration(&input.load, &input.varying_limits(), from, to)
    } else {
        Ok(plan(input)?.duration())
    }
}

/// The checks of [`plan_multi`] on one axis of a synchronised result: a finite duration
/// (its phases sum to the common one: [`SyncedProfile::fit`]), and the end on its target.
fn verify<L: Load>(trajectory: &Trajectory<'_, L>) -> Result<(), OtgError> {
    let duration = trajectory.duration();
    if !duration.is_finite() {
        return Err(OtgError::Unverified {
            what: "the duration",
            value: duration,
        });
    }
    let input = trajectory.input();
    let l = &input.limits;
    let scale = (input.target.position - input.start.position)
        .abs()
        .max(l.speed.max - l.speed.min)
        .max(l.torque.max - l.torque.min)
        .max(1.0);
    let error = trajectory.final_error()?;
    if error.is_nan() || error > 1e-9 * scale {
        return Err(OtgError::Unverified {
            what: "the distance of the end from the target",
            value: error,
        });
    }
    Ok(())
}

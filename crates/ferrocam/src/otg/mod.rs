//! Time-optimal torque-rate-, torque- and speed-limited trajectories of one axis, by
//! iterating forward from the start and backward from the goal and joining the two paths
//! where they meet: the method of A. Bäckström, "Time-Optimal Control by Iterating Forward
//! and Backward in Time", MSc thesis, Department of Automatic Control, Lund University, 2014
//! (§2.6–§3.7), for constant and for position-dependent dynamics.
//!
//! One entry point, [`plan`], takes an [`Input`] — the axis (constant inertia, gear and any
//! [`Load`](crate::load::Load): constant dynamics are a [`ConstantLoad`](crate::load::ConstantLoad)),
//! the start state, the target, the [`Limits`] (separate minimum and maximum for torque
//! rate, torque and speed; the torque rate optional) and the [`Mode`] (continuous, or
//! sampled with a sample time) — and returns one [`Trajectory`], whatever planned it:
//! [`Trajectory::duration`], [`Trajectory::at`] any time, [`Trajectory::samples`] on any
//! grid, [`Trajectory::phases`], [`Trajectory::limit_violation`] and
//! [`Trajectory::final_error`]. Every failure is one [`OtgError`] variant that names the
//! value or position. [`plan`]'s documentation lists which planner serves which input; the
//! constant-dynamics continuous one is closed-form, allocation-free and `no_std`.
//!
//! ```
//! use ferrocam::load::ConstantLoad;
//! use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, plan};
//! // A kinematic axis (J = G = 1): v ≤ 1 rad/s, a ≤ 2 rad/s², j ≤ 10 rad/s³, from a moving
//! // start to 1 rad at rest.
//! let input = Input {
//!     load: ConstantLoad::new(1.0)?,
//!     inertia: 0.0,
//!     gear: 1.0,
//!     start: AxisState { position: 0.0, speed: 0.5, torque: 0.0 },
//!     target: OtgTarget { position: 1.0, speed: 0.0 },
//!     limits: Limits::symmetric(Some(10.0), 2.0, 1.0),
//!     mode: Mode::Continuous,
//! };
//! let traj = plan(&input)?;
//! let end = traj.at(traj.duration())?;
//! assert!((end.position - 1.0).abs() < 1e-12 && end.speed.abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Beside it: [`worst_case`] plans a move as a planner with constant limits must (the worst
//! case over the move); [`SetpointGenerator`] is a control-loop block in the manner of
//! Ruckig's `update`; [`step_forward`], [`step_backward`] and [`follow_deadbeat`] are the
//! sampled construction's step functions and its deadbeat follow check (§2.9–§2.10).

mod constant;
mod error;
mod input;
mod multi;
#[cfg(feature = "alloc")]
pub mod path;
mod plan;
mod setpoint;
mod state;
pub(crate) mod trajectory;
mod varying;

pub use constant::axis::{OtgAxis, OtgLimits};
pub use constant::continuous::ContinuousTrajectory;
#[cfg(feature = "alloc")]
pub use constant::follow::{FollowReport, follow_deadbeat, limit_violation};
#[cfg(feature = "alloc")]
pub use constant::sampled::{SAMPLED_WORK, SampledTrajectory};
pub use constant::step::{step_backward, step_forward};
pub use error::OtgError;
pub use input::{Bounds, Input, Limits, MAX_MAGNITUDE, MIN_MAGNITUDE, Mode};
pub use multi::{
    AxisDurations, MAX_AXES, MultiError, MultiTrajectory, Sync, plan_multi, plan_multi_into,
};
pub use plan::{WorstCase, plan, worst_case};
pub use setpoint::{Setpoint, SetpointGenerator};
#[cfg(feature = "alloc")]
pub use state::MAX_SAMPLES;
pub use state::{AxisState, OtgTarget, Sample};
pub use trajectory::{CHECK_POINTS_PER_PHASE, Control, Phase, Phases, Planner, Trajectory};
pub use varying::jerk::{
    EXECUTION_POINTS, VaryingJerkLimits, VaryingJerkTrajectory, WorstCaseExecution,
    worst_case_execution,
};
pub use varying::phase_plane::{
    VARYING_WORK, VaryingLimits, rest_to_rest_duration, worst_case_duration,
};
#[cfg(feature = "alloc")]
pub use varying::sampled::{EXTRA_SAMPLES, VaryingSampledTrajectory};
pub use varying::trajectory::VaryingTrajectory;

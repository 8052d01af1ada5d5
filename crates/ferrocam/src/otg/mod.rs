//! Time-optimal torque-rate-, torque- and speed-limited trajectories of one axis by
//! iterating forward from the start and backward from the goal (thesis §2.6–§3.7, SPEC §5).
//!
//! - [`OtgAxis`]: the axis model τ̇ = u, ω̇ = (G τ − T_l)/J with separate minimum and
//!   maximum limits on u, τ and ω (eq. 2.33–2.34); [`OtgAxis::kinematic`] is Ruckig's
//!   v, a, j case (J = G = 1).
//! - [`ContinuousTrajectory`]: continuous time, exact switching instants, O(1) cost.
//! - [`SampledTrajectory`] (feature `alloc`): the thesis's sampled construction, one sample
//!   per h, exactly on the zero-order-hold dynamics; [`step_forward`] and [`step_backward`]
//!   are its step functions and [`follow_deadbeat`] the deadbeat follow check (§2.10).
//! - [`VaryingTrajectory`], [`VaryingJerkTrajectory`]: rest-to-rest moves of the exact
//!   varying model J(θ), T_l(θ) without and with a torque-rate limit (issue 7);
//!   [`VaryingSampledTrajectory`] (feature `alloc`) is either on the sample grid.
//! - [`SetpointGenerator`]: a control-loop block in the manner of Ruckig's `update`.
//!
//! Any start state within the limits works, and any target position with a target speed.

mod constant;
mod error;
mod setpoint;
mod state;
mod varying;

pub use constant::axis::{OtgAxis, OtgLimits};
pub use constant::continuous::ContinuousTrajectory;
#[cfg(feature = "alloc")]
pub use constant::follow::{FollowReport, follow_deadbeat, limit_violation};
#[cfg(feature = "alloc")]
pub use constant::sampled::{Sample, SampledTrajectory};
pub use constant::step::{step_backward, step_forward};
pub use error::OtgError;
pub use setpoint::{Setpoint, SetpointGenerator};
pub use state::{AxisState, OtgTarget};
pub use varying::jerk::{
    EXECUTION_POINTS, VaryingJerkLimits, VaryingJerkTrajectory, WorstCaseExecution,
    worst_case_execution,
};
pub use varying::phase_plane::{VaryingLimits, rest_to_rest_duration, worst_case_duration};
#[cfg(feature = "alloc")]
pub use varying::sampled::{EXTRA_SAMPLES, VaryingSampledTrajectory};
pub use varying::trajectory::VaryingTrajectory;

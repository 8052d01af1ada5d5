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
//! - [`OnlineGenerator`]: a control-loop block in the manner of Ruckig's `update`.
//!
//! Any start state within the limits works, and any target position with a target speed.

mod axis;
mod continuous;
#[cfg(feature = "alloc")]
mod follow;
mod kinematics;
mod online;
#[cfg(feature = "alloc")]
mod sampled;
mod step;
mod varying;
mod varying_jerk;
#[cfg(feature = "alloc")]
mod varying_sampled;
mod varying_trajectory;

pub use axis::{AxisState, OtgAxis, OtgError, OtgLimits, OtgTarget};
pub use continuous::ContinuousTrajectory;
#[cfg(feature = "alloc")]
pub use follow::{FollowReport, follow_deadbeat, limit_violation};
pub use online::{OnlineGenerator, Setpoint};
#[cfg(feature = "alloc")]
pub use sampled::{Sample, SampledTrajectory};
pub use step::{step_backward, step_forward};
pub use varying::{VaryingLimits, rest_to_rest_duration, worst_case_duration};
pub use varying_jerk::{
    EXECUTION_POINTS, VaryingJerkLimits, VaryingJerkTrajectory, WorstCaseExecution,
    worst_case_execution,
};
#[cfg(feature = "alloc")]
pub use varying_sampled::{EXTRA_SAMPLES, VaryingSampledTrajectory};
pub use varying_trajectory::VaryingTrajectory;

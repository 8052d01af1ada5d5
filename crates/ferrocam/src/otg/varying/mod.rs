//! Position-dependent dynamics J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ: the phase-plane planner
//! without a torque-rate limit, the jerk-limited planner, their trajectories, and both on
//! the sample grid.

pub(crate) mod jerk;
mod motion;
pub(crate) mod phase_plane;
#[cfg(feature = "alloc")]
pub(crate) mod sampled;
pub(crate) mod trajectory;

//! Constant dynamics: the axis τ̇ = u, ω̇ = (G τ − T_l)/J with constant J and T_l, a triple
//! integrator in kinematic variables. The continuous planner solves its switching instants
//! in closed form; the sampled one builds whole samples on the zero-order-hold dynamics.

pub(crate) mod axis;
pub(crate) mod continuous;
#[cfg(feature = "alloc")]
pub(crate) mod follow;
pub(crate) mod kinematics;
#[cfg(feature = "alloc")]
pub(crate) mod sampled;
pub(crate) mod step;

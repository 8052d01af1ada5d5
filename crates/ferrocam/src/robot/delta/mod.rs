//! The delta robot: a parallel robot whose travelling plate hangs from three identical
//! arms driven by servo axes, of the ABB IRB 340 type — geometry, kinematics and
//! rigid-body dynamics for torque feedforward and time-optimal planning.
//!
//! - [`DeltaParameters`] (SI) and the built-in reference robot
//!   [`DeltaParameters::reference`] / [`DeltaRobot::reference`];
//! - [`DeltaRobot::inverse_kinematics`] (elbows out), [`DeltaRobot::forward_kinematics`]
//!   (closed form, plate below), [`DeltaRobot::jacobian`], the workspace check
//!   [`DeltaRobot::check_workspace`] with the [`Conditioning`] against the parallel and
//!   the serial singularities;
//! - [`DeltaRobot::inverse_dynamics`]: torques on the upper arms and at the motors for a
//!   plate motion, with gravity and payload;
//! - [`DeltaRobot::path_coefficients`]: along a Cartesian path p(s) the motor torques
//!   a(s) s̈ + b(s) ṡ² + c(s) and joint speeds d(s) ṡ, what a time-optimal path
//!   planner constrains.
//!
//! Everything per sample is allocation-free and `no_std`.
//!
//! Frame and angles are those of [`DeltaRobot`]: y up, arm i in the plane through
//! u_i = (cos α_i, 0, sin α_i), α_i = 0°, 120°, 240°, θ_i = 0 with the axis–elbow line
//! horizontal outward, positive with the elbow moving down; torques are positive in the
//! sense of θ_i, so Σ τ_i θ̇_i is the power the drives put in.
//!
//! ## Corrections to the source
//!
//! The model follows A. Bäckström, "Time-Optimal Control by Iterating Forward and
//! Backward in Time", MSc thesis, Department of Automatic Control, Lund University, 2014
//! (ISRN LUTFD2/TFRT--5944--SE), §2.1–2.3, which derives it but never tests it. Checked
//! against the closure of the arms and the power balance Σ τ_i θ̇_i = dE/dt:
//!
//! - eq. (2.3): the numerator's sign is reversed; the cosine theorem gives
//!   cos φ2 = (r1² + l1² − l2²)/(2 r1 l1). As printed, (2.4) yields φ1 + φ2 − π instead
//!   of φ1 − φ2, which closes the arm only where φ2 happens to be 90°: on the reference
//!   robot's workspace the lower arm misses its length by more than 1 cm at 97.5 % of the
//!   points, by up to 0.68 m. Eq. (2.2)'s arccosine gives φ1 only below the axis; a
//!   four-quadrant arctangent is used.
//! - eq. (2.5): the angular accelerations of the lower arm are printed as
//!   θ̈_x = 2 a_top,z / r2 and θ̈_z = −2 a_top,x / r2, which holds only if the centre
//!   of mass does not accelerate across the arm; from the two end accelerations above them
//!   they are θ̈_x = (a_top,z − a_bottom,z)/r2 and θ̈_z = −(a_top,x − a_bottom,x)/r2. As
//!   printed, the Newton–Euler torques miss the power balance by 3.3 % of the peak power
//!   on a 0.15 m, 2.5 Hz circle; corrected, they agree with this model to 6·10⁻¹⁶.
//! - eq. (2.17): τ enters with the sign opposite to θ̈_z (I θ̈_z = … − τ), so the printed
//!   τ is the torque the arm exerts on the drive; and only the elbow force's component
//!   across the arm has the lever r1, which for β ≠ 0 needs the frame of the axis–elbow
//!   line, not of the upper arm.
//!
//! Eq. (2.6), (2.7) and (2.11)–(2.16) hold as printed. The middle rotational axis
//! (eq. 2.8–2.10, a telescopic shaft to the plate) is not modelled.

#[cfg(feature = "alloc")]
mod cycle;
mod dynamics;
mod error;
mod kinematics;
mod params;
#[cfg(feature = "alloc")]
mod path;
#[cfg(feature = "alloc")]
mod plan;
#[cfg(test)]
mod tests;

#[cfg(feature = "alloc")]
pub use cycle::{
    Cycle, Gate, MAX_PAYLOAD_POINTS, PayloadPoint, cycle_times, max_payload, plan_cycle,
};
pub use dynamics::{JointDynamics, PathCoefficients, PathPoint, PlateMotion};
pub use error::{DeltaError, Reach, Singularity, Triple};
pub use kinematics::{ARM_DIRECTIONS, Conditioning, DeltaRobot, Jacobian, MIN_CONDITIONING};
pub use params::{DeltaParameters, GRAVITY};
#[cfg(feature = "alloc")]
pub use path::{BlendedPath, JointLinePath, LinePath, MAX_WAYPOINTS, PlatePath};
#[cfg(feature = "alloc")]
pub use plan::{
    DEFAULT_MIN_CONDITIONING, DeltaMove, EXECUTION_POINTS, MAX_MOVE_SAMPLES, MotorConstraints,
    MoveOptions, MoveSample, PATH_CHECKS, PlanError, WORST_CASE_POINTS, WorstCaseMove, check_path,
    plan_move, worst_case_move,
};

//! Rigid-body inverse dynamics and the path coefficients a time-optimal planner needs.
//!
//! The model, by the principle of virtual power (equivalent to the Newton–Euler
//! formulation of Bäckström (2014), eq. (2.5)–(2.17), with that formulation's corrections
//! listed in [`super`]):
//!
//! - upper arm i: inertia I_u about its axis (arm, gearbox and rotor reflected), weight
//!   m_u g at l_u along the axis–elbow line;
//! - lower arm i: a rod of mass m_l from E_i to P_i, centre of mass at the middle,
//!   inertia I_l about it perpendicular to the rod and none about the rod's axis. With
//!   v = P − E its rotation contributes the kinetic energy ½ (I_l/r2²) |v̇|², so its
//!   virtual power is m_l (a_c − g)·δv_c + (I_l/r2²) v̈·δv̇;
//! - plate and payload: mass M, translation only.
//!
//! With δṗ = A⁻¹ B δθ̇ the plate's and the rods' plate-end terms reach the joints through
//! the solution λ of Σ λ_i v_i = Q (the force the plate side needs), so that
//! τ_i = I_u θ̈_i − m_u g l_u cos q_i + F_E,i · dE_i/dθ_i + λ_i b_i.

use super::error::DeltaError;
use super::kinematics::{DeltaRobot, Pose, check_finite3};
use super::params::{DeltaParameters, GRAVITY};
use crate::numerics::vec3::{Vec3, add, dot, scale, sub};

/// The motion of the plate centre at one instant (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateMotion {
    /// Position p \[m\].
    pub position: Vec3,
    /// Velocity ṗ \[m/s\].
    pub velocity: Vec3,
    /// Acceleration p̈ \[m/s²\].
    pub acceleration: Vec3,
}

/// The joints' motion and torques for one [`PlateMotion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDynamics {
    /// Joint angles θ_i \[rad\].
    pub theta: Vec3,
    /// Joint speeds θ̇_i \[rad/s\] (motor speed G θ̇_i).
    pub omega: Vec3,
    /// Joint accelerations θ̈_i \[rad/s²\].
    pub alpha: Vec3,
    /// Torque on each upper arm τ_i, arm side \[N·m\], positive in the sense of θ_i.
    pub torque: Vec3,
    /// Motor torque τ_i / G \[N·m\].
    pub motor_torque: Vec3,
}

/// A point of a Cartesian path p(s) with its derivatives by the path parameter s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// p(s) \[m\].
    pub position: Vec3,
    /// p'(s) = dp/ds \[m per unit of s\].
    pub dp_ds: Vec3,
    /// p''(s) = d²p/ds² \[m per unit of s²\].
    pub d2p_ds2: Vec3,
}

/// The dynamics along a path at one s, per arm i:
/// motor torque τ_m,i = a_i s̈ + b_i ṡ² + c_i and joint speed θ̇_i = d_i ṡ.
///
/// Exact for any ṡ, s̈ at this s: at a fixed pose the inverse dynamics is linear in the
/// plate acceleration p̈ = p' s̈ + p'' ṡ² and quadratic in the velocity ṗ = p' ṡ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathCoefficients {
    /// Joint angles θ_i at s \[rad\].
    pub theta: Vec3,
    /// a_i: motor torque per unit s̈ \[N·m per unit of s/s²\].
    pub a: Vec3,
    /// b_i: motor torque per unit ṡ² \[N·m per unit of (s/s)²\] (centripetal, Coriolis
    /// and the path's curvature).
    pub b: Vec3,
    /// c_i: motor torque at rest, gravity with the payload \[N·m\].
    pub c: Vec3,
    /// d_i: joint speed per unit ṡ, arm side \[rad per unit of s\]; the motor turns
    /// G d_i ṡ.
    pub d: Vec3,
    /// The gear ratio G, for [`Self::motor_speed`].
    pub gear: f64,
}

impl PathCoefficients {
    /// Motor torques τ_m,i = a_i s̈ + b_i ṡ² + c_i \[N·m\] for path speed `s_dot` and
    /// acceleration `s_ddot`.
    #[must_use]
    pub fn motor_torque(&self, s_dot: f64, s_ddot: f64) -> Vec3 {
        core::array::from_fn(|i| self.a[i] * s_ddot + self.b[i] * s_dot * s_dot + self.c[i])
    }

    /// Joint speeds θ̇_i = d_i ṡ \[rad/s\], arm side.
    #[must_use]
    pub fn joint_speed(&self, s_dot: f64) -> Vec3 {
        scale(s_dot, self.d)
    }

    /// Motor speeds G d_i ṡ \[rad/s\].
    #[must_use]
    pub fn motor_speed(&self, s_dot: f64) -> Vec3 {
        scale(self.gear * s_dot, self.d)
    }
}

/// The coefficients of [`PathCoefficients`] without the joint angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PathTerms {
    /// a_i \[N·m per unit of s/s²\].
    pub a: Vec3,
    /// b_i \[N·m per unit of (s/s)²\].
    pub b: Vec3,
    /// c_i \[N·m\].
    pub c: Vec3,
    /// d_i, arm side \[rad per unit of s\].
    pub d: Vec3,
}

/// The speed θ̇_i \[rad/s\] of joint `i` at `pose` for the plate velocity `velocity`
/// \[m/s\]: v_i · ṗ / b_i, from the closure of arm i.
fn joint_speed(pose: &Pose, i: usize, velocity: Vec3) -> f64 {
    dot(pose.link[i], velocity) / pose.lever[i]
}

/// `Ok` if every component of `values` is finite, else [`DeltaError::Overflow`] at `pose`.
fn finite<const N: usize>(pose: &Pose, values: [Vec3; N]) -> Result<(), DeltaError> {
    if crate::error::all_finite(values.into_iter().flatten()) {
        Ok(())
    } else {
        Err(DeltaError::Overflow {
            position: pose.position,
        })
    }
}

/// Joint speeds, accelerations and arm-side torques of one evaluation.
struct Evaluation {
    omega: Vec3,
    alpha: Vec3,
    torque: Vec3,
    /// Q, what the plate side needs: Σ_i λ_i v_i = Q.
    plate_side: Vec3,
}

impl DeltaRobot {
    /// Rigid-body inverse dynamics: joint motion and torques for the plate `motion`, with
    /// gravity and the payload.
    ///
    /// # Errors
    /// A value not finite (named `x`…`z`, `vx`…`vz`, `ax`…`az`), a position out of reach
    /// ([`DeltaError::Unreachable`]) or closer than
    /// [`super::MIN_CONDITIONING`] to a singularity ([`DeltaError::Singular`]), or
    /// results too large to be finite ([`DeltaError::Overflow`]).
    pub fn inverse_dynamics(&self, motion: &PlateMotion) -> Result<JointDynamics, DeltaError> {
        let velocity = check_finite3(["vx", "vy", "vz"], motion.velocity)?;
        let acceleration = check_finite3(["ax", "ay", "az"], motion.acceleration)?;
        let pose = self.pose(motion.position)?;
        self.regular(&pose)?;
        let e = self.evaluate(&pose, Some(velocity), acceleration, GRAVITY);
        let dynamics = JointDynamics {
            theta: self.joint_angles(&pose),
            omega: e.omega,
            alpha: e.alpha,
            torque: e.torque,
            motor_torque: scale(1.0 / self.parameters().gear, e.torque),
        };
        let values = [dynamics.omega, dynamics.alpha, dynamics.motor_torque];
        finite(&pose, values).map(|()| dynamics)
    }

    /// The path coefficients at one point of a Cartesian path: motor torques
    /// τ_m,i = a_i s̈ + b_i ṡ² + c_i and joint speeds θ̇_i = d_i ṡ (see
    /// [`PathCoefficients`]). One pose and three evaluations of the dynamics; no
    /// allocation.
    ///
    /// ```
    /// use ferrocam::robot::delta::{DeltaRobot, PathPoint, PlateMotion};
    /// let robot = DeltaRobot::reference();
    /// // A straight line along x through (0, -0.8, 0), s in metres.
    /// let point = PathPoint { position: [0.0, -0.8, 0.0], dp_ds: [1.0, 0.0, 0.0], d2p_ds2: [0.0; 3] };
    /// let k = robot.path_coefficients(&point)?;
    /// let (s_dot, s_ddot) = (2.0, 30.0);
    /// let full = robot.inverse_dynamics(&PlateMotion {
    ///     position: point.position,
    ///     velocity: [s_dot, 0.0, 0.0],
    ///     acceleration: [s_ddot, 0.0, 0.0],
    /// })?;
    /// for (m, f) in k.motor_torque(s_dot, s_ddot).iter().zip(full.motor_torque) {
    ///     assert!((m - f).abs() < 1e-12);
    /// }
    /// # Ok::<(), ferrocam::robot::delta::DeltaError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Self::inverse_dynamics`], the derivatives named `dx_ds`… and `d2x_ds2`….
    pub fn path_coefficients(&self, point: &PathPoint) -> Result<PathCoefficients, DeltaError> {
        self.path_terms_with(point, |pose, terms| PathCoefficients {
            theta: self.joint_angles(pose),
            a: terms.a,
            b: terms.b,
            c: terms.c,
            d: terms.d,
            gear: self.parameters().gear,
        })
    }

    /// The coefficients a, b, c, d of [`Self::path_coefficients`] (without the joint
    /// angles). Used by the path planner, which needs `alloc`.
    #[cfg(feature = "alloc")]
    pub(crate) fn path_terms(&self, point: &PathPoint) -> Result<PathTerms, DeltaError> {
        self.path_terms_with(point, |_, terms| terms)
    }

    /// `f` of the pose at `point` and the coefficients there.
    fn path_terms_with<R>(
        &self,
        point: &PathPoint,
        f: impl FnOnce(&Pose, PathTerms) -> R,
    ) -> Result<R, DeltaError> {
        self.path_pose(point, |pose, first, second| {
            let gear = self.parameters().gear;
            let motor = |torque: Vec3| scale(1.0 / gear, torque);
            let [per_acceleration, per_speed_squared] =
                self.evaluate_all(pose, [(None, first, 0.0), (Some(first), second, 0.0)]);
            let terms = PathTerms {
                a: motor(per_acceleration.torque),
                b: motor(per_speed_squared.torque),
                c: self.holding_torques(pose),
                d: per_speed_squared.omega,
            };
            finite(pose, [terms.a, terms.b, terms.c, terms.d]).map(|()| f(pose, terms))
        })
    }

    /// d of [`Self::path_coefficients`] alone, the arm-side joint speeds per unit ṡ (the
    /// same figures, without the dynamics): what the planner needs along a speed limit.
    ///
    /// # Errors
    /// As [`Self::path_coefficients`].
    #[cfg(feature = "alloc")]
    pub(crate) fn path_speeds(&self, point: &PathPoint) -> Result<Vec3, DeltaError> {
        self.path_pose(point, |pose, first, _| {
            let d = core::array::from_fn(|i| joint_speed(pose, i, first));
            finite(pose, [d]).map(|()| d)
        })
    }

    /// `f` of the regular pose at `point` and its checked derivatives p', p''.
    fn path_pose<R>(
        &self,
        point: &PathPoint,
        f: impl FnOnce(&Pose, Vec3, Vec3) -> Result<R, DeltaError>,
    ) -> Result<R, DeltaError> {
        let first = check_finite3(["dx_ds", "dy_ds", "dz_ds"], point.dp_ds)?;
        let second = check_finite3(["d2x_ds2", "d2y_ds2", "d2z_ds2"], point.d2p_ds2)?;
        // Borrowed where `pose` put it (a pose is 49 numbers: moving it out costs a copy
        // per evaluation of the path).
        let posed = self.pose(point.position);
        let pose = match &posed {
            Ok(pose) => pose,
            Err(e) => return Err(e.clone()),
        };
        self.regular(pose)?;
        f(pose, first, second)
    }

    /// The motor torques that hold the plate and payload at rest at `pose` \[N·m\] (c of
    /// [`PathCoefficients`]): [`Self::evaluate`] without velocity and acceleration, where
    /// only the weights act — each rod's half weight at its elbow and, with the plate's and
    /// the payload's, in the vertical need Q of the plate side (the same figures without the
    /// terms that vanish).
    pub(crate) fn holding_torques(&self, pose: &Pose) -> Vec3 {
        let DeltaParameters {
            upper_mass,
            upper_com,
            lower_mass,
            plate_mass,
            payload_mass,
            gear,
            ..
        } = *self.parameters();
        let half_rod = 0.5 * lower_mass * GRAVITY;
        let mut plate_side = (plate_mass + payload_mass) * GRAVITY;
        let mut torque = [0.0; 3];
        for (t, (cos_q, tangent)) in torque.iter_mut().zip(pose.cos_q.iter().zip(&pose.tangent)) {
            plate_side += half_rod;
            *t = -(upper_mass * GRAVITY * upper_com * cos_q) + half_rod * tangent[1];
        }
        for ((t, cofactor), lever) in torque.iter_mut().zip(&pose.cofactor).zip(pose.lever) {
            *t += plate_side * cofactor[1] / pose.det * lever;
        }
        scale(1.0 / gear, torque)
    }

    /// The dynamics at `pose` for plate velocity and acceleration, with gravity `gravity`
    /// along −y (0 for the velocity and acceleration parts of the path coefficients).
    /// `None` for the velocity is the plate at rest, its velocity terms left out (the
    /// same figures as a zero velocity, without the work).
    fn evaluate(
        &self,
        pose: &Pose,
        velocity: Option<Vec3>,
        acceleration: Vec3,
        gravity: f64,
    ) -> Evaluation {
        let [e] = self.evaluate_all(pose, [(velocity, acceleration, gravity)]);
        e
    }

    /// [`Self::evaluate`] of `M` plate motions (velocity, acceleration, gravity) at one
    /// pose, in one pass over the arms (inlined: its results are then not copied out).
    #[inline(always)]
    fn evaluate_all<const M: usize>(
        &self,
        pose: &Pose,
        motions: [(Option<Vec3>, Vec3, f64); M],
    ) -> [Evaluation; M] {
        let DeltaParameters {
            r2,
            upper_inertia,
            upper_mass,
            upper_com,
            lower_mass,
            lower_inertia,
            plate_mass,
            payload_mass,
            ..
        } = *self.parameters();
        let rod = lower_inertia / (r2 * r2);
        let mut out = motions.map(|(_, acceleration, gravity)| Evaluation {
            omega: [0.0; 3],
            alpha: [0.0; 3],
            torque: [0.0; 3],
            plate_side: scale(
                plate_mass + payload_mass,
                sub(acceleration, [0.0, -gravity, 0.0]),
            ),
        });
        for i in 0..3 {
            let (v, b, tangent, crank) =
                (pose.link[i], pose.lever[i], pose.tangent[i], pose.crank[i]);
            for (e, &(velocity, acceleration, gravity)) in out.iter_mut().zip(&motions) {
                let g = [0.0, -gravity, 0.0];
                // d²E/dθ² = −(E − O).
                let (w, a, elbow_acceleration) = match velocity {
                    Some(velocity) => {
                        let w = joint_speed(pose, i, velocity);
                        let link_rate = sub(velocity, scale(w, tangent));
                        let a = (dot(v, acceleration)
                            + w * w * dot(v, crank)
                            + dot(link_rate, link_rate))
                            / b;
                        (w, a, sub(scale(a, tangent), scale(w * w, crank)))
                    }
                    None => {
                        let a = dot(v, acceleration) / b;
                        (0.0, a, scale(a, tangent))
                    }
                };
                let link_acceleration = sub(acceleration, elbow_acceleration);
                let centre = scale(0.5, add(elbow_acceleration, acceleration));
                let translation = scale(0.5 * lower_mass, sub(centre, g));
                let rotation = scale(rod, link_acceleration);
                e.plate_side = add(e.plate_side, add(translation, rotation));
                let elbow_side = sub(translation, rotation);
                e.omega[i] = w;
                e.alpha[i] = a;
                e.torque[i] = upper_inertia * a - upper_mass * gravity * upper_com * pose.cos_q[i]
                    + dot(elbow_side, tangent);
            }
        }
        for e in &mut out {
            for ((t, cofactor), lever) in e.torque.iter_mut().zip(&pose.cofactor).zip(pose.lever) {
                *t += dot(e.plate_side, *cofactor) / pose.det * lever;
            }
        }
        out
    }
}

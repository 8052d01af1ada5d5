//! Time-optimal moves of the plate along a path under every motor's peak torque, speed
//! and (optionally) torque rate, with the real dynamics along the path
//! ([`crate::otg::path`]); the same move planned with constant worst-case limits; and the
//! check of a path against the workspace and the holding torques before planning.

use alloc::vec::Vec;

use super::dynamics::{PathCoefficients, PathPoint};
use super::error::{DeltaError, Triple};
use super::kinematics::DeltaRobot;
use super::path::PlatePath;
use crate::error::{InvalidValue, Readable};
use crate::load::ConstantLoad;
use crate::numerics::vec3::{Vec3, add, scale};
use crate::otg::path::{
    PathDynamics, PathError, PathLimit, PathRow, PathTrajectory, Stretch, plan_path,
    plan_path_rate_limited,
};
use crate::otg::{AxisState, Bounds, Input, Limits, Mode, OtgError, OtgTarget};

/// Points at which a path is checked before planning (workspace, holding torques); the
/// planner checks the holding torques and the reach again at every point it evaluates.
pub const PATH_CHECKS: usize = 64;

/// The conditioning a path must keep by default (see [`super::Conditioning`]).
pub const DEFAULT_MIN_CONDITIONING: f64 = 1e-3;

/// Why a move cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A value broke its rule (a path point, the blend, the conditioning).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// An end point is out of reach or outside the workspace.
    #[error("the {which} point: {error}")]
    EndPoint {
        /// `start` or `end`.
        which: &'static str,
        /// Why.
        error: DeltaError,
    },
    /// The path leaves the workspace or passes a singularity.
    #[error("the path leaves the workspace at s = {} m of {} m: {error}", Readable(*s), Readable(*length))]
    OffWorkspace {
        /// Path parameter where it first does (of the checked points).
        s: f64,
        /// Path length.
        length: f64,
        /// Why there.
        error: DeltaError,
    },
    /// The motors cannot hold the plate and payload against gravity at a point of the path.
    #[error(
        "motor {arm} cannot hold the plate and payload at s = {} m of {} m, plate at (x, y, z) = {} m: it needs {} N·m at rest, its peak torque is {} N·m",
        Readable(*s), Readable(*length), Triple(*position), Readable(*torque), Readable(*limit)
    )]
    NotHoldable {
        /// Path parameter.
        s: f64,
        /// Path length.
        length: f64,
        /// Plate position \[m\].
        position: Vec3,
        /// The motor, 1 to 3.
        arm: usize,
        /// Holding torque, motor side [N·m].
        torque: f64,
        /// The peak torque [N·m].
        limit: f64,
    },
    /// The path parameterisation failed.
    #[error(transparent)]
    Path(#[from] PathError<DeltaError>),
    /// The constant-limit plan failed.
    #[error(transparent)]
    Otg(#[from] OtgError),
}

/// The dynamics of the robot along a plate path, as the three motor constraints
/// |τ_m,i| ≤ peak torque, |G θ̇_i| ≤ motor speed, |τ̇_m,i| ≤ torque rate (the last only with
/// `torque_rate`).
#[derive(Debug, Clone, Copy)]
pub struct MotorConstraints<'a, P: PlatePath> {
    robot: &'a DeltaRobot,
    path: &'a P,
    torque_rate: bool,
}

impl<'a, P: PlatePath> MotorConstraints<'a, P> {
    /// The constraints of `robot`'s motors along `path`.
    #[must_use]
    pub fn new(robot: &'a DeltaRobot, path: &'a P, torque_rate: bool) -> Self {
        Self {
            robot,
            path,
            torque_rate,
        }
    }

    /// The path coefficients at `s`.
    ///
    /// # Errors
    /// As [`DeltaRobot::path_coefficients`].
    pub fn coefficients(&self, s: f64) -> Result<(PathPoint, PathCoefficients), DeltaError> {
        let point = self.path.point(s)?;
        Ok((point, self.robot.path_coefficients(&point)?))
    }
}

impl<P: PlatePath> PathDynamics<3> for MotorConstraints<'_, P> {
    type Error = DeltaError;
    fn length(&self) -> f64 {
        self.path.length()
    }
    fn limits(&self) -> [PathLimit; 3] {
        let p = self.robot.parameters();
        [PathLimit {
            torque: Bounds::symmetric(p.motor_peak_torque),
            speed: Bounds::symmetric(p.motor_max_speed),
            torque_rate: self
                .torque_rate
                .then_some(Bounds::symmetric(p.motor_torque_rate)),
        }; 3]
    }
    fn rows(&self, s: f64) -> Result<[PathRow; 3], DeltaError> {
        let k = self.robot.path_terms(&self.path.point(s)?)?;
        let gear = self.robot.parameters().gear;
        Ok(core::array::from_fn(|i| PathRow {
            a: k.a[i],
            b: k.b[i],
            c: k.c[i],
            d: gear * k.d[i],
        }))
    }
    fn speeds(&self, s: f64) -> Result<[f64; 3], DeltaError> {
        let d = self.robot.path_speeds(&self.path.point(s)?)?;
        let gear = self.robot.parameters().gear;
        Ok(d.map(|d| gear * d))
    }
}

/// Checks `path` at [`PATH_CHECKS`] + 1 evenly spaced points: the end points reachable
/// and in the workspace, every point at least `min_conditioning` from the singularities,
/// and the holding torques within the motors' peak torque.
///
/// # Errors
/// [`PlanError::EndPoint`], [`PlanError::OffWorkspace`] or [`PlanError::NotHoldable`]
/// naming the first point (s and position) and why.
pub fn check_path<P: PlatePath>(
    robot: &DeltaRobot,
    path: &P,
    min_conditioning: f64,
) -> Result<(), PlanError> {
    check_path_at(robot, path, min_conditioning, PATH_CHECKS)
}

/// [`check_path`] at `points` + 1 points.
pub(super) fn check_path_at<P: PlatePath>(
    robot: &DeltaRobot,
    path: &P,
    min_conditioning: f64,
    points: usize,
) -> Result<(), PlanError> {
    crate::error::check_positive("min_conditioning", "> 0", min_conditioning)?;
    let length = crate::error::check_positive("path length", "> 0", path.length())?;
    let limit = robot.parameters().motor_peak_torque;
    for (which, s) in [("start", 0.0), ("end", length)] {
        let point = path
            .point(s)
            .map_err(|error| PlanError::EndPoint { which, error })?;
        robot
            .check_workspace(point.position, min_conditioning)
            .map_err(|error| PlanError::EndPoint { which, error })?;
    }
    for i in 0..=points {
        let s = length * i as f64 / points as f64;
        let off = |error| PlanError::OffWorkspace { s, length, error };
        let point = path.point(s).map_err(off)?;
        let pose = robot.pose(point.position).map_err(off)?;
        robot.check_pose(&pose, min_conditioning).map_err(off)?;
        robot.regular(&pose).map_err(off)?;
        for (arm, torque) in robot.holding_torques(&pose).into_iter().enumerate() {
            if torque.is_nan() || torque.abs() >= limit {
                return Err(PlanError::NotHoldable {
                    s,
                    length,
                    position: point.position,
                    arm: arm + 1,
                    torque,
                    limit,
                });
            }
        }
    }
    Ok(())
}

/// How to plan a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveOptions {
    /// Limit the motor torque rate too (a jerk-limited move).
    pub torque_rate: bool,
    /// The conditioning the path must keep ([`check_path`]).
    pub min_conditioning: f64,
}

impl Default for MoveOptions {
    fn default() -> Self {
        Self {
            torque_rate: false,
            min_conditioning: DEFAULT_MIN_CONDITIONING,
        }
    }
}

/// The state of a move at one instant: the path parameter, the plate and the motors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveSample {
    /// Time \[s\].
    pub time: f64,
    /// Path parameter s and its rates ṡ, s̈.
    pub s: f64,
    /// ṡ.
    pub s_dot: f64,
    /// s̈.
    pub s_ddot: f64,
    /// Plate position \[m\].
    pub position: Vec3,
    /// Plate velocity \[m/s\].
    pub velocity: Vec3,
    /// Plate acceleration \[m/s²\].
    pub acceleration: Vec3,
    /// Joint angles \[rad\].
    pub theta: Vec3,
    /// Motor speeds G θ̇_i \[rad/s\].
    pub motor_speed: Vec3,
    /// Motor torques (the feedforward) \[N·m\].
    pub motor_torque: Vec3,
}

/// The most samples [`DeltaMove::samples`] returns: each is a pose, Jacobian and inverse
/// dynamics of the robot, and a CSV row of 20 numbers (a move of 0.1 s at 1 µs, of 10 s at
/// 0.1 ms).
pub const MAX_MOVE_SAMPLES: usize = 100_000;

/// A planned move of the plate.
#[derive(Debug, Clone)]
pub struct DeltaMove<P: PlatePath> {
    robot: DeltaRobot,
    path: P,
    trajectory: PathTrajectory,
}

impl<P: PlatePath> DeltaMove<P> {
    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }

    /// The parameterisation s(t).
    #[must_use]
    pub fn trajectory(&self) -> &PathTrajectory {
        &self.trajectory
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The robot.
    #[must_use]
    pub fn robot(&self) -> &DeltaRobot {
        &self.robot
    }

    /// What governs where ([`PathTrajectory::stretches`]: the constraint index is the motor,
    /// 0-based).
    #[must_use]
    pub fn stretches(&self) -> Vec<Stretch> {
        self.trajectory.stretches()
    }

    /// The state at time `t` \[s\].
    ///
    /// # Errors
    /// As the dynamics (not met while planning).
    pub fn at(&self, t: f64) -> Result<MoveSample, DeltaError> {
        let c = MotorConstraints::new(&self.robot, &self.path, false);
        let p = self.trajectory.at_on(&c, t).map_err(|e| match e {
            PathError::Dynamics { error, .. } => error,
            other => DeltaError::Invalid(InvalidValue::new(
                "trajectory query",
                "a state the dynamics accept",
                match other {
                    PathError::NotHoldable { s, .. } | PathError::NotFinite { s, .. } => s,
                    _ => f64::NAN,
                },
            )),
        })?;
        let (point, k) = c.coefficients(p.s)?;
        Ok(MoveSample {
            time: p.time,
            s: p.s,
            s_dot: p.s_dot,
            s_ddot: p.s_ddot,
            position: point.position,
            velocity: scale(p.s_dot, point.dp_ds),
            acceleration: add(
                scale(p.s_ddot, point.dp_ds),
                scale(p.s_dot * p.s_dot, point.d2p_ds2),
            ),
            theta: k.theta,
            motor_speed: k.motor_speed(p.s_dot),
            motor_torque: k.motor_torque(p.s_dot, p.s_ddot),
        })
    }

    /// The move on the grid t = 0, h, 2h, … and its end.
    ///
    /// # Errors
    /// [`InvalidValue`] if h is not > 0 or the samples would exceed [`MAX_MOVE_SAMPLES`];
    /// as [`Self::at`].
    pub fn samples(&self, sample_time: f64) -> Result<Vec<MoveSample>, PlanError> {
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        let d = self.duration();
        let n = crate::math::ceil(d / sample_time);
        if n.is_nan() || n >= MAX_MOVE_SAMPLES as f64 {
            return Err(InvalidValue::new(
                "sample_time",
                "large enough for at most 100 000 samples of the move",
                sample_time,
            )
            .into());
        }
        let n = n as usize;
        (0..=n)
            .map(|i| {
                self.at((i as f64 * sample_time).min(d))
                    .map_err(|error| PlanError::OffWorkspace {
                        s: f64::NAN,
                        length: self.path.length(),
                        error,
                    })
            })
            .collect()
    }
}

/// The time-optimal rest-to-rest move of `robot`'s plate along `path` under its motors'
/// peak torque and speed, and with `options.torque_rate` their torque rate too
/// ([`plan_path`] / [`plan_path_rate_limited`] on [`MotorConstraints`]), after
/// [`check_path`].
///
/// # Errors
/// [`PlanError`]: the path check, or the parameterisation.
pub fn plan_move<P: PlatePath + Clone>(
    robot: &DeltaRobot,
    path: &P,
    options: &MoveOptions,
) -> Result<DeltaMove<P>, PlanError> {
    check_path(robot, path, options.min_conditioning)?;
    let constraints = MotorConstraints::new(robot, path, options.torque_rate);
    let trajectory = if options.torque_rate {
        plan_path_rate_limited(&constraints)?
    } else {
        plan_path(&constraints)?
    };
    Ok(DeltaMove {
        robot: *robot,
        path: path.clone(),
        trajectory,
    })
}

/// The move planned as a planner with constant limits must plan it, and what it needs on
/// the true dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstCaseMove {
    /// Duration \[s\].
    pub duration: f64,
    /// The constant limits used: path speed, acceleration, deceleration (magnitudes) and
    /// jerk (with a torque-rate limit).
    pub speed: f64,
    /// Path acceleration limit.
    pub acceleration: f64,
    /// Path deceleration limit (magnitude).
    pub deceleration: f64,
    /// Path jerk limit (`None` without torque-rate limit).
    pub jerk: Option<f64>,
    /// Largest motor torque the true dynamics need along the plan over the peak torque
    /// (> 1: the plan breaks the limit).
    pub torque_ratio: f64,
    /// Largest motor speed over its limit.
    pub speed_ratio: f64,
    /// Largest motor torque rate (difference quotient over the execution points) over its
    /// limit.
    pub torque_rate_ratio: f64,
}

/// Points at which [`worst_case_move`] takes the worst case of the limits.
pub const WORST_CASE_POINTS: usize = 1024;

/// Points at which [`worst_case_move`] executes its plan on the true dynamics.
pub const EXECUTION_POINTS: usize = 4000;

/// The move along `path` with constant limits on the path speed, acceleration and jerk
/// (what a kinematic planner needs): the least motor speed
/// limit over G |d_i| gives the speed, the least (peak torque ∓ holding torque)/|a_i| on
/// each side the acceleration and deceleration (the ṡ² terms b_i left out: constant limits
/// cannot express them), the least torque rate over the largest |a_i| the jerk, each over
/// [`WORST_CASE_POINTS`] + 1 points. Planned by
/// [`crate::otg::plan`] on a unit-inertia axis, then executed on the true dynamics at
/// [`EXECUTION_POINTS`] + 1 instants.
///
/// # Errors
/// As [`check_path`]; [`PlanError::Otg`] if the worst case leaves no acceleration.
pub fn worst_case_move<P: PlatePath>(
    robot: &DeltaRobot,
    path: &P,
    options: &MoveOptions,
) -> Result<WorstCaseMove, PlanError> {
    check_path(robot, path, options.min_conditioning)?;
    let constraints = MotorConstraints::new(robot, path, options.torque_rate);
    let p = robot.parameters();
    let length = path.length();
    let rows = |s: f64| {
        constraints
            .rows(s)
            .map_err(|error| PlanError::OffWorkspace { s, length, error })
    };
    let (mut speed, mut up, mut down, mut a_max) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY, 0.0_f64);
    for i in 0..=WORST_CASE_POINTS {
        let s = length * i as f64 / WORST_CASE_POINTS as f64;
        for r in rows(s)? {
            if r.d != 0.0 {
                speed = speed.min(p.motor_max_speed / r.d.abs());
            }
            if r.a != 0.0 {
                // s̈ ≥ 0: a s̈ + c within ±peak; s̈ ≤ 0 likewise.
                let (room_up, room_down) = if r.a > 0.0 {
                    (p.motor_peak_torque - r.c, p.motor_peak_torque + r.c)
                } else {
                    (p.motor_peak_torque + r.c, p.motor_peak_torque - r.c)
                };
                up = up.min(room_up / r.a.abs());
                down = down.min(room_down / r.a.abs());
            }
            a_max = a_max.max(r.a.abs());
        }
    }
    let jerk = options.torque_rate.then(|| p.motor_torque_rate / a_max);
    let input = Input {
        load: ConstantLoad::new(1.0)?,
        inertia: 0.0,
        gear: 1.0,
        start: AxisState::default(),
        target: OtgTarget {
            position: length,
            speed: 0.0,
        },
        limits: Limits {
            torque_rate: jerk.map(Bounds::symmetric),
            torque: Bounds {
                min: -down,
                max: up,
            },
            speed: Bounds::symmetric(speed),
        },
        mode: Mode::Continuous,
    };
    let plan = crate::otg::plan(&input)?;
    let duration = plan.duration();
    let dt = duration / EXECUTION_POINTS as f64;
    let (mut torque_ratio, mut speed_ratio, mut rate_ratio) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut prev: Option<Vec3> = None;
    for i in 0..=EXECUTION_POINTS {
        let st = plan.at(i as f64 * dt)?;
        let k = robot
            .path_coefficients(&path.point(st.position).map_err(|error| {
                PlanError::OffWorkspace {
                    s: st.position,
                    length,
                    error,
                }
            })?)
            .map_err(|error| PlanError::OffWorkspace {
                s: st.position,
                length,
                error,
            })?;
        // The unit-inertia axis's torque is the path acceleration.
        let tau = k.motor_torque(st.speed, st.torque);
        for (j, t) in tau.iter().enumerate() {
            torque_ratio = torque_ratio.max(t.abs() / p.motor_peak_torque);
            if let Some(prev) = prev {
                rate_ratio = rate_ratio.max((t - prev[j]).abs() / dt / p.motor_torque_rate);
            }
        }
        for w in k.motor_speed(st.speed) {
            speed_ratio = speed_ratio.max(w.abs() / p.motor_max_speed);
        }
        prev = Some(tau);
    }
    Ok(WorstCaseMove {
        duration,
        speed,
        acceleration: up,
        deceleration: down,
        jerk,
        torque_ratio,
        speed_ratio,
        torque_rate_ratio: rate_ratio,
    })
}

//! Plate paths for planning: a straight line, waypoints joined by lines with blended
//! corners, and the straight line in joint space between two plate positions.
//!
//! Each gives the plate position p(s) and its derivatives p'(s), p''(s) by the path
//! parameter s ([`PathPoint`]), which is what [`DeltaRobot::path_coefficients`] needs.

use alloc::vec::Vec;

use super::dynamics::{PathPoint, PlateMotion};
use super::error::DeltaError;
use super::kinematics::DeltaRobot;
use crate::error::InvalidValue;
use crate::math::sqrt;
use crate::numerics::vec3::{Vec3, add, dot, scale, sub};

/// A plate path s ∈ [0, S].
pub trait PlatePath {
    /// The length S of the path parameter (metres for Cartesian paths).
    fn length(&self) -> f64;
    /// p(s), p'(s), p''(s).
    ///
    /// # Errors
    /// Where the path itself needs the robot's kinematics and they fail (the joint line).
    fn point(&self, s: f64) -> Result<PathPoint, DeltaError>;
}

/// Euclidean length of `v`.
fn norm(v: Vec3) -> f64 {
    sqrt(dot(v, v))
}

/// A straight line of the plate, s its arc length \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePath {
    from: Vec3,
    direction: Vec3,
    length: f64,
}

impl LinePath {
    /// The line from `from` to `to` \[m\].
    ///
    /// # Errors
    /// [`InvalidValue`] if a coordinate is not finite or the points coincide.
    pub fn new(from: Vec3, to: Vec3) -> Result<Self, InvalidValue> {
        for v in from.into_iter().chain(to) {
            crate::error::check_finite("path point coordinate", v)?;
        }
        let d = sub(to, from);
        let length = norm(d);
        if length.is_nan() || length <= 0.0 {
            return Err(InvalidValue::new(
                "move length",
                "> 0 m (the end points differ)",
                length,
            ));
        }
        Ok(Self {
            from,
            direction: scale(1.0 / length, d),
            length,
        })
    }
}

impl PlatePath for LinePath {
    fn length(&self) -> f64 {
        self.length
    }
    fn point(&self, s: f64) -> Result<PathPoint, DeltaError> {
        Ok(PathPoint {
            position: add(self.from, scale(s, self.direction)),
            dp_ds: self.direction,
            d2p_ds2: [0.0; 3],
        })
    }
}

/// One piece of a [`BlendedPath`], from path parameter `start` for `length`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    /// p = origin + (s − start) direction.
    Line { origin: Vec3, direction: Vec3 },
    /// p = Σ c_j u^j with u = (s − start)/length, a quintic.
    Blend { coefficients: [Vec3; 6] },
}

/// Waypoints joined by straight lines whose corners are replaced by quintic blends: at a
/// corner C between the unit directions t₁ and t₂ with blend distance d, the blend runs
/// from C − d t₁ to C + d t₂ as the quintic q(u), u ∈ [0, 1], with q' = 2d t at both ends
/// and q'' = 0 there. With s = s₀ + 2d u on the blend, p, p' and p'' are continuous along
/// the whole path (curvature 0 where a blend meets a line), so the path never needs to
/// stop at a corner and its dynamics (the b(s) terms) have no jumps. s is the arc length on
/// the lines; on a blend |dp/ds| = 1 at its ends and somewhat less inside (0.94 at the
/// middle of a 90° corner).
#[derive(Debug, Clone, PartialEq)]
pub struct BlendedPath {
    starts: Vec<f64>,
    lengths: Vec<f64>,
    pieces: Vec<Piece>,
    length: f64,
}

/// Most waypoints of a [`BlendedPath`].
pub const MAX_WAYPOINTS: usize = 1024;

impl BlendedPath {
    /// Through `waypoints` (at least two, consecutive ones distinct), each inner corner
    /// blended over the distance `blend` \[m\] along both its lines (0: a sharp corner is
    /// refused, a blend is needed). The blends of one line must fit on it: on an end line
    /// d ≤ its length, on an inner line the two blends' distances add up to at most its
    /// length; a straight corner (no turn) needs no blend.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the waypoint, the line or the blend that breaks its rule.
    pub fn new(waypoints: &[Vec3], blend: f64) -> Result<Self, InvalidValue> {
        let n = waypoints.len();
        if !(2..=MAX_WAYPOINTS).contains(&n) {
            return Err(InvalidValue::new(
                "number of waypoints",
                "between 2 and 1024",
                n as f64,
            ));
        }
        for v in waypoints.iter().flatten() {
            crate::error::check_finite("waypoint coordinate", *v)?;
        }
        crate::error::check_positive("blend", "> 0 m", blend)?;
        let mut dirs = Vec::with_capacity(n - 1);
        let mut lens = Vec::with_capacity(n - 1);
        for w in waypoints.windows(2) {
            let d = sub(w[1], w[0]);
            let l = norm(d);
            if l.is_nan() || l <= 0.0 {
                return Err(InvalidValue::new(
                    "line length",
                    "> 0 m (consecutive waypoints differ)",
                    l,
                ));
            }
            dirs.push(scale(1.0 / l, d));
            lens.push(l);
        }
        // The blend distance at each inner corner (0 where the path goes straight on).
        let corner: Vec<f64> = (1..n - 1)
            .map(|i| {
                if dot(dirs[i - 1], dirs[i]) >= 1.0 - 1e-15 {
                    0.0
                } else {
                    blend
                }
            })
            .collect();
        for i in 0..n - 1 {
            let before = if i > 0 { corner[i - 1] } else { 0.0 };
            let after = if i + 1 < n - 1 { corner[i] } else { 0.0 };
            if before + after > lens[i] * (1.0 + 1e-12) {
                return Err(InvalidValue::new(
                    "blend",
                    "small enough that the blends fit on every line (at most the length of an end line, half an inner one)",
                    blend,
                ));
            }
            if dot(dirs[i], dirs[(i + 1).min(n - 2)]) <= -1.0 + 1e-12 {
                return Err(InvalidValue::new(
                    "corner turn",
                    "less than 180° (the path may not reverse)",
                    180.0,
                ));
            }
        }
        let mut path = Self {
            starts: Vec::new(),
            lengths: Vec::new(),
            pieces: Vec::new(),
            length: 0.0,
        };
        for i in 0..n - 1 {
            let before = if i > 0 { corner[i - 1] } else { 0.0 };
            let after = if i + 1 < n - 1 { corner[i] } else { 0.0 };
            let line = lens[i] - before - after;
            if line > 0.0 {
                path.push(
                    line,
                    Piece::Line {
                        origin: add(waypoints[i], scale(before, dirs[i])),
                        direction: dirs[i],
                    },
                );
            }
            if after > 0.0 {
                let c = waypoints[i + 1];
                let (t1, t2, d) = (dirs[i], dirs[i + 1], after);
                path.push(
                    2.0 * d,
                    Piece::Blend {
                        coefficients: quintic(
                            sub(c, scale(d, t1)),
                            scale(2.0 * d, t1),
                            add(c, scale(d, t2)),
                            scale(2.0 * d, t2),
                        ),
                    },
                );
            }
        }
        Ok(path)
    }

    fn push(&mut self, length: f64, piece: Piece) {
        self.starts.push(self.length);
        self.lengths.push(length);
        self.pieces.push(piece);
        self.length += length;
    }
}

/// The monomial coefficients of the quintic with q(0) = p0, q'(0) = v0, q''(0) = 0,
/// q(1) = p1, q'(1) = v1, q''(1) = 0 (the quintic Hermite basis).
fn quintic(p0: Vec3, v0: Vec3, p1: Vec3, v1: Vec3) -> [Vec3; 6] {
    let d = sub(p1, p0);
    // q = p0 + v0 (u − 6u³ + 8u⁴ − 3u⁵) + v1 (−4u³ + 7u⁴ − 3u⁵) + d (10u³ − 15u⁴ + 6u⁵).
    let combo = |a: f64, b: f64, c: f64| add(add(scale(a, v0), scale(b, v1)), scale(c, d));
    [
        p0,
        v0,
        [0.0; 3],
        combo(-6.0, -4.0, 10.0),
        combo(8.0, 7.0, -15.0),
        combo(-3.0, -3.0, 6.0),
    ]
}

impl PlatePath for BlendedPath {
    fn length(&self) -> f64 {
        self.length
    }
    fn point(&self, s: f64) -> Result<PathPoint, DeltaError> {
        let i = self.starts.partition_point(|&a| a <= s).max(1) - 1;
        let (start, len) = (self.starts[i], self.lengths[i]);
        Ok(match self.pieces[i] {
            Piece::Line { origin, direction } => PathPoint {
                position: add(origin, scale(s - start, direction)),
                dp_ds: direction,
                d2p_ds2: [0.0; 3],
            },
            Piece::Blend { coefficients: c } => {
                let u = ((s - start) / len).clamp(0.0, 1.0);
                let mut p = [0.0; 3];
                for cj in c.iter().rev() {
                    p = add(scale(u, p), *cj);
                }
                let (dq, d2q) = derivatives(&c, u);
                PathPoint {
                    position: p,
                    dp_ds: scale(1.0 / len, dq),
                    d2p_ds2: scale(1.0 / (len * len), d2q),
                }
            }
        })
    }
}

/// q'(u) and q''(u) of the quintic Σ c_j u^j.
fn derivatives(c: &[Vec3; 6], u: f64) -> (Vec3, Vec3) {
    let (mut d1, mut d2) = ([0.0; 3], [0.0; 3]);
    for j in (1..6).rev() {
        d1 = add(scale(u, d1), scale(j as f64, c[j]));
    }
    for j in (2..6).rev() {
        d2 = add(scale(u, d2), scale((j * (j - 1)) as f64, c[j]));
    }
    (d1, d2)
}

/// The straight line in joint space between two plate positions: θ(s) = θ₀ + s (θ₁ − θ₀),
/// s ∈ [0, 1], and the plate where the arms put it, p(s) = FK(θ(s)) — the move of a
/// planner that moves the axes on a line in joint space (Bäckström 2014, §1.2). p' is the
/// Jacobian times θ₁ − θ₀; p'' the plate acceleration that gives the joints no
/// acceleration at ṡ = 1: −(plate from joint) · θ̈(p', p̈ = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLinePath {
    robot: DeltaRobot,
    from: Vec3,
    delta: Vec3,
}

impl JointLinePath {
    /// The joint line from the plate position `from` to `to` \[m\] (inverse kinematics at
    /// both ends).
    ///
    /// # Errors
    /// As [`DeltaRobot::inverse_kinematics`] (the arm that cannot reach an end point), or
    /// [`DeltaError::Invalid`] if the joint angles of the ends coincide.
    pub fn new(robot: &DeltaRobot, from: Vec3, to: Vec3) -> Result<Self, DeltaError> {
        let q0 = robot.inverse_kinematics(from)?;
        let q1 = robot.inverse_kinematics(to)?;
        let delta = sub(q1, q0);
        if norm(delta) == 0.0 {
            return Err(
                InvalidValue::new("move length", "> 0 (the end points differ)", 0.0).into(),
            );
        }
        Ok(Self {
            robot: *robot,
            from: q0,
            delta,
        })
    }

    /// The joint angles θ(s) \[rad\].
    #[must_use]
    pub fn joints(&self, s: f64) -> Vec3 {
        add(self.from, scale(s, self.delta))
    }
}

impl PlatePath for JointLinePath {
    fn length(&self) -> f64 {
        1.0
    }
    fn point(&self, s: f64) -> Result<PathPoint, DeltaError> {
        let position = self.robot.forward_kinematics(self.joints(s))?;
        let jacobian = self.robot.jacobian(position)?;
        let dp_ds = jacobian.plate_velocity(self.delta);
        let free = self.robot.inverse_dynamics(&PlateMotion {
            position,
            velocity: dp_ds,
            acceleration: [0.0; 3],
        })?;
        let d2p_ds2 = scale(-1.0, jacobian.plate_velocity(free.alpha));
        Ok(PathPoint {
            position,
            dp_ds,
            d2p_ds2,
        })
    }
}

//! What can go wrong with a delta robot's parameters, a pose or a motion.

use core::fmt;

use crate::error::{InvalidValue, Readable};
use crate::numerics::vec3::Vec3;

/// A point, a joint-angle triple or a vector in a message: `(0.1, -0.8, 0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triple(pub Vec3);

impl fmt::Display for Triple {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "({}, {}, {})", Readable(x), Readable(y), Readable(z))
    }
}

/// Why an arm cannot reach a plate position. Distances are in the arm's vertical plane
/// (the plane through its axis), in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reach {
    /// The lower-arm attachment lies `offset` from the arm's plane, as far as or farther
    /// than the lower arm is long (`limit` = r2).
    OutOfPlane {
        /// Distance of the attachment from the arm's plane \[m\].
        offset: f64,
        /// The lower arm length r2 \[m\].
        limit: f64,
    },
    /// The attachment is `distance` from the axis, not less than `limit` = r1 + l2 (upper
    /// arm plus the lower arm projected into the plane): the arm would have to stretch.
    TooFar {
        /// Distance from the axis to the attachment in the arm's plane \[m\].
        distance: f64,
        /// r1 + l2 \[m\].
        limit: f64,
    },
    /// The attachment is `distance` from the axis, not more than `limit` = |r1 − l2|: the
    /// arm would have to fold onto itself.
    TooNear {
        /// Distance from the axis to the attachment in the arm's plane \[m\].
        distance: f64,
        /// |r1 − l2| \[m\].
        limit: f64,
    },
}

impl fmt::Display for Reach {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::OutOfPlane { offset, limit } => write!(
                f,
                "its lower-arm attachment is {} m out of the arm's plane, not less than the lower arm length r2 = {} m",
                Readable(offset),
                Readable(limit)
            ),
            Self::TooFar { distance, limit } => write!(
                f,
                "its lower-arm attachment is {} m from the axis in the arm's plane, not less than the stretched arm's {} m",
                Readable(distance),
                Readable(limit)
            ),
            Self::TooNear { distance, limit } => write!(
                f,
                "its lower-arm attachment is {} m from the axis in the arm's plane, not more than the folded arm's {} m",
                Readable(distance),
                Readable(limit)
            ),
        }
    }
}

/// Which singularity a pose is at or beyond.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Singularity {
    /// The parallel (forward-kinematic) singularity: the three lower arms are coplanar and
    /// the plate gains a degree of freedom. A negative conditioning means the pose is on
    /// its far side, in the other assembly mode (plate above the elbows' solution).
    Parallel,
    /// The serial (inverse-kinematic) singularity of one arm (1, 2 or 3): upper and lower
    /// arm in line in the arm's plane, the boundary of the arm's reach.
    Serial {
        /// The arm, 1 to 3.
        arm: usize,
    },
}

impl fmt::Display for Singularity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parallel => f.write_str("the parallel singularity (lower arms coplanar)"),
            Self::Serial { arm } => write!(
                f,
                "the serial singularity of arm {arm} (upper and lower arm in line)"
            ),
        }
    }
}

/// A delta robot computation that could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeltaError {
    /// A parameter or an input value broke its rule (not finite, out of range).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// An arm cannot reach the plate position.
    #[error("arm {arm} cannot reach the plate position (x, y, z) = {} m: {reach}", Triple(*.position))]
    Unreachable {
        /// The arm, 1 to 3.
        arm: usize,
        /// The plate position \[m\].
        position: Vec3,
        /// Why not.
        reach: Reach,
    },
    /// The lower arms cannot meet at one plate position for these joint angles: the circle
    /// through the three shifted elbows has radius `circumradius` > r2.
    #[error(
        "no plate position closes the lower arms at joint angles {} rad: the shifted elbows lie on a circle of radius {} m, more than the lower arm length {} m",
        Triple(*.theta), Readable(*.circumradius), Readable(*.limit)
    )]
    NoAssembly {
        /// The joint angles θ1..θ3 \[rad\].
        theta: Vec3,
        /// Radius of the circle through the three elbows shifted by −r3 toward the centre \[m\].
        circumradius: f64,
        /// The lower arm length r2 \[m\].
        limit: f64,
    },
    /// The pose is at, or too close to, a singularity for the Jacobian or the dynamics, or
    /// beyond it.
    #[error(
        "the plate position (x, y, z) = {} m is at or beyond {singularity}: conditioning {} is below {}",
        Triple(*.position), Readable(*.conditioning), Readable(*.limit)
    )]
    Singular {
        /// The plate position \[m\].
        position: Vec3,
        /// Which singularity.
        singularity: Singularity,
        /// Its conditioning measure ([`super::Conditioning`]).
        conditioning: f64,
        /// The smallest conditioning accepted.
        limit: f64,
    },
    /// The joint speeds, accelerations or torques overflowed: the velocity or
    /// acceleration is too large for floating point.
    #[error(
        "the joint motion or torques at plate position (x, y, z) = {} m are not finite: the velocity or acceleration is too large",
        Triple(*.position)
    )]
    Overflow {
        /// The plate position \[m\].
        position: Vec3,
    },
}

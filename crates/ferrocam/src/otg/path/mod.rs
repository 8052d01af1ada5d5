//! The time-optimal parameterisation of a given path under K constraints, rest to rest.
//!
//! A path s ∈ [0, S] carries K constraints of the form
//!
//! lo_k ≤ a_k(s) s̈ + b_k(s) ṡ² + c_k(s) ≤ hi_k  and  vlo_k ≤ d_k(s) ṡ ≤ vhi_k
//!
//! — each a motor torque and an axis speed of a robot along a Cartesian path, or of the
//! axes of a line in joint space ([`joint_line`]). [`plan_path`] finds the fastest s(t)
//! from rest at 0 to rest at S by forward and backward integration in the phase plane
//! (x = ṡ², dx/ds = 2 s̈), the slowest constraint governing at every point — the rule of
//! A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time", MSc
//! thesis, Department of Automatic Control, Lund University, 2014 (ISRN
//! LUTFD2/TFRT--5944--SE), §1.2 and §2.6, for several axes on one path. The
//! maximum-velocity curve and its switching points — tangent points, singular
//! (zero-inertia, a_k = 0) points and the ends of slides along a speed limit — follow
//! Q.-C. Pham, "A general, fast, and robust implementation of the time-optimal path
//! parameterization algorithm", IEEE Transactions on Robotics 30(6), 2014, and Z. Shiller
//! and H.-H. Lu, "Computation of path constrained time optimal motions with dynamic
//! singularities", ASME Journal of Dynamic Systems, Measurement, and Control 114(1), 1992;
//! `docs/path-planning.md` describes the construction.
//!
//! With a torque-rate limit on the constraints, [`plan_path_rate_limited`] smooths the
//! profile with a moving average in time whose window and torque and speed margins are
//! found by iteration, until the smoothed trajectory keeps every limit at its check
//! points: a jerk-limited trajectory (s̈ continuous, s⃛ bounded), not the time-optimal one
//! under the rate limit, whose duration lies between the unlimited optimum and this one.
//!
//! The dynamics come through the [`PathDynamics`] trait (or a closure, [`PathFn`]). The
//! planners allocate (feature `alloc`) and bound all their work: [`MAX_EVALUATIONS`]
//! evaluations of the dynamics, [`MAX_PIECES`] curves per sweep, [`MAX_NODES`] nodes.
//!
//! ```
//! use ferrocam::otg::Bounds;
//! use ferrocam::otg::path::{PathFn, PathLimit, PathRow, plan_path};
//! // One axis of inertia 2 kg·m² moved 1 rad, |τ| ≤ 4 N·m, |ω| ≤ 1 rad/s: 2 rad/s² up
//! // to the speed limit, a cruise, and braking: 1.5 s.
//! let path = PathFn {
//!     length: 1.0,
//!     limits: [PathLimit {
//!         torque: Bounds::symmetric(4.0),
//!         speed: Bounds::symmetric(1.0),
//!         torque_rate: None,
//!     }],
//!     rows: |_s: f64| Ok::<_, core::convert::Infallible>([PathRow { a: 2.0, b: 0.0, c: 0.0, d: 1.0 }]),
//! };
//! let trajectory = plan_path(&path)?;
//! assert!((trajectory.duration() - 1.5).abs() < 1e-9);
//! let middle = trajectory.at(0.75);
//! assert!((middle.s - 0.5).abs() < 1e-9 && (middle.s_dot - 1.0).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod joint_line;
mod model;
mod smooth;
mod sweep;
mod trajectory;

pub use error::PathError;
pub use joint_line::{JointLine, joint_line};
pub use model::{Binding, Limit, MAX_EVALUATIONS, PathDynamics, PathFn, PathLimit, PathRow};
pub use smooth::{
    MAX_SMOOTHING_ITERATIONS, RateCheck, SMOOTHING_CHECKS, check_rate_limited,
    plan_path_rate_limited,
};
pub use sweep::{MAX_NODES, MAX_PIECES, Motion};
pub use trajectory::{PathSample, PathTrajectory, Stretch};

use model::Evaluator;
use sweep::Node;

/// The time-optimal parameterisation of `dynamics`' path from rest at s = 0 to rest at
/// s = S, without torque-rate limit (the limits' `torque_rate` is ignored).
///
/// # Errors
/// [`PathError`]: invalid limits or length, the dynamics failing at some s (named), a
/// constraint that cannot hold the path at rest somewhere (named), a stalled integration
/// or a used-up work bound, a profile that fails its final check.
pub fn plan_path<D: PathDynamics<K>, const K: usize>(
    dynamics: &D,
) -> Result<PathTrajectory, PathError<D::Error>> {
    plan_with(dynamics, dynamics.limits())
}

/// [`plan_path`] with `limits` instead of the dynamics' own.
fn plan_with<D: PathDynamics<K>, const K: usize>(
    dynamics: &D,
    limits: [PathLimit; K],
) -> Result<PathTrajectory, PathError<D::Error>> {
    let ev = Evaluator::with_limits(dynamics, limits)?;
    let nodes = profile(&ev)?;
    let trajectory = PathTrajectory::new(nodes, ev.length, ev.evaluations());
    let duration = trajectory.duration();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(PathError::Unverified {
            s: ev.length,
            what: "the duration",
            value: duration,
        });
    }
    let (s, ratio) = trajectory.worst_time_ratio();
    if (ratio - 1.0).abs() > TIME_RATIO_TOLERANCE || ratio.is_nan() {
        return Err(PathError::Unverified {
            s,
            what: "the ratio of an interval's integrated time to its interpolant's",
            value: ratio,
        });
    }
    Ok(trajectory)
}

/// How far the time of an interval, integrated along its curve, may differ from the
/// quadrature of the interpolant between its nodes, relatively: a larger difference says
/// the nodes and their times disagree (the profile would not keep the speeds it shows).
/// On 1087 plans of the delta robot (lines, joint-space lines, blended paths and the
/// pick-and-place gate at four payloads) the largest was 5.7e-6.
const TIME_RATIO_TOLERANCE: f64 = 1e-4;

/// The profile's nodes, checked: s from 0 to S in order, x finite and ≥ 0, at rest at
/// both ends.
fn profile<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
) -> Result<alloc::vec::Vec<Node>, PathError<D::Error>> {
    // The ends must hold the path at rest (checked by the evaluation).
    ev.rows(0.0);
    ev.rows(ev.length);
    ev.check()?;
    let bound = sweep::backward(ev)?;
    let nodes = sweep::forward(ev, &bound)?;
    let fail = |s, what, value| Err(PathError::Unverified { s, what, value });
    let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
    if first.s != 0.0 || first.x != 0.0 {
        return fail(first.s, "the speed² at the start", first.x);
    }
    if last.s != ev.length || last.x.abs() > 1e-9 * nodes.iter().fold(0.0, |m, n| n.x.max(m)) {
        return fail(last.s, "the speed² at the end", last.x);
    }
    for w in nodes.windows(2) {
        let n = w[1];
        if !(n.x.is_finite() && n.x >= 0.0 && n.u.is_finite()) {
            return fail(n.s, "the speed²", n.x);
        }
        if n.s < w[0].s {
            return fail(n.s, "the order of the path parameter", w[0].s);
        }
    }
    let mut nodes = nodes;
    let end = nodes.len() - 1;
    nodes[end].x = 0.0;
    Ok(nodes)
}

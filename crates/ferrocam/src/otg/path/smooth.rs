//! The torque-rate-limited variant: the time-optimal profile under shrunk torque and speed
//! limits, smoothed by a moving average in time over a window W, with W and the margins
//! found by iteration until the smoothed trajectory keeps every limit at its check points.
//!
//! The moving average of s(t) over W has s̈ = (ṡ(t) − ṡ(t − W))/W, continuous, and
//! s⃛ = (s̈(t) − s̈(t − W))/W, bounded: every jump of the profile's s̈ becomes a ramp over W,
//! and the rate of constraint k, d/dt (a s̈ + b ṡ² + c) = a s⃛ + ṡ (a' s̈ + b' ṡ² + c') +
//! 2 b ṡ s̈ (' = d/ds), is bounded. The first window makes the largest jump a_k Δs̈ of the
//! profile take its rate limit; the average mixes accelerations of neighbouring points of
//! the path, so torques and speeds overshoot their limits by a little: the limits the
//! profile is planned with are shrunk by the overshoot measured, and the window widened
//! by the rate's excess, until all hold (each update moves toward feasibility only).

use alloc::vec::Vec;

use super::model::{PathDynamics, PathLimit, PathRow};
use super::{PathError, PathTrajectory, plan_with};
use crate::InvalidValue;
use crate::otg::Bounds;

/// Uniform check points of the smoothed trajectory, besides the instants where its s⃛
/// jumps (each checked on both sides).
pub const SMOOTHING_CHECKS: usize = 256;

/// Most iterations of window and margins.
pub const MAX_SMOOTHING_ITERATIONS: usize = 24;

/// Step of the central differences of the coefficients along s, relative to S.
const DERIVATIVE_STEP: f64 = 1e-5;

/// Relative slack of the final check (rounding).
const SLACK: f64 = 1e-10;

/// The largest use of each kind of limit along a trajectory, relative to the limit (1: at
/// the limit, > 1 beyond it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateCheck {
    /// Largest torque excess over the half-width of its limits ((τ − max)/(½ (max − min))
    /// or (min − τ)/(…); ≤ 0 inside).
    pub torque_excess: f64,
    /// Largest speed over its limit (d ṡ / max or d ṡ / min).
    pub speed_ratio: f64,
    /// Largest torque rate over its limit.
    pub torque_rate_ratio: f64,
    /// Points checked.
    pub points: usize,
}

/// Checks the trajectory's torques, speeds and torque rates against `limits` at
/// [`SMOOTHING_CHECKS`] + 1 uniform instants and on both sides of every instant where its
/// s⃛ jumps ([`PathTrajectory::switch_times`]); the rates from the coefficients' central
/// differences along s (step 1e-5 S).
///
/// # Errors
/// As the dynamics at a point (named).
pub fn check_rate_limited<D: PathDynamics<K>, const K: usize>(
    dynamics: &D,
    limits: &[PathLimit; K],
    trajectory: &PathTrajectory,
) -> Result<RateCheck, PathError<D::Error>> {
    let duration = trajectory.duration();
    let length = trajectory.length();
    let eps = 1e-9 * duration;
    let mut times: Vec<f64> = (0..=SMOOTHING_CHECKS)
        .map(|i| duration * i as f64 / SMOOTHING_CHECKS as f64)
        .collect();
    for t in trajectory.switch_times() {
        times.push(t - eps);
        times.push(t + eps);
    }
    let rows = |s: f64| {
        dynamics
            .rows(s.clamp(0.0, length))
            .map_err(|error| PathError::Dynamics { s, error })
    };
    let mut check = RateCheck {
        torque_excess: f64::NEG_INFINITY,
        speed_ratio: 0.0,
        torque_rate_ratio: 0.0,
        points: 0,
    };
    let h = DERIVATIVE_STEP * length;
    for t in times {
        if !(0.0..=duration).contains(&t) {
            continue;
        }
        let p = trajectory.at(t);
        let (lo, hi) = ((p.s - h).max(0.0), (p.s + h).min(length));
        let (r, r0, r1) = (rows(p.s)?, rows(lo)?, rows(hi)?);
        for k in 0..K {
            let (row, limit) = (&r[k], &limits[k]);
            let slope = |f: fn(&PathRow) -> f64| (f(&r1[k]) - f(&r0[k])) / (hi - lo);
            let (da, db, dc) = (slope(|r| r.a), slope(|r| r.b), slope(|r| r.c));
            let torque = row.value(p.s_dot, p.s_ddot);
            let half = 0.5 * (limit.torque.max - limit.torque.min);
            let excess = (torque - limit.torque.max).max(limit.torque.min - torque) / half;
            let speed = row.d * p.s_dot;
            let speed_ratio = (speed / limit.speed.max).max(speed / limit.speed.min);
            let rate = row.a * p.s_dddot
                + p.s_dot * (da * p.s_ddot + db * p.s_dot * p.s_dot + dc)
                + 2.0 * row.b * p.s_dot * p.s_ddot;
            let rate_ratio = limit
                .torque_rate
                .map_or(0.0, |b| (rate / b.max).max(rate / b.min));
            check.torque_excess = check.torque_excess.max(excess);
            check.speed_ratio = check.speed_ratio.max(speed_ratio);
            check.torque_rate_ratio = check.torque_rate_ratio.max(rate_ratio);
        }
        check.points += 1;
    }
    Ok(check)
}

/// The limits shrunk: the torque bounds toward their middle by `torque` of their
/// half-width, the speed bounds by the factor 1 − `speed`.
fn shrunk<const K: usize>(limits: &[PathLimit; K], torque: f64, speed: f64) -> [PathLimit; K] {
    limits.map(|l| {
        let half = 0.5 * (l.torque.max - l.torque.min);
        PathLimit {
            torque: Bounds {
                min: l.torque.min + torque * half,
                max: l.torque.max - torque * half,
            },
            speed: Bounds {
                min: l.speed.min * (1.0 - speed),
                max: l.speed.max * (1.0 - speed),
            },
            torque_rate: None,
        }
    })
}

/// The jerk-limited trajectory of `dynamics`' path from rest to rest under its torque,
/// speed and torque-rate limits (every constraint needs a `torque_rate`): the
/// time-optimal profile under margins, smoothed over a window (module docs), checked with
/// [`check_rate_limited`] at the end of every iteration; the first that keeps all limits
/// (to 1e-10 relative) is returned.
///
/// # Errors
/// As [`plan_path`](super::plan_path); [`PathError::Invalid`] if a constraint has no
/// torque-rate limit or the margins would close the torque limits;
/// [`PathError::WorkLimit`] after [`MAX_SMOOTHING_ITERATIONS`].
pub fn plan_path_rate_limited<D: PathDynamics<K>, const K: usize>(
    dynamics: &D,
) -> Result<PathTrajectory, PathError<D::Error>> {
    let limits = dynamics.limits();
    let mut rates = [Bounds::symmetric(1.0); K];
    for (k, l) in limits.iter().enumerate() {
        l.validate()?;
        rates[k] = l.torque_rate.ok_or(InvalidValue::new(
            "torque_rate",
            "given for every constraint of a rate-limited path",
            f64::NAN,
        ))?;
    }
    let (mut torque_margin, mut speed_margin) = (0.0_f64, 0.0_f64);
    let mut window: Option<f64> = None;
    for _ in 0..MAX_SMOOTHING_ITERATIONS {
        if torque_margin >= 0.5 || speed_margin >= 0.5 {
            return Err(InvalidValue::new(
                "torque or speed margin of the smoothing",
                "< 0.5 of the limits (the rate limit is too tight for these limits)",
                torque_margin.max(speed_margin),
            )
            .into());
        }
        let profile = plan_with(dynamics, shrunk(&limits, torque_margin, speed_margin))?;
        let w = match window {
            Some(w) => w,
            None => first_window(dynamics, &profile, &rates)?,
        };
        let trajectory = profile.smoothed(w);
        let check = check_rate_limited(dynamics, &limits, &trajectory)?;
        let torque_ok = check.torque_excess <= SLACK;
        let speed_ok = check.speed_ratio <= 1.0 + SLACK;
        let rate_ok = check.torque_rate_ratio <= 1.0 + SLACK;
        if torque_ok && speed_ok && rate_ok {
            return Ok(trajectory);
        }
        if !torque_ok {
            torque_margin += 1.2 * check.torque_excess + 1e-9;
        }
        if !speed_ok {
            speed_margin += 1.2 * (check.speed_ratio - 1.0) + 1e-9;
        }
        window = Some(if rate_ok {
            w
        } else {
            w * (1.0 + 1.2 * (check.torque_rate_ratio - 1.0)) + 1e-12 * w
        });
    }
    Err(PathError::WorkLimit {
        what: "iterations of the smoothing window and margins",
        limit: MAX_SMOOTHING_ITERATIONS,
    })
}

/// The window that ramps the largest jump of a_k s̈ at the profile's switches (and its
/// start and end) at constraint k's rate limit.
fn first_window<D: PathDynamics<K>, const K: usize>(
    dynamics: &D,
    profile: &PathTrajectory,
    rates: &[Bounds; K],
) -> Result<f64, PathError<D::Error>> {
    let mut w = 0.0_f64;
    for (s, jump) in profile.jumps() {
        let rows = dynamics
            .rows(s)
            .map_err(|error| PathError::Dynamics { s, error })?;
        for (row, rate) in rows.iter().zip(rates) {
            w = w.max((row.a * jump).abs() / rate.max.min(-rate.min));
        }
    }
    Ok(if w > 0.0 {
        w
    } else {
        1e-6 * profile.duration()
    })
}

//! Energy-optimal profiles that stay within a motor's limits, and the shortest movement a
//! Chebyshev profile of a given degree allows.
//!
//! [`optimize_within`] minimises T_RMS over the free coefficients subject to
//! |T(x)| ≤ T_peak(|θ̇_m(x)|) (the torque–speed curve, [`Motor::peak_torque_at`]) and
//! |θ̇_m(x)| ≤ ω_max along the whole movement; [`shortest_duration`] minimises the movement
//! time T_m subject to the same limits. Both are semi-infinite problems, solved by an
//! augmented Lagrangian (Powell–Hestenes–Rockafellar form for inequalities; Nocedal &
//! Wright, "Numerical Optimization", 2nd ed., §17.4, eq. 17.65) around the BFGS search of
//! [`super::optimize`]:
//!
//! L_A(p) = f(p) + Σ_k [max(0, λ_k + μ g_k(p))² − λ_k²] / (2μ),
//!
//! with g_k = |T(x_k)|/T_peak(|θ̇_m(x_k)|) − 1 and g_k = |θ̇_m(x_k)|/ω_max − 1 at constraint
//! points x_k: 48 fixed Chebyshev–Lobatto points plus the refined local maxima of both
//! ratios, which are moved to the new maxima after every outer iteration (their gradient is
//! the gradient of the lobe's maximum by the envelope theorem, so the discretised problem
//! converges to the continuous one). After each inner minimisation the multipliers are
//! updated, λ_k ← max(0, λ_k + μ g_k), and μ grows tenfold when the largest violation did
//! not fall to a quarter. The result is checked on the continuous movement: every local
//! maximum of both ratios, located on a grid of 248 points and refined by Brent's method,
//! must be within [`FEASIBILITY`] of the limit.
//!
//! f is T_RMS (scaled by the unconstrained optimum's) for [`optimize_within`] and
//! T_m/T_start = e^s for [`shortest_duration`], whose variables are the free coefficients
//! and s: the torque's inertial part scales with 1/T_m², the speed with 1/T_m.

use super::{
    MAX_VARIABLES, Matrix, Objective, OptimizeError, OptimizeOptions, Search, optimize_from,
};
use crate::machine::Motor;
use crate::math::exp;
use crate::numerics::{LANES, lobatto_points, maximize};
use crate::profile::{Chebyshev, Direction, MAX_DEGREE, MotionLaw, Reversal};
use crate::torque::{TorqueError, TorqueFigures, TorqueProblem};

/// A result meets the limits when no ratio exceeds 1 by more than this.
pub const FEASIBILITY: f64 = 1e-10;
/// Fixed constraint points (Chebyshev–Lobatto).
const BASE_POINTS: usize = 48;
/// Most constraint points (fixed plus tracked maxima).
const MAX_POINTS: usize = 128;
/// Outer (multiplier) iterations allowed.
const MAX_OUTER: usize = 40;
/// Outer iterations at the largest penalty without the violation halving after which the
/// search gives up (the limits cannot be met at this degree).
const STALLED: usize = 3;
/// First penalty parameter, and the largest.
const MU_START: f64 = 10.0;
const MU_MAX: f64 = 1e6;
/// Scaled-time tolerance of a lobe's maximum: off by δ, the ratio there is off by
/// ½ |r''| δ² ≈ 2e-12 for a lobe as sharp as a degree-31 polynomial's (|r''| ≈ 400).
const LOBE_TOLERANCE: f64 = 1e-7;
/// A shortest-movement search that ends this close outside the limits is stretched in
/// time until it meets them, in at most [`REPAIRS`] steps.
const REPAIRABLE: f64 = 1e-6;
const REPAIRS: usize = 8;
/// Loosest inner gradient tolerance (relative), used while the violation is larger.
const INNER_TOLERANCE: f64 = 1e-4;
/// The outer loop has settled when its goal (T_RMS or T_m) changes by less than this
/// (relative) from one outer iteration to the next.
const SETTLED: f64 = 1e-10;
/// Local maxima of a ratio within this of 1 are tracked as constraint points.
const TRACK_BELOW: f64 = 0.2;
/// Most local maxima of one ratio that are reported.
const MAX_MAXIMA: usize = 32;

/// How close a profile comes to the motor's limits along a movement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Utilisation {
    /// max_x |T| / T_peak(|θ̇_m|): torque against the torque–speed curve.
    pub torque: f64,
    /// Scaled time of that maximum.
    pub torque_at: f64,
    /// max_x |θ̇_m| / ω_max.
    pub speed: f64,
    /// Scaled time of that maximum.
    pub speed_at: f64,
    /// max_x |θ̇_m| \[rad/s\].
    pub peak_speed: f64,
}

impl Utilisation {
    /// Whether both ratios are ≤ 1 + [`FEASIBILITY`].
    #[must_use]
    pub fn within_limits(&self) -> bool {
        self.torque <= 1.0 + FEASIBILITY && self.speed <= 1.0 + FEASIBILITY
    }

    /// The larger ratio.
    #[must_use]
    pub fn worst(&self) -> f64 {
        self.torque.max(self.speed)
    }
}

/// An energy-optimal profile within the motor's limits ([`optimize_within`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithinLimits {
    /// The profile.
    pub profile: Chebyshev,
    /// Its T_RMS and true T_max.
    pub figures: TorqueFigures,
    /// How close it comes to the limits.
    pub utilisation: Utilisation,
    /// T_RMS of the unconstrained optimum [N·m] (equal to `figures.rms` when the limits
    /// are not active).
    pub unconstrained_rms: f64,
    /// Whether the limits were active (the unconstrained optimum broke them).
    pub constrained: bool,
    /// Outer iterations of the augmented Lagrangian (0 when not active).
    pub outer_iterations: usize,
    /// Objective evaluations, the unconstrained search included.
    pub evaluations: usize,
    /// Where the profile moves against its direction, if anywhere.
    pub reversal: Option<Reversal>,
}

/// The shortest movement a Chebyshev profile of one degree allows ([`shortest_duration`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortestMovement {
    /// The shortest movement time \[s\].
    pub duration: f64,
    /// The profile that achieves it.
    pub profile: Chebyshev,
    /// Its utilisation at that time.
    pub utilisation: Utilisation,
    /// Outer iterations of the augmented Lagrangian.
    pub outer_iterations: usize,
}

/// Why a constrained search gave no result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConstrainedError {
    /// The unconstrained search or the figures failed.
    #[error(transparent)]
    Optimize(#[from] OptimizeError),
    /// No profile of this degree was found within the limits.
    #[error(
        "no degree-{degree} profile within the limits was found in {outer} outer iterations: \
         the best reaches {worst:.6} of a limit (1 = at the limit)"
    )]
    Infeasible {
        /// The degree.
        degree: usize,
        /// Outer iterations used.
        outer: usize,
        /// The largest ratio to a limit of the best point found.
        worst: f64,
    },
}

impl From<TorqueError> for ConstrainedError {
    fn from(err: TorqueError) -> Self {
        Self::Optimize(err.into())
    }
}

/// T_RMS-optimal profile of `degree` in `direction` for `problem` (whose drive is the
/// motor's: [`TorqueProblem::with_drive`]) subject to `motor`'s torque–speed curve and speed
/// limit. If the unconstrained optimum meets the limits it is the result, unchanged.
///
/// ```
/// use ferrocam::optimize::{optimize_within, OptimizeOptions};
/// use ferrocam::profile::Direction;
/// use ferrocam::sizing::Motor;
/// use ferrocam::torque::{LoadTorque, TorqueProblem};
/// let problem = TorqueProblem::new(&ferrocam::reference::load(), 0.0032,
///     ferrocam::reference::STROKE, 0.051, LoadTorque::Neglect)?;
/// let motor = Motor::new(0.0032, 42.0, 14.0, 314.0)?;
/// let best = optimize_within(&problem, &motor, Direction::Forward, 7,
///     &OptimizeOptions::default())?;
/// assert!(best.constrained && best.figures.peak <= 42.0 * (1.0 + 1e-9));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`ConstrainedError::Optimize`] as [`super::optimize`];
/// [`ConstrainedError::Infeasible`] if the limits cannot be met (the movement is shorter
/// than [`shortest_duration`] allows) or were not met within 40 outer iterations.
pub fn optimize_within(
    problem: &TorqueProblem,
    motor: &Motor,
    direction: Direction,
    degree: usize,
    options: &OptimizeOptions,
) -> Result<WithinLimits, ConstrainedError> {
    let start = Chebyshev::with_degree(direction, degree).map_err(OptimizeError::from)?;
    optimize_within_from(problem, motor, &start, options)
}

/// [`optimize_within`] from the profile `start` (its degree and direction), e.g. the
/// result at a neighbouring movement time.
///
/// # Errors
/// As [`optimize_within`].
pub fn optimize_within_from(
    problem: &TorqueProblem,
    motor: &Motor,
    start: &Chebyshev,
    options: &OptimizeOptions,
) -> Result<WithinLimits, ConstrainedError> {
    let free = optimize_from(problem, start, options)?;
    let utilisation = utilisation(problem, &free.profile, motor);
    if utilisation.within_limits() {
        return Ok(WithinLimits {
            profile: free.profile,
            figures: TorqueFigures {
                rms: free.rms_after,
                peak: free.peak_after,
                peak_time: problem.figures(&free.profile)?.peak_time,
            },
            utilisation,
            unconstrained_rms: free.rms_after,
            constrained: false,
            outer_iterations: 0,
            evaluations: free.evaluations,
            reversal: free.reversal,
        });
    }
    if start.degree() == 5 {
        // cheb5 has nothing to move.
        return Err(ConstrainedError::Infeasible {
            degree: 5,
            outer: 0,
            worst: utilisation.worst(),
        });
    }
    let goal = Goal::Rms {
        scale: free.rms_after,
    };
    let mut x = [0.0; MAX_VARIABLES];
    x[..free.profile.free_coefficients().len()].copy_from_slice(free.profile.free_coefficients());
    let solved = solve(
        problem,
        motor,
        start.direction(),
        start.degree(),
        goal,
        x,
        options,
    )?;
    if !solved.utilisation.within_limits() {
        return Err(ConstrainedError::Infeasible {
            degree: start.degree(),
            outer: solved.outer,
            worst: solved.utilisation.worst(),
        });
    }
    let profile = solved.profile;
    Ok(WithinLimits {
        profile,
        figures: problem.figures(&profile)?,
        utilisation: solved.utilisation,
        unconstrained_rms: free.rms_after,
        constrained: true,
        outer_iterations: solved.outer,
        evaluations: free.evaluations + solved.evaluations,
        reversal: profile.reversal(),
    })
}

/// The shortest movement time over which a degree-`degree` Chebyshev profile in
/// `direction` meets `motor`'s torque–speed curve and speed limit, for the load, stroke and
/// drive of `problem` (its own duration is only the starting guess's scale).
///
/// Starts from the T_RMS optimum at `problem`'s duration, stretched or shrunk in time to
/// the limit, and minimises ln T_m over the coefficients and the time together.
///
/// # Errors
/// [`ConstrainedError::Infeasible`] if the search did not settle within the limits in 40
/// outer iterations (e.g. a load torque beyond the peak torque, which no time can meet).
pub fn shortest_duration(
    problem: &TorqueProblem,
    motor: &Motor,
    direction: Direction,
    degree: usize,
    options: &OptimizeOptions,
) -> Result<ShortestMovement, ConstrainedError> {
    let free = super::optimize(problem, direction, degree, options)?;
    // Inertial torque scales with 1/T², speed with 1/T: the time at which this profile just
    // fits, were the load torque and the curve's slope absent.
    let u = utilisation(problem, &free.profile, motor);
    let guess = problem.duration() * crate::math::sqrt(u.torque).max(u.speed);
    let scaled = problem.with_duration(guess)?;
    let mut x = [0.0; MAX_VARIABLES];
    let n = free.profile.free_coefficients().len();
    x[..n].copy_from_slice(free.profile.free_coefficients());
    let solved = solve(
        &scaled,
        motor,
        direction,
        degree,
        Goal::Time { start: guess },
        x,
        options,
    )?;
    let mut duration = guess * exp(solved.x[n]);
    let mut reached = solved.utilisation;
    // A search that stopped just outside the limits: stretch the movement until this
    // profile meets them (the inertial torque falls with 1/T_m², the speed with 1/T_m).
    for _ in 0..REPAIRS {
        if reached.within_limits() || reached.worst() > 1.0 + REPAIRABLE {
            break;
        }
        duration *= crate::math::sqrt(reached.worst()) * (1.0 + FEASIBILITY);
        reached = utilisation(&problem.with_duration(duration)?, &solved.profile, motor);
    }
    if !reached.within_limits() {
        return Err(ConstrainedError::Infeasible {
            degree,
            outer: solved.outer,
            worst: reached.worst(),
        });
    }
    Ok(ShortestMovement {
        duration,
        profile: solved.profile,
        utilisation: reached,
        outer_iterations: solved.outer,
    })
}

/// Torque and speed ratios of `profile` against `motor` along `problem`'s movement: every
/// local maximum of both on a grid of 248 Chebyshev–Lobatto intervals (8 per oscillation
/// of the highest degree, 31) refined by Brent's method to 1e-7 in scaled time; a
/// maximum at a classic law's join is found as the bracket's best point.
#[must_use]
pub fn utilisation<M: MotionLaw>(problem: &TorqueProblem, law: &M, motor: &Motor) -> Utilisation {
    let mut maxima = Maxima::default();
    local_maxima(problem, law, motor, &mut maxima);
    utilisation_of(&maxima, motor)
}

/// Local maxima (x, ratio) of the torque and the speed ratio.
struct Maxima {
    torque: [(f64, f64); MAX_MAXIMA],
    torque_len: usize,
    speed: [(f64, f64); MAX_MAXIMA],
    speed_len: usize,
}

impl Default for Maxima {
    fn default() -> Self {
        Self {
            torque: [(0.0, 0.0); MAX_MAXIMA],
            torque_len: 0,
            speed: [(0.0, 0.0); MAX_MAXIMA],
            speed_len: 0,
        }
    }
}

/// The torque ratio |T|/T_peak(|θ̇_m|) and the speed ratio |θ̇_m|/ω_max at one scaled time.
fn ratios<M: MotionLaw>(problem: &TorqueProblem, profile: &M, motor: &Motor, x: f64) -> (f64, f64) {
    let torque = problem.torque_at(profile, x);
    let speed = (problem.speed_scale() * profile.evaluate(x).velocity).abs();
    (
        torque.abs() / motor.peak_torque_at(speed),
        speed / motor.max_speed,
    )
}

fn local_maxima<M: MotionLaw>(
    problem: &TorqueProblem,
    profile: &M,
    motor: &Motor,
    out: &mut Maxima,
) {
    const MAX_GRID: usize = 8 * MAX_DEGREE;
    // In the middle of [−1, 1] (the widest spacing, π/N) this puts 8 points on each
    // oscillation of a degree-31 polynomial, the highest: every lobe of |T| keeps its
    // maximum bracketed by a grid point's neighbours. A classic law's lobes are wider.
    let intervals = MAX_GRID;
    let mut xs = [0.0; MAX_GRID + 1];
    lobatto_points(intervals, &mut xs);
    let xs = &xs[..=intervals];
    let mut torque = [0.0; MAX_GRID + 1];
    let mut speed = [0.0; MAX_GRID + 1];
    let scale = problem.speed_scale();
    for first in (0..xs.len()).step_by(LANES) {
        let mut lane = [xs[xs.len() - 1]; LANES];
        let count = LANES.min(xs.len() - first);
        lane[..count].copy_from_slice(&xs[first..first + count]);
        let (t, v) = problem.torque_and_velocity_lanes(profile, &lane);
        for l in 0..count {
            let w = (scale * v[l]).abs();
            torque[first + l] = t[l].abs() / motor.peak_torque_at(w);
            speed[first + l] = w / motor.max_speed;
        }
    }
    for (kind, samples) in [(0, &torque), (1, &speed)] {
        let samples = &samples[..xs.len()];
        let top = samples.iter().fold(0.0_f64, |m, v| m.max(*v));
        for j in 0..xs.len() {
            let prev = if j > 0 {
                samples[j - 1]
            } else {
                f64::NEG_INFINITY
            };
            let next = samples.get(j + 1).copied().unwrap_or(f64::NEG_INFINITY);
            if samples[j] < prev || samples[j] < next || samples[j] < 0.5 * top {
                continue;
            }
            let (lo, hi) = (xs[j.saturating_sub(1)], xs[(j + 1).min(xs.len() - 1)]);
            let ratio = |x: f64| {
                let r = ratios(problem, profile, motor, x);
                if kind == 0 { r.0 } else { r.1 }
            };
            let (x, v) = maximize(ratio, lo, hi, LOBE_TOLERANCE);
            let found = if v >= samples[j] {
                (x, v)
            } else {
                (xs[j], samples[j])
            };
            let (list, len) = if kind == 0 {
                (&mut out.torque, &mut out.torque_len)
            } else {
                (&mut out.speed, &mut out.speed_len)
            };
            if *len < MAX_MAXIMA {
                list[*len] = found;
                *len += 1;
            } else if let Some(weakest) = list.iter_mut().min_by(|a, b| a.1.total_cmp(&b.1))
                && weakest.1 < found.1
            {
                *weakest = found;
            }
        }
    }
}

/// What the augmented Lagrangian minimises besides the penalty.
#[derive(Debug, Clone, Copy)]
enum Goal {
    /// T_RMS / `scale`, over the free coefficients.
    Rms { scale: f64 },
    /// T_m / `start` = e^s, s the last variable after the free coefficients.
    Time { start: f64 },
}

/// Constraint points with their multipliers and the penalty parameter.
struct Constraints {
    /// Fixed points, then the centres of the tracked lobes.
    x: [f64; MAX_POINTS],
    /// Per tracked lobe: 0 torque, 1 speed (which ratio's maximum it follows).
    kind: [u8; MAX_POINTS],
    /// Half width of the bracket a tracked lobe's maximum is searched in.
    half_width: f64,
    torque_multiplier: [f64; MAX_POINTS],
    speed_multiplier: [f64; MAX_POINTS],
    len: usize,
    mu: f64,
}

/// The augmented Lagrangian for one multiplier estimate.
struct Penalized<'a> {
    problem: &'a TorqueProblem,
    motor: &'a Motor,
    direction: Direction,
    free: usize,
    goal: Goal,
    constraints: &'a Constraints,
}

/// ψ(g) = [max(0, λ + μ g)² − λ²]/(2μ) and ψ'(g) = max(0, λ + μ g).
fn penalty(g: f64, lambda: f64, mu: f64) -> (f64, f64) {
    let shifted = (lambda + mu * g).max(0.0);
    ((shifted * shifted - lambda * lambda) / (2.0 * mu), shifted)
}

impl Penalized<'_> {
    /// The profile and the problem at the variables `x`.
    fn at(&self, x: &[f64]) -> Option<(Chebyshev, Option<TorqueProblem>)> {
        let profile = Chebyshev::new(self.direction, &x[..self.free]).ok()?;
        match self.goal {
            Goal::Rms { .. } => Some((profile, None)),
            Goal::Time { start } => {
                let t = start * exp(x[self.free]);
                Some((profile, Some(self.problem.with_duration(t).ok()?)))
            }
        }
    }

    /// Calls `each(kind, g, ∇g, λ)` for every constraint (kind 0 torque, 1 speed), the
    /// gradient over all variables.
    fn constraints(
        &self,
        problem: &TorqueProblem,
        profile: &Chebyshev,
        mut each: impl FnMut(f64, &[f64], f64),
    ) {
        let c = self.constraints;
        let n = self.free;
        let time = matches!(self.goal, Goal::Time { .. });
        let scale = problem.speed_scale();
        // A tracked lobe's constraint is its maximum, located afresh for these variables
        // (its gradient is the gradient at the maximum: envelope theorem).
        let mut at = c.x;
        #[allow(clippy::needless_range_loop)] // x, kind and at are parallel arrays
        for k in BASE_POINTS..c.len {
            let (lo, hi) = (
                (c.x[k] - c.half_width).max(-1.0),
                (c.x[k] + c.half_width).min(1.0),
            );
            let kind = c.kind[k];
            at[k] = maximize(
                |x| {
                    let r = ratios(problem, profile, self.motor, x);
                    if kind == 0 { r.0 } else { r.1 }
                },
                lo,
                hi,
                LOBE_TOLERANCE,
            )
            .0;
        }
        problem.point_terms(profile, &at[..c.len], |k, term, dt, dv| {
            let omega = scale * term.velocity;
            let speed = omega.abs();
            let (limit, slope) = self.motor.curve.torque_at(speed, self.motor.peak_torque);
            let torque = term.torque;
            let (st, sw) = (torque.signum(), omega.signum());
            let mut grad = [0.0; MAX_VARIABLES];
            // Torque: g = |T|/T_lim(|ω|) − 1.
            for i in 0..n {
                grad[i] = st * dt[i] / limit
                    - torque.abs() * slope / (limit * limit) * sw * scale * dv[i];
            }
            if time {
                // ∂T/∂s = −2 T_inertial, ∂|ω|/∂s = −|ω|.
                grad[n] = -2.0 * st * term.inertial / limit
                    + torque.abs() * slope / (limit * limit) * speed;
            }
            each(torque.abs() / limit - 1.0, &grad, c.torque_multiplier[k]);
            // Speed: g = |ω|/ω_max − 1.
            for i in 0..n {
                grad[i] = sw * scale * dv[i] / self.motor.max_speed;
            }
            if time {
                grad[n] = -speed / self.motor.max_speed;
            }
            each(
                speed / self.motor.max_speed - 1.0,
                &grad,
                c.speed_multiplier[k],
            );
        });
    }
}

impl Objective for Penalized<'_> {
    fn dimension(&self) -> usize {
        match self.goal {
            Goal::Rms { .. } => self.free,
            Goal::Time { .. } => self.free + 1,
        }
    }

    fn value_and_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let Some((profile, scaled)) = self.at(x) else {
            return f64::INFINITY;
        };
        let problem = scaled.as_ref().unwrap_or(self.problem);
        let dim = self.dimension();
        g[..dim].fill(0.0);
        let mut value = match self.goal {
            Goal::Rms { scale } => {
                let f = problem.rms_and_gradient(&profile, &mut g[..self.free]);
                for gi in &mut g[..self.free] {
                    *gi /= scale;
                }
                f / scale
            }
            Goal::Time { .. } => {
                // T_m / T_start = e^s: positive, as the search's relative tests need.
                let f = exp(x[self.free]);
                g[self.free] = f;
                f
            }
        };
        let mu = self.constraints.mu;
        self.constraints(problem, &profile, |gk, grad, lambda| {
            let (psi, slope) = penalty(gk, lambda, mu);
            value += psi;
            if slope > 0.0 {
                for (gi, di) in g[..dim].iter_mut().zip(grad) {
                    *gi += slope * di;
                }
            }
        });
        value
    }

    fn curvature(&self, x: &[f64], out: &mut Matrix) -> bool {
        let Some((profile, scaled)) = self.at(x) else {
            return false;
        };
        let problem = scaled.as_ref().unwrap_or(self.problem);
        let dim = self.dimension();
        for row in out.iter_mut().take(dim) {
            row[..dim].fill(0.0);
        }
        if let Goal::Rms { scale } = self.goal {
            problem.gauss_newton(&profile, out);
            for row in out.iter_mut().take(dim) {
                for v in &mut row[..dim] {
                    *v /= scale;
                }
            }
        }
        let mu = self.constraints.mu;
        self.constraints(problem, &profile, |gk, grad, lambda| {
            if lambda + mu * gk > 0.0 {
                for i in 0..dim {
                    for j in 0..dim {
                        out[i][j] += mu * grad[i] * grad[j];
                    }
                }
            }
        });
        true
    }
}

/// The converged augmented Lagrangian.
struct Solved {
    x: [f64; MAX_VARIABLES],
    profile: Chebyshev,
    utilisation: Utilisation,
    outer: usize,
    evaluations: usize,
}

/// The outer loop of the augmented Lagrangian from the variables `x`.
fn solve(
    problem: &TorqueProblem,
    motor: &Motor,
    direction: Direction,
    degree: usize,
    goal: Goal,
    mut x: [f64; MAX_VARIABLES],
    options: &OptimizeOptions,
) -> Result<Solved, ConstrainedError> {
    let free = degree - 5;
    let mut constraints = Constraints {
        x: [0.0; MAX_POINTS],
        kind: [0; MAX_POINTS],
        half_width: 2.0 / (16 * degree) as f64,
        torque_multiplier: [0.0; MAX_POINTS],
        speed_multiplier: [0.0; MAX_POINTS],
        len: BASE_POINTS,
        mu: MU_START,
    };
    lobatto_points(BASE_POINTS - 1, &mut constraints.x);
    let mut evaluations = 0;
    let mut previous_violation = f64::INFINITY;
    let mut previous_goal = f64::NAN;
    let mut best: Option<(f64, Solved)> = None;
    let mut stalled = 0;
    let mut done = 0;
    for outer in 1..=MAX_OUTER {
        done = outer;
        let objective = Penalized {
            problem,
            motor,
            direction,
            free,
            goal,
            constraints: &constraints,
        };
        // Inner tolerance: loose while the multipliers are far off, the caller's at the end
        // (Nocedal & Wright, Alg. 17.4, in spirit).
        let inner = OptimizeOptions {
            gradient_tolerance: options
                .gradient_tolerance
                .max(INNER_TOLERANCE.min(previous_violation)),
            ..*options
        };
        let mut search = Search::new(objective, &x);
        let converged =
            search.run(&inner) && inner.gradient_tolerance <= options.gradient_tolerance;
        evaluations += search.evaluations;
        x = search.x;
        let penalized = search.objective;
        let Some((profile, scaled)) = penalized.at(&x) else {
            break;
        };
        let at_time = scaled.as_ref().unwrap_or(problem);
        // Multiplier update at the current points; the largest violation there.
        let mut violation = 0.0_f64;
        let mut updates = [(0.0, 0.0); MAX_POINTS];
        let mut k = 0;
        let mut kind = 0;
        let mu = constraints.mu;
        penalized.constraints(at_time, &profile, |gk, _, lambda| {
            violation = violation.max(gk);
            let next = (lambda + mu * gk).max(0.0);
            if kind == 0 {
                updates[k].0 = next;
            } else {
                updates[k].1 = next;
                k += 1;
            }
            kind = 1 - kind;
        });
        for (i, (t, s)) in updates.iter().enumerate().take(constraints.len) {
            constraints.torque_multiplier[i] = *t;
            constraints.speed_multiplier[i] = *s;
        }
        // The continuous check, and the tracked maxima moved to where the lobes are now.
        let mut maxima = Maxima::default();
        local_maxima(at_time, &profile, motor, &mut maxima);
        track(&mut constraints, &maxima);
        let utilisation = utilisation_of(&maxima, motor);
        let goal_value = match goal {
            Goal::Rms { .. } => at_time.figures(&profile)?.rms,
            Goal::Time { start } => start * exp(x[free]),
        };
        let worst = utilisation.worst();
        let solved = Solved {
            x,
            profile,
            utilisation,
            outer,
            evaluations,
        };
        let settled = (goal_value - previous_goal).abs() <= SETTLED * goal_value.abs();
        if worst <= 1.0 + FEASIBILITY && converged && settled {
            return Ok(solved);
        }
        if best
            .as_ref()
            .is_none_or(|(w, _)| worst < *w || worst <= 1.0 + FEASIBILITY)
        {
            best = Some((worst, solved));
        }
        previous_goal = goal_value;
        // At the largest penalty, a violation that no longer falls means no profile of
        // this degree meets the limits: stop early.
        if constraints.mu >= MU_MAX
            && violation > FEASIBILITY
            && violation > 0.5 * previous_violation
        {
            stalled += 1;
            if stalled >= STALLED {
                break;
            }
        } else {
            stalled = 0;
        }
        if violation > FEASIBILITY && violation > 0.25 * previous_violation {
            constraints.mu = (10.0 * constraints.mu).min(MU_MAX);
        }
        previous_violation = violation;
    }
    // Not settled to the last digit: the best point, feasible or not (the callers decide),
    // with the outer iterations spent.
    best.map(|(_, b)| Solved { outer: done, ..b })
        .ok_or(ConstrainedError::Infeasible {
            degree,
            outer: done,
            worst: f64::INFINITY,
        })
}

fn utilisation_of(maxima: &Maxima, motor: &Motor) -> Utilisation {
    let best = |list: &[(f64, f64)]| {
        list.iter().fold(
            (0.0, 0.0),
            |b: (f64, f64), m| if m.1 > b.1 { *m } else { b },
        )
    };
    let (torque_at, torque) = best(&maxima.torque[..maxima.torque_len]);
    let (speed_at, speed) = best(&maxima.speed[..maxima.speed_len]);
    Utilisation {
        torque,
        torque_at,
        speed,
        speed_at,
        peak_speed: speed * motor.max_speed,
    }
}

/// Moves each tracked constraint point to the nearest new local maximum near a limit, or
/// adds one for a maximum with no tracked point near it (keeping its multiplier when moved).
fn track(constraints: &mut Constraints, maxima: &Maxima) {
    let lists = [
        &maxima.torque[..maxima.torque_len],
        &maxima.speed[..maxima.speed_len],
    ];
    for (kind, list) in [0, 1].into_iter().zip(lists) {
        for &(x, ratio) in list {
            if ratio < 1.0 - TRACK_BELOW {
                continue;
            }
            let tracked = &mut constraints.x[BASE_POINTS..constraints.len];
            let nearest = tracked
                .iter_mut()
                .min_by(|a, b| (**a - x).abs().total_cmp(&(**b - x).abs()));
            match nearest {
                Some(point) if (*point - x).abs() < constraints.half_width => *point = x,
                _ if constraints.len < MAX_POINTS => {
                    let k = constraints.len;
                    constraints.x[k] = x;
                    constraints.kind[k] = kind;
                    constraints.torque_multiplier[k] = 0.0;
                    constraints.speed_multiplier[k] = 0.0;
                    constraints.len += 1;
                }
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::TorqueSpeedCurve;
    use crate::torque::LoadTorque;

    /// A motor whose curve falls with speed, so that the curve's slope enters the
    /// constraint gradients.
    fn sloped_motor() -> Motor {
        let curve = TorqueSpeedCurve::new(&[(0.0, 42.0), (10.0, 42.0), (80.0, 14.0)]).unwrap();
        Motor::new(0.0032, 42.0, 14.0, 80.0)
            .unwrap()
            .with_curve(curve)
            .unwrap()
    }

    #[test]
    fn penalized_gradient_matches_central_differences() {
        let motor = sloped_motor();
        let problem = TorqueProblem::new(
            &crate::reference::load(),
            0.0032,
            crate::reference::STROKE,
            0.06,
            LoadTorque::Neglect,
        )
        .unwrap();
        let mut constraints = Constraints {
            x: [0.0; MAX_POINTS],
            kind: [0; MAX_POINTS],
            half_width: 2.0 / 112.0,
            torque_multiplier: [0.3; MAX_POINTS],
            speed_multiplier: [0.2; MAX_POINTS],
            len: BASE_POINTS,
            mu: 50.0,
        };
        lobatto_points(BASE_POINTS - 1, &mut constraints.x);
        for goal in [Goal::Rms { scale: 20.0 }, Goal::Time { start: 0.06 }] {
            let objective = Penalized {
                problem: &problem,
                motor: &motor,
                direction: Direction::Forward,
                free: 2,
                goal,
                constraints: &constraints,
            };
            let x = [-0.0014, 0.0104, 0.05];
            let mut g = [0.0; 3];
            let f = objective.value_and_gradient(&x, &mut g);
            assert!(f.is_finite());
            for i in 0..objective.dimension() {
                let h = if i == 2 { 1e-6 } else { 1e-8 };
                let (mut up, mut down) = (x, x);
                up[i] += h;
                down[i] -= h;
                let mut scratch = [0.0; 3];
                let fd = (objective.value_and_gradient(&up, &mut scratch)
                    - objective.value_and_gradient(&down, &mut scratch))
                    / (2.0 * h);
                // Central differences err by ~h² f''' plus rounding ~1e-16 f / h.
                assert!(
                    (fd - g[i]).abs() <= 1e-5 * (1.0 + g[i].abs()),
                    "{goal:?} variable {i}: analytic {} vs {fd}",
                    g[i]
                );
            }
        }
    }

    #[test]
    fn a_falling_curve_is_met_along_the_whole_movement() {
        let motor = sloped_motor();
        let problem = TorqueProblem::new(
            &crate::reference::load(),
            0.0032,
            crate::reference::STROKE,
            0.06,
            LoadTorque::Neglect,
        )
        .unwrap();
        let options = OptimizeOptions::default();
        let free = super::super::optimize(&problem, Direction::Forward, 9, &options).unwrap();
        let before = utilisation(&problem, &free.profile, &motor);
        assert!(!before.within_limits(), "{before:?}");
        let within = optimize_within(&problem, &motor, Direction::Forward, 9, &options).unwrap();
        let u = within.utilisation;
        assert!(within.constrained && u.within_limits(), "{u:?}");
        assert!(u.worst() > 1.0 - 1e-6, "a limit binds: {u:?}");
        // Independent check on a fine grid of the movement.
        for i in 0..=20_000 {
            let x = -1.0 + 1e-4 * f64::from(i);
            let torque = problem.torque_at(&within.profile, x).abs();
            let speed = (problem.speed_scale() * within.profile.evaluate(x).velocity).abs();
            assert!(
                torque <= motor.peak_torque_at(speed) * (1.0 + 1e-9),
                "x = {x}"
            );
            assert!(speed <= motor.max_speed * (1.0 + 1e-9), "x = {x}");
        }
        assert!(within.figures.rms > within.unconstrained_rms);
    }
}

//! Quasi-Newton minimisation of the RMS motor torque over a Chebyshev profile's free
//! coefficients p_6..p_n (Vanbecelaere et al. 2022, §2.3, eq. 11; the gradient of eq. 10–11).
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).
//!
//! BFGS on the inverse Hessian with a strong-Wolfe line search (Nocedal & Wright,
//! "Numerical Optimization", 2nd ed., Alg. 6.1, 3.5 and 3.6), started from cheb5 (all free
//! coefficients zero) unless told otherwise. Everything is fixed-size: no allocation, and
//! it builds without `std`.
//!
//! [`optimize_within`] and [`shortest_duration`] ([`constrained`]) add the motor's torque–
//! speed curve and speed limit as constraints along the movement, by an augmented
//! Lagrangian around the same search.
//!
//! The problem is unconstrained (the end conditions are built into the profile), but an
//! optimum may move against its direction somewhere inside the stroke — the mechanism
//! would reverse. That is not prevented; it is detected and reported in
//! [`Optimized::reversal`], and the caller decides (e.g. lower the degree).
//!
//! ```
//! use ferrocam::optimize::{optimize, OptimizeOptions};
//! use ferrocam::profile::Direction;
//! use ferrocam::torque::{LoadTorque, TorqueProblem};
//! let problem = TorqueProblem::for_cycle(&ferrocam::reference::load(), 0.0032,
//!     &ferrocam::reference::cycle(), Direction::Forward, LoadTorque::Neglect)?;
//! let best = optimize(&problem, Direction::Forward, 7, &OptimizeOptions::default())?;
//! assert!(best.converged && best.reversal.is_none());
//! // The reference mechanism (`ferrocam::reference`): −37.1 % RMS torque.
//! assert!((best.rms_after / best.rms_before - 1.0 + 0.371).abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::error::{InvalidValue, check_positive};
use crate::load::Load;
use crate::machine::CycleTimes;
use crate::profile::{Chebyshev, Direction, MAX_DEGREE, MotionLaw, ProfileError, Reversal};
use crate::torque::{LoadTorque, TorqueError, TorqueFigures, TorqueProblem};

pub mod constrained;
pub use constrained::{
    ConstrainedError, ShortestMovement, Utilisation, WithinLimits, optimize_within,
    optimize_within_from, shortest_duration, utilisation,
};

/// Most free coefficients a profile has (degree [`MAX_DEGREE`]).
pub const MAX_FREE: usize = MAX_DEGREE - 5;

/// Sufficient-decrease constant c₁ of the Wolfe conditions.
const C1: f64 = 1e-4;
/// Curvature constant c₂ of the strong Wolfe conditions (0.9 is the usual choice for
/// quasi-Newton methods: accept the unit step often).
const C2: f64 = 0.9;
/// Objective evaluations allowed in one line search.
const MAX_LINE_EVALUATIONS: usize = 40;
/// The search has converged when the decrease the quasi-Newton model still promises,
/// −gᵀp, is below this fraction of T_RMS: f itself is only known to ~1e-15 relative, so
/// no line search could confirm more (on the reference mechanism the coefficients are
/// then within ~1e-9 of the optimum).
const ROUNDING_DECREASE: f64 = 1e-14;
/// The working quadrature rule must reproduce the converged T_RMS of the optimum to this
/// (relative), else it is refined and the search continues.
const RULE_CHECK: f64 = 1e-10;

/// Settings of [`optimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizeOptions {
    /// Most BFGS iterations (default 200).
    pub max_iterations: usize,
    /// Stop when max_m |∂T_RMS/∂p_m| ≤ `gradient_tolerance` · T_RMS (default 1e-8: the
    /// coefficients are then within ~1e-9 of the optimum on the reference mechanism).
    pub gradient_tolerance: f64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            gradient_tolerance: 1e-8,
        }
    }
}

/// The result of [`optimize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optimized {
    /// The optimized profile.
    pub profile: Chebyshev,
    /// T_RMS of the start profile [N·m] (converged quadrature).
    pub rms_before: f64,
    /// T_RMS of the optimized profile [N·m].
    pub rms_after: f64,
    /// T_max of the start profile [N·m] (refined true peak).
    pub peak_before: f64,
    /// T_max of the optimized profile [N·m].
    pub peak_after: f64,
    /// BFGS iterations (line searches that succeeded).
    pub iterations: usize,
    /// Objective-and-gradient evaluations.
    pub evaluations: usize,
    /// Whether the search converged: the gradient test was met or the quasi-Newton model
    /// promised a further decrease below 1e-14 of T_RMS (below 1e-11 if no step could be
    /// found any more); `false` after `max_iterations` or when the search got stuck.
    pub converged: bool,
    /// Where the optimized profile moves against its direction, if anywhere (the mechanism
    /// would reverse inside the stroke); `None` for a monotonic profile.
    pub reversal: Option<Reversal>,
}

impl Optimized {
    /// Whether the optimized profile moves monotonically (no reversal inside the stroke).
    #[must_use]
    pub fn is_monotonic(&self) -> bool {
        self.reversal.is_none()
    }

    /// Relative change of T_RMS, (after − before)/before: −0.371 is a 37.1 % reduction.
    #[must_use]
    pub fn rms_change(&self) -> f64 {
        self.rms_after / self.rms_before - 1.0
    }

    /// Relative change of T_max, (after − before)/before.
    #[must_use]
    pub fn peak_change(&self) -> f64 {
        self.peak_after / self.peak_before - 1.0
    }
}

/// Why an optimization could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// A setting broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The degree or start profile is invalid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The torque problem could not be set up or evaluated.
    #[error(transparent)]
    Torque(#[from] TorqueError),
}

/// Minimises T_RMS of `problem` over the free coefficients of a degree-`degree` profile
/// moving in `direction`, from cheb5.
///
/// # Errors
/// [`OptimizeError::Profile`] if `degree` is outside 5..=[`MAX_DEGREE`],
/// [`OptimizeError::Invalid`] for bad options, [`OptimizeError::Torque`] if the quadrature
/// of the start or the result does not converge.
pub fn optimize(
    problem: &TorqueProblem,
    direction: Direction,
    degree: usize,
    options: &OptimizeOptions,
) -> Result<Optimized, OptimizeError> {
    optimize_from(
        problem,
        &Chebyshev::with_degree(direction, degree)?,
        options,
    )
}

/// Minimises T_RMS of `problem` over the free coefficients of `start` (same degree and
/// direction), from `start`: for re-optimizing on-line from the previous optimum.
///
/// # Errors
/// As [`optimize`].
pub fn optimize_from(
    problem: &TorqueProblem,
    start: &Chebyshev,
    options: &OptimizeOptions,
) -> Result<Optimized, OptimizeError> {
    check_positive("gradient_tolerance", "> 0", options.gradient_tolerance)?;
    let before = problem.figures(start)?;
    let objective = RmsObjective {
        problem: *problem,
        direction: start.direction(),
        free: start.free_coefficients().len(),
    };
    let mut search = Search::new(objective, start.free_coefficients());
    let mut converged = search.run(options);
    let profile_of =
        |search: &Search<RmsObjective>| Chebyshev::new(start.direction(), &search.x[..search.n]);
    let mut profile = profile_of(&search)?;
    let mut after: TorqueFigures = problem.figures(&profile)?;
    // The working rule was chosen for cheb5; make sure it also integrates the optimum.
    while (search.f - after.rms).abs() > RULE_CHECK * after.rms
        && search.objective.problem.quadrature_points() < crate::numerics::MAX_GAUSS_POINTS
    {
        let points = (2 * search.objective.problem.quadrature_points())
            .min(crate::numerics::MAX_GAUSS_POINTS);
        search.objective.problem = search.objective.problem.with_quadrature_points(points)?;
        search.restart();
        converged = search.run(options);
        profile = profile_of(&search)?;
        after = problem.figures(&profile)?;
    }
    Ok(Optimized {
        profile,
        rms_before: before.rms,
        rms_after: after.rms,
        peak_before: before.peak,
        peak_after: after.peak,
        iterations: search.iterations,
        evaluations: search.evaluations,
        converged,
        reversal: profile.reversal(),
    })
}

/// The forward and backward optimum of a whole cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleOptimum {
    /// A → B in t_AB (eq. 11).
    pub forward: Optimized,
    /// B → A in t_BA (eq. 38).
    pub backward: Optimized,
}

/// Optimizes both movements of `cycle` with profiles of degree `degree`.
///
/// # Errors
/// As [`TorqueProblem::for_cycle`] and [`optimize`].
pub fn optimize_cycle<L: Load + ?Sized>(
    load: &L,
    rotor_inertia: f64,
    cycle: &CycleTimes,
    degree: usize,
    load_torque: LoadTorque,
    options: &OptimizeOptions,
) -> Result<CycleOptimum, OptimizeError> {
    let run = |direction| -> Result<Optimized, OptimizeError> {
        let problem = TorqueProblem::for_cycle(load, rotor_inertia, cycle, direction, load_torque)?;
        optimize(&problem, direction, degree, options)
    };
    Ok(CycleOptimum {
        forward: run(Direction::Forward)?,
        backward: run(Direction::Backward)?,
    })
}

/// One objective evaluation along the search line: step length, value, slope along it.
#[derive(Debug, Clone, Copy)]
struct LinePoint {
    alpha: f64,
    f: f64,
    slope: f64,
}

/// Most variables a [`Search`] handles: the free coefficients and one more (the movement
/// time of [`constrained::shortest_duration`]).
const MAX_VARIABLES: usize = MAX_FREE + 1;

/// A vector of [`Search`] variables.
type Vector = [f64; MAX_VARIABLES];
/// A matrix of [`Search`] variables.
type Matrix = [[f64; MAX_VARIABLES]; MAX_VARIABLES];

/// A function [`Search`] minimises: smooth (C¹ at least) in up to [`MAX_VARIABLES`]
/// variables.
trait Objective {
    /// How many variables.
    fn dimension(&self) -> usize;
    /// The value at `x` (`dimension()` entries) with its gradient written into `g`;
    /// +∞ (or NaN) where it is not defined.
    fn value_and_gradient(&self, x: &[f64], g: &mut [f64]) -> f64;
    /// A positive definite curvature estimate at `x` into `out[..n][..n]` (the start of
    /// the inverse Hessian); `false` if there is none.
    fn curvature(&self, x: &[f64], out: &mut Matrix) -> bool;
}

/// T_RMS of a [`TorqueProblem`] over the free coefficients of a profile.
#[derive(Debug, Clone, Copy)]
struct RmsObjective {
    problem: TorqueProblem,
    direction: Direction,
    free: usize,
}

impl Objective for RmsObjective {
    fn dimension(&self) -> usize {
        self.free
    }

    fn value_and_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        match Chebyshev::new(self.direction, &x[..self.free]) {
            Ok(profile) => self.problem.rms_and_gradient(&profile, g),
            Err(_) => f64::INFINITY,
        }
    }

    fn curvature(&self, x: &[f64], out: &mut Matrix) -> bool {
        match Chebyshev::new(self.direction, &x[..self.free]) {
            Ok(profile) => {
                self.problem.gauss_newton(&profile, out);
                true
            }
            Err(_) => false,
        }
    }
}

/// BFGS state, all fixed-size.
struct Search<O> {
    objective: O,
    n: usize,
    x: Vector,
    g: Vector,
    f: f64,
    /// Inverse Hessian approximation.
    h: Matrix,
    /// Whether `h` still awaits its initial scaling (N&W eq. 6.20).
    fresh: bool,
    iterations: usize,
    evaluations: usize,
    /// Trial point of the line search and its gradient.
    xt: Vector,
    gt: Vector,
}

impl<O: Objective> Search<O> {
    fn new(objective: O, start: &[f64]) -> Self {
        let n = objective.dimension();
        let mut x = [0.0; MAX_VARIABLES];
        x[..n].copy_from_slice(&start[..n]);
        let mut search = Self {
            objective,
            n,
            x,
            g: [0.0; MAX_VARIABLES],
            f: 0.0,
            h: [[0.0; MAX_VARIABLES]; MAX_VARIABLES],
            fresh: true,
            iterations: 0,
            evaluations: 0,
            xt: [0.0; MAX_VARIABLES],
            gt: [0.0; MAX_VARIABLES],
        };
        search.restart();
        search
    }

    /// Re-evaluates at the current point and starts the inverse Hessian afresh from the
    /// inverse of the objective's curvature estimate there (the identity if there is none).
    fn restart(&mut self) {
        let x = self.x;
        let mut g = [0.0; MAX_VARIABLES];
        self.f = self.evaluate(&x, &mut g);
        self.g = g;
        self.reset_hessian();
        let mut curvature = [[0.0; MAX_VARIABLES]; MAX_VARIABLES];
        if self.objective.curvature(&x[..self.n], &mut curvature)
            && let Some(inverse) = crate::numerics::cholesky_inverse(&curvature, self.n)
        {
            self.h = inverse;
            self.fresh = false;
        }
    }

    fn reset_hessian(&mut self) {
        self.h = [[0.0; MAX_VARIABLES]; MAX_VARIABLES];
        for i in 0..self.n {
            self.h[i][i] = 1.0;
        }
        self.fresh = true;
    }

    /// The objective and its gradient at `x`; +∞ where it is not finite.
    fn evaluate(&mut self, x: &Vector, g: &mut Vector) -> f64 {
        self.evaluations += 1;
        let f = self
            .objective
            .value_and_gradient(&x[..self.n], &mut g[..self.n]);
        if f.is_finite() { f } else { f64::INFINITY }
    }

    /// Runs BFGS iterations; true if the gradient test was met.
    fn run(&mut self, options: &OptimizeOptions) -> bool {
        let n = self.n;
        for _ in 0..options.max_iterations {
            let g_max = self.g[..n].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if g_max <= options.gradient_tolerance * self.f {
                return true;
            }
            // Search direction p = −H g, steepest descent if that is not downhill.
            let mut p = [0.0; MAX_VARIABLES];
            for (i, pi) in p.iter_mut().enumerate().take(n) {
                *pi = -(0..n).map(|j| self.h[i][j] * self.g[j]).sum::<f64>();
            }
            let mut slope = dot(&p[..n], &self.g[..n]);
            if slope.is_nan() || slope >= 0.0 {
                self.reset_hessian();
                for (pi, gi) in p.iter_mut().zip(&self.g).take(n) {
                    *pi = -gi;
                }
                slope = dot(&p[..n], &self.g[..n]);
            }
            if -slope <= ROUNDING_DECREASE * self.f {
                return true;
            }
            // First step: where the linear model would reach T_RMS = 0 (a lower bound);
            // afterwards the quasi-Newton step itself.
            let alpha1 = if self.fresh {
                (self.f / -slope).min(1.0)
            } else {
                1.0
            };
            let Some(ft) = self.line_search(&p, slope, alpha1) else {
                // No step decreases T_RMS any more: at the optimum to rounding if the
                // model promised little, stuck otherwise.
                return -slope <= 1e3 * ROUNDING_DECREASE * self.f;
            };
            let (mut s, mut y) = ([0.0; MAX_VARIABLES], [0.0; MAX_VARIABLES]);
            for i in 0..n {
                s[i] = self.xt[i] - self.x[i];
                y[i] = self.gt[i] - self.g[i];
            }
            self.update_hessian(&s, &y);
            self.x = self.xt;
            self.g = self.gt;
            self.f = ft;
            self.iterations += 1;
        }
        false
    }

    /// The BFGS update of the inverse Hessian (N&W eq. 6.17), skipped unless the
    /// curvature condition sᵀy > 0 holds; the first one is preceded by the scaling
    /// H₀ = (sᵀy / yᵀy) I (eq. 6.20).
    fn update_hessian(&mut self, s: &Vector, y: &Vector) {
        let n = self.n;
        let sy = dot(&s[..n], &y[..n]);
        let yy = dot(&y[..n], &y[..n]);
        if sy.is_nan() || sy <= f64::EPSILON * crate::math::sqrt(dot(&s[..n], &s[..n]) * yy) {
            return;
        }
        if self.fresh {
            self.reset_hessian();
            for i in 0..n {
                self.h[i][i] = sy / yy;
            }
            self.fresh = false;
        }
        let rho = 1.0 / sy;
        let mut hy = [0.0; MAX_VARIABLES];
        for (i, v) in hy.iter_mut().enumerate().take(n) {
            *v = (0..n).map(|j| self.h[i][j] * y[j]).sum();
        }
        let yhy = dot(&y[..n], &hy[..n]);
        let k = rho * rho * yhy + rho;
        for i in 0..n {
            for j in 0..n {
                self.h[i][j] += k * s[i] * s[j] - rho * (s[i] * hy[j] + hy[i] * s[j]);
            }
        }
    }

    /// Evaluates at x + α p into the trial buffers.
    fn line_point(&mut self, p: &Vector, alpha: f64) -> LinePoint {
        let mut xt = [0.0; MAX_VARIABLES];
        for i in 0..self.n {
            xt[i] = self.x[i] + alpha * p[i];
        }
        let mut gt = [0.0; MAX_VARIABLES];
        let f = self.evaluate(&xt, &mut gt);
        self.xt = xt;
        self.gt = gt;
        LinePoint {
            alpha,
            f,
            slope: dot(&gt[..self.n], &p[..self.n]),
        }
    }

    /// A step satisfying the strong Wolfe conditions (N&W Alg. 3.5): its value, with the
    /// point and gradient left in `xt`, `gt`; `None` if there is none to be found (at the
    /// optimum to rounding).
    fn line_search(&mut self, p: &Vector, slope0: f64, alpha1: f64) -> Option<f64> {
        let (f0, d0) = (self.f, slope0);
        let mut prev = LinePoint {
            alpha: 0.0,
            f: f0,
            slope: d0,
        };
        let mut alpha = alpha1;
        let mut used = 0;
        while used < MAX_LINE_EVALUATIONS {
            let cur = self.line_point(p, alpha);
            used += 1;
            if !sufficient_decrease(cur, f0, d0) || (used > 1 && cur.f >= prev.f) {
                return self.zoom(p, f0, d0, prev, cur, used);
            }
            if cur.slope.abs() <= -C2 * d0 {
                return Some(cur.f);
            }
            if cur.slope >= 0.0 {
                return self.zoom(p, f0, d0, cur, prev, used);
            }
            prev = cur;
            alpha *= 4.0;
        }
        None
    }

    /// Shrinks a bracket [lo, hi] that contains a strong-Wolfe step (N&W Alg. 3.6), with
    /// safeguarded cubic interpolation.
    fn zoom(
        &mut self,
        p: &Vector,
        f0: f64,
        d0: f64,
        mut lo: LinePoint,
        mut hi: LinePoint,
        mut used: usize,
    ) -> Option<f64> {
        while used < MAX_LINE_EVALUATIONS {
            let width = (hi.alpha - lo.alpha).abs();
            if width <= f64::EPSILON * lo.alpha.abs().max(hi.alpha.abs()) {
                break;
            }
            let alpha = cubic_step(lo, hi);
            let cur = self.line_point(p, alpha);
            used += 1;
            if !sufficient_decrease(cur, f0, d0) || cur.f >= lo.f {
                hi = cur;
            } else {
                if cur.slope.abs() <= -C2 * d0 {
                    return Some(cur.f);
                }
                if cur.slope * (hi.alpha - lo.alpha) >= 0.0 {
                    hi = lo;
                }
                lo = cur;
            }
        }
        // The bracket collapsed: accept its low end if it is a decrease at all.
        if lo.alpha > 0.0 && lo.f < f0 {
            let cur = self.line_point(p, lo.alpha);
            return Some(cur.f);
        }
        None
    }
}

/// The minimiser of the cubic through two line points (values and slopes), kept at least
/// a tenth of the bracket away from its ends; bisection if the cubic is unusable.
fn cubic_step(a: LinePoint, b: LinePoint) -> f64 {
    let (lo, hi) = if a.alpha < b.alpha {
        (a.alpha, b.alpha)
    } else {
        (b.alpha, a.alpha)
    };
    let margin = 0.1 * (hi - lo);
    let bisect = 0.5 * (lo + hi);
    if !(a.f.is_finite() && b.f.is_finite() && a.slope.is_finite() && b.slope.is_finite()) {
        return bisect;
    }
    // N&W eq. (3.59).
    let d1 = a.slope + b.slope - 3.0 * (a.f - b.f) / (a.alpha - b.alpha);
    let disc = d1 * d1 - a.slope * b.slope;
    if disc.is_nan() || disc < 0.0 {
        return bisect;
    }
    let d2 = (b.alpha - a.alpha).signum() * crate::math::sqrt(disc);
    let t = b.alpha - (b.alpha - a.alpha) * (b.slope + d2 - d1) / (b.slope - a.slope + 2.0 * d2);
    if t.is_finite() {
        t.clamp(lo + margin, hi - margin)
    } else {
        bisect
    }
}

/// The Armijo condition f(α) ≤ f(0) + c₁ α f'(0); false for a NaN value.
fn sufficient_decrease(point: LinePoint, f0: f64, d0: f64) -> bool {
    point.f <= f0 + C1 * point.alpha * d0
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests;

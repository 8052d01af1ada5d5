//! Motor torque along a profile with the one-mass model, its RMS and peak, and the
//! gradient of the RMS with respect to a Chebyshev profile's free coefficients
//! (on-line optimization paper §2.3, eq. 9–11 and 38; SPEC §2).
//!
//! One-mass model (eq. 9): T = T_l(θ) + ½ dJ/dθ θ̇² + J(θ) θ̈ with J = J_r + J_l(θ). On the
//! scaled axes of [`crate::profile`] (θ = (Δθ/2)(φ + 1), t = (T_m/2)(x + 1), T_m the
//! movement time) it reads (eq. 10, here with the load torque kept)
//!
//! T(x) = T_l(φ) + c (dJ/dφ φ'² + 2 J φ''),  c = Δθ / T_m²,  dJ/dφ = (Δθ/2) dJ/dθ,
//!
//! and T_RMS = sqrt(½ ∫₋₁¹ T² dx) (eq. 11), the RMS over the movement time. The backward
//! movement uses t_BA for T_m (eq. 38). The paper neglects T_l; [`LoadTorque`] chooses.
//!
//! [`TorqueProblem`] is the optimizer's objective. It replaces J, dJ/dφ and T_l once by
//! Chebyshev series in φ over the stroke (see [`TorqueProblem::new`] for why), integrates
//! with a fixed Gauss–Legendre rule and returns T_RMS with its analytic gradient.
//! [`rms_and_peak`] evaluates any [`MotionLaw`] directly from the load model instead, in
//! physical time (eq. 9): slower, but independent of the series, and it accepts laws
//! with segment joins.

use crate::error::{InvalidValue, check_positive};
use crate::load::{Load, LoadError, check_motion};
use crate::machine::CycleTimes;
use crate::math::sqrt;
use crate::numerics::{ChebyshevFit, GaussLegendre, MAX_GAUSS_POINTS, clenshaw, maximize};
use crate::profile::{Chebyshev, Direction, MAX_DEGREE, MotionLaw, Movement, ProfileError};

/// Whether the load torque T_l(θ) enters the torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadTorque {
    /// Leave T_l out, as the paper does (eq. 10): right when inertial forces dominate.
    Neglect,
    /// Include T_l from [`Load::torque`] (gravity, process forces).
    Include,
}

/// T_RMS and T_max of one movement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueFigures {
    /// T_RMS over the movement time [N·m] (eq. 11), quadrature converged to ≤ 1e-10
    /// relative.
    pub rms: f64,
    /// T_max = max |T| over the movement [N·m], the refined true peak.
    pub peak: f64,
    /// Time of the peak from the start of the movement [s].
    pub peak_time: f64,
}

/// Why a torque evaluation could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TorqueError {
    /// A value broke its rule (duration, stroke, rotor inertia).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The load cannot carry the motion (domain, inertia ≤ 0, not finite).
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The profile is invalid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The RMS quadrature did not settle (a load model with a singularity on the stroke).
    #[error("the RMS torque quadrature did not converge: last relative change {relative_change:e}")]
    NotConverged {
        /// Relative change between the last two refinements.
        relative_change: f64,
    },
}

/// Relative tolerance of the Chebyshev series of J, dJ/dφ and T_l.
const FIT_TOLERANCE: f64 = 1e-13;
/// Two successive quadrature refinements agreeing to this (relative) count as converged;
/// geometric convergence makes the finer one's error far smaller, so T_RMS is well inside
/// the 1e-9 target.
const QUADRATURE_TOLERANCE: f64 = 1e-10;
/// Gauss–Legendre point counts tried in turn for one interval.
const LADDER: [usize; 7] = [16, 24, 32, 48, 64, 96, 128];
/// Beyond the ladder, each interval is split into up to this many pieces of 128 points.
const MAX_PIECES: usize = 16;
/// Abscissa tolerance of the peak refinement (scaled time): the peak value is then exact to
/// ~|T''|·1e-22, i.e. to rounding.
const PEAK_X_TOLERANCE: f64 = 1e-11;

/// The torque objective of one movement (stroke, time, load) for Chebyshev profiles.
///
/// ```
/// use ferrocam::profile::{Chebyshev, Direction};
/// use ferrocam::torque::{LoadTorque, TorqueProblem};
/// let (load, axis, cycle) = (ferrocam::reference::load(), ferrocam::reference::axis(),
///     ferrocam::reference::cycle());
/// let problem = TorqueProblem::for_cycle(&load, axis.rotor_inertia, &cycle,
///     Direction::Forward, LoadTorque::Neglect)?;
/// let figures = problem.figures(&Chebyshev::cheb5(Direction::Forward))?;
/// // SPEC §4: cheb5 forward needs 21.299 N·m RMS and 38.099 N·m peak.
/// assert!((figures.rms - 21.299).abs() < 0.01 && (figures.peak - 38.099).abs() < 0.01);
/// # Ok::<(), ferrocam::torque::TorqueError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueProblem {
    stroke: f64,
    duration: f64,
    /// c = Δθ / T_m² [rad/s²].
    scale: f64,
    /// J(φ) = J_r + J_l [kg·m²].
    inertia: ChebyshevFit,
    /// dJ/dφ [kg·m²]; its derivative gives d²J/dφ² for the gradient.
    slope: ChebyshevFit,
    /// T_l(φ) [N·m], zero when neglected.
    load_torque: ChebyshevFit,
    /// p_0..p_5 per unit of each free coefficient p_m (index m).
    corrections: [[f64; 6]; MAX_DEGREE + 1],
    rule: GaussLegendre,
}

impl TorqueProblem {
    /// The objective for a movement over `stroke` Δθ [rad] (θ from A) in `duration` T_m
    /// [s] with rotor inertia `rotor_inertia` J_r [kg·m²] and `load`.
    ///
    /// J, dJ/dφ and T_l are sampled once and replaced by Chebyshev series in φ, each to
    /// 1e-13 of its scale (degree doubled up to 256). Why: the [`Load`] trait gives J_l and
    /// dJ_l/dθ but not d²J_l/dθ², which the analytic gradient needs (the d²J/dφ² term of
    /// SPEC §2); differentiating the series of dJ/dφ gives it consistently, so the gradient
    /// is the exact gradient of the objective that is minimised. A smooth load (slider-crank,
    /// polynomial) needs a few dozen coefficients, and evaluating them is cheaper than the
    /// mechanism's trigonometry at every quadrature node. For a load of limited smoothness
    /// (a spline table) the series converge slowly; [`TorqueProblem::model_error`] then says
    /// how far the series are off, and [`rms_and_peak`] evaluates the load directly.
    ///
    /// The Gauss–Legendre rule used by [`TorqueProblem::rms_and_gradient`] is the smallest
    /// that integrates the cheb5 movement to 1e-10; the optimizer re-checks it for its
    /// result.
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] if `stroke` or `duration` is not finite and > 0 or
    /// `rotor_inertia` is negative; [`TorqueError::Load`] if the load is not defined over
    /// the stroke or J_r + J_l ≤ 0 somewhere on it (named by position).
    pub fn new<L: Load + ?Sized>(
        load: &L,
        rotor_inertia: f64,
        stroke: f64,
        duration: f64,
        load_torque: LoadTorque,
    ) -> Result<Self, TorqueError> {
        check_positive("stroke", "> 0 rad", stroke)?;
        check_positive("duration", "> 0 s", duration)?;
        check_motion(load, rotor_inertia, 0.0, stroke)?;
        let include = load_torque == LoadTorque::Include;
        let half = 0.5 * stroke;
        let [inertia, slope, load_torque] = ChebyshevFit::fit_many(
            |phi| {
                let theta = half * (phi + 1.0);
                let (j, dj) = load.inertia(theta);
                let tl = if include { load.torque(theta) } else { 0.0 };
                [rotor_inertia + j, half * dj, tl]
            },
            FIT_TOLERANCE,
        );
        let mut corrections = [[0.0; 6]; MAX_DEGREE + 1];
        for (m, c) in corrections.iter_mut().enumerate().skip(6) {
            *c = crate::profile::constraint_correction(m);
        }
        let mut problem = Self {
            stroke,
            duration,
            scale: stroke / (duration * duration),
            inertia,
            slope,
            load_torque,
            corrections,
            rule: GaussLegendre::new(LADDER[0])?,
        };
        let cheb5 = Chebyshev::cheb5(Direction::Forward);
        let points = converged_mean_square(|x| problem.torque_at(&cheb5, x), &[])?.1;
        problem.rule = GaussLegendre::new(points.min(MAX_GAUSS_POINTS))?;
        Ok(problem)
    }

    /// The objective for the forward (t_AB, eq. 11) or backward (t_BA, eq. 38) movement of
    /// `cycle`. See [`TorqueProblem::new`].
    ///
    /// # Errors
    /// As [`TorqueProblem::new`], and [`TorqueError::Invalid`] if `cycle` does not validate.
    pub fn for_cycle<L: Load + ?Sized>(
        load: &L,
        rotor_inertia: f64,
        cycle: &CycleTimes,
        direction: Direction,
        load_torque: LoadTorque,
    ) -> Result<Self, TorqueError> {
        cycle.validate()?;
        let duration = match direction {
            Direction::Forward => cycle.t_ab,
            Direction::Backward => cycle.t_ba,
        };
        Self::new(load, rotor_inertia, cycle.stroke, duration, load_torque)
    }

    /// Motor torque T [N·m] at scaled time `x` of `law` (eq. 9 on the scaled axes).
    #[must_use]
    pub fn torque_at(&self, law: &impl MotionLaw, x: f64) -> f64 {
        let k = law.evaluate(x);
        let [j] = clenshaw::<1>(self.inertia.coefficients(), k.position);
        let [dj] = clenshaw::<1>(self.slope.coefficients(), k.position);
        let [tl] = clenshaw::<1>(self.load_torque.coefficients(), k.position);
        tl + self.scale * (dj * k.velocity * k.velocity + 2.0 * j * k.acceleration)
    }

    /// T_RMS [N·m] of `profile` with the working Gauss–Legendre rule, and its gradient
    /// ∂T_RMS/∂p_m for the free coefficients p_6..p_n written into `gradient` (as many as
    /// both have; extra entries are left alone).
    ///
    /// With h_m = ∂φ/∂p_m = T_m + Σ_j c_j(m) T_j (the end conditions keep holding),
    /// ∂T/∂p_m = c (J_φφ h_m φ'² + 2 J_φ φ' h_m' + 2 J_φ h_m φ'' + 2 J h_m'') + T_l,φ h_m and
    /// ∂T_RMS/∂p_m = ∫ T ∂T/∂p_m dx / (2 T_RMS) (SPEC §2). The sum over nodes is gathered
    /// per Chebyshev index first, so the cost is one pass over the nodes whatever n is.
    pub fn rms_and_gradient(&self, profile: &Chebyshev, gradient: &mut [f64]) -> f64 {
        let n = profile.degree();
        let p = profile.coefficients();
        let c = self.scale;
        // u_i = Σ_k w_k T_k (A_k T_i + B_k T_i' + C_k T_i''), with ∂T/∂p_m = A h + B h' + C h''.
        let mut u = [0.0; MAX_DEGREE + 1];
        let mut sum_sq = 0.0;
        for (&x, &w) in self.rule.nodes().iter().zip(self.rule.weights()) {
            let (mut t, mut t1, mut t2) = (
                [0.0; MAX_DEGREE + 1],
                [0.0; MAX_DEGREE + 1],
                [0.0; MAX_DEGREE + 1],
            );
            t[0] = 1.0;
            t[1] = x;
            t1[1] = 1.0;
            for i in 1..n {
                t[i + 1] = 2.0 * x * t[i] - t[i - 1];
                t1[i + 1] = 2.0 * t[i] + 2.0 * x * t1[i] - t1[i - 1];
                t2[i + 1] = 4.0 * t1[i] + 2.0 * x * t2[i] - t2[i - 1];
            }
            let (mut phi, mut d1, mut d2) = (0.0, 0.0, 0.0);
            for i in 0..=n {
                phi += p[i] * t[i];
                d1 += p[i] * t1[i];
                d2 += p[i] * t2[i];
            }
            // ∂T/∂φ needs the derivative of the series of J itself (the dJ/dφ series equals
            // it only on the stroke): then the gradient is exact for the computed objective
            // even where a trial profile leaves the stroke.
            let [j, j_phi] = clenshaw::<2>(self.inertia.coefficients(), phi);
            let [dj, ddj] = clenshaw::<2>(self.slope.coefficients(), phi);
            let [tl, dtl] = clenshaw::<2>(self.load_torque.coefficients(), phi);
            let torque = tl + c * (dj * d1 * d1 + 2.0 * j * d2);
            sum_sq += w * torque * torque;
            let wt = w * torque;
            let a = wt * (c * (ddj * d1 * d1 + 2.0 * j_phi * d2) + dtl);
            let b = wt * 2.0 * c * dj * d1;
            let cc = wt * 2.0 * c * j;
            for i in 0..=n {
                u[i] += a * t[i] + b * t1[i] + cc * t2[i];
            }
        }
        let rms = sqrt(0.5 * sum_sq);
        let inv = if rms > 0.0 { 0.5 / rms } else { 0.0 };
        for (g, m) in gradient.iter_mut().zip(6..=n) {
            let corr = &self.corrections[m];
            let low: f64 = corr.iter().zip(&u[..6]).map(|(c, u)| c * u).sum();
            *g = (u[m] + low) * inv;
        }
        rms
    }

    /// The Gauss–Newton approximation of the Hessian of T_RMS by the free coefficients,
    /// G_mk = ½ ∫ ∂T/∂p_m ∂T/∂p_k dx / T_RMS (the curvature of the least-squares form of
    /// eq. 11 without the residual terms), written into `out[..d][..d]`, d = n − 5.
    /// Positive definite; the optimizer starts BFGS from its inverse, which takes the
    /// m⁴ growth of ∂T/∂p_m out of the conditioning.
    pub(crate) fn gauss_newton(
        &self,
        profile: &Chebyshev,
        out: &mut [[f64; MAX_DEGREE - 5]; MAX_DEGREE - 5],
    ) {
        let n = profile.degree();
        let d = n - 5;
        let p = profile.coefficients();
        let c = self.scale;
        for row in out.iter_mut().take(d) {
            row[..d].fill(0.0);
        }
        let mut sum_sq = 0.0;
        for (&x, &w) in self.rule.nodes().iter().zip(self.rule.weights()) {
            let [phi, d1, d2] = clenshaw::<3>(p, x);
            let [j, j_phi] = clenshaw::<2>(self.inertia.coefficients(), phi);
            let [dj, ddj] = clenshaw::<2>(self.slope.coefficients(), phi);
            let [tl, dtl] = clenshaw::<2>(self.load_torque.coefficients(), phi);
            let torque = tl + c * (dj * d1 * d1 + 2.0 * j * d2);
            sum_sq += w * torque * torque;
            let a = c * (ddj * d1 * d1 + 2.0 * j_phi * d2) + dtl;
            let b = 2.0 * c * dj * d1;
            let cc = 2.0 * c * j;
            // ∂T/∂p_m = a h_m + b h_m' + c h_m'' with h_m = T_m + Σ_j c_j(m) T_j.
            let mut basis = [0.0; MAX_DEGREE + 1];
            let mut dt = [0.0; MAX_DEGREE - 5];
            for (k, m) in (6..=n).enumerate() {
                basis[..6].copy_from_slice(&self.corrections[m]);
                basis[m] = 1.0;
                let [h, h1, h2] = clenshaw::<3>(&basis[..=m], x);
                basis[m] = 0.0;
                dt[k] = a * h + b * h1 + cc * h2;
            }
            for r in 0..d {
                for s in 0..d {
                    out[r][s] += 0.5 * w * dt[r] * dt[s];
                }
            }
        }
        let rms = sqrt(0.5 * sum_sq);
        let inv = if rms > 0.0 { 1.0 / rms } else { 0.0 };
        for row in out.iter_mut().take(d) {
            for v in &mut row[..d] {
                *v *= inv;
            }
        }
    }

    /// T_RMS with the quadrature refined until converged (≤ 1e-10 relative) and the true
    /// T_max (the largest |T| of a fine grid's local maxima, each refined by Brent's method)
    /// of any law, from the series model.
    ///
    /// # Errors
    /// [`TorqueError::NotConverged`] if the quadrature does not settle.
    pub fn figures(&self, law: &impl MotionLaw) -> Result<TorqueFigures, TorqueError> {
        let torque = |x: f64| self.torque_at(law, x);
        let (mean_square, _) = converged_mean_square(torque, law.breakpoints())?;
        let (peak, x) = true_peak(torque, law.breakpoints());
        Ok(TorqueFigures {
            rms: sqrt(mean_square),
            peak,
            peak_time: 0.5 * self.duration * (x + 1.0),
        })
    }

    /// Number of points of the working Gauss–Legendre rule.
    #[must_use]
    pub fn quadrature_points(&self) -> usize {
        self.rule.len()
    }

    /// The same problem with a `points`-point working rule (1..=128).
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] if `points` is out of range.
    pub fn with_quadrature_points(mut self, points: usize) -> Result<Self, TorqueError> {
        self.rule = GaussLegendre::new(points)?;
        Ok(self)
    }

    /// The largest estimated relative error of the series of J, dJ/dφ and T_l (≤ 1e-13
    /// for smooth loads).
    #[must_use]
    pub fn model_error(&self) -> f64 {
        [self.inertia, self.slope, self.load_torque]
            .iter()
            .map(|f| {
                let s = f.scale();
                if s > 0.0 { f.error_estimate() / s } else { 0.0 }
            })
            .fold(0.0, f64::max)
    }

    /// Movement time T_m [s].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Stroke Δθ [rad].
    #[must_use]
    pub fn stroke(&self) -> f64 {
        self.stroke
    }
}

/// T_RMS and the true T_max of `movement` computed directly from `load` with eq. (9) in
/// physical time, T = T_l(θ) + ½ dJ_l/dθ θ̇² + (J_r + J_l) θ̈, for any law (classic laws
/// included: the quadrature splits at their joins).
///
/// ```
/// use ferrocam::profile::{ClassicLaw, ClassicShape, Direction, Movement};
/// use ferrocam::torque::{LoadTorque, rms_and_peak};
/// let law = ClassicLaw::new(ClassicShape::Trapezoidal, Direction::Forward);
/// let movement = Movement::new(law, ferrocam::reference::STROKE, 0.07375)?;
/// let f = rms_and_peak(&ferrocam::reference::load(), 0.0032, &movement, LoadTorque::Neglect)?;
/// assert!(f.rms > 0.0 && f.peak >= f.rms);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`TorqueError::Load`] if the load cannot carry the movement, [`TorqueError::NotConverged`]
/// if the quadrature does not settle.
pub fn rms_and_peak<L: Load + ?Sized, M: MotionLaw>(
    load: &L,
    rotor_inertia: f64,
    movement: &Movement<M>,
    load_torque: LoadTorque,
) -> Result<TorqueFigures, TorqueError> {
    check_motion(load, rotor_inertia, 0.0, movement.stroke())?;
    let duration = movement.duration();
    let torque = |x: f64| {
        let k = movement.at(0.5 * duration * (x + 1.0));
        let (j, dj) = load.inertia(k.position);
        let tl = match load_torque {
            LoadTorque::Include => load.torque(k.position),
            LoadTorque::Neglect => 0.0,
        };
        tl + 0.5 * dj * k.velocity * k.velocity + (rotor_inertia + j) * k.acceleration
    };
    let breaks = movement.law().breakpoints();
    let (mean_square, _) = converged_mean_square(torque, breaks)?;
    let (peak, x) = true_peak(torque, breaks);
    Ok(TorqueFigures {
        rms: sqrt(mean_square),
        peak,
        peak_time: 0.5 * duration * (x + 1.0),
    })
}

/// Intervals of [−1, 1] split at `breaks`, as (start, end) pairs; at most 8 joins are used.
fn segments(breaks: &[f64]) -> ([(f64, f64); 9], usize) {
    let mut out = [(0.0, 0.0); 9];
    let mut count = 0;
    let mut start = -1.0;
    for &b in breaks.iter().filter(|b| **b > -1.0 && **b < 1.0).take(8) {
        out[count] = (start, b);
        count += 1;
        start = b;
    }
    out[count] = (start, 1.0);
    (out, count + 1)
}

/// ½ ∫₋₁¹ f² dx, the mean square over the movement, with Gauss–Legendre rules of growing
/// size on each segment (then composite rules) until two refinements agree to
/// [`QUADRATURE_TOLERANCE`]; also returns the point count per segment piece at which the
/// coarser of the two already agreed.
fn converged_mean_square(
    f: impl Fn(f64) -> f64,
    breaks: &[f64],
) -> Result<(f64, usize), TorqueError> {
    let (segs, count) = segments(breaks);
    let estimate = |rule: &GaussLegendre, pieces: usize| -> f64 {
        let mut total = 0.0;
        for &(a, b) in &segs[..count] {
            let h = (b - a) / pieces as f64;
            for k in 0..pieces {
                let lo = a + h * k as f64;
                total += rule.integrate(lo, lo + h, |x| {
                    let v = f(x);
                    v * v
                });
            }
        }
        0.5 * total
    };
    let mut previous: Option<(f64, usize)> = None;
    let mut change = f64::INFINITY;
    let steps = LADDER
        .iter()
        .map(|&k| (k, 1))
        .chain((1..=MAX_PIECES.ilog2()).map(|e| (MAX_GAUSS_POINTS, 1 << e)));
    for (points, pieces) in steps {
        let value = estimate(&GaussLegendre::new(points)?, pieces);
        if let Some((last, last_points)) = previous {
            change = (value - last).abs() / value.abs().max(f64::MIN_POSITIVE);
            if change <= QUADRATURE_TOLERANCE {
                return Ok((value, last_points));
            }
        }
        previous = Some((value, points * pieces));
    }
    Err(TorqueError::NotConverged {
        relative_change: change,
    })
}

/// max |f| on [−1, 1] and where: every local maximum of |f| on a grid of 64 Chebyshev-spaced
/// intervals per segment (ends and joins included) refined by Brent's method. The torque of
/// a rest-to-rest profile has a handful of lobes, each spanning many grid intervals, so
/// every lobe's maximum is bracketed (tested against a 10⁶-point grid).
fn true_peak(f: impl Fn(f64) -> f64, breaks: &[f64]) -> (f64, f64) {
    const GRID: usize = 64;
    let (segs, count) = segments(breaks);
    let mut best = (0.0, -1.0);
    for &(a, b) in &segs[..count] {
        let node = |j: usize| {
            let c = crate::math::cos(core::f64::consts::PI * j as f64 / GRID as f64);
            0.5 * (a + b) - 0.5 * (b - a) * c
        };
        let mag = |x: f64| f(x).abs();
        let (mut prev, mut here) = (f64::NEG_INFINITY, mag(node(0)));
        for j in 0..=GRID {
            let next = if j < GRID {
                mag(node(j + 1))
            } else {
                f64::NEG_INFINITY
            };
            if here >= prev && here >= next {
                let (lo, hi) = (node(j.saturating_sub(1)), node((j + 1).min(GRID)));
                let (x, v) = maximize(mag, lo, hi, PEAK_X_TOLERANCE);
                let (x, v) = if v >= here { (x, v) } else { (node(j), here) };
                if v > best.0 {
                    best = (v, x);
                }
            }
            (prev, here) = (here, next);
        }
    }
    best
}

#[cfg(test)]
mod tests;

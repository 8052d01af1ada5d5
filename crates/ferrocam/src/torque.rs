//! Motor torque along a profile with the one-mass model, its RMS and peak, and the
//! gradient of the RMS with respect to a Chebyshev profile's free coefficients
//! (Vanbecelaere et al. 2022, §2.3, eq. 9–11 and 38).
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).
//!
//! One-mass model (eq. 9): T = T_l(θ) + ½ dJ/dθ θ̇² + J(θ) θ̈ with J = J_r + J_l(θ). On the
//! scaled axes of [`crate::profile`] (θ = (Δθ/2)(φ + 1), t = (T_m/2)(x + 1), T_m the
//! movement time) it reads (eq. 10, here with the load torque kept)
//!
//! T(x) = T_l(φ) + c (dJ/dφ φ'² + 2 J φ''),  c = Δθ / T_m²,  dJ/dφ = (Δθ/2) dJ/dθ,
//!
//! and T_RMS = sqrt(½ ∫₋₁¹ T² dx) (eq. 11), the RMS over the movement time. The backward
//! movement uses t_BA for T_m (eq. 38). Vanbecelaere et al. neglect T_l; [`LoadTorque`] chooses.
//!
//! Through a gear of ratio G (motor angle / load angle; [`TorqueProblem::with_drive`]) the
//! load, its stroke and T_l stay on the load side and the torque is the motor's:
//! T = 2 c G J_r φ'' + (w/G) (T_l + c (dJ_l/dφ φ'² + 2 J_l φ'')), with w = 1/η while the
//! load takes power and w = η while it gives power back ([`crate::sizing::Gear`]); direct
//! drive (G = η = 1) is the formula above.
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
use crate::machine::Gear;
use crate::math::sqrt;
use crate::numerics::{
    ChebyshevFit, GaussLegendre, LANES, MAX_GAUSS_POINTS, clenshaw, clenshaw_lanes, lobatto_points,
};
use crate::profile::{Chebyshev, Direction, Kinematics, MAX_DEGREE, MotionLaw, Movement};

/// Whether the load torque T_l(θ) enters the torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadTorque {
    /// Leave T_l out, as Vanbecelaere et al. 2022 do (eq. 10): right when inertial forces dominate.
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
    /// Time of the peak from the start of the movement \[s\].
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
    /// The RMS quadrature did not settle (a load model with a singularity on the stroke).
    #[error("the RMS torque quadrature did not converge: last relative change {relative_change:e}")]
    NotConverged {
        /// Relative change between the last two refinements.
        relative_change: f64,
    },
    /// The squared torque along the movement is not a finite number: the load's or the
    /// movement's magnitudes overflow `f64` (e.g. an inertia of 1e300 kg·m²).
    #[error(
        "the torque along the movement overflows: its mean square is {mean_square} N²·m² \
         (check the magnitudes of the load and the stroke)"
    )]
    Overflow {
        /// The quadrature's value of the mean square torque [N²·m²].
        mean_square: f64,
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
/// Beyond the ladder, each interval is split into up to this many pieces of 128 points (a
/// spline-table load needs them: its knots leave the torque only C¹ in time).
const MAX_PIECES: usize = 64;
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
/// // The reference mechanism (`ferrocam::reference`): cheb5 forward needs 21.299 N·m RMS and 38.099 N·m peak.
/// assert!((figures.rms - 21.299).abs() < 0.01 && (figures.peak - 38.099).abs() < 0.01);
/// # Ok::<(), ferrocam::torque::TorqueError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueProblem {
    stroke: f64,
    duration: f64,
    /// c = Δθ / T_m² [rad/s²].
    scale: f64,
    /// Rotor inertia J_r [kg·m²] on the motor side.
    rotor_inertia: f64,
    /// The gear between the motor and the load (direct drive unless set).
    gear: Gear,
    /// J_l(φ) [kg·m²], on the load side (without the rotor).
    inertia: ChebyshevFit,
    /// dJ_l/dφ [kg·m²]; its derivative gives d²J/dφ² for the gradient.
    slope: ChebyshevFit,
    /// T_l(φ) [N·m], zero when neglected.
    load_torque: ChebyshevFit,
    /// p_0..p_5 per unit of each free coefficient p_m (index m).
    corrections: [[f64; 6]; MAX_DEGREE + 1],
    /// The working rule of [`TorqueProblem::rms_and_gradient`].
    rule: GaussLegendre,
    /// The next larger rule of the ladder, to confirm the working rule's figures.
    check_rule: GaussLegendre,
}

// The lane loops index several parallel fixed-size arrays at once; indices read best.
#[allow(clippy::needless_range_loop)]
impl TorqueProblem {
    /// The objective for a movement over `stroke` Δθ \[rad\] (θ from A) in `duration` T_m
    /// \[s\] with rotor inertia `rotor_inertia` J_r [kg·m²] and `load`.
    ///
    /// J, dJ/dφ and T_l are sampled once and replaced by Chebyshev series in φ, each to
    /// 1e-13 of its scale (degree doubled up to 256), or to the floor a spline table's
    /// knots allow ([`crate::numerics::ChebyshevFit`]). Why: the [`Load`] trait gives J_l and
    /// dJ_l/dθ but not d²J_l/dθ², which the analytic gradient needs (the d²J/dφ² term of
    /// ∂T/∂p_m, eq. 10 of Vanbecelaere et al. 2022 differentiated); differentiating the series of dJ/dφ gives it consistently, so the gradient
    /// is the exact gradient of the objective that is minimised. A smooth load (slider-crank,
    /// polynomial) needs a few dozen coefficients, and evaluating them is cheaper than the
    /// mechanism's trigonometry at every quadrature node. For a load of limited smoothness
    /// (a spline table: 1.4e-6 for the reference mechanism in 1° steps)
    /// [`TorqueProblem::model_error`] says how far the series are off, and
    /// [`rms_and_peak`] evaluates the load directly.
    ///
    /// The Gauss–Legendre rule used by [`TorqueProblem::rms_and_gradient`] is the smallest
    /// that integrates the cheb5 movement to 1e-10; the optimizer re-checks it for its
    /// result.
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] if `stroke` or `duration` is not finite and > 0 or
    /// `rotor_inertia` is negative; [`TorqueError::Load`] if the load is not defined over
    /// the stroke or J_r + J_l ≤ 0 somewhere on it (named by position);
    /// [`TorqueError::Overflow`] if the torque's square overflows `f64`.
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
                [j, half * dj, tl]
            },
            FIT_TOLERANCE,
        );
        let mut corrections = [[0.0; 6]; MAX_DEGREE + 1];
        for (m, c) in corrections.iter_mut().enumerate().skip(6) {
            *c = crate::profile::constraint_correction(m);
        }
        let problem = Self {
            stroke,
            duration,
            scale: stroke / (duration * duration),
            rotor_inertia,
            gear: Gear::DIRECT,
            inertia,
            slope,
            load_torque,
            corrections,
            rule: GaussLegendre::new(LADDER[0])?,
            check_rule: GaussLegendre::new(LADDER[1])?,
        };
        let cheb5 = Chebyshev::cheb5(Direction::Forward);
        let curve = SeriesCurve {
            problem: &problem,
            law: &cheb5,
        };
        let points = converged_mean_square(&curve, &[], &problem.rule)?.1;
        problem.with_quadrature_points(points.min(MAX_GAUSS_POINTS))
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
        self.motor_torque(tl, j, dj, k.velocity, k.acceleration).0
    }

    /// Motor torque [N·m] from the load-side series values T_l, J_l, dJ_l/dφ and the scaled
    /// velocity and acceleration φ', φ'', and the factor w/G the load-side torque is
    /// reflected with ([`Gear::reflection`]):
    /// T = 2 c G J_r φ'' + (w/G) (T_l + c (dJ_l/dφ φ'² + 2 J_l φ'')).
    fn motor_torque(&self, tl: f64, j: f64, dj: f64, d1: f64, d2: f64) -> (f64, f64) {
        let c = self.scale;
        let load_side = tl + c * (dj * d1 * d1 + 2.0 * j * d2);
        let w = self.gear.reflection(load_side * d1);
        (
            2.0 * c * self.gear.ratio * self.rotor_inertia * d2 + w * load_side,
            w,
        )
    }

    /// [`TorqueProblem::torque_at`] at [`LANES`] points at once.
    fn torque_lanes(&self, law: &impl MotionLaw, x: &[f64; LANES]) -> [f64; LANES] {
        self.torque_and_velocity_lanes(law, x).0
    }

    /// Motor torque [N·m] and scaled velocity φ' of `law` at [`LANES`] scaled times.
    pub(crate) fn torque_and_velocity_lanes(
        &self,
        law: &impl MotionLaw,
        x: &[f64; LANES],
    ) -> ([f64; LANES], [f64; LANES]) {
        let (mut phi, mut d1, mut d2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for (l, k) in law.evaluate_lanes(x).iter().enumerate() {
            (phi[l], d1[l], d2[l]) = (k.position, k.velocity, k.acceleration);
        }
        let [j] = clenshaw_lanes::<1>(self.inertia.coefficients(), &phi);
        let [dj] = clenshaw_lanes::<1>(self.slope.coefficients(), &phi);
        let [tl] = clenshaw_lanes::<1>(self.load_torque.coefficients(), &phi);
        let mut out = [0.0; LANES];
        for l in 0..LANES {
            out[l] = self.motor_torque(tl[l], j[l], dj[l], d1[l], d2[l]).0;
        }
        (out, d1)
    }

    /// T and the factors of ∂T/∂p_m = a h_m + b h_m' + c h_m'' at [`LANES`] nodes of the
    /// working rule from `first` (padding lanes get weight 0), with T_i, T_i', T_i'' there
    /// left in `basis` for i ≤ n.
    fn node_terms(&self, profile: &Chebyshev, first: usize, basis: &mut Basis) -> NodeTerms {
        let (nodes, weights) = (self.rule.nodes(), self.rule.weights());
        let mut x = [0.0; LANES];
        let mut weight = [0.0; LANES];
        for l in 0..LANES {
            if let (Some(&xl), Some(&w)) = (nodes.get(first + l), weights.get(first + l)) {
                x[l] = xl;
                weight[l] = w;
            }
        }
        let mut terms = self.terms_at(profile, &x, basis);
        terms.weight = weight;
        terms
    }

    /// T, φ' and the factors of ∂T/∂p_m at the [`LANES`] scaled times `x` (weights 0),
    /// with T_i, T_i', T_i'' there left in `basis` for i ≤ n.
    fn terms_at(&self, profile: &Chebyshev, x: &[f64; LANES], basis: &mut Basis) -> NodeTerms {
        let n = profile.degree();
        let p = profile.coefficients();
        let c = self.scale;
        let mut terms = NodeTerms {
            x: *x,
            ..NodeTerms::default()
        };
        let x = terms.x;
        let Basis { t, t1, t2 } = basis;
        t[0] = [1.0; LANES];
        t1[0] = [0.0; LANES];
        t2[0] = [0.0; LANES];
        t[1] = x;
        t1[1] = [1.0; LANES];
        t2[1] = [0.0; LANES];
        for i in 1..n {
            for l in 0..LANES {
                t[i + 1][l] = 2.0 * x[l] * t[i][l] - t[i - 1][l];
                t1[i + 1][l] = 2.0 * t[i][l] + 2.0 * x[l] * t1[i][l] - t1[i - 1][l];
                t2[i + 1][l] = 4.0 * t1[i][l] + 2.0 * x[l] * t2[i][l] - t2[i - 1][l];
            }
        }
        let (mut phi, mut d1, mut d2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for i in 0..=n {
            for l in 0..LANES {
                phi[l] += p[i] * t[i][l];
                d1[l] += p[i] * t1[i][l];
                d2[l] += p[i] * t2[i][l];
            }
        }
        // ∂T/∂φ needs the derivative of the series of J itself (the dJ/dφ series equals
        // it only on the stroke): then the gradient is exact for the computed objective
        // even where a trial profile leaves the stroke.
        let [j, j_phi] = clenshaw_lanes::<2>(self.inertia.coefficients(), &phi);
        let [dj, ddj] = clenshaw_lanes::<2>(self.slope.coefficients(), &phi);
        let [tl, dtl] = clenshaw_lanes::<2>(self.load_torque.coefficients(), &phi);
        let rotor = self.gear.ratio * self.rotor_inertia;
        for l in 0..LANES {
            // The reflection factor w/G is constant between the switches of the power
            // flow, so it only scales the load-side derivatives.
            let (torque, w) = self.motor_torque(tl[l], j[l], dj[l], d1[l], d2[l]);
            terms.torque[l] = torque;
            terms.load_torque[l] = w * tl[l];
            terms.velocity[l] = d1[l];
            terms.a[l] = w * (c * (ddj[l] * d1[l] * d1[l] + 2.0 * j_phi[l] * d2[l]) + dtl[l]);
            terms.b[l] = w * 2.0 * c * dj[l] * d1[l];
            terms.c[l] = 2.0 * c * (rotor + w * j[l]);
        }
        terms
    }

    /// T_RMS [N·m] of `profile` with the working Gauss–Legendre rule, and its gradient
    /// ∂T_RMS/∂p_m for the free coefficients p_6..p_n written into `gradient` (as many as
    /// both have; extra entries are left alone).
    ///
    /// With h_m = ∂φ/∂p_m = T_m + Σ_j c_j(m) T_j (the end conditions keep holding),
    /// ∂T/∂p_m = c (J_φφ h_m φ'² + 2 J_φ φ' h_m' + 2 J_φ h_m φ'' + 2 J h_m'') + T_l,φ h_m and
    /// ∂T_RMS/∂p_m = ∫ T ∂T/∂p_m dx / (2 T_RMS) (eq. 10–11 differentiated). The sum over nodes is gathered
    /// per Chebyshev index first, so the cost is one pass over the nodes whatever n is.
    pub fn rms_and_gradient(&self, profile: &Chebyshev, gradient: &mut [f64]) -> f64 {
        let n = profile.degree();
        // u_i = Σ_k w_k T_k (a_k T_i + b_k T_i' + c_k T_i'').
        let mut u = [0.0; MAX_DEGREE + 1];
        let mut sum_sq = 0.0;
        let mut basis = Basis::default();
        for first in (0..self.rule.len()).step_by(LANES) {
            let terms = self.node_terms(profile, first, &mut basis);
            let mut wt = [0.0; LANES];
            for l in 0..LANES {
                sum_sq += terms.weight[l] * terms.torque[l] * terms.torque[l];
                wt[l] = terms.weight[l] * terms.torque[l];
            }
            for (i, ui) in u.iter_mut().enumerate().take(n + 1) {
                let mut acc = 0.0;
                for l in 0..LANES {
                    acc += wt[l]
                        * (terms.a[l] * basis.t[i][l]
                            + terms.b[l] * basis.t1[i][l]
                            + terms.c[l] * basis.t2[i][l]);
                }
                *ui += acc;
            }
        }
        let rms = sqrt(0.5 * sum_sq);
        let inv = if rms > 0.0 { 0.5 / rms } else { 0.0 };
        for (g, m) in gradient.iter_mut().zip(6..=n) {
            let low: f64 = self.corrections[m]
                .iter()
                .zip(&u[..6])
                .map(|(c, u)| c * u)
                .sum();
            *g = (u[m] + low) * inv;
        }
        rms
    }

    /// The Gauss–Newton approximation of the Hessian of T_RMS by the free coefficients,
    /// G_mk = ½ ∫ ∂T/∂p_m ∂T/∂p_k dx / T_RMS (the curvature of the least-squares form of
    /// eq. 11 without the residual terms), written into `out[..d][..d]`, d = n − 5.
    /// Positive definite; the optimizer starts BFGS from its inverse, which takes the
    /// m⁴ growth of ∂T/∂p_m out of the conditioning.
    pub(crate) fn gauss_newton<const N: usize>(
        &self,
        profile: &Chebyshev,
        out: &mut [[f64; N]; N],
    ) {
        let n = profile.degree();
        let d = (n - 5).min(N);
        for row in out.iter_mut().take(d) {
            row[..d].fill(0.0);
        }
        let mut sum_sq = 0.0;
        let mut basis = Basis::default();
        for first in (0..self.rule.len()).step_by(LANES) {
            let terms = self.node_terms(profile, first, &mut basis);
            let mut dt = [[0.0; LANES]; MAX_DEGREE - 5];
            for (k, m) in (6..=n).enumerate() {
                for l in 0..LANES {
                    let [h, h1, h2] = self.free_basis(&basis, m, l);
                    dt[k][l] = terms.a[l] * h + terms.b[l] * h1 + terms.c[l] * h2;
                }
            }
            for l in 0..LANES {
                let w = terms.weight[l];
                sum_sq += w * terms.torque[l] * terms.torque[l];
                for r in 0..d {
                    for s in 0..d {
                        out[r][s] += 0.5 * w * dt[r][l] * dt[s][l];
                    }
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
    /// [`TorqueError::NotConverged`] if the quadrature does not settle,
    /// [`TorqueError::Overflow`] if the torque's square overflows.
    pub fn figures(&self, law: &impl MotionLaw) -> Result<TorqueFigures, TorqueError> {
        let curve = SeriesCurve { problem: self, law };
        // A lossy gear leaves a kink where the power flow reverses: split there too.
        let mut joins = [0.0; MAX_JOINS];
        let mut count = 0;
        for &b in law.breakpoints().iter().take(MAX_JOINS) {
            joins[count] = b;
            count += 1;
        }
        if self.gear.efficiency < 1.0 {
            count += self.power_reversals(law, &mut joins[count..]);
        }
        let breaks = &joins[..count];
        // Usually the working rule and the next larger one agree at once; otherwise (or
        // with segment joins) climb the ladder.
        let quick = |rule: &GaussLegendre| 0.5 * integrate_square(&curve, rule, -1.0, 1.0);
        let mut mean_square = f64::NAN;
        if breaks.is_empty() && self.check_rule.len() > self.rule.len() {
            let (coarse, fine) = (quick(&self.rule), quick(&self.check_rule));
            if (fine - coarse).abs() <= QUADRATURE_TOLERANCE * fine.abs() {
                mean_square = fine;
            }
        }
        if mean_square.is_nan() {
            mean_square = converged_mean_square(&curve, breaks, &self.check_rule)?.0;
        }
        let (peak, x) = true_peak(&curve, breaks);
        Ok(TorqueFigures {
            rms: sqrt(mean_square),
            peak,
            peak_time: 0.5 * self.duration * (x + 1.0),
        })
    }

    /// Scaled times where the load-side power T_load φ' changes sign (the reflection
    /// factor of a lossy gear switches there), into `out`: sign changes on a 256-interval
    /// Chebyshev–Lobatto grid, each bisected to 1e-14; returns how many.
    fn power_reversals(&self, law: &impl MotionLaw, out: &mut [f64]) -> usize {
        const GRID: usize = 256;
        let power = |x: f64| {
            let k = law.evaluate(x);
            let [j] = clenshaw::<1>(self.inertia.coefficients(), k.position);
            let [dj] = clenshaw::<1>(self.slope.coefficients(), k.position);
            let [tl] = clenshaw::<1>(self.load_torque.coefficients(), k.position);
            let load_side =
                tl + self.scale * (dj * k.velocity * k.velocity + 2.0 * j * k.acceleration);
            load_side * k.velocity
        };
        let mut xs = [0.0; GRID + 1];
        lobatto_points(GRID, &mut xs);
        let mut found = 0;
        let mut previous = (xs[1], power(xs[1]));
        // The ends (rest, power 0) are left out.
        for &x in &xs[2..GRID] {
            let here = power(x);
            if found < out.len() && here * previous.1 < 0.0 {
                let (mut lo, mut hi) = (previous.0, x);
                let lo_sign = previous.1.signum();
                for _ in 0..60 {
                    if hi - lo <= 1e-14 {
                        break;
                    }
                    let mid = 0.5 * (lo + hi);
                    if power(mid).signum() == lo_sign {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                out[found] = 0.5 * (lo + hi);
                found += 1;
            }
            previous = (x, here);
        }
        found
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
        self.check_rule = match LADDER.iter().find(|&&k| k > points) {
            Some(&next) => GaussLegendre::new(next)?,
            None => self.rule,
        };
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

    /// Movement time T_m \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Stroke Δθ \[rad\] (on the load side when a gear is set).
    #[must_use]
    pub fn stroke(&self) -> f64 {
        self.stroke
    }

    /// The same problem over movement time `duration` T_m \[s\] (the series of the load
    /// are kept: only c = Δθ/T_m² changes).
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] if `duration` is not finite and > 0.
    pub fn with_duration(mut self, duration: f64) -> Result<Self, TorqueError> {
        check_positive("duration", "> 0 s", duration)?;
        self.duration = duration;
        self.scale = self.stroke / (duration * duration);
        Ok(self)
    }

    /// The same load driven by a motor of rotor inertia `rotor_inertia` J_r [kg·m²]
    /// through `gear`: the load, its stroke and T_l stay on the load side, the torque is the
    /// motor's, T = J_r θ̈_m + (w/G) T_load with θ_m = G θ and w from [`Gear::reflection`].
    /// [`TorqueProblem::new`] is this with [`Gear::DIRECT`].
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] if `rotor_inertia` is not finite and > 0 or `gear` does not
    /// validate.
    pub fn with_drive(mut self, rotor_inertia: f64, gear: Gear) -> Result<Self, TorqueError> {
        check_positive("rotor_inertia", "> 0 kg·m²", rotor_inertia)?;
        gear.validate()?;
        self.rotor_inertia = rotor_inertia;
        self.gear = gear;
        Ok(self)
    }

    /// The gear set by [`TorqueProblem::with_drive`].
    #[must_use]
    pub fn gear(&self) -> Gear {
        self.gear
    }

    /// Rotor inertia J_r [kg·m²].
    #[must_use]
    pub fn rotor_inertia(&self) -> f64 {
        self.rotor_inertia
    }

    /// Motor speed [rad/s] per unit of scaled velocity φ': θ̇_m = G Δθ φ' / T_m.
    #[must_use]
    pub fn speed_scale(&self) -> f64 {
        self.gear.ratio * self.stroke / self.duration
    }

    /// Motor torque, its part that scales with 1/T_m² and the scaled velocity φ' at each
    /// scaled time of `x`, with ∂T/∂p_m and ∂φ'/∂p_m (free coefficients p_6..p_n of
    /// `profile`, index m − 6): `each(i, terms, ∂T/∂p, ∂φ'/∂p)` for point `x[i]`. The terms of
    /// pointwise torque and speed constraints.
    pub(crate) fn point_terms(
        &self,
        profile: &Chebyshev,
        x: &[f64],
        mut each: impl FnMut(usize, PointTerm, &[f64], &[f64]),
    ) {
        let free = profile.degree() - 5;
        let mut basis = Basis::default();
        let mut torque_gradient = [0.0; MAX_DEGREE - 5];
        let mut velocity_gradient = [0.0; MAX_DEGREE - 5];
        for first in (0..x.len()).step_by(LANES) {
            let count = LANES.min(x.len() - first);
            let mut lane = [x[first]; LANES];
            lane[..count].copy_from_slice(&x[first..first + count]);
            let terms = self.terms_at(profile, &lane, &mut basis);
            for l in 0..count {
                for (k, m) in (6..=profile.degree()).enumerate() {
                    let [h, h1, h2] = self.free_basis(&basis, m, l);
                    torque_gradient[k] = terms.a[l] * h + terms.b[l] * h1 + terms.c[l] * h2;
                    velocity_gradient[k] = h1;
                }
                let term = PointTerm {
                    torque: terms.torque[l],
                    inertial: terms.torque[l] - terms.load_torque[l],
                    velocity: terms.velocity[l],
                };
                each(
                    first + l,
                    term,
                    &torque_gradient[..free],
                    &velocity_gradient[..free],
                );
            }
        }
    }

    /// h_m = ∂φ/∂p_m = T_m + Σ_j c_j(m) T_j and its first two derivatives at lane `l`.
    fn free_basis(&self, basis: &Basis, m: usize, l: usize) -> [f64; 3] {
        let (mut h, mut h1, mut h2) = (basis.t[m][l], basis.t1[m][l], basis.t2[m][l]);
        for (j, cj) in self.corrections[m].iter().enumerate() {
            h += cj * basis.t[j][l];
            h1 += cj * basis.t1[j][l];
            h2 += cj * basis.t2[j][l];
        }
        [h, h1, h2]
    }
}

/// Motor torque and speed terms at one point ([`TorqueProblem::point_terms`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PointTerm {
    /// Motor torque T [N·m].
    pub(crate) torque: f64,
    /// The part of T that scales with 1/T_m² (all but the reflected load torque) [N·m].
    pub(crate) inertial: f64,
    /// Scaled velocity φ'.
    pub(crate) velocity: f64,
}

/// Motor torque [N·m] of the one-mass model (eq. 9) at one instant,
/// T = T_l(θ) + ½ dJ_l/dθ θ̇² + (J_r + J_l(θ)) θ̈, for rotor inertia `rotor_inertia` J_r
/// [kg·m²] and the motion `k` in physical units (θ from A in rad, θ̇ in rad/s, θ̈ in
/// rad/s²; the jerk is not used). T_l(θ) counts only with [`LoadTorque::Include`].
///
/// This is the torque behind [`rms_and_peak`] and the controller's torque feedforward
/// ([`crate::control::Controller::update`]); a real-time block (no allocation, no `std`).
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::profile::Kinematics;
/// use ferrocam::torque::{LoadTorque, one_mass_torque};
/// let load = ConstantLoad::new(0.002)?.with_torque(1.5)?;
/// let k = Kinematics { position: 0.3, velocity: 4.0, acceleration: 100.0, jerk: 0.0 };
/// // J θ̈ + T_l = (0.003 + 0.002) · 100 + 1.5 (the inertia is constant: no velocity term).
/// let t = one_mass_torque(&load, 0.003, &k, LoadTorque::Include);
/// assert!((t - 2.0).abs() < 1e-12);
/// # Ok::<(), ferrocam::InvalidValue>(())
/// ```
#[must_use]
pub fn one_mass_torque<L: Load + ?Sized>(
    load: &L,
    rotor_inertia: f64,
    k: &Kinematics,
    load_torque: LoadTorque,
) -> f64 {
    let (j, dj) = load.inertia(k.position);
    let tl = match load_torque {
        LoadTorque::Include => load.torque(k.position),
        LoadTorque::Neglect => 0.0,
    };
    tl + 0.5 * dj * k.velocity * k.velocity + (rotor_inertia + j) * k.acceleration
}

/// T_RMS and the true T_max of `movement` computed directly from `load` with eq. (9) in
/// physical time ([`one_mass_torque`]), for any law (classic laws included: the
/// quadrature splits at their joins).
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
/// if the quadrature does not settle, [`TorqueError::Overflow`] if the torque's square
/// overflows.
pub fn rms_and_peak<L: Load + ?Sized, M: MotionLaw>(
    load: &L,
    rotor_inertia: f64,
    movement: &Movement<M>,
    load_torque: LoadTorque,
) -> Result<TorqueFigures, TorqueError> {
    check_motion(load, rotor_inertia, 0.0, movement.stroke())?;
    let duration = movement.duration();
    let curve = PointwiseCurve(|x: f64| {
        let k = movement.at(0.5 * duration * (x + 1.0));
        one_mass_torque(load, rotor_inertia, &k, load_torque)
    });
    let breaks = movement.law().breakpoints();
    let (mean_square, _) = converged_mean_square(&curve, breaks, &GaussLegendre::new(LADDER[0])?)?;
    let (peak, x) = true_peak(&curve, breaks);
    Ok(TorqueFigures {
        rms: sqrt(mean_square),
        peak,
        peak_time: 0.5 * duration * (x + 1.0),
    })
}

/// T_i, T_i', T_i'' (i ≤ [`MAX_DEGREE`]) at [`LANES`] nodes.
struct Basis {
    t: [[f64; LANES]; MAX_DEGREE + 1],
    t1: [[f64; LANES]; MAX_DEGREE + 1],
    t2: [[f64; LANES]; MAX_DEGREE + 1],
}

impl Default for Basis {
    fn default() -> Self {
        Self {
            t: [[0.0; LANES]; MAX_DEGREE + 1],
            t1: [[0.0; LANES]; MAX_DEGREE + 1],
            t2: [[0.0; LANES]; MAX_DEGREE + 1],
        }
    }
}

/// Per node: abscissa, weight, T, the reflected load torque (w/G) T_l in it, φ' and the
/// factors of ∂T/∂p_m = a h + b h' + c h''.
#[derive(Default)]
struct NodeTerms {
    x: [f64; LANES],
    weight: [f64; LANES],
    torque: [f64; LANES],
    load_torque: [f64; LANES],
    velocity: [f64; LANES],
    a: [f64; LANES],
    b: [f64; LANES],
    c: [f64; LANES],
}

/// A torque curve T(x) on [−1, 1] to integrate and search for its peak.
trait TorqueCurve {
    /// T at one point.
    fn at(&self, x: f64) -> f64;
    /// T at [`LANES`] points.
    fn at_lanes(&self, x: &[f64; LANES]) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        for (o, &xl) in out.iter_mut().zip(x) {
            *o = self.at(xl);
        }
        out
    }
}

/// The series model's torque along a law.
struct SeriesCurve<'a, M> {
    problem: &'a TorqueProblem,
    law: &'a M,
}

impl<M: MotionLaw> TorqueCurve for SeriesCurve<'_, M> {
    fn at(&self, x: f64) -> f64 {
        self.problem.torque_at(self.law, x)
    }
    fn at_lanes(&self, x: &[f64; LANES]) -> [f64; LANES] {
        self.problem.torque_lanes(self.law, x)
    }
}

/// A torque given point by point.
struct PointwiseCurve<F>(F);

impl<F: Fn(f64) -> f64> TorqueCurve for PointwiseCurve<F> {
    fn at(&self, x: f64) -> f64 {
        (self.0)(x)
    }
}

/// Intervals of [−1, 1] split at `breaks`, as (start, end) pairs, in ascending order
/// whatever order the law lists them in; at most 8 joins are used (more only make the
/// quadrature converge more slowly, its convergence test still holds).
fn segments(breaks: &[f64]) -> ([(f64, f64); 9], usize) {
    let mut joins = [0.0; 8];
    let mut used = 0;
    for &b in breaks.iter().filter(|b| **b > -1.0 && **b < 1.0).take(8) {
        joins[used] = b;
        used += 1;
    }
    let joins = &mut joins[..used];
    joins.sort_unstable_by(f64::total_cmp);
    let mut out = [(0.0, 0.0); 9];
    let mut count = 0;
    let mut start = -1.0;
    for &b in joins.iter() {
        if b > start {
            out[count] = (start, b);
            count += 1;
            start = b;
        }
    }
    out[count] = (start, 1.0);
    (out, count + 1)
}

/// ∫_a^b T² dx with `rule`, the nodes taken [`LANES`] at a time.
fn integrate_square(curve: &impl TorqueCurve, rule: &GaussLegendre, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let (nodes, weights) = (rule.nodes(), rule.weights());
    let mut total = 0.0;
    for first in (0..nodes.len()).step_by(LANES) {
        let mut x = [mid; LANES];
        let mut w = [0.0; LANES];
        for l in 0..LANES.min(nodes.len() - first) {
            x[l] = mid + half * nodes[first + l];
            w[l] = weights[first + l];
        }
        let t = curve.at_lanes(&x);
        for l in 0..LANES {
            total += w[l] * t[l] * t[l];
        }
    }
    total * half
}

/// ½ ∫₋₁¹ T² dx, the mean square over the movement, with Gauss–Legendre rules of growing
/// size (from `first`, then the larger ones of [`LADDER`]) on each segment, then composite
/// rules, until two refinements agree to [`QUADRATURE_TOLERANCE`]; also returns the point
/// count per segment piece at which the coarser of the two already agreed.
fn converged_mean_square(
    curve: &impl TorqueCurve,
    breaks: &[f64],
    first: &GaussLegendre,
) -> Result<(f64, usize), TorqueError> {
    let (segs, count) = segments(breaks);
    let estimate = |rule: &GaussLegendre, pieces: usize| -> f64 {
        let mut total = 0.0;
        for &(a, b) in &segs[..count] {
            let h = (b - a) / pieces as f64;
            for k in 0..pieces {
                let lo = a + h * k as f64;
                total += integrate_square(curve, rule, lo, lo + h);
            }
        }
        0.5 * total
    };
    let mut previous: Option<(f64, usize)> = None;
    let mut change = f64::INFINITY;
    let steps = core::iter::once((first.len(), 1))
        .chain(LADDER.iter().filter(|&&k| k > first.len()).map(|&k| (k, 1)))
        .chain((1..=MAX_PIECES.ilog2()).map(|e| (MAX_GAUSS_POINTS, 1 << e)));
    // Building a rule costs more than integrating with it (a 128-point one about as much
    // as a cheb5 objective with a smooth load): each is built once, the composite steps
    // share the largest.
    let mut rule = *first;
    for (points, pieces) in steps {
        if rule.len() != points {
            rule = GaussLegendre::new(points)?;
        }
        let value = estimate(&rule, pieces);
        if !value.is_finite() {
            return Err(TorqueError::Overflow { mean_square: value });
        }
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

/// Most segment joins a quadrature splits at (see `segments`).
const MAX_JOINS: usize = 8;
/// Grid intervals per segment for the peak search (64 Chebyshev-spaced points).
const PEAK_GRID: usize = 63;
/// A local maximum of the grid is refined when the vertex of the parabola through it and
/// its neighbours comes within this fraction of the best such vertex. For a lobe
/// T ≈ A cos(k x) sampled at spacing h the vertex misses the lobe's maximum by about
/// (kh)⁴/24 of it, under 0.3 % for the 64-point grid on any lobe spanning a tenth of the
/// movement, so a 5 % margin keeps every lobe that could hold the peak.
const PEAK_CANDIDATE: f64 = 0.95;
/// Refinement rounds stop when the sample spacing is below this (scaled time): the peak
/// value is then off by ~½|T''|·(1e-7)² ≲ 1e-11 of it even for a lobe as sharp as
/// |T''| ≈ 10³ T.
const PEAK_X_TOLERANCE: f64 = 1e-7;

/// x and value of the vertex of the parabola through (x − h, l), (x, m), (x + h, r).
fn parabola_vertex(x: f64, h: f64, l: f64, m: f64, r: f64) -> (f64, f64) {
    let curvature = l - 2.0 * m + r;
    if curvature < 0.0 {
        let shift = 0.5 * (l - r) / curvature;
        (x + h * shift, m - 0.25 * (l - r) * shift)
    } else {
        (x, m)
    }
}

/// max |T| on [−1, 1] and where: |T| on a grid of 64 Chebyshev-spaced points per segment
/// (ends and joins included); every local maximum whose parabolic estimate comes within
/// [`PEAK_CANDIDATE`] of the best is refined by [`refine_peak`]. The torque of a
/// rest-to-rest profile has a handful of lobes, each spanning many grid intervals, so every
/// lobe's maximum is bracketed (tested against a 10⁶-point grid).
fn true_peak(curve: &impl TorqueCurve, breaks: &[f64]) -> (f64, f64) {
    let (segs, count) = segments(breaks);
    let mut best = (0.0, -1.0);
    for &(a, b) in &segs[..count] {
        let mut xs = [0.0; PEAK_GRID + 1];
        lobatto_points(PEAK_GRID, &mut xs);
        for x in &mut xs {
            *x = 0.5 * (a + b) + 0.5 * (b - a) * *x;
        }
        xs[0] = a;
        xs[PEAK_GRID] = b;
        let mut mags = [0.0; PEAK_GRID + 1];
        for (x, m) in xs.chunks(LANES).zip(mags.chunks_mut(LANES)) {
            let mut lane = [x[0]; LANES];
            lane[..x.len()].copy_from_slice(x);
            let t = curve.at_lanes(&lane);
            for (mj, tj) in m.iter_mut().zip(t) {
                *mj = tj.abs();
            }
        }
        // Local maxima with their parabolic estimates (ends: the sample itself).
        let mut candidates = [(0usize, 0.0f64); PEAK_GRID + 1];
        let mut found = 0;
        for j in 0..=PEAK_GRID {
            let here = mags[j];
            let prev = if j > 0 {
                mags[j - 1]
            } else {
                f64::NEG_INFINITY
            };
            let next = if j < PEAK_GRID {
                mags[j + 1]
            } else {
                f64::NEG_INFINITY
            };
            if here >= prev && here >= next {
                let estimate = if j > 0 && j < PEAK_GRID {
                    let h = 0.5 * (xs[j + 1] - xs[j - 1]);
                    parabola_vertex(xs[j], h, prev, here, next).1
                } else {
                    here
                };
                candidates[found] = (j, estimate);
                found += 1;
            }
        }
        let top = candidates[..found].iter().fold(0.0_f64, |m, c| m.max(c.1));
        for &(j, estimate) in &candidates[..found] {
            if estimate < PEAK_CANDIDATE * top {
                continue;
            }
            let (lo, hi) = (xs[j.saturating_sub(1)], xs[(j + 1).min(PEAK_GRID)]);
            let (x, v) = refine_peak(curve, lo, hi, (a, b));
            let (x, v) = if v >= mags[j] {
                (x, v)
            } else {
                (xs[j], mags[j])
            };
            if v > best.0 {
                best = (v, x);
            }
        }
    }
    best
}

/// The maximum of |T| near a grid maximum bracketed by [lo, hi] inside the segment
/// `segment`: rounds of [`LANES`] evenly spaced samples (one batch each), each followed by
/// the vertex of the parabola through the best sample and its neighbours; the next round
/// spans a quarter of the spacing around it (the vertex is off by ~spacing³·|T'''/T''|,
/// far less). A best sample at a round's edge moves the round that way, or ends the search
/// at the segment's end (a one-sided maximum at a join).
fn refine_peak(curve: &impl TorqueCurve, lo: f64, hi: f64, segment: (f64, f64)) -> (f64, f64) {
    let (mut l, mut h) = (lo, hi);
    let mut best = (lo, f64::NEG_INFINITY);
    for _ in 0..24 {
        let spacing = (h - l) / (LANES - 1) as f64;
        let mut x = [0.0; LANES];
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = (l + spacing * i as f64).clamp(segment.0, segment.1);
        }
        let t = curve.at_lanes(&x);
        let mut i = 0;
        for k in 1..LANES {
            if t[k].abs() > t[i].abs() {
                i = k;
            }
        }
        if t[i].abs() > best.1 {
            best = (x[i], t[i].abs());
        }
        if spacing <= PEAK_X_TOLERANCE {
            break;
        }
        if i == 0 || i == LANES - 1 {
            let at_end = (i == 0 && x[0] <= segment.0) || (i == LANES - 1 && x[i] >= segment.1);
            if at_end {
                break;
            }
            let shift = if i == 0 { -0.75 } else { 0.75 } * (h - l);
            (l, h) = (l + shift, h + shift);
            continue;
        }
        let (vertex, _) =
            parabola_vertex(x[i], spacing, t[i - 1].abs(), t[i].abs(), t[i + 1].abs());
        let half = 0.125 * spacing;
        (l, h) = (vertex - half, vertex + half);
    }
    best
}

#[cfg(test)]
mod tests;

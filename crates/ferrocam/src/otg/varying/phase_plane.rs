//! Varying dynamics without a torque-rate limit: the axis
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ with τ_min ≤ τ ≤ τ_max and
//! speed_min ≤ ω ≤ speed_max, rest to rest. The forward path accelerates with τ_max from
//! the start, the backward path brakes with τ_min into the goal (§2.6 of Bäckström (2014)
//! with the jerk limit removed); where they meet is the switch, and the speed limit of the
//! move's direction (`speed_max` towards larger θ; a move to smaller θ is planned in the
//! mirrored frame q = −θ, where it is −`speed_min`) adds a cruise between them (its
//! holding torque (T_l + ½ J' ω_max²)/G checked against the torque limits).
//! [`crate::otg::VaryingTrajectory`] evaluates the move at any time.
//!
//! Both paths are integrated in the position with E = ω²/2, for which
//! dE/dθ = (G τ − T_l(θ) − J'(θ) E)/J(θ) is regular at rest, and the time
//! dt/dθ = 1/√(2E). With θ = θ_0 + σ² from the start (θ = θ_f − σ² from the goal) the time
//! integrand is regular too, so an adaptive Dormand–Prince 8(5) integration (relative
//! tolerance 1e-7 on E, 1e-8 on the time) gives the duration to 1.5e-10 of the converged
//! value on the test moves (the reference stroke to 7e-11; the 5(4) pair at 1e-9 gave
//! 3.5e-10 with 30 % more evaluations of the load). The two paths are integrated in turn,
//! keeping their accepted steps (fixed size), only until they meet; where they meet and
//! where they reach the speed limit are found by Newton's method on partial steps from the
//! steps' Hermite interpolants (two or three iterates: the first a partial step from a node,
//! the next ones, close to it, one RK4 step from the iterate before), to about
//! 1e-13 rad.
//!
//! Reference: A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time", MSc thesis,
//! Department of Automatic Control, Lund University, 2014 (ISRN LUTFD2/TFRT--5944--SE).

use crate::error::{InvalidValue, check_finite, check_positive};
use crate::load::Load;
use crate::math::sqrt;
use crate::numerics::{DormandPrince, dormand_prince_step, illinois, newton_from, rk4_step_from};
use crate::otg::OtgError;

/// Limits and constant part of a varying-dynamics axis without torque-rate limit.
///
/// The speed range [`speed_min`, `speed_max`] need not be symmetric: a move to larger θ
/// cruises at `speed_max` and may not run backwards faster than `speed_min` (the
/// jerk-limited braking can reverse on lobed loads), a move to smaller θ the mirror.
///
/// [`speed_min`]: Self::speed_min
/// [`speed_max`]: Self::speed_max
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VaryingLimits {
    /// Constant inertia at the motor added to the load's J_l(θ) [kg·m²] (rotor, ≥ 0).
    pub constant_inertia: f64,
    /// Gear factor G (> 0).
    pub gear: f64,
    /// Smallest motor torque [N·m].
    pub torque_min: f64,
    /// Largest motor torque [N·m].
    pub torque_max: f64,
    /// Smallest (most negative) speed [rad/s] (< 0).
    pub speed_min: f64,
    /// Largest speed [rad/s] (> 0).
    pub speed_max: f64,
}

impl VaryingLimits {
    /// The limits with the symmetric speed range |ω| ≤ `speed` [rad/s].
    ///
    /// ```
    /// use ferrocam::otg::VaryingLimits;
    /// let l = VaryingLimits::symmetric(0.0, 1.0, -2.0, 2.0, 10.0);
    /// assert_eq!((l.speed_min, l.speed_max), (-10.0, 10.0));
    /// ```
    #[must_use]
    pub const fn symmetric(
        constant_inertia: f64,
        gear: f64,
        torque_min: f64,
        torque_max: f64,
        speed: f64,
    ) -> Self {
        Self {
            constant_inertia,
            gear,
            torque_min,
            torque_max,
            speed_min: -speed,
            speed_max: speed,
        }
    }

    /// The speed limit [rad/s] in the direction from `from` to `to`: `speed_max` towards
    /// larger θ, −`speed_min` towards smaller.
    #[must_use]
    pub fn speed_towards(&self, from: f64, to: f64) -> f64 {
        if to < from {
            -self.speed_min
        } else {
            self.speed_max
        }
    }
}

/// Absolute tolerance of the roots located on the paths and phases (positions \[rad\],
/// times \[s\]): about ten evaluations each.
pub(super) const ROOT_TOLERANCE: f64 = 1e-13;

/// Relative tolerance of E along the phase-plane paths (no torque-rate limit). With
/// [`PATH_TIME_RTOL`] it puts every test duration within 1.5e-10 of the converged value
/// (the reference stroke within 7e-11 of its value at 1e-11 and 1e-12) in 486 evaluations
/// of the load for the reference stroke; ten times tighter: 1.4e-11 and 30 % more
/// evaluations.
const PATH_RTOL: f64 = 1e-7;

/// Relative tolerance of the time along the phase-plane paths: its integrand 2σ/√(2E) is
/// the less smooth component, which 1e-7 left at 1e-9 of the duration.
const PATH_TIME_RTOL: f64 = 1e-8;

/// Relative tolerance of the time integration of the jerk-limited phases, whose end
/// state must meet the goal to 1e-9: the 8(5) pair's integrations are within 6.7e-11 of
/// the converged state there (300 random lobed phases).
pub(super) const PHASE_RTOL: f64 = 1e-9;

/// Most accepted steps a path may take (fixed size, no allocation; the 2000 random lobed
/// moves of the tests need at most 100).
const NODES: usize = 256;

/// The distance in σ, relative to the path's last node, within which a point of a path is
/// reached from a point evaluated before it by one RK4 step ([`Curve::at_from`]): the
/// last iterates of a root search, 10⁻⁵ apart or less.
const NEAR: f64 = 1e-4;

/// A point of a phase path in its own variable: σ, y = [E, t] and dy/dσ.
type PathLocal = (f64, [f64; 2], [f64; 2]);

/// Relative size (to the energy) above which the sign of a gap between the paths estimated
/// from their Hermite interpolants is taken as is (their error is ~1e-6 relative).
const ESTIMATE_MARGIN: f64 = 1e-3;

/// A path integrated step by step from σ = 0 towards its end, keeping the accepted steps,
/// so that any covered point is one partial step from a node (as accurate as the accepted
/// step itself).
struct Curve {
    sigma: [f64; NODES],
    y: [[f64; 2]; NODES],
    /// f(σ, y) at each node.
    slope: [[f64; 2]; NODES],
    len: usize,
    stepper: DormandPrince<2>,
}

impl Curve {
    fn new(f: &impl Fn(f64, [f64; 2]) -> [f64; 2], end: f64) -> Self {
        let stepper = DormandPrince::new(f, 0.0, [0.0, 0.0], end, PATH_RTOL)
            .tolerances([PATH_RTOL, PATH_TIME_RTOL]);
        let mut slope = [[0.0; 2]; NODES];
        slope[0] = stepper.slope();
        Self {
            sigma: [0.0; NODES],
            y: [[0.0; 2]; NODES],
            slope,
            len: 1,
            stepper,
        }
    }

    /// One more accepted step.
    fn advance(&mut self, f: &impl Fn(f64, [f64; 2]) -> [f64; 2]) -> Result<(), OtgError> {
        if self.len == NODES {
            return Err(OtgError::NoPlan);
        }
        let (s, y, k) = self.stepper.step(f)?;
        self.sigma[self.len] = s;
        self.y[self.len] = y;
        self.slope[self.len] = k;
        self.len += 1;
        Ok(())
    }

    /// The node interval [σ_i, σ_i+1) holding `sigma` (the last one beyond the nodes).
    fn interval(&self, sigma: f64) -> usize {
        self.sigma[..self.len]
            .partition_point(|&s| s <= sigma)
            .max(1)
            - 1
    }

    /// y = [E, t] at `sigma` and dy/dσ there, by a partial step from the node before it;
    /// or, if `near` (σ, y, dy/dσ of a point of this path evaluated before, as a root
    /// search's last iterate) lies within [`NEAR`] of the last node's σ from `sigma`, by
    /// one classic RK4 step from there: four evaluations of the model instead of eleven,
    /// with a local error of order (Δσ)⁵, ≤ 10⁻²⁰ of the path's scale (the iterates of a root
    /// search are 10⁻⁵ of it apart or less).
    fn at_from(
        &self,
        f: &impl Fn(f64, [f64; 2]) -> [f64; 2],
        sigma: f64,
        near: Option<PathLocal>,
    ) -> ([f64; 2], [f64; 2]) {
        let scale = self.sigma[self.len.saturating_sub(1)];
        match near {
            Some((s0, y0, k0)) if (sigma - s0).abs() <= NEAR * scale => {
                let from = [s0, y0[0], y0[1]];
                let x = rk4_step_from(&from, &[1.0, k0[0], k0[1]], sigma - s0, |x| {
                    let d = f(x[0], [x[1], x[2]]);
                    [1.0, d[0], d[1]]
                });
                let y = [x[1], x[2]];
                (y, f(sigma, y))
            }
            _ => self.at(f, sigma),
        }
    }

    /// y = [E, t] at `sigma` and dy/dσ there, by a partial step from the node before it.
    fn at(&self, f: &impl Fn(f64, [f64; 2]) -> [f64; 2], sigma: f64) -> ([f64; 2], [f64; 2]) {
        let i = self.interval(sigma);
        if sigma == self.sigma[i] {
            return (self.y[i], self.slope[i]);
        }
        let (y, _, slope) = dormand_prince_step(
            f,
            self.sigma[i],
            self.y[i],
            sigma - self.sigma[i],
            self.slope[i],
            self.stepper.rtol(),
        );
        (y, slope)
    }

    /// The cubic Hermite interpolant of E at `sigma` from the nodes around it (no evaluation
    /// of the model: a first guess for the roots refined on partial steps).
    fn energy_estimate(&self, sigma: f64) -> f64 {
        let i = self.interval(sigma).min(self.len.saturating_sub(2));
        let Some(&s1) = self.sigma.get(i + 1).filter(|_| i + 1 < self.len) else {
            return self.y[i][0];
        };
        let h = s1 - self.sigma[i];
        let x = (sigma - self.sigma[i]) / h;
        let (e0, e1) = (self.y[i][0], self.y[i + 1][0]);
        let (m0, m1) = (h * self.slope[i][0], h * self.slope[i + 1][0]);
        let (x2, x3) = (x * x, x * x * x);
        (2.0 * x3 - 3.0 * x2 + 1.0) * e0
            + (x3 - 2.0 * x2 + x) * m0
            + (-2.0 * x3 + 3.0 * x2) * e1
            + (x3 - x2) * m1
    }
}

/// One path of the phase plane: from rest at `origin` moving in `direction` (+1 away to
/// larger θ, −1 to smaller) under constant motor torque `torque`, parameterised by
/// σ = √|θ − origin|. State [E, t].
struct PhaseModel<'a, L: Load> {
    load: &'a L,
    limits: &'a VaryingLimits,
    origin: f64,
    direction: f64,
    torque: f64,
    /// The first position where the load cannot be held (θ, T_l/G, true) or the inertia is
    /// not positive (θ, J, false).
    fault: core::cell::Cell<Option<(f64, f64, bool)>>,
}

/// A point of a phase path: position [rad], E = ω²/2 [rad²/s²], time from the path's
/// origin [s] and dE/dθ.
#[derive(Debug, Clone, Copy)]
struct PathPoint {
    theta: f64,
    energy: f64,
    time: f64,
    slope: f64,
}

/// A phase path: its model and the part integrated so far.
struct PhasePath<'a, L: Load> {
    model: PhaseModel<'a, L>,
    curve: Curve,
}

impl<L: Load> PhaseModel<'_, L> {
    /// Acceleration along the direction of travel at θ with E = ω²/2.
    fn slope(&self, theta: f64, energy: f64) -> f64 {
        let (jl, djl, load_torque) = self.load.inertia_and_torque(theta);
        let j = self.limits.constant_inertia + jl;
        // Checked wherever the integration looks: the load must be holdable at rest,
        // τ_min < T_l/G < τ_max, and the inertia positive.
        let hold = load_torque / self.limits.gear;
        let l = self.limits;
        if self.fault.get().is_none() {
            if !(l.torque_min < hold && hold < l.torque_max) {
                self.fault.set(Some((theta, hold, true)));
            } else if j.is_nan() || j <= 0.0 {
                self.fault.set(Some((theta, j, false)));
            }
        }
        // dE/dθ along +θ: (G τ − T_l − J' E)/J; along −θ the same with dθ negative.
        (l.gear * self.torque - load_torque - djl * energy) / j
    }

    fn rhs(&self, sigma: f64, y: [f64; 2]) -> [f64; 2] {
        let theta = self.origin + self.direction * sigma * sigma;
        let de_dtheta = self.slope(theta, y[0].max(0.0));
        let de_dsigma = 2.0 * sigma * self.direction * de_dtheta;
        // dt/dσ = 2σ/√(2E), regular: E ≈ |dE/dθ|₀ σ² near the origin.
        let dt = if y[0] > 0.0 && sigma > 0.0 {
            2.0 * sigma / sqrt(2.0 * y[0])
        } else {
            2.0 / sqrt(2.0 * (self.direction * de_dtheta).abs())
        };
        [de_dsigma, dt]
    }

    /// The fault met so far, as an error.
    fn check(&self) -> Result<(), OtgError> {
        match self.fault.get() {
            None => Ok(()),
            Some((theta, hold, true)) => Err(OtgError::NotHoldable {
                theta,
                hold,
                min: self.limits.torque_min,
                max: self.limits.torque_max,
            }),
            Some((theta, inertia, false)) => Err(OtgError::NonPositiveInertia { theta, inertia }),
        }
    }
}

impl<'a, L: Load> PhasePath<'a, L> {
    /// The path from `origin` towards `far` (not integrated yet).
    fn new(
        load: &'a L,
        limits: &'a VaryingLimits,
        origin: f64,
        far: f64,
        torque: f64,
    ) -> Result<Self, OtgError> {
        let model = PhaseModel {
            load,
            limits,
            origin,
            direction: if far > origin { 1.0 } else { -1.0 },
            torque,
            fault: core::cell::Cell::new(None),
        };
        let curve = Curve::new(&|s, y| model.rhs(s, y), sqrt((far - origin).abs()));
        model.check()?;
        Ok(Self { model, curve })
    }

    /// One more accepted step, checking every point it evaluated.
    fn advance(&mut self) -> Result<(), OtgError> {
        let model = &self.model;
        let stepped = self.curve.advance(&|s, y| model.rhs(s, y));
        model.check()?;
        stepped
    }

    fn done(&self) -> bool {
        self.curve.stepper.done()
    }

    /// The position of the last node and its [E, t].
    fn last(&self) -> (f64, [f64; 2]) {
        let i = self.curve.len - 1;
        let sigma = self.curve.sigma[i];
        (
            self.model.origin + self.model.direction * sigma * sigma,
            self.curve.y[i],
        )
    }

    /// Position of node `k`.
    fn node(&self, k: usize) -> f64 {
        let sigma = self.curve.sigma[k];
        self.model.origin + self.model.direction * sigma * sigma
    }

    /// Where the path first reaches the energy `e` on its integrated part (its energy need
    /// not grow monotonically on lobed loads): within the step to the first node at or
    /// above `e`, by Newton's method in σ on partial steps from the Hermite interpolant's
    /// root.
    fn first_reach(&self, e: f64) -> Option<PathPoint> {
        let c = &self.curve;
        let k = c.y[..c.len].iter().position(|y| y[0] >= e)?;
        let a = k.saturating_sub(1);
        let (lo, hi) = (c.sigma[a], c.sigma[k]);
        let (g_lo, g_hi) = (c.y[a][0] - e, c.y[k][0] - e);
        if g_hi == 0.0 || hi <= lo {
            return Some(self.point(hi, (c.y[k], c.slope[k])));
        }
        let guess = illinois(|s| c.energy_estimate(s) - e, lo, hi, 0.1 * ROOT_TOLERANCE);
        let rhs = |s, y| self.model.rhs(s, y);
        let last = core::cell::Cell::new((hi, (c.y[k], c.slope[k])));
        let near = core::cell::Cell::new(None);
        let reach = |s: f64| {
            let (y, slope) = c.at_from(&rhs, s, near.get());
            near.set(Some((s, y, slope)));
            last.set((s, (y, slope)));
            (y[0] - e, slope[0])
        };
        newton_from(reach, (lo, hi), (g_lo, g_hi), guess, 0.1 * ROOT_TOLERANCE);
        let (sigma, state) = last.get();
        Some(self.point(sigma, state))
    }

    /// The point of the path at `sigma` with [E, t] and their slopes in σ.
    fn point(&self, sigma: f64, (y, slope): ([f64; 2], [f64; 2])) -> PathPoint {
        let m = &self.model;
        PathPoint {
            theta: m.origin + m.direction * sigma * sigma,
            energy: y[0],
            time: y[1],
            // dE/dθ = (dE/dσ)/(dθ/dσ), dθ/dσ = 2σ·direction.
            slope: slope[0] / (2.0 * sigma * m.direction),
        }
    }

    /// The node of largest energy between the positions `a` and `b` (either order):
    /// (θ, E), or (a, 0) if no node lies there.
    fn fastest(&self, a: f64, b: f64) -> (f64, f64) {
        let (lo, hi) = (a.min(b), a.max(b));
        (0..self.curve.len)
            .map(|k| (self.node(k), self.curve.y[k][0]))
            .filter(|(th, _)| (lo..=hi).contains(th))
            .fold((a, 0.0), |best, n| if n.1 > best.1 { n } else { best })
    }

    /// The point at position `theta` (within the integrated part).
    fn at(&self, theta: f64) -> PathPoint {
        self.at_near(theta, None).0
    }

    /// [`Self::at`], from `near` if it is near ([`Curve::at_from`]), and the point in σ.
    fn at_near(&self, theta: f64, near: Option<PathLocal>) -> (PathPoint, PathLocal) {
        let sigma = sqrt((theta - self.model.origin).abs());
        let (y, slope) = self
            .curve
            .at_from(&|s, y| self.model.rhs(s, y), sigma, near);
        (self.point(sigma, (y, slope)), (sigma, y, slope))
    }

    /// The Hermite estimate of E at `theta` (no evaluation).
    fn energy_estimate(&self, theta: f64) -> f64 {
        self.curve
            .energy_estimate(sqrt((theta - self.model.origin).abs()))
    }
}

/// The load seen in the mirrored coordinate q = −θ: a move to smaller θ becomes one to
/// larger q; inertia is even, its slope and the load torque are odd.
pub(super) struct Mirrored<'a, L: Load>(pub(super) &'a L);

impl<L: Load> Load for Mirrored<'_, L> {
    fn inertia(&self, q: f64) -> (f64, f64) {
        let (j, dj) = self.0.inertia(-q);
        (j, -dj)
    }
    fn torque(&self, q: f64) -> f64 {
        -self.0.torque(-q)
    }
    fn inertia_and_torque(&self, q: f64) -> (f64, f64, f64) {
        let (j, dj, t) = self.0.inertia_and_torque(-q);
        (j, -dj, -t)
    }
}

/// The most load evaluations (inertia and torque calls together) one search of a
/// jerk-limited varying planner may spend ([`VaryingJerkTrajectory::new`], and the sample
/// search of [`VaryingSampledTrajectory::new`] on top of it, each with its own budget): the
/// reference stroke takes 23 122, the hardest continuous case of the tests 2.4·10⁶ and
/// the hardest sample search 5.8·10⁵. A move whose integration needs far more (a small
/// torque-rate limit against a large, quickly varying load: 100 N·m/s against the
/// slider-crank with 42 N·m over 1 rad searched for 10–100 s) stops with
/// [`OtgError::WorkExhausted`] instead, within about a second.
///
/// [`VaryingJerkTrajectory::new`]: crate::otg::VaryingJerkTrajectory::new
/// [`VaryingSampledTrajectory::new`]: crate::otg::VaryingSampledTrajectory::new
pub const VARYING_WORK: usize = 10_000_000;

/// A load that counts its evaluations against [`VARYING_WORK`] and answers NaN once the
/// budget is spent, so that every integration after it fails at once (a step on a
/// non-finite model collapses) and the search ends; [`Budgeted::finish`] turns the outcome
/// into [`OtgError::WorkExhausted`] then.
pub(super) struct Budgeted<'a, L: Load> {
    load: &'a L,
    left: core::cell::Cell<usize>,
}

impl<'a, L: Load> Budgeted<'a, L> {
    pub(super) fn new(load: &'a L) -> Self {
        Self {
            load,
            left: core::cell::Cell::new(VARYING_WORK),
        }
    }

    /// Takes one evaluation; false once none is left.
    fn spend(&self) -> bool {
        let left = self.left.get();
        self.left.set(left.saturating_sub(1));
        left > 0
    }

    /// `result`, or [`OtgError::WorkExhausted`] if the budget ran out on the way (whatever
    /// the search made of the NaN answers after it).
    pub(super) fn finish<T>(&self, result: Result<T, OtgError>) -> Result<T, OtgError> {
        if self.left.get() == 0 {
            Err(OtgError::WorkExhausted {
                evaluations: VARYING_WORK,
            })
        } else {
            result
        }
    }
}

impl<L: Load> Load for Budgeted<'_, L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        if self.spend() {
            self.load.inertia(theta)
        } else {
            (f64::NAN, f64::NAN)
        }
    }
    fn torque(&self, theta: f64) -> f64 {
        if self.spend() {
            self.load.torque(theta)
        } else {
            f64::NAN
        }
    }
    /// Two evaluations, as [`Self::inertia`] then [`Self::torque`].
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        let left = self.left.get();
        self.left.set(left.saturating_sub(2));
        match (left > 0, left > 1) {
            (true, true) => self.load.inertia_and_torque(theta),
            (true, false) => {
                let (j, dj) = self.load.inertia(theta);
                (j, dj, f64::NAN)
            }
            _ => (f64::NAN, f64::NAN, f64::NAN),
        }
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.load.domain()
    }
    fn is_constant(&self) -> bool {
        self.load.is_constant()
    }
}

/// The time-optimal duration \[s\] of the rest-to-rest move from `from` to `to` (motor
/// angles, rad, either direction) without torque-rate limit, for the exact varying model.
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::otg::{rest_to_rest_duration, VaryingLimits};
/// let limits = VaryingLimits {
///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0,
///     speed_min: -10.0, speed_max: 10.0,
/// };
/// // Constant J = 1: bang-bang over 1 rad takes 2 s.
/// let t = rest_to_rest_duration(&ConstantLoad::new(1.0)?, &limits, 0.0, 1.0)?;
/// assert!((t - 2.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// Invalid limits, `to` = `from`, or the first position met by the forward integration
/// (every point it evaluates is checked) where the torque limits cannot hold the load at
/// rest or the inertia is not positive; [`OtgError::CruiseInfeasible`] if holding the speed
/// limit needs a torque beyond the limits somewhere on the cruise (checked at 257 points;
/// no torque-rate limit here, so its reported rate is 0); [`OtgError::SpeedLimitBroken`] if
/// a path passes the speed limit at one of its nodes on its part of a move without cruise
/// (lobed loads, whose energy along a full-torque path need not grow monotonically: the
/// speed-limit point is where a path first reaches the limit).
pub fn rest_to_rest_duration<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<f64, OtgError> {
    Ok(rest_to_rest_plan(load, limits, from, to)?.duration())
}

/// The three phases of a rest-to-rest move without torque-rate limit, in the frame where
/// the move goes to larger θ (q = −θ for moves to smaller θ): τ_max for `accel` \[s\] up to
/// `accel_end` \[rad\], the cruise at the speed limit for `cruise` \[s\] (0 if none), then
/// τ_min for `brake` \[s\] into the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct BangPlan {
    pub(super) accel: f64,
    pub(super) accel_end: f64,
    pub(super) cruise: f64,
    pub(super) brake: f64,
}

impl BangPlan {
    pub(super) fn duration(&self) -> f64 {
        self.accel + self.cruise + self.brake
    }
}

/// The phases of the move (see [`rest_to_rest_duration`]; errors name positions in the
/// caller's frame).
pub(super) fn rest_to_rest_plan<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<BangPlan, OtgError> {
    check_domain(load, from, to)?;
    if to == from {
        return Err(InvalidValue::new("to", "different from `from`", to).into());
    }
    check_positive("gear", "> 0", limits.gear)?;
    check_speed_range(limits)?;
    let planned = if to < from {
        increasing(&Mirrored(load), &mirror_limits(limits), -from, -to).map_err(unmirror)
    } else {
        increasing(load, limits, from, to)
    };
    if let Err(OtgError::NoPlan | OtgError::Integration(_)) = planned {
        // An integration that collapsed (e.g. at an inertia going to zero) before it
        // evaluated a faulty point: the sampled load check names the position.
        crate::load::check_motion(load, limits.constant_inertia, from, to)?;
    }
    planned
}

/// The speed range must hold zero inside: `speed_max` > 0 > `speed_min`, both finite.
pub(super) fn check_speed_range(limits: &VaryingLimits) -> Result<(), OtgError> {
    check_positive("speed_max", "> 0 rad/s", limits.speed_max)?;
    if !(limits.speed_min.is_finite() && limits.speed_min < 0.0) {
        return Err(InvalidValue::new("speed_min", "< 0 rad/s", limits.speed_min).into());
    }
    Ok(())
}

/// The limits in the mirrored frame q = −θ: the torque and speed limits swap and change
/// sign.
pub(super) fn mirror_limits(limits: &VaryingLimits) -> VaryingLimits {
    VaryingLimits {
        torque_min: -limits.torque_max,
        torque_max: -limits.torque_min,
        speed_min: -limits.speed_max,
        speed_max: -limits.speed_min,
        ..*limits
    }
}

/// An error of the mirrored frame q = −θ in the caller's frame.
pub(super) fn unmirror(e: OtgError) -> OtgError {
    match e {
        OtgError::NotHoldable {
            theta,
            hold,
            min,
            max,
        } => OtgError::NotHoldable {
            theta: -theta,
            hold: -hold,
            min: -max,
            max: -min,
        },
        OtgError::NonPositiveInertia { theta, inertia } => OtgError::NonPositiveInertia {
            theta: -theta,
            inertia,
        },
        OtgError::CruiseInfeasible {
            theta,
            torque,
            torque_rate,
        } => OtgError::CruiseInfeasible {
            theta: -theta,
            torque: -torque,
            torque_rate: -torque_rate,
        },
        OtgError::SpeedLimitBroken {
            theta,
            speed,
            limit,
        } => OtgError::SpeedLimitBroken {
            theta: -theta,
            speed: -speed,
            limit,
        },
        OtgError::StopJumps { switch, stop } => OtgError::StopJumps {
            switch,
            stop: -stop,
        },
        OtgError::CruiseEntryJumps {
            switch,
            speed,
            limit,
        } => OtgError::CruiseEntryJumps {
            switch,
            speed: -speed,
            limit,
        },
        other => other,
    }
}

/// The torque that holds the speed limit at θ: (T_l + ½ J' ω_max²)/G \[N·m\] (from the
/// model with θ̈ = 0; ω_max = `speed_max`, the cruise speed in the planning frame).
pub(super) fn cruise_torque<L: Load>(load: &L, limits: &VaryingLimits, theta: f64) -> f64 {
    let w = limits.speed_max;
    let (_, dj, tl) = load.inertia_and_torque(theta);
    (tl + 0.5 * dj * w * w) / limits.gear
}

/// Relative slack of the speed-limit check at the nodes of the phase-plane paths (their
/// speed-limit points are roots to 1e-13 rad).
const SPEED_SLACK: f64 = 1e-9;

/// The meeting of the paths without cruise must be a true meeting within both integrated
/// parts (a sign change the Illinois method refined, not an end of a bracket without one:
/// the energies agree within [`MEET_GUARD`]), and neither path may pass the speed limit at
/// its nodes on its part of the move (forward from the start to the switch, backward
/// from there to the goal) — [`OtgError::SpeedLimitBroken`] names the fastest node.
/// Between nodes a hump of the speed above the limit is not seen.
fn check_meeting<L: Load>(
    forward: &PhasePath<'_, L>,
    backward: &PhasePath<'_, L>,
    (switch, ef, eb): (f64, f64, f64),
    speed_max: f64,
) -> Result<(), OtgError> {
    let (pf, pb) = (forward.last().0, backward.last().0);
    if !(pb..=pf).contains(&switch) || (ef - eb).abs() > MEET_GUARD * ef.max(eb) {
        return Err(OtgError::NoPlan);
    }
    let e_max = 0.5 * speed_max * speed_max;
    for (theta, e) in [
        forward.fastest(forward.model.origin, switch),
        backward.fastest(switch, backward.model.origin),
    ] {
        if e > e_max * (1.0 + SPEED_SLACK) {
            return Err(OtgError::SpeedLimitBroken {
                theta,
                speed: sqrt(2.0 * e),
                limit: speed_max,
            });
        }
    }
    Ok(())
}

/// Relative tolerance of the energy gap at the switch in [`check_meeting`] (a guard: the
/// paths meet there to ~1e-9).
const MEET_GUARD: f64 = 1e-6;

/// Points at which a cruise at the speed limit is checked against the torque limits.
pub(super) const CRUISE_CHECKS: usize = 256;

/// Checks that the load's domain, if it has one, covers the motion (cheap: the bounds only;
/// inertia and holding torque are checked where the integration evaluates them).
pub(crate) fn check_domain<L: Load>(load: &L, from: f64, to: f64) -> Result<(), OtgError> {
    check_finite("from", from)?;
    check_finite("to", to)?;
    if let Some((d0, d1)) = load.domain() {
        let slack = 1e-9 * (1.0 + d1.abs().max(d0.abs()));
        if from.min(to) < d0 - slack || from.max(to) > d1 + slack {
            return Err(crate::load::LoadError::OutsideDomain {
                from,
                to,
                domain_from: d0,
                domain_to: d1,
            }
            .into());
        }
    }
    Ok(())
}

/// The worst-case constant limits over the move (1025 points): the least acceleration
/// a_max = min (G τ_max − T_l)/J, the least deceleration magnitude min (T_l − G τ_min)/J
/// (both in +θ terms) and the largest total inertia J_max.
pub(super) fn worst_case_limits<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> (f64, f64, f64) {
    let (mut up, mut down, mut j_max) = (f64::INFINITY, f64::INFINITY, 0.0_f64);
    for i in 0..=1024 {
        let theta = from + (to - from) * f64::from(i) / 1024.0;
        let j = limits.constant_inertia + load.inertia(theta).0;
        let tl = load.torque(theta);
        up = up.min((limits.gear * limits.torque_max - tl) / j);
        down = down.min((tl - limits.gear * limits.torque_min) / j);
        j_max = j_max.max(j);
    }
    (up, down, j_max)
}

/// The worst-case constant-limit plan of the same move (what a planner with constant
/// limits, such as Ruckig, must use): the acceleration and deceleration limits are the
/// least the torque limits give anywhere on the move with the largest local inertia and
/// load torque, J(θ) and T_l(θ) sampled at 1025 points; the ½ J'(θ) ω² torque, which
/// constant limits cannot express, is left out, so the plan need not be feasible on the
/// true model. Returns the duration \[s\] of the bang-bang move with these limits and the
/// speed limit, or `None` if the worst case leaves no acceleration.
///
/// # Errors
/// As [`rest_to_rest_duration`].
pub fn worst_case_duration<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<Option<f64>, OtgError> {
    // Validates the move as the exact planner does.
    rest_to_rest_duration(load, limits, from, to)?;
    let (up, down, _) = worst_case_limits(load, limits, from, to);
    // Moving to larger θ accelerates with +θ acceleration and brakes with −θ; the other
    // direction swaps them.
    let (acc, dec) = if to > from { (up, down) } else { (down, up) };
    if acc <= 0.0 || dec <= 0.0 {
        return Ok(None);
    }
    let d = (to - from).abs();
    let v = limits.speed_towards(from, to);
    let ramps = v * v / (2.0 * acc) + v * v / (2.0 * dec);
    Ok(Some(if ramps <= d {
        v / acc + v / dec + (d - ramps) / v
    } else {
        let peak = sqrt(2.0 * d * acc * dec / (acc + dec));
        peak / acc + peak / dec
    }))
}

fn increasing<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<BangPlan, OtgError> {
    check_finite("from", from)?;
    check_finite("to", to)?;
    if to <= from {
        return Err(InvalidValue::new("to", "different from `from`", to).into());
    }
    let mut forward = PhasePath::new(load, limits, from, to, limits.torque_max)?;
    let mut backward = PhasePath::new(load, limits, to, from, limits.torque_min)?;
    // Integrate both paths in turn, the one that covers less first, until their covered
    // parts overlap on [pb, pf] with the gap E_f − E_b changing sign there; a gap of one
    // sign over the overlap says which path must go on.
    let ((pb, g_pb), (pf, g_pf)) = loop {
        let ((pf, ef), (pb, eb)) = (forward.last(), backward.last());
        let (mut need_f, mut need_b) = (false, false);
        if pf >= pb {
            // The gaps at the overlap's ends: the Hermite estimates where their sign is
            // clear, partial steps otherwise and to confirm a bracket.
            let clear = |g: f64| g.abs() > ESTIMATE_MARGIN * ef[0].max(eb[0]);
            let (mut g_lo, mut g_hi) = (
                forward.energy_estimate(pb) - eb[0],
                ef[0] - backward.energy_estimate(pf),
            );
            if !(clear(g_lo) && clear(g_hi)) || (g_lo <= 0.0 && g_hi >= 0.0) {
                g_lo = forward.at(pb).energy - eb[0];
                g_hi = ef[0] - backward.at(pf).energy;
            }
            if g_lo <= 0.0 && g_hi >= 0.0 {
                break ((pb, g_lo), (pf, g_hi));
            }
            need_f = g_hi < 0.0;
            need_b = g_lo > 0.0;
        } else if pf - from <= to - pb {
            need_f = true;
        } else {
            need_b = true;
        }
        if need_f && !forward.done() {
            forward.advance()?;
        } else if need_b && !backward.done() {
            backward.advance()?;
        } else if !forward.done() {
            forward.advance()?;
        } else if !backward.done() {
            backward.advance()?;
        } else {
            return Err(OtgError::NoPlan);
        }
    };
    let e_max = 0.5 * limits.speed_max * limits.speed_max;
    // Where each path first reaches the speed limit, if on its covered part.
    let f_limit = forward.first_reach(e_max);
    let b_limit = backward.first_reach(e_max);
    if let (Some(fc), Some(bc)) = (f_limit, b_limit)
        && fc.theta <= bc.theta
    {
        let (fc, bc) = (fc.theta, bc.theta);
        // Without torque-rate limit only the cruise torque itself is limited.
        for i in 0..=CRUISE_CHECKS {
            let theta = fc + (bc - fc) * i as f64 / CRUISE_CHECKS as f64;
            let torque = cruise_torque(load, limits, theta);
            if !(limits.torque_min..=limits.torque_max).contains(&torque) {
                return Err(OtgError::CruiseInfeasible {
                    theta,
                    torque,
                    torque_rate: 0.0,
                });
            }
        }
        return Ok(BangPlan {
            accel: f_limit.map_or(f64::NAN, |p| p.time),
            accel_end: fc,
            cruise: (bc - fc) / limits.speed_max,
            brake: b_limit.map_or(f64::NAN, |p| p.time),
        });
    }
    // Otherwise the paths meet below the speed limit: between the backward path's limit
    // point (or the overlap's start) and the forward path's (or the overlap's end), where
    // the gap E_f − E_b changes sign; if it does not change sign there (a limit point off
    // the overlap: the path passes the limit before the meeting, which the check below
    // names), on the overlap, where it does. Newton's method on partial steps of both
    // paths (the gap's slope is the difference of theirs) from the root of the Hermite
    // interpolants.
    let gap_at = |limit: Option<PathPoint>, end: (f64, f64)| match limit {
        Some(p) => (
            p.theta,
            forward.at(p.theta).energy - backward.at(p.theta).energy,
        ),
        None => end,
    };
    let (mut lo, mut hi) = (gap_at(b_limit, (pb, g_pb)), gap_at(f_limit, (pf, g_pf)));
    if (lo.1 > 0.0) == (hi.1 > 0.0) {
        (lo, hi) = ((pb, g_pb), (pf, g_pf));
    }
    if lo.0 > hi.0 {
        core::mem::swap(&mut lo, &mut hi);
    }
    let ((lo, g_lo), (hi, g_hi)) = (lo, hi);
    let estimate = |th: f64| forward.energy_estimate(th) - backward.energy_estimate(th);
    let guess = illinois(estimate, lo, hi, ROOT_TOLERANCE);
    let last = core::cell::Cell::new(None);
    // Each iterate's points in σ, from which the next, close one is reached.
    let near = core::cell::Cell::new(None::<(PathLocal, PathLocal)>);
    let gap = |th: f64| {
        let from = near.get();
        let (f, f_local) = forward.at_near(th, from.map(|n| n.0));
        let (b, b_local) = backward.at_near(th, from.map(|n| n.1));
        near.set(Some((f_local, b_local)));
        last.set(Some((f, b)));
        (f.energy - b.energy, f.slope - b.slope)
    };
    let root = newton_from(gap, (lo, hi), (g_lo, g_hi), guess, ROOT_TOLERANCE);
    let (f, b) = last
        .get()
        .unwrap_or_else(|| (forward.at(root), backward.at(root)));
    check_meeting(
        &forward,
        &backward,
        (f.theta, f.energy, b.energy),
        limits.speed_max,
    )?;
    Ok(BangPlan {
        accel: f.time,
        accel_end: f.theta,
        cruise: 0.0,
        brake: b.time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::SliderCrank;

    fn bits((j, dj, t): (f64, f64, f64)) -> [u64; 3] {
        [j, dj, t].map(f64::to_bits)
    }

    /// A point reached by one RK4 step from a close point of the path agrees with the
    /// partial step from the node to rounding; a far one is taken from the node.
    #[test]
    fn a_close_point_from_the_last_agrees_with_the_partial_step() {
        let crank = crate::reference::load();
        let limits = crate::reference::varying_limits();
        let mut path = PhasePath::new(&crank, &limits, 0.0, crank.stroke(), limits.torque_max)
            .expect("a path");
        for _ in 0..5 {
            path.advance().expect("a step");
        }
        let c = &path.curve;
        let f = |s: f64, y: [f64; 2]| path.model.rhs(s, y);
        let s0 = 0.5 * (c.sigma[2] + c.sigma[3]);
        let (y0, k0) = c.at(&f, s0);
        for ds in [1e-5, -3e-6, 2e-8] {
            let (near, near_slope) = c.at_from(&f, s0 + ds, Some((s0, y0, k0)));
            let (node, node_slope) = c.at(&f, s0 + ds);
            for (a, b) in near
                .iter()
                .chain(&near_slope)
                .zip(node.iter().chain(&node_slope))
            {
                assert!(
                    (a - b).abs() <= 1e-13 * b.abs().max(1e-3),
                    "{ds:e}: {a} {b}"
                );
            }
        }
        // Beyond NEAR of the last node's σ: the partial step from the node, bit for bit.
        let far = s0 + 0.1 * c.sigma[c.len - 1];
        assert_eq!(c.at_from(&f, far, Some((s0, y0, k0))), c.at(&f, far));
    }

    /// The mirror and the budget evaluate inertia and torque together as apart, and the
    /// budget takes two evaluations for both: the torque alone fails with the last one.
    #[test]
    fn wrappers_evaluate_inertia_and_torque_as_apart() {
        let crank = SliderCrank::new(*crate::reference::load().geometry(), [-9.81, 0.0]).unwrap();
        let mirrored = Mirrored(&crank);
        for q in [-0.3, -1.2, -2.9] {
            let (j, dj) = mirrored.inertia(q);
            assert_eq!(
                bits(mirrored.inertia_and_torque(q)),
                bits((j, dj, mirrored.torque(q)))
            );
        }
        let budget = Budgeted::new(&crank);
        budget.left.set(3);
        let (j, dj) = crank.inertia(1.0);
        let t = crank.torque(1.0);
        assert_eq!(bits(budget.inertia_and_torque(1.0)), bits((j, dj, t)));
        let (bj, bdj, bt) = budget.inertia_and_torque(1.0);
        assert_eq!([bj, bdj].map(f64::to_bits), [j, dj].map(f64::to_bits));
        assert!(bt.is_nan());
        assert!(bits(budget.inertia_and_torque(1.0)) == bits((f64::NAN, f64::NAN, f64::NAN)));
        assert!(matches!(
            budget.finish(Ok(())),
            Err(OtgError::WorkExhausted { .. })
        ));
    }
}

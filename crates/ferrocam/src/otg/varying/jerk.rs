//! Varying dynamics with a torque-rate limit: the axis
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ, τ̇ = u, u_min ≤ u ≤ u_max, τ_min ≤ τ ≤ τ_max,
//! speed_min ≤ ω ≤ speed_max, rest to rest (τ = T_l/G at both ends), continuous time.
//!
//! The construction of §2.6 (eq. 2.68–2.73) of Bäckström (2014) with the exact model, in
//! the frame where the move goes to larger θ (the mirror q = −θ for moves to smaller θ,
//! which swaps and negates the torque, torque-rate and speed limits): the forward path
//! raises the torque at u_max to τ_max and holds it; at the switching instant t₁ the sync
//! phase lowers it at u_min to τ_min, which is held until the final phase raises it at
//! u_max to the goal's holding torque T_l(θ_f)/G. For a given t₁ the start of the final
//! phase is the first root of the slowest speed of the braking (ω = 0 when the torque
//! arrives, the axis never stopping or reversing before), and t₁ is a root of the
//! stopping position minus θ_f; roots are located by the Illinois method to 1e-13 s.
//! On lobed loads the stopping position is not monotone in t₁: it is scanned on 12
//! intervals and every root is a candidate, replayed and checked against the speed range
//! in both directions ([`OtgError::SpeedLimitBroken`] names position and speed); the
//! shortest admissible candidate is the plan. That is the time-optimal plan within the
//! single-switch structure (as far as the scan finds its roots: a pair of roots within one
//! scan interval is missed), not the time-optimal control of the lobed axis, which may
//! need several switches (accelerating again after a lobe) that this structure cannot
//! express; such moves may be refused. Every phase is integrated in time with the adaptive
//! Dormand–Prince 8(5) integration of the varying module (relative tolerance 1e-11 on θ and
//! ω, [`JERK_RTOL`]: the tolerance that keeps a plan's end within 1e-9 of rest on a
//! spline-interpolated load too); torque and torque rate are exact by construction
//! (piecewise-linear torque).
//!
//! The search keeps what its trials share: the forward path and the goal's path (from rest
//! at the goal backwards in time) are integrated once as kept motions, a switch state is
//! one partial step on the forward one; the scan and the root of t₁ use a cheap function
//! with the stop's signs and roots where it applies (the leaf comparison of
//! [`Frame::leaf_gap`]: where the braking lands on its torque hold, whether it passes
//! above or below the goal's path), and each landing search keeps its fall and hold as a
//! motion so that a trial length integrates only the final phase; the root searches start
//! from the values the scan and the brackets already have, and a trial that falls back
//! from the leaf comparison to the landing search keeps its switch state. The reference
//! stroke evaluates the load (inertia and torque at one position) 12 304 times, the 486 of
//! the bound without torque-rate limit included (13 312 before the searches reused their
//! ends, 120 000 before the motions were kept).
//!
//! If a candidate would pass the speed limit forward, a cruise at ω_max (`speed_max` of the
//! planning frame) is inserted: t₁ becomes the root in [0, t₁] of the sync phase's peak
//! speed (where ω̇ = 0) minus ω_max (the plan with cruise is replayed too: a later hump
//! above the limit refuses it), the cruise holds ω = ω_max with the torque that holds that
//! speed, τ_c(θ) = (T_l(θ) + ½ J'(θ) ω_max²)/G, and the braking starts at the cruise
//! position whose landing stops at θ_f. The cruise torque and its rate τ_c'(θ) ω_max are
//! checked against the limits at 257 points ([`OtgError::CruiseInfeasible`] names the
//! position); a plan whose braking would have to start before the cruise is reached is
//! refused ([`OtgError::VaryingCruise`]). The landing from the sync peak is the plan without
//! cruise switched at that t₁ (the same phases from the same state), so this happens
//! exactly where the stopping position is not monotone in t₁: loads whose torque and
//! inertia vary within the move so much that the speed has several humps (nine lobes per
//! radian in the tests).
//!
//! Reference: A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time", MSc thesis,
//! Department of Automatic Control, Lund University, 2014 (ISRN LUTFD2/TFRT--5944--SE).

use core::cell::RefCell;

use super::motion::{Extremes, Motion, SpeedRange, acceleration, integrate_phase};
use super::phase_plane::{
    Budgeted, CRUISE_CHECKS, Mirrored, ROOT_TOLERANCE, VaryingLimits, cruise_torque,
    rest_to_rest_duration, unmirror,
};
use crate::error::InvalidValue;
use crate::load::Load;
use crate::numerics::{illinois, illinois_from, newton_bracketed};
use crate::otg::{AxisState, OtgError};

/// Limits of a varying-dynamics axis with a torque-rate limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VaryingJerkLimits {
    /// Inertia, gear, torque and speed limits.
    pub base: VaryingLimits,
    /// Smallest torque rate u_min [N·m/s] (< 0).
    pub torque_rate_min: f64,
    /// Largest torque rate u_max [N·m/s] (> 0).
    pub torque_rate_max: f64,
}

/// Relative slack of the speed-limit check of a plan: the cruise's sync peak meets ω_max
/// to the integration's accuracy (≤ 1e-10 relative).
const SPEED_SLACK: f64 = 1e-9;

impl SpeedRange {
    /// [`OtgError::SpeedLimitBroken`] at the extreme beyond the speed range of `l`
    /// (relative slack [`SPEED_SLACK`]), forward first.
    fn check(&self, l: &VaryingLimits) -> Result<(), OtgError> {
        match [(self.max, l.speed_max), (self.min, -l.speed_min)]
            .into_iter()
            .find(|(y, limit)| y[1].abs() > limit * (1.0 + SPEED_SLACK))
        {
            Some(([theta, speed], limit)) => Err(OtgError::SpeedLimitBroken {
                theta,
                speed,
                limit,
            }),
            None => Ok(()),
        }
    }

    /// Largest speed magnitude [rad/s] of a plan that keeps the speed range of `l`, the
    /// forward one taken no larger than `speed_max` (the cruise speed, which the integration
    /// meets to its tolerance).
    fn peak(&self, l: &VaryingLimits) -> f64 {
        self.max[1].min(l.speed_max).max(-self.min[1])
    }
}

/// The axis in the frame where the move goes to larger θ (the mirrored frame q = −θ for
/// moves to smaller θ: torque and torque rate change sign).
struct Frame<'a, L: Load> {
    load: &'a L,
    l: VaryingLimits,
    u_min: f64,
    u_max: f64,
}

impl<L: Load> Frame<'_, L> {
    /// [θ, ω] after `dur` [s] of torque rate `u` from torque `tau`, and the `extremes` of
    /// the speed on the way.
    fn phase(
        &self,
        start: ([f64; 2], f64),
        (u, dur): (f64, f64),
        extremes: Extremes,
    ) -> Result<([f64; 2], SpeedRange), OtgError> {
        integrate_phase(
            self.load,
            &self.l,
            start,
            (u, dur, f64::NAN),
            extremes,
            JERK_RTOL,
        )
    }

    /// The forward phases for switch `t1`: u_max until τ_max, then hold.
    fn rise(&self, tau0: f64, t1: f64) -> [(f64, f64); 2] {
        let rise = ((self.l.torque_max - tau0) / self.u_max).max(0.0);
        [(self.u_max, t1.min(rise)), (0.0, (t1 - rise).max(0.0))]
    }

    /// The time [s] the torque needs to fall from `tau1` to τ_min at u_min.
    fn fall(&self, tau1: f64) -> f64 {
        (tau1 - self.l.torque_min) / -self.u_min
    }

    /// The braking phases from torque `tau1` for brake length `s`: u_min until τ_min,
    /// hold, then u_max up to `tau_goal`.
    fn brake(&self, tau1: f64, tau_goal: f64, s: f64) -> [(f64, f64); 3] {
        let fall = self.fall(tau1);
        let tau2 = tau1 + self.u_min * s.min(fall);
        [
            (self.u_min, s.min(fall)),
            (0.0, (s - fall).max(0.0)),
            (self.u_max, ((tau_goal - tau2) / self.u_max).max(0.0)),
        ]
    }

    /// The braking phases from the moving state `y1` (ω > 0) with torque `tau1` whose
    /// final phase ends at ω = 0 without the axis stopping before: the brake length is
    /// the root of the smallest speed over the braking (the end speed while the axis keeps
    /// moving forward, ≤ 0 once it stops or reverses on the way), so a landing never
    /// reverses. Where the speed reaches zero only inside the braking (the axis stalls
    /// there: on lobed loads, the load torque helping the braking), that is the result.
    /// Returns the phases and the end state and speed extremes (minima) of the braking.
    /// The fall and hold of the braking are integrated once, kept as a [`Motion`] over
    /// `horizon` [s] (beyond it each trial is integrated from `y1`); each trial length
    /// integrates only its final phase.
    fn land(
        &self,
        (y1, tau1): ([f64; 2], f64),
        tau_goal: f64,
        horizon: f64,
    ) -> Result<(Brake, [f64; 2], SpeedRange), OtgError> {
        let fall = self.fall(tau1);
        if fall.is_nan() || fall < 0.0 {
            // Below τ_min already (a cruise torque beyond the limit): no braking starts.
            return Err(OtgError::CruiseInfeasible {
                theta: y1[0],
                torque: tau1,
                torque_rate: 0.0,
            });
        }
        let kept = RefCell::new(Motion::new(
            self.load,
            &self.l,
            (y1, tau1),
            &[(self.u_min, fall), (0.0, horizon)],
            (Extremes::Minima, JERK_RTOL),
        ));
        let chain = |s: f64| -> Result<([f64; 2], SpeedRange), OtgError> {
            let b = self.brake(tau1, tau_goal, s);
            let mut motion = kept.borrow_mut();
            if s > motion.duration() {
                return self.phase_chain((y1, tau1), &b, Extremes::Minima);
            }
            let p = motion.at(self.load, s)?;
            let (end, last) = self.phase((p.y, p.torque), b[2], Extremes::Minima)?;
            let mut range = p.range;
            range.merge(&last);
            Ok((end, range))
        };
        let slowest = |s: f64| chain(s).map_or(f64::NAN, |(_, r)| r.min[1]);
        // No braking leaves the axis moving; from the full torque reversal on, widen until
        // the axis stops on the way.
        let ((lo, g_lo), (hi, g_hi)) = bracket(&slowest, 0.0, fall, false)?;
        let g_lo = g_lo.unwrap_or_else(|| slowest(lo));
        let s = illinois_from(slowest, lo, hi, g_lo, g_hi, ROOT_TOLERANCE);
        let (end, range) = chain(s)?;
        Ok((self.brake(tau1, tau_goal, s), end, range))
    }

    /// The torque that holds the speed limit at θ: (T_l + ½ J' ω_max²)/G [N·m].
    fn cruise_torque(&self, theta: f64) -> f64 {
        cruise_torque(self.load, &self.l, theta)
    }

    /// Integrates `phases` from the moving state `y` with torque `tau`, tracking
    /// `extremes` of the speed.
    fn phase_chain(
        &self,
        (mut y, mut tau): ([f64; 2], f64),
        phases: &[(f64, f64)],
        extremes: Extremes,
    ) -> Result<([f64; 2], SpeedRange), OtgError> {
        let mut range = SpeedRange::new(y);
        for &(u, dur) in phases {
            let (next, r) = self.phase((y, tau), (u, dur), extremes)?;
            y = next;
            tau += u * dur;
            range.merge(&r);
        }
        Ok((y, range))
    }

    /// Runs a plan (seven phases, index 3 the cruise) from rest at `from` for `t` [s]:
    /// [θ, ω], torque and the torque rate applied at `t` (the mean over the cruise there),
    /// and the extremes of the speed up to `t`.
    fn run(
        &self,
        from: f64,
        plan: &[(f64, f64); 7],
        t: f64,
        rtol: f64,
    ) -> Result<([f64; 2], f64, f64, SpeedRange), OtgError> {
        let (mut y, mut tau) = ([from, 0.0], self.load.torque(from) / self.l.gear);
        let mut range = SpeedRange::new(y);
        let mut left = t;
        for (i, &(u, d)) in plan.iter().enumerate() {
            let dt = d.min(left);
            if i == 3 {
                y = [y[0] + y[1] * dt, y[1]];
                range.include(y);
                if d > 0.0 {
                    tau = self.cruise_torque(y[0]);
                }
            } else {
                let (next, r) = integrate_phase(
                    self.load,
                    &self.l,
                    (y, tau),
                    (u, dt, f64::NAN),
                    Extremes::Both,
                    rtol,
                )?;
                y = next;
                range.merge(&r);
                tau += u * dt;
            }
            if left < d {
                return Ok((y, tau, u, range));
            }
            left -= d;
        }
        Ok((y, tau, 0.0, range))
    }

    /// The extremes of the speed of a whole plan from rest at `from`, which must end at
    /// rest at `to` (within [`GOAL_GUARD`] of the span and of its largest speed; the plan's
    /// own accuracy is ~1e-10): a guard against a root taken across a discontinuity.
    fn verify(&self, from: f64, to: f64, plan: &[(f64, f64); 7]) -> Result<SpeedRange, OtgError> {
        let (end, _, _, range) = self.run(from, plan, f64::INFINITY, JERK_RTOL)?;
        let landed = (end[0] - to).abs() <= GOAL_GUARD * (to - from).abs()
            && end[1].abs() <= GOAL_GUARD * range.magnitude();
        if landed {
            Ok(range)
        } else {
            Err(OtgError::NoPlan)
        }
    }
}

/// A jerk-limited rest-to-rest trajectory under varying dynamics (continuous time).
#[derive(Debug, Clone, Copy)]
pub struct VaryingJerkTrajectory<'a, L: Load> {
    load: &'a L,
    limits: VaryingJerkLimits,
    /// −1 if planned in the mirrored frame.
    sign: f64,
    from: f64,
    /// In the planning frame; index 3 is the cruise at the speed limit (its torque rate
    /// the mean over it).
    phases: [(f64, f64); 7],
    duration: f64,
    peak_speed: f64,
}

impl<'a, L: Load> VaryingJerkTrajectory<'a, L> {
    /// The time-optimal rest-to-rest move from `from` to `to` \[rad\] (either direction) of
    /// the exact varying model with torque-rate, torque and speed limits.
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{VaryingJerkLimits, VaryingJerkTrajectory, VaryingLimits};
    /// let base = VaryingLimits {
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0,
    ///     speed_min: -10.0, speed_max: 10.0,
    /// };
    /// let limits = VaryingJerkLimits { base, torque_rate_min: -1e3, torque_rate_max: 1e3 };
    /// let load = ConstantLoad::new(1.0)?;
    /// let traj = VaryingJerkTrajectory::new(&load, &limits, 0.0, 1.0)?;
    /// // Bang-bang over 1 rad takes 2 s; the torque ramps (1 ms each) add about 1 ms.
    /// assert!((traj.duration() - 2.001).abs() < 1e-4);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`rest_to_rest_duration`] (invalid limits, a load table not covering the move, a
    /// position where the load cannot be held or the inertia is not positive), invalid
    /// torque-rate limits, [`OtgError::CruiseInfeasible`] if the cruise at the speed limit
    /// needs more torque or torque rate than allowed (also where it would have to pass a
    /// position whose cruise torque is below τ_min, from which no braking can start, before
    /// its landing reaches the goal), [`OtgError::VaryingCruise`] if the braking would have
    /// to start before the cruise is reached, [`OtgError::CruiseEntryJumps`] if the sync
    /// phase's peak speed jumps over the speed limit instead of crossing it, or
    /// [`OtgError::SpeedLimitBroken`] if the plan would pass the speed range in either
    /// direction (naming the position and speed), [`OtgError::StopJumps`] if the stopping
    /// position jumps over the goal instead of crossing it; with several sign changes of
    /// the stop, the error of the first one when none gives an admissible plan.
    pub fn new(
        load: &'a L,
        limits: &VaryingJerkLimits,
        from: f64,
        to: f64,
    ) -> Result<Self, OtgError> {
        crate::error::check_finite("torque_rate_min", limits.torque_rate_min)?;
        crate::error::check_finite("torque_rate_max", limits.torque_rate_max)?;
        if limits.torque_rate_min >= 0.0 {
            return Err(InvalidValue::new(
                "torque_rate_min",
                "< 0 N·m/s (eq. 2.34)",
                limits.torque_rate_min,
            )
            .into());
        }
        if limits.torque_rate_max <= 0.0 {
            return Err(InvalidValue::new(
                "torque_rate_max",
                "> 0 N·m/s (eq. 2.34)",
                limits.torque_rate_max,
            )
            .into());
        }
        // Validates limits, domain, holding torque and inertia over the move, and gives the
        // lower bound (no torque-rate limit) that seeds the bracket of t₁.
        let lower = rest_to_rest_duration(load, &limits.base, from, to)?;
        let budget = Budgeted::new(load);
        let (sign, (phases, peak)) = if to > from {
            let frame = Self::frame(&budget, limits, 1.0);
            (1.0, budget.finish(solve(&frame, from, to, lower))?)
        } else {
            let mirrored = Mirrored(&budget);
            let frame = Self::frame(&mirrored, limits, -1.0);
            let (phases, peak) =
                budget.finish(solve(&frame, -from, -to, lower).map_err(unmirror))?;
            (-1.0, (phases, peak))
        };
        Ok(Self {
            load,
            limits: *limits,
            sign,
            from,
            duration: phases.iter().map(|p| p.1).sum(),
            phases,
            peak_speed: peak,
        })
    }

    /// The axis in the planning frame (`sign` −1: mirrored, limits swapped and negated).
    fn frame<'m, M: Load>(load: &'m M, limits: &VaryingJerkLimits, sign: f64) -> Frame<'m, M> {
        let b = &limits.base;
        if sign > 0.0 {
            Frame {
                load,
                l: *b,
                u_min: limits.torque_rate_min,
                u_max: limits.torque_rate_max,
            }
        } else {
            Frame {
                load,
                l: super::phase_plane::mirror_limits(b),
                u_min: -limits.torque_rate_max,
                u_max: -limits.torque_rate_min,
            }
        }
    }

    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Largest speed magnitude [rad/s] met at an accepted integration step (the speed
    /// limit when the plan cruises).
    #[must_use]
    pub fn peak_speed(&self) -> f64 {
        self.peak_speed
    }

    /// The seven phases as (torque rate [N·m/s], duration \[s\]), zero-length phases
    /// included: u_max, hold, u_min, the cruise at the speed limit (whose torque rate
    /// varies: the mean is given), u_min, hold, u_max.
    #[must_use]
    pub fn phases(&self) -> [(f64, f64); 7] {
        self.phases.map(|(u, d)| (self.sign * u, d))
    }

    /// The axis state at time `t` \[s\] (clamped to [0, duration]) and the torque rate
    /// applied from then on, by integrating the phases on the true model.
    ///
    /// # Errors
    /// [`OtgError::NoPlan`] if the integration fails (it did not while planning).
    pub fn at(&self, t: f64) -> Result<(AxisState, f64), OtgError> {
        let t = t.clamp(0.0, self.duration);
        let (y, tau, u, _) = if self.sign > 0.0 {
            Self::frame(self.load, &self.limits, 1.0).run(self.from, &self.phases, t, QUERY_RTOL)?
        } else {
            let mirrored = Mirrored(self.load);
            Self::frame(&mirrored, &self.limits, -1.0).run(
                -self.from,
                &self.phases,
                t,
                QUERY_RTOL,
            )?
        };
        let state = AxisState {
            position: self.sign * y[0],
            speed: self.sign * y[1],
            torque: self.sign * tau,
        };
        Ok((state, self.sign * u))
    }
}

/// A bracket [lo, hi] of a sign change of `g` (which is of the other sign at `lo`): `hi`
/// moves away from `lo` in doubling steps until `g(hi)` is positive (`positive`) or
/// negative; where `g` is undefined (NaN: the path left the load's domain, overshooting)
/// `hi` is halved back towards `lo`. Returns (lo, g(lo)) and (hi, g(hi)), g(lo) `None`
/// where `lo` is still the start (not evaluated here), so that a root search on the
/// bracket need not evaluate its ends again.
fn bracket(
    g: &impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    positive: bool,
) -> Result<Bracket, OtgError> {
    let mut g_lo = None;
    for _ in 0..200 {
        let v = g(hi);
        if v.is_nan() {
            hi = 0.5 * (lo + hi);
        } else if v != 0.0 && (v > 0.0) == positive {
            return Ok(((lo, g_lo), (hi, v)));
        } else {
            let step = hi - lo;
            (lo, g_lo) = (hi, Some(v));
            hi += 2.0 * step;
        }
    }
    Err(OtgError::NoPlan)
}

/// The ends of a [`bracket`] with the values there: (lo, g(lo) if evaluated), (hi, g(hi)).
type Bracket = ((f64, Option<f64>), (f64, f64));

/// The three braking phases (torque rate, duration).
type Brake = [(f64, f64); 3];

/// The seven phases of a plan (torque rate [N·m/s], duration [s]; index 3 the cruise).
type Phases = [(f64, f64); 7];

/// A plan: its phases and its largest speed magnitude [rad/s].
type Plan = (Phases, f64);

/// Intervals of the scan of the stopping position over the switch t₁ ∈ [0, t_hi].
const SWITCH_GRID: usize = 12;

/// Relative tolerance of the time integration of the jerk-limited phases. At 1e-9 (the
/// tolerance of the sampled mode) a plan on a spline-interpolated load (C² only: the 8(5)
/// pair loses its order at the knots) ended 1.2e-9 rad/s off rest in an independent RK4
/// replay (4.8e-8 with a cruise, a 1° table of the pendulum); at 1e-11 the plan's end is
/// within 5e-10 of rest there, and the analytic loads lose nothing.
const JERK_RTOL: f64 = 1e-11;

/// Relative tolerance of the integration of [`VaryingJerkTrajectory::at`], one integration
/// of the phases from the start: tighter than [`JERK_RTOL`], so that a query reproduces
/// the plan rather than adding its own error (at [`JERK_RTOL`] it ended up to 6e-8 rad/s
/// off rest on the table load at 1e-9, where the RK4 replay of the same plan gave 1.2e-9).
const QUERY_RTOL: f64 = 1e-12;

/// Relative tolerance of [`Frame::verify`]'s goal check.
const GOAL_GUARD: f64 = 1e-7;

/// The rest-to-rest move in the planning frame: start and goal [rad], their holding
/// torques [N·m], and the horizon [s] over which its motions are kept (four times the
/// duration without torque-rate limit, a lower bound of the plan's).
struct Move {
    from: f64,
    to: f64,
    tau0: f64,
    tau_goal: f64,
    horizon: f64,
}

/// The two motions every switch of a move shares, kept as [`Motion`]s: the forward one
/// from rest at the start (u_max up to τ_max, then held), on which the switch state is one
/// partial step from a node, and the goal's one: from rest at the goal backwards in time
/// (the model is even in θ̇, so a motion into the goal run backwards is a forward run from
/// rest there with the speed's sign flipped): the final phase (u_max from τ_min up to
/// the goal's holding torque) reversed, then τ_min held.
struct Paths {
    forward: RefCell<Motion>,
    goal: RefCell<Motion>,
}

impl<L: Load> Frame<'_, L> {
    fn paths(&self, m: &Move) -> Paths {
        let rise = self.rise(m.tau0, m.horizon);
        let forward = Motion::new(
            self.load,
            &self.l,
            ([m.from, 0.0], m.tau0),
            &rise,
            (Extremes::Nodes, JERK_RTOL),
        );
        let final_ramp = (m.tau_goal - self.l.torque_min) / self.u_max;
        let goal = Motion::new(
            self.load,
            &self.l,
            ([m.to, 0.0], m.tau_goal),
            &[(-self.u_max, final_ramp), (0.0, m.horizon)],
            (Extremes::Nodes, JERK_RTOL),
        );
        Paths {
            forward: RefCell::new(forward),
            goal: RefCell::new(goal),
        }
    }

    /// The state at the switch `t1` [s] and the torque there: on the kept forward motion,
    /// or integrated from the start beyond its horizon.
    fn switch(&self, m: &Move, paths: &Paths, t1: f64) -> Result<([f64; 2], f64), OtgError> {
        let r = self.rise(m.tau0, t1);
        let tau1 = m.tau0 + r[0].0 * r[0].1;
        let mut forward = paths.forward.borrow_mut();
        if t1 <= forward.duration() {
            return Ok((forward.at(self.load, t1)?.y, tau1));
        }
        let (y1, _) = self.phase_chain(([m.from, 0.0], m.tau0), &r, Extremes::Nodes)?;
        Ok((y1, tau1))
    }

    /// The stopping position minus the goal for the switch `t1`: where the landing
    /// ([`Self::land`]) is slowest, its end, or where it stalls (NaN where it leaves the
    /// load's domain or is not found).
    fn stop(&self, m: &Move, paths: &Paths, t1: f64) -> f64 {
        if t1 <= 0.0 {
            return m.from - m.to;
        }
        self.switch(m, paths, t1)
            .map_or(f64::NAN, |start| self.stop_from(m, start))
    }

    /// [`Self::stop`] from the switch state `start` ([θ, ω], torque).
    fn stop_from(&self, m: &Move, start: ([f64; 2], f64)) -> f64 {
        self.land(start, m.tau_goal, m.horizon)
            .map_or(f64::NAN, |(_, _, r)| r.min[0] - m.to)
    }

    /// A function of the switch `t1` with the signs and roots of [`Self::stop`], cheaper:
    /// [`Self::leaf_gap`] where it applies, [`Self::stop`] elsewhere.
    fn stop_sign(&self, m: &Move, paths: &Paths, t1: f64) -> f64 {
        if t1 <= 0.0 {
            return m.from - m.to;
        }
        self.switch(m, paths, t1).map_or(f64::NAN, |start| {
            self.leaf_gap(m, paths, start)
                .unwrap_or_else(|| self.stop_from(m, start))
        })
    }

    /// Whether a braking from the moving state `start` ([θ, ω], torque) lands beyond the goal
    /// (> 0) or short of it (< 0), without searching its length, where the landing
    /// lies on its torque hold: the torque falls at u_min to τ_min (reaching P), is held,
    /// and the final phase rises at u_max to the goal's holding torque. Held torques give
    /// an autonomous motion whose paths in the (θ, ω) plane do not cross; the goal's motion
    /// ([`Paths`]) lies on the one that lands exactly, so the braking lands beyond the goal
    /// if P lies above that path (faster at the same position) and short of it below: the
    /// result is ω_P − ω_goal(θ_P) [rad/s]. `None` where that does not apply: the speed
    /// reaches zero in the fall, or the final phase right after it already stops the axis
    /// (then the landing does not hold τ_min: [`Self::land`]'s first trial), or the goal's
    /// path does not reach θ_P moving (P beyond the start of its final phase, or that path
    /// stalls first).
    fn leaf_gap(&self, m: &Move, paths: &Paths, start: ([f64; 2], f64)) -> Option<f64> {
        let fall = self.fall(start.1);
        let (p, ramp) = self
            .phase(start, (self.u_min, fall), Extremes::Minima)
            .ok()?;
        let final_ramp = (m.tau_goal - self.l.torque_min) / self.u_max;
        let (_, last) = self
            .phase(
                (p, self.l.torque_min),
                (self.u_max, final_ramp),
                Extremes::Minima,
            )
            .ok()?;
        if !(ramp.min[1].min(last.min[1]) >= 0.0 && p[1] > 0.0) {
            return None;
        }
        Some(p[1] - goal_speed(self.load, &paths.goal, p[0])?)
    }

    /// The plan switched at the root `t1` of [`Self::stop`]: as is if it keeps the speed
    /// limit in both directions, with a cruise ([`Self::cruise`]) if it passes it forward.
    fn candidate(&self, m: &Move, paths: &Paths, t1: f64) -> Result<Plan, OtgError> {
        let start = self.switch(m, paths, t1)?;
        let (b, _, _) = self.land(start, m.tau_goal, m.horizon)?;
        let r = self.rise(m.tau0, t1);
        let plan = [r[0], r[1], (self.u_min, 0.0), (0.0, 0.0), b[0], b[1], b[2]];
        let range = self.verify(m.from, m.to, &plan)?;
        if range.max[1] <= self.l.speed_max {
            range.check(&self.l)?;
            return Ok((plan, range.peak(&self.l)));
        }
        let (plan, (t1c, sync_peak)) = self.cruise(m, paths, t1, range.max[1])?;
        let w = self.l.speed_max;
        let range = match self.verify(m.from, m.to, &plan) {
            // The replay missed the goal because the sync phase does not peak at the
            // limit: t₁c is a root across a jump of the peak (it reaches zero acceleration
            // on another hump for the switches on either side), not a cruise entry.
            Err(OtgError::NoPlan)
                if (sync_peak - w).abs().partial_cmp(&(GOAL_GUARD * w))
                    != Some(core::cmp::Ordering::Less) =>
            {
                return Err(OtgError::CruiseEntryJumps {
                    switch: t1c,
                    speed: sync_peak,
                    limit: w,
                });
            }
            verified => verified?,
        };
        range.check(&self.l)?;
        Ok((plan, range.peak(&self.l)))
    }

    /// The sync phase from the switch state `start` ([θ, ω], torque): u_min until the
    /// acceleration reaches zero (the speed peaks) within the fall to τ_min, the root by the
    /// Illinois method on the whole fall (on lobed loads the acceleration may change sign
    /// more than once there). Returns its length [s] and the state there. The fall is kept
    /// as a [`Motion`]: each trial is one partial step.
    fn sync_peak(&self, (y1, tau1): ([f64; 2], f64)) -> Result<(f64, [f64; 2]), OtgError> {
        if acceleration(self.load, &self.l, y1, tau1) <= 0.0 {
            return Ok((0.0, y1));
        }
        let fall = self.fall(tau1);
        let motion = RefCell::new(Motion::new(
            self.load,
            &self.l,
            (y1, tau1),
            &[(self.u_min, fall)],
            (Extremes::Nodes, JERK_RTOL),
        ));
        let accel = |d: f64| {
            motion
                .borrow_mut()
                .at(self.load, d)
                .map_or(f64::NAN, |p| p.slope[1])
        };
        let d = illinois(accel, 0.0, fall, ROOT_TOLERANCE);
        Ok((d, motion.borrow_mut().at(self.load, d)?.y))
    }

    /// The plan that cruises at ω_max, for a plan switched at `t1` whose forward speed
    /// peaks at `peak` > ω_max: the switch t₁c ∈ [0, t1] whose sync phase peaks (ω̇ = 0)
    /// exactly at ω_max, the cruise, and the braking whose landing stops at the goal; with
    /// t₁c and the sync phase's peak speed there [rad/s] (ω_max unless t₁c is a root across
    /// a jump of the peak).
    fn cruise(
        &self,
        m: &Move,
        paths: &Paths,
        t1: f64,
        peak: f64,
    ) -> Result<(Phases, (f64, f64)), OtgError> {
        let w = self.l.speed_max;
        let sync_peak = |t1c: f64| self.sync_peak(self.switch(m, paths, t1c)?);
        let t1c = illinois(
            |t: f64| sync_peak(t).map_or(f64::NAN, |(_, y)| y[1] - w),
            0.0,
            t1,
            ROOT_TOLERANCE,
        );
        let (d, yc) = sync_peak(t1c)?;
        let theta_c1 = yc[0];
        // The braking from the cruise at θ_c2 whose landing stops at the goal.
        let land_from = |theta: f64| -> Result<(Brake, [f64; 2]), OtgError> {
            let (b, end, _) = self.land(
                ([theta, w], self.cruise_torque(theta)),
                m.tau_goal,
                m.horizon,
            )?;
            Ok((b, end))
        };
        let over = |theta: f64| land_from(theta).map_or(f64::NAN, |(_, y)| y[0] - m.to);
        let short = over(theta_c1);
        if short.is_nan() || short >= 0.0 {
            return Err(OtgError::VaryingCruise {
                speed: peak,
                limit: w,
            });
        }
        // No braking can start where holding the speed limit needs less torque than τ_min:
        // the landing is searched before the first such point, and if it still falls short
        // of the goal there, the cruise would have to pass it.
        let (end, beyond) = self.braking_reach(theta_c1, m.to);
        let lands_before = over(end) > 0.0;
        if let Some(infeasible) = beyond
            && !lands_before
        {
            return Err(infeasible);
        }
        // The root by the landing itself: on lobed loads `over` may have several roots in
        // the bracket, and the Illinois method's choice among them follows its values.
        let theta_c2 = illinois(over, theta_c1, end, ROOT_TOLERANCE);
        let (b, _) = land_from(theta_c2)?;
        self.check_cruise(theta_c1, theta_c2)?;
        let cruise = (theta_c2 - theta_c1) / w;
        let mean_rate = if cruise > 0.0 {
            (self.cruise_torque(theta_c2) - self.cruise_torque(theta_c1)) / cruise
        } else {
            0.0
        };
        let r = self.rise(m.tau0, t1c);
        let plan = [
            r[0],
            r[1],
            (self.u_min, d),
            (mean_rate, cruise),
            b[0],
            b[1],
            b[2],
        ];
        Ok((plan, (t1c, yc[1])))
    }

    /// How far along [`CRUISE_CHECKS`] + 1 points from `theta_c1` to `to` a braking can
    /// start from the cruise (its torque at least τ_min): the last such point and, if the
    /// cruise torque falls below τ_min before `to`, the [`OtgError::CruiseInfeasible`] of the
    /// first point where it does.
    fn braking_reach(&self, theta_c1: f64, to: f64) -> (f64, Option<OtgError>) {
        let w = self.l.speed_max;
        let (mut prev_theta, mut prev_tau) = (theta_c1, self.cruise_torque(theta_c1));
        for i in 1..=CRUISE_CHECKS {
            let theta = theta_c1 + (to - theta_c1) * i as f64 / CRUISE_CHECKS as f64;
            let tau = self.cruise_torque(theta);
            if tau < self.l.torque_min {
                let torque_rate = (tau - prev_tau) / (theta - prev_theta) * w;
                let error = OtgError::CruiseInfeasible {
                    theta,
                    torque: tau,
                    torque_rate,
                };
                return (prev_theta, Some(error));
            }
            (prev_theta, prev_tau) = (theta, tau);
        }
        (to, None)
    }

    /// The cruise from `theta_c1` to `theta_c2` must be feasible: its torque and torque
    /// rate within the limits at [`CRUISE_CHECKS`] + 1 points.
    fn check_cruise(&self, theta_c1: f64, theta_c2: f64) -> Result<(), OtgError> {
        let w = self.l.speed_max;
        let (mut prev_theta, mut prev_tau) = (theta_c1, self.cruise_torque(theta_c1));
        for i in 1..=CRUISE_CHECKS {
            let theta = theta_c1 + (theta_c2 - theta_c1) * i as f64 / CRUISE_CHECKS as f64;
            let tau = self.cruise_torque(theta);
            let rate = if theta > prev_theta {
                (tau - prev_tau) / (theta - prev_theta) * w
            } else {
                0.0
            };
            if tau > self.l.torque_max
                || tau < self.l.torque_min
                || rate > self.u_max
                || rate < self.u_min
            {
                return Err(OtgError::CruiseInfeasible {
                    theta,
                    torque: tau,
                    torque_rate: rate,
                });
            }
            (prev_theta, prev_tau) = (theta, tau);
        }
        Ok(())
    }
}

/// The speed [rad/s] of the goal's motion ([`Paths`]) where its held part passes `theta`
/// moving (backwards in time, so at ω < 0; its magnitude is returned), integrated on as
/// far as needed: `None` if that part does not reach `theta` moving (it starts below it,
/// or stalls, ends or fails first). The instant is the root of θ(t) − `theta` between two
/// nodes, by Newton's method on partial steps (its slope is ω).
fn goal_speed<L: Load>(load: &L, goal: &RefCell<Motion>, theta: f64) -> Option<f64> {
    let mut motion = goal.borrow_mut();
    let bracket = loop {
        let mut previous: Option<(f64, f64)> = None;
        let mut found = None;
        for (t, y, _) in motion.phase_nodes(1) {
            if y[1] >= 0.0 {
                return None;
            }
            if y[0] <= theta {
                found = previous.map(|(t0, th0)| (t0, t, th0 - theta, y[0] - theta));
                break;
            }
            previous = Some((t, y[0]));
        }
        if let Some(b) = found {
            break b;
        }
        if previous.is_some_and(|(_, th)| th <= theta) || !motion.grow(load).ok()? {
            return None;
        }
    };
    let (lo, hi, g_lo, g_hi) = bracket;
    if g_hi == 0.0 {
        return motion.at_kept(load, hi).ok().map(|p| -p.y[1]);
    }
    let crossing = |t: f64| {
        motion
            .at_kept(load, t)
            .map_or((f64::NAN, f64::NAN), |p| (p.y[0] - theta, p.y[1]))
    };
    let t = newton_bracketed(crossing, lo, hi, g_lo, g_hi);
    motion.at_kept(load, t).ok().map(|p| -p.y[1])
}

/// The shortest plan of the single-switch structure that stops at `to` and keeps
/// all limits, and its largest speed magnitude. The stopping position need not be
/// monotone in t₁ (lobed loads), so it is scanned on [`SWITCH_GRID`] equal intervals of
/// [0, t_hi], t_hi the first point of the doubling bracket where the stop lies beyond the
/// goal, and every sign change is refined by the Illinois method; each root gives a
/// candidate ([`Frame::candidate`]). A pair of roots within one grid interval (a stop
/// that crosses the goal twice between two grid points) is not seen, nor is a root
/// beyond t_hi: then a shorter plan may exist, but no returned plan breaks a limit, since
/// every candidate is replayed and checked. A sign change across a jump of the stop
/// (the landing stalls on the way for the earlier switches) is no root
/// ([`OtgError::StopJumps`]). With no admissible candidate the error of the first sign
/// change is returned. The scan and the roots use [`Frame::stop_sign`], which has the
/// stop's signs and roots but needs no search of the braking where it applies.
fn solve<L: Load>(frame: &Frame<'_, L>, from: f64, to: f64, lower: f64) -> Result<Plan, OtgError> {
    let m = Move {
        from,
        to,
        tau0: frame.load.torque(from) / frame.l.gear,
        tau_goal: frame.load.torque(to) / frame.l.gear,
        horizon: 4.0 * lower,
    };
    let paths = frame.paths(&m);
    let stop = |t1: f64| frame.stop_sign(&m, &paths, t1);
    let (_, (hi, stop_hi)) = bracket(&stop, 0.0, 0.5 * lower, true)?;
    let mut best: Option<Plan> = None;
    let mut refused = None;
    let (mut t_prev, mut s_prev) = (0.0, from - to);
    for i in 1..=SWITCH_GRID {
        let t = hi * i as f64 / SWITCH_GRID as f64;
        // The bracket's end is already evaluated; the scan's ends start the root search.
        let s = if t == hi { stop_hi } else { stop(t) };
        if s.is_nan() {
            continue;
        }
        if (s > 0.0) != (s_prev > 0.0) {
            let root = illinois_from(stop, t_prev, t, s_prev, s, ROOT_TOLERANCE);
            match frame.candidate(&m, &paths, root) {
                Ok(plan) => {
                    let duration = |p: &Plan| p.0.iter().map(|q| q.1).sum::<f64>();
                    if best.as_ref().is_none_or(|b| duration(&plan) < duration(b)) {
                        best = Some(plan);
                    }
                }
                Err(OtgError::NoPlan) => {
                    let at_root = frame.stop(&m, &paths, root);
                    if at_root.abs() > GOAL_GUARD * (to - from) {
                        // A sign change across a jump of the stop, not a root.
                        refused.get_or_insert(OtgError::StopJumps {
                            switch: root,
                            stop: at_root + to,
                        });
                    } else {
                        refused.get_or_insert(OtgError::NoPlan);
                    }
                }
                Err(e) => {
                    refused.get_or_insert(e);
                }
            }
        }
        (t_prev, s_prev) = (t, s);
    }
    best.ok_or_else(|| refused.unwrap_or(OtgError::NoPlan))
}

/// The worst-case constant-limit jerk-limited plan (what a planner with constant limits,
/// such as Ruckig, must use) and what it needs when executed on the true model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstCaseExecution {
    /// Duration of the constant-limit plan \[s\].
    pub duration: f64,
    /// Largest motor torque the true model needs along the plan, as a fraction of its limit
    /// (τ/τ_max or τ/τ_min, whichever is larger; > 1 violates the torque limit).
    pub torque_ratio: f64,
    /// Largest torque rate the true model needs, as a fraction of its limit (> 1 violates).
    pub torque_rate_ratio: f64,
}

/// Points at which [`worst_case_execution`] evaluates the plan on the true model.
pub const EXECUTION_POINTS: usize = 4000;

/// Plans the move with constant kinematic limits from the worst case over the move
/// (acceleration and deceleration from the torque limits, the largest inertia and the
/// load torque, see [`worst_case_duration`](crate::otg::worst_case_duration); jerk
/// G u / J_max) with the exact constant-dynamics planner, then executes it on the true
/// model: τ = (J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ))/G at [`EXECUTION_POINTS`] + 1 instants, and
/// the torque rate as the difference quotient between them (the mean over each interval,
/// so it never exceeds the true largest rate). `None` if the worst case leaves no
/// acceleration.
///
/// # Errors
/// As [`VaryingJerkTrajectory::new`] for the validation of the move and limits
/// ([`OtgError::VaryingCruise`] excepted: the constant plan may cruise).
pub fn worst_case_execution<L: Load>(
    load: &L,
    limits: &VaryingJerkLimits,
    from: f64,
    to: f64,
) -> Result<Option<WorstCaseExecution>, OtgError> {
    rest_to_rest_duration(load, &limits.base, from, to)?;
    let b = &limits.base;
    let (up, down, j_max) = super::phase_plane::worst_case_limits(load, b, from, to);
    if up <= 0.0 || down <= 0.0 {
        return Ok(None);
    }
    let kinematic = crate::otg::OtgLimits {
        torque_rate_min: b.gear * limits.torque_rate_min / j_max,
        torque_rate_max: b.gear * limits.torque_rate_max / j_max,
        torque_min: -down,
        torque_max: up,
        speed_min: b.speed_min,
        speed_max: b.speed_max,
    };
    // The sample time is not used by the continuous planner.
    let axis = crate::otg::OtgAxis::new(1.0, 1.0, 0.0, kinematic, 1e-3)?;
    let start = AxisState {
        position: from,
        ..AxisState::default()
    };
    let target = crate::otg::OtgTarget {
        position: to,
        speed: 0.0,
    };
    let plan = crate::otg::ContinuousTrajectory::new(&axis, &start, &target)?;
    let duration = plan.duration();
    let torque = |t: f64| {
        let (s, _) = plan.at(t);
        let (jl, djl) = load.inertia(s.position);
        let j = b.constant_inertia + jl;
        (j * s.torque + 0.5 * djl * s.speed * s.speed + load.torque(s.position)) / b.gear
    };
    let dt = duration / EXECUTION_POINTS as f64;
    let (mut torque_ratio, mut torque_rate_ratio) = (0.0_f64, 0.0_f64);
    let mut prev = torque(0.0);
    for i in 1..=EXECUTION_POINTS {
        let tau = torque(i as f64 * dt);
        let rate = (tau - prev) / dt;
        torque_ratio = torque_ratio.max((tau / b.torque_max).max(tau / b.torque_min));
        torque_rate_ratio = torque_rate_ratio
            .max((rate / limits.torque_rate_max).max(rate / limits.torque_rate_min));
        prev = tau;
    }
    Ok(Some(WorstCaseExecution {
        duration,
        torque_ratio,
        torque_rate_ratio,
    }))
}

//! Varying dynamics with a torque-rate limit (issue 7): the axis
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ, τ̇ = u (SPEC §5–§6), u_min ≤ u ≤ u_max,
//! τ_min ≤ τ ≤ τ_max, |ω| ≤ ω_max, rest to rest (τ = T_l/G at both ends), continuous time.
//!
//! The thesis's construction (§2.6, eq. 2.68–2.73) with the exact model: the forward path
//! raises the torque at u_max to τ_max and holds it; at the switching instant t₁ the sync
//! phase lowers it at u_min to τ_min, which is held until the final phase raises it at
//! u_max to the goal's holding torque T_l(θ_f)/G. For a given t₁ the start of the final
//! phase is the first root of the slowest speed of the braking (ω = 0 when the torque
//! arrives, the axis never stopping or reversing before), and t₁ is a root of the
//! stopping position minus θ_f; roots are located by the Illinois method to 1e-13 s.
//! On lobed loads the stopping position is not monotone in t₁: it is scanned on 12
//! intervals and every root is a candidate, replayed and checked against the speed limit
//! in both directions ([`OtgError::SpeedLimitBroken`] names position and speed); the
//! shortest admissible candidate is the plan. That is the time-optimal plan within the
//! thesis's single-switch structure (as far as the scan finds its roots: a pair of roots
//! within one scan interval is missed), not the time-optimal control of the lobed axis,
//! which may need several switches (accelerating again after a lobe) that this structure
//! cannot express; such moves may be refused. Every phase is integrated in time with the
//! adaptive Dormand–Prince 5(4) integration of the varying module (relative tolerance
//! 1e-10 on θ and ω); torque and torque rate are exact by construction (piecewise-linear
//! torque).
//!
//! If a candidate would pass the speed limit forward, a cruise at ω_max is inserted: t₁
//! becomes the root in [0, t₁] of the sync phase's peak speed (where ω̇ = 0) minus ω_max
//! (the plan with cruise is replayed too: a later hump above the limit refuses it), the
//! cruise holds ω = ω_max with the torque that holds that speed,
//! τ_c(θ) = (T_l(θ) + ½ J'(θ) ω_max²)/G, and the braking starts at the cruise position whose landing stops at θ_f. The cruise
//! torque and its rate τ_c'(θ) ω_max are checked against the limits at 257 points
//! ([`OtgError::CruiseInfeasible`] names the position); a plan whose braking would have to
//! start before the cruise is reached is refused ([`OtgError::VaryingCruise`]). The landing
//! from the sync peak is the plan without cruise switched at that t₁ (the same phases from
//! the same state), so this happens exactly where the stopping position is not monotone
//! in t₁: loads whose torque and inertia vary within the move so much that the speed
//! has several humps (tests/otg_varying.rs: nine lobes per radian).

use super::phase_plane::{
    CRUISE_CHECKS, Mirrored, PHASE_RTOL, ROOT_TOLERANCE, VaryingLimits, adaptive, cruise_torque,
    rest_to_rest_duration, unmirror,
};
use crate::error::InvalidValue;
use crate::load::Load;
use crate::numerics::{dormand_prince_step, illinois};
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
/// to the integration's relative tolerance (1e-10).
const SPEED_SLACK: f64 = 1e-9;

/// The states [θ, ω] of a motion where its speed is largest and smallest (forward and
/// backward extremes).
#[derive(Debug, Clone, Copy)]
pub(super) struct SpeedRange {
    /// The state with the largest ω.
    pub(super) max: [f64; 2],
    /// The state with the smallest ω (most backward).
    pub(super) min: [f64; 2],
}

impl SpeedRange {
    fn new(y: [f64; 2]) -> Self {
        Self { max: y, min: y }
    }

    fn include(&mut self, y: [f64; 2]) {
        if y[1] > self.max[1] {
            self.max = y;
        }
        if y[1] < self.min[1] {
            self.min = y;
        }
    }

    fn merge(&mut self, other: &Self) {
        self.include(other.max);
        self.include(other.min);
    }

    /// Largest speed magnitude [rad/s].
    pub(super) fn magnitude(&self) -> f64 {
        self.max[1].max(-self.min[1])
    }

    /// [`OtgError::SpeedLimitBroken`] at the extreme beyond ±`limit` [rad/s] (relative
    /// slack [`SPEED_SLACK`]), forward first.
    fn check(&self, limit: f64) -> Result<(), OtgError> {
        match [self.max, self.min]
            .into_iter()
            .find(|y| y[1].abs() > limit * (1.0 + SPEED_SLACK))
        {
            Some([theta, speed]) => Err(OtgError::SpeedLimitBroken {
                theta,
                speed,
                limit,
            }),
            None => Ok(()),
        }
    }
}

/// [θ, ω] of the true model after `dur` \[s\] from `y` with the torque τ(t) = `tau` + `u` t,
/// by the adaptive Dormand–Prince integration in time (relative tolerance 1e-10), and the
/// extremes of the speed on the way: at the accepted steps, and within a step where the
/// acceleration changes sign the speed at the extreme of the cubic Hermite interpolant of
/// ω ([`step_peak`]), integrated there by a partial step. With `u` = 0 and `y` at rest
/// this is also the time-reversed motion (the model is even in θ̇): from rest at the goal
/// it runs the braking phase backwards, with the speed's sign flipped.
pub(super) fn integrate_phase<L: Load>(
    load: &L,
    l: &VaryingLimits,
    y: [f64; 2],
    tau: f64,
    u: f64,
    dur: f64,
) -> Result<([f64; 2], SpeedRange), OtgError> {
    let mut range = SpeedRange::new(y);
    if dur <= 0.0 {
        return Ok((y, range));
    }
    let (g, jr) = (l.gear, l.constant_inertia);
    let rhs = |t: f64, y: [f64; 2]| {
        let (jl, djl) = load.inertia(y[0]);
        let acc = (g * (tau + u * t) - load.torque(y[0]) - 0.5 * djl * y[1] * y[1]) / (jr + jl);
        [y[1], acc]
    };
    let end = adaptive(&rhs, 0.0, y, dur, |a, b| {
        range.include(b.1);
        // A maximum (s = 1) or minimum (s = −1) of ω inside the step: the state at the
        // extreme of the interpolant, by a partial step from `a`.
        let s = if a.2[1] > 0.0 && b.2[1] <= 0.0 {
            1.0
        } else if a.2[1] < 0.0 && b.2[1] >= 0.0 {
            -1.0
        } else {
            return Ok(());
        };
        let dt = b.0 - a.0;
        let x = step_peak(dt, [s * a.1[1], s * b.1[1]], [s * a.2[1], s * b.2[1]]);
        range.include(dormand_prince_step(&rhs, a.0, a.1, x * dt, a.2, PHASE_RTOL).0);
        Ok(())
    })?;
    Ok((end, range))
}

/// Where within a step of length `dt` [s] with end speeds `w` and end accelerations `acc`
/// (the first > 0 ≥ the second) the speed peaks, as a fraction x ∈ (0, 1] of the step: the
/// maximum of the cubic Hermite interpolant ω(x) = c₀ + c₁ x + c₂ x² + c₃ x³, the root of
/// ω'(x) = c₁ + 2 c₂ x + 3 c₃ x² there. Near its maximum ω is flat, so the speed taken
/// there is within ½ ω̈ (δx dt)² of the maximum for an error δx of the interpolant's peak.
fn step_peak(dt: f64, w: [f64; 2], acc: [f64; 2]) -> f64 {
    let (m0, m1) = (dt * acc[0], dt * acc[1]);
    let c1 = m0;
    let c2 = -3.0 * w[0] - 2.0 * m0 + 3.0 * w[1] - m1;
    let c3 = 2.0 * w[0] + m0 - 2.0 * w[1] + m1;
    // ω'(0) = m0 > 0 ≥ ω'(1) = m1: one root in (0, 1]; the stable quadratic formula.
    let disc = (c2 * c2 - 3.0 * c1 * c3).max(0.0);
    let q = -(c2 + crate::math::sqrt(disc).copysign(c2));
    let roots = [if c3 != 0.0 { q / (3.0 * c3) } else { f64::NAN }, c1 / q];
    roots
        .into_iter()
        .find(|x| (0.0..=1.0).contains(x))
        .unwrap_or(1.0)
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
    /// [θ, ω] after `dur` [s] of torque rate `u` from torque `tau`, and the extremes of
    /// the speed on the way.
    fn phase(
        &self,
        y: [f64; 2],
        tau: f64,
        u: f64,
        dur: f64,
    ) -> Result<([f64; 2], SpeedRange), OtgError> {
        integrate_phase(self.load, &self.l, y, tau, u, dur)
    }

    /// The forward phases for switch `t1`: u_max until τ_max, then hold.
    fn rise(&self, tau0: f64, t1: f64) -> [(f64, f64); 2] {
        let rise = ((self.l.torque_max - tau0) / self.u_max).max(0.0);
        [(self.u_max, t1.min(rise)), (0.0, (t1 - rise).max(0.0))]
    }

    /// The braking phases from torque `tau1` for brake length `s`: u_min until τ_min,
    /// hold, then u_max up to `tau_goal`.
    fn brake(&self, tau1: f64, tau_goal: f64, s: f64) -> [(f64, f64); 3] {
        let fall = (tau1 - self.l.torque_min) / -self.u_min;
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
    fn land(&self, y1: [f64; 2], tau1: f64, tau_goal: f64) -> Result<[(f64, f64); 3], OtgError> {
        let slowest = |s: f64| -> f64 {
            self.phase_chain(y1, tau1, &self.brake(tau1, tau_goal, s))
                .map_or(f64::NAN, |(_, r)| r.min[1])
        };
        // No braking leaves the axis moving; from the full torque reversal on, widen until
        // the axis stops on the way.
        let (lo, hi) = bracket(
            &slowest,
            0.0,
            (tau1 - self.l.torque_min) / -self.u_min,
            false,
        )?;
        Ok(self.brake(tau1, tau_goal, illinois(slowest, lo, hi, ROOT_TOLERANCE)))
    }

    /// The torque that holds the speed limit at θ: (T_l + ½ J' ω_max²)/G [N·m].
    fn cruise_torque(&self, theta: f64) -> f64 {
        cruise_torque(self.load, &self.l, theta)
    }

    /// Integrates `phases` from the moving state `y` with torque `tau`.
    fn phase_chain(
        &self,
        mut y: [f64; 2],
        mut tau: f64,
        phases: &[(f64, f64)],
    ) -> Result<([f64; 2], SpeedRange), OtgError> {
        let mut range = SpeedRange::new(y);
        for &(u, dur) in phases {
            let (next, r) = self.phase(y, tau, u, dur)?;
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
                let (next, r) = self.phase(y, tau, u, dt)?;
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
        let (end, _, _, range) = self.run(from, plan, f64::INFINITY)?;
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
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0, speed_max: 10.0,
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
    /// needs more torque or torque rate than allowed, [`OtgError::VaryingCruise`] if
    /// the braking would have to start before the cruise is reached, or
    /// [`OtgError::SpeedLimitBroken`] if the plan would pass the speed limit in either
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
        let b = &limits.base;
        let (sign, (phases, peak)) = if to > from {
            (
                1.0,
                solve(&Self::frame(load, limits, 1.0), from, to, lower)?,
            )
        } else {
            let mirrored = Mirrored(load);
            let frame = Self::frame(&mirrored, limits, -1.0);
            let (phases, peak) = solve(&frame, -from, -to, lower).map_err(unmirror)?;
            (-1.0, (phases, peak))
        };
        Ok(Self {
            load,
            limits: *limits,
            sign,
            from,
            duration: phases.iter().map(|p| p.1).sum(),
            phases,
            peak_speed: peak.min(b.speed_max),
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
                l: VaryingLimits {
                    torque_min: -b.torque_max,
                    torque_max: -b.torque_min,
                    ..*b
                },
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
            Self::frame(self.load, &self.limits, 1.0).run(self.from, &self.phases, t)?
        } else {
            let mirrored = Mirrored(self.load);
            Self::frame(&mirrored, &self.limits, -1.0).run(-self.from, &self.phases, t)?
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
/// `hi` is halved back towards `lo`.
fn bracket(
    g: &impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    positive: bool,
) -> Result<(f64, f64), OtgError> {
    for _ in 0..200 {
        let v = g(hi);
        if v.is_nan() {
            hi = 0.5 * (lo + hi);
        } else if v != 0.0 && (v > 0.0) == positive {
            return Ok((lo, hi));
        } else {
            let step = hi - lo;
            lo = hi;
            hi += 2.0 * step;
        }
    }
    Err(OtgError::NoPlan)
}

/// The three braking phases (torque rate, duration).
type Brake = [(f64, f64); 3];

/// A plan: the seven phases (index 3 the cruise) and its largest speed magnitude [rad/s].
type Plan = ([(f64, f64); 7], f64);

/// Intervals of the scan of the stopping position over the switch t₁ ∈ [0, t_hi].
const SWITCH_GRID: usize = 12;

/// Relative tolerance of [`Frame::verify`]'s goal check.
const GOAL_GUARD: f64 = 1e-7;

/// The rest-to-rest move in the planning frame: start and goal [rad] and their holding
/// torques [N·m].
struct Move {
    from: f64,
    to: f64,
    tau0: f64,
    tau_goal: f64,
}

impl<L: Load> Frame<'_, L> {
    /// The state at the switch `t1` [s] and the torque there.
    fn switch(&self, m: &Move, t1: f64) -> Result<([f64; 2], f64), OtgError> {
        let r = self.rise(m.tau0, t1);
        let (y1, _) = self.phase_chain([m.from, 0.0], m.tau0, &r)?;
        Ok((y1, m.tau0 + r[0].0 * r[0].1))
    }

    /// The stopping position minus the goal for the switch `t1`: where the landing
    /// ([`Self::land`]) is slowest, its end, or where it stalls (NaN where it leaves the
    /// load's domain or is not found).
    fn stop(&self, m: &Move, t1: f64) -> f64 {
        if t1 <= 0.0 {
            return m.from - m.to;
        }
        self.switch(m, t1)
            .and_then(|(y1, tau1)| {
                let b = self.land(y1, tau1, m.tau_goal)?;
                self.phase_chain(y1, tau1, &b)
            })
            .map_or(f64::NAN, |(_, r)| r.min[0] - m.to)
    }

    /// The plan switched at the root `t1` of [`Self::stop`]: as is if it keeps the speed
    /// limit in both directions, with a cruise ([`Self::cruise`]) if it passes it forward.
    fn candidate(&self, m: &Move, t1: f64) -> Result<Plan, OtgError> {
        let (y1, tau1) = self.switch(m, t1)?;
        let b = self.land(y1, tau1, m.tau_goal)?;
        let r = self.rise(m.tau0, t1);
        let plan = [r[0], r[1], (self.u_min, 0.0), (0.0, 0.0), b[0], b[1], b[2]];
        let range = self.verify(m.from, m.to, &plan)?;
        let w = self.l.speed_max;
        if range.max[1] <= w {
            range.check(w)?;
            return Ok((plan, range.magnitude()));
        }
        let plan = self.cruise(m, t1, range.max[1])?;
        let range = self.verify(m.from, m.to, &plan)?;
        range.check(w)?;
        Ok((plan, range.magnitude()))
    }

    /// The plan that cruises at ω_max, for a plan switched at `t1` whose forward speed
    /// peaks at `peak` > ω_max: the switch t₁c ∈ [0, t1] whose sync phase peaks (ω̇ = 0)
    /// exactly at ω_max, the cruise, and the braking whose landing stops at the goal.
    fn cruise(&self, m: &Move, t1: f64, peak: f64) -> Result<[(f64, f64); 7], OtgError> {
        let w = self.l.speed_max;
        let sync_peak = |t1c: f64| -> Result<(f64, [f64; 2]), OtgError> {
            let (y1, tau1) = self.switch(m, t1c)?;
            let fall = (tau1 - self.l.torque_min) / -self.u_min;
            let accel = |d: f64| -> f64 {
                self.phase(y1, tau1, self.u_min, d)
                    .map_or(f64::NAN, |(y, _)| {
                        let tau = tau1 + self.u_min * d;
                        let (jl, djl) = self.load.inertia(y[0]);
                        (self.l.gear * tau - self.load.torque(y[0]) - 0.5 * djl * y[1] * y[1])
                            / (self.l.constant_inertia + jl)
                    })
            };
            let d = if accel(0.0) <= 0.0 {
                0.0
            } else {
                illinois(accel, 0.0, fall, ROOT_TOLERANCE)
            };
            let (y, _) = self.phase(y1, tau1, self.u_min, d)?;
            Ok((d, y))
        };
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
            let (y, tau) = ([theta, w], self.cruise_torque(theta));
            let b = self.land(y, tau, m.tau_goal)?;
            Ok((b, self.phase_chain(y, tau, &b)?.0))
        };
        let over = |theta: f64| land_from(theta).map_or(f64::NAN, |(_, y)| y[0] - m.to);
        let short = over(theta_c1);
        if short.is_nan() || short >= 0.0 {
            return Err(OtgError::VaryingCruise {
                speed: peak,
                limit: w,
            });
        }
        let theta_c2 = illinois(over, theta_c1, m.to, ROOT_TOLERANCE);
        let (b, _) = land_from(theta_c2)?;
        self.check_cruise(theta_c1, theta_c2)?;
        let cruise = (theta_c2 - theta_c1) / w;
        let mean_rate = if cruise > 0.0 {
            (self.cruise_torque(theta_c2) - self.cruise_torque(theta_c1)) / cruise
        } else {
            0.0
        };
        let r = self.rise(m.tau0, t1c);
        Ok([
            r[0],
            r[1],
            (self.u_min, d),
            (mean_rate, cruise),
            b[0],
            b[1],
            b[2],
        ])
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

/// The shortest plan of the thesis's single-switch structure that stops at `to` and keeps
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
/// change is returned.
fn solve<L: Load>(frame: &Frame<'_, L>, from: f64, to: f64, lower: f64) -> Result<Plan, OtgError> {
    let m = Move {
        from,
        to,
        tau0: frame.load.torque(from) / frame.l.gear,
        tau_goal: frame.load.torque(to) / frame.l.gear,
    };
    let stop = |t1: f64| frame.stop(&m, t1);
    let (_, hi) = bracket(&stop, 0.0, 0.5 * lower, true)?;
    let mut best: Option<Plan> = None;
    let mut refused = None;
    let (mut t_prev, mut s_prev) = (0.0, from - to);
    for i in 1..=SWITCH_GRID {
        let t = hi * i as f64 / SWITCH_GRID as f64;
        let s = stop(t);
        if s.is_nan() {
            continue;
        }
        if (s > 0.0) != (s_prev > 0.0) {
            let root = illinois(stop, t_prev, t, ROOT_TOLERANCE);
            match frame.candidate(&m, root) {
                Ok(plan) => {
                    let duration = |p: &Plan| p.0.iter().map(|q| q.1).sum::<f64>();
                    if best.as_ref().is_none_or(|b| duration(&plan) < duration(b)) {
                        best = Some(plan);
                    }
                }
                Err(OtgError::NoPlan) if stop(root).abs() > GOAL_GUARD * (to - from) => {
                    // A sign change across a jump of the stop, not a root.
                    refused.get_or_insert(OtgError::StopJumps {
                        switch: root,
                        stop: stop(root) + to,
                    });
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
        speed_min: -b.speed_max,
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

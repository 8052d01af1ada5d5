//! Varying dynamics with a torque-rate limit (issue 7): the axis
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ, τ̇ = u (SPEC §5–§6), u_min ≤ u ≤ u_max,
//! τ_min ≤ τ ≤ τ_max, |ω| ≤ ω_max, rest to rest (τ = T_l/G at both ends), continuous time.
//!
//! The thesis's construction (§2.6, eq. 2.68–2.73) with the exact model: the forward path
//! raises the torque at u_max to τ_max and holds it; at the switching instant t₁ the sync
//! phase lowers it at u_min to τ_min, which is held until the final phase raises it at
//! u_max to the goal's holding torque T_l(θ_f)/G. For a given t₁ the start of the final
//! phase is the root of the end speed (ω = 0 when the torque arrives), and t₁ is the root
//! of the stopping position minus θ_f; both roots are located by the Illinois method to
//! 1e-13 s. Every phase is integrated in time with the adaptive Dormand–Prince 5(4)
//! integration of the varying module (relative tolerance 1e-10 on θ and ω); torque and
//! torque rate are exact by construction (piecewise-linear torque).
//!
//! If that plan would pass the speed limit, a cruise at ω_max is inserted: t₁ becomes the
//! root of the sync phase's peak speed (where ω̇ = 0) minus ω_max, the cruise holds
//! ω = ω_max with the torque that holds that speed, τ_c(θ) = (T_l(θ) + ½ J'(θ) ω_max²)/G,
//! and the braking starts at the cruise position whose landing stops at θ_f. The cruise
//! torque and its rate τ_c'(θ) ω_max are checked against the limits at 257 points
//! ([`OtgError::CruiseInfeasible`] names the position); a plan whose braking would have to
//! start before the cruise is reached is refused ([`OtgError::VaryingCruise`]). The landing
//! from the sync peak is the plan without cruise switched at that t₁ (the same phases from
//! the same state), so this happens exactly where the stopping position is not monotone
//! in t₁: loads whose torque and inertia vary within the move so much that the speed
//! has several humps (tests/otg_varying.rs: nine lobes per radian).

use super::axis::AxisState;
use super::axis::OtgError;
use super::varying::{
    CRUISE_CHECKS, Mirrored, PHASE_RTOL, VaryingLimits, adaptive, bisect, cruise_torque, dp_step,
    rest_to_rest_duration, unmirror,
};
use crate::error::InvalidValue;
use crate::load::Load;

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

/// [θ, ω] of the true model after `dur` \[s\] from `y` with the torque τ(t) = `tau` + `u` t,
/// by the adaptive Dormand–Prince integration in time (relative tolerance 1e-10), and the
/// largest speed on the way: at the accepted steps, and within a step where the
/// acceleration falls through zero the speed at the maximum of the cubic Hermite
/// interpolant of ω ([`step_peak`]), integrated there by a partial step. With `u` = 0 and `y` at rest this is also the
/// time-reversed motion (the model is even in θ̇): from rest at the goal it runs the
/// braking phase backwards, with the speed's sign flipped.
pub(super) fn integrate_phase<L: Load>(
    load: &L,
    l: &VaryingLimits,
    y: [f64; 2],
    tau: f64,
    u: f64,
    dur: f64,
) -> Result<([f64; 2], f64), OtgError> {
    let mut peak = y[1];
    if dur <= 0.0 {
        return Ok((y, peak));
    }
    let (g, jr) = (l.gear, l.constant_inertia);
    let rhs = |t: f64, y: [f64; 2]| {
        let (jl, djl) = load.inertia(y[0]);
        let acc = (g * (tau + u * t) - load.torque(y[0]) - 0.5 * djl * y[1] * y[1]) / (jr + jl);
        [y[1], acc]
    };
    let end = adaptive(&rhs, 0.0, y, dur, |a, b| {
        peak = peak.max(b.1[1]);
        if a.2[1] > 0.0 && b.2[1] <= 0.0 {
            // The speed at the maximum of the interpolant, by a partial step from `a`.
            let dt = b.0 - a.0;
            let x = step_peak(dt, [a.1[1], b.1[1]], [a.2[1], b.2[1]]);
            peak = peak.max(dp_step(&rhs, a.0, a.1, x * dt, a.2, PHASE_RTOL).0[1]);
        }
        Ok(())
    })?;
    Ok((end, peak))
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
    /// [θ, ω] after `dur` [s] of torque rate `u` from torque `tau`, and the largest speed
    /// met at an accepted step.
    fn phase(&self, y: [f64; 2], tau: f64, u: f64, dur: f64) -> Result<([f64; 2], f64), OtgError> {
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

    /// The braking phases from the moving state `y1` with torque `tau1` whose final phase
    /// ends at ω = 0.
    fn land(&self, y1: [f64; 2], tau1: f64, tau_goal: f64) -> Result<[(f64, f64); 3], OtgError> {
        let speed = |s: f64| -> f64 {
            self.phase_chain(y1, tau1, &self.brake(tau1, tau_goal, s))
                .map_or(f64::NAN, |(y, _)| y[1])
        };
        // No braking leaves the axis moving; from the full torque reversal on, widen until
        // the final phase ends moving backwards.
        let (lo, hi) = bracket(&speed, 0.0, (tau1 - self.l.torque_min) / -self.u_min, false)?;
        Ok(self.brake(tau1, tau_goal, bisect(speed, lo, hi)))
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
    ) -> Result<([f64; 2], f64), OtgError> {
        let mut peak = y[1];
        for &(u, dur) in phases {
            let (next, p) = self.phase(y, tau, u, dur)?;
            y = next;
            tau += u * dur;
            peak = peak.max(p);
        }
        Ok((y, peak))
    }

    /// Runs a plan (seven phases, index 3 the cruise) from rest at `from` for `t` [s]:
    /// [θ, ω], torque and the torque rate applied at `t` (the mean over the cruise there).
    fn run(
        &self,
        from: f64,
        plan: &[(f64, f64); 7],
        t: f64,
    ) -> Result<([f64; 2], f64, f64), OtgError> {
        let (mut y, mut tau) = ([from, 0.0], self.load.torque(from) / self.l.gear);
        let mut left = t;
        for (i, &(u, d)) in plan.iter().enumerate() {
            let dt = d.min(left);
            if i == 3 {
                y = [y[0] + y[1] * dt, y[1]];
                if d > 0.0 {
                    tau = self.cruise_torque(y[0]);
                }
            } else {
                y = self.phase(y, tau, u, dt)?.0;
                tau += u * dt;
            }
            if left < d {
                return Ok((y, tau, u));
            }
            left -= d;
        }
        Ok((y, tau, 0.0))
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
    /// needs more torque or torque rate than allowed, or [`OtgError::VaryingCruise`] if
    /// the braking would have to start before the cruise is reached.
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
        let (y, tau, u) = if self.sign > 0.0 {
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

/// The plan (seven phases) whose landing stops at `to`, and its peak speed.
fn solve<L: Load>(
    frame: &Frame<'_, L>,
    from: f64,
    to: f64,
    lower: f64,
) -> Result<([(f64, f64); 7], f64), OtgError> {
    let tau0 = frame.load.torque(from) / frame.l.gear;
    let tau_goal = frame.load.torque(to) / frame.l.gear;
    // The state at the switch t₁.
    let switch = |t1: f64| -> Result<([f64; 2], f64), OtgError> {
        let r = frame.rise(tau0, t1);
        let (y1, _) = frame.phase_chain([from, 0.0], tau0, &r)?;
        Ok((y1, tau0 + r[0].0 * r[0].1))
    };
    let stop = |t1: f64| -> f64 {
        if t1 <= 0.0 {
            return from - to;
        }
        switch(t1)
            .and_then(|(y1, tau1)| {
                let b = frame.land(y1, tau1, tau_goal)?;
                frame.phase_chain(y1, tau1, &b)
            })
            .map_or(f64::NAN, |(y, _)| y[0] - to)
    };
    let (lo, hi) = bracket(&stop, 0.0, 0.5 * lower, true)?;
    let t1 = bisect(stop, lo, hi);
    let (y1, tau1) = switch(t1)?;
    let b = frame.land(y1, tau1, tau_goal)?;
    let r = frame.rise(tau0, t1);
    let (_, peak) = frame.phase_chain(y1, tau1, &b)?;
    let w = frame.l.speed_max;
    if peak <= w {
        return Ok((
            [r[0], r[1], (frame.u_min, 0.0), (0.0, 0.0), b[0], b[1], b[2]],
            peak,
        ));
    }
    // Cruise. The sync phase from the switch at `t1c` peaks (ω̇ = 0) exactly at ω_max.
    let sync_peak = |t1c: f64| -> Result<(f64, [f64; 2], f64), OtgError> {
        let (y1, tau1) = switch(t1c)?;
        let fall = (tau1 - frame.l.torque_min) / -frame.u_min;
        let accel = |d: f64| -> f64 {
            frame
                .phase(y1, tau1, frame.u_min, d)
                .map_or(f64::NAN, |(y, _)| {
                    let tau = tau1 + frame.u_min * d;
                    let (jl, djl) = frame.load.inertia(y[0]);
                    (frame.l.gear * tau - frame.load.torque(y[0]) - 0.5 * djl * y[1] * y[1])
                        / (frame.l.constant_inertia + jl)
                })
        };
        let d = if accel(0.0) <= 0.0 {
            0.0
        } else {
            bisect(accel, 0.0, fall)
        };
        let (y, _) = frame.phase(y1, tau1, frame.u_min, d)?;
        Ok((d, y, tau1 + frame.u_min * d))
    };
    let t1c = bisect(
        |t: f64| sync_peak(t).map_or(f64::NAN, |(_, y, _)| y[1] - w),
        0.0,
        t1,
    );
    let (d, yc, _) = sync_peak(t1c)?;
    let theta_c1 = yc[0];
    // The braking from the cruise at θ_c2 whose landing stops at `to`.
    let land_from = |theta: f64| -> Result<(Brake, [f64; 2]), OtgError> {
        let (y, tau) = ([theta, w], frame.cruise_torque(theta));
        let b = frame.land(y, tau, tau_goal)?;
        Ok((b, frame.phase_chain(y, tau, &b)?.0))
    };
    let over = |theta: f64| land_from(theta).map_or(f64::NAN, |(_, y)| y[0] - to);
    let short = over(theta_c1);
    if short.is_nan() || short >= 0.0 {
        return Err(OtgError::VaryingCruise {
            speed: peak,
            limit: w,
        });
    }
    let theta_c2 = bisect(over, theta_c1, to);
    let (b, _) = land_from(theta_c2)?;
    // The cruise must be feasible: its torque and torque rate within the limits.
    let (mut prev_theta, mut prev_tau) = (theta_c1, frame.cruise_torque(theta_c1));
    for i in 1..=CRUISE_CHECKS {
        let theta = theta_c1 + (theta_c2 - theta_c1) * i as f64 / CRUISE_CHECKS as f64;
        let tau = frame.cruise_torque(theta);
        let rate = if theta > prev_theta {
            (tau - prev_tau) / (theta - prev_theta) * w
        } else {
            0.0
        };
        if tau > frame.l.torque_max
            || tau < frame.l.torque_min
            || rate > frame.u_max
            || rate < frame.u_min
        {
            return Err(OtgError::CruiseInfeasible {
                theta,
                torque: tau,
                torque_rate: rate,
            });
        }
        (prev_theta, prev_tau) = (theta, tau);
    }
    let cruise = (theta_c2 - theta_c1) / w;
    let mean_rate = if cruise > 0.0 {
        (frame.cruise_torque(theta_c2) - frame.cruise_torque(theta_c1)) / cruise
    } else {
        0.0
    };
    let r = frame.rise(tau0, t1c);
    Ok((
        [
            r[0],
            r[1],
            (frame.u_min, d),
            (mean_rate, cruise),
            b[0],
            b[1],
            b[2],
        ],
        w,
    ))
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
/// load torque, see [`worst_case_duration`](super::worst_case_duration); jerk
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
    let (up, down, j_max) = super::varying::worst_case_limits(load, b, from, to);
    if up <= 0.0 || down <= 0.0 {
        return Ok(None);
    }
    let kinematic = super::OtgLimits {
        torque_rate_min: b.gear * limits.torque_rate_min / j_max,
        torque_rate_max: b.gear * limits.torque_rate_max / j_max,
        torque_min: -down,
        torque_max: up,
        speed_min: -b.speed_max,
        speed_max: b.speed_max,
    };
    // The sample time is not used by the continuous planner.
    let axis = super::OtgAxis::new(1.0, 1.0, 0.0, kinematic, 1e-3)?;
    let start = AxisState {
        position: from,
        ..AxisState::default()
    };
    let target = super::OtgTarget {
        position: to,
        speed: 0.0,
    };
    let plan = super::ContinuousTrajectory::new(&axis, &start, &target)?;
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

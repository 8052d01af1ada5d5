//! The time-optimal rest-to-rest trajectory of the varying model
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ without torque-rate limit, queryable at any time:
//! full torque towards the goal up to the switch (or the speed limit), the cruise at the
//! speed limit of the move's direction ω_max held by τ_c(θ) = (T_l + ½ J' ω_max²)/G, then
//! full braking torque into the goal. The phase durations come from the phase-plane paths
//! of [`rest_to_rest_duration`](crate::otg::rest_to_rest_duration); the true model is
//! integrated in time once when the move is planned (adaptive Dormand–Prince 8(5), relative
//! tolerance 1e-9): forward from the start over the acceleration and backward from the goal
//! over the braking (the model is even in θ̇, so the braking run backwards is a forward run
//! from rest at the goal), keeping the accepted steps in the trajectory (no allocation). A
//! query is one partial step from the step before it (twelve evaluations of the load, as
//! accurate as an accepted step), in closed form along the cruise. The state is therefore
//! exact at both ends and continuous to the integration tolerance at the switch.

use super::motion::{Extremes, Motion};
use super::phase_plane::{
    BangPlan, Mirrored, PHASE_RTOL, VaryingLimits, cruise_torque, mirror_limits, rest_to_rest_plan,
};
use crate::load::Load;
use crate::otg::{AxisState, OtgError};

/// A rest-to-rest move of the exact varying model without torque-rate limit.
#[derive(Debug, Clone, Copy)]
pub struct VaryingTrajectory<'a, L: Load> {
    load: &'a L,
    /// The limits in the planning frame (mirrored for moves to smaller θ).
    limits: VaryingLimits,
    /// −1 if planned in the mirrored frame q = −θ.
    sign: f64,
    to: f64,
    plan: BangPlan,
    /// The acceleration from the start and the braking backwards from the goal, integrated
    /// in the planning frame.
    accel: Motion,
    brake: Motion,
}

impl<'a, L: Load> VaryingTrajectory<'a, L> {
    /// The time-optimal move from rest at `from` to rest at `to` \[rad\] (either direction).
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{VaryingLimits, VaryingTrajectory};
    /// let limits = VaryingLimits {
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0,
    ///     speed_min: -10.0, speed_max: 10.0,
    /// };
    /// let load = ConstantLoad::new(1.0)?;
    /// let traj = VaryingTrajectory::new(&load, &limits, 0.0, 1.0)?;
    /// // Constant J = 1: bang-bang over 1 rad, switching at 1 s and 0.5 rad.
    /// let mid = traj.at(1.0)?;
    /// assert!((traj.duration() - 2.0).abs() < 1e-9);
    /// assert!((mid.position - 0.5).abs() < 1e-9 && (mid.speed - 1.0).abs() < 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`rest_to_rest_duration`](crate::otg::rest_to_rest_duration), and
    /// [`OtgError::CruiseInfeasible`] if holding the speed limit needs a torque beyond the
    /// limits somewhere on the cruise.
    pub fn new(load: &'a L, limits: &VaryingLimits, from: f64, to: f64) -> Result<Self, OtgError> {
        let plan = rest_to_rest_plan(load, limits, from, to)?;
        if to < from {
            let l = mirror_limits(limits);
            Self::integrated(load, &Mirrored(load), l, -1.0, (from, to), plan)
        } else {
            Self::integrated(load, load, *limits, 1.0, (from, to), plan)
        }
    }

    /// The trajectory with its two phases integrated on `frame` (the load, or its mirror).
    fn integrated<M: Load>(
        load: &'a L,
        frame: &M,
        limits: VaryingLimits,
        sign: f64,
        (from, to): (f64, f64),
        plan: BangPlan,
    ) -> Result<Self, OtgError> {
        let l = &limits;
        // One full-torque motion from rest at `at` [rad] for `duration` [s].
        let bang = |at: f64, torque: f64, duration: f64| {
            let mut motion = Motion::new(
                frame,
                l,
                ([sign * at, 0.0], torque),
                &[(0.0, duration)],
                (Extremes::Nodes, PHASE_RTOL),
            );
            motion.extend_to(frame, duration).map(|()| motion)
        };
        let accel = bang(from, l.torque_max, plan.accel)?;
        let brake = bang(to, l.torque_min, plan.brake)?;
        Ok(Self {
            load,
            limits,
            sign,
            to,
            plan,
            accel,
            brake,
        })
    }

    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.plan.duration()
    }

    /// The phase durations \[s\]: full torque towards the goal (τ_max for a move to larger θ,
    /// τ_min otherwise), the cruise at the speed limit (0 if none), full braking torque.
    #[must_use]
    pub fn phases(&self) -> [f64; 3] {
        [self.plan.accel, self.plan.cruise, self.plan.brake]
    }

    /// The axis state at time `t` \[s\] (clamped to [0, duration]); its torque is the one
    /// applied from `t` on (the holding torque T_l(θ_f)/G at the end). Twelve evaluations of
    /// the load; nothing is allocated.
    ///
    /// # Errors
    /// [`OtgError::Integration`] if the integration fails (only possible beyond the kept
    /// steps of a very long phase, which are integrated on from the last kept one).
    pub fn at(&self, t: f64) -> Result<AxisState, OtgError> {
        Ok(self.at_with_rate(t)?.0)
    }

    /// [`Self::at`] and the torque rate [N·m/s] there: 0 where the torque is held at a
    /// limit (it jumps at the switches), along the cruise the rate of its holding torque,
    /// dτ_c/dθ · ω by a central difference over 1e-6 rad.
    ///
    /// # Errors
    /// As [`Self::at`].
    pub fn at_with_rate(&self, t: f64) -> Result<(AxisState, f64), OtgError> {
        if self.sign > 0.0 {
            self.at_in(self.load, t)
        } else {
            self.at_in(&Mirrored(self.load), t)
        }
    }

    fn at_in<M: Load>(&self, load: &M, t: f64) -> Result<(AxisState, f64), OtgError> {
        let (s, l, p) = (self.sign, &self.limits, &self.plan);
        let t = t.clamp(0.0, p.duration());
        let mut rate = 0.0;
        let (q, w, tau) = if t < p.accel {
            let y = self.accel.at_kept(load, t)?.y;
            (y[0], y[1], l.torque_max)
        } else if t < p.accel + p.cruise {
            let q = p.accel_end + l.speed_max * (t - p.accel);
            const DQ: f64 = 1e-6;
            let slope =
                (cruise_torque(load, l, q + DQ) - cruise_torque(load, l, q - DQ)) / (2.0 * DQ);
            rate = slope * l.speed_max;
            (q, l.speed_max, cruise_torque(load, l, q))
        } else if t < p.duration() {
            let y = self.brake.at_kept(load, p.duration() - t)?.y;
            (y[0], -y[1], l.torque_min)
        } else {
            let q = s * self.to;
            (q, 0.0, load.torque(q) / l.gear)
        };
        let state = AxisState {
            position: s * q,
            speed: s * w,
            torque: s * tau,
        };
        Ok((state, s * rate))
    }
}

//! The per-axis trajectory of a synchronised move: phases of constant torque rate on an
//! axis of constant dynamics, evaluable at any time, checked exactly against the limits.

use crate::otg::constant::axis::OtgAxis;
use crate::otg::constant::kinematics::Kstate;
use crate::otg::{AxisState, Bounds, OtgError};

/// The most phases of a [`SyncedProfile`]: a brake pre-phase of two, then the seven of a
/// profile of prescribed duration.
pub(crate) const PROFILE_PHASES: usize = super::timed::TIMED_PHASES;

/// Phases of constant jerk in kinematic variables from a start state, with the axis that
/// converts them to torque and torque rate. Allocation-free.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SyncedProfile {
    axis: OtgAxis,
    /// (jerk [rad/s³], duration \[s\]); the unused ones of length 0.
    phases: [(f64, f64); PROFILE_PHASES],
    /// The state at the start of each phase.
    starts: [Kstate; PROFILE_PHASES],
    /// The target (after the end the axis moves on at its speed).
    end: Kstate,
    duration: f64,
}

impl SyncedProfile {
    /// The profile of `axis` from `start` through `phases` (at most [`PROFILE_PHASES`];
    /// more are ignored) to the target `end`.
    pub fn new(axis: &OtgAxis, start: Kstate, phases: &[(f64, f64)], end: Kstate) -> Self {
        let mut all = [(0.0, 0.0); PROFILE_PHASES];
        let mut starts = [start; PROFILE_PHASES];
        let mut state = start;
        let mut duration = 0.0;
        for (i, &(j, len)) in phases.iter().take(PROFILE_PHASES).enumerate() {
            starts[i] = state;
            all[i] = (j, len);
            if len > 0.0 {
                state = state.advance(j, len);
                duration += len;
            }
        }
        for s in starts.iter_mut().skip(phases.len()) {
            *s = state;
        }
        Self {
            axis: *axis,
            phases: all,
            starts,
            end,
            duration,
        }
    }

    /// Makes the profile end at exactly `duration` \[s\], the common duration of a
    /// synchronised move, which its phases sum to up to rounding (so that every axis has
    /// the same number of samples on a grid).
    ///
    /// # Errors
    /// [`OtgError::Unverified`] if the phases differ from `duration` by more than 1e-12 of
    /// it.
    pub fn fit(&mut self, duration: f64) -> Result<(), OtgError> {
        let off = (self.duration - duration).abs();
        if off.is_nan() || off > 1e-12 * duration {
            return Err(OtgError::Unverified {
                what: "the duration of the axis against the common one",
                value: self.duration,
            });
        }
        self.duration = duration;
        Ok(())
    }

    /// A profile that holds `at` (at rest) for `duration` \[s\].
    pub fn stay(axis: &OtgAxis, at: Kstate, duration: f64) -> Self {
        Self::new(axis, at, &[(0.0, duration)], at)
    }

    /// Duration \[s\].
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Kinematic state and jerk at `t` \[s\]; before 0 the start, after the end the target
    /// moving on at its speed.
    pub fn kin_at(&self, t: f64) -> (Kstate, f64) {
        let mut from = 0.0;
        for (i, &(j, len)) in self.phases.iter().enumerate() {
            if len > 0.0 && t < from + len {
                return (self.starts[i].advance(j, (t - from).max(0.0)), j);
            }
            from += len;
        }
        (self.end.advance(0.0, t - self.duration), 0.0)
    }

    /// The axis state at `t` \[s\] and the torque rate [N·m/s] applied from then on.
    pub fn at(&self, t: f64) -> (AxisState, f64) {
        let (x, j) = self.kin_at(t);
        (self.axis.axis_state(&x), self.axis.torque_rate(j))
    }

    /// The phases as (torque rate [N·m/s], duration \[s\]), zero-length ones included.
    pub fn phases(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.phases
            .iter()
            .map(|&(j, len)| (self.axis.torque_rate(j), len))
    }

    /// Largest violation of the axis limits, relative to the limit broken (0 if all hold):
    /// the torque rate of each phase of non-zero length, the torque at the phase ends
    /// (linear within a phase), the speed at the phase ends and at its extremum inside a
    /// phase. A brake pre-phase shows here by design.
    pub fn limit_violation(&self) -> f64 {
        let l = self.axis.limits();
        let over = |v: f64, min: f64, max: f64| Bounds { min, max }.violation(v);
        let state = |x: &Kstate| {
            over(self.axis.torque(x.a), l.torque_min, l.torque_max).max(over(
                x.v,
                l.speed_min,
                l.speed_max,
            ))
        };
        let mut worst = state(&self.starts[0]);
        for (x, &(j, len)) in self.starts.iter().zip(&self.phases) {
            if len <= 0.0 {
                continue;
            }
            let rate = over(
                self.axis.torque_rate(j),
                l.torque_rate_min,
                l.torque_rate_max,
            );
            let inner = x
                .inner_speed(j, len)
                .map_or(0.0, |v| over(v, l.speed_min, l.speed_max));
            worst = worst.max(rate).max(state(&x.advance(j, len))).max(inner);
        }
        worst
    }

    /// The state reached by integrating every phase from the start.
    pub fn integrated_end(&self) -> AxisState {
        let last = PROFILE_PHASES - 1;
        let (j, len) = self.phases[last];
        self.axis
            .axis_state(&self.starts[last].advance(j, len.max(0.0)))
    }
}

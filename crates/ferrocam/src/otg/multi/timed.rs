//! One axis of constant dynamics for a prescribed duration: which durations it can meet
//! exactly (its minimum and the intervals it cannot meet) and a profile of any duration it
//! can meet.
//!
//! The axis is the triple integrator of §2.6 of Bäckström (2014) in kinematic variables
//! (position p, speed v, acceleration a, jerk j), from a start to the goal (p_f, v_f, 0).
//! In the frame where v_f ≥ 0 (mirrored otherwise), the dynamics are linear and the limits
//! convex, so the end positions reachable at time T with the goal's speed and zero
//! acceleration form an interval [P_min(T), P_max(T)]: T can be met exactly iff p_f lies in
//! it. P_max(T) is reached by the forward/backward construction of §2.6 with the join placed
//! by the duration instead of the position: the maximal path (full jerk to the peak
//! acceleration, up to the speed limit) until the join, then the fastest change of speed and
//! acceleration into the goal's speed; P_min(T) likewise with the minimal path. Holding the
//! goal speed at the end shows P_max(T) − v_f T never falls, so with v_f ≥ 0 the condition
//! p_f ≤ P_max(T) holds from one duration on; P_min(T) − v_f T never rises, but P_min(T)
//! itself can rise above p_f for a while — the blocked intervals of Ruckig (Berscheid and
//! Kröger, "Jerk-limited real-time trajectory generation with arbitrary target states",
//! RSS 2021), which exist only with a non-zero goal speed.
//!
//! Between the two extremes a one-parameter family of profiles covers every position: the
//! fastest change to a cruise speed c, the cruise, the fastest change to the goal speed —
//! or, where the cruise would need more than T, the change towards c cut short at the
//! instant from which the fastest change into the goal speed takes exactly the rest of T.
//! c = v_max gives P_max(T), c = v_min gives P_min(T); in between the end position moves
//! continuously, and the profile of duration T is the member whose end is p_f (found by a
//! bracketed Newton search in c, the rate dP/dc in closed form where the member cruises).
//! Every member has at most seven phases of constant jerk (a brake pre-phase of at most two
//! before them, as in the one-axis planner).
//!
//! The blocked intervals are not listed in advance: a duration is checked where it is
//! needed (the axis's own minimum, a candidate common duration) by P_min(T) ≤ p_f, and
//! where that fails the end of its interval is the next root of P_min − p_f along the
//! minimal path (scanned in sub-intervals, then bracketed). A root pair the scan steps over
//! (a short feasible stretch inside a blocked interval) makes the duration longer than
//! necessary, never infeasible: every profile returned is constructed and checked.

use core::cell::Cell;

use super::change::Change;
use crate::numerics::{newton_bracketed, newton_from};
use crate::otg::constant::axis::OtgAxis;
use crate::otg::constant::kinematics::{Kin, Kstate, brake};
use crate::otg::{AxisState, OtgError, OtgTarget};

/// Phases of a profile: two of the brake, three of the first change, the cruise, three of
/// the second change.
pub(crate) const TIMED_PHASES: usize = 9;

/// Sub-intervals per phase of the minimal path in which the end of a blocked interval is
/// looked for.
const SUBDIVISIONS: usize = 4;

/// Relative precision of the join instants (and of the cruise speed): far below what the
/// durations are compared at (1e-9), a few hundred rounding errors.
const JOIN_PRECISION: f64 = 1e-13;

/// An axis analysed for prescribed durations.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TimedAxis {
    /// The axis.
    axis: OtgAxis,
    /// Kinematic limits in the solved frame (mirrored if v_f < 0).
    k: Kin,
    /// +1, or −1 in the mirrored frame.
    sign: f64,
    /// The start, original frame.
    start: Kstate,
    /// The brake pre-phase, original frame.
    brake: [(f64, f64); 2],
    t_brake: f64,
    /// The start after the brake, solved frame.
    x0: Kstate,
    /// The goal, solved frame.
    goal: Kstate,
    /// The shortest duration it can meet \[s\], brake included, and the extreme profile
    /// that meets it: (cruise speed v_max or v_min, join instant after the brake).
    t_min: f64,
    min_join: (f64, f64),
    /// The fastest change into the goal speed after the brake: its duration \[s\] and end
    /// position \[rad\], solved frame.
    fastest: (f64, f64),
}

/// A member of the family of cruise speed c and prescribed duration ([`TimedAxis::member`]).
#[derive(Debug, Clone, Copy)]
struct Member {
    /// Seven phases (jerk [rad/s³], duration \[s\]), solved frame.
    phases: [(f64, f64); 7],
    /// End position \[rad\].
    end: f64,
    /// The join instant after the brake \[s\].
    join: f64,
    /// dP/dc \[s\], NaN where not worked out.
    slope: f64,
}

/// A point of the family joined at time t: duration T, end position P and their rates
/// dT/dt, dP/dt.
#[derive(Debug, Clone, Copy)]
struct Joined {
    duration: f64,
    end: f64,
    d_duration: f64,
    d_end: f64,
}

impl TimedAxis {
    /// Analyses `axis` from `start` to `target`.
    ///
    /// # Errors
    /// As [`OtgAxis`]'s checks of the start and the target.
    pub fn new(axis: &OtgAxis, start: &AxisState, target: &OtgTarget) -> Result<Self, OtgError> {
        let (x, goal) = axis.check(start, target)?;
        let k = axis.kin();
        let phases = brake(&x, &k);
        let braked = phases
            .iter()
            .fold(x, |s, &(j, t)| if t > 0.0 { s.advance(j, t) } else { s });
        let sign = if goal.v >= 0.0 { 1.0 } else { -1.0 };
        let (ks, x0, g) = if sign > 0.0 {
            (k, braked, goal)
        } else {
            (k.mirrored(), braked.neg(), goal.neg())
        };
        let mut axis = Self {
            axis: *axis,
            k: ks,
            sign,
            start: x,
            brake: phases,
            t_brake: phases[0].1 + phases[1].1,
            x0,
            goal: g,
            t_min: 0.0,
            min_join: (0.0, 0.0),
            fastest: (0.0, 0.0),
        };
        let (up, join, t_v, p_v) = axis.max_root();
        // P_min − v_f T never rises from its value at the fastest change, P_v − v_f T_v:
        // where that bound is already at p_f, P_min is too (no blocked interval).
        let bound = p_v + axis.goal.v * (up - t_v) - axis.goal.p;
        let check = if bound <= 0.0 {
            (0.0, bound)
        } else {
            axis.min_at(up)
        };
        let (t, at) = match check {
            // P_min > p_f at the first duration P_max reaches p_f: it lies in a blocked
            // interval, whose end is the minimum.
            (t, gap) if gap > 0.0 => {
                let (end, join) = axis.block_end(t, gap);
                (end, (axis.k.v_lo, join))
            }
            _ => (up, (axis.k.v_hi, join)),
        };
        axis.t_min = t + axis.t_brake;
        axis.min_join = at;
        axis.fastest = (t_v, p_v);
        Ok(axis)
    }

    /// The shortest duration the axis can meet \[s\] (its time-optimal duration).
    pub fn min_duration(&self) -> f64 {
        self.t_min
    }

    /// The family member with cruise speed `c` joined at time `t` after the brake: the
    /// path `first` towards `c` until `t`, then the fastest change into the goal speed.
    fn joined(&self, first: &Change, c: f64, t: f64) -> Joined {
        let x = first.at(self.x0, c, t);
        let (second, end, d_duration, d_end) =
            Change::with_slope(x, first.jerk_at(t), self.goal.v, &self.k);
        Joined {
            duration: t + second.duration(),
            end,
            d_duration: 1.0 + d_duration,
            d_end,
        }
    }

    /// The end position of [`Self::joined`], without the rates.
    fn end_at(&self, first: &Change, c: f64, t: f64) -> f64 {
        let x = first.at(self.x0, c, t);
        Change::new(x.v, x.a, self.goal.v, &self.k)
            .end(x, self.goal.v)
            .p
    }

    /// The root in [`lo`, `hi`] of the function `f` (value and slope) with the values
    /// `f_lo`, `f_hi` of opposite signs there.
    fn root(f: impl Fn(f64) -> (f64, f64), lo: f64, hi: f64, f_lo: f64, f_hi: f64) -> f64 {
        newton_bracketed(f, lo, hi, f_lo, f_hi)
    }

    /// The shortest duration after the brake with P_max ≥ p_f and its join instant (along
    /// the maximal path the end position never falls, so one bracket holds the root), and
    /// the duration and end position of the fastest change into the goal speed.
    fn max_root(&self) -> (f64, f64, f64, f64) {
        let c = self.k.v_hi;
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let gap = |t: f64| {
            let j = self.joined(&first, c, t);
            (j.end - self.goal.p, j.d_end)
        };
        let start = self.joined(&first, c, 0.0);
        let g0 = start.end - self.goal.p;
        if g0 >= 0.0 {
            return (start.duration, 0.0, start.duration, start.end);
        }
        let t1 = first.duration();
        let (g1, _) = gap(t1);
        let t = if g1 >= 0.0 {
            Self::root(gap, 0.0, t1, g0, g1)
        } else {
            // On the cruise the end position grows with the speed limit.
            t1 - g1 / c
        };
        (
            self.joined(&first, c, t).duration,
            t,
            start.duration,
            start.end,
        )
    }

    /// On the minimal path: the join instant t whose duration is `duration` (after the
    /// brake, at least the fastest change's), and P_min − p_f there.
    fn min_at(&self, duration: f64) -> (f64, f64) {
        let c = self.k.v_lo;
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let t = self.join_for(&first, c, duration);
        (t, self.end_at(&first, c, t) - self.goal.p)
    }

    /// The join instant on the path `first` towards `c` whose duration is `duration`: the
    /// durations never fall along the path, so one bracket holds it; on the cruise it is
    /// explicit. 0 if even the fastest change takes longer.
    fn join_for(&self, first: &Change, c: f64, duration: f64) -> f64 {
        let late = |t: f64| {
            let j = self.joined(first, c, t);
            (j.duration - duration, j.d_duration)
        };
        let (l0, _) = late(0.0);
        if l0 >= 0.0 {
            return 0.0;
        }
        let t1 = first.duration();
        let (l1, _) = late(t1);
        if l1 <= 0.0 {
            t1 - l1
        } else {
            Self::root(late, 0.0, t1, l0, l1)
        }
    }

    /// The end of the blocked interval around the join instant `t0` of the minimal path,
    /// where P_min − p_f = `g0` > 0: the next root along the path (the cruise at the
    /// negative lower speed limit lowers the end position for ever). Its duration after
    /// the brake and its join instant.
    fn block_end(&self, t0: f64, g0: f64) -> (f64, f64) {
        let c = self.k.v_lo;
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let gap = |t: f64| {
            let j = self.joined(&first, c, t);
            (j.end - self.goal.p, j.d_end)
        };
        let (mut t_prev, mut g_prev) = (t0, g0);
        // With v_f = 0, P_min never rises: one bracket holds the root.
        let monotone = [(0.0, first.duration())];
        let pieces: &[(f64, f64)] = if self.goal.v == 0.0 {
            &monotone
        } else {
            &first.phases
        };
        let subdivisions = if self.goal.v == 0.0 { 1 } else { SUBDIVISIONS };
        let mut from = 0.0;
        for &(_, len) in pieces {
            for i in 1..=subdivisions {
                let t = from + len * i as f64 / subdivisions as f64;
                if t <= t_prev {
                    continue;
                }
                let g = self.end_at(&first, c, t) - self.goal.p;
                if g <= 0.0 {
                    let root = Self::root(gap, t_prev, t, g_prev, g);
                    return (self.joined(&first, c, root).duration, root);
                }
                (t_prev, g_prev) = (t, g);
            }
            from += len;
        }
        let root = t_prev - g_prev / c;
        (self.joined(&first, c, root).duration, root)
    }

    /// The extreme profile of cruise speed `c` joined at `t` after the brake, solved frame:
    /// its seven phases.
    fn curve_profile(&self, c: f64, t: f64) -> [(f64, f64); 7] {
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let t1 = first.duration();
        let x = first.at(self.x0, c, t);
        let second = Change::new(x.v, x.a, self.goal.v, &self.k);
        let mut left = t.min(t1);
        let cut = first.phases.map(|(j, len)| {
            let part = len.min(left);
            left -= part;
            (j, part)
        });
        let [s0, s1, s2] = second.phases;
        [cut[0], cut[1], cut[2], (0.0, (t - t1).max(0.0)), s0, s1, s2]
    }

    /// The family member of cruise speed `c` lasting `duration` after the brake, in the
    /// solved frame: its seven phases, its end position, the join instant (the end of the
    /// first change where it cruises) and the rate of the end position with `c`.
    ///
    /// With a cruise, the end is P = p₀ + D₁(c) + c (T − τ₁ − τ₂) + D₂(c) for the distances
    /// D and durations τ of the two changes, so dP/dc = (T − τ₁ − τ₂) + ∫ ∂v₁ + ∫ ∂v₂ +
    /// (v_f − c) dτ₂/dc ([`Change::sensitivity`]; the second change starts at c, which adds
    /// τ₂ to ∫ ∂v₂). Without a cruise the rate is not worked out (NaN: the root search then
    /// bisects).
    fn member(&self, c: f64, duration: f64) -> Member {
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let (t1, vf) = (first.duration(), self.goal.v);
        let second = Change::new(c, 0.0, vf, &self.k);
        let t2 = second.duration();
        if t1 + t2 <= duration {
            let cruise = duration - t1 - t2;
            let mut x = first.end(self.x0, c);
            x.p += c * cruise;
            let [f0, f1, f2] = first.phases;
            let [s0, s1, s2] = second.phases;
            let end = second.end(x, vf).p;
            let (_, moved_1) = first.sensitivity(1.0, &self.k);
            let (d_t2, moved_2) = second.sensitivity(-1.0, &self.k);
            let slope = cruise + moved_1 + t2 + moved_2 + (vf - c) * d_t2;
            return Member {
                phases: [f0, f1, f2, (0.0, cruise), s0, s1, s2],
                end,
                join: t1 + cruise,
                slope: if slope.is_finite() { slope } else { f64::NAN },
            };
        }
        let t = self.join_for(&first, c, duration);
        Member {
            phases: self.curve_profile(c, t),
            end: self.end_at(&first, c, t),
            join: t,
            slope: f64::NAN,
        }
    }

    /// The profile of `duration` \[s\] (brake included, at least [`Self::min_duration`]),
    /// as (jerk [rad/s³], duration \[s\]) phases in the original frame from the start; or,
    /// if the duration lies in a blocked interval, `Err` with the interval's end \[s\].
    pub fn profile(&self, duration: f64) -> Result<[(f64, f64); TIMED_PHASES], f64> {
        if duration == self.t_min {
            let (c, t) = self.min_join;
            return Ok(self.in_original_frame(self.curve_profile(c, t)));
        }
        if duration < self.t_min {
            return Err(self.t_min);
        }
        let rest = duration - self.t_brake;
        let (lo, hi) = (self.k.v_lo, self.k.v_hi);
        let scale = (self.goal.p - self.x0.p).abs().max(hi - lo).max(1.0);
        // A duration on the edge of what the axis can meet (the end of a blocked interval)
        // puts p_f on P_min up to rounding.
        let tolerance = 1e-12 * scale;
        // An end this close to p_f is the root (a few rounding errors of the end position):
        // the search stops on the member it has just built.
        let on_target = JOIN_PRECISION * scale;
        let last = Cell::new((f64::NAN, [(0.0, 0.0); 7]));
        let gap = |c: f64| {
            let m = self.member(c, rest);
            last.set((c, m.phases));
            let g = m.end - self.goal.p;
            (if g.abs() <= on_target { 0.0 } else { g }, m.slope)
        };
        // The member cruising at the goal speed always fits (the fastest change into it
        // is the shortest duration of all): it splits [v_min, v_max] into the half that
        // brackets p_f. The search starts from its Newton step.
        let middle = self.goal.v;
        let (g_middle, slope) = gap(middle);
        if g_middle == 0.0 {
            return Ok(self.in_original_frame(last.get().1));
        }
        let start = middle - g_middle / slope;
        // Only the sign of the far end matters to the bracket: above the middle P_max(T)
        // ≥ p_f for every T from the minimum on (P_max never falls with v_f ≥ 0, and it is
        // at least p_f at the minimum), so it is not evaluated; below, P_min(T) ≤ p_f must
        // be checked (else T lies in a blocked interval) unless the bound P_min(T) ≤ P_v +
        // v_f (T − T_v) of the fastest change into the goal speed already shows it.
        let (a, b, g_a, g_b) = if g_middle < 0.0 {
            (middle, hi, g_middle, f64::INFINITY)
        } else {
            let (t_v, p_v) = self.fastest;
            if p_v + self.goal.v * (rest - t_v) - self.goal.p <= 0.0 {
                (lo, middle, f64::NEG_INFINITY, g_middle)
            } else {
                let m = self.member(lo, rest);
                let g_lo = m.end - self.goal.p;
                if g_lo.abs() <= tolerance {
                    return Ok(self.in_original_frame(m.phases));
                }
                if g_lo > 0.0 {
                    return Err(self.block_end(m.join, g_lo).0 + self.t_brake);
                }
                (lo, middle, g_lo, g_middle)
            }
        };
        let c = newton_from(gap, (a, b), (g_a, g_b), start, JOIN_PRECISION * (hi - lo));
        let (c_last, phases) = last.get();
        let phases = if c == c_last {
            phases
        } else {
            self.member(c, rest).phases
        };
        Ok(self.in_original_frame(phases))
    }

    /// The brake and `phases` (solved frame) as phases in the original frame.
    fn in_original_frame(&self, phases: [(f64, f64); 7]) -> [(f64, f64); TIMED_PHASES] {
        let mut out = [(0.0, 0.0); TIMED_PHASES];
        out[0] = self.brake[0];
        out[1] = self.brake[1];
        for (o, (j, len)) in out[2..].iter_mut().zip(phases) {
            *o = (j * self.sign, len);
        }
        out
    }

    /// The axis analysed.
    pub fn axis(&self) -> &OtgAxis {
        &self.axis
    }

    /// The start state (before the brake), original frame.
    pub fn start(&self) -> Kstate {
        self.start
    }

    /// The goal state, original frame.
    pub fn goal(&self) -> Kstate {
        if self.sign > 0.0 {
            self.goal
        } else {
            self.goal.neg()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::otg::OtgLimits;

    /// The rate dP/dc of the cruising members against central differences of their end
    /// positions, on both sides of the goal speed, with and without the acceleration
    /// holds, from a moving start with acceleration.
    #[test]
    fn member_slopes_match_central_differences() {
        let limits = OtgLimits {
            torque_rate_min: -3.0,
            torque_rate_max: 5.0,
            torque_min: -1.5,
            torque_max: 2.0,
            speed_min: -4.0,
            speed_max: 3.0,
        };
        let axis = OtgAxis::new(1.0, 1.0, 0.0, limits, 1.0).unwrap();
        for (speed, torque, to) in [(0.5, 0.8, -0.7), (-1.0, -1.2, 0.4), (0.0, 0.0, 1.5)] {
            let start = AxisState {
                position: 0.0,
                speed,
                torque,
            };
            let target = OtgTarget {
                position: 5.0,
                speed: to,
            };
            let t = TimedAxis::new(&axis, &start, &target).unwrap();
            let duration = 12.0;
            let h = 1e-6;
            let mut seen = 0;
            for i in 1..40 {
                let c = t.k.v_lo + (t.k.v_hi - t.k.v_lo) * f64::from(i) / 40.0;
                let m = t.member(c, duration);
                if m.slope.is_nan() {
                    continue;
                }
                seen += 1;
                let diff =
                    (t.member(c + h, duration).end - t.member(c - h, duration).end) / (2.0 * h);
                // 1e-6: the central difference's error, h² times the third derivative.
                assert!(
                    (m.slope - diff).abs() < 1e-6,
                    "{speed} {torque} {to} {c}: {} {diff}",
                    m.slope
                );
            }
            assert!(seen > 30, "{seen}");
        }
    }

    /// A start moving backwards with a large positive acceleration towards a goal ahead
    /// at 1.81 rad/s (one of the random oracle cases). The fastest change into the goal
    /// speed alone takes 2.2118 s and overshoots; 2.2558 s is met by three phases of full
    /// jerk, −j for 0.19 s, +j for 0.235 s, −j for 1.831 s, with no hold and no cruise
    /// (checked here by integrating them in closed form: the limits hold, the end is the
    /// goal). The one-axis planner and Ruckig both give 4.4410 s for this case: the end of
    /// the blocked interval (3.5027, 4.4410) s, past this shorter profile.
    #[test]
    fn a_three_phase_minimum_below_the_blocked_interval() {
        let limits = OtgLimits {
            torque_rate_min: -1.9457308441676093,
            torque_rate_max: 1.9457308441676093,
            torque_min: -3.6040198847232587,
            torque_max: 3.8341555570773775,
            speed_min: -3.9049475854366866,
            speed_max: 3.105244376085561,
        };
        let axis = OtgAxis::new(1.0, 1.0, 0.0, limits, 1.0).unwrap();
        let start = AxisState {
            position: -0.12876655759989752,
            speed: -2.861094360730047,
            torque: 3.4738374364711,
        };
        let target = OtgTarget {
            position: 0.27267901350816093,
            speed: 1.8080796411022497,
        };
        let t = TimedAxis::new(&axis, &start, &target).unwrap();
        assert!((t.min_duration() - 2.255_849_157).abs() < 1e-8, "{t:?}");
        // 3 s can be met; 4 s lies in the blocked interval, which ends at 4.4410 s.
        assert!(t.profile(3.0).is_ok());
        let end = t.profile(4.0).unwrap_err();
        assert!((end - 4.441_027_825).abs() < 1e-8, "{end}");
        assert!(t.profile(end).is_ok());
        let phases = t.profile(t.min_duration()).unwrap();
        let used: std::vec::Vec<_> = phases.iter().filter(|p| p.1 > 0.0).collect();
        assert_eq!(used.len(), 3);
        let j = limits.torque_rate_max;
        let (mut p, mut v, mut a) = (start.position, start.speed, start.torque);
        for &&(jerk, len) in &used {
            assert_eq!(jerk.abs(), j);
            // The speed's extremum inside the phase, where the acceleration passes zero.
            let zero = -a / jerk;
            if zero > 0.0 && zero < len {
                let peak = v + a * zero + jerk * zero * zero / 2.0;
                assert!(peak <= limits.speed_max && peak >= limits.speed_min);
            }
            p += v * len + a * len * len / 2.0 + jerk * len * len * len / 6.0;
            v += a * len + jerk * len * len / 2.0;
            a += jerk * len;
            assert!(a <= limits.torque_max + 1e-12 && a >= limits.torque_min - 1e-12);
            assert!(v <= limits.speed_max && v >= limits.speed_min);
        }
        // 1e-12: rounding of the closed forms.
        assert!((p - target.position).abs() < 1e-12 && (v - target.speed).abs() < 1e-12);
        assert!(a.abs() < 1e-12);
    }
}

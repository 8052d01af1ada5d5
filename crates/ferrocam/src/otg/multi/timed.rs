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
//! bracketed root search in c). Every member has at most seven phases of constant jerk (a
//! brake pre-phase of at most two before them, as in the one-axis planner).

use super::change::Change;
use crate::numerics::illinois;
use crate::otg::constant::axis::OtgAxis;
use crate::otg::constant::kinematics::{Kin, Kstate, brake};
use crate::otg::{AxisState, OtgError, OtgTarget};

/// The most blocked intervals an axis reports (the random sets never show more than one).
pub(crate) const MAX_BLOCKED: usize = 4;

/// Phases of a profile: two of the brake, three of the first change, the cruise, three of
/// the second change.
pub(crate) const TIMED_PHASES: usize = 9;

/// Sub-intervals per phase of the minimal path on which the sign of P_min − p_f is
/// sampled to find every root.
const SUBDIVISIONS: usize = 8;

/// An axis analysed for prescribed durations.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TimedAxis {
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
    /// The shortest duration it can meet \[s\], brake included.
    t_min: f64,
    /// Durations it cannot meet, as open intervals \[s\], brake included.
    blocked: [(f64, f64); MAX_BLOCKED],
    n_blocked: usize,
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
            k: ks,
            sign,
            start: x,
            brake: phases,
            t_brake: phases[0].1 + phases[1].1,
            x0,
            goal: g,
            t_min: 0.0,
            blocked: [(0.0, 0.0); MAX_BLOCKED],
            n_blocked: 0,
        };
        let up = axis.max_root();
        let closed = axis.min_blocks();
        let mut t = up;
        for (i, &(a, b)) in axis.blocked().iter().enumerate() {
            if (t > a || (i == 0 && closed && t >= a)) && t < b {
                t = b;
            }
        }
        axis.t_min = t + axis.t_brake;
        for b in &mut axis.blocked[..axis.n_blocked] {
            b.0 += axis.t_brake;
            b.1 += axis.t_brake;
        }
        Ok(axis)
    }

    /// The shortest duration the axis can meet \[s\] (its time-optimal duration).
    pub fn min_duration(&self) -> f64 {
        self.t_min
    }

    /// The open intervals of durations above [`Self::min_duration`] it cannot meet \[s\].
    pub fn blocked(&self) -> &[(f64, f64)] {
        &self.blocked[..self.n_blocked]
    }

    /// The duration and end position of the family member with cruise speed `c` joined at
    /// time `t` after the brake: the path `first` towards `c` until `t`, then the fastest
    /// change into the goal speed.
    fn joined(&self, first: &Change, c: f64, t: f64) -> (f64, f64) {
        let x = first.at(self.x0, c, t);
        let second = Change::new(x.v, x.a, self.goal.v, &self.k);
        (t + second.duration(), second.end(x, self.goal.v).p)
    }

    /// The shortest duration after the brake with P_max ≥ p_f: along the maximal path the
    /// end position never falls, so one bracket holds the root.
    fn max_root(&self) -> f64 {
        let c = self.k.v_hi;
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let gap = |t: f64| self.joined(&first, c, t).1 - self.goal.p;
        let g0 = gap(0.0);
        if g0 >= 0.0 {
            return self.joined(&first, c, 0.0).0;
        }
        let t1 = first.duration();
        let g1 = gap(t1);
        let t = if g1 >= 0.0 {
            illinois(gap, 0.0, t1, 4.0 * f64::EPSILON * t1)
        } else {
            // On the cruise the end position grows with the speed limit.
            t1 - g1 / c
        };
        self.joined(&first, c, t).0
    }

    /// The durations after the brake where P_min > p_f, from every sign change of
    /// P_min − p_f along the minimal path; returns whether the first interval starts at the
    /// shortest duration (and is closed there).
    fn min_blocks(&mut self) -> bool {
        let c = self.k.v_lo;
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let gap = |t: f64| self.joined(&first, c, t).1 - self.goal.p;
        let duration = |t: f64| self.joined(&first, c, t).0;
        let mut found = [(0.0, 0.0); MAX_BLOCKED];
        let mut n = 0;
        let mut push = |a: f64, b: f64| {
            if n < MAX_BLOCKED {
                found[n] = (duration(a), duration(b));
                n += 1;
            }
        };
        let g0 = gap(0.0);
        let closed = g0 > 0.0;
        let (mut t_prev, mut g_prev) = (0.0, g0);
        let mut open = closed.then_some(0.0);
        let mut from = 0.0;
        for &(_, len) in &first.phases {
            for i in 1..=SUBDIVISIONS {
                if len <= 0.0 {
                    break;
                }
                let t = from + len * i as f64 / SUBDIVISIONS as f64;
                let g = gap(t);
                if (g > 0.0) != (g_prev > 0.0) {
                    let root = illinois(gap, t_prev, t, 4.0 * f64::EPSILON * t);
                    match open.take() {
                        Some(a) => push(a, root),
                        None => open = Some(root),
                    }
                }
                (t_prev, g_prev) = (t, g);
            }
            from += len;
        }
        if let Some(a) = open {
            // On the cruise at the (negative) lower speed limit the end position falls.
            push(a, t_prev - g_prev / c);
        }
        self.blocked = found;
        self.n_blocked = n;
        closed
    }

    /// The family member of cruise speed `c` lasting `duration` after the brake, in the
    /// solved frame: its seven phases and its end position; `None` if the fastest change
    /// into the goal speed takes longer than `duration`.
    fn member(&self, c: f64, duration: f64) -> Option<([(f64, f64); 7], f64)> {
        let first = Change::new(self.x0.v, self.x0.a, c, &self.k);
        let (t1, vf) = (first.duration(), self.goal.v);
        let second = Change::new(c, 0.0, vf, &self.k);
        let t2 = second.duration();
        let [f0, f1, f2] = first.phases;
        if t1 + t2 <= duration {
            let cruise = duration - t1 - t2;
            let mut x = first.end(self.x0, c);
            x.p += c * cruise;
            let [s0, s1, s2] = second.phases;
            let end = second.end(x, vf).p;
            return Some(([f0, f1, f2, (0.0, cruise), s0, s1, s2], end));
        }
        let late = |t: f64| self.joined(&first, c, t).0 - duration;
        if late(0.0) > 0.0 {
            return None;
        }
        let t = illinois(late, 0.0, t1, 4.0 * f64::EPSILON * t1);
        let x = first.at(self.x0, c, t);
        let second = Change::new(x.v, x.a, vf, &self.k);
        let mut left = t;
        let cut = first.phases.map(|(j, len)| {
            let part = len.min(left);
            left -= part;
            (j, part)
        });
        let [s0, s1, s2] = second.phases;
        let end = second.end(x, vf).p;
        Some(([cut[0], cut[1], cut[2], (0.0, 0.0), s0, s1, s2], end))
    }

    /// The profile of `duration` \[s\] (brake included), as (jerk [rad/s³], duration \[s\])
    /// phases in the original frame from the start, or `None` if the axis cannot meet it.
    pub fn profile(&self, duration: f64) -> Option<[(f64, f64); TIMED_PHASES]> {
        let rest = duration - self.t_brake;
        let (lo, hi) = (self.k.v_lo, self.k.v_hi);
        let scale = (self.goal.p - self.x0.p).abs().max(hi - lo).max(1.0);
        let gap = |c: f64| {
            self.member(c, rest)
                .map_or(f64::NAN, |(_, end)| end - self.goal.p)
        };
        let (g_lo, g_hi) = (gap(lo), gap(hi));
        // A duration on the edge of what the axis can meet (its minimum, the end of a
        // blocked interval) puts p_f on P_min or P_max up to rounding.
        let tolerance = 1e-12 * scale;
        let c = if g_hi.abs() <= tolerance {
            hi
        } else if g_lo.abs() <= tolerance {
            lo
        } else if g_lo < 0.0 && g_hi > 0.0 {
            illinois(gap, lo, hi, 1e-15 * (hi - lo))
        } else {
            return None;
        };
        let (phases, _) = self.member(c, rest)?;
        let mut out = [(0.0, 0.0); TIMED_PHASES];
        out[0] = self.brake[0];
        out[1] = self.brake[1];
        for (o, (j, len)) in out[2..].iter_mut().zip(phases) {
            *o = (j * self.sign, len);
        }
        Some(out)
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
        assert_eq!(t.blocked().len(), 2);
        assert!((t.blocked()[1].1 - 4.441_027_825).abs() < 1e-8);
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

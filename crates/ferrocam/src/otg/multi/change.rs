//! The fastest change of speed and acceleration of a triple integrator, position ignored:
//! from (v, a) to (v_t, 0) with the jerk in [−j_dn, j_up] and the acceleration in
//! [a_lo, a_hi]. It is the building block of every profile of a prescribed duration: a
//! change to a cruise speed, the cruise, a change to the target speed.

use crate::math::sqrt;
use crate::otg::constant::kinematics::{Kin, Kstate};

/// Up to three phases of constant jerk, (jerk [rad/s³], duration \[s\]) each: the jerk
/// limit towards the peak acceleration, a hold at the acceleration limit, the other jerk
/// limit back to zero acceleration exactly at the target speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Change {
    pub phases: [(f64, f64); 3],
}

/// The speed [rad/s] at which the acceleration `a` [rad/s²] reaches zero when it is
/// brought there as fast as the jerk limits allow (the level of eq. 2.75 of Bäckström 2014
/// for a > 0, mirrored for a < 0).
pub(crate) fn natural_speed(v: f64, a: f64, k: &Kin) -> f64 {
    if a >= 0.0 {
        v + a * a / (2.0 * k.j_dn)
    } else {
        v - a * a / (2.0 * k.j_up)
    }
}

impl Change {
    /// The fastest change from speed `v` and acceleration `a` to speed `target` at zero
    /// acceleration under the limits `k` (speed limits not involved: `target` and the
    /// natural speed of (v, a) are assumed within them).
    pub fn new(v: f64, a: f64, target: f64, k: &Kin) -> Self {
        if target >= natural_speed(v, a, k) {
            Self::up(v, a, target, k)
        } else {
            let m = Self::up(-v, -a, -target, &k.mirrored());
            Self {
                phases: m.phases.map(|(j, t)| (-j, t)),
            }
        }
    }

    /// A change whose peak acceleration is positive: jerk j_up to the peak a_p, hold at
    /// a_hi if the peak would pass it, jerk −j_dn to zero. Without the hold the two ramps
    /// gain (a_p² − a²)/(2 j_up) + a_p²/(2 j_dn) in speed, which fixes a_p.
    fn up(v: f64, a: f64, target: f64, k: &Kin) -> Self {
        let c = 0.5 / k.j_up + 0.5 / k.j_dn;
        let peak = sqrt(((target - v + a * a / (2.0 * k.j_up)) / c).max(0.0));
        if peak <= k.a_hi {
            return Self {
                phases: [
                    (k.j_up, ((peak - a) / k.j_up).max(0.0)),
                    (0.0, 0.0),
                    (-k.j_dn, peak / k.j_dn),
                ],
            };
        }
        let ramp_up = (k.a_hi * k.a_hi - a * a) / (2.0 * k.j_up);
        let ramp_down = k.a_hi * k.a_hi / (2.0 * k.j_dn);
        Self {
            phases: [
                (k.j_up, ((k.a_hi - a) / k.j_up).max(0.0)),
                (0.0, ((target - v - ramp_up - ramp_down) / k.a_hi).max(0.0)),
                (-k.j_dn, k.a_hi / k.j_dn),
            ],
        }
    }

    /// The change from `x` to speed `target`, with the rates at which its duration and
    /// its end position change when its start moves along a path of jerk `jerk` (dv/dt = a,
    /// da/dt = jerk, dp/dt = v): (change, end position, dτ/dt, d(end position)/dt).
    /// Differentiates the closed forms phase by phase; where the peak acceleration is zero
    /// the rates are not finite and come back as 0 (the root searches then bisect).
    pub fn with_slope(x: Kstate, jerk: f64, target: f64, k: &Kin) -> (Self, f64, f64, f64) {
        if target >= natural_speed(x.v, x.a, k) {
            Self::up_with_slope(x, jerk, target, k)
        } else {
            let (m, end, dt, dp) = Self::up_with_slope(x.neg(), -jerk, -target, &k.mirrored());
            let change = Self {
                phases: m.phases.map(|(j, t)| (-j, t)),
            };
            (change, -end, dt, -dp)
        }
    }

    /// [`Self::with_slope`] of [`Self::up`].
    fn up_with_slope(x: Kstate, jerk: f64, target: f64, k: &Kin) -> (Self, f64, f64, f64) {
        let change = Self::up(x.v, x.a, target, k);
        let (dv, da) = (x.a, jerk);
        let [(_, t1), (_, t2), (_, t3)] = change.phases;
        // Rates of the phase durations: the peak a_p² C = target − v + a²/(2 j_up) without
        // the hold, the hold's length from the speed balance with it.
        let lift = -dv + x.a * da / k.j_up;
        let rates = if t2 > 0.0 {
            [
                if t1 > 0.0 { -da / k.j_up } else { 0.0 },
                lift / k.a_hi,
                0.0,
            ]
        } else {
            let peak = t3 * k.j_dn;
            let dpeak = lift / (2.0 * (0.5 / k.j_up + 0.5 / k.j_dn) * peak);
            [
                if t1 > 0.0 { (dpeak - da) / k.j_up } else { 0.0 },
                0.0,
                dpeak / k.j_dn,
            ]
        };
        let (mut s, mut ds) = (x, (dv, da));
        // The start itself moves at its speed.
        let (mut d_duration, mut d_position) = (0.0, x.v);
        for (&(j, t), dt) in change.phases.iter().zip(rates) {
            let next = s.advance(j, t);
            d_position += t * ds.0 + t * t / 2.0 * ds.1 + next.v * dt;
            ds = (ds.0 + t * ds.1 + next.a * dt, ds.1 + j * dt);
            d_duration += dt;
            s = next;
        }
        let finite = |r: f64| if r.is_finite() { r } else { 0.0 };
        (change, s.p, finite(d_duration), finite(d_position))
    }

    /// How the change moves when the speed it must gain, target − v (the start
    /// acceleration fixed), grows at the rate `rate`: (dτ, ∫ ∂v dt), the rate of its
    /// duration and the integral over the change of the rate of its speed curve. A later
    /// switch s_k between the jerks j_k and j_k+1 changes the speed after it by
    /// (j_k − j_k+1)(t − s_k), so ∫ ∂v dt = Σ_k (j_k − j_k+1) ds_k (τ − s_k)²/2 over the
    /// two inner switches. The phase lengths are the closed forms of [`Self::up`] (in the
    /// mirrored frame where the peak acceleration is negative). Not finite where the peak
    /// acceleration is zero.
    pub fn sensitivity(&self, rate: f64, k: &Kin) -> (f64, f64) {
        let [(j1, t1), (j2, t2), (j3, t3)] = self.phases;
        // The mirrored frame of a negative peak: jerks −j_dn, +j_up, hold at a_lo.
        let (lift, j_up, j_dn, a_hold) = if j3 > 0.0 {
            (-rate, k.j_dn, k.j_up, -k.a_lo)
        } else {
            (rate, k.j_up, k.j_dn, k.a_hi)
        };
        let (d1, d2, d3) = if t2 > 0.0 {
            (0.0, lift / a_hold, 0.0)
        } else {
            // a_p² C = target − v + a²/(2 j_up), C = 1/(2 j_up) + 1/(2 j_dn).
            let peak = t3 * j_dn;
            let d_peak = lift / ((1.0 / j_up + 1.0 / j_dn) * peak);
            (
                if t1 > 0.0 { d_peak / j_up } else { 0.0 },
                0.0,
                d_peak / j_dn,
            )
        };
        let end = t1 + t2 + t3;
        let (s1, s2) = (t1, t1 + t2);
        let moved = (j1 - j2) * d1 * (end - s1) * (end - s1) / 2.0
            + (j2 - j3) * (d1 + d2) * (end - s2) * (end - s2) / 2.0;
        (d1 + d2 + d3, moved)
    }

    /// Duration \[s\].
    pub fn duration(&self) -> f64 {
        self.phases[0].1 + self.phases[1].1 + self.phases[2].1
    }

    /// The state after the change from `x`; the speed and acceleration are set to the
    /// target ones exactly (they are, up to rounding).
    pub fn end(&self, x: Kstate, target: f64) -> Kstate {
        let mut end = self
            .phases
            .iter()
            .fold(x, |s, &(j, t)| if t > 0.0 { s.advance(j, t) } else { s });
        end.v = target;
        end.a = 0.0;
        end
    }

    /// The jerk [rad/s³] `t` \[s\] after the start (0 beyond the end).
    pub fn jerk_at(&self, t: f64) -> f64 {
        let mut from = 0.0;
        for &(j, len) in &self.phases {
            from += len;
            if t < from {
                return j;
            }
        }
        0.0
    }

    /// The state `t` \[s\] after the start `x` (beyond the end: the cruise at the end speed).
    pub fn at(&self, x: Kstate, target: f64, t: f64) -> Kstate {
        let mut s = x;
        let mut left = t;
        for &(j, len) in &self.phases {
            if left <= len {
                return s.advance(j, left);
            }
            s = s.advance(j, len);
            left -= len;
        }
        let end = self.end(x, target);
        end.advance(0.0, left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin() -> Kin {
        Kin {
            a_hi: 2.0,
            a_lo: -3.0,
            j_up: 10.0,
            j_dn: 7.0,
            v_hi: 5.0,
            v_lo: -4.0,
        }
    }

    /// Every change ends at the target speed with zero acceleration, whichever branch
    /// (up, down, with and without the hold) it takes, and its phases keep the limits.
    #[test]
    fn ends_on_the_target_speed() {
        let k = kin();
        for &(v, a, target) in &[
            (0.0, 0.0, 1.0),
            (0.0, 0.0, 4.0),
            (0.0, 1.5, 0.0),
            (1.0, -2.5, 3.0),
            (1.0, -2.5, -3.0),
            (-1.0, 1.0, -3.5),
            (2.0, 0.0, 2.0),
        ] {
            let ch = Change::new(v, a, target, &k);
            let x = Kstate { p: 0.0, v, a };
            let mut s = x;
            for &(j, t) in &ch.phases {
                assert!(t >= 0.0 && (j == 0.0 || j == k.j_up || j == -k.j_dn));
                s = s.advance(j, t);
                assert!(s.a <= k.a_hi + 1e-12 && s.a >= k.a_lo - 1e-12);
            }
            // 1e-12: rounding of the closed forms, for speeds of order 1 rad/s.
            assert!((s.v - target).abs() < 1e-12 && s.a.abs() < 1e-12, "{s:?}");
        }
    }

    /// The rates of [`Change::with_slope`] against central differences of the duration and
    /// the end position along a path of constant jerk, on every branch.
    #[test]
    fn slopes_match_central_differences() {
        let k = kin();
        let h = 1e-6;
        for &(v, a, jerk, target) in &[
            (0.0, 0.5, 10.0, 1.0),
            (0.0, 0.5, -7.0, 4.0),
            (0.0, 1.5, 10.0, 0.0),
            (1.0, -2.5, 10.0, 3.0),
            (1.0, -2.5, -7.0, -3.0),
            (-1.0, 1.0, 0.0, -3.5),
        ] {
            let x = Kstate { p: 0.3, v, a };
            let (_, _, dt, dp) = Change::with_slope(x, jerk, target, &k);
            let at = |s: f64| {
                let y = x.advance(jerk, s);
                let c = Change::new(y.v, y.a, target, &k);
                (c.duration(), c.end(y, target).p)
            };
            let ((t0, p0), (t1, p1)) = (at(-h), at(h));
            // 1e-6: the central difference's error, h² times the third derivatives.
            assert!(
                (dt - (t1 - t0) / (2.0 * h)).abs() < 1e-6,
                "{v} {a} {jerk} {target}: {dt}"
            );
            assert!(
                (dp - (p1 - p0) / (2.0 * h)).abs() < 1e-6,
                "{v} {a} {jerk} {target}: {dp}"
            );
        }
    }
}

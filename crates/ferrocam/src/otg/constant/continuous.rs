//! Continuous mode: the forward/backward construction of Bäckström (2014), §2.6, in
//! continuous time, with the switching instants solved from closed-form phase equations.
//!
//! Forward from the start the axis follows the maximal path u_pmax (eq. 2.37–2.52): full
//! torque rate until the torque limit, hold, then the least torque rate just in time to
//! reach the speed limit with zero acceleration (eq. 2.39, 2.46), then cruise. Backward from
//! the goal it follows the same maximal path in reversed time (u_nmin, eq. 2.65–2.66;
//! §2.7: reversing time flips the signs of A and B). Between them a synchronisation phase
//! of constant torque rate u_min aligns the torques (eq. 2.68–2.73). Its duration follows
//! from the torques; equal speeds after it fix the backward time for each forward time;
//! equal positions leave one scalar equation, the position gap, whose root is the switching
//! instant. Each phase of each path is a polynomial in its time, so the gap is known in
//! closed form piece by piece, and its root is bracketed by the phase ends and polished to
//! machine precision: the cost does not depend on the duration. Both directions (u_pmax and
//! the mirrored u_pmin, Appendix 7.2) are solved and the faster one is kept.

use super::axis::OtgAxis;
use super::kinematics::{Kin, Kstate, brake};
use crate::math::sqrt;
use crate::numerics::{newton_bracketed, stationary_bracketed};
use crate::otg::Bounds;
use crate::otg::{AxisState, OtgError, OtgTarget};

/// The jerk bounds of one direction with the ratios the construction uses, worked out once
/// per plan for both directions so that the searches multiply instead of divide.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rates {
    /// Largest jerk j_up [rad/s³] (> 0).
    pub j_up: f64,
    /// Magnitude of the smallest jerk j_dn [rad/s³] (> 0).
    pub j_dn: f64,
    /// 1/j_up, 1/j_dn [s³/rad].
    inv_up: f64,
    inv_dn: f64,
    /// k = 1 + j_up/j_dn: while the jerk is j_up the level W = v + a²/(2 j_dn) grows k times
    /// as fast as the speed, dW/dt = k a (eq. 2.75).
    k: f64,
    /// 2 j_up/k = 2 j_up j_dn/(j_up + j_dn): the peak acceleration a* of a path that starts
    /// at rest and turns to zero acceleration at speed v has a*² = (2 j_up/k) v (eq. 2.46).
    peak_gain: f64,
    /// 1/a_hi and 1/(−a_lo) [s²/rad]: the holds of the forward and the backward path.
    inv_a_hi: f64,
    inv_a_lo: f64,
}

impl Rates {
    /// The rates of the direction u_pmax first (§2.6) and of the mirrored one (Appendix
    /// 7.2, [`Kin::mirrored`]): the same five reciprocals serve both.
    fn both(k: &Kin) -> (Self, Self) {
        let sum = k.j_up + k.j_dn;
        let (inv_up, inv_dn, inv_sum) = (1.0 / k.j_up, 1.0 / k.j_dn, 1.0 / sum);
        let (inv_a_hi, inv_a_lo) = (1.0 / k.a_hi, -1.0 / k.a_lo);
        let peak_gain = 2.0 * k.j_up * k.j_dn * inv_sum;
        let up = Self {
            j_up: k.j_up,
            j_dn: k.j_dn,
            inv_up,
            inv_dn,
            k: sum * inv_dn,
            peak_gain,
            inv_a_hi,
            inv_a_lo,
        };
        let down = Self {
            j_up: k.j_dn,
            j_dn: k.j_up,
            inv_up: inv_dn,
            inv_dn: inv_up,
            k: sum * inv_up,
            peak_gain,
            inv_a_hi: inv_a_lo,
            inv_a_lo: inv_a_hi,
        };
        (up, down)
    }

    /// The synchronisation level W = v + a²/(2 j_dn): the speed at which a phase of jerk
    /// −j_dn started in `x` passes zero acceleration (eq. 2.75).
    #[inline]
    fn level(&self, x: &Kstate) -> f64 {
        x.v + 0.5 * x.a * x.a * self.inv_dn
    }
}

/// The maximal path from `x0`: jerk `j_up` to the peak acceleration (phase A), hold at
/// `a_hi` (B), jerk −`j_dn` down to zero acceleration exactly at `v_hi` (C), cruise (D).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MaxPath {
    pub x0: Kstate,
    pub j_up: f64,
    pub j_dn: f64,
    pub t_a: f64,
    pub t_b: f64,
    pub t_c: f64,
    pub xb: Kstate,
    pub xc: Kstate,
    pub xd: Kstate,
    /// 1/a of the hold (phase B) [s²/rad].
    inv_hold: f64,
}

impl MaxPath {
    /// The path with the hold at `a_hi` (and its reciprocal `inv_a_hi`).
    fn new(x0: Kstate, (a_hi, inv_a_hi): (f64, f64), r: &Rates, v_hi: f64) -> Self {
        // Peak acceleration a* where braking with j_dn ends exactly at v_hi (eq. 2.39, 2.46).
        let a_star = sqrt(((v_hi - x0.v + 0.5 * x0.a * x0.a * r.inv_up) * r.peak_gain).max(0.0));
        let a_pk = a_star.min(a_hi).max(x0.a);
        let t_a = (a_pk - x0.a) * r.inv_up;
        let xb = x0.advance(r.j_up, t_a);
        // A hold is at a_hi (x0.a ≤ a_hi: the start lies within the limits).
        let inv_hold = inv_a_hi;
        let t_b = if a_star > a_hi && a_pk > 0.0 {
            ((v_hi - r.level(&xb)) * inv_hold).max(0.0)
        } else {
            0.0
        };
        let xc = xb.advance(0.0, t_b);
        let t_c = xc.a.max(0.0) * r.inv_dn;
        let mut xd = xc.advance(-r.j_dn, t_c);
        // Exact in arithmetic; remove the rounding so that the cruise is clean.
        xd.a = 0.0;
        xd.v = v_hi;
        Self {
            x0,
            j_up: r.j_up,
            j_dn: r.j_dn,
            t_a,
            t_b,
            t_c,
            xb,
            xc,
            xd,
            inv_hold,
        }
    }

    /// The path without speed limit: jerk `j_up` to `a_hi`, then hold for ever. Backward
    /// from the goal this is the arrival family used when the synchronisation starts with
    /// a negative acceleration: then the speed only falls after the switch and the backward
    /// path need not turn towards the speed limit.
    fn unbounded(x0: Kstate, (a_hi, inv_a_hi): (f64, f64), r: &Rates) -> Self {
        let t_a = ((a_hi - x0.a) * r.inv_up).max(0.0);
        let xb = x0.advance(r.j_up, t_a);
        Self {
            x0,
            j_up: r.j_up,
            j_dn: r.j_dn,
            t_a,
            t_b: f64::INFINITY,
            t_c: 0.0,
            xb,
            xc: xb,
            xd: xb,
            inv_hold: inv_a_hi,
        }
    }

    /// Time at which the cruise (phase D) begins.
    pub fn t_cruise(&self) -> f64 {
        self.t_a + self.t_b + self.t_c
    }

    /// State at time `t` ≥ 0 along the path.
    pub fn at(&self, t: f64) -> Kstate {
        if t <= self.t_a {
            self.x0.advance(self.j_up, t)
        } else if t <= self.t_a + self.t_b {
            self.xb.advance(0.0, t - self.t_a)
        } else if t <= self.t_cruise() {
            self.xc.advance(-self.j_dn, t - self.t_a - self.t_b)
        } else {
            self.xd.advance(0.0, t - self.t_cruise())
        }
    }

    /// State and jerk at time `t` in phases A and B (0 ≤ `t` ≤ t_a + t_b).
    #[inline]
    fn rising_at(&self, t: f64) -> (Kstate, f64) {
        if t <= self.t_a {
            (self.x0.advance(self.j_up, t), self.j_up)
        } else {
            (self.xb.advance(0.0, t - self.t_a), 0.0)
        }
    }

    /// Time in phase A at which the level is `w`; `rising` picks the branch after the
    /// acceleration has passed zero.
    fn phase_a_time_at_level(&self, w: f64, rising: bool, r: &Rates) -> f64 {
        // W(t) = W(0) + k (a0 t + j t²/2), k = 1 + j_up/j_dn.
        let a0 = self.x0.a;
        let disc = (a0 * a0 + (w - r.level(&self.x0)) * r.peak_gain).max(0.0);
        let root = sqrt(disc);
        let t = if rising { -a0 + root } else { -a0 - root } * r.inv_up;
        t.clamp(0.0, self.t_a)
    }

    /// Time at which the level first reaches `w` after the acceleration is ≥ 0 (phases A, B).
    fn rising_time_at_level(&self, w: f64, r: &Rates) -> f64 {
        if w <= r.level(&self.xb) || self.t_b == 0.0 {
            self.phase_a_time_at_level(w, true, r)
        } else {
            self.t_a + ((w - r.level(&self.xb)) * self.inv_hold).clamp(0.0, self.t_b)
        }
    }
}

/// One solution of the forward/backward match in the solved frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plan {
    /// Forward time, cruise included [s].
    pub t_fwd: f64,
    /// Synchronisation time [s].
    pub t_sync: f64,
    /// Backward time [s].
    pub t_bwd: f64,
    /// +1 for u_pmax, −1 for the mirrored u_pmin direction.
    pub sign: f64,
    /// Whether the plan cruises at the speed limit (the backward path turns to it).
    pub cruise: bool,
}

impl Plan {
    pub fn duration(&self) -> f64 {
        self.t_fwd + self.t_sync + self.t_bwd
    }
}

/// Forward and backward maximal paths for one direction, in the solved frame.
struct Direction {
    rates: Rates,
    fwd: MaxPath,
    bwd: MaxPath,
    /// The backward path without the turn to the speed limit, for the matches.
    arrive: MaxPath,
    vf: f64,
}

impl Direction {
    fn new(x0: Kstate, goal: Kstate, k: &Kin, rates: Rates) -> Self {
        // Backward in time: (p, v, a) → (−p, v, −a) turns the arrival at the goal into a
        // maximal path with the acceleration bound −a_lo (§2.7).
        let tilde = Kstate {
            p: -goal.p,
            v: goal.v,
            a: -goal.a,
        };
        Self {
            fwd: MaxPath::new(x0, (k.a_hi, rates.inv_a_hi), &rates, k.v_hi),
            bwd: MaxPath::new(tilde, (-k.a_lo, rates.inv_a_lo), &rates, k.v_hi),
            arrive: MaxPath::unbounded(tilde, (-k.a_lo, rates.inv_a_lo), &rates),
            vf: goal.v,
            rates,
        }
    }

    /// Position gap between the backward path and the end of the synchronisation started
    /// at forward time `t` (in phases A, B of the forward path), its slope d/dt, the
    /// backward time and the synchronisation time.
    #[inline]
    fn gap(&self, t: f64) -> (f64, f64, f64, f64) {
        let r = &self.rates;
        let (xf, j_f) = self.fwd.rising_at(t);
        let w = r.level(&xf).max(self.vf);
        let s = self.arrive.rising_time_at_level(w, r);
        let (xb, j_b) = self.arrive.rising_at(s);
        // Eq. (2.72) with the backward torque: a_B = −ã.
        let t_sync = (xf.a + xb.a) * r.inv_dn;
        let end = xf.advance(-r.j_dn, t_sync);
        // Slope: the levels stay equal, ds/dt = W'(t)/V'(s) with W' = a (1 + j/j_dn) (k
        // while the jerk is j_up, 1 on the hold); the synchronisation ends with the
        // backward speed, so it enters only through t_sync.
        let gain = |j: f64| if j > 0.0 { r.k } else { 1.0 };
        let ds = xf.a * gain(j_f) / (xb.a * gain(j_b));
        let dts = (j_f + j_b * ds) * r.inv_dn;
        let slope = -xb.v * ds - (xf.v + t_sync * (xf.a + t_sync * j_f / 2.0)) - xb.v * dts;
        (-xb.p - end.p, slope, s, t_sync)
    }

    /// Adds the fastest plan of this direction to `best` if it beats it; the pieces whose
    /// shortest plan cannot are not searched.
    fn solve(&self, sign: f64, best: &mut Option<Plan>) {
        let r = &self.rates;
        let fwd = &self.fwd;
        let t_cr = fwd.t_a + fwd.t_b;
        let gap_cruise = -self.bwd.xd.p - fwd.xd.p;
        if gap_cruise >= 0.0 {
            keep(
                best,
                Plan {
                    t_fwd: fwd.t_cruise() + gap_cruise / fwd.xd.v,
                    t_sync: 0.0,
                    t_bwd: self.bwd.t_cruise(),
                    sign,
                    cruise: true,
                },
            );
        }
        // Two pieces of forward time on which the gap is smooth and the level ≥ v_f: while
        // the acceleration is negative the level falls (and may exceed v_hi: the speed
        // falls from the switch on, so only the level has to match); from where it is
        // ≥ 0 on the level rises until the forward path turns to the speed limit at t_cr.
        let vf = self.vf;
        let w0 = r.level(&fwd.x0);
        let (t_m, w_m) = if fwd.x0.a < 0.0 {
            let t_m = (-fwd.x0.a * r.inv_up).min(fwd.t_a);
            (t_m, r.level(&fwd.at(t_m)))
        } else {
            (0.0, w0)
        };
        let rise = if w_m >= vf {
            t_m
        } else {
            fwd.rising_time_at_level(vf, r)
        };
        let at_rise = self.gap(rise);
        if t_m > 0.0 && w0 >= vf {
            let end = if w_m >= vf {
                (t_m, Some(at_rise))
            } else {
                (fwd.phase_a_time_at_level(vf, false, r), None)
            };
            self.falling(sign, end, best);
        }
        if rise <= t_cr {
            // The level rises with t, and with it the backward time and the
            // synchronisation (both accelerations grow): the plan at `rise` is the
            // piece's shortest. At t_cr the synchronisation is the two turns to the
            // speed limit without cruise: the gap there is the cruise gap.
            let bound = rise + at_rise.3 + at_rise.2;
            if best.is_some_and(|b| bound >= b.duration()) {
                return;
            }
            // Where both paths hold their accelerations the root has a closed form; below
            // that the search runs on what is left.
            let mut hi = (t_cr, gap_cruise);
            if let Some(holds) = Holds::new(self, rise) {
                let g = holds.gap(holds.tau_lo);
                if g != 0.0 && (g > 0.0) != (gap_cruise > 0.0) {
                    keep(best, holds.plan(gap_cruise, sign, fwd.t_a, self.arrive.t_a));
                    return;
                }
                hi = (fwd.t_a + holds.tau_lo, g);
            }
            self.search(sign, (rise, at_rise), hi, bound, best);
        }
    }

    /// The piece [0, `end`] of falling level (acceleration < 0), with the gap at `end` if
    /// known.
    ///
    /// Here the gap need not be monotone: it can cross zero up to three times (the
    /// up-down-up profiles whose acceleration keeps its sign have two extrema in it). The
    /// piece is cut into [`FALLING_PARTS`] parts, each searched as [`Self::part`] does, in
    /// order, until the first plan. That plan is the piece's fastest, and a part whose
    /// start cannot beat `best` ends the search: on the piece the plans (t_sync ≥ 0) form
    /// an initial segment of it — with the backward path on its hold always (its
    /// acceleration −a_lo is at least the forward one's magnitude), on its ramp for all t
    /// or none (equal levels fix a_f² − ã² to a constant there) — and on them the duration
    /// T = t + s + t_sync grows: dT/dt = k (a_f + ã)/ã = k j_dn t_sync/ã ≥ 0.
    fn falling(
        &self,
        sign: f64,
        (end, at_end): (f64, Option<(f64, f64, f64, f64)>),
        best: &mut Option<Plan>,
    ) {
        let mut from = (0.0, self.gap(0.0));
        let found = best.map(|b| b.duration());
        for i in 1..=FALLING_PARTS {
            let (lo, at_lo) = from;
            let duration = lo + at_lo.2 + at_lo.3;
            if at_lo.3 < -1e-12 * (1.0 + duration) || best.is_some_and(|b| duration >= b.duration())
            {
                return;
            }
            let to = if i == FALLING_PARTS {
                (end, at_end.unwrap_or_else(|| self.gap(end)))
            } else {
                let t = end * i as f64 / FALLING_PARTS as f64;
                (t, self.gap(t))
            };
            self.part(sign, from, to, duration, best);
            if best.map(|b| b.duration()) != found {
                return;
            }
            from = to;
        }
    }

    /// One part of the falling piece: searched if the gap changes sign; if not, but it
    /// leaves the part's end away from zero after entering it towards zero, the extremum
    /// between (a root of the slope) splits the part in two. A start where the gap is
    /// stationary (as when the start holds the acceleration limit: the synchronisation is
    /// then empty and its slope zero) counts as towards zero.
    fn part(
        &self,
        sign: f64,
        (lo, at_lo): (f64, (f64, f64, f64, f64)),
        (hi, at_hi): (f64, (f64, f64, f64, f64)),
        bound: f64,
        best: &mut Option<Plan>,
    ) {
        // The level falls, so the backward time is at least its value at `hi`.
        let bound = bound.max(lo + at_hi.2);
        if best.is_some_and(|b| bound >= b.duration()) {
            return;
        }
        let (g_lo, g_hi) = (at_lo.0, at_hi.0);
        let toward = |slope: f64| (g_lo > 0.0) == (slope < 0.0) && slope != 0.0;
        // Unless the gap is too far from zero for the slopes to bring it there: with the
        // slope monotone on each side of the extremum, the gap changes by at most
        // |slope at the end| × width on that side (twice that is required at both ends).
        let width = hi - lo;
        let far =
            g_lo.abs() > 2.0 * at_lo.1.abs() * width && g_hi.abs() > 2.0 * at_hi.1.abs() * width;
        let dip = (g_lo > 0.0) == (g_hi > 0.0)
            && g_lo != 0.0
            && !far
            && toward(-at_hi.1)
            && (toward(at_lo.1) || at_lo.1.abs() <= 1e-9 * at_hi.1.abs());
        if dip {
            // The slope changes sign on (lo, hi); if it is zero at lo, from just inside.
            let from = if toward(at_lo.1) {
                (lo, at_lo)
            } else {
                let from = lo + 1e-9 * (hi - lo);
                let at = self.gap(from);
                if !toward(at.1) {
                    return;
                }
                (from, at)
            };
            // Any point of the search where the gap has crossed zero splits the part at
            // once (a zero slope ends the search there). Otherwise the extremum to 1e-9 of
            // the part: the gap there is then within ~1e-18 of the part's curvature scale
            // of its extreme value, so only a tangency closer than that could be missed.
            let crossed = core::cell::Cell::new(None);
            let t_x = stationary_bracketed(
                |t| {
                    let at = self.gap(t);
                    if (at.0 > 0.0) != (g_lo > 0.0) {
                        crossed.set(Some(at));
                        (at.0, 0.0)
                    } else {
                        (at.0, at.1)
                    }
                },
                from.0,
                hi,
                (from.1.0, from.1.1),
                (g_hi, at_hi.1),
                1e-9 * (hi - lo),
            );
            let at_x = crossed.get().unwrap_or_else(|| self.gap(t_x));
            self.search(sign, (lo, at_lo), (t_x, at_x.0), bound, best);
            self.search(sign, (t_x, at_x), (hi, g_hi), bound, best);
        } else {
            self.search(sign, (lo, at_lo), (hi, g_hi), bound, best);
        }
    }

    /// The root of the gap between forward times `lo` and `hi` (with the gap's values
    /// there), if the gap changes sign, as a plan into `best`; not searched if `bound`, a
    /// lower bound on the duration of any plan on the piece, does not beat `best`.
    fn search(
        &self,
        sign: f64,
        (lo, at_lo): (f64, (f64, f64, f64, f64)),
        (hi, g_hi): (f64, f64),
        bound: f64,
        best: &mut Option<Plan>,
    ) {
        if best.is_some_and(|b| bound >= b.duration()) {
            return;
        }
        let (g_lo, _, s_lo, ts_lo) = at_lo;
        let t = if g_lo == 0.0 {
            lo
        } else if (g_lo > 0.0) == (g_hi > 0.0) {
            return;
        } else {
            newton_bracketed(
                |t| {
                    let (g, slope, ..) = self.gap(t);
                    (g, slope)
                },
                lo,
                hi,
                g_lo,
                g_hi,
            )
        };
        let (s, ts) = if t == lo {
            (s_lo, ts_lo)
        } else {
            let (_, _, s, ts) = self.gap(t);
            (s, ts)
        };
        keep(
            best,
            Plan {
                t_fwd: t,
                t_sync: ts,
                t_bwd: s,
                sign,
                cruise: false,
            },
        );
    }
}

/// The gap where both paths hold: the forward one at A = a_hi from its hold start (p, v)
/// for τ = t − t_a, the backward one at B = −a_lo from (p̃, ṽ) for σ. Equal levels
/// v + A τ + A²/(2 j_dn) = ṽ + B σ + B²/(2 j_dn) make σ = α + β τ linear, the
/// synchronisation (A + B)/j_dn constant (eq. 2.72), and the gap a quadratic in τ.
struct Holds {
    /// The quadratic's coefficients c0, c1, c2 (c2 < 0).
    c: [f64; 3],
    alpha: f64,
    beta: f64,
    t_sync: f64,
    /// Where the region begins (both paths in their holds, and at least `rise`) and ends.
    tau_lo: f64,
    tau_hi: f64,
}

impl Holds {
    /// The region of `d` from forward time `rise` on, if the forward path holds there.
    fn new(d: &Direction, rise: f64) -> Option<Self> {
        let (f, b, r) = (&d.fwd, &d.arrive, &d.rates);
        if f.t_b <= 0.0 {
            return None;
        }
        let (fx, bx) = (&f.xb, &b.xb);
        let (w_f, w_b) = (r.level(fx), r.level(bx));
        let (alpha, beta) = ((w_f - w_b) * b.inv_hold, fx.a * b.inv_hold);
        let tau_lo = (rise - f.t_a).max((w_b - w_f) * f.inv_hold).max(0.0);
        if tau_lo > f.t_b {
            return None;
        }
        let ts = (fx.a + bx.a) * r.inv_dn;
        // −(p̃ + ṽ σ + B σ²/2) − (p_f + v_f ts + A ts²/2 − j_dn ts³/6) with
        // p_f = p + v τ + A τ²/2, v_f = v + A τ.
        let end0 = fx.p + ts * (fx.v + ts * (fx.a / 2.0 - ts * r.j_dn / 6.0));
        let back0 = bx.p + alpha * (bx.v + alpha * bx.a / 2.0);
        let c = [
            -back0 - end0,
            -beta * (bx.v + bx.a * alpha) - fx.v - fx.a * ts,
            -(bx.a * beta * beta + fx.a) / 2.0,
        ];
        Some(Self {
            c,
            alpha,
            beta,
            t_sync: ts,
            tau_lo,
            tau_hi: f.t_b,
        })
    }

    fn gap(&self, tau: f64) -> f64 {
        self.c[0] + tau * (self.c[1] + tau * self.c[2])
    }

    /// The plan at the root in [τ_lo, τ_hi], where the gap changes sign (`g_hi` at τ_hi):
    /// the root of the quadratic there, in the cancellation-free form, polished by one
    /// Newton step on the quadratic. `t_a`, `s_a`: where the holds begin.
    fn plan(&self, g_hi: f64, sign: f64, t_a: f64, s_a: f64) -> Plan {
        let [c0, c1, c2] = self.c;
        let root = sqrt((c1 * c1 - 4.0 * c2 * c0).max(0.0));
        let q = -0.5 * (c1 + if c1 >= 0.0 { root } else { -root });
        let (r1, r2) = (q / c2, c0 / q);
        let (lo, hi) = (self.tau_lo, self.tau_hi);
        // The root inside; the other one lies outside (one sign change).
        let inside = |r: f64| r >= lo && r <= hi;
        let mut tau = if inside(r1) || !inside(r2) { r1 } else { r2 };
        if !tau.is_finite() || g_hi == 0.0 {
            tau = hi;
        }
        tau = (tau - self.gap(tau) / (c1 + 2.0 * c2 * tau)).clamp(lo, hi);
        Plan {
            t_fwd: t_a + tau,
            t_sync: self.t_sync,
            t_bwd: s_a + self.alpha + self.beta * tau,
            sign,
            cruise: false,
        }
    }
}

/// The parts the falling piece is searched in (three roots at most; four parts, each
/// with at most one extremum in the cases seen, find them all).
const FALLING_PARTS: usize = 4;

/// Replaces `best` by `plan` if that is faster and valid.
fn keep(best: &mut Option<Plan>, plan: Plan) {
    // A synchronisation needs the backward torque below the forward one (eq. 2.73).
    if plan.t_sync >= -1e-12 * (1.0 + plan.duration())
        && best.is_none_or(|b| plan.duration() < b.duration())
    {
        *best = Some(Plan {
            t_sync: plan.t_sync.max(0.0),
            ..plan
        });
    }
}

/// Solves the time-optimal plan from `x0` to `goal` (kinematic, original frame).
#[cfg(feature = "alloc")]
pub(crate) fn plan(x0: Kstate, goal: Kstate, k: &Kin) -> Option<Plan> {
    solved(x0, goal, k).map(|(plan, _)| plan)
}

/// [`plan`] with the paths of the direction it takes.
fn solved(x0: Kstate, goal: Kstate, k: &Kin) -> Option<(Plan, Direction)> {
    let (up_rates, down_rates) = Rates::both(k);
    let up = Direction::new(x0, goal, k, up_rates);
    let down = Direction::new(x0.neg(), goal.neg(), &k.mirrored(), down_rates);
    // The direction that first pushes towards where the goal lies (past the distance
    // the speed change itself covers) is solved first: its plan is usually the faster,
    // and it then spares the other direction most of its search.
    let change = if goal.v > x0.v { k.a_hi } else { k.a_lo };
    let ahead = goal.p - x0.p > (goal.v * goal.v - x0.v * x0.v) / (2.0 * change);
    let mut best = None;
    let order = if ahead {
        [(1.0, &up), (-1.0, &down)]
    } else {
        [(-1.0, &down), (1.0, &up)]
    };
    for (sign, d) in order {
        d.solve(sign, &mut best);
    }
    best.map(|plan: Plan| (plan, if plan.sign > 0.0 { up } else { down }))
}

/// Largest number of constant-jerk segments of a trajectory: two of the brake pre-phase,
/// four forward, one synchronisation, three backward.
const SEGMENTS: usize = 10;

/// The brake pre-phase from `x0` ([`brake`]) and the state where it ends.
pub(crate) fn braked(x0: Kstate, k: &Kin) -> ([(f64, f64); 2], Kstate) {
    let phases = brake(&x0, k);
    let end = phases.iter().fold(
        x0,
        |x, &(j, len)| if len > 0.0 { x.advance(j, len) } else { x },
    );
    (phases, end)
}

/// A time-optimal trajectory in continuous time: at most ten phases of constant torque
/// rate, exact switching instants, evaluable at any time. Allocation-free.
///
/// A start whose acceleration must carry the speed over a limit (even the fastest return
/// to zero torque ends beyond it) begins with a brake pre-phase, as Ruckig's: full negative
/// torque rate (hold at the torque limit if reached) until the speed is back at the limit,
/// then the time-optimal trajectory from there. The speed then exceeds its limit for the
/// brake's duration, by at most a²/(2 j_dn) with a = (G τ₀ − T_l)/J the start acceleration
/// and j_dn = G |u_min|/J (mirrored for the lower limit).
#[derive(Debug, Clone, Copy)]
pub struct ContinuousTrajectory {
    axis: OtgAxis,
    /// Jerk [rad/s³] and duration [s] of each phase, in the original frame.
    phases: [(f64, f64); SEGMENTS],
    /// Kinematic state at the start of each phase, original frame.
    starts: [Kstate; SEGMENTS],
    end: Kstate,
    duration: f64,
}

impl ContinuousTrajectory {
    /// The time-optimal trajectory of `axis` from `start` to `target`. The front door
    /// [`plan`](crate::otg::plan) calls it for a constant load with a torque-rate limit in
    /// continuous mode, and checks its result:
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, Planner, plan};
    /// // J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, 0 → 0.05 rad.
    /// let input = Input {
    ///     load: ConstantLoad::new(0.1)?,
    ///     inertia: 0.0,
    ///     gear: 33.0,
    ///     start: AxisState::default(),
    ///     target: OtgTarget { position: 0.05, speed: 0.0 },
    ///     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
    ///     mode: Mode::Continuous,
    /// };
    /// let traj = plan(&input)?;
    /// assert_eq!(traj.planner(), Planner::ConstantContinuous);
    /// // d/v + v/a + a/j = 42.12121 ms (the case of Bäckström (2014), Fig. 4.31).
    /// assert!((traj.duration() - 0.042_121_21).abs() < 1e-8);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`OtgError`] if the start state lies outside the limits or the target speed
    /// outside the speed limits.
    pub fn new(axis: &OtgAxis, start: &AxisState, target: &OtgTarget) -> Result<Self, OtgError> {
        let (x0, goal) = axis.check(start, target)?;
        let k = axis.kin();
        let (brake, braked_start) = braked(x0, &k);
        let (plan, direction) = solved(braked_start, goal, &k).ok_or(OtgError::NoPlan)?;
        Ok(Self::from_plan(axis, x0, &brake, &plan, &direction, goal))
    }

    /// The trajectory from `start`: `brake`, then `plan` along the paths of `d`.
    fn from_plan(
        axis: &OtgAxis,
        start: Kstate,
        brake: &[(f64, f64); 2],
        plan: &Plan,
        d: &Direction,
        goal: Kstate,
    ) -> Self {
        let (f, b) = (&d.fwd, if plan.cruise { &d.bwd } else { &d.arrive });
        let t = plan.t_fwd;
        let s = plan.t_bwd;
        let part = |from: f64, len: f64, at: f64| (at - from).clamp(0.0, len);
        let solved = [
            brake[0],
            brake[1],
            (f.j_up, part(0.0, f.t_a, t)),
            (0.0, part(f.t_a, f.t_b, t)),
            (-f.j_dn, part(f.t_a + f.t_b, f.t_c, t)),
            (0.0, (t - f.t_cruise()).max(0.0)),
            (-d.rates.j_dn, plan.t_sync),
            (-b.j_dn, (s - b.t_a - b.t_b).max(0.0)),
            (0.0, part(b.t_a, b.t_b, s)),
            (b.j_up, part(0.0, b.t_a, s)),
        ];
        let mut phases = [(0.0, 0.0); SEGMENTS];
        let mut starts = [Kstate::default(); SEGMENTS];
        let mut state = start;
        let mut duration = 0.0;
        for (i, (j, len)) in solved.into_iter().enumerate() {
            // The brake is in the original frame, the plan in the solved one.
            let j = if i < 2 { j } else { j * plan.sign };
            starts[i] = state;
            phases[i] = (j, len);
            state = state.advance(j, len);
            duration += len;
        }
        Self {
            axis: *axis,
            phases,
            starts,
            end: goal,
            duration,
        }
    }

    /// Duration \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Kinematic state and jerk at time `t` [s]; before 0 the start, after the end the
    /// target moving on at its speed.
    pub(crate) fn kin_at(&self, t: f64) -> (Kstate, f64) {
        let mut from = 0.0;
        for (i, &(j, len)) in self.phases.iter().enumerate() {
            if t < from + len {
                return (self.starts[i].advance(j, (t - from).max(0.0)), j);
            }
            from += len;
        }
        (self.end.advance(0.0, t - self.duration), 0.0)
    }

    /// The axis state at time `t` \[s\] and the torque rate [N·m/s] applied from then on.
    #[must_use]
    pub fn at(&self, t: f64) -> (AxisState, f64) {
        let (x, j) = self.kin_at(t);
        (self.axis.axis_state(&x), self.axis.torque_rate(j))
    }

    /// The trajectory on the sample grid of its axis: t = 0, h, 2h, … before the end, and
    /// the end itself at t = duration.
    #[cfg(feature = "alloc")]
    #[must_use]
    pub fn sample_grid(&self) -> alloc::vec::Vec<crate::otg::Sample> {
        let h = self.axis.sample_time();
        let inner = crate::math::ceil(self.duration / h) as usize;
        (0..=inner)
            .map(|k| {
                let t = (k as f64 * h).min(self.duration);
                let (s, u) = self.at(t);
                crate::otg::Sample {
                    time: t,
                    torque_rate: if t < self.duration { u } else { 0.0 },
                    torque: s.torque,
                    position: s.position,
                    speed: s.speed,
                }
            })
            .collect()
    }

    /// The phases as (torque rate [N·m/s], duration \[s\]); zero-length phases included.
    pub fn phases(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.phases
            .iter()
            .map(|&(j, len)| (self.axis.torque_rate(j), len))
    }

    /// Largest violation of the axis limits along the trajectory, each relative to the
    /// limit it breaks (0 if all hold): the torque rate of every phase of non-zero length,
    /// the torque at the phase ends (it is linear within a phase) and the speed at the
    /// phase ends and at its extremum inside a phase (where the acceleration passes zero).
    /// A brake pre-phase shows here by design: it starts beyond a limit.
    #[must_use]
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
            let end = x.advance(j, len);
            worst = worst
                .max(over(
                    self.axis.torque_rate(j),
                    l.torque_rate_min,
                    l.torque_rate_max,
                ))
                .max(state(&end))
                .max(
                    x.inner_speed(j, len)
                        .map_or(0.0, |v| over(v, l.speed_min, l.speed_max)),
                );
        }
        worst
    }

    /// The axis the trajectory was planned for.
    #[must_use]
    pub fn axis(&self) -> &OtgAxis {
        &self.axis
    }

    /// The state reached by integrating all phases from the start (equals the target up to
    /// rounding; used to verify the construction).
    #[must_use]
    pub fn integrated_end(&self) -> AxisState {
        let last = SEGMENTS - 1;
        let (j, len) = self.phases[last];
        self.axis.axis_state(&self.starts[last].advance(j, len))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rest_to(axis: &OtgAxis, position: f64) -> ContinuousTrajectory {
        let target = OtgTarget {
            position,
            speed: 0.0,
        };
        ContinuousTrajectory::new(axis, &AxisState::default(), &target).unwrap()
    }

    #[test]
    fn ends_exactly_at_the_target() {
        let axis = OtgAxis::reference();
        for d in [1e-4, 0.03, 0.05, -0.05, 0.7] {
            let traj = rest_to(&axis, d);
            let end = traj.integrated_end();
            assert!((end.position - d).abs() < 1e-12, "{d}: {end:?}");
            assert!(
                end.speed.abs() < 1e-12 && end.torque.abs() < 1e-12,
                "{d}: {end:?}"
            );
        }
    }

    /// A start at 1.99 rad/s with 0.5 N·m on the reference axis of Bäckström (2014), §4.6 (a = 165 rad/s², jerk
    /// 33 000 rad/s³) must cross the 2 rad/s limit: the brake runs full negative torque
    /// rate until the speed is back at 2 rad/s, t = a/j + √(a² − 2 j (2 − 1.99))/j (before
    /// the torque limit at 2a/j = 10 ms), and the speed peaks at 1.99 + a²/(2 j).
    #[test]
    fn brake_pre_phase_closed_form() {
        let axis = OtgAxis::reference();
        let start = AxisState {
            position: 0.0,
            speed: 1.99,
            torque: 0.5,
        };
        let target = OtgTarget {
            position: 0.05,
            speed: 0.0,
        };
        let traj = ContinuousTrajectory::new(&axis, &start, &target).unwrap();
        let (a, j) = (165.0_f64, 33_000.0_f64);
        let t_brake = a / j + sqrt(a * a - 2.0 * j * 0.01) / j;
        let (u, len) = traj.phases().next().unwrap();
        // 1e-12: closed form against the solver's own, both in f64.
        assert!(
            (u + 100.0).abs() < 1e-12 && (len - t_brake).abs() < 1e-12,
            "{u} {len}"
        );
        let (s, _) = traj.at(t_brake);
        assert!((s.speed - 2.0).abs() < 1e-12, "{s:?}");
        let peak = 1.99 + a * a / (2.0 * j);
        let n = 4000;
        let top = (0..=n)
            .map(|i| {
                traj.at(traj.duration() * f64::from(i) / f64::from(n))
                    .0
                    .speed
            })
            .fold(f64::MIN, f64::max);
        // The grid's top lies within (duration/n)² j of the peak; it never exceeds it.
        assert!(top <= peak + 1e-12 && top > peak - 1e-6, "{top} {peak}");
        // After the brake the trajectory keeps within the limits and ends on the target.
        for i in 0..=n {
            let t = t_brake + (traj.duration() - t_brake) * f64::from(i) / f64::from(n);
            assert!(traj.at(t).0.speed <= 2.0 + 1e-12);
        }
        let end = traj.integrated_end();
        assert!((end.position - 0.05).abs() < 1e-12 && end.speed.abs() < 1e-12);
    }
}

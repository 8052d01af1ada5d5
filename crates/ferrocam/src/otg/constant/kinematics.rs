//! The axis in kinematic variables: acceleration a = (G τ − T_l)/J, jerk j = G u/J.
//!
//! With constant dynamics the axis of Bäckström (2014), §2.6, is a pure triple integrator in these variables,
//! so both modes work on [`Kstate`] and [`Kin`] and convert at the edges.

/// Kinematic limits: a_lo < 0 < a_hi, v_lo < 0 < v_hi, jerk in [−j_dn, j_up].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kin {
    pub a_hi: f64,
    pub a_lo: f64,
    pub j_up: f64,
    /// Magnitude of the smallest jerk (> 0).
    pub j_dn: f64,
    pub v_hi: f64,
    pub v_lo: f64,
}

impl Kin {
    /// The limits seen in the mirrored frame (p, v, a) → (−p, −v, −a): the "down" direction
    /// of Bäckström (2014) (u_pmin, Appendix 7.2) becomes the "up" direction (u_pmax, §2.6).
    pub fn mirrored(&self) -> Self {
        Self {
            a_hi: -self.a_lo,
            a_lo: -self.a_hi,
            j_up: self.j_dn,
            j_dn: self.j_up,
            v_hi: -self.v_lo,
            v_lo: -self.v_hi,
        }
    }
}

/// Kinematic state: position p [rad], velocity v [rad/s], acceleration a [rad/s²].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Kstate {
    pub p: f64,
    pub v: f64,
    pub a: f64,
}

impl Kstate {
    /// The state after `t` [s] of constant jerk `j` [rad/s³] (exact).
    #[inline]
    pub fn advance(&self, j: f64, t: f64) -> Self {
        Self {
            p: self.p + t * (self.v + t * (self.a / 2.0 + t * j / 6.0)),
            v: self.v + t * (self.a + t * j / 2.0),
            a: self.a + t * j,
        }
    }

    /// The speed [rad/s] at the extremum inside a sample of `h` [s] with jerk `j`, where the
    /// acceleration crosses zero; `None` if it does not cross inside (0, `h`). The samples
    /// alone miss it: on a coarse grid it can lie beyond a speed limit both ends keep.
    pub fn inner_speed(&self, j: f64, h: f64) -> Option<f64> {
        let crossing = -self.a / j;
        (crossing > 0.0 && crossing < h).then(|| self.advance(j, crossing).v)
    }

    /// The state in the mirrored frame.
    #[inline]
    pub fn neg(&self) -> Self {
        Self {
            p: -self.p,
            v: -self.v,
            a: -self.a,
        }
    }
}

/// The braking pre-phase for a start that must cross a speed limit (as Ruckig's brake
/// profile): the acceleration is so large that even the fastest return to zero
/// acceleration (jerk −j_dn, eq. 2.39) ends above v_hi, or, mirrored, below v_lo. Then the
/// speed limit is exceeded whatever the input; the brake keeps the excursion as short as
/// possible: jerk −j_dn until the speed is back at v_hi, with a hold at a_lo if that comes
/// first. It stops early where going on would make the return to zero acceleration from
/// the other side (jerk j_up) pass below v_lo. Returns up to two (jerk, duration) phases;
/// both of length 0 if the start can keep within the speed limits. The speed peaks at
/// v + a²/(2 j_dn), i.e. at most a_hi²/(2 j_dn) above v_hi.
pub(crate) fn brake(x: &Kstate, k: &Kin) -> [(f64, f64); 2] {
    // The tolerance of the start check: 1e-12 of the speed range, for start states taken
    // from a previous plan that runs on the limit.
    let slack = 1e-12 * (k.v_hi - k.v_lo);
    if x.a > 0.0 && x.v + x.a * x.a / (2.0 * k.j_dn) > k.v_hi + slack {
        brake_down(x, k)
    } else if x.a < 0.0 && x.v - x.a * x.a / (2.0 * k.j_up) < k.v_lo - slack {
        let [(j0, t0), (j1, t1)] = brake_down(&x.neg(), &k.mirrored());
        [(-j0, t0), (-j1, t1)]
    } else {
        [(0.0, 0.0); 2]
    }
}

/// [`brake`] for a start with a > 0 whose return to zero acceleration ends above v_hi.
fn brake_down(x: &Kstate, k: &Kin) -> [(f64, f64); 2] {
    use crate::math::sqrt;
    let (a, v, jd) = (x.a, x.v, k.j_dn);
    // v(t) = v + a t − jd t²/2 falls back to v_hi (the later root).
    let to_v_hi = (a + sqrt((a * a + 2.0 * jd * (v - k.v_hi)).max(0.0))) / jd;
    // The level v(t) − a(t)²/(2 j_up) of the return from below reaches v_lo.
    let r = 1.0 + jd / k.j_up;
    let to_v_lo =
        (a + sqrt((a * a + 2.0 * jd * (v - a * a / (2.0 * k.j_up) - k.v_lo) / r).max(0.0))) / jd;
    let to_a_lo = (a - k.a_lo) / jd;
    let first = to_v_hi.min(to_v_lo);
    if to_a_lo >= first {
        return [(-jd, first), (0.0, 0.0)];
    }
    let at = x.advance(-jd, to_a_lo);
    let hold_to_v_hi = (k.v_hi - at.v) / k.a_lo;
    let hold_to_v_lo = (k.v_lo - at.v + k.a_lo * k.a_lo / (2.0 * k.j_up)) / k.a_lo;
    [
        (-jd, to_a_lo),
        (0.0, hold_to_v_hi.min(hold_to_v_lo).max(0.0)),
    ]
}

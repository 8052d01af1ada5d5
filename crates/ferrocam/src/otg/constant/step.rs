//! Exact discrete step functions of the sampled axis (Bäckström 2014,
//! §3.2, §3.7, Appendix 7.1; reference in [`crate::otg`]).
//!
//! The torque rate is held over each sample (zero-order hold, §2.8), so the state after one
//! sample is exact (`Kstate::advance`). A requested torque rate is limited so that the next
//! state keeps the torque within its limits and can still meet the speed limit exactly:
//! the largest admissible torque rate is the one after which the fastest exact return to
//! zero acceleration (full u_min for whole samples, then one partial sample that lands on
//! zero) ends exactly on the speed limit — the exact approach of eq. (3.12).

use super::axis::OtgAxis;
use super::kinematics::{Kin, Kstate};
use crate::math::{ceil, sqrt};
use crate::otg::AxisState;

/// Speed at which the acceleration first returns to zero from (a, v) with the fastest exact
/// sampled return (jerk −`j_dn` for whole samples of `h`, then a partial sample).
fn reach(a: f64, v: f64, j_dn: f64, h: f64) -> f64 {
    if a <= 0.0 {
        return v;
    }
    let n = (ceil(a / (h * j_dn)) - 1.0).max(0.0);
    v + h * a * (n + 0.5) - h * h * j_dn * n * (n + 1.0) / 2.0
}

/// The largest admissible jerk from `x` under limits `k` with sample time `h` (the
/// maximal step of u_pmax in sampled form).
pub(crate) fn greedy_jerk(x: &Kstate, k: &Kin, h: f64) -> f64 {
    let j_cap = k.j_up.min((k.a_hi - x.a) / h).max(-k.j_dn);
    let next = x.advance(j_cap, h);
    if reach(next.a, next.v, k.j_dn, h) <= k.v_hi {
        return j_cap;
    }
    // Speed reached after the step as a function of the next acceleration a' is piecewise
    // linear: solve it on the right piece.
    let (a, v) = (x.a, x.v);
    let a_next = if v + h * a / 2.0 >= k.v_hi {
        2.0 * (k.v_hi - v) / h - a
    } else {
        let step = h * k.j_dn;
        let guess = sqrt(2.0 * k.j_dn * (k.v_hi - v).max(0.0));
        let mut n = (ceil(guess / step) - 1.0).max(0.0);
        let mut a_next = 0.0;
        for _ in 0..64 {
            a_next = (k.v_hi - v - h * a / 2.0 + h * step * n * (n + 1.0) / 2.0) / (h * (n + 1.0));
            if a_next > (n + 1.0) * step {
                n += 1.0;
            } else if a_next <= n * step && n > 0.0 {
                n -= 1.0;
            } else {
                break;
            }
        }
        a_next
    };
    ((a_next - a) / h).clamp(-k.j_dn, j_cap)
}

/// The lowest speed [rad/s] that no sampled trajectory from `x` can stay above: that of
/// the path whose acceleration rises as fast as the limits allow (jerk min(j_up,
/// (a_hi − a)/h) per sample of `h`), at the instant its acceleration crosses zero (inside a
/// sample). Every admissible trajectory has, at every instant, an acceleration at most that
/// path's (by induction over the samples: both ends of each sample are at most its, and the
/// acceleration is linear in between), hence a speed at most its; so if this speed lies
/// below v_lo, every trajectory from `x` passes below v_lo. `x.v` if `x.a` ≥ 0.
#[cfg(feature = "alloc")]
pub(crate) fn lowest_speed(x: &Kstate, k: &Kin, h: f64) -> f64 {
    let mut x = *x;
    while x.a < 0.0 {
        // a_hi > 0 > a, so the jerk is positive and the loop ends after at most
        // ceil(−a / (h·min(j_up, a_hi/h))) samples.
        let j = k.j_up.min((k.a_hi - x.a) / h);
        if x.a + h * j >= 0.0 {
            return x.v - x.a * x.a / (2.0 * j);
        }
        x = x.advance(j, h);
    }
    x.v
}

/// Admissible jerk interval from `x`: [smallest, largest].
pub(crate) fn jerk_bounds(x: &Kstate, k: &Kin, h: f64) -> (f64, f64) {
    let hi = greedy_jerk(x, k, h);
    let lo = -greedy_jerk(&x.neg(), &k.mirrored(), h);
    (lo.min(hi), hi)
}

/// The limits seen backward in time: (p, v, a) → (−p, v, −a) (§2.7).
fn reversed(k: &Kin) -> Kin {
    Kin {
        a_hi: -k.a_lo,
        a_lo: -k.a_hi,
        ..*k
    }
}

fn tilde(x: &Kstate) -> Kstate {
    Kstate {
        p: -x.p,
        v: x.v,
        a: -x.a,
    }
}

/// One sample forward: the torque rate `torque_rate` [N·m/s] is limited to what keeps the
/// axis within its limits for good (torque limit, exact speed-limit approach of eq. 3.12)
/// and applied for one sample time. Returns the applied torque rate and the next state.
///
/// `torque_rate = u_max` gives the maximal path u_pmax of §2.6, `u_min` the minimal one.
///
/// ```
/// use ferrocam::otg::{step_forward, AxisState, OtgAxis};
/// let axis = OtgAxis::reference();
/// let (u, next) = step_forward(&axis, &AxisState::default(), 1e9);
/// assert_eq!(u, 100.0);
/// assert!((next.torque - 0.04).abs() < 1e-15); // 100 N·m/s × 0.4 ms
/// ```
#[must_use]
pub fn step_forward(axis: &OtgAxis, state: &AxisState, torque_rate: f64) -> (f64, AxisState) {
    let k = axis.kin();
    let h = axis.sample_time();
    let x = kin_state(axis, state);
    let (lo, hi) = jerk_bounds(&x, &k, h);
    let j = (axis.gear() * torque_rate / axis.inertia()).clamp(lo, hi);
    (axis.torque_rate(j), axis.axis_state(&x.advance(j, h)))
}

/// One sample backward in time (§2.7): the state one sample earlier from which the
/// limited torque rate leads to `state`, with the same limits as [`step_forward`] applied
/// in reversed time. `torque_rate = u_max` gives the backward maximal path u_nmin of
/// eq. (2.65): going back in time the speed climbs as fast as the limits allow, so the
/// path is the latest braking that still arrives at `state`.
///
/// ```
/// use ferrocam::otg::{step_backward, step_forward, AxisState, OtgAxis};
/// let axis = OtgAxis::reference();
/// let goal = AxisState { position: 0.05, speed: 0.0, torque: 0.0 };
/// let (u, before) = step_backward(&axis, &goal, 100.0);
/// let (_, again) = step_forward(&axis, &before, u);
/// assert!((again.position - 0.05).abs() < 1e-15 && again.torque.abs() < 1e-15);
/// ```
#[must_use]
pub fn step_backward(axis: &OtgAxis, state: &AxisState, torque_rate: f64) -> (f64, AxisState) {
    let k = reversed(&axis.kin());
    let h = axis.sample_time();
    let x = tilde(&kin_state(axis, state));
    let (lo, hi) = jerk_bounds(&x, &k, h);
    let j = (axis.gear() * torque_rate / axis.inertia()).clamp(lo, hi);
    (
        axis.torque_rate(j),
        axis.axis_state(&tilde(&x.advance(j, h))),
    )
}

fn kin_state(axis: &OtgAxis, s: &AxisState) -> Kstate {
    Kstate {
        p: s.position,
        v: s.speed,
        a: axis.acceleration(s.torque),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The maximal sampled path reaches the speed limit exactly with zero torque, at a
    /// sample, and never exceeds it (eq. 3.12).
    #[test]
    fn forward_path_lands_on_the_speed_limit() {
        let axis = OtgAxis::reference();
        let mut s = AxisState::default();
        let mut max_speed = 0.0_f64;
        for _ in 0..200 {
            let (u, next) = step_forward(&axis, &s, 100.0);
            assert!((-100.0..=100.0).contains(&u));
            assert!(next.torque <= 0.5 + 1e-15);
            max_speed = max_speed.max(next.speed);
            s = next;
        }
        assert!(max_speed <= 2.0 + 1e-12, "{max_speed}");
        assert!(
            (s.speed - 2.0).abs() < 1e-12 && s.torque.abs() < 1e-12,
            "{s:?}"
        );
    }

    /// The lowest unavoidable speed on hand-computed triple-integrator samples (h = 1 s).
    #[test]
    fn lowest_speed_by_hand() {
        let k = |a_hi: f64, j_up: f64| Kin {
            a_hi,
            a_lo: -3.0,
            j_up,
            j_dn: 2.0,
            v_hi: 5.0,
            v_lo: -5.0,
        };
        let x = |v: f64, a: f64| Kstate { p: 0.0, v, a };
        // Jerk 2 from a = −1: a crosses zero at t = 0.5, v = −1·0.5 + 2·0.25/2 = −0.25.
        assert!((lowest_speed(&x(0.0, -1.0), &k(1.0, 2.0), 1.0) + 0.25).abs() < 1e-15);
        // The torque limit a_hi = 0.5 caps the jerk at 1.5: v = −1/(2·1.5) = −1/3.
        assert!((lowest_speed(&x(0.0, -1.0), &k(0.5, 2.0), 1.0) + 1.0 / 3.0).abs() < 1e-15);
        // Jerk 1 from a = −3 for three samples: v = −2.5, −4, then −4.5 at the crossing
        // (the continuous v − a²/(2 j) when the jerk is not capped).
        assert!((lowest_speed(&x(0.0, -3.0), &k(1.0, 1.0), 1.0) + 4.5).abs() < 1e-15);
        // Accelerating already: the start speed.
        assert_eq!(lowest_speed(&x(0.3, 0.5), &k(1.0, 1.0), 1.0), 0.3);
    }

    /// No admissible jerk sequence stays above [`lowest_speed`]: at the instant where the
    /// fastest rising acceleration crosses zero, 2000 pseudo-random sequences (jerks within
    /// their limits, acceleration kept within its limits) are all at or below that speed.
    #[test]
    fn lowest_speed_bounds_every_sequence() {
        let k = Kin {
            a_hi: 0.7,
            a_lo: -2.5,
            j_up: 3.0,
            j_dn: 4.0,
            v_hi: 5.0,
            v_lo: -5.0,
        };
        let (h, x0) = (
            0.6,
            Kstate {
                p: 0.0,
                v: 1.0,
                a: -2.2,
            },
        );
        let low = lowest_speed(&x0, &k, h);
        // The instant of the bound: the fastest rising path's zero crossing.
        let (mut g, mut t_star) = (x0, 0.0);
        loop {
            let j = k.j_up.min((k.a_hi - g.a) / h);
            if g.a + h * j >= 0.0 {
                t_star += -g.a / j;
                break;
            }
            g = g.advance(j, h);
            t_star += h;
        }
        let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..2000 {
            let (mut x, mut t) = (x0, 0.0);
            while t + h <= t_star {
                seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                let r = (seed >> 11) as f64 / (1u64 << 53) as f64;
                let lo = (-k.j_dn).max((k.a_lo - x.a) / h);
                let hi = k.j_up.min((k.a_hi - x.a) / h);
                x = x.advance(lo + (hi - lo) * r, h);
                t += h;
            }
            // The rest up to t* with the largest jerk: the most favourable continuation.
            let j = k.j_up.min((k.a_hi - x.a) / h);
            let v = x.advance(j, t_star - t).v;
            assert!(v <= low + 1e-12, "{v} above {low}");
        }
    }

    /// Stepping backward then forward with the applied torque rate returns to the state.
    #[test]
    fn backward_step_inverts_forward_step() {
        let axis = OtgAxis::reference();
        let mut s = AxisState {
            position: 0.05,
            speed: 0.0,
            torque: 0.0,
        };
        for _ in 0..150 {
            let (u, before) = step_backward(&axis, &s, 100.0);
            let (u2, again) = step_forward(&axis, &before, u);
            assert!((u2 - u).abs() < 1e-9, "{u} {u2}");
            assert!((again.position - s.position).abs() < 1e-14);
            assert!((again.speed - s.speed).abs() < 1e-12);
            assert!(before.speed <= 2.0 + 1e-12 && before.torque >= -0.5 - 1e-15);
            s = before;
        }
        // Backward from rest the speed in the past climbs to the limit, as eq. (2.66) says.
        assert!((s.speed - 2.0).abs() < 1e-12, "{s:?}");
    }
}

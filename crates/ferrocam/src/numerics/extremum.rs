/// The maximum of `f` on [a, b] by Brent's method (golden section with parabolic steps),
/// to an abscissa tolerance `x_tolerance`: (x, f(x)) with x inside [a, b].
///
/// Finds a local maximum; call it on a bracket around the largest sample of a fine grid.
///
/// ```
/// let (x, fx) = ferrocam::numerics::maximize(|x| 1.0 - (x - 0.3) * (x - 0.3), 0.0, 1.0, 1e-12);
/// assert!((x - 0.3).abs() < 1e-9 && (fx - 1.0).abs() < 1e-15);
/// ```
pub fn maximize(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, x_tolerance: f64) -> (f64, f64) {
    // Brent (1973), "Algorithms for minimization without derivatives", ch. 5, on −f.
    const GOLDEN: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (mut lo, mut hi) = if a <= b { (a, b) } else { (b, a) };
    let mut x = lo + GOLDEN * (hi - lo);
    let (mut w, mut v) = (x, x);
    let mut fx = -f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let tol1 = x_tolerance + 1e-15 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - mid).abs() <= tol2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - lo < tol2 || hi - u < tol2 {
                    d = if x < mid { tol1 } else { -tol1 };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < mid { hi - x } else { lo - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else if d > 0.0 {
            x + tol1
        } else {
            x - tol1
        };
        let fu = -f(u);
        if fu <= fx {
            if u < x {
                hi = x;
            } else {
                lo = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

/// A stationary point of `f` in [lo, hi], where `f` gives (value, slope) and the slopes at
/// the ends (`at_lo`, `at_hi`: value and slope there) have opposite signs. Each step goes to
/// the extremum of the cubic that matches value and slope at both ends of the bracket
/// (J. Nocedal, S. J. Wright, "Numerical Optimization", 2nd ed., Springer 2006, eq. 3.59),
/// bisection where that is not strictly inside; the end with the slope of the same sign
/// moves there. Until the bracket or a step is narrower than `tolerance`, a slope is exactly
/// zero (the point is returned: a caller's `f` can stop the search so), or 100 evaluations.
///
/// ```
/// use ferrocam::numerics::stationary_bracketed;
/// let f = |x: f64| (x.cos(), -x.sin());
/// let x = stationary_bracketed(f, 2.0, 4.0, f(2.0), f(4.0), 1e-12);
/// assert!((x - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn stationary_bracketed(
    f: impl Fn(f64) -> (f64, f64),
    mut lo: f64,
    mut hi: f64,
    mut at_lo: (f64, f64),
    mut at_hi: (f64, f64),
    tolerance: f64,
) -> f64 {
    let lo_rising = at_lo.1 > 0.0;
    let mut x = lo;
    for _ in 0..100 {
        if hi - lo <= tolerance {
            break;
        }
        // The formula is for a minimum: a maximum is the minimum of −f.
        let m = if lo_rising { -1.0 } else { 1.0 };
        let ((g_a, d_a), (g_b, d_b)) = ((m * at_lo.0, m * at_lo.1), (m * at_hi.0, m * at_hi.1));
        let d1 = d_a + d_b - 3.0 * (g_a - g_b) / (lo - hi);
        // d_a d_b < 0, so the root is real; hi > lo.
        let d2 = crate::math::sqrt(d1 * d1 - d_a * d_b);
        let cubic = hi - (hi - lo) * (d_b + d2 - d1) / (d_b - d_a + 2.0 * d2);
        let next = if cubic > lo && cubic < hi {
            cubic
        } else {
            0.5 * (lo + hi)
        };
        let step = (next - x).abs();
        x = next;
        let at = f(x);
        if at.1 == 0.0 || step <= tolerance {
            return x;
        }
        if (at.1 > 0.0) == lo_rising {
            (lo, at_lo) = (x, at);
        } else {
            (hi, at_hi) = (x, at);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_interior_and_edge_maxima() {
        let (x, fx) = maximize(crate::math::sin, 0.0, 3.0, 1e-12);
        assert!((x - core::f64::consts::FRAC_PI_2).abs() < 1e-8 && (fx - 1.0).abs() < 1e-15);
        // Increasing function: the maximum is at the upper end.
        let (x, _) = maximize(|x| x, 0.0, 1.0, 1e-12);
        assert!(x > 1.0 - 1e-10);
    }

    /// A quartic whose minimum sits far from the bracket's middle: cubic steps reach it to
    /// 1e-12 in a handful of evaluations, and stay inside the bracket.
    #[test]
    fn stationary_point_by_cubic_steps() {
        let calls = core::cell::Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            let y = x - 0.1;
            (y.powi(4) + y * y, 4.0 * y.powi(3) + 2.0 * y)
        };
        let x = stationary_bracketed(f, -1.0, 3.0, f(-1.0), f(3.0), 1e-12);
        assert!((x - 0.1).abs() < 1e-12, "{x}");
        assert!(calls.get() <= 2 + 7, "{}", calls.get());
        // The same for the maximum of −f.
        calls.set(0);
        let g = |x: f64| {
            let (v, d) = f(x);
            (-v, -d)
        };
        let x = stationary_bracketed(g, -1.0, 3.0, g(-1.0), g(3.0), 1e-12);
        assert!((x - 0.1).abs() < 1e-12 && calls.get() <= 2 + 7, "{x}");
    }
}

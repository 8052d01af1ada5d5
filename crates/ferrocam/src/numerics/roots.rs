//! Bracketed root finders of one variable: Newton's method kept inside a bracket, and
//! regula falsi with the Illinois modification when no derivative is at hand. Both keep a
//! sign change at all times, so they cannot leave the bracket, and both bound their work.

/// Root of `f` in [lo, hi], where `f` gives (value, slope) and f(lo) = `f_lo`, f(hi) = `f_hi`
/// have opposite signs: Newton's method kept inside the bracket, bisection when a step would
/// leave it; to machine precision, at most 100 evaluations (about 5 in practice).
///
/// Near a simple root Newton's steps shrink quadratically, δₙ₊₁ ≈ K δₙ², so after a step δ
/// that followed one of δ' the error left is about K δ² ≈ δ³/δ'². Once that is below a
/// quarter ulp of x (and δ below √ε |x|) the step is taken without a further evaluation:
/// it only confirmed the digits already there.
///
/// ```
/// use ferrocam::numerics::newton_bracketed;
/// let f = |x: f64| (x * x - 2.0, 2.0 * x);
/// let r = newton_bracketed(f, 0.0, 2.0, -2.0, 2.0);
/// assert!((r - 2f64.sqrt()).abs() < 1e-15);
/// ```
pub fn newton_bracketed(
    f: impl Fn(f64) -> (f64, f64),
    lo: f64,
    hi: f64,
    f_lo: f64,
    f_hi: f64,
) -> f64 {
    newton_from(f, (lo, hi), (f_lo, f_hi), f64::NAN, 0.0)
}

/// [`newton_bracketed`] from the first guess `start` (the secant point of the bracket if
/// `start` is not inside it), stopping once a step moves less than `tolerance` (or to
/// machine precision; the quadratic estimate of [`newton_bracketed`] only with `tolerance`
/// 0): for a good guess, such as an interpolant's root, usually three or four evaluations. Returns the point after the last step, within `tolerance` of the
/// last point evaluated.
///
/// ```
/// use ferrocam::numerics::newton_from;
/// let f = |x: f64| (x * x - 2.0, 2.0 * x);
/// let r = newton_from(f, (0.0, 2.0), (-2.0, 2.0), 1.4, 1e-12);
/// assert!((r - 2f64.sqrt()).abs() < 1e-12);
/// ```
pub fn newton_from(
    f: impl Fn(f64) -> (f64, f64),
    (mut lo, mut hi): (f64, f64),
    (f_lo, f_hi): (f64, f64),
    start: f64,
    tolerance: f64,
) -> f64 {
    let rising = f_hi > f_lo;
    let mut x = if start > lo && start < hi {
        start
    } else {
        (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
    };
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    // The last Newton step's size; 0 before the first and after a bisection (then the
    // quadratic estimate below does not apply).
    let mut moved = 0.0_f64;
    for _ in 0..100 {
        let (fx, slope) = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == rising {
            hi = x;
        } else {
            lo = x;
        }
        let step = fx / slope;
        let next = x - step;
        let (size, scale) = (step.abs(), x.abs());
        // The quadratic estimate only without a tolerance: with one, `f`'s slope may be
        // an approximation (an interpolant's), whose steps do not shrink quadratically.
        if size <= tolerance.max(2.0 * f64::EPSILON * scale + f64::MIN_POSITIVE)
            || (tolerance == 0.0
                && size <= 1.5e-8 * scale
                && size * size * size <= 0.25 * f64::EPSILON * scale * moved * moved)
        {
            return next.clamp(lo, hi);
        }
        if hi - lo <= 2.0 * f64::EPSILON * hi.abs().max(lo.abs()) + f64::MIN_POSITIVE {
            return x;
        }
        (x, moved) = if next > lo && next < hi {
            (next, size)
        } else {
            (0.5 * (lo + hi), 0.0)
        };
    }
    x
}

/// Root of `g` between `lo` and `hi` (either order; g(lo), g(hi) of opposite signs) by regula falsi with
/// the Illinois modification (the retained end's value is halved when the same end is kept
/// twice, which restores superlinear convergence): until the bracket is narrower than
/// `tolerance`, a step moves less than `tolerance`/10, or 200 evaluations.
///
/// ```
/// use ferrocam::numerics::illinois;
/// let r = illinois(|x| x.cos() - x, 0.0, 1.0, 1e-13);
/// assert!((r - 0.739_085_133_215_160_6).abs() < 1e-12);
/// ```
pub fn illinois(g: impl Fn(f64) -> f64, lo: f64, hi: f64, tolerance: f64) -> f64 {
    let (g_lo, g_hi) = (g(lo), g(hi));
    illinois_from(g, lo, hi, g_lo, g_hi, tolerance)
}

/// [`illinois`] with g(lo) = `g_lo` and g(hi) = `g_hi` already known (of opposite signs).
///
/// ```
/// use ferrocam::numerics::illinois_from;
/// let r = illinois_from(|x| x * x - 2.0, 0.0, 2.0, -2.0, 2.0, 1e-14);
/// assert!((r - 2f64.sqrt()).abs() < 1e-13);
/// ```
pub fn illinois_from(
    g: impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    mut g_lo: f64,
    mut g_hi: f64,
    tolerance: f64,
) -> f64 {
    let step_tolerance = 0.1 * tolerance;
    let mut side = 0i8;
    for _ in 0..200 {
        if (hi - lo).abs() <= tolerance || g_lo == g_hi {
            break;
        }
        // The secant point, kept in the bracket: with one end's value near zero it may
        // round an ulp past that end.
        let x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        let (a, b) = (lo.min(hi), lo.max(hi));
        let x = if x < a {
            a
        } else if x > b {
            b
        } else {
            x
        };
        let gx = g(x);
        if gx == 0.0 {
            return x;
        }
        if (gx > 0.0) == (g_lo > 0.0) {
            if (x - lo).abs() <= step_tolerance {
                return x;
            }
            lo = x;
            g_lo = gx;
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            if (hi - x).abs() <= step_tolerance {
                return x;
            }
            hi = x;
            g_hi = gx;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    /// A secant step that rounds an ulp outside the bracket (one end's value 2e-13 against
    /// 5000 at the other: measured on a phase-plane meeting) is kept inside it.
    #[test]
    fn illinois_stays_in_its_bracket() {
        let (lo, hi) = (0.492_365_963_917_330_95, 1.0);
        let (g_lo, g_hi) = (-2.273_736_754_432_320_6e-13, 4_999.999_999_999_998);
        assert!((lo * g_hi - hi * g_lo) / (g_hi - g_lo) < lo);
        let g = |x: f64| g_lo + (g_hi - g_lo) * (x - lo) / (hi - lo);
        for (a, b, ga, gb) in [(lo, hi, g_lo, g_hi), (hi, lo, g_hi, g_lo)] {
            let r = super::illinois_from(g, a, b, ga, gb, 1e-13);
            assert!((lo..=hi).contains(&r) && r - lo < 1e-13, "{r}");
        }
    }

    use super::*;
    use core::cell::Cell;

    /// A function that plain regula falsi converges on only linearly (one end sticks):
    /// Illinois needs few evaluations; Newton with a bad slope falls back to bisection.
    #[test]
    fn converge_fast_and_stay_in_the_bracket() {
        let calls = Cell::new(0);
        let g = |x: f64| {
            calls.set(calls.get() + 1);
            x.powi(10) - 0.5
        };
        let r = illinois(g, 0.0, 1.5, 1e-13);
        assert!((r - 0.5f64.powf(0.1)).abs() < 1e-12, "{r}");
        assert!(calls.get() < 40, "{}", calls.get());
        // Newton with a slope of the wrong sign: every step leaves the bracket, bisection
        // still converges inside it.
        let r = newton_bracketed(|x| (x - 0.3, -1.0), 0.0, 1.0, -0.3, 0.7);
        assert!((r - 0.3).abs() < 1e-15, "{r}");
        // Quadratic convergence is confirmed by the step sizes, not by one more evaluation:
        // √2 to the last ulp in 5 evaluations from this bracket (6 with the confirmation).
        let calls = Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            (x * x - 2.0, 2.0 * x)
        };
        let r = newton_bracketed(f, 0.0, 2.0, -2.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() <= f64::EPSILON, "{r}");
        assert_eq!(calls.get(), 5);
        // A root at an end.
        assert!(newton_bracketed(|x| (x, 1.0), 0.0, 1.0, 0.0, 1.0).abs() < 1e-15);
        // From a good guess Newton stops after few evaluations once its step is below
        // the tolerance; from a guess outside the bracket it starts at the secant point.
        let calls = Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            (x.exp() - 2.0, x.exp())
        };
        let r = newton_from(f, (0.0, 1.0), (-1.0, 0.718), 0.69, 1e-13);
        assert!(
            (r - 2f64.ln()).abs() < 1e-13 && calls.get() <= 4,
            "{r} {}",
            calls.get()
        );
        let r = newton_from(f, (0.0, 1.0), (-1.0, 0.718), 7.0, 1e-13);
        assert!((r - 2f64.ln()).abs() < 1e-13, "{r}");
    }
}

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
}

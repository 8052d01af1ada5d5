use crate::math::cos;
use core::f64::consts::PI;

/// Value and the first `N − 1` derivatives of the Chebyshev series Σ c_k T_k(x) at `x`,
/// by Clenshaw's recurrence differentiated term by term (one pass, no derivative
/// coefficients needed).
///
/// With b_k = c_k + 2x b_{k+1} − b_{k+2} (k = n..1) the series is c_0 + x b_1 − b_2; the
/// d-th derivative of the recurrence is b⁽ᵈ⁾_k = 2x b⁽ᵈ⁾_{k+1} + 2d b⁽ᵈ⁻¹⁾_{k+1} − b⁽ᵈ⁾_{k+2}
/// and f⁽ᵈ⁾ = x b⁽ᵈ⁾_1 + d b⁽ᵈ⁻¹⁾_1 − b⁽ᵈ⁾_2.
///
/// ```
/// // T_3(x) = 4x³ − 3x: value, slope, curvature at x = 0.5
/// let [f, d1, d2] = ferrocam::numerics::clenshaw::<3>(&[0.0, 0.0, 0.0, 1.0], 0.5);
/// assert!((f - (-1.0)).abs() < 1e-15 && (d1 - 0.0).abs() < 1e-15 && (d2 - 12.0).abs() < 1e-14);
/// ```
#[must_use]
#[inline]
pub fn clenshaw<const N: usize>(c: &[f64], x: f64) -> [f64; N] {
    let mut b1 = [0.0; N];
    let mut b2 = [0.0; N];
    let two_x = 2.0 * x;
    for k in (1..c.len()).rev() {
        let mut b0 = [0.0; N];
        b0[0] = c[k] + two_x * b1[0] - b2[0];
        for d in 1..N {
            b0[d] = two_x * b1[d] + 2.0 * d as f64 * b1[d - 1] - b2[d];
        }
        b2 = b1;
        b1 = b0;
    }
    let mut f = [0.0; N];
    if N == 0 {
        return f;
    }
    f[0] = c.first().copied().unwrap_or(0.0) + x * b1[0] - b2[0];
    for d in 1..N {
        f[d] = x * b1[d] + d as f64 * b1[d - 1] - b2[d];
    }
    f
}

/// The N + 1 Chebyshev–Lobatto points −cos(πj/N), j = 0..N, ascending from −1 to 1, into
/// `out[..=n]` (`n` ≥ 1, `out` at least n + 1 long), by the recurrence
/// c_{j+1} = 2 cos(π/N) c_j − c_{j−1}: one cosine in all. Rounding drifts by ~j ulp, which
/// is fine for sample grids; the ends are exact.
///
/// ```
/// let mut x = [0.0; 5];
/// ferrocam::numerics::lobatto_points(4, &mut x);
/// let h = core::f64::consts::FRAC_1_SQRT_2;
/// for (a, b) in x.iter().zip([-1.0, -h, 0.0, h, 1.0]) {
///     assert!((a - b).abs() < 1e-15);
/// }
/// ```
pub fn lobatto_points(n: usize, out: &mut [f64]) {
    let step = cos(PI / n as f64);
    let (mut previous, mut c) = (step, 1.0);
    for x in out.iter_mut().take(n + 1) {
        *x = -c;
        (previous, c) = (c, 2.0 * step * c - previous);
    }
    if let Some(first) = out.first_mut() {
        *first = -1.0;
    }
    if let Some(last) = out.get_mut(n) {
        *last = 1.0;
    }
}

/// Points evaluated together by [`clenshaw_lanes`].
pub const LANES: usize = 8;

/// [`clenshaw`] at [`LANES`] points at once: `out[d][l]` is the d-th derivative at
/// `x[l]`.
///
/// One series at one point is a chain of dependent multiply-adds, so the processor waits
/// on each step; the recurrences of several points are independent and run side by side
/// (and vectorise), which makes a batch of 8 cost little more than one point.
///
/// ```
/// use ferrocam::numerics::{clenshaw, clenshaw_lanes, LANES};
/// let c = [0.5, -0.25, 0.125, 1.0];
/// let x = [-1.0, -0.7, -0.3, 0.0, 0.2, 0.5, 0.9, 1.0];
/// let batch = clenshaw_lanes::<2>(&c, &x);
/// for l in 0..LANES {
///     let [f, d] = clenshaw::<2>(&c, x[l]);
///     assert_eq!((batch[0][l], batch[1][l]), (f, d));
/// }
/// ```
#[must_use]
#[inline]
pub fn clenshaw_lanes<const N: usize>(c: &[f64], x: &[f64; LANES]) -> [[f64; LANES]; N] {
    let mut b1 = [[0.0; LANES]; N];
    let mut b2 = [[0.0; LANES]; N];
    let mut two_x = [0.0; LANES];
    for (t, &xl) in two_x.iter_mut().zip(x) {
        *t = 2.0 * xl;
    }
    for k in (1..c.len()).rev() {
        let mut b0 = [[0.0; LANES]; N];
        for l in 0..LANES {
            b0[0][l] = c[k] + two_x[l] * b1[0][l] - b2[0][l];
        }
        for d in 1..N {
            let twice_d = 2.0 * d as f64;
            for l in 0..LANES {
                b0[d][l] = two_x[l] * b1[d][l] + twice_d * b1[d - 1][l] - b2[d][l];
            }
        }
        b2 = b1;
        b1 = b0;
    }
    let mut f = [[0.0; LANES]; N];
    if N == 0 {
        return f;
    }
    let c0 = c.first().copied().unwrap_or(0.0);
    for l in 0..LANES {
        f[0][l] = c0 + x[l] * b1[0][l] - b2[0][l];
    }
    for d in 1..N {
        for l in 0..LANES {
            f[d][l] = x[l] * b1[d][l] + d as f64 * b1[d - 1][l] - b2[d][l];
        }
    }
    f
}

/// Largest number of coefficients a [`ChebyshevFit`] holds (degree 256).
pub const MAX_FIT_LEN: usize = 257;

/// A doubling of the degree (from 32 on) that leaves more than this fraction of the error
/// estimate has met the function's floor, and the fit stops at the lower degree. Even
/// the slowest algebraic convergence a C¹ function allows, coefficients ~ k⁻³, divides
/// the estimate by 4 per doubling; below degree 32 the asymptotic decay of a smooth but
/// unresolved function may not have set in, so the rule waits for that.
const PLATEAU: f64 = 0.5;

/// A function on [−1, 1] replaced by its Chebyshev interpolant at Chebyshev–Lobatto
/// points, with the degree doubled (16, 32, … 256) until the trailing coefficients fall
/// below a relative tolerance, or stop falling, then trailing negligible coefficients
/// chopped off.
///
/// For an analytic function the coefficients fall geometrically, so the interpolant is
/// exact to rounding at a modest degree; for a function with limited smoothness they fall
/// algebraically and [`ChebyshevFit::error_estimate`] says how far off the fit may be. A
/// spline table has a floor: once the degree resolves its knots, the coefficients are its
/// pieces' joins and a doubling no longer halves the estimate; the shorter
/// fit is then kept, as accurate as the longer one and cheaper to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChebyshevFit {
    coefficients: [f64; MAX_FIT_LEN],
    len: usize,
    error_estimate: f64,
}

impl ChebyshevFit {
    /// Fits `K` functions sampled together (`sample(y)` returns all `K` values at
    /// y ∈ [−1, 1]), each to a relative tolerance `tolerance` of its largest coefficient.
    ///
    /// Sampling them together lets one expensive model evaluation serve several series
    /// (inertia, its slope and the load torque).
    pub fn fit_many<const K: usize>(
        mut sample: impl FnMut(f64) -> [f64; K],
        tolerance: f64,
    ) -> [Self; K] {
        let empty = Self {
            coefficients: [0.0; MAX_FIT_LEN],
            len: 1,
            error_estimate: 0.0,
        };
        let mut fits = [empty; K];
        let mut done = [false; K];
        let mut previous: [Option<Self>; K] = [None; K];
        let mut values = [[0.0; K]; MAX_FIT_LEN];
        let mut points = [0.0; MAX_FIT_LEN];
        let mut intervals = 16;
        loop {
            // Lobatto points y_j = cos(πj/N), j = 0..N.
            for (j, (y, v)) in points
                .iter_mut()
                .zip(values.iter_mut())
                .take(intervals + 1)
                .enumerate()
            {
                *y = cos(PI * j as f64 / intervals as f64);
                *v = sample(*y);
            }
            let last_round = 2 * intervals + 1 > MAX_FIT_LEN;
            for (i, fit) in fits.iter_mut().enumerate() {
                if done[i] {
                    continue;
                }
                let mut column = [0.0; MAX_FIT_LEN];
                for (dst, v) in column.iter_mut().zip(&values[..=intervals]) {
                    *dst = v[i];
                }
                let next = Self::from_lobatto_values(
                    &points[..=intervals],
                    &column[..=intervals],
                    tolerance,
                );
                if let Some(shorter) = previous[i]
                    .filter(|p| intervals >= 64 && next.error_estimate > PLATEAU * p.error_estimate)
                {
                    *fit = shorter;
                    done[i] = true;
                    continue;
                }
                *fit = next;
                previous[i] = Some(next);
                done[i] = fit.error_estimate <= tolerance * fit.scale() || last_round;
            }
            if done.iter().all(|&d| d) {
                return fits;
            }
            intervals *= 2;
        }
    }

    /// Interpolant of `values` at the Chebyshev–Lobatto `points` cos(πj/N), j = 0..N (at
    /// least 2, at most [`MAX_FIT_LEN`]).
    fn from_lobatto_values(points: &[f64], values: &[f64], tolerance: f64) -> Self {
        let n = values.len() - 1;
        let mut c = [0.0; MAX_FIT_LEN];
        if values.iter().all(|&v| v == 0.0) {
            return Self {
                coefficients: c,
                len: 1,
                error_estimate: 0.0,
            };
        }
        // cos(πm/N) for m = 0..2N−1, indexed by (j·k) mod 2N: the points themselves for
        // m ≤ N, and cos(π(m − N)/N) negated above.
        let mut table = [0.0; 2 * (MAX_FIT_LEN - 1)];
        for m in 0..n {
            table[m] = points[m];
            table[m + n] = -points[m];
        }
        for (k, ck) in c.iter_mut().take(n + 1).enumerate() {
            let mut sum = 0.5 * (values[0] + values[n] * table[(n * k) % (2 * n)]);
            for (j, &v) in values.iter().enumerate().take(n).skip(1) {
                sum += v * table[(j * k) % (2 * n)];
            }
            *ck = 2.0 * sum / n as f64;
        }
        c[0] *= 0.5;
        c[n] *= 0.5;
        let scale = c[..=n].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // The last quarter of the coefficients bounds what the interpolant leaves out.
        let error_estimate: f64 = c[(3 * n) / 4..=n].iter().map(|v| v.abs()).sum();
        // Chop trailing coefficients that are negligible: cheaper evaluation, same accuracy.
        let mut len = n + 1;
        while len > 1 && c[len - 1].abs() <= 0.01 * tolerance * scale {
            len -= 1;
        }
        Self {
            coefficients: c,
            len,
            error_estimate,
        }
    }

    /// The coefficients c_0..c_d of Σ c_k T_k.
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients[..self.len]
    }

    /// Largest coefficient magnitude (the scale the tolerance is relative to).
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.coefficients()
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    /// Estimated largest error of the fit on [−1, 1] (sum of the last quarter of the
    /// coefficients of the accepted interpolant).
    #[must_use]
    pub fn error_estimate(&self) -> f64 {
        self.error_estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{exp, sin};

    #[test]
    fn clenshaw_derivatives_match_the_power_form() {
        // T_5 = 16x⁵ − 20x³ + 5x and its first three derivatives.
        let x: f64 = -0.37;
        let got = clenshaw::<4>(&[0.0, 0.0, 0.0, 0.0, 0.0, 1.0], x);
        let want = [
            16.0 * x.powi(5) - 20.0 * x.powi(3) + 5.0 * x,
            80.0 * x.powi(4) - 60.0 * x * x + 5.0,
            320.0 * x.powi(3) - 120.0 * x,
            960.0 * x * x - 120.0,
        ];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{g} vs {w}");
        }
    }

    #[test]
    fn fit_reaches_rounding_for_analytic_functions() {
        let [f, g] = ChebyshevFit::fit_many(|y| [exp(y) * sin(3.0 * y), 1.0 / (2.0 + y)], 1e-14);
        for i in 0..=100 {
            let y = -1.0 + i as f64 / 50.0;
            let [fy] = clenshaw::<1>(f.coefficients(), y);
            let [gy] = clenshaw::<1>(g.coefficients(), y);
            // Rounding in the O(N²) transform stays near 1e-15 of the scale.
            assert!((fy - exp(y) * sin(3.0 * y)).abs() < 1e-13);
            assert!((gy - 1.0 / (2.0 + y)).abs() < 1e-13);
        }
        assert!(f.error_estimate() < 1e-14 * f.scale());
        assert!(f.coefficients().len() < 40);
    }

    #[test]
    fn fit_reports_the_error_of_a_rough_function() {
        let [f] = ChebyshevFit::fit_many(|y| [y.abs() * y], 1e-14);
        assert!(f.coefficients().len() > 200);
        assert!(f.error_estimate() > 1e-10);
    }
}

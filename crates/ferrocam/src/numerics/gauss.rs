use crate::error::InvalidValue;
use crate::math::cos;
use core::f64::consts::PI;

/// Largest number of points a [`GaussLegendre`] rule holds.
pub const MAX_GAUSS_POINTS: usize = 128;

/// A K-point Gauss–Legendre rule on [−1, 1]: exact for polynomials up to degree 2K − 1,
/// geometrically convergent for analytic integrands.
///
/// Nodes are the roots of the Legendre polynomial P_K found by Newton's method from the
/// asymptotic guess cos(π(i − ¼)/(K + ½)); weights 2 / ((1 − x²) P_K'(x)²).
///
/// ```
/// let rule = ferrocam::numerics::GaussLegendre::new(3).unwrap();
/// // Exact for x⁴ (degree ≤ 5): ∫₀² x⁴ dx = 32/5.
/// assert!((rule.integrate(0.0, 2.0, |x| x * x * x * x) - 6.4).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussLegendre {
    nodes: [f64; MAX_GAUSS_POINTS],
    weights: [f64; MAX_GAUSS_POINTS],
    len: usize,
}

impl GaussLegendre {
    /// The `points`-point rule, 1 ≤ `points` ≤ [`MAX_GAUSS_POINTS`].
    ///
    /// # Errors
    /// [`InvalidValue`] if `points` is out of range.
    pub fn new(points: usize) -> Result<Self, InvalidValue> {
        if points == 0 || points > MAX_GAUSS_POINTS {
            return Err(InvalidValue::new(
                "Gauss-Legendre points",
                "between 1 and 128",
                points as f64,
            ));
        }
        let mut rule = Self {
            nodes: [0.0; MAX_GAUSS_POINTS],
            weights: [0.0; MAX_GAUSS_POINTS],
            len: points,
        };
        let k = points as f64;
        // Recurrence factors (2j − 1)/j and (j − 1)/j, so that Newton's steps multiply only.
        let mut factors = [(0.0, 0.0); MAX_GAUSS_POINTS + 1];
        for (j, f) in factors.iter_mut().enumerate().skip(2) {
            let jf = j as f64;
            *f = ((2.0 * jf - 1.0) / jf, (jf - 1.0) / jf);
        }
        let factors = &factors[..=points];
        // Roots in the upper half, mirrored into the lower half.
        for i in 0..points.div_ceil(2) {
            let mut x = cos(PI * (i as f64 + 0.75) / (k + 0.5));
            // Newton converges quadratically from the asymptotic guess: once a step is below
            // 1e-14 the remaining error is ~1e-28, i.e. x is exact to rounding.
            for _ in 0..100 {
                let (p, dp) = legendre(factors, x);
                let step = p / dp;
                x -= step;
                if step.abs() <= 1e-14 {
                    break;
                }
            }
            let (_, slope) = legendre(factors, x);
            let w = 2.0 / ((1.0 - x * x) * slope * slope);
            rule.nodes[i] = x;
            rule.weights[i] = w;
            rule.nodes[points - 1 - i] = -x;
            rule.weights[points - 1 - i] = w;
        }
        if points % 2 == 1 {
            rule.nodes[points / 2] = 0.0;
        }
        Ok(rule)
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a rule has at least one point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The nodes in [−1, 1], from +1 down to −1.
    #[must_use]
    pub fn nodes(&self) -> &[f64] {
        &self.nodes[..self.len]
    }

    /// The weights, in the order of [`GaussLegendre::nodes`]; they sum to 2.
    #[must_use]
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.len]
    }

    /// ∫_a^b f(t) dt with this rule mapped onto [a, b].
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let sum: f64 = self
            .nodes()
            .iter()
            .zip(self.weights())
            .map(|(&x, &w)| w * f(mid + half * x))
            .sum();
        sum * half
    }
}

/// P_K(x) and P_K'(x) by the three-term recurrence P_j = a_j x P_{j−1} − b_j P_{j−2}, with
/// (a_j, b_j) = `factors[j]` and K = `factors.len()` − 1 ≥ 1.
fn legendre(factors: &[(f64, f64)], x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for &(a, b) in &factors[2..] {
        let p2 = a * x * p1 - b * p0;
        p0 = p1;
        p1 = p2;
    }
    let k = (factors.len() - 1) as f64;
    (p1, k * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials_and_weights_sum_to_two() {
        for k in [1, 2, 5, 16, 64, 128] {
            let rule = GaussLegendre::new(k).unwrap();
            let total: f64 = rule.weights().iter().sum();
            assert!((total - 2.0).abs() < 1e-13, "k = {k}: {total}");
            // ∫_{−1}^{1} x^(2k−2) dx = 2/(2k−1): the highest even power the rule is exact for.
            let p = 2 * k - 2;
            let got = rule.integrate(-1.0, 1.0, |x| x.powi(p as i32));
            assert!((got - 2.0 / (p as f64 + 1.0)).abs() < 1e-13, "k = {k}");
        }
        assert!(GaussLegendre::new(0).is_err() && GaussLegendre::new(129).is_err());
    }

    #[test]
    fn converges_for_an_analytic_integrand() {
        // ∫₀^π sin = 2.
        let rule = GaussLegendre::new(12).unwrap();
        let got = rule.integrate(0.0, PI, crate::math::sin);
        assert!((got - 2.0).abs() < 1e-14);
    }
}

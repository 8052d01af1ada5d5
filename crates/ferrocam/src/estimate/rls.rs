//! Recursive least-squares fit of J_l as a polynomial in the scaled position φ
//! (Vanbecelaere et al. 2022, §4.4, eq. 24–26).

use crate::error::{InvalidValue, check_positive};
use crate::load::{MAX_POLYNOMIAL_DEGREE, PolynomialLoad};
use crate::numerics::clenshaw;

/// Highest degree the fit holds (fixed-size state).
pub const MAX_FIT_DEGREE: usize = MAX_POLYNOMIAL_DEGREE;
const CAP: usize = MAX_FIT_DEGREE + 1;

/// Default polynomial degree (the trade-off of Vanbecelaere et al. 2022, eq. 24).
pub const DEFAULT_FIT_DEGREE: usize = 5;

/// Default initial covariance P₀ = δ·I: the previous cycle's parameters enter each new fit
/// with the weight of 1/δ = 10⁻⁴ samples, i.e. they only seed it. The regressors are
/// dimensionless, so δ is too.
pub const DEFAULT_INITIAL_VARIANCE: f64 = 1e4;

/// Settings of the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitConfig {
    /// Polynomial degree, 1 to [`MAX_FIT_DEGREE`].
    pub degree: usize,
    /// Forgetting factor λ ∈ (0, 1] (eq. 26: λ = 1 − 1/N_BA).
    pub forgetting_factor: f64,
    /// δ of P₀ = δ·I, > 0.
    pub initial_variance: f64,
}

impl FitConfig {
    /// Degree `degree` with λ = 1 − 1/N (eq. 26) for a fit that should remember about
    /// `movement_samples` = N_BA samples (the slowed estimation movement: 10·t_BA/t_s), and
    /// the default δ.
    #[must_use]
    pub fn for_movement(degree: usize, movement_samples: f64) -> Self {
        Self {
            degree,
            forgetting_factor: 1.0 - 1.0 / movement_samples,
            initial_variance: DEFAULT_INITIAL_VARIANCE,
        }
    }

    /// Checks the degree, 0 < λ ≤ 1 and δ > 0.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the field.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        if !(1..=MAX_FIT_DEGREE).contains(&self.degree) {
            return Err(InvalidValue::new(
                "fit degree",
                "between 1 and 15",
                self.degree as f64,
            ));
        }
        let l = self.forgetting_factor;
        if !(l > 0.0 && l <= 1.0) {
            return Err(InvalidValue::new("forgetting_factor", "in (0, 1]", l));
        }
        check_positive("initial_variance", "> 0", self.initial_variance)?;
        Ok(())
    }
}

/// Recursive least squares for J_l(φ) = Σ a_i φ^i with exponential forgetting.
///
/// Per sample, with regressor vector r (the basis at φ), gain g = P r / (λ + rᵀP r):
/// parameters += g (y − rᵀ·parameters), P ← (P − g rᵀP)/λ. Fixed-size state, no allocation,
/// O(d²) work.
///
/// Keeping the covariance P well-conditioned:
/// - the regressors are the **Chebyshev polynomials** T_0..T_d(φ), not the powers of
///   eq. (25): on [−1, 1] they are nearly orthogonal, so the information matrix has a small
///   condition number (the power basis of degree 7 is already ill-conditioned); the
///   coefficients are converted to powers only on output;
/// - P is updated in the symmetric form P_ij − g_i g_j α (one triangle, mirrored), so it
///   stays exactly symmetric;
/// - the trace of P is capped at its initial value (d + 1)·δ: while the regressor does not
///   excite some direction (the axis at rest, samples skipped) forgetting would inflate P
///   there without bound ("wind-up"); the cap rescales P instead;
/// - an update that would make a diagonal element of P non-positive (loss of definiteness
///   by rounding) is refused and P is restarted at P₀ — a safety net this fit has not
///   needed in any test.
///
/// NaN samples are skipped. [`restart`](Self::restart) — at the falling edge of x_est —
/// forgets all samples but keeps the parameters as the initial guess for the next cycle.
#[derive(Debug, Clone)]
pub struct PolynomialFit {
    config: FitConfig,
    /// Chebyshev coefficients c_0..c_d.
    params: [f64; CAP],
    covariance: [[f64; CAP]; CAP],
    samples: usize,
}

impl PolynomialFit {
    /// A fit with all parameters zero (no initial guess needed, as in Vanbecelaere et al. 2022).
    ///
    /// # Errors
    /// [`InvalidValue`] if `config` is invalid.
    pub fn new(config: FitConfig) -> Result<Self, InvalidValue> {
        config.validate()?;
        let mut fit = Self {
            config,
            params: [0.0; CAP],
            covariance: [[0.0; CAP]; CAP],
            samples: 0,
        };
        fit.restart();
        Ok(fit)
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &FitConfig {
        &self.config
    }

    /// Forgets all samples (P ← δ·I); the parameters stay as the next fit's initial guess.
    pub fn restart(&mut self) {
        let n = self.config.degree + 1;
        for (i, row) in self.covariance.iter_mut().enumerate() {
            row.fill(0.0);
            if i < n {
                row[i] = self.config.initial_variance;
            }
        }
        self.samples = 0;
    }

    /// Samples used since the last restart.
    #[must_use]
    pub fn samples_used(&self) -> usize {
        self.samples
    }

    /// Adds the sample J_l(φ) = `value` at scaled position `phi`; returns whether it was used
    /// (false for a NaN or infinite sample).
    #[inline]
    pub fn update(&mut self, phi: f64, value: f64) -> bool {
        if !(phi.is_finite() && value.is_finite()) {
            return false;
        }
        let n = self.config.degree + 1;
        let lambda = self.config.forgetting_factor;
        let r = chebyshev_basis(phi, n);
        // g = P r, α = λ + rᵀ P r.
        let mut g = [0.0; CAP];
        let mut predicted = 0.0;
        for i in 0..n {
            g[i] = dot(&self.covariance[i][..n], &r[..n]);
            predicted += self.params[i] * r[i];
        }
        let alpha = lambda + dot(&r[..n], &g[..n]);
        if alpha.is_nan() || alpha <= 0.0 {
            self.restart();
            return false;
        }
        let error = value - predicted;
        let inv = 1.0 / alpha;
        // One division for the n(n+1)/2 entries (each would cost as much as the rest of its
        // update); the product differs from the quotient by at most one rounding.
        let inv_lambda = 1.0 / lambda;
        let mut trace = 0.0;
        for i in 0..n {
            for j in i..n {
                let p = (self.covariance[i][j] - g[i] * g[j] * inv) * inv_lambda;
                self.covariance[i][j] = p;
                self.covariance[j][i] = p;
            }
            if self.covariance[i][i].is_nan() || self.covariance[i][i] <= 0.0 {
                self.restart();
                return false;
            }
            trace += self.covariance[i][i];
        }
        for (p, gi) in self.params[..n].iter_mut().zip(&g[..n]) {
            *p += gi * inv * error;
        }
        let cap = n as f64 * self.config.initial_variance;
        if trace > cap {
            let s = cap / trace;
            for row in &mut self.covariance[..n] {
                for p in &mut row[..n] {
                    *p *= s;
                }
            }
        }
        self.samples += 1;
        true
    }

    /// The fitted J_l at scaled position `phi` [kg·m²].
    #[must_use]
    pub fn value(&self, phi: f64) -> f64 {
        let [value] = clenshaw::<1>(&self.params[..self.config.degree + 1], phi);
        value
    }

    /// The fit as power-series coefficients a_0..a_d of J_l(φ) = Σ a_i φ^i (eq. 24).
    #[must_use]
    pub fn power_coefficients(&self) -> ([f64; CAP], usize) {
        let n = self.config.degree + 1;
        // T_k as power series, by T_{k+1} = 2φ T_k − T_{k−1}.
        let mut out = [0.0; CAP];
        let mut prev = [0.0; CAP];
        let mut cur = [0.0; CAP];
        prev[0] = 1.0; // T_0
        cur[1] = 1.0; // T_1
        out[0] = self.params[0];
        if n > 1 {
            out[1] = self.params[1];
        }
        for k in 2..n {
            let mut next = [0.0; CAP];
            for i in 0..k {
                next[i + 1] += 2.0 * cur[i];
            }
            for i in 0..k {
                next[i] -= prev[i];
            }
            for i in 0..=k {
                out[i] += self.params[k] * next[i];
            }
            prev = cur;
            cur = next;
        }
        (out, n)
    }

    /// The fit as a [`PolynomialLoad`] over a stroke of `stroke` \[rad\] (φ = 2θ/Δθ − 1).
    ///
    /// # Errors
    /// [`InvalidValue`] if `stroke` is not > 0 or a coefficient is not finite.
    pub fn polynomial(&self, stroke: f64) -> Result<PolynomialLoad, InvalidValue> {
        let (c, n) = self.power_coefficients();
        PolynomialLoad::new(&c[..n], stroke)
    }

    /// Largest and smallest diagonal element of P (for conditioning checks).
    #[must_use]
    pub fn covariance_diagonal_range(&self) -> (f64, f64) {
        let n = self.config.degree + 1;
        (0..n).fold((f64::INFINITY, 0.0_f64), |(lo, hi), i| {
            let p = self.covariance[i][i];
            (lo.min(p), hi.max(p))
        })
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// T_0(φ)..T_{n−1}(φ).
#[inline]
fn chebyshev_basis(phi: f64, n: usize) -> [f64; CAP] {
    let mut t = [0.0; CAP];
    t[0] = 1.0;
    if n > 1 {
        t[1] = phi;
    }
    for k in 2..n {
        t[k] = 2.0 * phi * t[k - 1] - t[k - 2];
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::Load;

    fn config(degree: usize, lambda: f64) -> FitConfig {
        FitConfig {
            degree,
            forgetting_factor: lambda,
            initial_variance: DEFAULT_INITIAL_VARIANCE,
        }
    }

    /// A polynomial of the fit's degree is recovered exactly from noise-free samples, and
    /// the power-series output reproduces it.
    #[test]
    fn recovers_an_exact_polynomial() {
        let truth = [0.004, -0.001, 0.002, 0.0005, -0.0007, 0.0003];
        let eval = |phi: f64| truth.iter().rev().fold(0.0, |acc, &a| acc * phi + a);
        let mut fit = PolynomialFit::new(config(5, 1.0 - 1.0 / 2300.0)).unwrap();
        for i in 0..3000 {
            let phi = -(1.0 - 2.0 * i as f64 / 2999.0);
            assert!(fit.update(phi, eval(phi)));
        }
        let (c, n) = fit.power_coefficients();
        assert_eq!(n, 6);
        for (got, want) in c[..n].iter().zip(truth) {
            // The prior (weight 1e-4 samples) biases by ~1e-4/3000 of the initial error.
            assert!((got - want).abs() < 1e-9, "{:?}", &c[..n]);
        }
        let load = fit.polynomial(2.0).unwrap();
        // φ = θ − 1 over a stroke of 2 rad.
        assert!((load.inertia(0.5).0 - eval(-0.5)).abs() < 1e-9);
        assert!((fit.value(0.3) - eval(0.3)).abs() < 1e-9);
    }

    /// Against batch least squares (normal equations in the power basis, solved by
    /// Gaussian elimination) with the same exponential weights λ^(n−k): the two minimise the
    /// same cost, up to the tiny prior.
    #[test]
    #[allow(clippy::needless_range_loop)] // textbook Gauss–Jordan, indices read best
    fn equals_weighted_batch_least_squares() {
        let lambda = 0.995;
        let degree = 3;
        let samples: Vec<(f64, f64)> = (0..400)
            .map(|i| {
                let phi = ((i as f64) * 0.731).sin();
                (phi, (phi * 2.3).cos() * 1e-3 + 4e-3)
            })
            .collect();
        let mut fit = PolynomialFit::new(config(degree, lambda)).unwrap();
        for &(p, y) in &samples {
            fit.update(p, y);
        }
        let n = degree + 1;
        let mut a = vec![vec![0.0; n + 1]; n];
        let last = samples.len() - 1;
        for (k, &(p, y)) in samples.iter().enumerate() {
            let w = lambda.powi((last - k) as i32);
            for i in 0..n {
                for j in 0..n {
                    a[i][j] += w * p.powi(i as i32) * p.powi(j as i32);
                }
                a[i][n] += w * p.powi(i as i32) * y;
            }
        }
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
                .unwrap();
            a.swap(col, piv);
            for row in 0..n {
                if row != col {
                    let f = a[row][col] / a[col][col];
                    for k in col..=n {
                        a[row][k] -= f * a[col][k];
                    }
                }
            }
        }
        let (c, _) = fit.power_coefficients();
        for i in 0..n {
            let batch = a[i][n] / a[i][i];
            // Prior weight 1e-4 vs a weighted sample count ~200: bias < 1e-6 of the
            // (1e-3) coefficient scale; 1e-9 absolute is that bound with margin.
            assert!((c[i] - batch).abs() < 1e-9, "a{i}: {} vs {batch}", c[i]);
        }
    }

    #[test]
    fn skips_nan_restarts_and_keeps_the_guess() {
        let mut fit = PolynomialFit::new(config(2, 0.999)).unwrap();
        assert!(!fit.update(0.1, f64::NAN));
        assert!(!fit.update(f64::NAN, 1.0));
        for i in 0..100 {
            fit.update(i as f64 / 50.0 - 1.0, 0.005);
        }
        assert_eq!(fit.samples_used(), 100);
        fit.restart();
        assert_eq!(fit.samples_used(), 0);
        // The zero prior (information 1/δ = 1e-4 against ~100 samples) biases the fit by
        // ~1e-6 relative: 5e-9 kg·m² here.
        assert!((fit.value(0.2) - 0.005).abs() < 2e-8, "{}", fit.value(0.2));
        let (lo, hi) = fit.covariance_diagonal_range();
        assert_eq!(
            (lo, hi),
            (DEFAULT_INITIAL_VARIANCE, DEFAULT_INITIAL_VARIANCE)
        );
    }

    /// A long run that alternates exciting stretches with long rests at one position (the
    /// wind-up case): P stays bounded by the trace cap and positive, the fit stays exact.
    #[test]
    fn covariance_stays_bounded_and_positive() {
        let mut fit = PolynomialFit::new(config(7, 1.0 - 1.0 / 500.0)).unwrap();
        let truth = |phi: f64| 0.003 + 0.001 * phi * phi * phi - 0.0005 * phi;
        for cycle in 0..10 {
            for i in 0..500 {
                let phi = (i as f64 / 499.0) * 2.0 - 1.0;
                fit.update(phi, truth(phi));
            }
            for _ in 0..20_000 {
                fit.update(1.0, truth(1.0));
            }
            let (lo, hi) = fit.covariance_diagonal_range();
            assert!(
                lo > 0.0 && hi <= 8.0 * DEFAULT_INITIAL_VARIANCE,
                "cycle {cycle}"
            );
        }
        for phi in [-1.0, -0.3, 0.4, 1.0] {
            assert!((fit.value(phi) - truth(phi)).abs() < 1e-9);
        }
    }

    #[test]
    fn rejects_bad_settings() {
        assert_eq!(
            PolynomialFit::new(config(0, 0.99)).unwrap_err().name,
            "fit degree"
        );
        assert_eq!(
            PolynomialFit::new(config(16, 0.99)).unwrap_err().name,
            "fit degree"
        );
        let e = PolynomialFit::new(config(5, 1.2)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "forgetting_factor must be in (0, 1], got 1.2"
        );
        assert!(PolynomialFit::new(FitConfig::for_movement(5, 2300.0)).is_ok());
    }
}

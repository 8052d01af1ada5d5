//! Residual analysis of a model on a validation data set (§4.5 of Bäckström (2014),
//! reference in [`crate::identify`]: Tables 4.1/4.3, Figs. 4.4–4.8).
//!
//! The residuals are the one-step prediction errors ε_t = y_t − φ_{t−1}ᵀθ (t = n … N−1,
//! M of them), mean removed. For lags τ = 0 … [`LAGS`]:
//! - autocorrelation r_ε(τ) = Σ ε_t ε_{t+τ} / Σ ε_t²; white residuals stay within
//!   ±z/√M (z = 1.96 for 95 %, 2.58 for 99 %);
//! - cross-correlation r_εu(τ) = Σ ε_t u_{t−τ} / √(Σ ε_t² Σ u_t²) with the input τ samples
//!   earlier. If ε is independent of u, r_εu(τ) has variance (1/M) Σ_k r_ε(k) r_u(k) (Ljung
//!   1999, ch. 16), which is 1/M when either signal is white; the cross bound uses it, so a
//!   held PRBS (coloured input) with coloured residuals is not rejected for their colour.
//!
//! The cross-correlation test joins the lags: with the covariance
//! P_ij = Σ_k r_ε(k) r_u(k + i − j) of the vector x = (r_εu(0) … r_εu(L)), the statistic
//! M xᵀ P⁻¹ x is χ²-distributed with L + 1 degrees of freedom when ε and u are independent;
//! a model is rejected when it exceeds the 95 % quantile. A model that misses dynamics
//! leaves a part of the input in its residuals and is rejected; a model whose only error is
//! coloured noise is not (the autocorrelation test catches that).

use alloc::vec::Vec;

use super::IdentifyError;
use super::arx::{ArxModel, IoData};
use crate::math::sqrt;
use crate::numerics::cholesky_inverse;

/// Highest lag of the correlations (Figs. 4.4–4.7 of Bäckström (2014) show 0 … 25).
pub const LAGS: usize = 25;

/// z of the two-sided 95 % normal interval.
pub const Z_95: f64 = 1.959_963_984_540_054;
/// z of the two-sided 99 % normal interval.
pub const Z_99: f64 = 2.575_829_303_548_901;

/// What a validation data set says about a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// Residuals M.
    pub residual_count: usize,
    /// Standard deviation of the residuals (mean removed).
    pub residual_sigma: f64,
    /// r_ε(τ), τ = 0 … [`LAGS`] (r_ε(0) = 1).
    pub autocorrelation: Vec<f64>,
    /// r_εu(τ), τ = 0 … [`LAGS`].
    pub cross_correlation: Vec<f64>,
    /// z₉₅/√M: the 95 % bound of a white residual's autocorrelation.
    pub bound_95: f64,
    /// z₉₉/√M.
    pub bound_99: f64,
    /// The 95 % bound of the cross-correlation, z₉₅ √(Σ_k r_ε(k) r_u(k) / M).
    pub cross_bound_95: f64,
    /// The 99 % bound of the cross-correlation.
    pub cross_bound_99: f64,
    /// M xᵀ P⁻¹ x of the cross-correlation test.
    pub cross_statistic: f64,
    /// The χ² 95 % quantile with [`LAGS`] + 1 degrees of freedom.
    pub cross_threshold_95: f64,
    /// The model simulated on the data's input from its first n outputs (may grow without
    /// bound for an unstable model).
    pub simulated: Vec<f64>,
    /// 100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖) of the simulation [%]; `None` if it diverged.
    pub simulation_fit: Option<f64>,
}

impl Validation {
    /// Lags at which |r_εu| exceeds the 95 % cross bound.
    #[must_use]
    pub fn cross_outside_95(&self) -> usize {
        let b = self.cross_bound_95;
        self.cross_correlation
            .iter()
            .filter(|r| r.abs() > b)
            .count()
    }

    /// Lags τ ≥ 1 at which |r_ε| exceeds the 95 % bound.
    #[must_use]
    pub fn auto_outside_95(&self) -> usize {
        let b = self.bound_95;
        self.autocorrelation[1..]
            .iter()
            .filter(|r| r.abs() > b)
            .count()
    }

    /// True if the cross-correlation test rejects the model (statistic above the 95 %
    /// quantile).
    #[must_use]
    pub fn cross_rejected(&self) -> bool {
        self.cross_statistic.is_nan() || self.cross_statistic > self.cross_threshold_95
    }
}

/// The upper `p` quantile of χ² with `dof` degrees of freedom by the Wilson–Hilferty
/// cube approximation (within 0.2 % of the exact quantile for ≥ 10 degrees of freedom at
/// the 95 % and 99 % levels), `z` the normal quantile of `p`.
#[must_use]
pub fn chi_square_quantile(dof: usize, z: f64) -> f64 {
    let k = dof as f64;
    let c = 2.0 / (9.0 * k);
    let base = 1.0 - c + z * sqrt(c);
    k * base * base * base
}

/// One-sided normal quantile of 95 %.
const Z_ONE_SIDED_95: f64 = 1.644_853_626_951_472;

/// Σ_t a_t b_{t+τ} for τ = 0 … `lags` (t from 0 while t + τ < len), each sum in
/// increasing t. Computed a row of lags at a time, so the additions of one lag do not wait
/// on each other and the loop vectorises; every sum is the same as term by term.
fn lagged_products(a: &[f64], b: &[f64], lags: usize) -> Vec<f64> {
    let len = a.len().min(b.len());
    let mut out = alloc::vec![-0.0; lags + 1];
    for (t, at) in a[..len].iter().enumerate() {
        let width = (len - t).min(lags + 1);
        for (acc, bv) in out[..width].iter_mut().zip(&b[t..t + width]) {
            *acc += at * bv;
        }
    }
    out
}

/// Normalized autocorrelation of `x` (mean already removed) at lags 0 … `lags`.
fn autocorrelation(x: &[f64], lags: usize) -> Vec<f64> {
    let sums = lagged_products(x, x, lags);
    let r0 = sums[0];
    sums.iter()
        .enumerate()
        .map(|(tau, s)| {
            if r0 == 0.0 || tau >= x.len() {
                return f64::from(u8::from(tau == 0 && r0 != 0.0));
            }
            s / r0
        })
        .collect()
}

/// `x` minus its mean.
fn centred(x: &[f64]) -> Vec<f64> {
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    x.iter().map(|v| v - mean).collect()
}

/// Validates `model` on `data`.
///
/// # Errors
/// [`IdentifyError::TooFewSamples`] if `data` has fewer than n + 4·[`LAGS`] samples.
pub fn validate(model: &ArxModel, data: &IoData<'_>) -> Result<Validation, IdentifyError> {
    let n = model.order();
    let needed = n + 4 * LAGS;
    if data.len() <= needed {
        return Err(IdentifyError::TooFewSamples {
            order: n,
            parameters: 2 * n,
            samples: data.len(),
            needed,
        });
    }
    let eps = centred(&model.residuals(data));
    // The input at the residuals' times t = n … N−1.
    let u = centred(&data.input()[n..]);
    let m = eps.len();
    let mf = m as f64;
    let r_eps = autocorrelation(&eps, LAGS);
    let r_u = autocorrelation(&u, 2 * LAGS);
    let (e0, u0) = (
        eps.iter().map(|v| v * v).sum::<f64>(),
        u.iter().map(|v| v * v).sum::<f64>(),
    );
    let norm = sqrt(e0 * u0);
    // Σ_t ε_{t+τ} u_t.
    let cross: Vec<f64> = lagged_products(&u, &eps, LAGS)
        .into_iter()
        .map(|s| if norm == 0.0 { 0.0 } else { s / norm })
        .collect();
    // P(d) = Σ_{k=−L}^{L} r_ε(k) r_u(k + d), with r(−k) = r(k).
    let lag = |r: &[f64], k: isize| r[k.unsigned_abs()];
    let p_of = |d: isize| -> f64 {
        (-(LAGS as isize)..=LAGS as isize)
            .map(|k| lag(&r_eps, k) * lag(&r_u, k + d))
            .sum()
    };
    let variance = p_of(0).max(0.0);
    let mut p = [[0.0; LAGS + 1]; LAGS + 1];
    for (i, row) in p.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = p_of(i as isize - j as isize);
        }
    }
    let statistic = match cholesky_inverse(&p, LAGS + 1) {
        Some(inv) => {
            mf * (0..=LAGS)
                .map(|i| cross[i] * (0..=LAGS).map(|j| inv[i][j] * cross[j]).sum::<f64>())
                .sum::<f64>()
        }
        // A truncated sum that is not positive definite: the lags taken as independent.
        None => mf * cross.iter().map(|x| x * x).sum::<f64>() / variance.max(f64::EPSILON),
    };
    let simulated = model.simulate(data.input(), data.output());
    let y = data.output();
    let y_mean = y.iter().sum::<f64>() / y.len() as f64;
    let err: f64 = y
        .iter()
        .zip(&simulated)
        .map(|(a, b)| (a - b) * (a - b))
        .sum();
    let spread: f64 = y.iter().map(|a| (a - y_mean) * (a - y_mean)).sum();
    let simulation_fit =
        (err.is_finite() && spread > 0.0).then(|| 100.0 * (1.0 - sqrt(err / spread)));
    Ok(Validation {
        residual_count: m,
        residual_sigma: sqrt(e0 / mf),
        autocorrelation: r_eps,
        cross_correlation: cross,
        bound_95: Z_95 / sqrt(mf),
        bound_99: Z_99 / sqrt(mf),
        cross_bound_95: Z_95 * sqrt(variance / mf),
        cross_bound_99: Z_99 * sqrt(variance / mf),
        cross_statistic: statistic,
        cross_threshold_95: chi_square_quantile(LAGS + 1, Z_ONE_SIDED_95),
        simulated,
        simulation_fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lag-by-lag sums are the term-by-term sums, bit for bit.
    #[test]
    fn lagged_products_are_the_plain_sums() {
        let a: Vec<f64> = (0..300).map(|k| (f64::from(k) * 0.37).sin()).collect();
        let b: Vec<f64> = (0..300)
            .map(|k| (f64::from(k) * 0.11).cos() - 0.2)
            .collect();
        let sums = lagged_products(&a, &b, 40);
        for (tau, s) in sums.iter().enumerate() {
            let plain: f64 = a.iter().zip(&b[tau..]).map(|(x, y)| x * y).sum();
            assert_eq!(s.to_bits(), plain.to_bits(), "lag {tau}");
        }
    }

    /// Wilson–Hilferty against tabulated χ² quantiles (26 degrees of freedom: 38.885 at
    /// 95 %, 45.642 at 99 %; 10: 18.307 and 23.209).
    #[test]
    fn chi_square_quantiles() {
        for (dof, z, table) in [
            (26, Z_ONE_SIDED_95, 38.885),
            (26, 2.326_347_874, 45.642),
            (10, Z_ONE_SIDED_95, 18.307),
            (10, 2.326_347_874, 23.209),
        ] {
            let q = chi_square_quantile(dof, z);
            assert!(
                (q - table).abs() < 2e-3 * table,
                "{dof} {z}: {q} vs {table}"
            );
        }
    }
}

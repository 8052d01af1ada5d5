//! ARX models by least squares (eq. 2.28–2.29 of Bäckström (2014), reference in
//! [`crate::identify`]) and by instrumental variables (eq. 2.30–2.32).
//!
//! The regression of an order-n model on N samples has the N − n rows
//! φ_kᵀ = [y_k … y_{k−n+1}, u_k … u_{k−n+1}], k = n−1 … N−2, with targets y_{k+1}.
//! Each column is scaled to unit norm and the augmented matrix [Φ | Y] is factored by
//! Householder QR; R then gives the estimate, the residual norm and the covariance, with no
//! normal equations. Instrumental variables factor [Z | Φ | Y] the same way: with Z = Q R_z
//! the estimate solves (QᵀΦ) θ = QᵀY, and the covariance σ̂² (ZᵀΦ)⁻¹ ZᵀZ (ΦᵀZ)⁻¹ becomes
//! σ̂² M⁻¹ M⁻ᵀ with M = QᵀΦ.
//!
//! ```
//! use ferrocam::identify::arx::{IoData, least_squares};
//! // y_{k+1} = 0.9 y_k + 0.5 u_k, driven by a square wave.
//! let u: Vec<f64> = (0..200).map(|k| if (k / 7) % 2 == 0 { 1.0 } else { -1.0 }).collect();
//! let mut y = vec![0.0; 200];
//! for k in 0..199 {
//!     y[k + 1] = 0.9 * y[k] + 0.5 * u[k];
//! }
//! let fit = least_squares(&IoData::new(&u, &y)?, 1, 1e-3)?;
//! assert!((fit.model.a()[0] - 0.9).abs() < 1e-12 && (fit.model.b()[0] - 0.5).abs() < 1e-12);
//! # Ok::<(), ferrocam::identify::IdentifyError>(())
//! ```

use alloc::vec::Vec;
use faer::Mat;

use super::linalg::{
    diagonal_rcond, gram_of_inverse, qr_in_place, scale_columns, triangular_factor, upper_inverse,
};
use super::transfer::DiscreteTf;
use super::{IdentifyError, ParameterName, check_same_length, check_samples};
use crate::error::check_positive;

/// The highest model order accepted (200 parameters).
pub const MAX_ORDER: usize = 100;

/// The most entries a regression matrix may have (8 bytes each: 400 MB).
pub const MAX_REGRESSION_ENTRIES: usize = 50_000_000;

/// Below this reciprocal condition (of the column-scaled R) a regression is singular.
pub const MIN_RCOND: f64 = 1e-11;

/// Input and output of one experiment, sampled together, all finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IoData<'a> {
    input: &'a [f64],
    output: &'a [f64],
}

impl<'a> IoData<'a> {
    /// Input u and output y, sample by sample.
    ///
    /// # Errors
    /// [`IdentifyError::LengthMismatch`] or [`IdentifyError::NotFinite`].
    pub fn new(input: &'a [f64], output: &'a [f64]) -> Result<Self, IdentifyError> {
        check_same_length(("input", input), ("output", output))?;
        check_samples("input", input)?;
        check_samples("output", output)?;
        Ok(Self { input, output })
    }

    /// The input u.
    #[must_use]
    pub fn input(&self) -> &'a [f64] {
        self.input
    }

    /// The output y.
    #[must_use]
    pub fn output(&self) -> &'a [f64] {
        self.output
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.input.len()
    }

    /// True if there are no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.input.is_empty()
    }
}

/// An ARX model y_{k+1} = Σ a_i y_{k−i+1} + Σ b_i u_{k−i+1} (eq. 2.28) at sample time h.
#[derive(Debug, Clone, PartialEq)]
pub struct ArxModel {
    a: Vec<f64>,
    b: Vec<f64>,
    sample_time: f64,
}

impl ArxModel {
    /// The model with coefficients `a` = [a_1 … a_n] and `b` = [b_1 … b_n] (eq. 2.28) at
    /// sample time `sample_time` \[s\].
    ///
    /// # Errors
    /// [`IdentifyError`] if the lengths differ, the order is outside 1..=[`MAX_ORDER`], a
    /// coefficient is not finite or h ≤ 0.
    pub fn new(a: Vec<f64>, b: Vec<f64>, sample_time: f64) -> Result<Self, IdentifyError> {
        check_order(a.len())?;
        check_same_length(("a", &a), ("b", &b))?;
        check_samples("a", &a)?;
        check_samples("b", &b)?;
        check_positive("sample_time", "> 0 s", sample_time)?;
        Ok(Self { a, b, sample_time })
    }

    /// The order n.
    #[must_use]
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// [a_1 … a_n].
    #[must_use]
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// [b_1 … b_n].
    #[must_use]
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// The sample time h \[s\].
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The parameter vector θ = [a_1 … a_n, b_1 … b_n] of eq. (2.28).
    #[must_use]
    pub fn parameters(&self) -> Vec<f64> {
        self.a.iter().chain(&self.b).copied().collect()
    }

    /// H(z) = (b_1 z^{n−1} + … + b_n) / (z^n − a_1 z^{n−1} − … − a_n).
    #[must_use]
    pub fn transfer_function(&self) -> DiscreteTf {
        let mut den = Vec::with_capacity(self.order() + 1);
        den.push(1.0);
        den.extend(self.a.iter().map(|a| -a));
        DiscreteTf::from_parts(self.b.clone(), den, self.sample_time)
    }

    /// φ_kᵀθ, the prediction of y_{k+1} from the `history` of outputs `y` and inputs `u`
    /// up to sample k.
    fn predict(&self, y: &[f64], u: &[f64], k: usize) -> f64 {
        let n = self.order();
        (0..n)
            .map(|i| self.a[i] * y[k - i] + self.b[i] * u[k - i])
            .sum()
    }

    /// The one-step prediction errors ε_{k+1} = y_{k+1} − φ_kᵀθ on `data`, k = n−1 … N−2
    /// (N − n values; empty if N ≤ n).
    #[must_use]
    pub fn residuals(&self, data: &IoData<'_>) -> Vec<f64> {
        let n = self.order();
        let (u, y) = (data.input, data.output);
        let (first, end) = (n - 1, y.len().saturating_sub(1));
        if end <= first {
            return Vec::new();
        }
        // The predictions of every row at once, term i after term i (the sum in the order
        // of `predict`, from −0 as `Iterator::sum`): n passes that vectorise instead of one
        // chain of n additions per row.
        let mut out = alloc::vec![-0.0; end - first];
        for i in 0..n {
            let (a, b) = (self.a[i], self.b[i]);
            let past = y[first - i..end - i].iter().zip(&u[first - i..end - i]);
            for (p, (yv, uv)) in out.iter_mut().zip(past) {
                *p += a * yv + b * uv;
            }
        }
        for (e, next) in out.iter_mut().zip(&y[first + 1..=end]) {
            *e = next - *e;
        }
        out
    }

    /// The model simulated on `input`: ŷ_k = `initial`\[k\] for k < n (the first n values,
    /// missing ones 0), then ŷ_{k+1} from the model's own past outputs (eq. 2.32's z). An
    /// unstable model's output grows without bound and may become infinite.
    #[must_use]
    pub fn simulate(&self, input: &[f64], initial: &[f64]) -> Vec<f64> {
        let n = self.order();
        let mut out = Vec::with_capacity(input.len());
        for k in 0..input.len() {
            let next = if k < n {
                initial.get(k).copied().unwrap_or(0.0)
            } else {
                self.predict(&out, input, k - 1)
            };
            out.push(next);
        }
        out
    }

    /// [`ArxModel::simulate`] on the input of `data` from its first n outputs, refused if
    /// |ŷ| exceeds 10⁶ × max |y| (or becomes non-finite): an unstable model.
    ///
    /// # Errors
    /// [`IdentifyError::Diverged`] naming `what` and the sample.
    pub fn simulate_on(
        &self,
        data: &IoData<'_>,
        what: &'static str,
    ) -> Result<Vec<f64>, IdentifyError> {
        let scale = data.output.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let limit = 1e6 * if scale > 0.0 { scale } else { 1.0 };
        let out = self.simulate(data.input, data.output);
        match out.iter().position(|v| v.is_nan() || v.abs() > limit) {
            Some(index) => Err(IdentifyError::Diverged {
                order: self.order(),
                what,
                index,
                limit,
            }),
            None => Ok(out),
        }
    }

    /// The response to a unit step in u at k = 0 from rest (u and y zero before), `samples`
    /// long: 0, b_1, a_1 b_1 + b_1 + b_2, …
    #[must_use]
    pub fn step_response(&self, samples: usize) -> Vec<f64> {
        let n = self.order();
        let input: Vec<f64> = (0..n + samples)
            .map(|k| f64::from(u8::from(k >= n)))
            .collect();
        let mut out = self.simulate(&input, &[]);
        out.drain(..n);
        out
    }
}

/// How an estimate was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Least squares, eq. (2.29).
    LeastSquares,
    /// Instrumental variables, eq. (2.30)–(2.32).
    InstrumentalVariables,
}

impl Method {
    /// `ls` or `iv`.
    #[must_use]
    pub fn short_name(self) -> &'static str {
        match self {
            Self::LeastSquares => "ls",
            Self::InstrumentalVariables => "iv",
        }
    }
}

/// An estimated model with its statistics on the estimation data.
#[derive(Debug, Clone, PartialEq)]
pub struct ArxEstimate {
    /// The model.
    pub model: ArxModel,
    /// How it was estimated.
    pub method: Method,
    /// Parameter covariance σ̂² (ΦᵀΦ)⁻¹ (LS) or σ̂² (ZᵀΦ)⁻¹ ZᵀZ (ΦᵀZ)⁻¹ (IV), row-major
    /// 2n × 2n in the order of [`ArxModel::parameters`].
    pub covariance: Vec<f64>,
    /// σ̂ = ‖Y − Φθ̂‖ / √(rows − 2n), the residual standard deviation on the estimation data.
    pub residual_sigma: f64,
    /// Rows of the regression (N − n).
    pub rows: usize,
}

impl ArxEstimate {
    /// The standard errors √P_ii of the parameters, in the order of
    /// [`ArxModel::parameters`].
    #[must_use]
    pub fn standard_errors(&self) -> Vec<f64> {
        let p = 2 * self.model.order();
        (0..p)
            .map(|i| crate::math::sqrt(self.covariance[i * p + i]))
            .collect()
    }

    /// The largest entry of the covariance matrix (Tables 4.1 and 4.3 of Bäckström (2014) list it):
    /// for a covariance, the largest variance.
    #[must_use]
    pub fn covariance_max(&self) -> f64 {
        self.covariance
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

fn check_order(order: usize) -> Result<(), IdentifyError> {
    if (1..=MAX_ORDER).contains(&order) {
        Ok(())
    } else {
        Err(IdentifyError::Order {
            order,
            max: MAX_ORDER,
        })
    }
}

/// Checks order and size before anything is allocated; returns the regression rows.
fn check_size(order: usize, samples: usize, columns: usize) -> Result<usize, IdentifyError> {
    check_order(order)?;
    let parameters = 2 * order;
    let needed = 3 * order;
    if samples <= needed {
        return Err(IdentifyError::TooFewSamples {
            order,
            parameters,
            samples,
            needed,
        });
    }
    let rows = samples - order;
    let entries = rows.saturating_mul(columns);
    if entries > MAX_REGRESSION_ENTRIES {
        return Err(IdentifyError::TooLarge {
            order,
            samples,
            entries,
            limit: MAX_REGRESSION_ENTRIES,
        });
    }
    Ok(rows)
}

/// The 2n regressor columns of (`y`, `u`) for rows k = n−1 … N−2 as (signal, offset of
/// row 0): column j < n holds y_{k−j}, column n + j holds u_{k−j}.
fn regressors<'a>(order: usize, y: &'a [f64], u: &'a [f64]) -> Vec<(&'a [f64], usize)> {
    (0..order)
        .map(|j| (y, order - 1 - j))
        .chain((0..order).map(|j| (u, order - 1 - j)))
        .collect()
}

fn singular(what: &'static str, column: usize, order: usize, rcond: f64) -> IdentifyError {
    IdentifyError::Singular {
        what,
        parameter: ParameterName::of_column(column, order),
        rcond,
    }
}

/// The least-squares ARX model of order `order` on `data` (eq. 2.29) at sample time
/// `sample_time` \[s\].
///
/// # Errors
/// [`IdentifyError`] for an order outside 1..=[`MAX_ORDER`], N ≤ 3n samples, a regression
/// over [`MAX_REGRESSION_ENTRIES`] (all checked before allocating), a bad sample time, or a
/// singular regression (e.g. a constant input), naming the parameter it cannot determine.
pub fn least_squares(
    data: &IoData<'_>,
    order: usize,
    sample_time: f64,
) -> Result<ArxEstimate, IdentifyError> {
    let p = 2 * order;
    let rows = check_size(order, data.len(), p + 1)?;
    check_positive("sample_time", "> 0 s", sample_time)?;
    let (u, y) = (data.input, data.output);
    let mut columns = regressors(order, y, u);
    columns.push((y, order));
    let mut m = triangular_factor(rows, &columns);
    let scale = scale_columns(&mut m, 0..p);
    let (rcond, weakest) = diagonal_rcond(&m, p);
    if rcond.is_nan() || rcond < MIN_RCOND || scale.contains(&0.0) {
        let column = scale.iter().position(|&s| s == 0.0).unwrap_or(weakest);
        return Err(singular("regression", column, order, rcond));
    }
    let r_inv = upper_inverse(&m, p);
    // θ_s = R⁻¹ Qᵀy (the last column's top p entries), θ = D θ_s.
    let theta: Vec<f64> = (0..p)
        .map(|i| scale[i] * (i..p).map(|k| r_inv[i * p + k] * m[(k, p)]).sum::<f64>())
        .collect();
    let residual_norm = m[(p, p)].abs();
    let sigma2 = residual_norm * residual_norm / (rows - p) as f64;
    let mut covariance = gram_of_inverse(&r_inv, p);
    for i in 0..p {
        for j in 0..p {
            covariance[i * p + j] *= sigma2 * scale[i] * scale[j];
        }
    }
    finish(
        theta,
        order,
        sample_time,
        Method::LeastSquares,
        covariance,
        sigma2,
        rows,
    )
}

fn finish(
    theta: Vec<f64>,
    order: usize,
    sample_time: f64,
    method: Method,
    covariance: Vec<f64>,
    sigma2: f64,
    rows: usize,
) -> Result<ArxEstimate, IdentifyError> {
    if let Some(bad) = theta.iter().chain(&covariance).find(|v| !v.is_finite()) {
        return Err(IdentifyError::BadResult {
            what: "a parameter or its covariance",
            value: *bad,
            reason: "the regression is too ill-conditioned",
        });
    }
    let (a, b) = theta.split_at(order);
    Ok(ArxEstimate {
        model: ArxModel::new(a.to_vec(), b.to_vec(), sample_time)?,
        method,
        covariance,
        residual_sigma: crate::math::sqrt(sigma2),
        rows,
    })
}

/// The instrument signal of eq. (2.32): `instrument_model` (typically a high-order LS model
/// of another data set) simulated on the input of `data`, from the first n outputs of
/// `data`.
///
/// # Errors
/// [`IdentifyError::Diverged`] if the instrument model is unstable on this input.
pub fn instrument(
    instrument_model: &ArxModel,
    data: &IoData<'_>,
) -> Result<Vec<f64>, IdentifyError> {
    instrument_model.simulate_on(data, "instrument data's input")
}

/// The instrumental-variable ARX model of order `order` on `data` (eq. 2.30–2.31), with
/// instruments ζ_kᵀ = [z_k … z_{k−n+1}, u_k … u_{k−n+1}] built from the signal
/// `instrument` z (e.g. [`instrument`]), at sample time `sample_time` \[s\].
///
/// # Errors
/// As [`least_squares`]; also if `instrument` differs in length from `data` or is not
/// finite, or if the instruments or ZᵀΦ are singular (eq. 2.31).
pub fn instrumental_variables(
    data: &IoData<'_>,
    instrument: &[f64],
    order: usize,
    sample_time: f64,
) -> Result<ArxEstimate, IdentifyError> {
    let p = 2 * order;
    let rows = check_size(order, data.len(), 2 * p + 1)?;
    check_positive("sample_time", "> 0 s", sample_time)?;
    check_same_length(("instrument", instrument), ("output", data.output))?;
    check_samples("instrument", instrument)?;
    let (u, y) = (data.input, data.output);
    let mut columns = regressors(order, instrument, u);
    columns.extend(regressors(order, y, u));
    columns.push((y, order));
    let mut m = triangular_factor(rows, &columns);
    let z_scale = scale_columns(&mut m, 0..p);
    let scale = scale_columns(&mut m, p..2 * p);
    let (rcond, weakest) = diagonal_rcond(&m, p);
    if rcond.is_nan() || rcond < MIN_RCOND || z_scale.contains(&0.0) || scale.contains(&0.0) {
        return Err(singular("instrument matrix", weakest, order, rcond));
    }
    // M = QᵀΦ_s (top p rows of the Φ block), g = QᵀY; θ_s = M⁻¹ g by QR of M.
    let mut mq = Mat::<f64>::from_fn(p, p + 1, |i, j| m[(i, p + j)]);
    qr_in_place(&mut mq);
    let (rcond, weakest) = diagonal_rcond(&mq, p);
    if rcond.is_nan() || rcond < MIN_RCOND {
        return Err(singular(
            "instrument cross-product ZᵀΦ",
            weakest,
            order,
            rcond,
        ));
    }
    // M = Q_m R_m: θ_s = R_m⁻¹ Q_mᵀ g, and M⁻¹ M⁻ᵀ = R_m⁻¹ R_m⁻ᵀ (Q_m orthogonal).
    let r_inv = upper_inverse(&mq, p);
    let theta: Vec<f64> = (0..p)
        .map(|i| scale[i] * (i..p).map(|k| r_inv[i * p + k] * mq[(k, p)]).sum::<f64>())
        .collect();
    // Residual Y − Φθ on the original data.
    let model_residuals = {
        let (a, b) = theta.split_at(order);
        let model = ArxModel::new(a.to_vec(), b.to_vec(), sample_time)?;
        model.residuals(data)
    };
    let sigma2 = model_residuals.iter().map(|e| e * e).sum::<f64>() / (rows - p) as f64;
    let mut covariance = gram_of_inverse(&r_inv, p);
    for i in 0..p {
        for j in 0..p {
            covariance[i * p + j] *= sigma2 * scale[i] * scale[j];
        }
    }
    finish(
        theta,
        order,
        sample_time,
        Method::InstrumentalVariables,
        covariance,
        sigma2,
        rows,
    )
}

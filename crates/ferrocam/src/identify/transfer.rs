//! Transfer functions in z and s, their poles, zeros, DC gain and frequency response, and
//! zero-order-hold sampling both ways (eq. 2.82–2.84 of Bäckström (2014), reference in
//! [`crate::identify`]; its eq. 4.10–4.11 are a d2c pair).
//!
//! Polynomials are coefficient vectors, highest power first. Roots are the eigenvalues of
//! the companion matrix ([`faer`]'s real Schur form), each polished by Newton steps on the
//! polynomial.
//!
//! Zero-order hold maps each simple pole p of G(s) to z = e^{ph} and its residue r to
//! r (e^{ph} − 1)/p; for G(s) = Σ r_i/(s − p_i) the sampled system is
//! H(z) = Σ r_i (z_i − 1)/p_i / (z − z_i) (the input held over each sample, eq. 2.84).
//! [`DiscreteTf::d2c`] inverts this: p_i = ln(z_i)/h (principal branch) and
//! r_i = c_i p_i / (z_i − 1) for H(z) = Σ c_i/(z − z_i). A pole at z = 0 or on the negative
//! real axis has no such equivalent, and repeated poles are refused.
//!
//! ```
//! use ferrocam::identify::transfer::DiscreteTf;
//! // The order-2 IV model of eq. (4.10), h = 0.1 ms, and its continuous equivalent.
//! let h = DiscreteTf::new(vec![0.1915, -0.1770], vec![1.0, -1.4453, 0.4596], 1e-4)?;
//! let g = h.d2c()?;
//! let poles = g.poles()?;
//! assert!(poles.iter().any(|p| (p.re + 274.8).abs() < 0.1));
//! let back = g.c2d(1e-4)?;
//! assert!((back.numerator()[1] + 0.1770).abs() < 1e-12);
//! # Ok::<(), ferrocam::identify::IdentifyError>(())
//! ```

use alloc::vec::Vec;
use faer::Mat;

use super::IdentifyError;
use crate::error::check_positive;
use crate::numerics::Complex;
use core::f64::consts::PI;

/// The highest polynomial degree accepted.
pub const MAX_DEGREE: usize = 200;

/// Poles closer than this (relative to their size) count as repeated.
pub const REPEATED_POLE_DISTANCE: f64 = 1e-7;

/// Horner's rule at a complex point.
#[must_use]
pub fn evaluate(coeffs: &[f64], x: Complex) -> Complex {
    coeffs
        .iter()
        .fold(Complex::default(), |acc, &c| acc * x + Complex::from(c))
}

/// The derivative's coefficients (highest power first).
#[must_use]
pub fn derivative(coeffs: &[f64]) -> Vec<f64> {
    let n = coeffs.len().saturating_sub(1);
    coeffs[..n]
        .iter()
        .enumerate()
        .map(|(i, c)| c * (n - i) as f64)
        .collect()
}

/// The roots of the polynomial `coeffs` (highest power first; leading zeros ignored).
///
/// # Errors
/// [`IdentifyError`] for a zero or non-finite polynomial, a degree over [`MAX_DEGREE`], or
/// an eigenvalue iteration that does not converge.
pub fn roots(coeffs: &[f64]) -> Result<Vec<Complex>, IdentifyError> {
    let coeffs = strip(coeffs)?;
    let degree = coeffs.len() - 1;
    if degree > MAX_DEGREE {
        return Err(IdentifyError::TransferFunction {
            reason: "polynomial degree over 200",
        });
    }
    if degree == 0 {
        return Ok(Vec::new());
    }
    // Companion matrix of the monic polynomial: first row −c_1/c_0 … −c_n/c_0, ones below.
    let lead = coeffs[0];
    let companion = Mat::<f64>::from_fn(degree, degree, |i, j| {
        if i == 0 {
            -coeffs[j + 1] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let eigen = companion
        .eigenvalues()
        .map_err(|_| IdentifyError::Roots { degree })?;
    let slope = derivative(coeffs);
    let mut out: Vec<Complex> = eigen
        .iter()
        .map(|e| polish(coeffs, &slope, Complex::new(e.re, e.im)))
        .collect();
    if out.iter().any(|r| !(r.re.is_finite() && r.im.is_finite())) {
        return Err(IdentifyError::Roots { degree });
    }
    out.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(out)
}

/// At most three Newton steps on the polynomial, each kept only if it lowers |p(x)|.
fn polish(coeffs: &[f64], slope: &[f64], mut x: Complex) -> Complex {
    let mut value = evaluate(coeffs, x).abs();
    for _ in 0..3 {
        let d = evaluate(slope, x);
        if d.abs() == 0.0 || value == 0.0 {
            break;
        }
        let next = x - evaluate(coeffs, x) / d;
        let next_value = evaluate(coeffs, next).abs();
        if next_value.is_nan() || next_value >= value {
            break;
        }
        // A real root stays real (its conjugate image would be another root).
        x = if x.im == 0.0 {
            Complex::new(next.re, 0.0)
        } else {
            next
        };
        value = next_value;
    }
    x
}

/// `coeffs` without leading zeros; refused if all are zero or any is not finite.
fn strip(coeffs: &[f64]) -> Result<&[f64], IdentifyError> {
    if coeffs.iter().any(|c| !c.is_finite()) {
        return Err(IdentifyError::TransferFunction {
            reason: "a coefficient is not finite",
        });
    }
    let first = coeffs
        .iter()
        .position(|&c| c != 0.0)
        .ok_or(IdentifyError::TransferFunction {
            reason: "the polynomial is zero",
        })?;
    Ok(&coeffs[first..])
}

/// Π (x − r_i), highest power first.
fn from_roots(roots: &[Complex]) -> Vec<Complex> {
    let mut p = alloc::vec![Complex::from(1.0)];
    for &r in roots {
        let mut next = alloc::vec![Complex::default(); p.len() + 1];
        for (i, &c) in p.iter().enumerate() {
            next[i] = next[i] + c;
            next[i + 1] = next[i + 1] - c * r;
        }
        p = next;
    }
    p
}

/// Σ_i w_i Π_{j≠i} (x − r_j), highest power first (degree n − 1, n coefficients).
fn weighted_sum_of_products(weights: &[Complex], roots: &[Complex]) -> Vec<Complex> {
    let n = roots.len();
    let mut out = alloc::vec![Complex::default(); n];
    for (i, &w) in weights.iter().enumerate() {
        let others: Vec<Complex> = roots
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, &r)| r)
            .collect();
        for (o, c) in out.iter_mut().zip(from_roots(&others)) {
            *o = *o + w * c;
        }
    }
    out
}

/// The real parts of coefficients whose imaginary parts cancel (conjugate pairs).
fn real_coefficients(coeffs: &[Complex]) -> Result<Vec<f64>, IdentifyError> {
    let scale = coeffs.iter().map(|c| c.abs()).fold(0.0, f64::max);
    if let Some(c) = coeffs.iter().find(|c| c.im.abs() > 1e-6 * scale) {
        return Err(IdentifyError::BadResult {
            what: "an imaginary part of a coefficient",
            value: c.im,
            reason: "the poles are not in conjugate pairs",
        });
    }
    Ok(coeffs.iter().map(|c| c.re).collect())
}

/// Refuses poles that coincide within [`REPEATED_POLE_DISTANCE`] of their size.
fn check_distinct(poles: &[Complex]) -> Result<(), IdentifyError> {
    for (i, &p) in poles.iter().enumerate() {
        for &q in &poles[i + 1..] {
            let scale = p.abs().max(q.abs()).max(f64::MIN_POSITIVE);
            let distance = (p - q).abs() / scale;
            if distance <= REPEATED_POLE_DISTANCE {
                return Err(IdentifyError::RepeatedPole {
                    first_re: p.re,
                    first_im: p.im,
                    second_re: q.re,
                    second_im: q.im,
                    distance,
                });
            }
        }
    }
    Ok(())
}

/// num / den checked: finite, den non-zero, numerator degree ≤ denominator degree; den is
/// made monic (leading zeros dropped) and num scaled alike.
fn normalize(num: &[f64], den: &[f64]) -> Result<(Vec<f64>, Vec<f64>), IdentifyError> {
    let den = strip(den)?;
    let num = match strip(num) {
        Ok(n) => n,
        Err(IdentifyError::TransferFunction {
            reason: "the polynomial is zero",
        }) => &[0.0][..],
        Err(e) => return Err(e),
    };
    if num.len() > den.len() {
        return Err(IdentifyError::TransferFunction {
            reason: "the numerator's degree exceeds the denominator's (improper)",
        });
    }
    if den.len() - 1 > MAX_DEGREE {
        return Err(IdentifyError::TransferFunction {
            reason: "polynomial degree over 200",
        });
    }
    let lead = den[0];
    Ok((
        num.iter().map(|c| c / lead).collect(),
        den.iter().map(|c| c / lead).collect(),
    ))
}

/// A continuous-time transfer function G(s) = N(s)/D(s), D monic.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousTf {
    num: Vec<f64>,
    den: Vec<f64>,
}

impl ContinuousTf {
    /// N(s)/D(s) from coefficients highest power first (proper: deg N ≤ deg D).
    ///
    /// # Errors
    /// [`IdentifyError::TransferFunction`] for a zero denominator, an improper or
    /// non-finite one.
    pub fn new(numerator: Vec<f64>, denominator: Vec<f64>) -> Result<Self, IdentifyError> {
        let (num, den) = normalize(&numerator, &denominator)?;
        Ok(Self { num, den })
    }

    /// N(s), highest power first (D monic).
    #[must_use]
    pub fn numerator(&self) -> &[f64] {
        &self.num
    }

    /// D(s), monic, highest power first.
    #[must_use]
    pub fn denominator(&self) -> &[f64] {
        &self.den
    }

    /// The poles, sorted by real part.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn poles(&self) -> Result<Vec<Complex>, IdentifyError> {
        roots(&self.den)
    }

    /// The zeros, sorted by real part.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn zeros(&self) -> Result<Vec<Complex>, IdentifyError> {
        if self.num.iter().all(|&c| c == 0.0) {
            return Ok(Vec::new());
        }
        roots(&self.num)
    }

    /// G(0), `None` for a pole at s = 0.
    #[must_use]
    pub fn dc_gain(&self) -> Option<f64> {
        let d = self.den[self.den.len() - 1];
        (d != 0.0).then(|| self.num[self.num.len() - 1] / d)
    }

    /// G(j2πf) at `f` \[Hz\].
    #[must_use]
    pub fn response(&self, f: f64) -> Complex {
        let s = Complex::new(0.0, 2.0 * PI * f);
        evaluate(&self.num, s) / evaluate(&self.den, s)
    }

    /// The zero-order-hold sampled system at sample time `sample_time` \[s\] (c2d).
    ///
    /// # Errors
    /// [`IdentifyError`] for h ≤ 0, repeated poles, or roots that do not converge.
    pub fn c2d(&self, sample_time: f64) -> Result<DiscreteTf, IdentifyError> {
        check_positive("sample_time", "> 0 s", sample_time)?;
        let n = self.den.len() - 1;
        if n == 0 {
            return DiscreteTf::new(self.num.clone(), self.den.clone(), sample_time);
        }
        // G = d + N'/D with deg N' < n.
        let d = if self.num.len() == self.den.len() {
            self.num[0]
        } else {
            0.0
        };
        let offset = self.den.len() - self.num.len();
        let strict: Vec<f64> = (1..=n)
            .map(|i| {
                let ni = if i >= offset {
                    self.num[i - offset]
                } else {
                    0.0
                };
                ni - d * self.den[i]
            })
            .collect();
        // In the dimensionless x = s h the poles are x_i = p_i h = ln z_i, and the
        // coefficients do not spread over powers of 1/h: G = N̂(x)/D̂(x) with
        // D̂_k = D_k h^k, N̂ likewise (both multiplied by hⁿ).
        let den_x: Vec<f64> = scaled_by_powers(&self.den, sample_time, 0);
        let strict_x: Vec<f64> = scaled_by_powers(&strict, sample_time, 1);
        let poles = roots(&den_x)?;
        check_distinct(&poles)?;
        let slope = derivative(&den_x);
        let weights: Vec<Complex> = poles
            .iter()
            .map(|&x| {
                // Residue r̂ in x; the sampled system's c = r̂ (e^x − 1)/x.
                evaluate(&strict_x, x) / evaluate(&slope, x) * expm1_over(x)
            })
            .collect();
        let zs: Vec<Complex> = poles.iter().map(|x| x.exp()).collect();
        let den = from_roots(&zs);
        let mut num = weighted_sum_of_products(&weights, &zs);
        num.insert(0, Complex::default());
        for (c, a) in num.iter_mut().zip(&den) {
            *c = *c + a.scale(d);
        }
        DiscreteTf::new(
            real_coefficients(&num)?,
            real_coefficients(&den)?,
            sample_time,
        )
    }
}

/// c_k h^{k + offset} for the coefficients `c` (highest power first): a polynomial in s
/// rewritten in x = s h (times h^{deg + offset}), or back with 1/h.
fn scaled_by_powers(c: &[f64], h: f64, offset: i32) -> Vec<f64> {
    c.iter()
        .enumerate()
        .map(|(k, v)| v * crate::math::powf(h, f64::from(k as i32 + offset)))
        .collect()
}

/// (e^x − 1)/x, by its series near 0.
fn expm1_over(x: Complex) -> Complex {
    if x.abs() < 1e-5 {
        Complex::from(1.0) + x.scale(0.5) + x * x.scale(1.0 / 6.0)
    } else {
        (x.exp() - Complex::from(1.0)) / x
    }
}

/// ln(z)/(z − 1), by its series near z = 1.
fn ln_over(z: Complex) -> Complex {
    let w = z - Complex::from(1.0);
    if w.abs() < 1e-5 {
        Complex::from(1.0) - w.scale(0.5) + w * w.scale(1.0 / 3.0)
    } else {
        z.ln() / w
    }
}

/// A discrete-time transfer function H(z) = B(z)/A(z), A monic, at sample time h.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteTf {
    num: Vec<f64>,
    den: Vec<f64>,
    sample_time: f64,
}

impl DiscreteTf {
    /// B(z)/A(z) from coefficients highest power first, at `sample_time` \[s\].
    ///
    /// # Errors
    /// As [`ContinuousTf::new`]; also h ≤ 0.
    pub fn new(
        numerator: Vec<f64>,
        denominator: Vec<f64>,
        sample_time: f64,
    ) -> Result<Self, IdentifyError> {
        check_positive("sample_time", "> 0 s", sample_time)?;
        let (num, den) = normalize(&numerator, &denominator)?;
        Ok(Self {
            num,
            den,
            sample_time,
        })
    }

    /// From parts known to be valid (an ARX model's: finite, monic A, deg B < deg A).
    pub(crate) fn from_parts(num: Vec<f64>, den: Vec<f64>, sample_time: f64) -> Self {
        Self {
            num,
            den,
            sample_time,
        }
    }

    /// B(z), highest power first.
    #[must_use]
    pub fn numerator(&self) -> &[f64] {
        &self.num
    }

    /// A(z), monic, highest power first.
    #[must_use]
    pub fn denominator(&self) -> &[f64] {
        &self.den
    }

    /// h \[s\].
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The poles, sorted by real part.
    ///
    /// # Errors
    /// As [`roots`].
    pub fn poles(&self) -> Result<Vec<Complex>, IdentifyError> {
        roots(&self.den)
    }

    /// H(1), `None` for a pole at z = 1.
    #[must_use]
    pub fn dc_gain(&self) -> Option<f64> {
        let a: f64 = self.den.iter().sum();
        (a != 0.0).then(|| self.num.iter().sum::<f64>() / a)
    }

    /// H(e^{j2πfh}) at `f` \[Hz\].
    #[must_use]
    pub fn response(&self, f: f64) -> Complex {
        let z = Complex::unit(2.0 * PI * f * self.sample_time);
        evaluate(&self.num, z) / evaluate(&self.den, z)
    }

    /// The continuous system whose zero-order-hold sampling is this one (d2c). Needs a
    /// strictly proper H (deg B < deg A, as every ARX model).
    ///
    /// # Errors
    /// [`IdentifyError::NoContinuousPole`] for a pole at z = 0 or on the negative real
    /// axis, [`IdentifyError::RepeatedPole`], or an improper H.
    pub fn d2c(&self) -> Result<ContinuousTf, IdentifyError> {
        let n = self.den.len() - 1;
        if self.num.len() > n {
            return Err(IdentifyError::TransferFunction {
                reason: "d2c needs a strictly proper H(z) (numerator degree below the denominator's)",
            });
        }
        let zs = self.poles()?;
        let scale = zs.iter().map(|z| z.abs()).fold(1.0, f64::max);
        for z in &zs {
            let reason = if z.abs() <= 1e-12 * scale {
                Some("at the origin")
            } else if z.im == 0.0 && z.re < 0.0 {
                Some("on the negative real axis")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(IdentifyError::NoContinuousPole {
                    re: z.re,
                    im: z.im,
                    reason,
                });
            }
        }
        check_distinct(&zs)?;
        let h = self.sample_time;
        let slope = derivative(&self.den);
        // Poles x_i = ln z_i and residues r̂_i = c_i x_i/(z_i − 1) in the dimensionless
        // x = s h (see `ContinuousTf::c2d`), back to s at the end.
        let poles: Vec<Complex> = zs.iter().map(|z| z.ln()).collect();
        let residues: Vec<Complex> = zs
            .iter()
            .map(|&z| evaluate(&self.num, z) / evaluate(&slope, z) * ln_over(z))
            .collect();
        let num_x = real_coefficients(&weighted_sum_of_products(&residues, &poles))?;
        let den_x = real_coefficients(&from_roots(&poles))?;
        let num = scaled_by_powers(&num_x, 1.0 / h, 1);
        let den = scaled_by_powers(&den_x, 1.0 / h, 0);
        ContinuousTf::new(num, den)
    }
}

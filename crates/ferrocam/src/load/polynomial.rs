use super::Load;
use crate::error::{InvalidValue, check_finite, check_positive};

/// Highest polynomial degree a [`PolynomialLoad`] holds (fixed-size storage, no allocation).
pub const MAX_POLYNOMIAL_DEGREE: usize = 15;

/// Load inertia as a power series in the scaled position φ ∈ [−1, 1] over a stroke,
/// J_l(φ) = Σ a_i φ^i with φ = 2θ/Δθ − 1: the form the on-line estimator fits
/// (eq. 24–25 of Vanbecelaere et al. 2022, reference in [`crate::load`]; the printed
/// regressor lacks φ³).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialLoad {
    coefficients: [f64; MAX_POLYNOMIAL_DEGREE + 1],
    len: usize,
    stroke: f64,
}

impl PolynomialLoad {
    /// J_l(φ) = Σ `coefficients[i]` φ^i [kg·m²] over a stroke of `stroke` \[rad\] (θ = 0 at A).
    ///
    /// # Errors
    /// If there are no coefficients or more than [`MAX_POLYNOMIAL_DEGREE`]` + 1`, a
    /// coefficient is not finite, or `stroke` is not > 0.
    pub fn new(coefficients: &[f64], stroke: f64) -> Result<Self, InvalidValue> {
        check_positive("stroke", "> 0 rad", stroke)?;
        if coefficients.is_empty() || coefficients.len() > MAX_POLYNOMIAL_DEGREE + 1 {
            return Err(InvalidValue::new(
                "number of polynomial coefficients",
                "between 1 and 16",
                coefficients.len() as f64,
            ));
        }
        let mut c = [0.0; MAX_POLYNOMIAL_DEGREE + 1];
        for (dst, &src) in c.iter_mut().zip(coefficients) {
            *dst = check_finite("polynomial coefficient", src)?;
        }
        Ok(Self {
            coefficients: c,
            len: coefficients.len(),
            stroke,
        })
    }

    /// The coefficients a_0..a_d of J_l(φ) [kg·m²].
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients[..self.len]
    }

    /// The stroke Δθ \[rad\].
    #[must_use]
    pub fn stroke(&self) -> f64 {
        self.stroke
    }
}

impl Load for PolynomialLoad {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        let phi = 2.0 * theta / self.stroke - 1.0;
        // Horner for the value and its derivative together.
        let (mut value, mut slope) = (0.0, 0.0);
        for &a in self.coefficients().iter().rev() {
            slope = slope * phi + value;
            value = value * phi + a;
        }
        (value, slope * 2.0 / self.stroke)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        Some((0.0, self.stroke))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_and_slope_in_theta() {
        // J = 1 + 2φ + 3φ² over a stroke of 2 rad: φ = θ − 1.
        let l = PolynomialLoad::new(&[1.0, 2.0, 3.0], 2.0).unwrap();
        let (j, dj) = l.inertia(1.5);
        assert!((j - (1.0 + 1.0 + 0.75)).abs() < 1e-15);
        assert!((dj - (2.0 + 6.0 * 0.5)).abs() < 1e-15);
        assert!(PolynomialLoad::new(&[], 1.0).is_err());
        assert!(PolynomialLoad::new(&[1.0], 0.0).is_err());
        assert!(PolynomialLoad::new(&[f64::NAN], 1.0).is_err());
    }
}

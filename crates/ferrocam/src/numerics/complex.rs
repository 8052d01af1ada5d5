//! Complex numbers, just enough for transfer functions and discrete Fourier transforms.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number re + j·im.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// re + j·im.
    #[must_use]
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// e^(jφ) = cos φ + j sin φ for `phase` φ \[rad\].
    #[must_use]
    pub fn unit(phase: f64) -> Self {
        Self::new(crate::math::cos(phase), crate::math::sin(phase))
    }

    /// The modulus |z| (without overflow in the squares).
    #[must_use]
    pub fn abs(self) -> f64 {
        crate::math::hypot(self.re, self.im)
    }

    /// |z|² = re² + im².
    #[must_use]
    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    /// The argument of z \[rad\], in (−π, π].
    #[must_use]
    pub fn arg(self) -> f64 {
        crate::math::atan2(self.im, self.re)
    }

    /// The complex conjugate re − j·im.
    #[must_use]
    pub const fn conj(self) -> Self {
        Self::new(self.re, -self.im)
    }

    /// e^z = e^re (cos im + j sin im).
    #[must_use]
    pub fn exp(self) -> Self {
        Self::unit(self.im).scale(crate::math::exp(self.re))
    }

    /// The principal natural logarithm ln|z| + j arg z, arg in (−π, π]; ln 0 = −∞.
    #[must_use]
    pub fn ln(self) -> Self {
        Self::new(crate::math::ln(self.abs()), self.arg())
    }

    /// z · `k` for a real `k`.
    #[must_use]
    pub fn scale(self, k: f64) -> Self {
        Self::new(self.re * k, self.im * k)
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}

impl Neg for Complex {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.re, -self.im)
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Complex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let d = o.norm_sqr();
        Self::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
}

impl From<f64> for Complex {
    fn from(re: f64) -> Self {
        Self::new(re, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_operations_and_polar_form() {
        let (a, b) = (Complex::new(3.0, -4.0), Complex::new(-1.5, 2.0));
        assert_eq!(a.abs(), 5.0);
        assert_eq!(a.norm_sqr(), 25.0);
        // (a / b) · b = a, and a · conj(a) = |a|².
        let back = (a / b) * b;
        assert!((back - a).abs() < 1e-15);
        assert_eq!(a * a.conj(), Complex::from(25.0));
        assert_eq!(-a + a, Complex::default());
        // e^(jπ/2) = j; arg in (−π, π].
        let j = Complex::unit(core::f64::consts::FRAC_PI_2);
        assert!((j - Complex::new(0.0, 1.0)).abs() < 1e-16);
        assert!((Complex::new(-1.0, 0.0).arg() - core::f64::consts::PI).abs() < 1e-16);
        assert_eq!(b.scale(2.0), Complex::new(-3.0, 4.0));
        // exp and ln are inverse on the principal branch: e^(jπ) = −1, ln(−1) = jπ.
        let z = Complex::new(0.3, -2.0);
        assert!((z.exp().ln() - z).abs() < 1e-15);
        assert!(
            (Complex::new(0.0, core::f64::consts::PI).exp() + Complex::from(1.0)).abs() < 1e-15
        );
        assert!(
            (Complex::new(-1.0, 0.0).ln() - Complex::new(0.0, core::f64::consts::PI)).abs() < 1e-15
        );
        // |z| of huge parts does not overflow.
        assert!((Complex::new(3e200, 4e200).abs() / 5e200 - 1.0).abs() < 1e-15);
    }
}

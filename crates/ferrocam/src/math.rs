//! Float functions that work with and without `std`.
//!
//! With the `std` feature they forward to the inherent `f64` methods; without it, to the
//! pure-Rust `libm` crate. Everything in the library calls these instead of `f64::sin` etc.
//! so that the same code builds for `no_std` targets.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("ferrocam needs either the `std` or the `libm` feature for float functions");

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $libm:ident;)*) => {$(
        $(#[$doc])*
        #[inline(always)]
        #[must_use]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { f64::$name(x) }
            #[cfg(not(feature = "std"))]
            { libm::$libm(x) }
        }
    )*};
}

unary! {
    /// Square root.
    sqrt => sqrt;
    /// Sine of an angle in rad.
    sin => sin;
    /// Cosine of an angle in rad.
    cos => cos;
    /// Tangent of an angle in rad.
    tan => tan;
    /// Arcsine in rad.
    asin => asin;
    /// Arccosine in rad.
    acos => acos;
    /// Arctangent in rad.
    atan => atan;
    /// e^x.
    exp => exp;
    /// Natural logarithm.
    ln => log;
    /// Base-10 logarithm.
    log10 => log10;
    /// Largest integer ≤ x.
    floor => floor;
    /// Smallest integer ≥ x.
    ceil => ceil;
    /// Nearest integer, half away from zero.
    round => round;
    /// Cube root.
    cbrt => cbrt;
    /// Hyperbolic tangent.
    tanh => tanh;
}

/// Four-quadrant arctangent of y/x in rad.
#[inline(always)]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        f64::atan2(y, x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// x raised to a float power.
#[inline(always)]
#[must_use]
pub fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        f64::powf(x, y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

/// sqrt(x² + y²) without undue overflow.
#[inline(always)]
#[must_use]
pub fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        f64::hypot(x, y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::hypot(x, y)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn forwards_to_the_float_functions() {
        assert_eq!(super::sqrt(4.0), 2.0);
        assert!((super::atan2(1.0, 1.0) - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert_eq!(super::floor(-1.5), -2.0);
    }
}

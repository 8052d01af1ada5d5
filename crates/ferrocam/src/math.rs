//! Float functions that work with and without `std`.
//!
//! With the `std` feature they forward to the inherent `f64` methods; without it, to the
//! pure-Rust `libm` crate. Everything in the library calls these instead of `f64::sin` etc.
//! so that the same code builds for `no_std` targets. [`sin_cos`] is the one computed here,
//! in plain Rust for both.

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

/// Sine and cosine of one angle `x` in rad, (sin x, cos x), from one argument reduction
/// (cheaper than [`sin`] and [`cos`] apart, and inlined).
///
/// For |x| < 2²⁰·π/2 the angle is reduced by π/2 in the three-part Cody–Waite scheme of
/// fdlibm's `__ieee754_rem_pio2` (exact to 118 bits or more, enough for every double in
/// that range), and the quadrant's sine and cosine come from fdlibm's kernel polynomials
/// `__kernel_sin`/`__kernel_cos` (error below 1 ulp); larger angles, infinities and NaN go
/// to [`sin`] and [`cos`]. Constants and kernels from fdlibm 5.3, as in musl and the `libm`
/// crate: "Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved. Developed at
/// SunPro, a Sun Microsystems, Inc. business. Permission to use, copy, modify, and
/// distribute this software is freely granted, provided that this notice is preserved."
#[inline(always)]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    /// About 2²⁰·π/2 (fdlibm's bound of the medium-size reduction).
    const MEDIUM: f64 = f64::from_bits(0x4139_21FB_0000_0000);
    /// 1.5·2⁵²: adding and subtracting it rounds to an integer.
    const TO_INT: f64 = 6_755_399_441_055_744.0;
    /// 2/π to 53 bits.
    const INV_PIO2: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
    /// π/2 in three 33-bit parts and the tails after the first, second and third.
    const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
    const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
    const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
    const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
    const PIO2_3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32;

    if x.is_nan() || x.abs() >= MEDIUM {
        return (sin(x), cos(x));
    }
    // n = rint(x·2/π) (round to nearest; its low bits are those of `shifted`), then
    // y0 + y1 = x − n·π/2.
    let shifted = x * INV_PIO2 + TO_INT;
    let f_n = shifted - TO_INT;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Cancellation near a multiple of π/2: the second part (118 bits).
        let t = r;
        w = f_n * PIO2_2;
        r = t - w;
        w = f_n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // And the third (151 bits, every case).
            let t = r;
            w = f_n * PIO2_3;
            r = t - w;
            w = f_n * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match shifted.to_bits() & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// fdlibm's `__kernel_sin`: sin(x + y) for |x| ≤ π/4 with the tail y of the reduction.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
    const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
    const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
    const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
    const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
    const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// fdlibm's `__kernel_cos`: cos(x + y) for |x| ≤ π/4 with the tail y of the reduction.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
    const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
    const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
    const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
    const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
    const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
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

    /// Distance in units in the last place between two finite doubles.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    /// `sin_cos(x)` within 1 ulp of std's sine and cosine (themselves within about half an
    /// ulp of the true values), the sign of zero kept.
    fn check_sin_cos(x: f64) {
        let (s, c) = super::sin_cos(x);
        assert!(
            ulps(s, x.sin()) <= 1,
            "sin({x:e}) = {s:e}, std {:e}",
            x.sin()
        );
        assert!(
            ulps(c, x.cos()) <= 1,
            "cos({x:e}) = {c:e}, std {:e}",
            x.cos()
        );
    }

    #[test]
    fn sin_cos_is_within_one_ulp_of_std() {
        use core::f64::consts::FRAC_PI_2;
        // A cheap deterministic sequence in [0, 1).
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1_u64 << 53) as f64
        };
        for _ in 0..1_000_000 {
            let u = uniform();
            // Small angles, the planners' range, and large ones up to beyond the
            // reduction's limit (1.6e6), on both signs.
            for x in [
                (u - 0.5) * 8.0,
                (u - 0.5) * 200.0,
                (u - 0.5) * 4e6,
                (u - 0.5) * 2e9,
                u * 1e-6,
                -u * 1e-300,
            ] {
                check_sin_cos(x);
            }
        }
        // Around the multiples of π/2, where the reduction cancels: the nearest doubles
        // and their neighbours.
        for k in -20_000_i32..=20_000 {
            let m = f64::from(k * 53) * FRAC_PI_2;
            let mut x = m;
            for _ in 0..8 {
                check_sin_cos(x);
                check_sin_cos(-x);
                x = x.next_up();
            }
            x = m;
            for _ in 0..8 {
                x = x.next_down();
                check_sin_cos(x);
            }
        }
        // The doubles nearest to the multiples of π/2 that cancel most (fdlibm's hard
        // cases) and the limits of the reduction.
        for x in [
            6_381_956_970_095_103.0 * 2f64.powi(797),
            5.319_372_648_326_541e255,
            1.647_099_329_165_285_5e6,
            1.647_099_329_165_285_5e6_f64.next_down(),
            1.647_099_329_165_285_5e6_f64.next_up(),
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            1e22,
        ] {
            check_sin_cos(x);
            check_sin_cos(-x);
        }
        let (s, c) = super::sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        let (s, c) = super::sin_cos(0.0);
        assert!(s == 0.0 && s.is_sign_positive() && c == 1.0);
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = super::sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}

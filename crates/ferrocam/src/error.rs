//! The shared validation error: which value was wrong and which rule it broke.
//!
//! Every module validates its inputs with the `check_*` functions here before any
//! computation, so that all messages read alike: `t_ab must be > 0 s, got -0.07`.

/// A value that broke a rule, e.g. `t_ab must be > 0 s, got -0.07`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} must be {rule}, got {}", Readable(self.value))]
pub struct InvalidValue {
    /// The name of the value, as the user knows it (`t_ab`, `rotor_inertia`, ...).
    pub name: &'static str,
    /// The rule it broke, including the unit (`> 0 s`, `finite`, ...).
    pub rule: &'static str,
    /// The offending value.
    pub value: f64,
}

/// A number for a message: as written (`-0.07`, `42`) where that is short, in exponent
/// form (`1e300`, `2.5e-9`) where `{}` would spell out hundreds of digits or zeros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readable(pub f64);

impl core::fmt::Display for Readable {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let magnitude = self.0.abs();
        if self.0 == 0.0 || !self.0.is_finite() || (1e-5..1e16).contains(&magnitude) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// A computed figure for a message, to four significant digits: `2.4e16`, `3.217e7`,
/// `0.0123` (an estimate or a bound, where more digits would be noise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approx(pub f64);

impl core::fmt::Display for Approx {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() {
            return write!(f, "{v}");
        }
        let magnitude = v.abs();
        if (1e-3..1e6).contains(&magnitude) {
            // Four significant digits in fixed notation, trailing zeros dropped.
            let digits = (3 - crate::math::floor(crate::math::log10(magnitude)) as i32).max(0);
            return write_trimmed(f, v, digits as usize);
        }
        write_exponent(f, v)
    }
}

/// Writes `v` with `decimals` decimals, without trailing zeros (or a trailing point).
fn write_trimmed(f: &mut core::fmt::Formatter<'_>, v: f64, decimals: usize) -> core::fmt::Result {
    let mut buffer = Buffer::default();
    let _ = core::fmt::write(&mut buffer, format_args!("{v:.decimals$}"));
    let mut text = buffer.as_str();
    if text.contains('.') {
        text = text.trim_end_matches('0').trim_end_matches('.');
    }
    f.write_str(text)
}

/// Writes `v` as `d.ddde±x` without trailing zeros in the mantissa.
fn write_exponent(f: &mut core::fmt::Formatter<'_>, v: f64) -> core::fmt::Result {
    let mut buffer = Buffer::default();
    let _ = core::fmt::write(&mut buffer, format_args!("{v:.3e}"));
    let text = buffer.as_str();
    let (mantissa, exponent) = text.split_once('e').unwrap_or((text, "0"));
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    write!(f, "{mantissa}e{exponent}")
}

/// A small stack buffer for formatting without allocation (`no_std`).
struct Buffer {
    bytes: [u8; 40],
    len: usize,
}

impl Default for Buffer {
    fn default() -> Self {
        Self {
            bytes: [0; 40],
            len: 0,
        }
    }
}

impl Buffer {
    fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl core::fmt::Write for Buffer {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        let end = self.len + s.len();
        if end > self.bytes.len() {
            return Err(core::fmt::Error);
        }
        self.bytes[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

impl InvalidValue {
    /// A value `value` named `name` that broke `rule`.
    #[must_use]
    pub const fn new(name: &'static str, rule: &'static str, value: f64) -> Self {
        Self { name, rule, value }
    }
}

/// Whether every one of `values` is finite, in one sum: x − x is 0 for a finite x and NaN
/// for ±∞ and NaN, so the sum of the differences is 0 exactly when all are finite.
#[inline]
#[allow(clippy::eq_op, reason = "x − x is the test: 0 or NaN")]
pub(crate) fn all_finite(values: impl IntoIterator<Item = f64>) -> bool {
    values.into_iter().fold(0.0, |sum, x| sum + (x - x)) == 0.0
}

/// `value` must be finite.
///
/// # Errors
/// [`InvalidValue`] naming `name` if `value` is NaN or infinite.
pub fn check_finite(name: &'static str, value: f64) -> Result<f64, InvalidValue> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(InvalidValue::new(name, "finite", value))
    }
}

/// `value` must be finite and > 0; `rule` is the message, e.g. `"> 0 s"`.
///
/// # Errors
/// [`InvalidValue`] naming `name` if `value` is not finite or not positive.
pub fn check_positive(
    name: &'static str,
    rule: &'static str,
    value: f64,
) -> Result<f64, InvalidValue> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(InvalidValue::new(name, rule, value))
    }
}

/// `value` must be finite and ≥ 0; `rule` is the message, e.g. `">= 0 s"`.
///
/// # Errors
/// [`InvalidValue`] naming `name` if `value` is not finite or negative.
pub fn check_non_negative(
    name: &'static str,
    rule: &'static str,
    value: f64,
) -> Result<f64, InvalidValue> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(InvalidValue::new(name, rule, value))
    }
}

/// `value` must be ≤ `max` (checked after the sign rule: the bound of magnitudes for which
/// the arithmetic still means something); `rule` is the message, e.g. `"<= 1e6 s"`.
///
/// # Errors
/// [`InvalidValue`] naming `name` if `value` is above `max` or NaN.
pub fn check_at_most(
    name: &'static str,
    rule: &'static str,
    value: f64,
    max: f64,
) -> Result<f64, InvalidValue> {
    if value <= max {
        Ok(value)
    } else {
        Err(InvalidValue::new(name, rule, value))
    }
}

/// `value` must be ≥ `min` (see [`check_at_most`]).
///
/// # Errors
/// [`InvalidValue`] naming `name` if `value` is below `min` or NaN.
pub fn check_at_least(
    name: &'static str,
    rule: &'static str,
    value: f64,
    min: f64,
) -> Result<f64, InvalidValue> {
    if value >= min {
        Ok(value)
    } else {
        Err(InvalidValue::new(name, rule, value))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_value_and_the_rule() {
        let err = check_positive("t_ab", "> 0 s", -0.07).unwrap_err();
        assert_eq!(err.to_string(), "t_ab must be > 0 s, got -0.07");
        let huge = InvalidValue::new("x", "<= 1", 1e300);
        assert_eq!(huge.to_string(), "x must be <= 1, got 1e300");
        for (v, text) in [
            (0.0, "0"),
            (42.0, "42"),
            (2.5e-9, "2.5e-9"),
            (-1.5e20, "-1.5e20"),
        ] {
            assert_eq!(Readable(v).to_string(), text);
        }
        assert_eq!(Readable(f64::NAN).to_string(), "NaN");
        for (v, text) in [
            (2.4000000000009504e16, "2.4e16"),
            (32172089.65, "3.217e7"),
            (230008971.0, "2.3e8"),
            (13406.0, "13406"),
            (0.0123456, "0.01235"),
            (600.0, "600"),
            (-1.5e-9, "-1.5e-9"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Approx(v).to_string(), text);
        }
        assert!(check_positive("t_ab", "> 0 s", f64::NAN).is_err());
        assert!(check_finite("x", f64::INFINITY).is_err());
        assert_eq!(check_non_negative("t_b", ">= 0 s", 0.0), Ok(0.0));
    }
}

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

impl InvalidValue {
    /// A value `value` named `name` that broke `rule`.
    #[must_use]
    pub const fn new(name: &'static str, rule: &'static str, value: f64) -> Self {
        Self { name, rule, value }
    }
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
        assert!(check_positive("t_ab", "> 0 s", f64::NAN).is_err());
        assert!(check_finite("x", f64::INFINITY).is_err());
        assert_eq!(check_non_negative("t_b", ">= 0 s", 0.0), Ok(0.0));
    }
}

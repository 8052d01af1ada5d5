//! The shared validation error: which value was wrong and which rule it broke.
//!
//! Every module validates its inputs with the `check_*` functions here before any
//! computation, so that all messages read alike: `t_ab must be > 0 s, got -0.07`.

/// A value that broke a rule, e.g. `t_ab must be > 0 s, got -0.07`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} must be {rule}, got {value}")]
pub struct InvalidValue {
    /// The name of the value, as the user knows it (`t_ab`, `rotor_inertia`, ...).
    pub name: &'static str,
    /// The rule it broke, including the unit (`> 0 s`, `finite`, ...).
    pub rule: &'static str,
    /// The offending value.
    pub value: f64,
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
        assert!(check_positive("t_ab", "> 0 s", f64::NAN).is_err());
        assert!(check_finite("x", f64::INFINITY).is_err());
        assert_eq!(check_non_negative("t_b", ">= 0 s", 0.0), Ok(0.0));
    }
}

//! Friction on the motor shaft: a position-dependent Coulomb part and a viscous part, the
//! two the friction map of §4.4 of Bäckström (2014) separates (reference in
//! [`crate::identify`]).
//!
//! T_f(θ, θ̇) = c(θ) tanh(θ̇ / ω_s) + v θ̇, with c(θ) = c₀ + c₁ sin(2π θ / P + φ): a mean
//! Coulomb torque c₀ with a ripple c₁ of period P (gear teeth, bearing races, seals),
//! smoothed by tanh around zero speed so that the plant's RK4 integration stays smooth (the
//! smoothing speed ω_s is small against any speed a test runs at).

use crate::error::{InvalidValue, check_finite, check_non_negative, check_positive};
use crate::math::{sin, tanh};
use core::f64::consts::PI;

/// Coulomb and viscous friction on the motor shaft (SI units); all zero is no friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Mean Coulomb torque c₀ [N·m], ≥ 0.
    pub coulomb: f64,
    /// Amplitude c₁ of the position-dependent ripple of the Coulomb torque [N·m], ≥ 0 and
    /// ≤ c₀ (a Coulomb torque never helps the motion).
    pub ripple: f64,
    /// Period P of the ripple in motor angle \[rad\], > 0.
    pub ripple_period: f64,
    /// Phase φ of the ripple \[rad\].
    pub ripple_phase: f64,
    /// Viscous coefficient v [N·m·s/rad], ≥ 0.
    pub viscous: f64,
    /// Smoothing speed ω_s of the sign function [rad/s], > 0.
    pub smoothing_speed: f64,
}

impl Friction {
    /// No friction at all.
    pub const NONE: Self = Self {
        coulomb: 0.0,
        ripple: 0.0,
        ripple_period: 2.0 * PI,
        ripple_phase: 0.0,
        viscous: 0.0,
        smoothing_speed: 0.01,
    };

    /// Checks every field.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_non_negative("coulomb", ">= 0 N·m", self.coulomb)?;
        check_non_negative("ripple", ">= 0 N·m", self.ripple)?;
        if self.ripple > self.coulomb {
            return Err(InvalidValue::new(
                "ripple",
                "<= coulomb N·m (the Coulomb torque must not change sign)",
                self.ripple,
            ));
        }
        check_positive("ripple_period", "> 0 rad", self.ripple_period)?;
        check_finite("ripple_phase", self.ripple_phase)?;
        check_non_negative("viscous", ">= 0 N·m·s/rad", self.viscous)?;
        check_positive("smoothing_speed", "> 0 rad/s", self.smoothing_speed)?;
        Ok(())
    }

    /// The Coulomb torque c(θ) at motor angle `theta` \[rad\] [N·m].
    #[must_use]
    pub fn coulomb_at(&self, theta: f64) -> f64 {
        self.coulomb + self.ripple * sin(2.0 * PI * theta / self.ripple_period + self.ripple_phase)
    }

    /// The friction torque T_f(θ, θ̇) opposing the motion at `theta` \[rad\] and `speed`
    /// [rad/s] [N·m].
    #[must_use]
    pub fn torque(&self, theta: f64, speed: f64) -> f64 {
        self.coulomb_at(theta) * tanh(speed / self.smoothing_speed) + self.viscous * speed
    }

    /// The largest slope ∂T_f/∂θ̇ [N·m·s/rad] (at zero speed): what the integrator must
    /// resolve.
    #[must_use]
    pub fn max_speed_slope(&self) -> f64 {
        (self.coulomb + self.ripple) / self.smoothing_speed + self.viscous
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposes_the_motion_and_validates() {
        let f = Friction {
            coulomb: 0.2,
            ripple: 0.05,
            ripple_period: 0.1,
            ripple_phase: 0.0,
            viscous: 0.3,
            smoothing_speed: 0.01,
        };
        assert!(f.validate().is_ok());
        // Far from zero speed: c(θ) sign(θ̇) + v θ̇.
        let theta = 0.025; // a quarter period: the ripple is at its crest
        assert!((f.coulomb_at(theta) - 0.25).abs() < 1e-15);
        assert!((f.torque(theta, 1.0) - 0.55).abs() < 1e-12);
        assert!((f.torque(theta, -1.0) + 0.55).abs() < 1e-12);
        assert_eq!(f.torque(theta, 0.0), 0.0);
        assert_eq!(Friction::NONE.torque(1.0, 5.0), 0.0);
        let bad = Friction { ripple: 0.3, ..f };
        assert_eq!(bad.validate().unwrap_err().name, "ripple");
        let bad = Friction {
            smoothing_speed: 0.0,
            ..f
        };
        assert_eq!(bad.validate().unwrap_err().name, "smoothing_speed");
    }
}

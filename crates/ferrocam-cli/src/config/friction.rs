//! `[friction]`: Coulomb and viscous friction on the simulated motor shaft (off by default:
//! every key 0).
//!
//! T_f = c(θ) tanh(θ̇/ω_s) + v θ̇ with c(θ) = coulomb + ripple sin(2πθ/period + phase).

use ferrocam::sim::Friction;
use serde::Deserialize;

/// `[friction]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionSection {
    /// Mean Coulomb torque c₀ [N·m]. Default 0.
    pub coulomb: f64,
    /// Amplitude of the Coulomb torque's position ripple [N·m], ≤ `coulomb`. Default 0.
    pub ripple: f64,
    /// Period of the ripple in motor angle [°]. Default 360.
    pub ripple_period_deg: f64,
    /// Phase of the ripple [°]. Default 0.
    pub ripple_phase_deg: f64,
    /// Viscous coefficient v [N·m·s/rad]. Default 0.
    pub viscous: f64,
    /// Smoothing speed ω_s of the sign function [rad/s]. Default 0.01.
    pub smoothing_speed: f64,
}

impl Default for FrictionSection {
    fn default() -> Self {
        let none = Friction::NONE;
        Self {
            coulomb: 0.0,
            ripple: 0.0,
            ripple_period_deg: none.ripple_period.to_degrees(),
            ripple_phase_deg: 0.0,
            viscous: 0.0,
            smoothing_speed: none.smoothing_speed,
        }
    }
}

impl FrictionSection {
    /// The friction, `None` when every torque key is 0 (the plant then runs exactly as
    /// without the section).
    ///
    /// # Errors
    /// A key out of range, named as in the file.
    pub fn to_friction(&self) -> Result<Option<Friction>, ferrocam::InvalidValue> {
        if self.coulomb == 0.0 && self.ripple == 0.0 && self.viscous == 0.0 {
            return Ok(None);
        }
        let f = Friction {
            coulomb: self.coulomb,
            ripple: self.ripple,
            ripple_period: self.ripple_period_deg.to_radians(),
            ripple_phase: self.ripple_phase_deg.to_radians(),
            viscous: self.viscous,
            smoothing_speed: self.smoothing_speed,
        };
        f.validate().map_err(|e| match e.name {
            "ripple_period" => {
                ferrocam::InvalidValue::new("ripple_period_deg", "> 0°", self.ripple_period_deg)
            }
            "ripple_phase" => {
                ferrocam::InvalidValue::new("ripple_phase_deg", "finite", self.ripple_phase_deg)
            }
            _ => e,
        })?;
        Ok(Some(f))
    }
}

//! `[axis]`: the servo motor, its drive and the coupling to the load.

use ferrocam::machine::Axis;
use ferrocam::reference;
use serde::Deserialize;

/// `[axis]` keys; defaults are the reference axis (the built-in reference mechanism).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AxisSection {
    /// Rotor inertia J_r [kg·m²]. Default 0.0032.
    pub rotor_inertia: f64,
    /// Peak motor torque [N·m]. Default 42.
    pub peak_torque: f64,
    /// Controller sample time t_s \[s\]; also the step of exported cam tables. Default 0.00025.
    pub sample_time: f64,
    /// Coupling stiffness k of the two-mass model [N·m/rad]. Default 4220.
    pub stiffness: f64,
    /// Coupling damping b of the two-mass model [N·m·s/rad]. Default 0.4.
    pub damping: f64,
}

impl Default for AxisSection {
    fn default() -> Self {
        let a = reference::axis();
        Self {
            rotor_inertia: a.rotor_inertia,
            peak_torque: a.peak_torque,
            sample_time: a.sample_time,
            stiffness: a.stiffness,
            damping: a.damping,
        }
    }
}

impl AxisSection {
    /// The validated axis.
    ///
    /// # Errors
    /// The first key that is not finite or out of range, named as in the file.
    pub fn to_axis(&self) -> Result<Axis, ferrocam::InvalidValue> {
        let axis = Axis {
            rotor_inertia: self.rotor_inertia,
            peak_torque: self.peak_torque,
            sample_time: self.sample_time,
            stiffness: self.stiffness,
            damping: self.damping,
        };
        axis.validate()?;
        Ok(axis)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn defaults_are_the_reference_axis() {
        assert_eq!(
            super::AxisSection::default().to_axis(),
            Ok(ferrocam::reference::axis())
        );
    }
}

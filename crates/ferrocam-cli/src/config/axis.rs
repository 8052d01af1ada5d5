//! `[axis]`: the servo motor, its drive and the coupling to the load.

use ferrocam::machine::Axis;

use super::drive::MotorSection;
use ferrocam::reference;
use serde::Deserialize;

/// `[axis]` keys; defaults are the reference axis (the built-in reference mechanism).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct AxisSection {
    /// Rotor inertia J_r [kg·m²]. Default 0.0032 (or `[motor] rotor_inertia`; giving both
    /// is an error).
    pub rotor_inertia: Option<f64>,
    /// Peak motor torque [N·m]. Default 42 (or `[motor] peak_torque`; giving both is an
    /// error).
    pub peak_torque: Option<f64>,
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
            rotor_inertia: None,
            peak_torque: None,
            sample_time: a.sample_time,
            stiffness: a.stiffness,
            damping: a.damping,
        }
    }
}

impl AxisSection {
    /// The validated axis; `motor` (from `[motor]`) gives the rotor inertia and peak torque
    /// when present.
    ///
    /// # Errors
    /// The first key that is not finite or out of range, named as in the file, or
    /// `rotor_inertia`/`peak_torque` given both here and in `[motor]`.
    pub fn to_axis(&self, motor: Option<&MotorSection>) -> anyhow::Result<Axis> {
        let reference = reference::axis();
        let (rotor_inertia, peak_torque) = match motor {
            Some(m) => {
                for (key, given) in [
                    ("rotor_inertia", self.rotor_inertia),
                    ("peak_torque", self.peak_torque),
                ] {
                    anyhow::ensure!(
                        given.is_none(),
                        "key `{key}` is given in both [axis] and [motor]; keep it in [motor]"
                    );
                }
                (m.rotor_inertia, m.peak_torque)
            }
            None => (
                self.rotor_inertia.unwrap_or(reference.rotor_inertia),
                self.peak_torque.unwrap_or(reference.peak_torque),
            ),
        };
        let axis = Axis {
            rotor_inertia,
            peak_torque,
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
            super::AxisSection::default().to_axis(None).unwrap(),
            ferrocam::reference::axis()
        );
    }
}

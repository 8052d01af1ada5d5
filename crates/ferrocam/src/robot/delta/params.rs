//! The parameters of a delta robot and the built-in reference robot.

use crate::error::{InvalidValue, check_finite, check_non_negative, check_positive};

/// Acceleration of gravity g \[m/s²\], along −y.
pub const GRAVITY: f64 = 9.81;

/// Geometry, masses and drives of a delta robot with three identical arms (SI units).
///
/// The names are the symbols of Bäckström (2014), §2.2: r0 … r3 and β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaParameters {
    /// r0: distance from the origin (centre of the base) to each upper-arm axis \[m\], > 0.
    pub r0: f64,
    /// r1: distance from an upper-arm axis to its elbow \[m\], > 0.
    pub r1: f64,
    /// r2: length of a lower arm (a parallel link), elbow to plate \[m\], > 0.
    pub r2: f64,
    /// r3: distance from the plate centre to each lower-arm attachment \[m\], ≥ 0.
    pub r3: f64,
    /// β: angle between the upper arm and the line from its axis to its elbow \[rad\]; the
    /// axis–elbow line is at θ + β. Finite, |β| < π.
    pub beta: f64,
    /// Inertia of one upper arm about its axis, arm side: the arm, the gearbox and the
    /// motor rotor reflected through the gear \[kg·m²\], ≥ 0.
    pub upper_inertia: f64,
    /// Mass of one upper arm \[kg\], ≥ 0; only its weight enters (its inertia is in
    /// `upper_inertia`).
    pub upper_mass: f64,
    /// Distance of the upper arm's centre of mass from its axis, along the axis–elbow
    /// line \[m\] (negative: behind the axis, a counterweight). Finite.
    pub upper_com: f64,
    /// Mass of one lower arm (both parallel links together) \[kg\], ≥ 0; its centre of mass
    /// is at the middle.
    pub lower_mass: f64,
    /// Inertia of one lower arm (both links) about its centre of mass, perpendicular to
    /// the links \[kg·m²\]; none about the links' own axis. 0 ≤ I ≤ m r2²/4.
    pub lower_inertia: f64,
    /// Mass of the travelling plate \[kg\], ≥ 0; it translates only.
    pub plate_mass: f64,
    /// Payload carried by the plate \[kg\], ≥ 0.
    pub payload_mass: f64,
    /// Gear ratio G of each drive: motor angle = G θ, motor torque = τ / G; > 0.
    pub gear: f64,
    /// Peak motor torque, motor side \[N·m\], > 0.
    pub motor_peak_torque: f64,
    /// Largest rate of change of the motor torque, motor side \[N·m/s\], > 0.
    pub motor_torque_rate: f64,
    /// Largest motor speed, motor side \[rad/s\], > 0.
    pub motor_max_speed: f64,
}

impl DeltaParameters {
    /// The built-in reference robot, an ABB IRB 340 type delta robot. From Bäckström
    /// (2014): the upper-arm inertia 0.22 kg·m² (measured, §4.3), the lower arm's mass
    /// 2 × 0.085 kg and inertia 2 × 0.00961 kg·m² (measured, §4.1) and the gear 33
    /// (§4.4). Plausible fill-ins (the source gives no geometry or other masses):
    /// r0 = 0.2 m, r1 = 0.35 m, r2 = 0.8 m, r3 = 0.05 m, β = 0, upper-arm mass 0.6 kg at
    /// 0.15 m, plate 0.4 kg, payload 0.5 kg, motor 3 N·m peak, 2000 N·m/s, 3000 rpm.
    #[must_use]
    pub const fn reference() -> Self {
        Self {
            r0: 0.200,
            r1: 0.350,
            r2: 0.800,
            r3: 0.050,
            beta: 0.0,
            upper_inertia: 0.22,
            upper_mass: 0.60,
            upper_com: 0.15,
            lower_mass: 0.170,
            lower_inertia: 0.01922,
            plate_mass: 0.40,
            payload_mass: 0.50,
            gear: 33.0,
            motor_peak_torque: 3.0,
            motor_torque_rate: 2000.0,
            motor_max_speed: 100.0 * core::f64::consts::PI,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first field that is not finite or out of its range (see
    /// the fields), or `r2` if the lower arms are too short to reach below the centre
    /// (r2 must be > |r0 − r3| − r1).
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("r0", "> 0 m", self.r0)?;
        check_positive("r1", "> 0 m", self.r1)?;
        check_positive("r2", "> 0 m", self.r2)?;
        check_non_negative("r3", ">= 0 m", self.r3)?;
        if check_finite("beta", self.beta)?.abs() >= core::f64::consts::PI {
            return Err(InvalidValue::new("beta", "in (-π, π) rad", self.beta));
        }
        if self.r2 <= (self.r0 - self.r3).abs() - self.r1 {
            return Err(InvalidValue::new(
                "r2",
                "> |r0 - r3| - r1 m (the arms must reach below the centre)",
                self.r2,
            ));
        }
        check_non_negative("upper_inertia", ">= 0 kg·m²", self.upper_inertia)?;
        check_non_negative("upper_mass", ">= 0 kg", self.upper_mass)?;
        check_finite("upper_com", self.upper_com)?;
        check_non_negative("lower_mass", ">= 0 kg", self.lower_mass)?;
        check_non_negative("lower_inertia", ">= 0 kg·m²", self.lower_inertia)?;
        if self.lower_inertia > self.lower_mass * self.r2 * self.r2 / 4.0 {
            return Err(InvalidValue::new(
                "lower_inertia",
                "<= lower_mass·r2²/4 kg·m² (no mass beyond the link ends)",
                self.lower_inertia,
            ));
        }
        check_non_negative("plate_mass", ">= 0 kg", self.plate_mass)?;
        check_non_negative("payload_mass", ">= 0 kg", self.payload_mass)?;
        check_positive("gear", "> 0", self.gear)?;
        check_positive("motor_peak_torque", "> 0 N·m", self.motor_peak_torque)?;
        check_positive("motor_torque_rate", "> 0 N·m/s", self.motor_torque_rate)?;
        check_positive("motor_max_speed", "> 0 rad/s", self.motor_max_speed)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::DeltaParameters;

    #[test]
    fn the_reference_is_valid_and_each_bad_field_is_named() {
        let reference = DeltaParameters::reference();
        assert_eq!(reference.validate(), Ok(()));
        type Spoil = fn(&mut DeltaParameters);
        let cases: [(Spoil, &str); 8] = [
            (|p| p.r0 = -0.2, "r0 must be > 0 m, got -0.2"),
            (|p| p.r2 = f64::NAN, "r2 must be > 0 m, got NaN"),
            (|p| p.r3 = -1e-3, "r3 must be >= 0 m, got -0.001"),
            (|p| p.beta = 4.0, "beta must be in (-π, π) rad, got 4"),
            (
                |p| p.r0 = 2.0,
                "r2 must be > |r0 - r3| - r1 m (the arms must reach below the centre), got 0.8",
            ),
            (
                |p| p.upper_com = f64::INFINITY,
                "upper_com must be finite, got inf",
            ),
            (
                |p| p.lower_inertia = 0.03,
                "lower_inertia must be <= lower_mass·r2²/4 kg·m² (no mass beyond the link ends), got 0.03",
            ),
            (|p| p.gear = 0.0, "gear must be > 0, got 0"),
        ];
        for (spoil, message) in cases {
            let mut p = reference;
            spoil(&mut p);
            assert_eq!(p.validate().unwrap_err().to_string(), message);
        }
    }
}

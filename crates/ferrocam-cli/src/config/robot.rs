//! `[robot]`: a delta robot for the `ferrocam delta` commands.
//!
//! Unlike the other sections every key is required, so that a robot is always described
//! completely; without a `[robot]` section the commands use the built-in reference robot
//! ([`ferrocam::robot::delta::DeltaParameters::reference`]). SI units; the motor figures
//! are on the motor side of the gear.
//!
//! ```toml
//! [robot]
//! r0 = 0.2
//! r1 = 0.35
//! r2 = 0.8
//! r3 = 0.05
//! beta_deg = 0.0
//! upper_inertia = 0.22
//! upper_mass = 0.6
//! upper_com = 0.15
//! lower_mass = 0.17
//! lower_inertia = 0.01922
//! plate_mass = 0.4
//! payload_mass = 0.5
//! gear = 33.0
//! motor_peak_torque = 3.0
//! motor_torque_rate = 2000.0
//! motor_max_speed_rpm = 3000.0
//! ```

use ferrocam::InvalidValue;
use ferrocam::error::{check_finite, check_positive};
use ferrocam::robot::delta::{DeltaError, DeltaParameters, DeltaRobot};
use serde::Deserialize;

/// `[robot]` keys, all required.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// Distance from the base centre to each upper-arm axis \[m\].
    pub r0: f64,
    /// Upper arm, axis to elbow \[m\].
    pub r1: f64,
    /// Lower arm (parallel link), elbow to plate \[m\].
    pub r2: f64,
    /// Plate centre to each lower-arm attachment \[m\].
    pub r3: f64,
    /// Angle between the upper arm and its axis–elbow line \[°\].
    pub beta_deg: f64,
    /// Upper arm's inertia about its axis, arm side, with gearbox and rotor reflected
    /// \[kg·m²\].
    pub upper_inertia: f64,
    /// Upper arm's mass \[kg\] (its weight).
    pub upper_mass: f64,
    /// Upper arm's centre of mass from the axis along the axis–elbow line \[m\].
    pub upper_com: f64,
    /// One lower arm (both links) \[kg\].
    pub lower_mass: f64,
    /// One lower arm's inertia about its centre, across the links \[kg·m²\].
    pub lower_inertia: f64,
    /// Travelling plate \[kg\].
    pub plate_mass: f64,
    /// Payload \[kg\].
    pub payload_mass: f64,
    /// Gear ratio G (motor angle = G θ).
    pub gear: f64,
    /// Peak motor torque \[N·m\], motor side.
    pub motor_peak_torque: f64,
    /// Motor torque rate limit \[N·m/s\], motor side.
    pub motor_torque_rate: f64,
    /// Motor speed limit \[rpm\], motor side.
    pub motor_max_speed_rpm: f64,
}

impl From<&DeltaParameters> for RobotSection {
    fn from(p: &DeltaParameters) -> Self {
        Self {
            r0: p.r0,
            r1: p.r1,
            r2: p.r2,
            r3: p.r3,
            beta_deg: p.beta.to_degrees(),
            upper_inertia: p.upper_inertia,
            upper_mass: p.upper_mass,
            upper_com: p.upper_com,
            lower_mass: p.lower_mass,
            lower_inertia: p.lower_inertia,
            plate_mass: p.plate_mass,
            payload_mass: p.payload_mass,
            gear: p.gear,
            motor_peak_torque: p.motor_peak_torque,
            motor_torque_rate: p.motor_torque_rate,
            motor_max_speed_rpm: p.motor_max_speed * 30.0 / std::f64::consts::PI,
        }
    }
}

impl RobotSection {
    /// The validated robot.
    ///
    /// # Errors
    /// The first key that is not finite or out of range, named as in the file.
    pub fn to_robot(&self) -> Result<DeltaRobot, DeltaError> {
        // The two keys converted here are checked under their own names.
        let beta_deg = check_finite("beta_deg", self.beta_deg)?;
        if beta_deg.abs() >= 180.0 {
            return Err(InvalidValue::new("beta_deg", "in (-180, 180) °", beta_deg).into());
        }
        let rpm = check_positive("motor_max_speed_rpm", "> 0 rpm", self.motor_max_speed_rpm)?;
        DeltaRobot::new(DeltaParameters {
            r0: self.r0,
            r1: self.r1,
            r2: self.r2,
            r3: self.r3,
            beta: beta_deg.to_radians(),
            upper_inertia: self.upper_inertia,
            upper_mass: self.upper_mass,
            upper_com: self.upper_com,
            lower_mass: self.lower_mass,
            lower_inertia: self.lower_inertia,
            plate_mass: self.plate_mass,
            payload_mass: self.payload_mass,
            gear: self.gear,
            motor_peak_torque: self.motor_peak_torque,
            motor_torque_rate: self.motor_torque_rate,
            motor_max_speed: rpm * std::f64::consts::PI / 30.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::RobotSection;
    use ferrocam::robot::delta::{DeltaParameters, DeltaRobot};

    #[test]
    fn the_reference_round_trips_and_converted_keys_keep_their_names() {
        let reference = DeltaParameters::reference();
        let section = RobotSection::from(&reference);
        let robot = section.to_robot().unwrap();
        let p = robot.parameters();
        assert!((p.motor_max_speed - reference.motor_max_speed).abs() < 1e-12);
        assert_eq!(
            DeltaRobot::new(DeltaParameters {
                motor_max_speed: reference.motor_max_speed,
                ..*p
            })
            .unwrap(),
            DeltaRobot::reference()
        );
        let bad = RobotSection {
            beta_deg: 190.0,
            ..section.clone()
        };
        assert_eq!(
            bad.to_robot().unwrap_err().to_string(),
            "beta_deg must be in (-180, 180) °, got 190"
        );
        let bad = RobotSection {
            motor_max_speed_rpm: -1.0,
            ..section.clone()
        };
        assert_eq!(
            bad.to_robot().unwrap_err().to_string(),
            "motor_max_speed_rpm must be > 0 rpm, got -1"
        );
        let bad = RobotSection { r1: 0.0, ..section };
        assert_eq!(
            bad.to_robot().unwrap_err().to_string(),
            "r1 must be > 0 m, got 0"
        );
    }
}

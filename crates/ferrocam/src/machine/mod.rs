//! The plain data of a machine axis — motor, gear, coupling, drive — and its point-to-point
//! cycle, validated once.

mod gear;
mod motor;

pub use gear::{Gear, Reflected};
pub use motor::{CurveError, MAX_CURVE_POINTS, Motor, TorqueSpeedCurve};

use crate::error::{
    InvalidValue, check_at_least, check_at_most, check_non_negative, check_positive,
};

/// The servo axis: motor, coupling and drive (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// Rotor inertia J_r [kg·m²].
    pub rotor_inertia: f64,
    /// Peak motor torque [N·m]; the drive saturates there.
    pub peak_torque: f64,
    /// Controller sample time t_s \[s\].
    pub sample_time: f64,
    /// Coupling stiffness k between rotor and load [N·m/rad] (two-mass model, eq. 1).
    pub stiffness: f64,
    /// Coupling damping b [N·m·s/rad] (two-mass model, eq. 1).
    pub damping: f64,
}

impl Axis {
    /// Checks every field.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first field that is not finite or out of range:
    /// J_r, peak torque, t_s and k must be > 0, b ≥ 0, and each within the magnitudes
    /// for which the arithmetic means something — wide enough for any servo axis from a
    /// micro drive to a press, narrow enough that torques J θ̈ and the simulator's sample
    /// counts stay far from overflow and underflow: J_r 1e-9 to 1e4 kg·m², peak torque
    /// 1e-6 to 1e7 N·m, t_s 1 µs to 1 s, k ≤ 1e12 N·m/rad, b ≤ 1e9 N·m·s/rad.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("rotor_inertia", "> 0 kg·m²", self.rotor_inertia)?;
        check_at_least("rotor_inertia", ">= 1e-9 kg·m²", self.rotor_inertia, 1e-9)?;
        check_at_most("rotor_inertia", "<= 1e4 kg·m²", self.rotor_inertia, 1e4)?;
        check_positive("peak_torque", "> 0 N·m", self.peak_torque)?;
        check_at_least("peak_torque", ">= 1e-6 N·m", self.peak_torque, 1e-6)?;
        check_at_most("peak_torque", "<= 1e7 N·m", self.peak_torque, 1e7)?;
        check_positive("sample_time", "> 0 s", self.sample_time)?;
        check_at_least("sample_time", ">= 1e-6 s", self.sample_time, 1e-6)?;
        check_at_most("sample_time", "<= 1 s", self.sample_time, 1.0)?;
        check_positive("stiffness", "> 0 N·m/rad", self.stiffness)?;
        check_at_most("stiffness", "<= 1e12 N·m/rad", self.stiffness, 1e12)?;
        check_non_negative("damping", ">= 0 N·m·s/rad", self.damping)?;
        check_at_most("damping", "<= 1e9 N·m·s/rad", self.damping, 1e9)?;
        Ok(())
    }
}

/// The fewest controller periods a movement may span ([`CycleTimes::check_sampling`]).
pub const MIN_SAMPLES_PER_MOVEMENT: u32 = 10;

/// A point-to-point cycle: A→B in `t_ab`, rest in B for `t_b`, B→A in `t_ba`, rest in A
/// for `t_a` (Vanbecelaere et al. 2022, §4.2, Fig. 12).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleTimes {
    /// Stroke Δθ from A to B \[rad\], > 0.
    pub stroke: f64,
    /// Duration of the forward movement A→B \[s\].
    pub t_ab: f64,
    /// Rest in B \[s\].
    pub t_b: f64,
    /// Duration of the backward movement B→A \[s\].
    pub t_ba: f64,
    /// Rest in A \[s\].
    pub t_a: f64,
}

impl CycleTimes {
    /// Checks every field: stroke, t_ab and t_ba > 0; rests ≥ 0; all finite and within
    /// the magnitudes the arithmetic is meaningful for: stroke 1e-6 to 2e4 rad, times up to
    /// 1e6 s (the lower bound of a movement time is [`CycleTimes::check_sampling`]'s).
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first offending field.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("stroke", "> 0 rad", self.stroke)?;
        check_at_least("stroke", ">= 1e-6 rad", self.stroke, 1e-6)?;
        check_at_most("stroke", "<= 2e4 rad", self.stroke, 2e4)?;
        check_positive("t_ab", "> 0 s", self.t_ab)?;
        check_at_most("t_ab", "<= 1e6 s", self.t_ab, 1e6)?;
        check_non_negative("t_b", ">= 0 s", self.t_b)?;
        check_at_most("t_b", "<= 1e6 s", self.t_b, 1e6)?;
        check_positive("t_ba", "> 0 s", self.t_ba)?;
        check_at_most("t_ba", "<= 1e6 s", self.t_ba, 1e6)?;
        check_non_negative("t_a", ">= 0 s", self.t_a)?;
        check_at_most("t_a", "<= 1e6 s", self.t_a, 1e6)?;
        Ok(())
    }

    /// Checks that each movement spans at least [`MIN_SAMPLES_PER_MOVEMENT`] controller
    /// periods of `sample_time` \[s\]: with fewer, a cam table or a sampled set-point cannot
    /// represent the profile, and the controller cannot follow it.
    ///
    /// # Errors
    /// [`InvalidValue`] naming `t_ab` or `t_ba`, or `sample_time` if it is not > 0.
    pub fn check_sampling(&self, sample_time: f64) -> Result<(), InvalidValue> {
        check_positive("sample_time", "> 0 s", sample_time)?;
        let min = f64::from(MIN_SAMPLES_PER_MOVEMENT) * sample_time;
        if self.t_ab < min {
            return Err(InvalidValue::new(
                "t_ab",
                ">= 10 × sample_time s",
                self.t_ab,
            ));
        }
        if self.t_ba < min {
            return Err(InvalidValue::new(
                "t_ba",
                ">= 10 × sample_time s",
                self.t_ba,
            ));
        }
        Ok(())
    }

    /// Length of the whole cycle t_AB + t_B + t_BA + t_A \[s\].
    #[must_use]
    pub fn period(&self) -> f64 {
        self.t_ab + self.t_b + self.t_ba + self.t_a
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn names_the_bad_field() {
        let mut c = crate::reference::cycle();
        assert!(c.validate().is_ok());
        c.t_ab = -0.07;
        assert_eq!(
            c.validate().unwrap_err().to_string(),
            "t_ab must be > 0 s, got -0.07"
        );
        c.t_ab = f64::NAN;
        assert!(c.validate().is_err());
        let c = crate::reference::cycle();
        assert!(c.check_sampling(0.25e-3).is_ok());
        assert_eq!(
            c.check_sampling(0.006).unwrap_err().to_string(),
            "t_ba must be >= 10 × sample_time s, got 0.0575"
        );
        assert_eq!(c.check_sampling(0.008).unwrap_err().name, "t_ab");
        assert!(c.check_sampling(0.0).is_err());
        let mut a = crate::reference::axis();
        assert!(a.validate().is_ok());
        a.stiffness = -1.0;
        assert_eq!(a.validate().unwrap_err().name, "stiffness");
    }
}

//! The motor: rotor inertia, peak and rated torque, speed limit and the torque–speed curve.

use crate::error::{InvalidValue, check_non_negative, check_positive};

/// Most points of a [`TorqueSpeedCurve`] (fixed-size storage).
pub const MAX_CURVE_POINTS: usize = 16;

/// The peak torque a motor and its drive deliver against speed: points (speed [rad/s],
/// torque [N·m]) joined by straight lines, held flat before the first and after the last
/// point. Empty: flat at the motor's peak torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueSpeedCurve {
    points: [(f64, f64); MAX_CURVE_POINTS],
    len: usize,
}

/// Why a torque–speed curve was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// More than [`MAX_CURVE_POINTS`] points.
    #[error("a torque-speed curve has at most {MAX_CURVE_POINTS} points, got {0}")]
    TooManyPoints(usize),
    /// A point's value broke its rule.
    #[error("torque-speed curve point {index}: {source}")]
    Point {
        /// 0-based index of the point.
        index: usize,
        /// The rule it broke.
        source: InvalidValue,
    },
}

impl TorqueSpeedCurve {
    /// The flat curve (no points).
    pub const FLAT: Self = Self {
        points: [(0.0, 0.0); MAX_CURVE_POINTS],
        len: 0,
    };

    /// A curve through `points` (speed [rad/s] ≥ 0 and strictly increasing, torque > 0).
    ///
    /// # Errors
    /// [`CurveError`] naming the point and the rule it broke.
    pub fn new(points: &[(f64, f64)]) -> Result<Self, CurveError> {
        if points.len() > MAX_CURVE_POINTS {
            return Err(CurveError::TooManyPoints(points.len()));
        }
        let mut curve = Self::FLAT;
        let mut last = f64::NEG_INFINITY;
        for (index, &(speed, torque)) in points.iter().enumerate() {
            let point = |source| CurveError::Point { index, source };
            check_non_negative("speed", ">= 0 rad/s", speed).map_err(point)?;
            if speed <= last {
                return Err(point(InvalidValue::new(
                    "speed",
                    "above the previous point's",
                    speed,
                )));
            }
            check_positive("torque", "> 0 N·m", torque).map_err(point)?;
            last = speed;
            curve.points[index] = (speed, torque);
        }
        curve.len = points.len();
        Ok(curve)
    }

    /// The points (speed [rad/s], torque [N·m]).
    #[must_use]
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points[..self.len]
    }

    /// The curve's torque [N·m] and its slope [N·m·s/rad] at `speed` ≥ 0 \[rad/s\], or
    /// `flat` and 0 for the flat curve.
    #[must_use]
    pub fn torque_at(&self, speed: f64, flat: f64) -> (f64, f64) {
        let points = self.points();
        let (Some(first), Some(last)) = (points.first(), points.last()) else {
            return (flat, 0.0);
        };
        if speed <= first.0 {
            return (first.1, 0.0);
        }
        if speed >= last.0 {
            return (last.1, 0.0);
        }
        let i = points.partition_point(|p| p.0 <= speed).max(1);
        let ((s0, t0), (s1, t1)) = (points[i - 1], points[i]);
        let slope = (t1 - t0) / (s1 - s0);
        (t0 + slope * (speed - s0), slope)
    }
}

/// A servo motor with its drive (SI units).
///
/// ```
/// use ferrocam::sizing::{Motor, TorqueSpeedCurve};
/// let curve = TorqueSpeedCurve::new(&[(0.0, 42.0), (200.0, 42.0), (314.0, 30.0)])?;
/// let motor = Motor::new(0.0032, 42.0, 14.0, 314.0)?.with_curve(curve)?;
/// assert_eq!(motor.peak_torque_at(100.0), 42.0);
/// assert!((motor.peak_torque_at(257.0) - 36.0).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Rotor inertia J_r [kg·m²].
    pub rotor_inertia: f64,
    /// Peak torque T_peak [N·m] (at standstill; the curve may lower it with speed).
    pub peak_torque: f64,
    /// Rated (continuous, S1) torque T_rated [N·m]: the RMS torque the motor carries
    /// thermally.
    pub rated_torque: f64,
    /// Speed limit ω_max \[rad/s\].
    pub max_speed: f64,
    /// Peak torque against speed; [`TorqueSpeedCurve::FLAT`] for T_peak at every speed.
    pub curve: TorqueSpeedCurve,
}

impl Motor {
    /// A motor with a flat torque–speed curve.
    ///
    /// # Errors
    /// As [`Motor::validate`].
    pub fn new(
        rotor_inertia: f64,
        peak_torque: f64,
        rated_torque: f64,
        max_speed: f64,
    ) -> Result<Self, InvalidValue> {
        let motor = Self {
            rotor_inertia,
            peak_torque,
            rated_torque,
            max_speed,
            curve: TorqueSpeedCurve::FLAT,
        };
        motor.validate()?;
        Ok(motor)
    }

    /// The same motor with `curve`.
    ///
    /// # Errors
    /// [`InvalidValue`] naming `curve` if a point's torque exceeds the peak torque (the curve
    /// may only lower it).
    pub fn with_curve(mut self, curve: TorqueSpeedCurve) -> Result<Self, InvalidValue> {
        for &(_, torque) in curve.points() {
            if torque > self.peak_torque {
                return Err(InvalidValue::new("curve", "<= peak_torque N·m", torque));
            }
        }
        self.curve = curve;
        Ok(self)
    }

    /// Checks J_r, T_peak, T_rated and ω_max > 0 (finite) and T_rated ≤ T_peak.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first offending field.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("rotor_inertia", "> 0 kg·m²", self.rotor_inertia)?;
        check_positive("peak_torque", "> 0 N·m", self.peak_torque)?;
        check_positive("rated_torque", "> 0 N·m", self.rated_torque)?;
        if self.rated_torque > self.peak_torque {
            return Err(InvalidValue::new(
                "rated_torque",
                "<= peak_torque N·m",
                self.rated_torque,
            ));
        }
        check_positive("max_speed", "> 0 rad/s", self.max_speed)?;
        Ok(())
    }

    /// Peak torque [N·m] available at `speed` \[rad/s\] (either sign).
    #[must_use]
    pub fn peak_torque_at(&self, speed: f64) -> f64 {
        self.curve.torque_at(speed.abs(), self.peak_torque).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_interpolates_and_holds() {
        let c = TorqueSpeedCurve::new(&[(10.0, 5.0), (20.0, 3.0)]).unwrap();
        assert_eq!(c.torque_at(0.0, 9.0), (5.0, 0.0));
        assert_eq!(c.torque_at(15.0, 9.0), (4.0, -0.2));
        assert_eq!(c.torque_at(25.0, 9.0), (3.0, 0.0));
        assert_eq!(TorqueSpeedCurve::FLAT.torque_at(3.0, 9.0), (9.0, 0.0));
    }

    #[test]
    fn bad_motors_and_curves_are_named() {
        assert_eq!(
            Motor::new(0.001, 10.0, 12.0, 300.0)
                .unwrap_err()
                .to_string(),
            "rated_torque must be <= peak_torque N·m, got 12"
        );
        assert_eq!(
            Motor::new(0.0, 10.0, 5.0, 300.0).unwrap_err().name,
            "rotor_inertia"
        );
        assert_eq!(
            Motor::new(0.001, 10.0, 5.0, f64::NAN).unwrap_err().name,
            "max_speed"
        );
        let err = TorqueSpeedCurve::new(&[(0.0, 5.0), (0.0, 4.0)]).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("torque-speed curve point 1: speed")
        );
        assert!(TorqueSpeedCurve::new(&[(0.0, -1.0)]).is_err());
        assert!(TorqueSpeedCurve::new(&[(0.0, 1.0); 17]).is_err());
        let m = Motor::new(0.001, 10.0, 5.0, 300.0).unwrap();
        let high = TorqueSpeedCurve::new(&[(0.0, 11.0)]).unwrap();
        assert_eq!(m.with_curve(high).unwrap_err().name, "curve");
    }
}

use crate::error::{InvalidValue, check_non_negative, check_positive};

/// Gains of the cascade controller of eq. (17) of Vanbecelaere et al. 2022 (reference in
/// [`crate::control`]):
/// C_p = K_pp (position), C_s = K_ps (1 + K_is / s) (speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerGains {
    /// Position gain K_pp [1/s].
    pub position_gain: f64,
    /// Speed gain K_ps [N·m·s/rad].
    pub speed_gain: f64,
    /// Speed integral gain K_is [1/s]; 0 gives a plain P speed loop.
    pub integral_gain: f64,
}

impl ControllerGains {
    /// Checks every gain: K_pp and K_ps > 0, K_is ≥ 0, all finite.
    ///
    /// Whether the loop is stable on a given plant is a separate check:
    /// [`crate::freq::ClosedLoop::check_stable`].
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first offending gain.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("position_gain", "> 0 1/s", self.position_gain)?;
        check_positive("speed_gain", "> 0 N·m·s/rad", self.speed_gain)?;
        check_non_negative("integral_gain", ">= 0 1/s", self.integral_gain)?;
        Ok(())
    }
}

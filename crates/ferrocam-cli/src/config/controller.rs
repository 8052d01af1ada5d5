//! `[controller]`: the cascade P/PI controller (eq. (17) of Vanbecelaere et al. (2022)).

use ferrocam::control::ControllerGains;
use ferrocam::reference;
use serde::Deserialize;

/// `[controller]` keys; defaults are the reference gains (the built-in reference mechanism).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSection {
    /// Position gain K_pp [1/s]. Default 20.
    pub position_gain: f64,
    /// Speed gain K_ps [N·m·s/rad]. Default 1.1.
    pub speed_gain: f64,
    /// Speed integral gain K_is [1/s]. Default 50.
    pub integral_gain: f64,
}

impl Default for ControllerSection {
    fn default() -> Self {
        let g = reference::controller();
        Self {
            position_gain: g.position_gain,
            speed_gain: g.speed_gain,
            integral_gain: g.integral_gain,
        }
    }
}

impl ControllerSection {
    /// The validated gains (stability on a plant is checked where the plant is known).
    ///
    /// # Errors
    /// The first gain out of range, named as in the file.
    pub fn to_gains(&self) -> Result<ControllerGains, ferrocam::InvalidValue> {
        let gains = ControllerGains {
            position_gain: self.position_gain,
            speed_gain: self.speed_gain,
            integral_gain: self.integral_gain,
        };
        gains.validate()?;
        Ok(gains)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn defaults_are_the_reference_gains() {
        assert_eq!(
            super::ControllerSection::default().to_gains(),
            Ok(ferrocam::reference::controller())
        );
    }
}

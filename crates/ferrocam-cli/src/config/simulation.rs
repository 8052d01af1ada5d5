//! `[simulation]`: the simulated plant, the run and the measurement realism.

use ferrocam::reference;
use ferrocam::sim::MeasurementConfig;
use serde::Deserialize;

/// Which plant model to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlantKind {
    /// The two-mass model of eq. (1) (rotor, coupling k and b, load).
    TwoMass,
    /// The one-mass model of eq. (9) (rigid coupling).
    OneMass,
}

impl PlantKind {
    /// The name as written in the config.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::TwoMass => "two-mass",
            Self::OneMass => "one-mass",
        }
    }
}

/// `[simulation]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSection {
    /// `"two-mass"` or `"one-mass"`. Default `"two-mass"`.
    pub plant: PlantKind,
    /// Number of cycles to run. Default 3.
    pub cycles: u32,
    /// Speed and torque feedforward on (always off while estimating). Default true.
    pub feedforward: bool,
    /// The cycle whose backward movement is the estimation movement with `--estimate`.
    /// Default 2.
    pub estimation_cycle: u32,
    /// Settling tolerance on the period-averaged tracking error that ends x_est \[rad\].
    /// Default 0.003.
    pub settle_tolerance: f64,
    /// Longest settling time after the estimation movement \[s\]. Default 0.5.
    pub max_settle_time: f64,
    /// Measurement realism on (also `--noise`). Default false.
    pub noise: bool,
    /// Encoder counts per revolution when noise is on. Default 1048576 (2^20).
    pub encoder_counts: u32,
    /// σ of the white torque measurement noise when noise is on [N·m]. Default 0.1.
    pub torque_noise: f64,
    /// Seed of the noise generator. Default 1.
    pub seed: u64,
}

impl Default for SimulationSection {
    fn default() -> Self {
        let e = reference::estimation();
        let m = MeasurementConfig::REALISTIC;
        Self {
            plant: PlantKind::TwoMass,
            cycles: 3,
            feedforward: true,
            estimation_cycle: e.cycle,
            settle_tolerance: e.settle_tolerance,
            max_settle_time: e.max_settle_time,
            noise: false,
            encoder_counts: m.encoder_counts.unwrap_or(1 << 20),
            torque_noise: m.torque_noise,
            seed: m.seed,
        }
    }
}

impl SimulationSection {
    /// The measurement realism: ideal unless `noise` (or `force_noise`, the `--noise`
    /// flag) is set.
    ///
    /// # Errors
    /// If a part is out of range, named as in the file.
    pub fn measurement(
        &self,
        force_noise: bool,
    ) -> Result<MeasurementConfig, ferrocam::InvalidValue> {
        let config = if self.noise || force_noise {
            MeasurementConfig {
                encoder_counts: Some(self.encoder_counts),
                torque_noise: self.torque_noise,
                seed: self.seed,
            }
        } else {
            MeasurementConfig::IDEAL
        };
        config.validate()?;
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_noise_preset_is_the_library_one() {
        let s = super::SimulationSection::default();
        assert_eq!(
            s.measurement(true),
            Ok(ferrocam::sim::MeasurementConfig::REALISTIC)
        );
        assert_eq!(
            s.measurement(false),
            Ok(ferrocam::sim::MeasurementConfig::IDEAL)
        );
    }
}

//! Measurement realism: encoder quantization, speed from encoder differences, white torque
//! noise, from a small seeded PRNG (no allocation, no `std`).

use super::plant::PlantState;
use crate::error::{InvalidValue, check_non_negative};
use crate::math::{cos, floor, ln, sqrt};
use core::f64::consts::PI;

/// What the drive measures and how (all parts optional).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementConfig {
    /// Encoder counts per motor revolution; `None` measures the exact angle and speed.
    /// With an encoder the speed is (count(n) − count(n−1)) · 2π/counts / t_s, the backward
    /// difference a drive computes.
    pub encoder_counts: Option<u32>,
    /// Standard deviation of white Gaussian noise on the measured torque [N·m] (0: none).
    pub torque_noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl MeasurementConfig {
    /// Exact measurements: no quantization, no noise.
    pub const IDEAL: Self = Self {
        encoder_counts: None,
        torque_noise: 0.0,
        seed: 0,
    };

    /// The `--noise` preset: a 2^20-count encoder, speed from encoder differences, and
    /// σ = 0.1 N·m white noise on the torque, seed 1.
    pub const REALISTIC: Self = Self {
        encoder_counts: Some(1 << 20),
        torque_noise: 0.1,
        seed: 1,
    };

    /// Checks the parts: counts ≥ 1, σ ≥ 0.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the part.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        if self.encoder_counts == Some(0) {
            return Err(InvalidValue::new(
                "encoder_counts",
                ">= 1 per revolution",
                0.0,
            ));
        }
        check_non_negative("torque_noise", ">= 0 N·m", self.torque_noise)?;
        Ok(())
    }
}

/// The drive's sensors (real-time block).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    config: MeasurementConfig,
    sample_time: f64,
    previous_count: Option<f64>,
    rng: SplitMix64,
}

impl Sensor {
    /// Sensors per `config` sampled every `sample_time` \[s\].
    ///
    /// # Errors
    /// [`InvalidValue`] for a bad config or sample time.
    pub fn new(config: MeasurementConfig, sample_time: f64) -> Result<Self, InvalidValue> {
        config.validate()?;
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        Ok(Self {
            config,
            sample_time,
            previous_count: None,
            rng: SplitMix64::new(config.seed),
        })
    }

    /// The measured motor angle \[rad\] and speed [rad/s] of `state` (quantized and
    /// differenced with an encoder).
    pub fn motion(&mut self, state: &PlantState) -> (f64, f64) {
        match self.config.encoder_counts {
            None => (state.motor_angle, state.motor_speed),
            Some(counts) => {
                let per_count = 2.0 * PI / f64::from(counts);
                let count = floor(state.motor_angle / per_count);
                // The first sample has no predecessor: the drive reports zero speed.
                let previous = self.previous_count.unwrap_or(count);
                self.previous_count = Some(count);
                (
                    count * per_count,
                    (count - previous) * per_count / self.sample_time,
                )
            }
        }
    }

    /// The measured value of the applied motor torque `torque` [N·m] (with noise).
    pub fn torque(&mut self, torque: f64) -> f64 {
        if self.config.torque_noise > 0.0 {
            torque + self.config.torque_noise * self.rng.normal()
        } else {
            torque
        }
    }
}

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fast, seedable generator.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitMix64 {
    state: u64,
    spare: Option<f64>,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    #[must_use]
    pub const fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1): 53 random bits, never exactly 0.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller; the second value of each pair is kept for the next call).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = sqrt(-2.0 * ln(u1));
        self.spare = Some(r * crate::math::sin(2.0 * PI * u2));
        r * cos(2.0 * PI * u2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_moments() {
        let mut rng = SplitMix64::new(7);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = rng.normal();
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance;
        // 5σ bounds.
        assert!(mean.abs() < 0.011, "{mean}");
        assert!((var - 1.0).abs() < 0.016, "{var}");
    }

    #[test]
    fn encoder_speed_is_the_count_difference() {
        let config = MeasurementConfig {
            encoder_counts: Some(1000),
            torque_noise: 0.0,
            seed: 0,
        };
        let mut s = Sensor::new(config, 1e-3).unwrap();
        let step = 2.0 * PI / 1000.0;
        let at = |a: f64| PlantState {
            motor_angle: a,
            ..PlantState::default()
        };
        assert_eq!(s.motion(&at(10.5 * step)).1, 0.0);
        let (position, speed) = s.motion(&at(13.2 * step));
        assert!((position - 13.0 * step).abs() < 1e-15);
        assert!((speed - 3.0 * step / 1e-3).abs() < 1e-9);
        assert_eq!(s.torque(1.5), 1.5);
        let bad = MeasurementConfig {
            torque_noise: -0.1,
            ..config
        };
        assert_eq!(Sensor::new(bad, 1e-3).unwrap_err().name, "torque_noise");
    }
}

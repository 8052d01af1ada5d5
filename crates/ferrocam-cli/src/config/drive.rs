//! `[motor]`, `[gear]` and `[units]`: the motor to size, the gear between it and the load,
//! and the units of exported cam tables; and the motor catalogue file (`[[motor]]`).
//!
//! With `[gear]`, `[load]` and `[cycle] stroke_deg` are on the load side: ferrocam reflects
//! the load to the motor (J/G², T/(G η) when driving; see the library's `sizing::Gear`).

use std::path::Path;

use anyhow::{Context, Result, bail};
use ferrocam::sizing::{CatalogueMotor, Gear, Motor, TorqueSpeedCurve};
use serde::Deserialize;

/// rpm → rad/s.
const RPM: f64 = std::f64::consts::PI / 30.0;

/// `[motor]` keys (all required but the curve).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// Rotor inertia J_r [kg·m²].
    pub rotor_inertia: f64,
    /// Peak torque at standstill [N·m].
    pub peak_torque: f64,
    /// Rated (continuous, S1) torque [N·m].
    pub rated_torque: f64,
    /// Maximum speed \[rpm\].
    pub max_speed_rpm: f64,
    /// Peak torque against speed: `[[rpm, N·m], ...]`, speeds increasing, torques ≤
    /// `peak_torque`; flat at `peak_torque` when left out.
    #[serde(default)]
    pub curve: Vec<[f64; 2]>,
}

impl MotorSection {
    /// The validated motor.
    ///
    /// # Errors
    /// The key that broke its rule, named as in the file.
    pub fn to_motor(&self) -> Result<Motor> {
        let motor = Motor::new(
            self.rotor_inertia,
            self.peak_torque,
            self.rated_torque,
            self.max_speed_rpm * RPM,
        )
        .map_err(|e| {
            let e = if e.name == "max_speed" {
                ferrocam::InvalidValue::new("max_speed_rpm", "> 0 rpm", self.max_speed_rpm)
            } else {
                e
            };
            anyhow::Error::new(e)
        })?;
        if self.curve.is_empty() {
            return Ok(motor);
        }
        let points: Vec<(f64, f64)> = self.curve.iter().map(|p| (p[0] * RPM, p[1])).collect();
        let curve = TorqueSpeedCurve::new(&points).context("key `curve` (points [rpm, N·m])")?;
        motor
            .with_curve(curve)
            .context("key `curve` (points [rpm, N·m])")
    }
}

/// The motor the reference mechanism is sized with when a config has no `[motor]`: the
/// reference axis (3200 kg·mm², 42 N·m peak), 14 N·m rated (a third of the peak, a common
/// ratio for servo motors) and 3000 rpm.
#[must_use]
pub fn reference_motor() -> MotorSection {
    let axis = ferrocam::reference::axis();
    MotorSection {
        rotor_inertia: axis.rotor_inertia,
        peak_torque: axis.peak_torque,
        rated_torque: 14.0,
        max_speed_rpm: ferrocam::reference::SPEED_LIMIT / RPM,
        curve: Vec::new(),
    }
}

/// `[gear]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct GearSection {
    /// Ratio G = motor angle / load angle, > 0.
    pub ratio: f64,
    /// Efficiency η in (0, 1]. Default 1.
    #[serde(default = "one")]
    pub efficiency: f64,
}

fn one() -> f64 {
    1.0
}

impl GearSection {
    /// The validated gear.
    ///
    /// # Errors
    /// The key that broke its rule.
    pub fn to_gear(&self) -> Result<Gear, ferrocam::InvalidValue> {
        Gear::new(self.ratio, self.efficiency)
    }
}

/// The slave unit of cam tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SlaveUnit {
    /// Degrees of the load axis.
    Deg,
    /// Millimetres: degrees × `[units] mm_per_deg`.
    Mm,
    /// Encoder counts: revolutions × `[units] counts_per_rev`, whole numbers.
    Counts,
}

impl SlaveUnit {
    /// The unit as a CSV header suffix and JSON name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Deg => "deg",
            Self::Mm => "mm",
            Self::Counts => "counts",
        }
    }
}

/// `[units]` keys: how cam tables express the slave.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct UnitsSection {
    /// `"deg"` (default), `"mm"` or `"counts"`.
    pub slave: SlaveUnit,
    /// Millimetres of slave travel per degree of the load axis (for `"mm"`), > 0.
    pub mm_per_deg: Option<f64>,
    /// Encoder counts per revolution of the load axis (for `"counts"`), > 0.
    pub counts_per_rev: Option<f64>,
    /// Decimals of the slave position (fixed precision; counts are always whole). Default 6.
    pub decimals: usize,
}

impl Default for UnitsSection {
    fn default() -> Self {
        Self {
            slave: SlaveUnit::Deg,
            mm_per_deg: None,
            counts_per_rev: None,
            decimals: 6,
        }
    }
}

/// Most decimals of a cam table.
pub const MAX_DECIMALS: usize = 12;

impl UnitsSection {
    /// Slave units per radian of the load axis for `unit`, and the decimals to print.
    ///
    /// # Errors
    /// A scale missing or not > 0 for the unit that needs it, or decimals above 12.
    pub fn scale(&self, unit: SlaveUnit) -> Result<(f64, usize)> {
        if self.decimals > MAX_DECIMALS {
            bail!(
                "key `decimals` must be at most {MAX_DECIMALS}, got {}",
                self.decimals
            );
        }
        let positive = |key: &str, v: Option<f64>| -> Result<f64> {
            match v {
                Some(x) if x.is_finite() && x > 0.0 => Ok(x),
                Some(x) => bail!("key `{key}` must be > 0, got {x}"),
                None => bail!("key `{key}` is needed for slave unit \"{}\"", unit.name()),
            }
        };
        Ok(match unit {
            SlaveUnit::Deg => (180.0 / std::f64::consts::PI, self.decimals),
            SlaveUnit::Mm => (
                positive("mm_per_deg", self.mm_per_deg)? * 180.0 / std::f64::consts::PI,
                self.decimals,
            ),
            SlaveUnit::Counts => (
                positive("counts_per_rev", self.counts_per_rev)? / std::f64::consts::TAU,
                0,
            ),
        })
    }
}

/// A motor catalogue file: `[[motor]]` entries with `name` and the `[motor]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
struct CatalogueFile {
    motor: Vec<CatalogueEntry>,
}

#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
struct CatalogueEntry {
    name: String,
    #[serde(flatten)]
    motor: MotorSection,
}

/// Most motors a catalogue may list.
pub const MAX_CATALOGUE: usize = 1000;

/// Reads the catalogue at `path`.
///
/// # Errors
/// An unreadable file, TOML that does not match (naming line and key), no motors or more
/// than 1000, or a motor whose figures break a rule (naming its name and index).
pub fn read_catalogue(path: &Path) -> Result<Vec<CatalogueMotor>> {
    let text = crate::input::read_text(path, "motor catalogue", crate::input::MAX_CONFIG_BYTES)?;
    let file: CatalogueFile = toml::from_str(&text)
        .with_context(|| format!("invalid motor catalogue {}", path.display()))?;
    if file.motor.is_empty() || file.motor.len() > MAX_CATALOGUE {
        bail!(
            "{}: a catalogue lists 1 to {MAX_CATALOGUE} [[motor]] entries, got {}",
            path.display(),
            file.motor.len()
        );
    }
    file.motor
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let motor = entry.motor.to_motor().with_context(|| {
                format!(
                    "{}: [[motor]] {} (\"{}\")",
                    path.display(),
                    i + 1,
                    entry.name
                )
            })?;
            Ok(CatalogueMotor {
                name: entry.name.clone(),
                motor,
            })
        })
        .collect()
}

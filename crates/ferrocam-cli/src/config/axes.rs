//! `[[axes]]`: the axes of a multi-axis time-optimal move (`ferrocam otg CONFIG --axes`),
//! one table per axis, each with its own start, target, limits, inertia, gear and optional
//! `[axes.load]`. The same keys, as JSON, are the `"axes"` of a batch line.
//!
//! ```toml
//! [[axes]]
//! inertia = 0.1          # kg·m² (with [axes.load]: the constant part added to J_l)
//! gear = 33.0
//! start = { position = 0.0 }                   # speed 0, holding torque by default
//! target = { position = 0.05 }                 # speed 0 by default
//! limits = { torque_rate = 100.0, torque = 0.5, speed = 2.0 }
//!
//! [[axes]]
//! inertia = 0.2
//! gear = 33.0
//! start = { position = 0.1, speed = 0.5 }
//! target = { position = -0.2 }
//! limits = { torque_rate = 100.0, torque = 0.8, speed = 2.0, speed_min = -1.5 }
//! ```

use std::path::Path;

use anyhow::{Context, Result};
use ferrocam::load::{ConstantLoad, Load};
use ferrocam::otg::{AxisState, Bounds, Input, Limits, Mode, OtgTarget};
use serde::Deserialize;

use super::load::LoadSection;

/// One `[[axes]]` table (or one entry of a batch line's `"axes"`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisEntry {
    /// Start state.
    pub start: StartEntry,
    /// Target state.
    pub target: TargetEntry,
    /// Torque-rate, torque and speed limits.
    pub limits: LimitsEntry,
    /// Inertia [kg·m²] on the axis side; with `load` the constant part added to J_l(θ).
    pub inertia: f64,
    /// Gear factor G (the axis sees G τ).
    pub gear: f64,
    /// The load, as `[load]` (default: none beyond `inertia`); a polynomial or slider-crank
    /// is scaled to the reference stroke, a table path is relative to the config or batch.
    pub load: Option<LoadSection>,
}

/// `start = { position, speed, torque }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartEntry {
    /// Position θ0 \[rad\].
    pub position: f64,
    /// Speed ω0 [rad/s]. Default 0.
    #[serde(default, alias = "velocity")]
    pub speed: f64,
    /// Motor torque τ0 [N·m]. Default: the torque that holds the load at θ0.
    pub torque: Option<f64>,
}

/// `target = { position, speed }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetEntry {
    /// Position θ_f \[rad\].
    pub position: f64,
    /// Speed ω_f [rad/s]. Default 0.
    #[serde(default, alias = "velocity")]
    pub speed: f64,
}

/// `limits = { torque_rate, torque, speed, torque_rate_min, torque_min, speed_min }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsEntry {
    /// Largest torque rate [N·m/s]; absent: no torque-rate limit.
    pub torque_rate: Option<f64>,
    /// Largest motor torque [N·m].
    pub torque: f64,
    /// Largest speed [rad/s].
    pub speed: f64,
    /// Smallest torque rate [N·m/s]. Default −`torque_rate`.
    pub torque_rate_min: Option<f64>,
    /// Smallest motor torque [N·m]. Default −`torque`.
    pub torque_min: Option<f64>,
    /// Smallest speed [rad/s]. Default −`speed`.
    pub speed_min: Option<f64>,
}

impl LimitsEntry {
    /// The library's limits.
    #[must_use]
    pub fn to_limits(&self) -> Limits {
        Limits {
            torque_rate: self.torque_rate.map(|u| Bounds {
                min: self.torque_rate_min.unwrap_or(-u),
                max: u,
            }),
            torque: Bounds {
                min: self.torque_min.unwrap_or(-self.torque),
                max: self.torque,
            },
            speed: Bounds {
                min: self.speed_min.unwrap_or(-self.speed),
                max: self.speed,
            },
        }
    }
}

impl AxisEntry {
    /// The library input of this axis in `mode`; `base_dir` resolves a load table's path.
    ///
    /// # Errors
    /// An invalid `load` (naming its key, file or line), or a load that is not finite at
    /// the start.
    pub fn to_input(&self, base_dir: &Path, mode: Mode) -> Result<Input<Box<dyn Load>>> {
        let load: Box<dyn Load> = match &self.load {
            Some(section) => {
                section
                    .instantiate(base_dir, ferrocam::reference::STROKE)?
                    .0
            }
            None => Box::new(ConstantLoad::new(0.0)?),
        };
        let hold = load.torque(self.start.position) / self.gear;
        Ok(Input {
            load,
            inertia: self.inertia,
            gear: self.gear,
            start: AxisState {
                position: self.start.position,
                speed: self.start.speed,
                torque: self.start.torque.unwrap_or(hold),
            },
            target: OtgTarget {
                position: self.target.position,
                speed: self.target.speed,
            },
            limits: self.limits.to_limits(),
            mode,
        })
    }
}

/// The entries of `[[axes]]` tables (or of a batch line's `"axes"`), each read on its own
/// so that an error names the axis (from 0) as well as the key.
///
/// # Errors
/// The first entry with a missing, unknown or mistyped key.
pub fn entries<V>(values: Vec<V>) -> Result<Vec<AxisEntry>>
where
    V: serde::Deserializer<'static>,
    V::Error: Send + Sync + 'static,
{
    values
        .into_iter()
        .enumerate()
        .map(|(i, v)| AxisEntry::deserialize(v).with_context(|| format!("axis {i}")))
        .collect()
}

/// The inputs of every entry of `axes`; errors name the axis (from 0) and the key.
///
/// # Errors
/// The first axis whose entry cannot be built.
pub fn inputs(
    axes: &[AxisEntry],
    base_dir: &Path,
    mode: Mode,
) -> Result<Vec<Input<Box<dyn Load>>>> {
    axes.iter()
        .enumerate()
        .map(|(i, a)| {
            a.to_input(base_dir, mode)
                .with_context(|| format!("axis {i}: key `load`"))
        })
        .collect()
}

//! `[estimation]`: the slowed estimation movement with torque injection (§3.2 and §4.2 of Vanbecelaere et al. (2022)).

use ferrocam::reference;
use serde::Deserialize;

/// `[estimation]` keys; defaults are the reference settings (the built-in reference mechanism: 80 Hz, 5 N·m, ×10).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimationSection {
    /// Tracking frequency f of the injected torque \[Hz\]; N = 1/(f t_s) must be an integer.
    /// Default 80.
    pub frequency: f64,
    /// Amplitude A of the injected torque [N·m]. Default 5.
    pub amplitude: f64,
    /// Slow-down factor of the estimation movement (≥ 1). Default 10.
    pub slowdown: f64,
}

impl Default for EstimationSection {
    fn default() -> Self {
        let e = reference::estimation();
        Self {
            frequency: e.frequency,
            amplitude: e.amplitude,
            slowdown: e.slowdown,
        }
    }
}

//! `[online]`: the on-line optimization loop (§4.1, Fig. 13 of Vanbecelaere et al. (2022)) with a payload change
//! (§5.2) and re-estimation (§6). The estimation movement comes from `[estimation]`, its
//! cycle and settling from `[simulation]`, the estimator from `[estimator]`.

use anyhow::{Result, ensure};
use ferrocam::optimize::OptimizeOptions;
use ferrocam::profile::Phase;
use ferrocam::sim::{AdaptiveSettings, Trigger};
use ferrocam::torque::LoadTorque;
use serde::Deserialize;

/// A phase of the cycle as the config names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PhaseName {
    /// The forward movement A → B.
    Forward,
    /// The rest in B.
    RestB,
    /// The backward movement B → A.
    Backward,
    /// The rest in A.
    RestA,
}

impl From<PhaseName> for Phase {
    fn from(p: PhaseName) -> Self {
        match p {
            PhaseName::Forward => Self::Forward,
            PhaseName::RestB => Self::RestB,
            PhaseName::Backward => Self::Backward,
            PhaseName::RestA => Self::RestA,
        }
    }
}

/// `[online]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OnlineSection {
    /// Cycles to run (also `--cycles`), more than `[simulation] estimation_cycle`.
    /// Default 6: cheb5, estimation, optimized, payload change, re-estimation, re-optimized.
    pub cycles: u32,
    /// Degree of the optimized profiles, 5 to 31 (also `--degree`). Default: `[optimize]
    /// degree` (7, cheb7).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub degree: Option<usize>,
    /// Measurement realism on (encoder, noise: the parts of `[simulation]`). Default true.
    pub noise: bool,
    /// Relative payload change F (also `--mass-change F@CYCLE`): the sledge mass × (1 + F)
    /// for a slider-crank (`reference`, `slider-crank`), the whole load × (1 + F) for other
    /// loads. 0 = no change. Default 0.2 (§5.2 of Vanbecelaere et al. (2022): +20 %).
    pub mass_change: f64,
    /// Cycle of the payload change. Default 4.
    pub mass_change_cycle: u32,
    /// Phase of that cycle: `"forward"`, `"rest-b"`, `"backward"`, `"rest-a"`. Default
    /// `"rest-b"` (just after the forward movement, as in Fig. 24 of Vanbecelaere et al. (2022)).
    pub mass_change_phase: PhaseName,
    /// Time into that phase \[s\]. Default 0.
    pub mass_change_offset: f64,
    /// Re-estimate when a movement's measured RMS torque rises by more than this fraction
    /// above its value after the last optimization; 0 = never. Default 0.05.
    pub rms_rise: f64,
    /// Re-estimate every N cycles after the last estimation, N ≥ 2; 0 = no schedule.
    /// Default 0.
    pub every: u32,
}

impl Default for OnlineSection {
    fn default() -> Self {
        let reference = AdaptiveSettings::reference(6);
        Self {
            cycles: reference.cycles,
            degree: None,
            noise: true,
            mass_change: 0.2,
            mass_change_cycle: 4,
            mass_change_phase: PhaseName::RestB,
            mass_change_offset: 0.0,
            rms_rise: reference.trigger.rms_rise.unwrap_or(0.0),
            every: 0,
        }
    }
}

impl OnlineSection {
    /// The loop settings for `cycles` cycles of profiles of `degree`; `load_torque` from
    /// `[optimize]`.
    ///
    /// # Errors
    /// A negative or non-finite `rms_rise`, or `every` = 1.
    pub fn settings(
        &self,
        cycles: u32,
        degree: usize,
        load_torque: LoadTorque,
    ) -> Result<AdaptiveSettings> {
        ensure!(
            self.rms_rise.is_finite() && self.rms_rise >= 0.0,
            "key `rms_rise` must be >= 0 (0: no trigger), got {}",
            self.rms_rise
        );
        ensure!(
            self.every != 1,
            "key `every` must be 0 (no schedule) or >= 2 cycles, got 1"
        );
        Ok(AdaptiveSettings {
            cycles,
            degree,
            load_torque,
            options: OptimizeOptions::default(),
            trigger: Trigger {
                every: (self.every > 0).then_some(self.every),
                rms_rise: (self.rms_rise > 0.0).then_some(self.rms_rise),
            },
        })
    }
}

//! `[estimator]`: the on-line inertia estimator's own settings (§4.3–4.4, eq. 26–27 of Vanbecelaere et al. (2022)).
//! The tracking frequency and the slow-down of the estimation movement belong to the
//! movement, not to the estimator, and come in from the caller.

use anyhow::{Context, Result};
use ferrocam::estimate::{
    DEFAULT_FIT_DEGREE, DEFAULT_INITIAL_VARIANCE, DEFAULT_THRESHOLD_FACTOR, EstimatorConfig,
    FitConfig, RootSelection,
};
use ferrocam::load::Load;
use ferrocam::machine::{Axis, CycleTimes};
use serde::Deserialize;

/// Which root of eq. (16) the estimator takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// `lower` if the configured load stays below the switching inertia J_ls at the tracking
    /// frequency, else `switching`.
    Auto,
    /// Always J_l1.
    Lower,
    /// The threshold scheme of eq. (27).
    Switching,
}

/// `[estimator]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorSection {
    /// Degree of the fitted polynomial Ĵ_l(φ), 1 to 15. Default 5.
    pub degree: usize,
    /// `"auto"`, `"lower"` or `"switching"`. Default `"auto"`.
    pub selection: Selection,
    /// p of the threshold M_th = p·M_s, > 1. Default 2.2.
    pub threshold_factor: f64,
    /// With switching: the first estimate is on J_l2 (the movement starts above J_ls).
    /// Default false.
    pub start_on_upper: bool,
    /// Forgetting factor λ of the fit, in (0, 1]. Default 1 − 1/N_BA with
    /// N_BA = slow-down · t_ba / t_s (eq. 26).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub forgetting_factor: Option<f64>,
    /// δ of the fit's initial covariance δ·I, > 0. Default 1e4.
    pub initial_variance: f64,
}

impl Default for EstimatorSection {
    fn default() -> Self {
        Self {
            degree: DEFAULT_FIT_DEGREE,
            selection: Selection::Auto,
            threshold_factor: DEFAULT_THRESHOLD_FACTOR,
            start_on_upper: false,
            forgetting_factor: None,
            initial_variance: DEFAULT_INITIAL_VARIANCE,
        }
    }
}

/// Points at which `auto` looks for the largest load inertia on the stroke.
const RANGE_SAMPLES: usize = 2000;

impl EstimatorSection {
    /// The validated estimator settings for `axis` and `cycle`, tracking at `frequency`
    /// \[Hz\] during a movement slowed by `slowdown`; `load` (the configured mechanism) gives
    /// the inertia range for `selection = "auto"`.
    ///
    /// # Errors
    /// The first invalid key, named as in the file, or an unusable frequency.
    pub fn to_config(
        &self,
        axis: &Axis,
        cycle: &CycleTimes,
        load: &dyn Load,
        frequency: f64,
        slowdown: f64,
    ) -> Result<EstimatorConfig> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let switching = RootSelection::Switching {
            threshold_factor: self.threshold_factor,
            start_on_upper: self.start_on_upper,
        };
        let selection = match self.selection {
            Selection::Lower => RootSelection::Lower,
            Selection::Switching => switching,
            Selection::Auto => {
                let (_, max) = ferrocam::load::inertia_range(load, cycle.stroke, RANGE_SAMPLES);
                match RootSelection::for_inertia_range(axis, omega, max) {
                    RootSelection::Lower => RootSelection::Lower,
                    RootSelection::Switching { .. } => switching,
                }
            }
        };
        let movement_samples = slowdown * cycle.t_ba / axis.sample_time;
        let mut fit = FitConfig::for_movement(self.degree, movement_samples);
        fit.initial_variance = self.initial_variance;
        if let Some(lambda) = self.forgetting_factor {
            fit.forgetting_factor = lambda;
        }
        let config = EstimatorConfig {
            axis: *axis,
            frequency,
            stroke: cycle.stroke,
            selection,
            fit,
        };
        config.validate().context("[estimator]")?;
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferrocam::reference;

    #[test]
    fn auto_switches_only_where_the_stroke_crosses_j_ls() {
        let s = EstimatorSection::default();
        let (axis, cycle, load) = (reference::axis(), reference::cycle(), reference::load());
        let at80 = s.to_config(&axis, &cycle, &load, 80.0, 10.0).unwrap();
        assert_eq!(at80.selection, RootSelection::Lower);
        let at160 = s.to_config(&axis, &cycle, &load, 160.0, 10.0).unwrap();
        assert!(matches!(at160.selection, RootSelection::Switching { .. }));
        // Eq. (26): λ = 1 − 1/N_BA, N_BA = 10 · 57.5 ms / 0.25 ms = 2300.
        assert!((at80.fit.forgetting_factor - (1.0 - 1.0 / 2300.0)).abs() < 1e-15);
    }

    #[test]
    fn bad_keys_are_named() {
        let (axis, cycle, load) = (reference::axis(), reference::cycle(), reference::load());
        let s = EstimatorSection {
            degree: 16,
            ..EstimatorSection::default()
        };
        let e = s.to_config(&axis, &cycle, &load, 80.0, 10.0).unwrap_err();
        assert!(format!("{e:#}").contains("fit degree must be between 1 and 15, got 16"));
        let e = EstimatorSection::default()
            .to_config(&axis, &cycle, &load, 75.0, 10.0)
            .unwrap_err();
        assert!(format!("{e:#}").contains("75 Hz"), "{e:#}");
    }
}

//! The estimator over a whole recorded trace (batch use: the CLI, simulations).

use super::estimator::{Estimate, EstimateError, EstimatorConfig, InertiaEstimator, Measurement};
use crate::error::Approx;
use crate::load::{LoadError, PolynomialLoad, check_motion};
use alloc::vec::Vec;

/// One finished estimation interval (x_est high from `start` to `end`).
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalFit {
    /// First sample of the interval (index into the trace).
    pub start: usize,
    /// One past its last sample.
    pub end: usize,
    /// The fitted Ĵ_l(θ).
    pub load: PolynomialLoad,
    /// Discrete estimates that went into the fit.
    pub samples_used: usize,
    /// The smallest and largest position of those estimates \[rad\].
    pub covered: (f64, f64),
}

/// The fewest estimates per fitted coefficient [`IntervalFit::validate`] accepts.
pub const MIN_SAMPLES_PER_COEFFICIENT: usize = 10;

/// The least fraction of the stroke the fitted estimates must span.
pub const MIN_COVERAGE: f64 = 0.5;

/// Why a fit is not a usable load model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitRejected {
    /// Too few estimates for the polynomial's coefficients.
    #[error(
        "only {samples} estimates went into the degree-{degree} fit, fewer than the {min} it needs ({MIN_SAMPLES_PER_COEFFICIENT} per coefficient)"
    )]
    TooFewSamples {
        /// Estimates used.
        samples: usize,
        /// Polynomial degree.
        degree: usize,
        /// The minimum.
        min: usize,
    },
    /// The estimates cover too little of the stroke to describe all of it.
    #[error(
        "the estimates cover theta = {} to {} rad, {}% of the stroke; the fit needs at least {}%",
        Approx(covered.0),
        Approx(covered.1),
        Approx(100.0 * fraction),
        Approx(100.0 * MIN_COVERAGE)
    )]
    Coverage {
        /// Smallest and largest estimated position \[rad\].
        covered: (f64, f64),
        /// Their span over the stroke.
        fraction: f64,
    },
    /// The polynomial is no valid load on the stroke (e.g. a negative inertia).
    #[error("the fitted inertia is no valid load: {0}")]
    Invalid(LoadError),
}

impl IntervalFit {
    /// Checks that the fit can stand for the load: enough estimates
    /// ([`MIN_SAMPLES_PER_COEFFICIENT`] per coefficient), spread over at least
    /// [`MIN_COVERAGE`] of `stroke` \[rad\], and a valid load on it with rotor inertia
    /// `rotor_inertia` \[kg·m²\] ([`check_motion`]: J_l ≥ 0, finite).
    ///
    /// # Errors
    /// [`FitRejected`] naming the first problem.
    pub fn validate(&self, rotor_inertia: f64, stroke: f64) -> Result<(), FitRejected> {
        let degree = self.load.coefficients().len().saturating_sub(1);
        let min = MIN_SAMPLES_PER_COEFFICIENT * (degree + 1);
        if self.samples_used < min {
            return Err(FitRejected::TooFewSamples {
                samples: self.samples_used,
                degree,
                min,
            });
        }
        let fraction = (self.covered.1.min(stroke) - self.covered.0.max(0.0)) / stroke;
        if fraction.is_nan() || fraction < MIN_COVERAGE {
            return Err(FitRejected::Coverage {
                covered: self.covered,
                fraction: fraction.max(0.0),
            });
        }
        check_motion(&self.load, rotor_inertia, 0.0, stroke).map_err(FitRejected::Invalid)
    }
}

/// The estimator's output for every sample of a trace, and one fit per interval.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimationRun {
    /// One estimate per measurement.
    pub estimates: Vec<Estimate>,
    /// The fits, in order; an interval still open at the end of the trace is finished there.
    pub fits: Vec<IntervalFit>,
    /// The window N \[samples\].
    pub window: usize,
}

/// Runs a fresh [`InertiaEstimator`] over `measurements`.
///
/// # Errors
/// [`EstimateError`] if `config` is invalid.
pub fn estimate_trace(
    config: &EstimatorConfig,
    measurements: &[Measurement],
) -> Result<EstimationRun, EstimateError> {
    let mut estimator: InertiaEstimator = InertiaEstimator::new(config)?;
    let mut estimates = Vec::with_capacity(measurements.len());
    let mut fits = Vec::new();
    let mut start = None;
    let mut close =
        |estimator: &InertiaEstimator, estimates: &[Estimate], start: usize, end: usize| {
            if let (Some(fit), Some(load)) = (estimator.last_fit(), estimator.last_load()) {
                let covered = estimates[start.min(estimates.len())..]
                    .iter()
                    .filter(|e| e.fitted)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
                        (lo.min(e.position), hi.max(e.position))
                    });
                fits.push(IntervalFit {
                    start,
                    end,
                    load,
                    samples_used: fit.samples_used(),
                    covered,
                });
            }
        };
    for (i, m) in measurements.iter().enumerate() {
        match (start, m.estimating) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                estimates.push(estimator.step(*m));
                close(&estimator, &estimates, s, i);
                start = None;
                continue;
            }
            _ => {}
        }
        estimates.push(estimator.step(*m));
    }
    if let (Some(s), Some(last)) = (start, measurements.last()) {
        estimator.step(Measurement {
            estimating: false,
            ..*last
        });
        close(&estimator, &estimates, s, measurements.len());
    }
    Ok(EstimationRun {
        estimates,
        fits,
        window: estimator.window(),
    })
}

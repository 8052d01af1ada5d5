//! The estimator over a whole recorded trace (batch use: the CLI, simulations).

use super::estimator::{Estimate, EstimateError, EstimatorConfig, InertiaEstimator, Measurement};
use crate::load::PolynomialLoad;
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
    let mut close = |estimator: &InertiaEstimator, start: usize, end: usize| {
        if let (Some(fit), Some(load)) = (estimator.last_fit(), estimator.last_load()) {
            fits.push(IntervalFit {
                start,
                end,
                load,
                samples_used: fit.samples_used(),
            });
        }
    };
    for (i, m) in measurements.iter().enumerate() {
        match (start, m.estimating) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                estimates.push(estimator.step(*m));
                close(&estimator, s, i);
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
        close(&estimator, s, measurements.len());
    }
    Ok(EstimationRun {
        estimates,
        fits,
        window: estimator.window(),
    })
}

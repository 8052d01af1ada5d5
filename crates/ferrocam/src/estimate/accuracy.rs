//! How well an estimated inertia profile matches the true one.

use crate::load::Load;
use crate::math::sqrt;

/// Positions, evenly spaced over the stroke, at which [`fit_error`] compares (2001 points:
/// the error of the rectangle rule is far below the fit errors of interest, 1e-3).
pub const FIT_ERROR_POINTS: usize = 2000;

/// ε = RMS(Ĵ_l − J_l) / mean(J_l), evenly weighted over the stroke [0, `stroke`] \[rad\]
/// (the normalized RMS error of Vanbecelaere et al. 2022, §4.4, Fig. 18: about 0.03 on their machine).
/// NaN where the truth has no inertia to compare with (its mean J_l is not > 0).
///
/// ```
/// use ferrocam::estimate::fit_error;
/// use ferrocam::load::ConstantLoad;
/// let truth = ConstantLoad::new(0.004)?;
/// let estimate = ConstantLoad::new(0.0041)?;
/// assert!((fit_error(&estimate, &truth, 3.0) - 0.025).abs() < 1e-12);
/// # Ok::<(), ferrocam::InvalidValue>(())
/// ```
#[must_use]
pub fn fit_error<E: Load + ?Sized, T: Load + ?Sized>(estimate: &E, truth: &T, stroke: f64) -> f64 {
    let (mut sq, mut sum) = (0.0, 0.0);
    for i in 0..=FIT_ERROR_POINTS {
        let theta = stroke * i as f64 / FIT_ERROR_POINTS as f64;
        let j = truth.inertia(theta).0;
        let e = estimate.inertia(theta).0 - j;
        sq += e * e;
        sum += j;
    }
    let n = (FIT_ERROR_POINTS + 1) as f64;
    if sum > 0.0 {
        sqrt(sq / n) / (sum / n)
    } else {
        f64::NAN
    }
}

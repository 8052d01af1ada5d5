//! Inertia from a pendulum test (eq. 2.20–2.23 of Bäckström (2014), reference in
//! [`crate::identify`]) and from the torque of a sinusoidal oscillation (eq. 2.24–2.27).
//! Neither allocates.
//!
//! ```
//! use ferrocam::identify::inertia::{PendulumTest, pendulum_inertia};
//! // The parallel arm of §4.1: 100 swings in 164.62 s, 0.085 kg, centre of mass 0.372 m.
//! let arm = pendulum_inertia(&PendulumTest::new(164.62, 100.0, 0.085, 0.372))?;
//! assert!((arm.inertia_centre - 0.00961).abs() < 0.00961 * 0.01);
//! # Ok::<(), ferrocam::identify::IdentifyError>(())
//! ```

use super::{IdentifyError, check_same_length, check_samples};
use crate::error::{InvalidValue, check_non_negative, check_positive};
use crate::math::sin;
use core::f64::consts::PI;

/// Standard gravity [m/s²] (Bäckström (2014) uses 9.81).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// A body swinging freely about a pivot, timed over a number of oscillations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumTest {
    /// Total time T of the counted oscillations \[s\].
    pub total_time: f64,
    /// Number N of oscillations in T.
    pub oscillations: f64,
    /// Mass m of the body \[kg\].
    pub mass: f64,
    /// Distance l from the pivot to the centre of mass \[m\].
    pub com_distance: f64,
    /// Gravity g [m/s²].
    pub gravity: f64,
}

impl PendulumTest {
    /// A test with standard gravity.
    #[must_use]
    pub const fn new(total_time: f64, oscillations: f64, mass: f64, com_distance: f64) -> Self {
        Self {
            total_time,
            oscillations,
            mass,
            com_distance,
            gravity: STANDARD_GRAVITY,
        }
    }
}

/// What a pendulum test gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendulumInertia {
    /// ω_e = 2πN/T [rad/s] (eq. 2.21).
    pub omega: f64,
    /// Inertia about the pivot l m g / ω_e² [kg·m²] (eq. 2.22).
    pub inertia_pivot: f64,
    /// Inertia about the centre of mass l m g / ω_e² − m l² [kg·m²] (eq. 2.23, Steiner).
    pub inertia_centre: f64,
}

/// The inertia of a pendulum from its small-swing eigenfrequency (eq. 2.20–2.23).
///
/// # Errors
/// [`IdentifyError::Invalid`] for a value that is not finite and > 0, and
/// [`IdentifyError::BadResult`] if the inertia about the centre comes out ≤ 0 (a period
/// shorter than the point mass m at l would swing: the numbers cannot be of one body).
pub fn pendulum_inertia(test: &PendulumTest) -> Result<PendulumInertia, IdentifyError> {
    check_positive("total_time", "> 0 s", test.total_time)?;
    check_positive("oscillations", "> 0", test.oscillations)?;
    check_positive("mass", "> 0 kg", test.mass)?;
    check_positive("com_distance", "> 0 m", test.com_distance)?;
    check_positive("gravity", "> 0 m/s²", test.gravity)?;
    let omega = 2.0 * PI * test.oscillations / test.total_time;
    let (m, l) = (test.mass, test.com_distance);
    let inertia_pivot = l * m * test.gravity / (omega * omega);
    let inertia_centre = inertia_pivot - m * l * l;
    if !(inertia_centre > 0.0 && inertia_pivot.is_finite()) {
        return Err(IdentifyError::BadResult {
            what: "the inertia about the centre of mass",
            value: inertia_centre,
            reason: "the swing is faster than a point mass at the centre of mass could swing (check T, N, m and l)",
        });
    }
    Ok(PendulumInertia {
        omega,
        inertia_pivot,
        inertia_centre,
    })
}

/// A sinusoidal oscillation θ = A sin(ωt) commanded to the axis (eq. 2.24).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillationTest {
    /// Amplitude A \[rad\].
    pub amplitude: f64,
    /// Frequency f \[Hz\] (ω = 2πf).
    pub frequency: f64,
    /// Selection threshold α of eq. (2.27): only samples with |sin ωt| ≥ α count; 0 ≤ α < 1
    /// (α = 0 keeps every sample except those with sin ωt = 0 exactly). Bäckström (2014) uses 0.3.
    pub alpha: f64,
}

/// What an oscillation test gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillationInertia {
    /// Mean of I_k = −τ_k / (A ω² sin ωt_k) over the selected samples [kg·m²] (eq. 2.26).
    pub inertia: f64,
    /// Sample variance of the I_k [(kg·m²)²], as the §4.3 table of Bäckström (2014).
    pub variance: f64,
    /// Samples selected by |sin ωt| ≥ α.
    pub samples_used: usize,
}

/// The inertia from the torque `torque` [N·m] at times `time` \[s\] of an oscillation
/// `test` (eq. 2.26 per sample, averaged over the samples eq. 2.27 selects).
///
/// # Errors
/// [`IdentifyError`] for lengths that differ, a non-finite sample, A or f not > 0, α
/// outside [0, 1), or no sample selected.
pub fn oscillation_inertia(
    test: &OscillationTest,
    time: &[f64],
    torque: &[f64],
) -> Result<OscillationInertia, IdentifyError> {
    check_positive("amplitude", "> 0 rad", test.amplitude)?;
    check_positive("frequency", "> 0 Hz", test.frequency)?;
    check_non_negative("alpha", "in [0, 1)", test.alpha)?;
    if test.alpha >= 1.0 {
        return Err(InvalidValue::new("alpha", "in [0, 1)", test.alpha).into());
    }
    check_same_length(("time", time), ("torque", torque))?;
    check_samples("time", time)?;
    check_samples("torque", torque)?;
    let w = 2.0 * PI * test.frequency;
    let scale = test.amplitude * w * w;
    // Welford's running mean and variance.
    let (mut count, mut mean, mut m2) = (0usize, 0.0, 0.0);
    for (&t, &tau) in time.iter().zip(torque) {
        let s = sin(w * t);
        if s == 0.0 || s.abs() < test.alpha {
            continue;
        }
        let inertia = -tau / (scale * s);
        count += 1;
        let delta = inertia - mean;
        mean += delta / count as f64;
        m2 += delta * (inertia - mean);
    }
    if count == 0 {
        return Err(IdentifyError::NoSamples {
            reason: "no sample has |sin ωt| >= alpha",
        });
    }
    let variance = if count > 1 {
        m2 / (count - 1) as f64
    } else {
        0.0
    };
    if !(mean.is_finite() && variance.is_finite()) {
        return Err(IdentifyError::BadResult {
            what: "the mean inertia",
            value: mean,
            reason: "the per-sample inertias overflow",
        });
    }
    Ok(OscillationInertia {
        inertia: mean,
        variance,
        samples_used: count,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The three arms of Bäckström (2014), §4.1–4.2 (its figures with eq. 4.3, 4.6, 4.9):
    /// within 1 % of the printed inertias about the centre of mass. The work rounds ω_e
    /// before squaring (e.g. 3.81 for 3.818 rad/s), which moves its
    /// figures by up to 0.4 %; 1 % covers that.
    #[test]
    fn the_three_arms_of_the_thesis() {
        for (t, n, m, l, printed) in [
            (164.62, 100.0, 0.085, 0.372, 0.00961),
            (134.59, 110.0, 0.575, 0.286, 0.0141),
            (82.84, 60.0, 0.22, 0.3695, 0.008_431_784_30),
        ] {
            let r = pendulum_inertia(&PendulumTest::new(t, n, m, l)).unwrap();
            assert!((r.omega - 2.0 * PI * n / t).abs() < 1e-12);
            let err = (r.inertia_centre - printed).abs() / printed;
            assert!(
                err < 0.01,
                "{t} s: {} vs {printed} ({err})",
                r.inertia_centre
            );
            // Steiner: the pivot inertia is the centre one plus m l².
            assert!((r.inertia_pivot - r.inertia_centre - m * l * l).abs() < 1e-15);
        }
    }

    #[test]
    fn refuses_inconsistent_pendulums() {
        // 10 swings per second at 0.3 m: faster than a point mass could swing.
        let e = pendulum_inertia(&PendulumTest::new(1.0, 10.0, 1.0, 0.3)).unwrap_err();
        assert!(matches!(e, IdentifyError::BadResult { .. }), "{e}");
        let e = pendulum_inertia(&PendulumTest::new(-1.0, 10.0, 1.0, 0.3)).unwrap_err();
        assert_eq!(e.to_string(), "total_time must be > 0 s, got -1");
    }

    /// Exact torque of a known inertia: every selected sample gives it back; α = 0.99
    /// keeps only the crests; α ≥ 1 and mismatched lengths are refused.
    #[test]
    fn exact_oscillation_torque() {
        let (a, f, j) = (0.038, 10.0, 0.22);
        let w = 2.0 * PI * f;
        let time: [f64; 400] = core::array::from_fn(|k| k as f64 * 1e-3);
        let torque = time.map(|t| -j * a * w * w * (w * t).sin());
        let test = OscillationTest {
            amplitude: a,
            frequency: f,
            alpha: 0.3,
        };
        let r = oscillation_inertia(&test, &time, &torque).unwrap();
        assert!((r.inertia - j).abs() < 1e-12 && r.variance < 1e-24);
        // |sin| ≥ 0.3 keeps 1 − (2/π) asin 0.3 = 80.6 % of a uniform phase.
        let share = r.samples_used as f64 / 400.0;
        assert!(
            (share - (1.0 - 2.0 / PI * 0.3f64.asin())).abs() < 0.02,
            "{share}"
        );
        let crest = OscillationTest {
            alpha: 0.99,
            ..test
        };
        assert!(
            oscillation_inertia(&crest, &time, &torque)
                .unwrap()
                .samples_used
                < 50
        );
        let bad = OscillationTest { alpha: 1.0, ..test };
        assert!(oscillation_inertia(&bad, &time, &torque).is_err());
        assert!(matches!(
            oscillation_inertia(&test, &time[..10], &torque),
            Err(IdentifyError::LengthMismatch { .. })
        ));
    }
}

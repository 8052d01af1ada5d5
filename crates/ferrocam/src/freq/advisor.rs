//! The advisor for the estimator's tracking frequency: every f = 1/(N t_s) with its
//! closed-loop gain, the injection amplitude for the minimum disturbance-to-position ratio,
//! and whether the stroke crosses the switching inertia.

use super::{ClosedLoop, FreqError, MIN_DPR, switching_inertia};
use crate::control::ControllerGains;
use crate::error::{InvalidValue, check_positive};
use crate::machine::Axis;
use core::f64::consts::PI;

/// The guideline of Vanbecelaere et al. 2022 for the SDFT window: N ≥ 50 samples (§3.2, f ≤ 100 Hz at 0.25 ms).
pub const MIN_WINDOW: u32 = 50;

/// One tracking frequency the advisor considered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// f = 1/(N t_s) \[Hz\].
    pub frequency_hz: f64,
    /// The SDFT window N \[samples\].
    pub window: u32,
    /// |G3(f)| at the maximum load inertia [(rad/s)/(N·m)].
    pub g3_gain: f64,
    /// The injection amplitude A [N·m] for DPR = 0.05 at the slowed estimation movement.
    pub amplitude_for_dpr: f64,
    /// True if the load inertia crosses the switching inertia J_ls(f) on the stroke, so the
    /// estimator must switch between the two roots (Vanbecelaere et al. 2022, §5.1).
    pub crosses_switching: bool,
    /// True if N ≥ 50, the guideline against noise of Vanbecelaere et al. 2022, §3.2.
    pub meets_window_guideline: bool,
}

/// What the tracking-frequency advisor needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdvisorInput {
    /// The axis (J_r, k, b, t_s).
    pub axis: Axis,
    /// Controller gains.
    pub gains: ControllerGains,
    /// Smallest load inertia on the stroke [kg·m²].
    pub min_load_inertia: f64,
    /// Largest load inertia on the stroke [kg·m²]; the gains are evaluated there.
    pub max_load_inertia: f64,
    /// Stroke Δθ \[rad\].
    pub stroke: f64,
    /// Duration of the slowed estimation movement \[s\] (e.g. 10 × t_BA).
    pub movement_time: f64,
}

/// The tracking-frequency advisor: every f = 1/(N t_s) for integer N in
/// `min_window..=max_window`, with |G3|, the amplitude for DPR ≥ 0.05, whether the stroke
/// crosses J_ls(f), and the N ≥ 50 guideline. Calls `each` once per candidate, from the
/// largest N (lowest f) down, so nothing is allocated.
///
/// # Errors
/// [`FreqError::Invalid`] for bad inputs or an empty window range (`min_window` must be ≥ 2,
/// the Nyquist limit, and ≤ `max_window`); [`FreqError::Unstable`] if the loop is unstable
/// at either end of the inertia range.
pub fn advise(
    input: &AdvisorInput,
    min_window: u32,
    max_window: u32,
    mut each: impl FnMut(Candidate),
) -> Result<(), FreqError> {
    check_positive("min_load_inertia", "> 0 kg·m²", input.min_load_inertia)?;
    if input.max_load_inertia < input.min_load_inertia || !input.max_load_inertia.is_finite() {
        return Err(InvalidValue::new(
            "max_load_inertia",
            ">= min_load_inertia kg·m²",
            input.max_load_inertia,
        )
        .into());
    }
    check_positive("stroke", "> 0 rad", input.stroke)?;
    check_positive("movement_time", "> 0 s", input.movement_time)?;
    if min_window < 2 {
        return Err(InvalidValue::new("min_window", ">= 2 samples", f64::from(min_window)).into());
    }
    if max_window < min_window {
        return Err(InvalidValue::new("max_window", ">= min_window", f64::from(max_window)).into());
    }
    let low = ClosedLoop::new(&input.axis, input.min_load_inertia, input.gains)?;
    low.check_stable()?;
    let high = ClosedLoop::new(&input.axis, input.max_load_inertia, input.gains)?;
    high.check_stable()?;
    let a = &input.axis;
    for window in (min_window..=max_window).rev() {
        let f = 1.0 / (f64::from(window) * a.sample_time);
        let (jls, _) = switching_inertia(a.rotor_inertia, a.stiffness, a.damping, 2.0 * PI * f);
        each(Candidate {
            frequency_hz: f,
            window,
            g3_gain: high.responses(f).2.abs(),
            amplitude_for_dpr: high.amplitude_for_dpr(
                MIN_DPR,
                f,
                input.stroke,
                input.movement_time,
            ),
            crosses_switching: input.min_load_inertia < jls && jls < input.max_load_inertia,
            meets_window_guideline: window >= MIN_WINDOW,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::test_support::{J_L_MAX, reference_loop};
    use crate::reference;

    /// The reference mechanism: at 80 Hz the stroke stays below J_ls, at 160 Hz it crosses it.
    #[test]
    fn advisor_flags_switching_and_window() {
        let input = AdvisorInput {
            axis: reference::axis(),
            gains: reference::controller(),
            min_load_inertia: 0.001384,
            max_load_inertia: J_L_MAX,
            stroke: reference::STROKE,
            movement_time: 10.0 * reference::cycle().t_ba,
        };
        let mut seen = std::vec::Vec::new();
        advise(&input, 20, 60, |c| seen.push(c)).unwrap();
        assert_eq!(seen.len(), 41);
        let at = |n: u32| *seen.iter().find(|c| c.window == n).unwrap();
        let c80 = at(50);
        assert!((c80.frequency_hz - 80.0).abs() < 1e-9);
        assert!(!c80.crosses_switching && c80.meets_window_guideline);
        assert!((c80.g3_gain - reference_loop().responses(80.0).2.abs()).abs() < 1e-15);
        // DPR exactly 0.05 with the advised amplitude.
        let cl = reference_loop();
        let dpr = cl.dpr(
            c80.amplitude_for_dpr,
            80.0,
            input.stroke,
            input.movement_time,
        );
        assert!((dpr - MIN_DPR).abs() < 1e-12);
        let c160 = at(25);
        assert!(c160.crosses_switching && !c160.meets_window_guideline);
        assert!(advise(&input, 1, 60, |_| {}).is_err());
        assert!(advise(&input, 60, 20, |_| {}).is_err());
    }
}

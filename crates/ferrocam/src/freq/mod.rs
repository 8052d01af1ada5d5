//! Frequency analysis of the two-mass axis under the cascade controller (Vanbecelaere et al.
//! 2022, §2.1 and §3.2): the plant H(jω) (eq. 2), the closed-loop responses G1, G2, G3
//! (eq. 18), the −3 dB bandwidth of G1, the disturbance-to-position ratio (DPR, eq. 20), the
//! modulus M(J_l) (eq. 15), the switching inertia J_ls (eq. 23, corrected: as printed it
//! repeats D and loses A) and an advisor for the tracking frequency of the inertia
//! estimator.
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).
//!
//! Frequencies are in Hz at the API (`f`), angular frequencies ω = 2πf in rad/s inside.
//!
//! ```
//! use ferrocam::freq::ClosedLoop;
//! use ferrocam::reference;
//! // The reference axis at its largest load inertia (`ferrocam::reference`).
//! let cl = ClosedLoop::new(&reference::axis(), 0.008867, reference::controller())?;
//! cl.check_stable()?;
//! assert!((cl.bandwidth()? - 3.71).abs() < 0.05);
//! let dpr = cl.dpr(5.0, 80.0, reference::STROKE, 10.0 * reference::cycle().t_ba);
//! assert!(dpr > ferrocam::freq::MIN_DPR);
//! # Ok::<(), ferrocam::freq::FreqError>(())
//! ```

mod advisor;
mod modulus;
mod stability;

pub use advisor::{AdvisorInput, Candidate, MIN_WINDOW, advise};
pub use modulus::{modulus, switching_inertia};
pub use stability::{STABILITY_SCAN, check_stable_along};

use crate::control::ControllerGains;
use crate::error::{InvalidValue, check_positive};
use crate::machine::Axis;
use crate::math::{log10, powf};
use crate::numerics::Complex;
use core::f64::consts::PI;

/// Why a frequency analysis was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FreqError {
    /// A parameter broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The closed loop has a pole in the right half plane (or on the axis).
    #[error(
        "the controller gains K_pp = {position_gain} 1/s, K_ps = {speed_gain} N·m·s/rad, K_is = {integral_gain} 1/s make the loop unstable at load inertia {load_inertia} kg·m² (Routh–Hurwitz on the characteristic polynomial)"
    )]
    Unstable {
        /// K_pp [1/s].
        position_gain: f64,
        /// K_ps [N·m·s/rad].
        speed_gain: f64,
        /// K_is [1/s].
        integral_gain: f64,
        /// The load inertia at which the check failed [kg·m²].
        load_inertia: f64,
    },
    /// The loop is stable in continuous time, but the controller sampled at t_s is not: a
    /// pole of the sampled loop lies on or outside the unit circle.
    #[error(
        "the controller gains K_pp = {position_gain} 1/s, K_ps = {speed_gain} N·m·s/rad, K_is = {integral_gain} 1/s make the loop unstable when sampled at t_s = {sample_time} s, at load inertia {load_inertia} kg·m² (a pole of the sampled loop lies outside the unit circle; lower the gains or the sample time)"
    )]
    UnstableSampled {
        /// t_s \[s\].
        sample_time: f64,
        /// K_pp [1/s].
        position_gain: f64,
        /// K_ps [N·m·s/rad].
        speed_gain: f64,
        /// K_is [1/s].
        integral_gain: f64,
        /// The load inertia at which the check failed [kg·m²].
        load_inertia: f64,
    },
    /// |G1| does not fall below 1/√2 below the search limit.
    #[error("|G1| stays above -3 dB up to {limit_hz} Hz: no bandwidth found")]
    NoBandwidth {
        /// Highest frequency searched \[Hz\].
        limit_hz: f64,
    },
}

/// The two-mass axis at one load inertia (the linearization of eq. 1 that gives eq. 2),
/// under the cascade controller of eq. (17).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoop {
    /// Rotor inertia J_r [kg·m²].
    pub rotor_inertia: f64,
    /// Load inertia J_l [kg·m²].
    pub load_inertia: f64,
    /// Coupling stiffness k [N·m/rad].
    pub stiffness: f64,
    /// Coupling damping b [N·m·s/rad].
    pub damping: f64,
    /// Controller sample time t_s \[s\].
    pub sample_time: f64,
    /// Controller gains.
    pub gains: ControllerGains,
}

impl ClosedLoop {
    /// The loop of `axis` at load inertia `load_inertia` [kg·m²] with `gains`, validated.
    ///
    /// # Errors
    /// [`FreqError::Invalid`] for a bad axis, gain or inertia (J_l must be > 0).
    pub fn new(axis: &Axis, load_inertia: f64, gains: ControllerGains) -> Result<Self, FreqError> {
        axis.validate()?;
        gains.validate()?;
        check_positive("load_inertia", "> 0 kg·m²", load_inertia)?;
        Ok(Self {
            rotor_inertia: axis.rotor_inertia,
            load_inertia,
            stiffness: axis.stiffness,
            damping: axis.damping,
            sample_time: axis.sample_time,
            gains,
        })
    }

    /// H(jω) = θ̇/T of the two-mass plant at `f` \[Hz\] (eq. 2) [(rad/s)/(N·m)].
    #[must_use]
    pub fn plant(&self, f: f64) -> Complex {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let (jr, jl, k, b) = (
            self.rotor_inertia,
            self.load_inertia,
            self.stiffness,
            self.damping,
        );
        let num = Complex::from(jl) * s * s + Complex::from(b) * s + Complex::from(k);
        let den = (Complex::from(jr * jl) * s * s
            + Complex::from((jr + jl) * b) * s
            + Complex::from((jr + jl) * k))
            * s;
        num / den
    }

    /// The three closed-loop responses (G1, G2, G3) at `f` \[Hz\] (eq. 18):
    /// G1 = θ/θ* [-], G2 = θ̇/θ* [1/s], G3 = θ̇/T_inj [(rad/s)/(N·m)].
    #[must_use]
    pub fn responses(&self, f: f64) -> (Complex, Complex, Complex) {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let h = self.plant(f);
        let cp = Complex::from(self.gains.position_gain);
        let cs = Complex::from(self.gains.speed_gain)
            * (Complex::from(1.0) + Complex::from(self.gains.integral_gain) / s);
        let den = (Complex::from(1.0) + cs * h) * s + cp * cs * h;
        let g1 = cp * cs * h / den;
        (g1, g1 * s, h * s / den)
    }

    /// The −3 dB bandwidth of G1 \[Hz\]: the lowest frequency at which |G1| falls to 1/√2,
    /// found on a logarithmic grid of 200 points per decade from 1 mHz and refined by
    /// bisection to 1e-9 Hz.
    ///
    /// # Errors
    /// [`FreqError::NoBandwidth`] if |G1| stays above 1/√2 up to 100 kHz.
    pub fn bandwidth(&self) -> Result<f64, FreqError> {
        const LIMIT_HZ: f64 = 1e5;
        let level = core::f64::consts::FRAC_1_SQRT_2;
        let below = |f: f64| self.responses(f).0.abs() < level;
        let mut lo = 1e-3;
        let step = powf(10.0, 1.0 / 200.0);
        while lo < LIMIT_HZ {
            let hi = lo * step;
            if below(hi) {
                let (mut a, mut b) = (lo, hi);
                while b - a > 1e-9 {
                    let mid = 0.5 * (a + b);
                    if below(mid) {
                        b = mid;
                    } else {
                        a = mid;
                    }
                }
                return Ok(0.5 * (a + b));
            }
            lo = hi;
        }
        Err(FreqError::NoBandwidth { limit_hz: LIMIT_HZ })
    }

    /// The disturbance-to-position ratio of eq. (20): A |G3(f)| / ((Δθ/2) |G2(f_PTP)|) with
    /// f_PTP = 1/(2 t_PTP) (eq. 19). `amplitude` A [N·m] and `frequency` f \[Hz\] of the
    /// injected torque, `stroke` Δθ \[rad\], `movement_time` t_PTP \[s\] (already slowed down if
    /// the estimation movement is). Vanbecelaere et al. 2022 ask for DPR ≥ 0.05 ([`MIN_DPR`]).
    #[must_use]
    pub fn dpr(&self, amplitude: f64, frequency: f64, stroke: f64, movement_time: f64) -> f64 {
        amplitude * self.responses(frequency).2.abs()
            / self.profile_speed_gain(stroke, movement_time)
    }

    /// The amplitude A [N·m] that gives DPR = `target` (eq. 20 solved for A).
    #[must_use]
    pub fn amplitude_for_dpr(
        &self,
        target: f64,
        frequency: f64,
        stroke: f64,
        movement_time: f64,
    ) -> f64 {
        target * self.profile_speed_gain(stroke, movement_time) / self.responses(frequency).2.abs()
    }

    /// (Δθ/2) |G2(f_PTP)|, the speed amplitude the profile itself causes (eq. 19).
    fn profile_speed_gain(&self, stroke: f64, movement_time: f64) -> f64 {
        0.5 * stroke * self.responses(1.0 / (2.0 * movement_time)).1.abs()
    }
}

/// The minimum disturbance-to-position ratio of Vanbecelaere et al. 2022 (eq. 20).
pub const MIN_DPR: f64 = 0.05;

/// Gain in dB: 20 log10 |z|.
#[must_use]
pub fn db(z: Complex) -> f64 {
    20.0 * log10(z.abs())
}

/// What the tests of this module and its parts share.
#[cfg(test)]
mod test_support {
    use super::ClosedLoop;
    use crate::reference;

    /// The maximum load inertia of the reference mechanism [kg·m²].
    pub const J_L_MAX: f64 = 0.008867;

    pub fn reference_loop() -> ClosedLoop {
        ClosedLoop::new(&reference::axis(), J_L_MAX, reference::controller()).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    use test_support::reference_loop;

    #[test]
    fn reference_closed_loop_figures() {
        let cl = reference_loop();
        let bw = cl.bandwidth().unwrap();
        let g3 = cl.responses(80.0).2.abs();
        let dpr = cl.dpr(5.0, 80.0, reference::STROKE, 10.0 * reference::cycle().t_ba);
        // The reference mechanism's closed-loop figures, with their tolerances.
        assert!((bw - 3.71).abs() <= 0.05, "f_BW = {bw} Hz");
        assert!((g3 - 0.091).abs() <= 0.003, "|G3(80 Hz)| = {g3}");
        assert!((dpr - 0.057).abs() <= 0.003, "DPR = {dpr}");
    }

    #[test]
    fn bandwidth_is_the_first_crossing() {
        let cl = reference_loop();
        let bw = cl.bandwidth().unwrap();
        assert!((cl.responses(bw).0.abs() - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
        // Brute force: no earlier crossing on a 1 mHz grid.
        let mut f = 1e-3;
        while f < bw - 1e-3 {
            assert!(
                cl.responses(f).0.abs() > core::f64::consts::FRAC_1_SQRT_2,
                "{f}"
            );
            f += 1e-3;
        }
    }
}

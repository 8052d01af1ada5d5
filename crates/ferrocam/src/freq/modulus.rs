//! The modulus of the two-mass plant as a function of the load inertia, and the inertia
//! where it turns (the estimator's switching point).

use crate::math::sqrt;

/// The modulus M = |H(jω)| [(rad/s)/(N·m)] of the two-mass plant at angular frequency
/// `omega` [rad/s] as a function of the load inertia `load_inertia` (Vanbecelaere et al. 2022, eq. 15).
#[must_use]
pub fn modulus(
    rotor_inertia: f64,
    load_inertia: f64,
    stiffness: f64,
    damping: f64,
    omega: f64,
) -> f64 {
    let (jr, jl, k, b, w) = (rotor_inertia, load_inertia, stiffness, damping, omega);
    let num = b * b * w * w + (jl * w * w - k) * (jl * w * w - k);
    let re = jr * jl * w * w * w - k * w * jl - k * w * jr;
    let im = b * w * w * (jl + jr);
    sqrt(num / (re * re + im * im))
}

/// The switching inertia J_ls [kg·m²] at angular frequency `omega` [rad/s], where
/// dM/dJ_l = 0 (Vanbecelaere et al. 2022, eq. 23 corrected: as printed it repeats D and
/// loses A): below it the estimator must take the root
/// J_l1 of the inverted eq. (15), above it J_l2. Also returns M_s = M(J_ls).
#[must_use]
pub fn switching_inertia(
    rotor_inertia: f64,
    stiffness: f64,
    damping: f64,
    omega: f64,
) -> (f64, f64) {
    let (jr, k, b, w) = (rotor_inertia, stiffness, damping, omega);
    let (w2, b2, k2) = (w * w, b * b, k * k);
    let d = b2 * w2 + k2;
    let a = d * (d - 2.0 * jr * k * w2);
    let bb = 4.0 * jr * jr * b2 * w2 * w2 * w2 + b2 * b2 * w2 * w2 + 2.0 * b2 * k2 * w2 + k2 * k2;
    let c = 2.0 * w2 * (jr * b2 * w2 * w2 - jr * k2 * w2 + b2 * k * w2 + k2 * k);
    let jls = (a + d * sqrt(bb)) / c;
    (jls, modulus(jr, jls, k, b, omega))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::ClosedLoop;
    use crate::freq::test_support::J_L_MAX;
    use crate::reference;
    use core::f64::consts::PI;

    /// Eq. (15) written out is an independent formula for |H(jω)| (eq. 2).
    #[test]
    fn modulus_is_the_plant_gain() {
        let axis = reference::axis();
        for jl in [0.001384, 0.004332, J_L_MAX, 0.02] {
            let cl = ClosedLoop::new(&axis, jl, reference::controller()).unwrap();
            for f in [1.0, 20.0, 80.0, 110.0, 160.0, 400.0] {
                let m = modulus(
                    axis.rotor_inertia,
                    jl,
                    axis.stiffness,
                    axis.damping,
                    2.0 * PI * f,
                );
                let h = cl.plant(f).abs();
                assert!((m - h).abs() <= 1e-12 * h, "J_l {jl} f {f}: {m} vs {h}");
            }
        }
    }

    /// The switching inertias at 80 and 160 Hz of the reference axis, re-derived from the
    /// corrected eq. (23) (to 6 decimals, so ±5e-7, half a unit of the last digit) and
    /// dM/dJ_l = 0 there by central differences.
    #[test]
    fn switching_inertia_matches_spec_and_is_stationary() {
        let (jr, k, b) = (0.0032, 4220.0, 0.4);
        for (f, jls_spec, ms_spec) in [(80.0, 0.016733, 0.005662), (160.0, 0.004185, 0.022380)] {
            let w = 2.0 * PI * f;
            let (jls, ms) = switching_inertia(jr, k, b, w);
            assert!((jls - jls_spec).abs() <= 5e-7, "{f} Hz: J_ls {jls}");
            assert!((ms - ms_spec).abs() <= 5e-7, "{f} Hz: M_s {ms}");
            let h = 1e-7 * jls;
            let slope = (modulus(jr, jls + h, k, b, w) - modulus(jr, jls - h, k, b, w)) / (2.0 * h);
            let scale = ms / jls; // a slope of order M/J
            assert!(slope.abs() < 1e-6 * scale, "{f} Hz: dM/dJ = {slope}");
        }
    }
}

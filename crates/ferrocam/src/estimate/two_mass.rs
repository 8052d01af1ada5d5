//! The two-mass model at one frequency: modulus M(J_l) (eq. 15), its inverse J_l(M) with
//! both roots (eq. 16), and the switching point (J_ls, M_s) (eq. 23).

use crate::error::{InvalidValue, check_non_negative, check_positive};
use crate::machine::Axis;
use crate::math::sqrt;

/// Rotor, coupling and damping of the two-mass model (paper §2.1, eq. 1–2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoMass {
    /// Rotor inertia J_r [kg·m²].
    pub rotor_inertia: f64,
    /// Coupling stiffness k [N·m/rad].
    pub stiffness: f64,
    /// Coupling damping b [N·m·s/rad].
    pub damping: f64,
}

impl TwoMass {
    /// The two-mass part of an [`Axis`].
    #[must_use]
    pub fn from_axis(axis: &Axis) -> Self {
        Self {
            rotor_inertia: axis.rotor_inertia,
            stiffness: axis.stiffness,
            damping: axis.damping,
        }
    }

    /// Checks J_r > 0, k > 0, b ≥ 0.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first bad field.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("rotor_inertia", "> 0 kg·m²", self.rotor_inertia)?;
        check_positive("stiffness", "> 0 N·m/rad", self.stiffness)?;
        check_non_negative("damping", ">= 0 N·m·s/rad", self.damping)?;
        Ok(())
    }

    /// Modulus M = |θ̇/T|(jω) [(rad/s)/(N·m)] of H(s) (eq. 2) at load inertia `load_inertia`
    /// [kg·m²] and angular frequency `omega` [rad/s]: eq. (15).
    #[must_use]
    pub fn modulus(&self, load_inertia: f64, omega: f64) -> f64 {
        let (jr, k, b, jl, w) = (
            self.rotor_inertia,
            self.stiffness,
            self.damping,
            load_inertia,
            omega,
        );
        let w2 = w * w;
        let spring = jl * w2 - k;
        let num = b * b * w2 + spring * spring;
        let real = jr * jl * w2 * w - k * w * (jl + jr);
        let imag = b * w2 * (jl + jr);
        sqrt(num / (real * real + imag * imag))
    }

    /// The switching point at `omega` [rad/s]: the load inertia J_ls where dM/dJ_l = 0 and
    /// the modulus there, M_s = M(J_ls) (eq. 23 as SPEC §3 corrects it, and eq. 15).
    /// Below J_ls the lower root of eq. (16) is the true inertia, above it the upper one.
    #[must_use]
    pub fn switching_point(&self, omega: f64) -> SwitchingPoint {
        let (jr, k, b, w) = (self.rotor_inertia, self.stiffness, self.damping, omega);
        let (w2, b2, k2) = (w * w, b * b, k * k);
        let d = b2 * w2 + k2;
        let a = d * (d - 2.0 * jr * k * w2);
        let disc =
            4.0 * jr * jr * b2 * w2 * w2 * w2 + b2 * b2 * w2 * w2 + 2.0 * b2 * k2 * w2 + k2 * k2;
        let c = 2.0 * w2 * (jr * b2 * w2 * w2 - jr * k2 * w2 + b2 * k * w2 + k2 * k);
        let inertia = (a + d * sqrt(disc)) / c;
        SwitchingPoint {
            inertia,
            modulus: self.modulus(inertia, omega),
        }
    }

    /// Both load inertias with modulus `modulus` at `omega` (eq. 16); see
    /// [`ModulusToInertia::roots`].
    #[must_use]
    pub fn inertia_roots(&self, modulus: f64, omega: f64) -> InertiaRoots {
        ModulusToInertia::new(*self, omega).roots_from_sqr(modulus * modulus)
    }
}

/// Where the two roots of eq. (16) meet (eq. 23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchingPoint {
    /// J_ls [kg·m²].
    pub inertia: f64,
    /// M_s = M(J_ls) [(rad/s)/(N·m)]: the smallest modulus a positive load inertia gives.
    pub modulus: f64,
}

/// The two solutions of eq. (16) for one modulus: `lower` = J_l1, the true inertia when
/// J_l ≤ J_ls, and `upper` = J_l2, the true one when J_l ≥ J_ls. Both NaN when the modulus
/// is below M_s (no real solution). A root may be negative or huge where it has no
/// physical meaning (at 80 Hz J_l2 is negative over the whole reference stroke).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaRoots {
    /// J_l1 = (A + √B)/C [kg·m²].
    pub lower: f64,
    /// J_l2 = (A − √B)/C [kg·m²].
    pub upper: f64,
}

/// The conversion M → J_l at one frequency with its M-independent factors precomputed:
/// a handful of multiplications and one square root per call.
///
/// Eq. (15) squared and cleared of fractions is a quadratic a J_l² + b_q J_l + c = 0
/// (SPEC §3) with a = M²α − ω⁴, b_q = 2ω²(M²β + k), c = γ(M²J_r²ω² − 1). Its roots are
/// taken in the cancellation-free form (q = −(b_q + sgn(b_q)√Δ)/2, roots q/a and c/q), and
/// J_l1 is the root (−b_q + √Δ)/(2a) — the paper's (A + √B)/C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModulusToInertia {
    /// ω²(J_r ω² − k)² + b²ω⁴.
    alpha: f64,
    /// J_r (k² + b²ω² − k J_r ω²).
    beta: f64,
    /// k² + b²ω².
    gamma: f64,
    omega: f64,
    stiffness: f64,
    rotor_inertia: f64,
}

impl ModulusToInertia {
    /// The conversion for `model` at angular frequency `omega` [rad/s].
    #[must_use]
    pub fn new(model: TwoMass, omega: f64) -> Self {
        let (jr, k, b, w) = (model.rotor_inertia, model.stiffness, model.damping, omega);
        let w2 = w * w;
        let detune = jr * w2 - k;
        Self {
            alpha: w2 * detune * detune + b * b * w2 * w2,
            beta: jr * (k * k + b * b * w2 - k * jr * w2),
            gamma: k * k + b * b * w2,
            omega,
            stiffness: k,
            rotor_inertia: jr,
        }
    }

    /// Angular frequency ω [rad/s].
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Both roots of eq. (16) for modulus `modulus` [(rad/s)/(N·m)].
    #[must_use]
    pub fn roots(&self, modulus: f64) -> InertiaRoots {
        self.roots_from_sqr(modulus * modulus)
    }

    /// Both roots of eq. (16) for the squared modulus M² (what two DFT bins give without a
    /// square root).
    #[inline]
    #[must_use]
    pub fn roots_from_sqr(&self, modulus_sqr: f64) -> InertiaRoots {
        let w2 = self.omega * self.omega;
        let jr = self.rotor_inertia;
        let a = modulus_sqr * self.alpha - w2 * w2;
        let bq = 2.0 * w2 * (modulus_sqr * self.beta + self.stiffness);
        let c = self.gamma * (modulus_sqr * jr * jr * w2 - 1.0);
        let disc = bq * bq - 4.0 * a * c;
        if disc.is_nan() || disc < 0.0 {
            return InertiaRoots {
                lower: f64::NAN,
                upper: f64::NAN,
            };
        }
        let root = sqrt(disc);
        // J_l1 = (−b_q + √Δ)/(2a), J_l2 = (−b_q − √Δ)/(2a), each from the form without
        // cancellation; J_l1·J_l2 = c/a.
        if bq >= 0.0 {
            let q = -(bq + root);
            InertiaRoots {
                lower: 2.0 * c / q,
                upper: q / (2.0 * a),
            }
        } else {
            let q = root - bq;
            InertiaRoots {
                lower: q / (2.0 * a),
                upper: 2.0 * c / q,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    fn reference() -> TwoMass {
        TwoMass::from_axis(&crate::reference::axis())
    }

    /// SPEC §3 check values, given to 5 significant digits there.
    #[test]
    fn switching_points_match_the_spec() {
        let m = reference();
        let s80 = m.switching_point(2.0 * PI * 80.0);
        assert!((s80.inertia - 0.016733).abs() < 5e-7, "{s80:?}");
        assert!((s80.modulus - 0.005662).abs() < 5e-7, "{s80:?}");
        let s160 = m.switching_point(2.0 * PI * 160.0);
        assert!((s160.inertia - 0.004185).abs() < 5e-7, "{s160:?}");
        assert!((s160.modulus - 0.022380).abs() < 5e-7, "{s160:?}");
    }

    /// The switching point is the minimum of M over J_l (independent check by brute force
    /// on a fine grid) and the two roots meet there.
    #[test]
    fn switching_point_is_the_minimum_of_the_modulus() {
        let m = reference();
        for f in [80.0, 160.0, 300.0] {
            let w = 2.0 * PI * f;
            let s = m.switching_point(w);
            let (mut best_j, mut best_m) = (0.0, f64::INFINITY);
            for i in 1..200_000 {
                let j = i as f64 * 1e-7;
                let mj = m.modulus(j, w);
                if mj < best_m {
                    (best_j, best_m) = (j, mj);
                }
            }
            // Grid step 1e-7 kg·m²; M is flat at the minimum, so J within two steps.
            assert!(
                (best_j - s.inertia).abs() < 2e-7,
                "{f} Hz: {best_j} vs {s:?}"
            );
            assert!(best_m >= s.modulus * (1.0 - 1e-12));
            let r = m.inertia_roots(s.modulus * (1.0 + 1e-12), w);
            // Δ ∝ (M − M_s): roots separated by ~sqrt(1e-12) relative.
            assert!((r.lower - s.inertia).abs() < 1e-5 * s.inertia, "{r:?}");
            assert!((r.upper - s.inertia).abs() < 1e-5 * s.inertia, "{r:?}");
            assert!(m.inertia_roots(s.modulus * 0.999, w).lower.is_nan());
        }
    }

    /// The paper's closed form (A ± √B)/C of eq. (16), with A as SPEC §3 corrects it: the
    /// quadratic's roots are the same numbers, lower = +√B.
    #[test]
    fn roots_agree_with_the_papers_closed_form() {
        let m = reference();
        let (jr, k, b) = (m.rotor_inertia, m.stiffness, m.damping);
        for f in [80.0, 160.0] {
            let w = 2.0 * PI * f;
            for jl in [0.0007, 0.001384, 0.004, 0.0045, 0.008867, 0.0133, 0.05] {
                let mm = m.modulus(jl, w);
                let m2 = mm * mm;
                let a = (k * jr - b * b) * m2 * jr * w.powi(3) - (m2 * jr * k + 1.0) * k * w;
                let bb = -m2 * m2 * jr.powi(4) * b * b * w.powi(8)
                    + 2.0 * m2 * jr * jr * b * b * w.powi(6)
                    + (m2 * b * b - 1.0) * b * b * w.powi(4)
                    + 2.0 * m2 * b * b * k * k * w * w
                    + m2 * k.powi(4);
                let c = m2 * jr * jr * w.powi(5)
                    - (2.0 * m2 * jr * k - m2 * b * b + 1.0) * w.powi(3)
                    + m2 * k * k * w;
                let r = m.inertia_roots(mm, w);
                // The closed form cancels in A ± √B; 1e-9 relative is what it keeps.
                let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs();
                assert!(close(r.lower, (a + bb.sqrt()) / c), "{f} Hz {jl}: {r:?}");
                assert!(close(r.upper, (a - bb.sqrt()) / c), "{f} Hz {jl}: {r:?}");
            }
        }
    }

    #[test]
    fn modulus_is_the_gain_of_the_transfer_function() {
        // |H(jω)| of eq. (2) evaluated with complex arithmetic, independently of eq. (15).
        let m = reference();
        let (jr, k, b) = (m.rotor_inertia, m.stiffness, m.damping);
        for (jl, f) in [(0.001384, 80.0), (0.008867, 160.0), (0.02, 35.0)] {
            let w = 2.0 * PI * f;
            let (nr, ni) = (k - jl * w * w, b * w);
            let (dr, di) = (
                -(jr + jl) * b * w * w,
                -jr * jl * w.powi(3) + (jr + jl) * k * w,
            );
            let h = ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt();
            assert!((m.modulus(jl, w) - h).abs() < 1e-14 * h);
        }
        assert!(m.validate().is_ok());
        let bad = TwoMass { damping: -0.1, ..m };
        assert_eq!(bad.validate().unwrap_err().name, "damping");
    }
}

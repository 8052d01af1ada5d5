//! Modulus → load inertia: both roots of the inverted eq. (15) of Vanbecelaere et al. 2022,
//! i.e. their eq. (16) with its A corrected (the round trip J_l → M → J_l is tested). The
//! modulus itself and the switching point (J_ls, M_s) of eq. (23) are
//! [`crate::freq::modulus`] and [`crate::freq::switching_inertia`].

use crate::machine::Axis;
use crate::math::sqrt;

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

/// The conversion M → J_l for the two-mass model of an axis (J_r, k, b) at one frequency,
/// with its M-independent factors precomputed: a handful of multiplications and one square
/// root per call.
///
/// Eq. (15) squared and cleared of fractions is a quadratic a J_l² + b_q J_l + c = 0
/// with a = M²α − ω⁴, b_q = 2ω²(M²β + k), c = γ(M²J_r²ω² − 1). Its roots are
/// taken in the cancellation-free form (q = −(b_q + sgn(b_q)√Δ)/2, roots q/a and c/q), and
/// J_l1 is the root (−b_q + √Δ)/(2a) — the (A + √B)/C of Vanbecelaere et al. 2022.
///
/// Conditioning: near J_ls, dM/dJ_l → 0, so a relative error ε of M moves the root by
/// about ε/(2x) relative, x = |J_l − J_ls|/J_ls. With M exact to rounding (ε ≈ 10⁻¹⁶) the
/// round trip J_l → M → J_l keeps 10⁻⁹ except within x ≲ 10⁻⁷ of the switching point; no
/// inverse of M can do better there, since M itself is flat.
///
/// ```
/// use ferrocam::estimate::ModulusToInertia;
/// use ferrocam::freq::modulus;
/// let axis = ferrocam::reference::axis();
/// let omega = 2.0 * core::f64::consts::PI * 80.0;
/// let m = modulus(axis.rotor_inertia, 0.004, axis.stiffness, axis.damping, omega);
/// let roots = ModulusToInertia::new(&axis, omega).roots(m);
/// assert!((roots.lower - 0.004).abs() < 1e-12);
/// ```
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
    /// The conversion for `axis`'s J_r, k, b at angular frequency `omega` [rad/s].
    #[must_use]
    pub fn new(axis: &Axis, omega: f64) -> Self {
        let (jr, k, b, w) = (axis.rotor_inertia, axis.stiffness, axis.damping, omega);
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
    use crate::freq::{modulus, switching_inertia};
    use core::f64::consts::PI;
    use proptest::prelude::*;

    fn axis() -> Axis {
        crate::reference::axis()
    }

    fn m_of(jl: f64, w: f64) -> f64 {
        let a = axis();
        modulus(a.rotor_inertia, jl, a.stiffness, a.damping, w)
    }

    /// The two roots meet at the switching point of eq. (23), which is the minimum of M over
    /// J_l (brute force on a fine grid); below M_s there is no root.
    #[test]
    fn roots_meet_at_the_minimum_of_the_modulus() {
        let a = axis();
        for f in [80.0, 160.0, 300.0] {
            let w = 2.0 * PI * f;
            let (js, ms) = switching_inertia(a.rotor_inertia, a.stiffness, a.damping, w);
            let (mut best_j, mut best_m) = (0.0, f64::INFINITY);
            for i in 1..200_000 {
                let j = i as f64 * 1e-7;
                let mj = m_of(j, w);
                if mj < best_m {
                    (best_j, best_m) = (j, mj);
                }
            }
            // Grid step 1e-7 kg·m²; M is flat at the minimum, so J within two steps.
            assert!((best_j - js).abs() < 2e-7, "{f} Hz: {best_j} vs {js}");
            let conv = ModulusToInertia::new(&a, w);
            let r = conv.roots(ms * (1.0 + 1e-12));
            // Δ ∝ (M − M_s): the roots are ~sqrt(1e-12) apart, relative.
            assert!((r.lower - js).abs() < 1e-5 * js, "{r:?}");
            assert!((r.upper - js).abs() < 1e-5 * js, "{r:?}");
            assert!(r.lower < js && js < r.upper);
            assert!(conv.roots(ms * 0.999).lower.is_nan());
        }
    }

    /// The closed form (A ± √B)/C of eq. (16) of Vanbecelaere et al. 2022, with A corrected, gives
    /// the same numbers, lower = +√B.
    #[test]
    fn roots_agree_with_the_papers_closed_form() {
        let ax = axis();
        let (jr, k, b) = (ax.rotor_inertia, ax.stiffness, ax.damping);
        for f in [80.0, 160.0] {
            let w = 2.0 * PI * f;
            for jl in [0.0007, 0.001384, 0.004, 0.0045, 0.008867, 0.0133, 0.05] {
                let mm = m_of(jl, w);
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
                let r = ModulusToInertia::new(&ax, w).roots(mm);
                // The closed form cancels in A ± √B; 1e-9 relative is what it keeps.
                let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs();
                assert!(close(r.lower, (a + bb.sqrt()) / c), "{f} Hz {jl}: {r:?}");
                assert!(close(r.upper, (a - bb.sqrt()) / c), "{f} Hz {jl}: {r:?}");
            }
        }
    }

    /// The built-in mechanism: the reference stroke's inertia range [kg·m²].
    const J_MIN: f64 = 0.001384;
    const J_MAX: f64 = 0.008867;

    proptest! {
        /// Round trip J_l → M (eq. 15) → the root on J_l's side of J_ls, over
        /// 0.5·J_l,min … 1.5·J_l,max at 80 Hz and 160 Hz: 1e-9 relative. (Within ~1e-7
        /// relative of J_ls no inverse can keep 1e-9 — see the type's doc; a uniform draw
        /// lands there with probability ~1e-5 per run.)
        #[test]
        fn round_trip(jl in 0.5 * J_MIN..1.5 * J_MAX, high in proptest::bool::ANY) {
            let ax = axis();
            let f = if high { 160.0 } else { 80.0 };
            let w = 2.0 * PI * f;
            let (js, _) = switching_inertia(ax.rotor_inertia, ax.stiffness, ax.damping, w);
            let r = ModulusToInertia::new(&ax, w).roots(m_of(jl, w));
            let back = if jl <= js { r.lower } else { r.upper };
            prop_assert!((back - jl).abs() <= 1e-9 * jl, "{} Hz: {} -> {:?}", f, jl, r);
        }
    }

    /// The band where the round trip is limited by the flatness of M, measured: at
    /// x = 1e-6 from J_ls the error is still below 1e-9; at J_ls itself it is ~1e-8.
    #[test]
    fn conditioning_near_the_switching_point() {
        let ax = axis();
        let w = 2.0 * PI * 160.0;
        let (js, _) = switching_inertia(ax.rotor_inertia, ax.stiffness, ax.damping, w);
        let conv = ModulusToInertia::new(&ax, w);
        for x in [1e-6, 1e-5, 1e-3] {
            let below = js * (1.0 - x);
            let above = js * (1.0 + x);
            let rb = conv.roots(m_of(below, w)).lower;
            let ra = conv.roots(m_of(above, w)).upper;
            assert!(
                (rb - below).abs() <= 1e-9 * below,
                "x = {x}: {rb} vs {below}"
            );
            assert!(
                (ra - above).abs() <= 1e-9 * above,
                "x = {x}: {ra} vs {above}"
            );
        }
    }
}

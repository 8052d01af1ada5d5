//! Stability of the closed loop: Routh–Hurwitz on the continuous characteristic polynomial,
//! and the loop as the simulator samples it (zero-order-hold plant by the matrix exponential,
//! Faddeev–LeVerrier, Routh–Hurwitz after the bilinear map).

use super::{ClosedLoop, FreqError};
use crate::control::ControllerGains;
use crate::load::Load;
use crate::machine::Axis;
use crate::numerics::{expm, mat_mul};

impl ClosedLoop {
    /// Coefficients (highest power first) of the closed-loop characteristic polynomial
    /// s³ D'(s) + K_ps (s + K_is)(s + K_pp) N(s), where H = N / (s D') (eq. 2): the
    /// denominator of eq. (18) multiplied by s² D'(s).
    #[must_use]
    pub fn characteristic_polynomial(&self) -> [f64; 6] {
        let (jr, jl, k, b) = (
            self.rotor_inertia,
            self.load_inertia,
            self.stiffness,
            self.damping,
        );
        let g = &self.gains;
        // D' = d2 s² + d1 s + d0 and N = n2 s² + n1 s + n0.
        let (d2, d1, d0) = (jr * jl, (jr + jl) * b, (jr + jl) * k);
        let (n2, n1, n0) = (jl, b, k);
        // q = K_ps (s + K_is)(s + K_pp) = q2 s² + q1 s + q0.
        let (q2, q1, q0) = (
            g.speed_gain,
            g.speed_gain * (g.integral_gain + g.position_gain),
            g.speed_gain * g.integral_gain * g.position_gain,
        );
        [
            d2,
            d1 + q2 * n2,
            d0 + q2 * n1 + q1 * n2,
            q2 * n0 + q1 * n1 + q0 * n2,
            q1 * n0 + q0 * n1,
            q0 * n0,
        ]
    }

    /// Checks that the closed loop is asymptotically stable, first in continuous time (all
    /// roots of [`ClosedLoop::characteristic_polynomial`] in the open left half plane, by
    /// Routh–Hurwitz), then as the simulator runs it, sampled at t_s
    /// ([`ClosedLoop::sampled_characteristic_polynomial`]: all roots inside the unit
    /// circle, by Routh–Hurwitz after the bilinear map z = (1 + w)/(1 − w)). Gains whose
    /// crossover comes near 1/t_s pass the first and fail the second.
    ///
    /// # Errors
    /// [`FreqError::Unstable`] if the continuous loop is unstable,
    /// [`FreqError::UnstableSampled`] if only the sampled one is.
    pub fn check_stable(&self) -> Result<(), FreqError> {
        let g = &self.gains;
        if !routh_stable(self.characteristic_polynomial()) {
            return Err(FreqError::Unstable {
                position_gain: g.position_gain,
                speed_gain: g.speed_gain,
                integral_gain: g.integral_gain,
                load_inertia: self.load_inertia,
            });
        }
        if !schur_stable(self.sampled_characteristic_polynomial()) {
            return Err(FreqError::UnstableSampled {
                sample_time: self.sample_time,
                position_gain: g.position_gain,
                speed_gain: g.speed_gain,
                integral_gain: g.integral_gain,
                load_inertia: self.load_inertia,
            });
        }
        Ok(())
    }

    /// The state matrix of the loop as the simulator runs it, from one controller sample to
    /// the next, for the state (θ, θ̇, θ_l, θ̇_l, ∫e dt) with a zero set-point: at each
    /// sample the controller of eq. (17) (forward-Euler integral, as
    /// [`crate::control::Controller`]) computes T from the measured θ and θ̇, and the
    /// linearized two-mass plant of eq. (1) runs with T held for t_s (exact zero-order-hold
    /// discretization by the matrix exponential).
    #[must_use]
    pub fn sampled_state_matrix(&self) -> [[f64; 5]; 5] {
        let (jr, jl, k, b) = (
            self.rotor_inertia,
            self.load_inertia,
            self.stiffness,
            self.damping,
        );
        // d/dt (θ, θ̇, θ_l, θ̇_l) = A x + B T, augmented to [[A, B], [0, 0]].
        let mut m = [[0.0; 5]; 5];
        m[0][1] = 1.0;
        m[1] = [-k / jr, -b / jr, k / jr, b / jr, 1.0 / jr];
        m[2][3] = 1.0;
        m[3] = [k / jl, b / jl, -k / jl, -b / jl, 0.0];
        let zoh = expm(&m, self.sample_time);
        // T = K_ps (e + K_is I) with e = −K_pp θ − θ̇; I_{k+1} = I_k + t_s e.
        let g = &self.gains;
        let e = [-g.position_gain, -1.0, 0.0, 0.0, 0.0];
        let mut torque = e.map(|c| g.speed_gain * c);
        torque[4] = g.speed_gain * g.integral_gain;
        let mut a = [[0.0; 5]; 5];
        for i in 0..4 {
            for j in 0..5 {
                // The fifth column of `zoh` is the held torque's effect Γ.
                let own = if j < 4 { zoh[i][j] } else { 0.0 };
                a[i][j] = own + zoh[i][4] * torque[j];
            }
        }
        a[4] = e.map(|c| self.sample_time * c);
        a[4][4] = 1.0;
        a
    }

    /// Coefficients (highest power first) of det(z I − Φ_cl), Φ_cl =
    /// [`ClosedLoop::sampled_state_matrix`], by the Faddeev–LeVerrier recursion.
    #[must_use]
    pub fn sampled_characteristic_polynomial(&self) -> [f64; 6] {
        let a = self.sampled_state_matrix();
        let mut c = [0.0; 6];
        c[0] = 1.0;
        // M_0 = 0; M_k = A M_{k−1} + c_{k−1} I; c_k = −tr(A M_k)/k.
        let mut mk = [[0.0; 5]; 5];
        for k in 1..=5 {
            let mut next = mat_mul(&a, &mk);
            for (i, row) in next.iter_mut().enumerate() {
                row[i] += c[k - 1];
            }
            mk = next;
            let am = mat_mul(&a, &mk);
            let trace: f64 = (0..5).map(|i| am[i][i]).sum();
            c[k] = -trace / k as f64;
        }
        c
    }
}

/// Whether every root of the degree-5 polynomial p (highest power first) lies strictly
/// inside the unit circle: the bilinear map z = (1 + w)/(1 − w) takes the unit disc to the
/// left half plane, so Routh–Hurwitz applies to q(w) = (1 − w)⁵ p((1 + w)/(1 − w)).
fn schur_stable(p: [f64; 6]) -> bool {
    // q = Σ p_i (1 + w)^(5−i) (1 − w)^i; polynomials lowest power first while building.
    let mut q = [0.0; 6];
    for (i, &pi) in p.iter().enumerate() {
        let mut term = [0.0; 6];
        term[0] = pi;
        for factor in 0..5 {
            let sign = if factor < 5 - i { 1.0 } else { -1.0 };
            for d in (1..6).rev() {
                term[d] += sign * term[d - 1];
            }
        }
        for d in 0..6 {
            q[d] += term[d];
        }
    }
    // Highest power first, leading coefficient positive (a root at z = −1 makes it 0).
    q.reverse();
    if q[0] < 0.0 {
        q = q.map(|c| -c);
    }
    routh_stable(q)
}

/// Routh–Hurwitz for a degree-5 polynomial a[0] s⁵ + … + a[5]: true if every entry of the
/// first column is > 0 (all roots strictly in the left half plane).
fn routh_stable(a: [f64; 6]) -> bool {
    if !a.iter().all(|c| c.is_finite()) || a[0] <= 0.0 {
        return false;
    }
    let mut upper = [a[0], a[2], a[4]];
    let mut lower = [a[1], a[3], a[5]];
    // Rows s⁴ … s⁰: each must start with a positive entry.
    for _ in 0..5 {
        if lower[0] <= 0.0 {
            return false;
        }
        let next = [
            (lower[0] * upper[1] - upper[0] * lower[1]) / lower[0],
            (lower[0] * upper[2] - upper[0] * lower[2]) / lower[0],
            0.0,
        ];
        upper = lower;
        lower = next;
    }
    true
}

/// Positions at which [`check_stable_along`] checks the loop along the stroke.
pub const STABILITY_SCAN: usize = 64;

/// [`ClosedLoop::check_stable`] at the load inertia of `load` at [`STABILITY_SCAN`] + 1
/// evenly spaced positions on [0, `stroke`] \[rad\]: the loop must be stable wherever the
/// axis is.
///
/// # Errors
/// As [`ClosedLoop::new`] and [`ClosedLoop::check_stable`], for the first position that
/// fails.
pub fn check_stable_along<L: Load + ?Sized>(
    axis: &Axis,
    load: &L,
    stroke: f64,
    gains: ControllerGains,
) -> Result<(), FreqError> {
    for i in 0..=STABILITY_SCAN {
        let theta = stroke * i as f64 / STABILITY_SCAN as f64;
        let jl = load.inertia(theta).0.max(f64::MIN_POSITIVE);
        ClosedLoop::new(axis, jl, gains)?.check_stable()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    use crate::freq::test_support::{J_L_MAX, reference_loop};
    use crate::numerics::Complex;
    use core::f64::consts::PI;

    /// The polynomial is the denominator of eq. (18) times s² D'(s), checked on the jω axis.
    #[test]
    fn characteristic_polynomial_is_the_closed_loop_denominator() {
        let cl = reference_loop();
        let p = cl.characteristic_polynomial();
        let (jr, jl, k, b) = (cl.rotor_inertia, cl.load_inertia, cl.stiffness, cl.damping);
        for f in [0.3, 3.0, 30.0, 300.0] {
            let s = Complex::new(0.0, 2.0 * PI * f);
            let poly = p
                .iter()
                .fold(Complex::from(0.0), |acc, &c| acc * s + Complex::from(c));
            let g = &cl.gains;
            let h = cl.plant(f);
            let cs = Complex::from(g.speed_gain)
                * (Complex::from(1.0) + Complex::from(g.integral_gain) / s);
            let den = (Complex::from(1.0) + cs * h) * s + Complex::from(g.position_gain) * cs * h;
            let d1 = Complex::from(jr * jl) * s * s
                + Complex::from((jr + jl) * b) * s
                + Complex::from((jr + jl) * k);
            let expected = s * s * d1 * den;
            assert!((poly - expected).abs() <= 1e-9 * expected.abs(), "{f} Hz");
        }
    }

    /// Π (x − r_i) for real roots r_i, highest power first.
    fn expand(roots: [f64; 5]) -> [f64; 6] {
        let mut c = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (deg, r) in roots.iter().enumerate() {
            for i in (1..=deg + 1).rev() {
                c[i] -= r * c[i - 1];
            }
        }
        c
    }

    /// The unit-circle test against polynomials with known roots.
    #[test]
    fn schur_agrees_with_known_roots() {
        assert!(schur_stable(expand([0.5, -0.9, 0.99, 0.1, -0.3])));
        assert!(schur_stable(expand([0.9999, 0.0, 0.0, 0.0, 0.0])));
        assert!(!schur_stable(expand([0.5, -0.9, 1.01, 0.1, -0.3])));
        assert!(!schur_stable(expand([0.5, -1.0, 0.2, 0.1, -0.3])));
        assert!(!schur_stable(expand([0.5, -1.001, 0.2, 0.1, -0.3])));
        // A complex pair r e^(±i) times (z − 0.5)³, inside and just outside the circle.
        let pair = |r: f64| {
            let (a, b) = (-2.0 * r * 1.0_f64.cos(), r * r);
            let cubic = expand([0.5, 0.5, 0.5, 0.0, 0.0]);
            let mut c = [0.0; 6];
            for i in 0..4 {
                c[i] += cubic[i];
                c[i + 1] += a * cubic[i];
                c[i + 2] += b * cubic[i];
            }
            c
        };
        assert!(schur_stable(pair(0.98)));
        assert!(!schur_stable(pair(1.02)));
    }

    /// The matrix exponential against RK4 on dx/dt = M x over t_s in 20 000 steps (error
    /// ~(‖M‖ h)⁴ ≈ 1e-14 per step), column by column, on the reference axis.
    #[test]
    fn zero_order_hold_matches_a_fine_integration() {
        let cl = reference_loop();
        let (jr, jl, k, b) = (cl.rotor_inertia, cl.load_inertia, cl.stiffness, cl.damping);
        let mut m = [[0.0; 5]; 5];
        m[0][1] = 1.0;
        m[1] = [-k / jr, -b / jr, k / jr, b / jr, 1.0 / jr];
        m[2][3] = 1.0;
        m[3] = [k / jl, b / jl, -k / jl, -b / jl, 0.0];
        let exact = expm(&m, cl.sample_time);
        let f = |x: [f64; 5]| -> [f64; 5] {
            core::array::from_fn(|i| (0..5).map(|j| m[i][j] * x[j]).sum())
        };
        let steps = 20_000;
        let h = cl.sample_time / f64::from(steps);
        for col in 0..5 {
            let mut x = [0.0; 5];
            x[col] = 1.0;
            for _ in 0..steps {
                let k1 = f(x);
                let k2 = f(core::array::from_fn(|i| x[i] + 0.5 * h * k1[i]));
                let k3 = f(core::array::from_fn(|i| x[i] + 0.5 * h * k2[i]));
                let k4 = f(core::array::from_fn(|i| x[i] + h * k3[i]));
                x = core::array::from_fn(|i| {
                    x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                });
            }
            let scale = x.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            for row in 0..5 {
                assert!(
                    (exact[row][col] - x[row]).abs() <= 1e-10 * scale,
                    "({row}, {col}): {} vs {}",
                    exact[row][col],
                    x[row]
                );
            }
        }
    }

    /// Faddeev–LeVerrier against det(z I − Φ) by Gaussian elimination at a few z.
    #[test]
    fn sampled_polynomial_is_the_determinant() {
        let cl = reference_loop();
        let a = cl.sampled_state_matrix();
        let c = cl.sampled_characteristic_polynomial();
        for z in [0.3, 0.98, 1.7, -2.0] {
            let mut m: [[f64; 5]; 5] = core::array::from_fn(|i| core::array::from_fn(|j| -a[i][j]));
            for (i, row) in m.iter_mut().enumerate() {
                row[i] += z;
            }
            let mut det = 1.0;
            for col in 0..5 {
                let pivot = (col..5)
                    .max_by(|&p, &q| m[p][col].abs().total_cmp(&m[q][col].abs()))
                    .unwrap();
                if pivot != col {
                    m.swap(pivot, col);
                    det = -det;
                }
                det *= m[col][col];
                let pivot_row = m[col];
                for row in m.iter_mut().skip(col + 1) {
                    let factor = row[col] / pivot_row[col];
                    for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                        *x -= factor * p;
                    }
                }
            }
            let poly = c.iter().fold(0.0, |acc, &ci| acc * z + ci);
            assert!(
                (poly - det).abs() <= 1e-9 * det.abs().max(1e-6),
                "z = {z}: {poly} vs {det}"
            );
        }
    }

    /// The sampled check: the reference gains pass at 0.25 ms; K_ps = 50 N·m·s/rad is
    /// stable in continuous time but not sampled at 0.25 ms (crossover ≈ K_ps/J ≈ 10⁴ rad/s,
    /// beyond the ≈ 2/t_s = 8000 rad/s a sampled loop can reach), and passes again at
    /// t_s = 10 µs.
    #[test]
    fn sampling_can_destabilize_a_continuous_stable_loop() {
        assert!(reference_loop().check_stable().is_ok());
        let mut cl = reference_loop();
        cl.gains.speed_gain = 50.0;
        assert!(routh_stable(cl.characteristic_polynomial()));
        assert!(matches!(
            cl.check_stable(),
            Err(FreqError::UnstableSampled { sample_time, .. }) if sample_time == 0.00025
        ));
        cl.sample_time = 1e-5;
        assert!(cl.check_stable().is_ok());
    }

    /// Routh–Hurwitz against polynomials with known roots.
    #[test]
    fn routh_agrees_with_known_roots() {
        assert!(routh_stable(expand([-1.0, -2.0, -3.0, -4.0, -5.0])));
        assert!(!routh_stable(expand([-1.0, -2.0, 3.0, -4.0, -5.0])));
        assert!(!routh_stable(expand([-1.0, -2.0, -3.0, -4.0, 0.5])));
        // (s² + 1)(s + 1)³: poles on the axis are not asymptotically stable.
        assert!(!routh_stable([1.0, 3.0, 4.0, 4.0, 3.0, 1.0]));
        // (s² − 0.2 s + 4)(s + 1)³: a lightly unstable complex pair.
        assert!(!routh_stable([1.0, 2.8, 4.4, 10.8, 11.8, 4.0]));
    }

    #[test]
    fn reference_gains_are_stable_and_bad_ones_are_caught() {
        assert!(reference_loop().check_stable().is_ok());
        // Rigid limit: J s³ + K_ps s² + K_ps (K_is + K_pp) s + K_ps K_is K_pp is stable iff
        // K_ps (K_is + K_pp) > J K_is K_pp. With J = 0.012067 kg·m² and K_is = K_pp = 100 that
        // needs K_ps > 0.603: 0.5 is unstable, 0.7 is stable. The coupling (resonance far
        // above the ~10 Hz crossover) must not change the verdict.
        let axis = reference::axis();
        let gains = |kps: f64| ControllerGains {
            position_gain: 100.0,
            speed_gain: kps,
            integral_gain: 100.0,
        };
        let cl = ClosedLoop::new(&axis, J_L_MAX, gains(0.5)).unwrap();
        assert!(matches!(cl.check_stable(), Err(FreqError::Unstable { .. })));
        let cl = ClosedLoop::new(&axis, J_L_MAX, gains(0.7)).unwrap();
        assert!(cl.check_stable().is_ok());
        let mut axis = reference::axis();
        axis.stiffness = -1.0;
        assert!(ClosedLoop::new(&axis, J_L_MAX, reference::controller()).is_err());
        assert!(ClosedLoop::new(&reference::axis(), -0.001, reference::controller()).is_err());
    }
}

//! Frequency analysis of the two-mass axis under the cascade controller (§2.1 and §3.2 of
//! the on-line optimization paper): the plant H(jω) (eq. 2), the closed-loop responses
//! G1, G2, G3 (eq. 18), the −3 dB bandwidth of G1, the disturbance-to-position ratio (DPR,
//! eq. 20), the modulus M(J_l) (eq. 15), the switching inertia J_ls (SPEC §3) and an advisor
//! for the tracking frequency of the inertia estimator.
//!
//! Frequencies are in Hz at the API (`f`), angular frequencies ω = 2πf in rad/s inside.
//!
//! ```
//! use ferrocam::freq::ClosedLoop;
//! use ferrocam::reference;
//! // The reference axis at its largest load inertia (SPEC §4).
//! let cl = ClosedLoop::new(&reference::axis(), 0.008867, reference::controller())?;
//! cl.check_stable()?;
//! assert!((cl.bandwidth()? - 3.71).abs() < 0.05);
//! let dpr = cl.dpr(5.0, 80.0, reference::STROKE, 10.0 * reference::cycle().t_ba);
//! assert!(dpr > ferrocam::freq::MIN_DPR);
//! # Ok::<(), ferrocam::freq::FreqError>(())
//! ```

use crate::control::ControllerGains;
use crate::error::{InvalidValue, check_positive};
use crate::load::Load;
use crate::machine::Axis;
use crate::math::{log10, powf, sqrt};
use core::f64::consts::PI;
use core::ops::{Add, Div, Mul, Sub};

/// A complex number, just enough for transfer functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// re + j·im.
    #[must_use]
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// The modulus |z|.
    #[must_use]
    pub fn abs(self) -> f64 {
        crate::math::hypot(self.re, self.im)
    }

    /// The argument of z \[rad\], in (−π, π].
    #[must_use]
    pub fn arg(self) -> f64 {
        crate::math::atan2(self.im, self.re)
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Complex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let d = o.re * o.re + o.im * o.im;
        Self::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
}

impl From<f64> for Complex {
    fn from(re: f64) -> Self {
        Self::new(re, 0.0)
    }
}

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
    /// The tracking frequency does not give an integer SDFT window N = 1/(f t_s).
    #[error(
        "the tracking frequency {frequency} Hz gives N = 1/(f t_s) = {window} samples at t_s = {sample_time} s; it must be an integer"
    )]
    WindowNotInteger {
        /// The frequency \[Hz\].
        frequency: f64,
        /// 1/(f t_s).
        window: f64,
        /// t_s \[s\].
        sample_time: f64,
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
    /// the estimation movement is). The paper asks for DPR ≥ 0.05 ([`MIN_DPR`]).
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
        let zoh = expm5(&m, self.sample_time);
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

fn mat_mul(a: &[[f64; 5]; 5], b: &[[f64; 5]; 5]) -> [[f64; 5]; 5] {
    let mut c = [[0.0; 5]; 5];
    for i in 0..5 {
        for j in 0..5 {
            c[i][j] = (0..5).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// e^(m t) by scaling and squaring: m t halved until its ∞-norm is ≤ 1/2, a degree-16
/// Taylor polynomial (truncation below 1e-20 relative), squared back.
fn expm5(m: &[[f64; 5]; 5], t: f64) -> [[f64; 5]; 5] {
    let norm = m
        .iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = t;
    while norm * scale > 0.5 && squarings < 60 {
        scale *= 0.5;
        squarings += 1;
    }
    let x = m.map(|row| row.map(|v| v * scale));
    let mut result = [[0.0; 5]; 5];
    let mut term = [[0.0; 5]; 5];
    for i in 0..5 {
        result[i][i] = 1.0;
        term[i][i] = 1.0;
    }
    for n in 1..=16 {
        term = mat_mul(&term, &x).map(|row| row.map(|v| v / f64::from(n)));
        for i in 0..5 {
            for j in 0..5 {
                result[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..squarings {
        result = mat_mul(&result, &result);
    }
    result
}

/// The paper's minimum disturbance-to-position ratio (eq. 20).
pub const MIN_DPR: f64 = 0.05;

/// The paper's guideline for the SDFT window: N ≥ 50 samples (§3.2, f ≤ 100 Hz at 0.25 ms).
pub const MIN_WINDOW: u32 = 50;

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

/// The modulus M = |H(jω)| [(rad/s)/(N·m)] of the two-mass plant at angular frequency
/// `omega` [rad/s] as a function of the load inertia `load_inertia` (eq. 15 of the paper).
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
/// dM/dJ_l = 0 (SPEC §3, the corrected eq. 23): below it the estimator must take the root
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
    /// estimator must switch between the two roots (paper §5.1).
    pub crosses_switching: bool,
    /// True if N ≥ 50, the paper's guideline against noise (§3.2).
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

/// The SDFT window N = 1/(f t_s) for tracking frequency `frequency` \[Hz\] at sample time
/// `sample_time` \[s\] (eq. 13), which must be an integer (within 1e-9 relative).
///
/// # Errors
/// [`FreqError::Invalid`] for a non-positive f or t_s; [`FreqError::WindowNotInteger`].
pub fn window(frequency: f64, sample_time: f64) -> Result<u32, FreqError> {
    check_positive("frequency", "> 0 Hz", frequency)?;
    check_positive("sample_time", "> 0 s", sample_time)?;
    let n = 1.0 / (frequency * sample_time);
    let rounded = crate::math::round(n);
    if rounded < 2.0 || rounded > f64::from(u32::MAX) || (n - rounded).abs() > 1e-9 * n {
        return Err(FreqError::WindowNotInteger {
            frequency,
            window: n,
            sample_time,
        });
    }
    Ok(rounded as u32)
}

/// Smallest and largest load inertia [kg·m²] of `load` at `samples` + 1 evenly spaced
/// positions on [0, `stroke`] (`samples` ≥ 1).
#[must_use]
pub fn inertia_range<L: Load + ?Sized>(load: &L, stroke: f64, samples: usize) -> (f64, f64) {
    let samples = samples.max(1);
    (0..=samples)
        .map(|i| load.inertia(stroke * i as f64 / samples as f64).0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), j| {
            (lo.min(j), hi.max(j))
        })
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

/// Gain in dB: 20 log10 |z|.
#[must_use]
pub fn db(z: Complex) -> f64 {
    20.0 * log10(z.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    /// SPEC §4: the maximum load inertia of the reference mechanism [kg·m²].
    const J_L_MAX: f64 = 0.008867;

    fn reference_loop() -> ClosedLoop {
        ClosedLoop::new(&reference::axis(), J_L_MAX, reference::controller()).unwrap()
    }

    #[test]
    fn reference_closed_loop_figures() {
        let cl = reference_loop();
        let bw = cl.bandwidth().unwrap();
        let g3 = cl.responses(80.0).2.abs();
        let dpr = cl.dpr(5.0, 80.0, reference::STROKE, 10.0 * reference::cycle().t_ba);
        // SPEC §4 figures and their tolerances from the task brief.
        assert!((bw - 3.71).abs() <= 0.05, "f_BW = {bw} Hz");
        assert!((g3 - 0.091).abs() <= 0.003, "|G3(80 Hz)| = {g3}");
        assert!((dpr - 0.057).abs() <= 0.003, "DPR = {dpr}");
    }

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

    /// SPEC §3 values (printed to 6 decimals, so ±5e-7, half a unit of the last digit) and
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
        let exact = expm5(&m, cl.sample_time);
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

    /// SPEC §4: at 80 Hz the stroke stays below J_ls, at 160 Hz it crosses it.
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

    #[test]
    fn window_must_be_an_integer() {
        assert_eq!(window(80.0, 0.25e-3), Ok(50));
        assert_eq!(window(160.0, 0.25e-3), Ok(25));
        assert!(matches!(
            window(75.0, 0.25e-3),
            Err(FreqError::WindowNotInteger { .. })
        ));
        assert!(window(80.0, 0.0).is_err());
        assert!(window(-80.0, 0.25e-3).is_err());
    }
}

//! Integrators of ordinary differential equations on fixed-size states: the classic
//! fourth-order Runge–Kutta step and adaptive Dormand–Prince 5(4) steps with error control.

/// One classic RK4 step of the autonomous dx/dt = f(x) with step `h`.
///
/// ```
/// // dx/dt = −x from 1 over 0.1: e^(−0.1) to the method's O(h⁵).
/// let x = ferrocam::numerics::rk4_step(&[1.0], 0.1, |x| [-x[0]]);
/// assert!((x[0] - (-0.1f64).exp()).abs() < 1e-7);
/// ```
#[must_use]
pub fn rk4_step<const N: usize>(
    x: &[f64; N],
    h: f64,
    f: impl Fn(&[f64; N]) -> [f64; N],
) -> [f64; N] {
    let shifted = |base: &[f64; N], k: &[f64; N], a: f64| {
        let mut out = *base;
        for (o, ki) in out.iter_mut().zip(k) {
            *o += a * ki;
        }
        out
    };
    let k1 = f(x);
    let k2 = f(&shifted(x, &k1, 0.5 * h));
    let k3 = f(&shifted(x, &k2, 0.5 * h));
    let k4 = f(&shifted(x, &k3, h));
    let mut out = *x;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// Dormand–Prince 5(4) coefficients (Dormand and Prince, "A family of embedded Runge–Kutta
/// formulae", J. Comput. Appl. Math. 6, 1980).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// A point of an integration: (s, y, f(s, y)).
pub type Node<const N: usize> = (f64, [f64; N], [f64; N]);

/// The integration could not go on.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "the adaptive integration stalled at s = {at}: its step fell to {step} (the model is not finite or too stiff there)"
)]
pub struct StepCollapsed {
    /// Where the integration stood.
    pub at: f64,
    /// The step size it would have needed to try (NaN if the model gave NaN).
    pub step: f64,
}

/// One Dormand–Prince step of size `h` from (`s`, `y`) with the slope `k1` = f(s, y) given:
/// the fifth-order result, the error estimate relative to `rtol` (≤ 1 accepts) and the
/// slope at the result (the last stage, reused as the next step's first: "first same as
/// last"). A NaN in the result makes the error estimate NaN, which no caller accepts.
#[must_use]
pub fn dormand_prince_step<const N: usize>(
    f: &impl Fn(f64, [f64; N]) -> [f64; N],
    s: f64,
    y: [f64; N],
    h: f64,
    k1: [f64; N],
    rtol: f64,
) -> ([f64; N], f64, [f64; N]) {
    let mut k = [[0.0; N]; 7];
    k[0] = k1;
    for i in 1..7 {
        let mut yi = y;
        for (j, kj) in k.iter().enumerate().take(i) {
            for d in 0..N {
                yi[d] += h * A[i][j] * kj[d];
            }
        }
        k[i] = f(s + C[i] * h, yi);
    }
    let mut y5 = y;
    let mut err = 0.0_f64;
    for d in 0..N {
        let (mut d5, mut d4) = (0.0, 0.0);
        for i in 0..7 {
            d5 += B5[i] * k[i][d];
            d4 += B4[i] * k[i][d];
        }
        y5[d] += h * d5;
        let scale = rtol * (y[d].abs().max(y5[d].abs()) + 1e-300) + 1e-300;
        let e = (h * (d5 - d4)).abs() / scale;
        // A NaN anywhere rejects the step (`f64::max` would drop it).
        if e.is_nan() || y5[d].is_nan() || e > err {
            err = if y5[d].is_nan() { f64::NAN } else { e };
        }
    }
    (y5, err, k[6])
}

/// Adaptive Dormand–Prince 5(4) integration of y' = f(s, y) over [s₀, s₀ + span] at relative
/// tolerance `rtol`, one accepted step at a time.
///
/// Its work is bounded: every rejected step shrinks the step by at least 0.9, and a step
/// below 1e-14 of the span (or NaN) stops it with [`StepCollapsed`].
///
/// ```
/// use ferrocam::numerics::DormandPrince;
/// // y' = y from 1 over [0, 1]: e.
/// let f = |_s: f64, y: [f64; 1]| y;
/// let mut dp = DormandPrince::new(&f, 0.0, [1.0], 1.0, 1e-10);
/// while !dp.done() {
///     dp.step(&f)?;
/// }
/// assert!((dp.y()[0] - core::f64::consts::E).abs() < 1e-9);
/// # Ok::<(), ferrocam::numerics::StepCollapsed>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct DormandPrince<const N: usize> {
    rtol: f64,
    s: f64,
    y: [f64; N],
    /// f(s, y).
    k1: [f64; N],
    h: f64,
    end: f64,
    span: f64,
}

impl<const N: usize> DormandPrince<N> {
    /// Starts at (`s0`, `y0`) to integrate over `span` (> 0) at relative tolerance `rtol`;
    /// the first trial step is span/16.
    pub fn new(
        f: &impl Fn(f64, [f64; N]) -> [f64; N],
        s0: f64,
        y0: [f64; N],
        span: f64,
        rtol: f64,
    ) -> Self {
        Self {
            rtol,
            s: s0,
            y: y0,
            k1: f(s0, y0),
            h: span / 16.0,
            end: s0 + span,
            span,
        }
    }

    /// Whether the end of the span is reached.
    #[must_use]
    pub fn done(&self) -> bool {
        self.s >= self.end
    }

    /// The current point s.
    #[must_use]
    pub fn s(&self) -> f64 {
        self.s
    }

    /// The current state y(s).
    #[must_use]
    pub fn y(&self) -> [f64; N] {
        self.y
    }

    /// The slope f(s, y) at the current point.
    #[must_use]
    pub fn slope(&self) -> [f64; N] {
        self.k1
    }

    /// The relative tolerance.
    #[must_use]
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    /// One accepted step (after any rejected ones): the new (s, y, f(s, y)). The last step
    /// ends exactly at the end of the span.
    ///
    /// # Errors
    /// [`StepCollapsed`] if the step falls below 1e-14 of the span or becomes NaN.
    pub fn step(
        &mut self,
        f: &impl Fn(f64, [f64; N]) -> [f64; N],
    ) -> Result<Node<N>, StepCollapsed> {
        loop {
            // The last step takes the whole rest (also a rest left by rounding).
            let last = self.s + 1.01 * self.h >= self.end;
            if last {
                self.h = self.end - self.s;
            } else if self.h.is_nan() || self.h <= 1e-14 * self.span {
                return Err(StepCollapsed {
                    at: self.s,
                    step: self.h,
                });
            }
            let (y5, err, k7) = dormand_prince_step(f, self.s, self.y, self.h, self.k1, self.rtol);
            let accepted = err <= 1.0;
            if accepted {
                self.s = if last { self.end } else { self.s + self.h };
                self.y = y5;
                self.k1 = k7;
            }
            self.h *= if err == 0.0 {
                5.0
            } else {
                (0.9 * crate::math::powf(err, -0.2)).clamp(0.2, 5.0)
            };
            if accepted {
                return Ok((self.s, self.y, self.k1));
            }
        }
    }
}

/// Integrates y' = f(s, y) from (`s0`, `y0`) over `span` (> 0) with adaptive
/// [`DormandPrince`] steps at relative tolerance `rtol`, calling `accept` with every accepted
/// step as its (start, end) nodes; returns y(s0 + span).
///
/// # Errors
/// Whatever `accept` returns, or [`StepCollapsed`] (converted into `E`).
pub fn integrate<const N: usize, E: From<StepCollapsed>>(
    f: &impl Fn(f64, [f64; N]) -> [f64; N],
    s0: f64,
    y0: [f64; N],
    span: f64,
    rtol: f64,
    mut accept: impl FnMut(Node<N>, Node<N>) -> Result<(), E>,
) -> Result<[f64; N], E> {
    let mut stepper = DormandPrince::new(f, s0, y0, span, rtol);
    let mut prev = (s0, y0, stepper.slope());
    while !stepper.done() {
        let next = stepper.step(f)?;
        accept(prev, next)?;
        prev = next;
    }
    Ok(stepper.y())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4 is fourth order: halving h divides the error of a harmonic oscillator by ≈ 16
    /// per step count doubling (global error ∝ h⁴).
    #[test]
    fn rk4_is_fourth_order() {
        let f = |x: &[f64; 2]| [x[1], -x[0]];
        let error = |n: u32| {
            let h = 1.0 / f64::from(n);
            let mut x = [1.0, 0.0];
            for _ in 0..n {
                x = rk4_step(&x, h, f);
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = error(20) / error(40);
        assert!((14.0..18.0).contains(&ratio), "{ratio}");
    }

    /// Dormand–Prince meets its tolerance on y' = −2 s y² (y = 1/(1 + s²)) and the last
    /// step lands on the end of the span exactly.
    #[test]
    fn dormand_prince_meets_tolerance() {
        let f = |s: f64, y: [f64; 1]| [-2.0 * s * y[0] * y[0]];
        let mut steps = 0;
        let end = integrate::<1, StepCollapsed>(&f, 0.0, [1.0], 3.0, 1e-10, |a, b| {
            assert!(b.0 > a.0);
            steps += 1;
            Ok(())
        })
        .unwrap();
        assert!((end[0] - 0.1).abs() < 1e-9, "{end:?}");
        assert!(steps > 5 && steps < 200, "{steps}");
        let mut dp = DormandPrince::new(&f, 0.0, [1.0], 3.0, 1e-10);
        while !dp.done() {
            dp.step(&f).unwrap();
        }
        assert_eq!(dp.s(), 3.0);
    }

    /// A NaN model stops the integration with an error instead of looping.
    #[test]
    fn nan_model_stops() {
        let f = |s: f64, y: [f64; 1]| if s > 0.5 { [f64::NAN] } else { y };
        let mut dp = DormandPrince::new(&f, 0.0, [1.0], 1.0, 1e-9);
        let err = loop {
            match dp.step(&f) {
                Ok(_) => assert!(!dp.done(), "reached the end through NaN"),
                Err(e) => break e,
            }
        };
        assert!(err.at <= 0.5 + 1e-12, "{err}");
    }
}

//! Integrators of ordinary differential equations on fixed-size states: the classic
//! fourth-order Runge–Kutta step and adaptive Dormand–Prince 8(5) steps with error control.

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
    rk4_step_from(x, &f(x), h, f)
}

/// [`rk4_step`] from `x` whose slope f(x) is known already (`k1`): three evaluations of
/// `f` instead of four.
///
/// ```
/// let f = |x: &[f64; 1]| [-x[0]];
/// let x = [1.0];
/// let from = ferrocam::numerics::rk4_step_from(&x, &f(&x), 0.1, f);
/// assert_eq!(from, ferrocam::numerics::rk4_step(&x, 0.1, f));
/// ```
#[must_use]
pub fn rk4_step_from<const N: usize>(
    x: &[f64; N],
    k1: &[f64; N],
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
    let k2 = f(&shifted(x, k1, 0.5 * h));
    let k3 = f(&shifted(x, &k2, 0.5 * h));
    let k4 = f(&shifted(x, &k3, h));
    let mut out = *x;
    for i in 0..N {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

// Coefficients of the explicit Runge–Kutta pair of order 8 with an embedded error estimate
// of order 5 ("DOP853"): P. J. Prince and J. R. Dormand, "High order embedded Runge–Kutta
// formulae", J. Comput. Appl. Math. 7 (1981), as given by E. Hairer, S. P. Nørsett and
// G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Springer 1993, §II.10.

/// Stages of a step (the thirteenth evaluation, at the step's end, is the next step's first).
const STAGES: usize = 12;

/// Nodes c_i of the stages.
#[allow(clippy::excessive_precision)] // as published, rounded to f64 here
const C: [f64; STAGES] = [
    0.0,
    0.526_001_519_587_677_318_785_587_544_488e-1,
    0.789_002_279_381_515_978_178_381_316_732e-1,
    0.118_350_341_907_227_396_726_757_197_510,
    0.281_649_658_092_772_603_273_242_802_490,
    0.333_333_333_333_333_333_333_333_333_333,
    0.25,
    0.307_692_307_692_307_692_307_692_307_692,
    0.651_282_051_282_051_282_051_282_051_282,
    0.6,
    0.857_142_857_142_857_142_857_142_857_142,
    1.0,
];

/// Stage coefficients a_ij (row i, the stages j < i it combines).
#[allow(clippy::excessive_precision)] // as published, rounded to f64 here
const A: [[f64; STAGES - 1]; STAGES] = [
    [0.0; STAGES - 1],
    [
        5.260_015_195_876_773_187_855_875_444_88e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        1.972_505_698_453_789_945_445_953_291_83e-2,
        5.917_517_095_361_369_836_337_859_875_49e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.958_758_547_680_684_918_168_929_937_75e-2,
        0.0,
        8.876_275_643_042_054_754_506_789_813_24e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.413_651_341_592_666_855_023_697_986_65e-1,
        0.0,
        -8.845_494_793_282_860_853_448_649_627_17e-1,
        9.248_340_032_617_920_031_157_379_665_43e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.703_703_703_703_703_703_703_703_703_7e-2,
        0.0,
        0.0,
        1.708_286_087_294_738_712_796_044_821_73e-1,
        1.254_676_875_668_224_250_166_918_141_23e-1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.710_937_5e-2,
        0.0,
        0.0,
        1.702_522_110_195_440_393_149_780_602_72e-1,
        6.021_653_898_045_596_068_502_193_972_83e-2,
        -1.757_812_5e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.709_200_011_850_479_271_087_793_198_36e-2,
        0.0,
        0.0,
        1.703_839_257_122_399_938_102_140_547_05e-1,
        1.072_620_304_463_732_846_518_091_991_68e-1,
        -1.531_943_774_862_440_175_279_361_582_36e-2,
        8.273_789_163_814_022_887_584_737_660_02e-3,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        6.241_109_587_160_757_171_144_295_778_12e-1,
        0.0,
        0.0,
        -3.360_892_629_446_941_294_068_571_098_25,
        -8.682_193_468_417_260_068_181_898_914_53e-1,
        2.759_209_969_944_670_830_494_156_007_97e1,
        2.015_406_755_047_789_340_861_867_889_79e1,
        -4.348_988_418_106_995_884_773_662_551_44e1,
        0.0,
        0.0,
        0.0,
    ],
    [
        4.776_625_364_382_643_658_904_339_085_27e-1,
        0.0,
        0.0,
        -2.488_114_619_971_667_641_926_425_864_68,
        -5.902_908_268_368_429_963_714_464_757_43e-1,
        2.123_005_144_818_119_423_472_889_498_97e1,
        1.527_923_363_288_242_358_325_969_229_38e1,
        -3.328_821_096_898_486_291_944_532_655_87e1,
        -2.033_120_170_850_862_613_582_229_285_93e-2,
        0.0,
        0.0,
    ],
    [
        -9.371_424_300_859_873_257_170_402_165_8e-1,
        0.0,
        0.0,
        5.186_372_428_844_063_708_300_238_532_09,
        1.091_437_348_996_729_578_185_002_546_54,
        -8.149_787_010_746_926_125_139_972_673_57,
        -1.852_006_565_999_695_986_415_661_807_01e1,
        2.273_948_709_935_050_428_189_700_567_34e1,
        2.493_605_552_679_652_389_870_893_967_62,
        -3.046_764_471_898_219_500_382_366_902_2,
        0.0,
    ],
    [
        2.273_310_147_516_538_207_923_597_684_49,
        0.0,
        0.0,
        -1.053_449_546_673_725_019_840_666_898_79e1,
        -2.000_872_058_224_862_499_096_757_184_44,
        -1.795_893_186_311_879_891_727_659_505_34e1,
        2.794_888_452_941_996_005_084_998_088_37e1,
        -2.858_998_277_135_023_694_740_655_086_74,
        -8.872_856_933_530_629_544_335_492_892_58,
        1.236_056_717_579_430_306_472_662_015_28e1,
        6.433_927_460_157_635_303_559_704_840_46e-1,
    ],
];

/// The stages j < i with a_ij ≠ 0, for each stage i (a unit test checks them against [`A`]).
const NONZERO: [&[usize]; STAGES] = [
    &[],
    &[0],
    &[0, 1],
    &[0, 2],
    &[0, 2, 3],
    &[0, 3, 4],
    &[0, 3, 4, 5],
    &[0, 3, 4, 5, 6],
    &[0, 3, 4, 5, 6, 7],
    &[0, 3, 4, 5, 6, 7, 8],
    &[0, 3, 4, 5, 6, 7, 8, 9],
    &[0, 3, 4, 5, 6, 7, 8, 9, 10],
];

/// A step below which h a_ij may underflow to zero for some a_ij ≠ 0.
const TINY_STEP: f64 = 1e-300;

/// Weights b_i of the eighth-order result.
#[allow(clippy::excessive_precision)] // as published, rounded to f64 here
const B: [f64; STAGES] = [
    5.429_373_411_656_876_223_805_357_663_63e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450_312_892_752_408_881_441_139_505_66,
    1.891_517_899_314_500_383_042_815_990_44,
    -5.801_203_960_010_584_781_467_211_422_7,
    3.111_643_669_578_198_944_089_160_623_7e-1,
    -1.521_609_496_625_160_785_561_788_068_05e-1,
    2.013_654_008_040_303_483_747_765_375_01e-1,
    4.471_061_572_777_259_051_768_855_690_43e-2,
];

/// Weights of the fifth-order error estimate.
#[allow(clippy::excessive_precision)] // as published, rounded to f64 here
const E5: [f64; STAGES] = [
    0.131_200_449_941_948_807_325_010_299_6e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.122_515_644_637_620_444_072_056_975_3e1,
    -0.495_758_949_657_250_191_521_407_995_2,
    0.166_437_718_245_498_653_696_153_041_5e1,
    -0.350_328_848_749_973_681_688_648_729_0,
    0.334_179_118_713_017_479_029_731_884_1,
    0.819_232_064_851_157_124_657_074_261_3e-1,
    -0.223_553_078_638_862_952_588_442_784_5e-1,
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

/// One Dormand–Prince 8(5) step of size `h` from (`s`, `y`) with the slope `k1` = f(s, y)
/// given (twelve new evaluations of `f`): the eighth-order result, its error estimate
/// relative to `rtol` (per component; ≤ 1 accepts) and the slope at the result (reused as
/// the next step's first: "first same as last"). The estimate is the fifth-order one of the
/// pair in the root-mean-square norm over the components. Hairer, Nørsett and Wanner (1993),
/// §II.10, damp it by the third-order one, err₅²/√(err₅² + 0.01 err₃²), which takes longer
/// steps but falls far below the step's true error where err₅ nearly vanishes: on 300
/// random phases of the lobed loads of the varying-dynamics tests that gave up to 5.8e-9
/// relative error at rtol 1e-10; err₅ alone, 6.7e-11 at rtol 1e-9 (the 5(4) pair, 4.5e-10
/// at 1e-10 with 18 % more evaluations). A NaN in the result makes the error estimate NaN,
/// which no caller accepts.
#[must_use]
pub fn dormand_prince_step<const N: usize>(
    f: &impl Fn(f64, [f64; N]) -> [f64; N],
    s: f64,
    y: [f64; N],
    h: f64,
    k1: [f64; N],
    rtol: [f64; N],
) -> ([f64; N], f64, [f64; N]) {
    let mut k = [[0.0; N]; STAGES];
    k[0] = k1;
    // Stage i from the stages j of [`NONZERO`] (the others have a_ij = 0, and h a_ij = 0
    // for finite h, which adds nothing), written out stage by stage so that every loop has
    // a constant length and unrolls: the same operations in the same order as a loop over
    // every j < i that skips the terms with h a_ij = 0. Those are only the underflows of a
    // step below [`TINY_STEP`] (the smallest |a_ij| ≠ 0 is 8.3e-3), so a larger (or NaN)
    // step adds every term without the test.
    macro_rules! stages {
        ($tested:literal: $($i:literal)*) => {$(
            let mut yi = y;
            for &j in NONZERO[$i] {
                let a = h * A[$i][j];
                if $tested && a == 0.0 {
                    continue;
                }
                for d in 0..N {
                    yi[d] += a * k[j][d];
                }
            }
            k[$i] = f(s + C[$i] * h, yi);
        )*};
    }
    if h.abs() < TINY_STEP {
        stages!(true: 1 2 3 4 5 6 7 8 9 10 11);
    } else {
        stages!(false: 1 2 3 4 5 6 7 8 9 10 11);
    }
    let mut y8 = y;
    let mut sum = 0.0_f64;
    let mut nan = false;
    for d in 0..N {
        let (mut d8, mut e5) = (0.0, 0.0);
        for i in 0..STAGES {
            d8 += B[i] * k[i][d];
            e5 += E5[i] * k[i][d];
        }
        y8[d] += h * d8;
        let scale = rtol[d] * (y[d].abs().max(y8[d].abs()) + 1e-300) + 1e-300;
        let q = h * e5 / scale;
        sum += q * q;
        nan |= y8[d].is_nan();
    }
    let err = if nan {
        f64::NAN
    } else {
        crate::math::sqrt(sum / N as f64)
    };
    (y8, err, f(s + h, y8))
}

/// Adaptive Dormand–Prince 8(5) integration of y' = f(s, y) over [s₀, s₀ + span] at
/// relative tolerance `rtol`, one accepted step at a time.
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
    rtol: [f64; N],
    s: f64,
    y: [f64; N],
    /// f(s, y).
    k1: [f64; N],
    h: f64,
    end: f64,
    span: f64,
    /// Whether the last trial step was rejected (the next accepted one does not grow).
    rejected: bool,
}

impl<const N: usize> DormandPrince<N> {
    /// Starts at (`s0`, `y0`) to integrate over `span` (> 0) at relative tolerance `rtol`
    /// (every component); the first trial step is span/16.
    pub fn new(
        f: &impl Fn(f64, [f64; N]) -> [f64; N],
        s0: f64,
        y0: [f64; N],
        span: f64,
        rtol: f64,
    ) -> Self {
        Self {
            rtol: [rtol; N],
            s: s0,
            y: y0,
            k1: f(s0, y0),
            h: span / 16.0,
            end: s0 + span,
            span,
            rejected: false,
        }
    }

    /// The same start with a relative tolerance for each component.
    #[must_use]
    pub fn tolerances(mut self, rtol: [f64; N]) -> Self {
        self.rtol = rtol;
        self
    }

    /// The same start with the first trial step `h` (instead of span/16; ignored unless
    /// finite and > 0): the step a previous integration of the same model ended with.
    #[must_use]
    pub fn first_step(mut self, h: f64) -> Self {
        if h.is_finite() && h > 0.0 {
            self.h = h.min(self.span);
        }
        self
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

    /// The relative tolerance of each component.
    #[must_use]
    pub fn rtol(&self) -> [f64; N] {
        self.rtol
    }

    /// Integrates to the end of the span, calling `accept` with every accepted step as its
    /// (start, end) nodes; returns y at the end.
    ///
    /// # Errors
    /// Whatever `accept` returns, or [`StepCollapsed`] (converted into `E`).
    pub fn run<E: From<StepCollapsed>>(
        mut self,
        f: &impl Fn(f64, [f64; N]) -> [f64; N],
        mut accept: impl FnMut(Node<N>, Node<N>) -> Result<(), E>,
    ) -> Result<[f64; N], E> {
        let mut prev = (self.s, self.y, self.k1);
        while !self.done() {
            let next = self.step(f)?;
            accept(prev, next)?;
            prev = next;
        }
        Ok(self.y)
    }

    /// One accepted step (after any rejected ones): the new (s, y, f(s, y)). The last step
    /// ends exactly at the end of the span. The next step is the accepted one times
    /// 0.9 err^(−1/8), within [1/3, 6], and not larger right after a rejection (Hairer,
    /// Nørsett and Wanner (1993), §II.4); a rejected step is retried at the smaller of
    /// 0.9 err^(−1/8) and (0.9/err)^(1/4) times its length (no less than a third), as a
    /// large miss means the error grows more like h⁴ than h⁸ there.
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
            let (y8, err, k13) = dormand_prince_step(f, self.s, self.y, self.h, self.k1, self.rtol);
            let accepted = err <= 1.0;
            if accepted {
                self.s = if last { self.end } else { self.s + self.h };
                self.y = y8;
                self.k1 = k13;
                if last {
                    // The span is done: no next step to size.
                    self.rejected = false;
                    return Ok((self.s, self.y, self.k1));
                }
            }
            let mut factor = if accepted {
                step_factor(err)
            } else {
                retrial_factor(err)
            };
            if (self.rejected || !accepted) && factor > 1.0 {
                // (a NaN factor stays NaN: the step collapses below)
                factor = 1.0;
            }
            self.rejected = !accepted;
            self.h *= factor;
            if accepted {
                return Ok((self.s, self.y, self.k1));
            }
        }
    }
}

/// The factor of a rejected step of error `err` (> 1): the smaller of [`step_factor`] and
/// (0.9/err)^(1/4) (no smaller than 1/3). The error estimate of the 8(5,3) pair grows like
/// h⁸ only where the solution is smooth at the scale of the step; a large miss says it is
/// not, and there it grows more like h⁴ (the first trial steps from rest of the
/// phase-plane paths: errors 14.3, 2.47, 1.03 for steps in ratios 1.55 and 1.24), so that
/// 0.9 err^(−1/8) retried three times where (0.9/err)^(1/4) retries once. The fourth
/// root is the smaller of the two from err = 0.9⁻⁶ ≈ 1.88 on; a NaN error stays NaN.
fn retrial_factor(err: f64) -> f64 {
    let classic = step_factor(err);
    if err > 1.0 / (0.9 * 0.9 * 0.9 * 0.9 * 0.9 * 0.9) {
        crate::math::sqrt(crate::math::sqrt(0.9 / err))
            .max(1.0 / 3.0)
            .min(classic)
    } else {
        classic
    }
}

/// 0.9 err^(−1/8) within [1/3, 6], without the power where the bound decides it: below
/// err = 2.5e-7 it is above 6.01, beyond err = 2900 below 0.3323 (the power is good to an
/// ulp), so the clamp gives the bound either way.
fn step_factor(err: f64) -> f64 {
    if err < 2.5e-7 {
        6.0
    } else if err > 2900.0 {
        1.0 / 3.0
    } else {
        (0.9 * crate::math::powf(err, -0.125)).clamp(1.0 / 3.0, 6.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rejected step shrinks at least as much as the accepted rule would shrink it, never
    /// by more than 3, and where the error grows like h⁴ one retrial meets the tolerance
    /// (as long as the 1/3 bound allows); a NaN error stays NaN.
    #[test]
    fn retrial_factor_shrinks_to_the_fourth_root() {
        let mut err = 1.0_f64 + 1e-12;
        while err < 1e300 {
            let f = retrial_factor(err);
            assert!(f <= step_factor(err) && f >= 1.0 / 3.0, "{err:e}: {f}");
            if err <= 0.9 * 81.0 {
                assert!(err * f.powi(4) <= 0.9 * (1.0 + 1e-12), "{err:e}: {f}");
            }
            err *= 1.01;
        }
        assert_eq!(retrial_factor(1.5), step_factor(1.5));
        assert!(retrial_factor(f64::NAN).is_nan());
        assert_eq!(retrial_factor(f64::INFINITY), 1.0 / 3.0);
    }

    /// The step factor's bounds are the clamped power's on either side of its thresholds.
    #[test]
    fn step_factor_matches_the_clamped_power() {
        let clamped = |err: f64| {
            if err == 0.0 {
                6.0
            } else {
                (0.9 * crate::math::powf(err, -0.125)).clamp(1.0 / 3.0, 6.0)
            }
        };
        let mut err = 1e-300_f64;
        while err < 1e300 {
            assert_eq!(
                step_factor(err).to_bits(),
                clamped(err).to_bits(),
                "{err:e}"
            );
            err *= 1.01;
        }
        for threshold in [2.5e-7, 2900.0] {
            for i in -2000..=2000 {
                let err = threshold * (1.0 + f64::from(i) * 1e-5);
                assert_eq!(
                    step_factor(err).to_bits(),
                    clamped(err).to_bits(),
                    "{err:e}"
                );
            }
        }
        for err in [0.0, f64::MIN_POSITIVE, f64::MAX, f64::INFINITY] {
            assert_eq!(
                step_factor(err).to_bits(),
                clamped(err).to_bits(),
                "{err:e}"
            );
        }
        assert!(step_factor(f64::NAN).is_nan());
    }

    /// The stages of a Dormand–Prince step combine exactly the nonzero coefficients, and
    /// none of them underflows with a step of [`TINY_STEP`].
    #[test]
    fn nonzero_lists_every_stage_coefficient() {
        for (i, row) in A.iter().enumerate() {
            for (j, &a) in row.iter().enumerate() {
                assert_eq!(a != 0.0, NONZERO[i].contains(&j), "a[{i}][{j}] = {a}");
                if a != 0.0 {
                    assert!(
                        (TINY_STEP * a).abs() >= f64::MIN_POSITIVE,
                        "a[{i}][{j}] = {a}"
                    );
                }
            }
        }
    }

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
        let end = DormandPrince::new(&f, 0.0, [1.0], 3.0, 1e-10)
            .run::<StepCollapsed>(&f, |a, b| {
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

    /// The step is of order 8: on y' = y cos s (y = e^(sin s)) the local error of one step
    /// falls by 2⁹ = 512 when the step is halved, and its (fifth-order) error estimate by
    /// 2⁶ to 2⁸ (measured 2^8.6 and 2^7.1 at steps of 0.4 and 0.2).
    #[test]
    fn dormand_prince_step_is_of_order_eight() {
        let f = |s: f64, y: [f64; 1]| [y[0] * s.cos()];
        let step = |h: f64| {
            let y0 = [0.3f64.sin().exp()];
            let (y, err, k) = dormand_prince_step(&f, 0.3, y0, h, f(0.3, y0), [1.0]);
            let exact = (0.3 + h).sin().exp();
            assert!((k[0] - exact * (0.3 + h).cos()).abs() < 1e-6, "{k:?}");
            ((y[0] - exact).abs(), err)
        };
        let (e1, est1) = step(0.4);
        let (e2, est2) = step(0.2);
        let order = (e1 / e2).log2();
        println!("local error {e1:e} -> {e2:e}: 2^{order}, estimate {est1:e} -> {est2:e}");
        assert!((8.3..9.7).contains(&order), "local error ratio 2^{order}");
        assert!(est1 / est2 > 40.0 && est1 / est2 < 256.0, "{est1} {est2}");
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

//! Sliding DFT of the first harmonic, modulated form with exact periodic re-summation.

use super::window::WindowSum;
use crate::error::{InvalidValue, check_positive};
use crate::math::{cos, sin, sqrt};
use crate::numerics::Complex;

const ZERO: Complex = Complex::new(0.0, 0.0);

fn norm_sqr(z: Complex) -> f64 {
    z.norm_sqr()
}

/// The tracking frequency is unusable for a sliding DFT on the controller's sample grid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackingWindowError {
    /// f or t_s broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// N = 1/(f t_s) is not a whole number of samples ≥ 2.
    #[error(
        "the tracking frequency {frequency} Hz gives N = 1/(f t_s) = {window} samples at t_s = {sample_time} s; it must be an integer"
    )]
    NotInteger {
        /// The frequency \[Hz\].
        frequency: f64,
        /// 1/(f t_s).
        window: f64,
        /// t_s \[s\].
        sample_time: f64,
    },
}

/// The SDFT window N = 1/(f t_s) for tracking frequency `frequency` \[Hz\] at sample time
/// `sample_time` \[s\] (eq. 13 of Vanbecelaere et al. 2022), which must be an integer ≥ 2
/// (within 1e-9 relative).
///
/// ```
/// assert_eq!(ferrocam::estimate::tracking_window(80.0, 0.25e-3), Ok(50));
/// ```
///
/// # Errors
/// [`TrackingWindowError::Invalid`] for a non-positive f or t_s;
/// [`TrackingWindowError::NotInteger`].
pub fn tracking_window(frequency: f64, sample_time: f64) -> Result<u32, TrackingWindowError> {
    check_positive("frequency", "> 0 Hz", frequency)?;
    check_positive("sample_time", "> 0 s", sample_time)?;
    let n = 1.0 / (frequency * sample_time);
    let rounded = crate::math::round(n);
    if rounded < 2.0 || rounded > f64::from(u32::MAX) || (n - rounded).abs() > 1e-9 * n {
        return Err(TrackingWindowError::NotInteger {
            frequency,
            window: n,
            sample_time,
        });
    }
    Ok(rounded as u32)
}

/// Tracks the first DFT bin (h = 1) of the last `N` samples of a signal, one sample at a
/// time, in O(1) work and fixed-size state (`W ≥ N` is the capacity).
///
/// Eq. (12) of Vanbecelaere et al. 2022 is the classic sliding DFT
/// X(n) = e^{+j2π/N} [X(n−1) + x(n) − x(n−N)]: a resonator whose pole sits on the unit
/// circle, so rounding errors are never damped and the result drifts over a long run.
/// This tracker uses instead
///
/// 1. the **modulated** sliding DFT (Duda 2010): each sample is multiplied by the exact,
///    tabulated twiddle e^{−j2π i/N}, i = n mod N, and the products are summed over the
///    window; the recursion is a plain moving sum (pole at z = 1, no twiddle in the loop),
///    and X(n) is that sum rotated by e^{+j2π((n+1) mod N)/N};
/// 2. **exact re-summation every N samples**: a second accumulator sums the current block
///    of N products from zero and replaces the moving sum when the block is complete.
///
/// Hence, whatever the run time, the state depends only on the last N samples and the
/// result carries the rounding of at most N fresh additions and N − 1 recursive updates:
/// relative error ≲ 2N·ε ≈ 2·10⁻¹⁴ for N = 50. The test `pure_tone_after_1e8_samples`
/// runs 10⁸ samples and checks < 10⁻⁹.
///
/// ```
/// use ferrocam::estimate::SlidingDft;
/// let n = 50;
/// let mut dft = SlidingDft::<64>::new(n).unwrap();
/// for i in 0..200 {
///     let phase = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
///     dft.push(3.0 * phase.sin() + 1.0); // a tone of amplitude 3 at the bin, plus DC
/// }
/// assert!((dft.amplitude() - 3.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct SlidingDft<const W: usize> {
    /// e^{−j2π i/N}, i = 0..N.
    twiddles: [Complex; W],
    window: WindowSum<Complex, W>,
    len: usize,
}

/// The window length N is unusable for buffers of capacity W.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the window N must be 2 to {capacity} samples (the buffer capacity), got {samples}")]
pub struct WindowLengthError {
    /// Samples asked for.
    pub samples: usize,
    /// Capacity W of the tracker.
    pub capacity: usize,
}

impl WindowLengthError {
    /// `Ok` if `2 ≤ samples ≤ W`.
    pub(crate) fn check<const W: usize>(samples: usize) -> Result<(), Self> {
        if (2..=W).contains(&samples) {
            Ok(())
        } else {
            Err(Self {
                samples,
                capacity: W,
            })
        }
    }
}

impl<const W: usize> SlidingDft<W> {
    /// A tracker over windows of `samples` samples (N of eq. 13), all zero at first.
    ///
    /// # Errors
    /// [`WindowLengthError`] unless `2 ≤ samples ≤ W`.
    pub fn new(samples: usize) -> Result<Self, WindowLengthError> {
        WindowLengthError::check::<W>(samples)?;
        let mut twiddles = [ZERO; W];
        for (i, t) in twiddles.iter_mut().take(samples).enumerate() {
            let angle = -2.0 * core::f64::consts::PI * i as f64 / samples as f64;
            *t = Complex::new(cos(angle), sin(angle));
        }
        Ok(Self {
            twiddles,
            window: WindowSum::new(samples, ZERO),
            len: samples,
        })
    }

    /// Window length N \[samples\].
    #[must_use]
    pub fn window(&self) -> usize {
        self.len
    }

    /// Forgets all samples.
    pub fn clear(&mut self) {
        self.window.clear();
    }

    /// Feeds sample `x(n)`.
    #[inline]
    pub fn push(&mut self, x: f64) {
        let twiddle = self.twiddles[self.window.phase()];
        self.window
            .push(Complex::new(twiddle.re * x, twiddle.im * x));
    }

    /// Whether N samples have been pushed since the start or the last [`clear`](Self::clear).
    #[must_use]
    pub fn is_full(&self) -> bool {
        self.window.is_full()
    }

    /// Samples pushed since the start or the last clear (saturating).
    #[must_use]
    pub fn pushed(&self) -> usize {
        self.window.pushed()
    }

    /// X₁(n) = Σ_{m=0}^{N−1} x(n−N+1+m) e^{−j2πm/N}: the first bin of the N-point DFT of the
    /// last N samples, oldest first (before N samples, missing ones count as zero).
    #[must_use]
    pub fn bin(&self) -> Complex {
        // The modulated sum is referred to sample index 0; rotate it to the window start.
        // The next push's phase is (n + 1) mod N.
        let t = self.twiddles[self.window.phase()];
        self.window.sum() * Complex::new(t.re, -t.im)
    }

    /// |X₁(n)|², without the rotation [`bin`](Self::bin) needs.
    #[inline]
    #[must_use]
    pub fn magnitude_sqr(&self) -> f64 {
        norm_sqr(self.window.sum())
    }

    /// Amplitude of the tone at the bin frequency: 2|X₁|/N (same unit as the signal).
    #[must_use]
    pub fn amplitude(&self) -> f64 {
        2.0 * sqrt(self.magnitude_sqr()) / self.len as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// The direct N-point DFT bin 1 of `x`, oldest first.
    fn direct_bin(x: &[f64]) -> Complex {
        let n = x.len() as f64;
        x.iter().enumerate().fold(ZERO, |acc, (m, &v)| {
            let a = -2.0 * PI * m as f64 / n;
            acc + Complex::new(v * a.cos(), v * a.sin())
        })
    }

    #[test]
    fn equals_the_direct_dft_of_the_last_window() {
        let n = 25;
        let mut dft = SlidingDft::<32>::new(n).unwrap();
        let signal: Vec<f64> = (0..300)
            .map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        for (i, &x) in signal.iter().enumerate() {
            dft.push(x);
            if i + 1 >= n {
                let expect = direct_bin(&signal[i + 1 - n..=i]);
                let got = dft.bin();
                // Both sums have ~N roundings of terms ≤ 1: 1e-13 absolute is generous.
                assert!(
                    (got.re - expect.re).abs() < 1e-13,
                    "{i}: {got:?} vs {expect:?}"
                );
                assert!(
                    (got.im - expect.im).abs() < 1e-13,
                    "{i}: {got:?} vs {expect:?}"
                );
                assert!((dft.magnitude_sqr() - norm_sqr(expect)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn rejects_unusable_windows() {
        assert!(SlidingDft::<8>::new(1).is_err());
        assert!(SlidingDft::<8>::new(9).is_err());
        let err = SlidingDft::<8>::new(9).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the window N must be 2 to 8 samples (the buffer capacity), got 9"
        );
    }

    /// The state after a block boundary depends on the last N samples only: two trackers
    /// with different histories agree bit for bit after the same N aligned samples. This is
    /// why the error cannot grow with run time (the 10⁸-sample test shows it directly).
    #[test]
    fn forgets_its_history_exactly() {
        let n = 50;
        let mut a = SlidingDft::<64>::new(n).unwrap();
        let mut b = SlidingDft::<64>::new(n).unwrap();
        for i in 0..10 * n {
            a.push((i as f64 * 0.37).sin() * 1e3);
            b.push(f64::NAN);
        }
        for i in 0..n {
            let x = (2.0 * PI * i as f64 / n as f64).cos();
            a.push(x);
            b.push(x);
        }
        assert_eq!(a.bin(), b.bin());
    }

    /// A pure tone at the bin for 10⁸ samples: |X₁| stays within 1e-9 relative of N·A/2
    /// (the bound above predicts ~1e-14). The tone is tabulated over one period so that the
    /// input itself is exactly periodic and any error is the tracker's. (The plain
    /// recursion of eq. 12 on the same input drifts to 4.5e-10 after 10⁷ and 2.2e-9 after
    /// 10⁸ samples, measured off-line: this bound does tell the two apart.)
    #[test]
    fn pure_tone_after_1e8_samples() {
        const SAMPLES: u64 = 100_000_000;
        let n = 50;
        let amplitude = 5.0;
        let tone: Vec<f64> = (0..n)
            .map(|i| amplitude * (2.0 * PI * i as f64 / n as f64 + 0.3).sin())
            .collect();
        let exact = n as f64 * amplitude / 2.0;
        let mut dft = SlidingDft::<64>::new(n).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..SAMPLES {
            dft.push(tone[(i % n as u64) as usize]);
            if i >= n as u64 && i % 1_000_003 == 0 {
                worst = worst.max((dft.magnitude_sqr().sqrt() - exact).abs() / exact);
            }
        }
        worst = worst.max((dft.magnitude_sqr().sqrt() - exact).abs() / exact);
        println!("modulated SDFT with re-summation, 1e8 samples: worst relative error {worst:e}");
        assert!(worst < 1e-9, "relative magnitude error {worst:e}");
    }

    #[test]
    fn window_must_be_an_integer() {
        assert_eq!(tracking_window(80.0, 0.25e-3), Ok(50));
        assert_eq!(tracking_window(160.0, 0.25e-3), Ok(25));
        assert!(matches!(
            tracking_window(75.0, 0.25e-3),
            Err(TrackingWindowError::NotInteger { .. })
        ));
        assert!(tracking_window(80.0, 0.0).is_err());
        assert!(tracking_window(-80.0, 0.25e-3).is_err());
    }
}

//! The per-sample inertia estimator: two sliding DFTs → modulus → both roots → selection →
//! recursive polynomial fit (Vanbecelaere et al. 2022, Fig. 8 and 12).

use super::conversion::{InertiaRoots, ModulusToInertia};
use super::rls::{FitConfig, PolynomialFit};
use super::sdft::{SlidingDft, TrackingWindowError, WindowLengthError, tracking_window};
use super::selection::{RootSelection, RootSelector};
use super::window::History;
use crate::error::{InvalidValue, check_positive};
use crate::load::PolynomialLoad;
use crate::machine::Axis;
use crate::math::sqrt;

/// Default capacity W of the estimator's buffers \[samples\]: the longest window N it takes.
pub const DEFAULT_WINDOW_CAPACITY: usize = 256;

/// Why an estimator could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    /// A setting broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The tracking frequency is unusable (N = 1/(f·t_s) not a whole number ≥ 2).
    #[error(transparent)]
    Frequency(#[from] TrackingWindowError),
    /// The window does not fit the buffers.
    #[error(transparent)]
    Window(#[from] WindowLengthError),
}

/// Everything the estimator needs to know.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorConfig {
    /// The axis: J_r, k, b of the two-mass model used for the conversion (eq. 15–16) and
    /// the sample time t_s.
    pub axis: Axis,
    /// Tracking frequency f \[Hz\] of the injected torque; 1/(f·t_s) must be whole.
    pub frequency: f64,
    /// Stroke Δθ \[rad\]: positions are motor angles from A, φ = 2θ/Δθ − 1.
    pub stroke: f64,
    /// J_l1 only, or the switching scheme (eq. 27).
    pub selection: RootSelection,
    /// Degree, forgetting and initial covariance of the fit.
    pub fit: FitConfig,
}

impl EstimatorConfig {
    /// The window N = 1/(f·t_s) (eq. 13) \[samples\], from [`tracking_window`].
    ///
    /// # Errors
    /// [`EstimateError::Frequency`] if f or t_s is not > 0 or N is not whole.
    pub fn window_samples(&self) -> Result<usize, EstimateError> {
        Ok(tracking_window(self.frequency, self.axis.sample_time)? as usize)
    }

    /// Angular tracking frequency ω = 2πf [rad/s].
    #[must_use]
    pub fn omega(&self) -> f64 {
        2.0 * core::f64::consts::PI * self.frequency
    }

    /// Checks every field.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), EstimateError> {
        self.axis.validate()?;
        self.window_samples()?;
        check_positive("stroke", "> 0 rad", self.stroke)?;
        self.selection.validate()?;
        self.fit.validate()?;
        Ok(())
    }
}

/// One sample of the axis, as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Motor position θ from A \[rad\].
    pub position: f64,
    /// Motor speed θ̇ [rad/s].
    pub speed: f64,
    /// Motor torque T [N·m] (controller output plus injection).
    pub torque: f64,
    /// x_est: the estimation interval is on.
    pub estimating: bool,
}

/// What the estimator produced for one sample. Every value is NaN outside the estimation
/// interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Position θ(n − (N−1)/2) \[rad\]: the centre of the DFT window, to which the modulus
    /// belongs (the N/2 delay of Vanbecelaere et al. 2022; for even N the mean of the two middle samples).
    pub position: f64,
    /// M = |X₁\[θ̇\]|/|X₁\[T\]| (eq. 14) [(rad/s)/(N·m)], NaN until the first window is full.
    pub modulus: f64,
    /// M_avg over the last N moduli [(rad/s)/(N·m)].
    pub modulus_average: f64,
    /// Both roots of eq. (16).
    pub roots: InertiaRoots,
    /// Ĵ_l(n) [kg·m²]: the selected root; NaN for the first two windows, while x_th holds,
    /// and where the selected root is not a positive number.
    pub inertia: f64,
    /// x_th.
    pub threshold: bool,
    /// x_sel (true: J_l2).
    pub upper: bool,
    /// Whether Ĵ_l(n) went into the fit.
    pub fitted: bool,
}

/// The largest |φ| of an estimate that goes into the fit: the stroke, φ ∈ [−1, 1], and
/// 5 % beyond each end for the tracking error and the injected ripple.
pub const FIT_PHI_LIMIT: f64 = 1.05;

impl Estimate {
    const IDLE: Self = Self {
        position: f64::NAN,
        modulus: f64::NAN,
        modulus_average: f64::NAN,
        roots: InertiaRoots {
            lower: f64::NAN,
            upper: f64::NAN,
        },
        inertia: f64::NAN,
        threshold: false,
        upper: false,
        fitted: false,
    };
}

/// The on-line inertia estimator: one call of [`step`](Self::step) per controller sample,
/// no allocation, fixed-size state (buffers of `W` samples), no `std`.
///
/// On the rising edge of x_est the DFTs, the selector and the position delay start
/// afresh. While x_est holds, each sample updates both DFTs; from the first full window the
/// modulus is converted to both roots; after two windows the selected root, at the
/// delayed position, updates the fit. On the falling edge of x_est the fit is finished:
/// it becomes [`last_fit`](Self::last_fit), its samples are forgotten and its parameters
/// seed the next interval's fit (Vanbecelaere et al. 2022, §4.4), so a payload change is captured from the first
/// estimation movement after it.
///
/// ```
/// use ferrocam::estimate::{EstimatorConfig, FitConfig, InertiaEstimator, Measurement,
///     RootSelection};
/// let config = EstimatorConfig {
///     axis: ferrocam::reference::axis(),
///     frequency: 80.0,
///     stroke: ferrocam::reference::STROKE,
///     selection: RootSelection::Lower,
///     fit: FitConfig::for_movement(5, 2300.0),
/// };
/// let mut estimator: InertiaEstimator = InertiaEstimator::new(&config).unwrap();
/// let e = estimator.step(Measurement { position: 0.0, speed: 0.0, torque: 0.0, estimating: true });
/// assert!(e.inertia.is_nan()); // the first two windows give no estimate
/// ```
#[derive(Debug, Clone)]
pub struct InertiaEstimator<const W: usize = DEFAULT_WINDOW_CAPACITY> {
    config: EstimatorConfig,
    window: usize,
    conversion: ModulusToInertia,
    torque: SlidingDft<W>,
    speed: SlidingDft<W>,
    selector: RootSelector<W>,
    positions: History<f64, W>,
    fit: PolynomialFit,
    last_fit: Option<PolynomialFit>,
    estimating: bool,
}

impl<const W: usize> InertiaEstimator<W> {
    /// An idle estimator.
    ///
    /// # Errors
    /// [`EstimateError`] if the configuration is invalid or N > W.
    pub fn new(config: &EstimatorConfig) -> Result<Self, EstimateError> {
        config.validate()?;
        let window = config.window_samples()?;
        let conversion = ModulusToInertia::new(&config.axis, config.omega());
        Ok(Self {
            config: *config,
            window,
            conversion,
            torque: SlidingDft::new(window)?,
            speed: SlidingDft::new(window)?,
            selector: RootSelector::new(config.selection, &config.axis, config.omega(), window)?,
            // Ages 0..=N/2 are read for the window centre.
            positions: History::new(window / 2 + 1, 0.0),
            fit: PolynomialFit::new(config.fit)?,
            last_fit: None,
            estimating: false,
        })
    }

    /// The settings.
    #[must_use]
    pub fn config(&self) -> &EstimatorConfig {
        &self.config
    }

    /// The window N \[samples\].
    #[must_use]
    pub fn window(&self) -> usize {
        self.window
    }

    /// M_th = p·M_s [(rad/s)/(N·m)], NaN with [`RootSelection::Lower`].
    #[must_use]
    pub fn threshold(&self) -> f64 {
        self.selector.threshold()
    }

    /// Processes one sample.
    #[inline]
    pub fn step(&mut self, m: Measurement) -> Estimate {
        if !m.estimating {
            if self.estimating {
                self.finish_interval();
            }
            return Estimate::IDLE;
        }
        if !self.estimating {
            self.estimating = true;
            self.torque.clear();
            self.speed.clear();
            self.selector.clear();
            self.positions.clear();
        }
        self.torque.push(m.torque);
        self.speed.push(m.speed);
        self.positions.push(m.position);
        let n = self.window;
        if !self.torque.is_full() {
            return Estimate::IDLE;
        }
        let modulus_sqr = self.speed.magnitude_sqr() / self.torque.magnitude_sqr();
        let modulus = sqrt(modulus_sqr);
        let roots = self.conversion.roots_from_sqr(modulus_sqr);
        let choice = self.selector.step(modulus, roots);
        let half = n - 1;
        let position = 0.5 * (self.positions.get(half / 2) + self.positions.get(half.div_ceil(2)));
        // Two whole windows before the first estimate (Vanbecelaere et al. 2022, §4.3).
        let inertia = if self.torque.pushed() > 2 * n {
            choice.inertia
        } else {
            f64::NAN
        };
        let phi = 2.0 * position / self.config.stroke - 1.0;
        // The polynomial describes the stroke: a position beyond it (a trace in other
        // units, another movement) would be extrapolated by the Chebyshev regressors,
        // which grow like (2|φ|)ⁿ there, and dominate the fit.
        let fitted = phi.abs() <= FIT_PHI_LIMIT && self.fit.update(phi, inertia);
        Estimate {
            position,
            modulus,
            modulus_average: choice.modulus_average,
            roots,
            inertia,
            threshold: choice.threshold,
            upper: choice.upper,
            fitted,
        }
    }

    fn finish_interval(&mut self) {
        self.estimating = false;
        if self.fit.samples_used() > 0 {
            self.last_fit = Some(self.fit.clone());
        }
        self.fit.restart();
    }

    /// The fit of the interval in progress (or, between intervals, the seed of the next).
    #[must_use]
    pub fn current_fit(&self) -> &PolynomialFit {
        &self.fit
    }

    /// The fit finished at the last falling edge of x_est, if that interval used samples.
    #[must_use]
    pub fn last_fit(&self) -> Option<&PolynomialFit> {
        self.last_fit.as_ref()
    }

    /// [`last_fit`](Self::last_fit) as a load model over the stroke.
    #[must_use]
    pub fn last_load(&self) -> Option<PolynomialLoad> {
        self.last_fit
            .as_ref()
            .and_then(|f| f.polynomial(self.config.stroke).ok())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::modulus;

    fn config(frequency: f64) -> EstimatorConfig {
        EstimatorConfig {
            axis: crate::reference::axis(),
            frequency,
            stroke: crate::reference::STROKE,
            selection: RootSelection::Lower,
            fit: FitConfig::for_movement(5, 2300.0),
        }
    }

    /// Two whole windows of NaN, then the exact inertia at the window centre θ(n − 24.5),
    /// and the fit finished at the falling edge of x_est.
    #[test]
    fn warm_up_delay_and_interval_end() {
        let c = config(80.0);
        let mut est: InertiaEstimator = InertiaEstimator::new(&c).unwrap();
        assert_eq!(est.window(), 50);
        let w = c.omega();
        let a = c.axis;
        let jl = 0.004;
        let m = modulus(a.rotor_inertia, jl, a.stiffness, a.damping, w);
        let mut fitted = 0;
        for i in 0..400 {
            let wave = (w * i as f64 * a.sample_time).sin();
            let e = est.step(Measurement {
                position: 1e-3 * i as f64,
                speed: m * wave,
                torque: wave,
                estimating: true,
            });
            fitted += usize::from(e.fitted);
            if i < 100 {
                assert!(e.inertia.is_nan(), "sample {i}");
            } else {
                // The window holds samples i−49..i: its centre is i − 24.5.
                assert!((e.position - 1e-3 * (i as f64 - 24.5)).abs() < 1e-15, "{i}");
                // A tone sampled exactly: M to rounding, J_l to ~1e-12.
                assert!((e.inertia - jl).abs() < 1e-12, "sample {i}: {e:?}");
                assert!(e.fitted);
            }
        }
        assert_eq!(fitted, 300);
        assert!(est.last_fit().is_none());
        let idle = est.step(Measurement {
            position: 0.0,
            speed: 0.0,
            torque: 0.0,
            estimating: false,
        });
        assert!(idle.inertia.is_nan() && !idle.fitted);
        assert_eq!(est.last_fit().unwrap().samples_used(), 300);
        assert_eq!(est.current_fit().samples_used(), 0);
        // Inside the positions the fit saw (0.0755 … 0.375 rad, a narrow φ range). The zero
        // prior of the first fit costs J_l²/δ = 1.6e-9; the 300 residuals can take at most
        // that, so |Ĵ_l − J_l| ≤ sqrt(1.6e-9/300) ≈ 2.3e-6 there.
        let load = est.last_load().unwrap();
        let got = crate::load::Load::inertia(&load, 0.2).0;
        assert!((got - jl).abs() < 2.3e-6, "{got}");
    }

    #[test]
    fn rejects_unusable_settings() {
        let e = InertiaEstimator::<256>::new(&config(75.0)).unwrap_err();
        assert!(matches!(e, EstimateError::Frequency(_)), "{e}");
        assert!(e.to_string().contains("75 Hz"), "{e}");
        let e = InertiaEstimator::<32>::new(&config(80.0)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the window N must be 2 to 32 samples (the buffer capacity), got 50"
        );
        let mut bad = config(80.0);
        bad.stroke = -1.0;
        assert!(InertiaEstimator::<256>::new(&bad).is_err());
    }
}

//! Root selection: which solution of eq. (16) is the load inertia (Vanbecelaere et al. 2022, §4.3, §5.1, eq. 27).

use super::conversion::InertiaRoots;
use super::sdft::WindowLengthError;
use super::window::WindowSum;
use crate::error::InvalidValue;
use crate::freq::switching_inertia;
use crate::machine::Axis;

/// Default threshold factor p of M_th = p·M_s (Vanbecelaere et al. 2022 found 2.2 by trial).
pub const DEFAULT_THRESHOLD_FACTOR: f64 = 2.2;

/// How the estimator chooses between J_l1 and J_l2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootSelection {
    /// Always J_l1 — right when the load inertia stays below J_ls over the whole stroke
    /// (the reference mechanism at 80 Hz).
    Lower,
    /// The threshold scheme of eq. (27) for strokes that cross J_ls (160 Hz):
    ///
    /// - x_th = (M_avg ≤ p·M_s), M_avg the moving average of M over the last N values;
    ///   while x_th holds the estimate is NaN (near J_ls the two roots are ill-conditioned
    ///   and M can fall below M_s, where no root exists);
    /// - rising edge of x_th (M enters the band): x_sel is kept;
    /// - falling edge of x_th (M leaves the band): x_sel **toggles** — the stroke has crossed
    ///   J_ls, so the estimate moves to the other root;
    /// - x_sel = false selects J_l1, true selects J_l2.
    ///
    /// Vanbecelaere et al. 2022 say x_sel becomes true at the falling edge and false at the rising edge;
    /// read literally that selects J_l2 after *every* passage, which is wrong after the
    /// second crossing of a stroke whose inertia rises through J_ls and falls back. The
    /// toggle is right for any number of crossings. What it assumes: each passage through
    /// the band is a crossing, i.e. no extremum of J_l lies inside the band — M alone cannot
    /// tell a crossing from a turn-back there, since both roots leave the band at M = M_th.
    /// A passage that begins before the first valid M_avg is not counted as a crossing.
    Switching {
        /// p of M_th = p·M_s, > 1.
        threshold_factor: f64,
        /// Whether the first valid estimate is on J_l2 (the stroke starts above J_ls).
        start_on_upper: bool,
    },
}

impl RootSelection {
    /// The selection for `axis` carrying a load whose inertia lies in
    /// `[0, max_load_inertia]` [kg·m²]: [`Lower`](Self::Lower) if that stays below J_ls at
    /// `omega` [rad/s], else [`Switching`](Self::Switching) with p = 2.2, starting on J_l1.
    #[must_use]
    pub fn for_inertia_range(axis: &Axis, omega: f64, max_load_inertia: f64) -> Self {
        if max_load_inertia < switching_modulus_point(axis, omega).0 {
            Self::Lower
        } else {
            Self::Switching {
                threshold_factor: DEFAULT_THRESHOLD_FACTOR,
                start_on_upper: false,
            }
        }
    }

    /// Checks p > 1 (p ≤ 1 would put M_th at or below the smallest modulus M_s).
    ///
    /// # Errors
    /// [`InvalidValue`] naming `threshold_factor`.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        match *self {
            Self::Switching {
                threshold_factor, ..
            } if !(threshold_factor.is_finite() && threshold_factor > 1.0) => Err(
                InvalidValue::new("threshold_factor", "> 1", threshold_factor),
            ),
            _ => Ok(()),
        }
    }
}

/// (J_ls, M_s) of `axis` at `omega` (eq. 23).
fn switching_modulus_point(axis: &Axis, omega: f64) -> (f64, f64) {
    switching_inertia(axis.rotor_inertia, axis.stiffness, axis.damping, omega)
}

/// What the selector decided for one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    /// The selected inertia [kg·m²], NaN while x_th holds, before M_avg is valid, or when the
    /// selected root is not a finite positive number.
    pub inertia: f64,
    /// M_avg [(rad/s)/(N·m)], NaN until N moduli have been seen.
    pub modulus_average: f64,
    /// x_th.
    pub threshold: bool,
    /// x_sel (true: J_l2).
    pub upper: bool,
}

/// The stateful selector of eq. (27): moving average, threshold, edges.
#[derive(Debug, Clone)]
pub struct RootSelector<const W: usize> {
    selection: RootSelection,
    /// M_th = p·M_s [(rad/s)/(N·m)]; unused with `Lower`.
    threshold: f64,
    average: WindowSum<f64, W>,
    len: usize,
    in_band: bool,
    upper: bool,
    /// Whether the current band passage began after M_avg became valid.
    entered: bool,
    primed: bool,
}

impl<const W: usize> RootSelector<W> {
    /// A selector for `axis` (J_r, k, b) at `omega` [rad/s] averaging M over `window`
    /// values (N, as the estimator uses it).
    ///
    /// # Errors
    /// [`WindowLengthError`] unless `2 ≤ window ≤ W`.
    pub fn new(
        selection: RootSelection,
        axis: &Axis,
        omega: f64,
        window: usize,
    ) -> Result<Self, WindowLengthError> {
        WindowLengthError::check::<W>(window)?;
        let threshold = match selection {
            RootSelection::Lower => f64::NAN,
            RootSelection::Switching {
                threshold_factor, ..
            } => threshold_factor * switching_modulus_point(axis, omega).1,
        };
        let mut s = Self {
            selection,
            threshold,
            average: WindowSum::new(window, 0.0),
            len: window,
            in_band: false,
            upper: false,
            entered: false,
            primed: false,
        };
        s.clear();
        Ok(s)
    }

    /// M_th [(rad/s)/(N·m)] (NaN with [`RootSelection::Lower`]).
    #[must_use]
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Back to the state before the first modulus.
    pub fn clear(&mut self) {
        self.average.clear();
        self.in_band = false;
        self.entered = false;
        self.primed = false;
        self.upper = matches!(
            self.selection,
            RootSelection::Switching {
                start_on_upper: true,
                ..
            }
        );
    }

    /// Feeds modulus `modulus` and its two roots; returns the selected inertia.
    #[inline]
    pub fn step(&mut self, modulus: f64, roots: InertiaRoots) -> Choice {
        self.average.push(modulus);
        let modulus_average = if self.average.is_full() {
            self.average.sum() / self.len as f64
        } else {
            f64::NAN
        };
        if !self.average.is_full() {
            return Choice {
                inertia: f64::NAN,
                modulus_average,
                threshold: false,
                upper: self.upper,
            };
        }
        if let RootSelection::Switching { .. } = self.selection {
            if modulus_average.is_nan() {
                // Bad input (a NaN sample spoils M_avg for up to 2N values): no estimate,
                // and no edge — the band state and x_sel stay as they were.
                return Choice {
                    inertia: f64::NAN,
                    modulus_average,
                    threshold: self.in_band,
                    upper: self.upper,
                };
            }
            let in_band = modulus_average <= self.threshold;
            if !self.primed {
                self.primed = true;
            } else if in_band && !self.in_band {
                self.entered = true;
            } else if !in_band && self.in_band {
                if self.entered {
                    self.upper = !self.upper;
                }
                self.entered = false;
            }
            self.in_band = in_band;
        }
        let root = if self.upper { roots.upper } else { roots.lower };
        let inertia = if !self.in_band && root.is_finite() && root > 0.0 {
            root
        } else {
            f64::NAN
        };
        Choice {
            inertia,
            modulus_average,
            threshold: self.in_band,
            upper: self.upper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimate::ModulusToInertia;
    use crate::freq::modulus;
    use core::f64::consts::PI;

    fn model() -> Axis {
        crate::reference::axis()
    }

    fn m_of(jl: f64, w: f64) -> f64 {
        let a = model();
        modulus(a.rotor_inertia, jl, a.stiffness, a.damping, w)
    }

    #[test]
    fn picks_lower_when_the_range_stays_below_the_switching_point() {
        let m = model();
        // Reference stroke max 0.008867 kg·m² (the built-in mechanism); J_ls = 0.016733 at 80 Hz and
        // 0.004185 at 160 Hz.
        assert_eq!(
            RootSelection::for_inertia_range(&m, 2.0 * PI * 80.0, 0.008867),
            RootSelection::Lower
        );
        assert!(matches!(
            RootSelection::for_inertia_range(&m, 2.0 * PI * 160.0, 0.008867),
            RootSelection::Switching { .. }
        ));
        let bad = RootSelection::Switching {
            threshold_factor: 0.9,
            start_on_upper: false,
        };
        assert_eq!(
            bad.validate().unwrap_err().to_string(),
            "threshold_factor must be > 1, got 0.9"
        );
    }

    /// A stroke J(t) rising from 0.0014 through J_ls = 0.004185 to 0.0089 and back (160 Hz):
    /// fed the exact modulus of eq. (15), the selector returns the true J outside the band
    /// on both sides of both crossings, NaN inside it. The literal rule of Vanbecelaere et al. 2022 (x_sel true
    /// after each falling edge) would return J_l2 after the second crossing.
    #[test]
    fn follows_a_stroke_that_crosses_the_switching_point_twice() {
        let m = model();
        let w = 2.0 * PI * 160.0;
        let conv = ModulusToInertia::new(&m, w);
        let js = switching_modulus_point(&m, w).0;
        let window = 25;
        let mut sel = RootSelector::<32>::new(
            RootSelection::Switching {
                threshold_factor: DEFAULT_THRESHOLD_FACTOR,
                start_on_upper: false,
            },
            &m,
            w,
            window,
        )
        .unwrap();
        let samples = 4000;
        let truth = |i: usize| {
            let s = (PI * i as f64 / samples as f64).sin();
            0.0014 + (0.0089 - 0.0014) * s * s
        };
        let (mut edges_in, mut edges_out, mut valid) = (0, 0, 0);
        let mut was_in = false;
        let mut seen_literal_failure = false;
        for i in 0..samples {
            let j = truth(i);
            let mm = m_of(j, w);
            let c = sel.step(mm, conv.roots(mm));
            edges_in += usize::from(c.threshold && !was_in);
            edges_out += usize::from(!c.threshold && was_in);
            was_in = c.threshold;
            if c.inertia.is_finite() {
                valid += 1;
                // M_avg lags M by (N−1)/2 samples, so the first samples after leaving the
                // band are already past it; the selected root is then the true one.
                assert!(
                    (c.inertia - j).abs() < 1e-9 * j,
                    "sample {i}: J = {j}, got {} (upper = {})",
                    c.inertia,
                    c.upper
                );
                assert_eq!(c.upper, j > js, "sample {i}");
                // The literal rule holds x_sel = true after any falling edge.
                seen_literal_failure |= edges_out == 2 && !c.upper;
            }
        }
        assert_eq!((edges_in, edges_out), (2, 2));
        assert!(
            seen_literal_failure,
            "the second crossing was not exercised"
        );
        assert!(valid > samples * 8 / 10, "only {valid} valid samples");
    }

    /// A burst of NaN moduli (a bad sensor sample) on the J_l2 side is no band passage:
    /// x_sel stays, and the estimates resume on the right root.
    #[test]
    fn a_nan_burst_does_not_toggle() {
        let m = model();
        let w = 2.0 * PI * 160.0;
        let conv = ModulusToInertia::new(&m, w);
        let switching = RootSelection::Switching {
            threshold_factor: DEFAULT_THRESHOLD_FACTOR,
            start_on_upper: true,
        };
        let mut sel = RootSelector::<32>::new(switching, &m, w, 25).unwrap();
        let j = 0.008;
        let mm = m_of(j, w);
        for i in 0..200 {
            let input = if (80..90).contains(&i) { f64::NAN } else { mm };
            let c = sel.step(input, conv.roots(input));
            assert!(c.upper && !c.threshold, "sample {i}");
            // The window sum heals within 2N = 50 pushes after the last NaN (sample 89).
            if i >= 24 && !(80..140).contains(&i) {
                assert!((c.inertia - j).abs() < 1e-9 * j, "sample {i}: {c:?}");
            }
        }
    }

    #[test]
    fn lower_never_thresholds() {
        let m = model();
        let w = 2.0 * PI * 80.0;
        let conv = ModulusToInertia::new(&m, w);
        let mut sel = RootSelector::<64>::new(RootSelection::Lower, &m, w, 50).unwrap();
        for i in 0..200 {
            let j = 0.0014 + 1e-5 * i as f64;
            let mm = m_of(j, w);
            let c = sel.step(mm, conv.roots(mm));
            assert!(!c.threshold);
            if i >= 49 {
                assert!((c.inertia - j).abs() < 1e-9 * j);
            } else {
                assert!(c.inertia.is_nan());
            }
        }
    }
}

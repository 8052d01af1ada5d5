//! The friction map of §4.4 of Bäckström (2014) (reference in [`crate::identify`]): the
//! motor torque of runs at constant speed, averaged over narrow position bins (0.109° in
//! Bäckström (2014)), at a slow and a fast speed in one direction.
//!
//! At constant speed ω the torque is the friction T_f = c(θ) + v ω (the load torque and
//! the inertial terms vanish on a horizontal axis at steady speed): the mean per bin at
//! the slow speed ω_s and the fast speed ω_f gives the viscous coefficient
//! v = mean over common bins of (m_f − m_s) / (ω_f − ω_s), and the position-dependent
//! Coulomb part c(θ) = m_s(θ) − v ω_s. Samples whose speed is off the run's median by more
//! than a tolerance (start, stop, reversal) are left out, and so are samples moving the
//! other way: map each direction with its own pair of runs.
//!
//! The map is the torque the motor supplies in that direction, so read as a load table's
//! T_l(θ) it is a feed-forward of the Coulomb part for motion in that direction.

use alloc::vec::Vec;

use super::{IdentifyError, check_same_length, check_samples};
use crate::error::{InvalidValue, check_positive};
use crate::math::{floor, sqrt};

/// The bin width of Bäckström (2014), §4.4,, 0.109° \[rad\].
pub const DEFAULT_BIN_WIDTH: f64 = 0.109 * core::f64::consts::PI / 180.0;

/// The most bins a map may have.
pub const MAX_BINS: usize = 10_000_000;

/// One constant-speed run: motor angle \[rad\], speed [rad/s] and torque [N·m] per sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantSpeedRun<'a> {
    /// Motor angle θ \[rad\].
    pub position: &'a [f64],
    /// Motor speed θ̇ [rad/s].
    pub speed: &'a [f64],
    /// Motor torque [N·m].
    pub torque: &'a [f64],
}

/// How the map is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionSettings {
    /// Bin width \[rad\], > 0 (default [`DEFAULT_BIN_WIDTH`]).
    pub bin_width: f64,
    /// Samples whose speed differs from the run's median speed by more than this fraction
    /// of it are left out (default 0.5).
    pub speed_tolerance: f64,
    /// Bins with fewer samples are left out (default 2, the fewest with a deviation).
    pub min_samples: usize,
}

impl Default for FrictionSettings {
    fn default() -> Self {
        Self {
            bin_width: DEFAULT_BIN_WIDTH,
            speed_tolerance: 0.5,
            min_samples: 2,
        }
    }
}

/// Mean and spread of the torque in one bin of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinStatistics {
    /// Mean torque [N·m].
    pub mean: f64,
    /// Sample standard deviation [N·m].
    pub std: f64,
    /// Samples.
    pub count: usize,
}

impl BinStatistics {
    /// The standard error of the mean, std/√count [N·m].
    #[must_use]
    pub fn standard_error(&self) -> f64 {
        self.std / sqrt(self.count as f64)
    }
}

/// One position bin of the map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionBin {
    /// Centre of the bin \[rad\].
    pub theta: f64,
    /// Coulomb part c(θ) = m_s − v ω_s, signed as the motor torque [N·m].
    pub coulomb: f64,
    /// The slow run in this bin.
    pub slow: BinStatistics,
    /// The fast run in this bin, if it covered it.
    pub fast: Option<BinStatistics>,
}

/// The friction map of one direction.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionMap {
    /// Bins covered by the slow run, by increasing θ.
    pub bins: Vec<FrictionBin>,
    /// Viscous coefficient v [N·m·s/rad] (0 without a fast run).
    pub viscous: f64,
    /// Mean speed of the slow run's samples used [rad/s].
    pub slow_speed: f64,
    /// Mean speed of the fast run's samples used [rad/s], if given.
    pub fast_speed: Option<f64>,
    /// Bins both runs cover (those v comes from).
    pub common_bins: usize,
    /// The standard error of v from the spread of (m_f − m_s) over the common bins
    /// [N·m·s/rad].
    pub viscous_standard_error: f64,
    /// RMS of c(θ) over the bins [N·m].
    pub coulomb_rms: f64,
}

/// Running sums of one bin.
#[derive(Debug, Clone, Copy, Default)]
struct Accumulator {
    count: usize,
    mean: f64,
    m2: f64,
}

impl Accumulator {
    fn add(&mut self, x: f64) {
        self.count += 1;
        let d = x - self.mean;
        self.mean += d / self.count as f64;
        self.m2 += d * (x - self.mean);
    }

    fn statistics(&self) -> BinStatistics {
        BinStatistics {
            mean: self.mean,
            std: if self.count > 1 {
                sqrt(self.m2 / (self.count - 1) as f64)
            } else {
                0.0
            },
            count: self.count,
        }
    }
}

/// The binned steady part of one run: (first bin index, accumulators, mean speed).
struct Binned {
    first: i64,
    bins: Vec<Accumulator>,
    speed: f64,
}

impl Binned {
    fn get(&self, index: i64) -> Option<&Accumulator> {
        usize::try_from(index - self.first)
            .ok()
            .and_then(|i| self.bins.get(i))
    }
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bin_run(
    name: &'static str,
    run: &ConstantSpeedRun<'_>,
    settings: &FrictionSettings,
    direction: f64,
) -> Result<Binned, IdentifyError> {
    check_same_length(("position", run.position), ("speed", run.speed))?;
    check_same_length(("position", run.position), ("torque", run.torque))?;
    check_samples("position", run.position)?;
    check_samples("speed", run.speed)?;
    check_samples("torque", run.torque)?;
    let moving: Vec<f64> = run
        .speed
        .iter()
        .copied()
        .filter(|w| w * direction > 0.0)
        .collect();
    if moving.is_empty() {
        return Err(IdentifyError::NoSamples {
            reason: if name == "slow" {
                "the slow run has no sample moving in the map's direction"
            } else {
                "the fast run has no sample moving in the map's direction"
            },
        });
    }
    let typical = median(&moving);
    let steady = |w: f64| (w - typical).abs() <= settings.speed_tolerance * typical.abs();
    let w = settings.bin_width;
    let index = |theta: f64| floor(theta / w) as i64;
    let (mut lo, mut hi) = (i64::MAX, i64::MIN);
    for (&theta, &speed) in run.position.iter().zip(run.speed) {
        if steady(speed) {
            lo = lo.min(index(theta));
            hi = hi.max(index(theta));
        }
    }
    let span = usize::try_from(hi.saturating_sub(lo)).unwrap_or(usize::MAX);
    if span >= MAX_BINS {
        return Err(InvalidValue::new(
            "bin_width",
            "wide enough for at most 10^7 bins over the run",
            w,
        )
        .into());
    }
    let mut bins = alloc::vec![Accumulator::default(); span + 1];
    let mut speed = Accumulator::default();
    for ((&theta, &omega), &torque) in run.position.iter().zip(run.speed).zip(run.torque) {
        if steady(omega) {
            bins[(index(theta) - lo) as usize].add(torque);
            speed.add(omega);
        }
    }
    Ok(Binned {
        first: lo,
        bins,
        speed: speed.mean,
    })
}

/// The friction map from a `slow` run and, optionally, a `fast` one in the same direction
/// (the direction of the slow run's median speed).
///
/// # Errors
/// [`IdentifyError`] for lengths that differ, a non-finite sample, a bad setting, runs
/// without steady samples, a fast run that is not faster in the same direction, or no bin
/// the two runs share.
pub fn friction_map(
    slow: &ConstantSpeedRun<'_>,
    fast: Option<&ConstantSpeedRun<'_>>,
    settings: &FrictionSettings,
) -> Result<FrictionMap, IdentifyError> {
    check_positive("bin_width", "> 0 rad", settings.bin_width)?;
    check_positive("speed_tolerance", "> 0", settings.speed_tolerance)?;
    check_samples("slow run speed", slow.speed)?;
    if slow.speed.is_empty() {
        return Err(IdentifyError::NoSamples {
            reason: "the slow run is empty",
        });
    }
    let direction = if median(slow.speed) < 0.0 { -1.0 } else { 1.0 };
    let slow_bins = bin_run("slow", slow, settings, direction)?;
    let fast_bins = fast
        .map(|f| bin_run("fast", f, settings, direction))
        .transpose()?;
    let min = settings.min_samples.max(1);
    let mut differences = Vec::new();
    if let Some(f) = &fast_bins {
        if f.speed.is_nan() || f.speed.abs() <= slow_bins.speed.abs() {
            return Err(IdentifyError::BadResult {
                what: "the fast run's mean speed",
                value: f.speed,
                reason: "it must be faster than the slow run, in the same direction",
            });
        }
        for (i, s) in slow_bins.bins.iter().enumerate() {
            let index = slow_bins.first + i as i64;
            if let Some(fb) = f.get(index).filter(|fb| fb.count >= min && s.count >= min) {
                differences.push(fb.mean - s.mean);
            }
        }
        if differences.is_empty() {
            return Err(IdentifyError::NoSamples {
                reason: "the slow and the fast run share no position bin",
            });
        }
    }
    let (viscous, viscous_standard_error) = match &fast_bins {
        Some(f) => {
            let dw = f.speed - slow_bins.speed;
            let mut acc = Accumulator::default();
            differences.iter().for_each(|&d| acc.add(d));
            let st = acc.statistics();
            (st.mean / dw, st.standard_error() / dw.abs())
        }
        None => (0.0, 0.0),
    };
    let w = settings.bin_width;
    let bins: Vec<FrictionBin> = slow_bins
        .bins
        .iter()
        .enumerate()
        .filter(|(_, acc)| acc.count >= min)
        .map(|(i, acc)| {
            let index = slow_bins.first + i as i64;
            let slow = acc.statistics();
            FrictionBin {
                theta: (index as f64 + 0.5) * w,
                coulomb: slow.mean - viscous * slow_bins.speed,
                slow,
                fast: fast_bins
                    .as_ref()
                    .and_then(|f| f.get(index))
                    .filter(|a| a.count >= min)
                    .map(Accumulator::statistics),
            }
        })
        .collect();
    if bins.is_empty() {
        return Err(IdentifyError::NoSamples {
            reason: "no position bin of the slow run has enough samples",
        });
    }
    let coulomb_rms =
        sqrt(bins.iter().map(|b| b.coulomb * b.coulomb).sum::<f64>() / bins.len() as f64);
    Ok(FrictionMap {
        common_bins: differences.len(),
        bins,
        viscous,
        slow_speed: slow_bins.speed,
        fast_speed: fast_bins.map(|f| f.speed),
        viscous_standard_error,
        coulomb_rms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact torque c(θ) + v ω at two speeds: the map returns c and v to rounding.
    #[test]
    fn exact_friction_is_recovered() {
        let c = |theta: f64| 0.2 + 0.05 * (theta * 40.0).sin();
        let v = 0.3;
        let run = |speed: f64, samples: usize| {
            let h = 1e-3;
            let position: Vec<f64> = (0..samples).map(|k| speed * k as f64 * h).collect();
            let torque: Vec<f64> = position.iter().map(|&t| c(t) + v * speed).collect();
            (position, alloc::vec![speed; samples], torque)
        };
        let (p1, s1, t1) = run(0.04, 20_000);
        let (p2, s2, t2) = run(0.8, 1000);
        let slow = ConstantSpeedRun {
            position: &p1,
            speed: &s1,
            torque: &t1,
        };
        let fast = ConstantSpeedRun {
            position: &p2,
            speed: &s2,
            torque: &t2,
        };
        let map = friction_map(&slow, Some(&fast), &FrictionSettings::default()).unwrap();
        assert!((map.viscous - v).abs() < 1e-3, "{}", map.viscous);
        // The end bins are covered in part only: their mean is not at their centre.
        for b in &map.bins[1..map.bins.len() - 1] {
            // The bin mean of c over a bin of 0.0019 rad: within c'' w² ≈ 3e-4 of c(centre).
            assert!((b.coulomb - c(b.theta)).abs() < 5e-4, "{b:?}");
        }
        // A "fast" run that is slower is refused; so is an empty one.
        assert!(friction_map(&fast, Some(&slow), &FrictionSettings::default()).is_err());
        let empty = ConstantSpeedRun {
            position: &[],
            speed: &[],
            torque: &[],
        };
        assert!(friction_map(&empty, None, &FrictionSettings::default()).is_err());
    }
}

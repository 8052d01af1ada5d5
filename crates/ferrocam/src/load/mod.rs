//! What the axis drives: load inertia J_l(θ), its slope dJ_l/dθ and the load torque T_l(θ).
//!
//! One trait, [`Load`], carries the mechanism through the whole library: the optimizer, the
//! simulator, the estimator's reference and the time-optimal generator all take it, whether
//! the mechanism came from a formula ([`SliderCrank`]), a CAD export ([`TableLoad`]), the
//! estimator ([`PolynomialLoad`]) or a constant ([`ConstantLoad`]).
//!
//! Angles are **motor angles in rad measured from position A** of the stroke; inertias are
//! reflected to the motor (kg·m²); torques are N·m at the motor. T_l is the torque the motor
//! must supply to hold the load, the convention of eq. (9) of F. Vanbecelaere,
//! N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte, K. Stockman, "On-line motion
//! profile optimization for reciprocating mechanisms", Mechanism and Machine Theory, 2022
//! ("Vanbecelaere et al. 2022"; its eq. 1 writes T_l on the other side of the load
//! equation).

mod constant;
mod polynomial;
mod scaled;
mod slider_crank;
#[cfg(feature = "alloc")]
mod table;

pub use constant::ConstantLoad;
pub use polynomial::{MAX_POLYNOMIAL_DEGREE, PolynomialLoad};
pub use scaled::Scaled;
pub use slider_crank::{SliderCrank, SliderCrankGeometry};
#[cfg(feature = "alloc")]
pub use table::{TableLoad, TablePoint};

use crate::error::{InvalidValue, Readable};

/// A mechanism seen from the motor shaft.
pub trait Load {
    /// Load inertia J_l and its slope dJ_l/dθ at motor angle `theta` \[rad\]:
    /// (kg·m², kg·m²/rad). The ½ dJ_l/dθ θ̇² term of eq. (9) of Vanbecelaere et al. 2022
    /// comes from the slope.
    fn inertia(&self, theta: f64) -> (f64, f64);

    /// Load torque T_l at `theta` [N·m] (gravity, process forces): the torque the motor must
    /// supply to hold the load at rest there. Zero by default.
    fn torque(&self, theta: f64) -> f64 {
        let _ = theta;
        0.0
    }

    /// J_l, dJ_l/dθ and T_l at `theta` in one call, (kg·m², kg·m²/rad, N·m): exactly
    /// ([`Self::inertia`], [`Self::torque`]), which it calls by default; a model whose
    /// inertia and torque share work (the slider-crank's kinematics, a table's interval)
    /// does it once. The integrations of the time-optimal generator evaluate the model
    /// through it.
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        let (j, dj) = self.inertia(theta);
        (j, dj, self.torque(theta))
    }

    /// The motor-angle interval \[rad\] on which the model is defined, `None` if everywhere.
    fn domain(&self) -> Option<(f64, f64)> {
        None
    }

    /// Whether inertia and load torque are the same at every position (then J_l' = 0):
    /// planners take their constant-dynamics paths for such a load. False by default.
    fn is_constant(&self) -> bool {
        false
    }
}

impl<L: Load + ?Sized> Load for &L {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        (**self).inertia(theta)
    }
    fn torque(&self, theta: f64) -> f64 {
        (**self).torque(theta)
    }
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        (**self).inertia_and_torque(theta)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        (**self).domain()
    }
    fn is_constant(&self) -> bool {
        (**self).is_constant()
    }
}

#[cfg(feature = "alloc")]
impl<L: Load + ?Sized> Load for alloc::boxed::Box<L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        (**self).inertia(theta)
    }
    fn torque(&self, theta: f64) -> f64 {
        (**self).torque(theta)
    }
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        (**self).inertia_and_torque(theta)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        (**self).domain()
    }
    fn is_constant(&self) -> bool {
        (**self).is_constant()
    }
}

/// Why a load model or a load on a motion was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// A parameter broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The motion leaves the interval on which the load is defined.
    #[error(
        "the motion from {from} rad to {to} rad leaves the load's domain [{domain_from}, {domain_to}] rad"
    )]
    OutsideDomain {
        /// Start of the motion \[rad\].
        from: f64,
        /// End of the motion \[rad\].
        to: f64,
        /// Start of the load's domain \[rad\].
        domain_from: f64,
        /// End of the load's domain \[rad\].
        domain_to: f64,
    },
    /// The load inertia is negative, or the total (constant part plus load) not positive, at
    /// `theta`.
    #[error(
        "the load inertia must be >= 0 and the total inertia > 0 everywhere on the motion; at theta = {theta} rad the load inertia is {} kg·m² (total {} kg·m²)",
        Readable(*load_inertia),
        Readable(*total_inertia)
    )]
    NonPositiveInertia {
        /// Where \[rad\].
        theta: f64,
        /// J_l there [kg·m²].
        load_inertia: f64,
        /// J_r + J_l there [kg·m²].
        total_inertia: f64,
    },
    /// The model returns a non-finite value at `theta`.
    #[error("the load model is not finite at theta = {theta} rad")]
    NotFinite {
        /// Where \[rad\].
        theta: f64,
    },
    /// A table row is wrong.
    #[error("table row {row}: {reason}")]
    TableRow {
        /// 1-based data row (the header is row 0).
        row: usize,
        /// What is wrong with it.
        reason: TableRowProblem,
    },
    /// The table has too few rows for a cubic spline.
    #[error("a load table needs at least 4 rows, got {rows}")]
    TooFewRows {
        /// Rows given.
        rows: usize,
    },
}

/// What is wrong with a table row.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TableRowProblem {
    /// θ is not greater than the previous row's.
    #[error(
        "theta {theta} rad is not greater than the previous row's {previous} rad (rows must be sorted by theta)"
    )]
    Unsorted {
        /// This row's θ \[rad\].
        theta: f64,
        /// The previous row's θ \[rad\].
        previous: f64,
    },
    /// θ equals the previous row's.
    #[error("duplicate theta {theta} rad")]
    Duplicate {
        /// The repeated θ \[rad\].
        theta: f64,
    },
    /// A value is NaN or infinite.
    #[error("{column} is not finite ({value})")]
    NotFinite {
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// The inertia is negative (zero is allowed: a linkage at a dead centre can have none;
    /// the total with the constant inertia is checked over the motion).
    #[error("inertia must be >= 0 kg·m², got {}", Readable(*value))]
    NegativeInertia {
        /// The value [kg·m²].
        value: f64,
    },
}

/// Number of samples [`check_motion`] evaluates between the ends of a motion.
pub const CHECK_SAMPLES: usize = 2048;

/// Checks that `load` can carry a motion over `[from, to]` (either order) with rotor inertia
/// `rotor_inertia` [kg·m²]: the interval lies in the load's domain, and at
/// [`CHECK_SAMPLES`]` + 1` evenly spaced points J_l and T_l are finite, J_l ≥ 0 (it may be 0
/// at points, as a linkage at a dead centre) and J_r + J_l > 0.
///
/// # Errors
/// [`LoadError::OutsideDomain`], [`LoadError::NonPositiveInertia`] or
/// [`LoadError::NotFinite`], naming the position.
pub fn check_motion<L: Load + ?Sized>(
    load: &L,
    rotor_inertia: f64,
    from: f64,
    to: f64,
) -> Result<(), LoadError> {
    crate::error::check_finite("motion start", from)?;
    crate::error::check_finite("motion end", to)?;
    crate::error::check_non_negative("rotor_inertia", ">= 0 kg·m²", rotor_inertia)?;
    let (lo, hi) = if from <= to { (from, to) } else { (to, from) };
    if let Some((d0, d1)) = load.domain() {
        let slack = 1e-9 * (1.0 + d1.abs().max(d0.abs()));
        if lo < d0 - slack || hi > d1 + slack {
            return Err(LoadError::OutsideDomain {
                from,
                to,
                domain_from: d0,
                domain_to: d1,
            });
        }
    }
    for i in 0..=CHECK_SAMPLES {
        let theta = lo + (hi - lo) * (i as f64 / CHECK_SAMPLES as f64);
        let (j, dj) = load.inertia(theta);
        let t = load.torque(theta);
        if !(j.is_finite() && dj.is_finite() && t.is_finite()) {
            return Err(LoadError::NotFinite { theta });
        }
        let total = rotor_inertia + j;
        if j < 0.0 || total <= 0.0 {
            return Err(LoadError::NonPositiveInertia {
                theta,
                load_inertia: j,
                total_inertia: total,
            });
        }
    }
    Ok(())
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

/// Asserts that [`Load::inertia_and_torque`] of `load` at `theta` is bit for bit
/// ([`Load::inertia`], [`Load::torque`]): the check of every model that overrides it.
#[cfg(test)]
pub(crate) fn assert_combined_is_separate(load: &impl Load, theta: f64) {
    let (j, dj) = load.inertia(theta);
    let both = load.inertia_and_torque(theta);
    assert_eq!(
        [both.0, both.1, both.2].map(f64::to_bits),
        [j, dj, load.torque(theta)].map(f64::to_bits),
        "{theta}"
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Dip;
    impl Load for Dip {
        fn inertia(&self, theta: f64) -> (f64, f64) {
            (theta - 1.0, 1.0)
        }
        fn domain(&self) -> Option<(f64, f64)> {
            Some((0.0, 3.0))
        }
    }

    #[test]
    fn check_motion_names_the_position() {
        match check_motion(&Dip, 0.0, 0.0, 2.0) {
            Err(LoadError::NonPositiveInertia { theta, .. }) => assert_eq!(theta, 0.0),
            other => panic!("{other:?}"),
        }
        assert!(check_motion(&Dip, 0.0, 1.5, 2.5).is_ok());
        assert!(matches!(
            check_motion(&Dip, 0.0, 1.5, 3.5),
            Err(LoadError::OutsideDomain { .. })
        ));
    }
}

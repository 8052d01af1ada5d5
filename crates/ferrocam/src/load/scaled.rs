use super::Load;
use crate::error::InvalidValue;

/// A load whose inertia and load torque are `factor` times another's: a payload change
/// of relative size `factor − 1` spread evenly over the mechanism (Vanbecelaere et al. 2022, §5.2, changes one
/// mass; where the load has no masses to change, e.g. a table, this is the stand-in).
///
/// ```
/// use ferrocam::load::{ConstantLoad, Load, Scaled};
/// let heavier = Scaled::new(ConstantLoad::new(0.004)?.with_torque(1.0)?, 1.2)?;
/// assert!((heavier.inertia(0.3).0 - 0.0048).abs() < 1e-15);
/// assert!((heavier.torque(0.3) - 1.2).abs() < 1e-15);
/// # Ok::<(), ferrocam::InvalidValue>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled<L> {
    load: L,
    factor: f64,
}

impl<L: Load> Scaled<L> {
    /// `load` scaled by `factor` (finite, ≥ 0).
    ///
    /// # Errors
    /// If `factor` is negative or not finite.
    pub fn new(load: L, factor: f64) -> Result<Self, InvalidValue> {
        crate::error::check_non_negative("scale factor", ">= 0", factor)?;
        Ok(Self { load, factor })
    }
}

impl<L: Load> Load for Scaled<L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        let (j, dj) = self.load.inertia(theta);
        (self.factor * j, self.factor * dj)
    }
    fn torque(&self, theta: f64) -> f64 {
        self.factor * self.load.torque(theta)
    }
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        let (j, dj, t) = self.load.inertia_and_torque(theta);
        (self.factor * j, self.factor * dj, self.factor * t)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.load.domain()
    }
}

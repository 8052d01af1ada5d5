use super::Load;
use crate::error::{InvalidValue, check_non_negative};

/// A load whose inertia does not change with position, with an optional constant load
/// torque (a weight on a drum, a constant process force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLoad {
    inertia: f64,
    torque: f64,
}

impl ConstantLoad {
    /// A load of `inertia` [kg·m²] reflected to the motor, without load torque.
    ///
    /// # Errors
    /// If `inertia` is negative or not finite.
    pub fn new(inertia: f64) -> Result<Self, InvalidValue> {
        check_non_negative("load inertia", ">= 0 kg·m²", inertia)?;
        Ok(Self {
            inertia,
            torque: 0.0,
        })
    }

    /// The same load with a constant load torque `torque` [N·m].
    ///
    /// # Errors
    /// If `torque` is not finite.
    pub fn with_torque(self, torque: f64) -> Result<Self, InvalidValue> {
        crate::error::check_finite("load torque", torque)?;
        Ok(Self { torque, ..self })
    }
}

impl Load for ConstantLoad {
    fn inertia(&self, _theta: f64) -> (f64, f64) {
        (self.inertia, 0.0)
    }
    fn torque(&self, _theta: f64) -> f64 {
        self.torque
    }
    fn is_constant(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_everywhere() {
        let l = ConstantLoad::new(0.01).unwrap().with_torque(1.5).unwrap();
        assert_eq!(l.inertia(-3.0), (0.01, 0.0));
        assert_eq!(l.torque(7.0), 1.5);
        assert!(l.is_constant());
        assert!(ConstantLoad::new(-1.0).is_err());
        assert!(ConstantLoad::new(f64::NAN).is_err());
    }
}

//! The gear between motor and load, its efficiency model, and the load seen through it.

use crate::error::{InvalidValue, check_positive};
use crate::load::Load;

/// A gear of ratio G = motor angle / load angle (G > 1 reduces speed) and efficiency η.
///
/// **Efficiency model.** The gear loses the fraction 1 − η of the power it transmits, in
/// either direction. With T_load the torque the load needs at the load side (its inertia,
/// the velocity term and T_l) and θ̇ the load speed:
/// - *motoring* (T_load θ̇ ≥ 0, power flows to the load): the motor supplies
///   T_load / (G η);
/// - *generating* (T_load θ̇ < 0, the load drives back, e.g. braking or lowering): the motor
///   receives only the fraction η, so it needs η T_load / G.
///
/// At rest (θ̇ = 0, holding) the motoring rule applies, the conservative choice (a gear's
/// static friction may also hold part of the load; that is not counted). The rotor's own
/// inertia torque J_r θ̈_m is on the motor side and passes no gear. The factor w/G
/// ([`Gear::reflection`]) is constant between the switches of the power flow, so the
/// motor torque stays continuous where T_load changes sign and has a kink where θ̇ does.
///
/// ```
/// use ferrocam::sizing::Gear;
/// let gear = Gear::new(5.0, 0.9)?;
/// assert!((gear.reflection(1.0) - 1.0 / 4.5).abs() < 1e-15); // motoring
/// assert!((gear.reflection(-1.0) - 0.18).abs() < 1e-15); // generating
/// # Ok::<(), ferrocam::InvalidValue>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gear {
    /// G = motor angle / load angle, > 0.
    pub ratio: f64,
    /// η, in (0, 1].
    pub efficiency: f64,
}

impl Gear {
    /// Direct drive: G = 1, η = 1.
    pub const DIRECT: Self = Self {
        ratio: 1.0,
        efficiency: 1.0,
    };

    /// A validated gear.
    ///
    /// # Errors
    /// As [`Gear::validate`].
    pub fn new(ratio: f64, efficiency: f64) -> Result<Self, InvalidValue> {
        let gear = Self { ratio, efficiency };
        gear.validate()?;
        Ok(gear)
    }

    /// Checks G > 0 and 0 < η ≤ 1 (finite).
    ///
    /// # Errors
    /// [`InvalidValue`] naming `ratio` or `efficiency`.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_positive("ratio", "> 0", self.ratio)?;
        if !(self.efficiency > 0.0 && self.efficiency <= 1.0) {
            return Err(InvalidValue::new(
                "efficiency",
                "in (0, 1]",
                self.efficiency,
            ));
        }
        Ok(())
    }

    /// The factor w/G that turns a load-side torque into motor torque, for the sign of the
    /// load-side power `power` = T_load θ̇: 1/(G η) motoring (`power` ≥ 0), η/G generating.
    #[must_use]
    pub fn reflection(&self, power: f64) -> f64 {
        if power >= 0.0 {
            1.0 / (self.ratio * self.efficiency)
        } else {
            self.efficiency / self.ratio
        }
    }
}

/// A load-side [`Load`] seen from the motor through a gear of ratio G, with the gear
/// taken as lossless (the [`Load`] trait has no power flow; the torque models of
/// [`crate::torque::TorqueProblem::with_drive`] and [`crate::sizing`] apply the
/// efficiency): at motor angle θ_m = G θ, J = J_l(θ)/G², dJ/dθ_m = J_l'(θ)/G³,
/// T = T_l(θ)/G.
///
/// ```
/// use ferrocam::load::{ConstantLoad, Load};
/// use ferrocam::sizing::Reflected;
/// let motor_side = Reflected::new(ConstantLoad::new(0.08)?.with_torque(2.0)?, 4.0)?;
/// assert!((motor_side.inertia(1.0).0 - 0.005).abs() < 1e-15);
/// assert!((motor_side.torque(1.0) - 0.5).abs() < 1e-15);
/// # Ok::<(), ferrocam::InvalidValue>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflected<L> {
    load: L,
    ratio: f64,
}

impl<L: Load> Reflected<L> {
    /// `load` through a gear of ratio `ratio` G.
    ///
    /// # Errors
    /// If `ratio` is not finite and > 0.
    pub fn new(load: L, ratio: f64) -> Result<Self, InvalidValue> {
        check_positive("ratio", "> 0", ratio)?;
        Ok(Self { load, ratio })
    }
}

impl<L: Load> Load for Reflected<L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        let g = self.ratio;
        let (j, dj) = self.load.inertia(theta / g);
        (j / (g * g), dj / (g * g * g))
    }
    fn torque(&self, theta: f64) -> f64 {
        self.load.torque(theta / self.ratio) / self.ratio
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.load
            .domain()
            .map(|(a, b)| (a * self.ratio, b * self.ratio))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::ConstantLoad;

    #[test]
    fn bad_gears_name_the_key() {
        assert_eq!(Gear::new(0.0, 0.9).unwrap_err().name, "ratio");
        assert_eq!(Gear::new(3.0, 1.2).unwrap_err().name, "efficiency");
        assert_eq!(Gear::new(3.0, 0.0).unwrap_err().name, "efficiency");
        assert_eq!(Gear::new(3.0, f64::NAN).unwrap_err().name, "efficiency");
        assert!(Reflected::new(ConstantLoad::new(1.0).unwrap(), -1.0).is_err());
    }

    #[test]
    fn reflected_slope_matches_finite_differences() {
        let crank = crate::reference::load();
        let g = 3.5;
        let motor_side = Reflected::new(crank, g).unwrap();
        for theta_m in [0.4, 2.0, 7.5] {
            let h = 1e-6;
            let fd =
                (motor_side.inertia(theta_m + h).0 - motor_side.inertia(theta_m - h).0) / (2.0 * h);
            let (j, dj) = motor_side.inertia(theta_m);
            assert!((j - crank.inertia(theta_m / g).0 / (g * g)).abs() < 1e-18);
            // Central difference error ~h² J''' ≈ 1e-12 relative here.
            assert!((dj - fd).abs() < 1e-9 * j, "{dj} vs {fd}");
        }
    }
}

//! The cascade servo controller of Vanbecelaere et al. 2022 (§3.2, Fig. 10, eq. 17):
//! a P position loop around a PI speed loop with anti-windup, speed and torque feedforward
//! from the reference profile and a one-mass load model (eq. 9,
//! [`crate::torque::one_mass_torque`]), and the sinusoidal torque injection
//! T_inj = A sin(2πft) the inertia estimator listens to.
//!
//! Everything here is a real-time block: fixed-size state, `&mut self` per sample, no
//! allocation, no `std`.
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).

mod gains;

pub use gains::ControllerGains;

use crate::error::{InvalidValue, check_non_negative, check_positive};
use crate::estimate::{TrackingWindowError, tracking_window};
use crate::load::Load;
use crate::profile::Kinematics;
use crate::torque::{LoadTorque, one_mass_torque};
use core::f64::consts::PI;

/// What the controller commands in one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Motor torque after saturation at the peak torque [N·m] (includes the injection).
    pub torque: f64,
    /// True if the demand exceeded the peak torque.
    pub saturated: bool,
}

/// The P/PI cascade of eq. (17) with optional speed and torque feedforward.
///
/// Per sample: ω* = K_pp (θ* − θ) [+ θ̇*], e = ω* − θ̇,
/// T = K_ps (e + K_is ∫e dt) [+ T_ff] + T_inj, clamped to ±T_peak. The integral is
/// forward Euler and stops while the output is clamped and e pushes further into the
/// clamp (conditional-integration anti-windup).
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    gains: ControllerGains,
    rotor_inertia: f64,
    peak_torque: f64,
    sample_time: f64,
    integral: f64,
}

impl Controller {
    /// A controller with `gains` for an axis of rotor inertia `rotor_inertia` [kg·m²] (used
    /// by the torque feedforward), peak torque `peak_torque` [N·m] and sample time
    /// `sample_time` \[s\].
    ///
    /// # Errors
    /// [`InvalidValue`] for a bad gain, inertia, peak torque or sample time.
    pub fn new(
        gains: ControllerGains,
        rotor_inertia: f64,
        peak_torque: f64,
        sample_time: f64,
    ) -> Result<Self, InvalidValue> {
        gains.validate()?;
        check_non_negative("rotor_inertia", ">= 0 kg·m²", rotor_inertia)?;
        check_positive("peak_torque", "> 0 N·m", peak_torque)?;
        check_positive("sample_time", "> 0 s", sample_time)?;
        Ok(Self {
            gains,
            rotor_inertia,
            peak_torque,
            sample_time,
            integral: 0.0,
        })
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> &ControllerGains {
        &self.gains
    }

    /// One sample: the torque for measured position `position` \[rad\] and speed `speed`
    /// [rad/s] against `setpoint`. With `feedforward` = `Some((load, target))` the speed
    /// feedforward θ̇* (of `setpoint`) and the one-mass torque feedforward
    /// ([`one_mass_torque`] of `load` at `target`, load torque included) are on; `None`
    /// switches both off.
    /// `target` is normally the reference half a sample ahead, the middle of the interval
    /// over which the drive holds the torque ([`crate::sim::Tick::midpoint`]); `setpoint`
    /// itself lags by t_s/2. `injection` [N·m] is added after the controller (Fig. 10).
    pub fn update<L: Load + ?Sized>(
        &mut self,
        setpoint: &Kinematics,
        position: f64,
        speed: f64,
        feedforward: Option<(&L, &Kinematics)>,
        injection: f64,
    ) -> Command {
        let g = &self.gains;
        let (speed_ff, torque_ff) = match feedforward {
            Some((load, target)) => (
                setpoint.velocity,
                one_mass_torque(load, self.rotor_inertia, target, LoadTorque::Include),
            ),
            None => (0.0, 0.0),
        };
        let speed_error = g.position_gain * (setpoint.position - position) + speed_ff - speed;
        let demand =
            g.speed_gain * (speed_error + g.integral_gain * self.integral) + torque_ff + injection;
        let torque = demand.clamp(-self.peak_torque, self.peak_torque);
        let saturated = torque != demand;
        if !(saturated && speed_error * demand > 0.0) {
            self.integral += speed_error * self.sample_time;
        }
        Command { torque, saturated }
    }

    /// Clears the integral state.
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}

/// The injected torque T_inj = A sin(2π k / N) at sample k since the injection started,
/// i.e. A sin(2πft) with f = 1/(N t_s) exactly periodic on the sample grid (eq. 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Injection {
    amplitude: f64,
    window: u32,
}

impl Injection {
    /// Amplitude `amplitude` A [N·m] at frequency f \[Hz\] on sample time t_s \[s\].
    ///
    /// # Errors
    /// [`TrackingWindowError`] if A < 0, or N = 1/(f t_s) is not an integer ≥ 2.
    pub fn new(
        amplitude: f64,
        frequency: f64,
        sample_time: f64,
    ) -> Result<Self, TrackingWindowError> {
        check_non_negative("amplitude", ">= 0 N·m", amplitude)?;
        let window = tracking_window(frequency, sample_time)?;
        Ok(Self { amplitude, window })
    }

    /// The SDFT window N = 1/(f t_s) \[samples\].
    #[must_use]
    pub fn window(&self) -> u32 {
        self.window
    }

    /// The amplitude A [N·m].
    #[must_use]
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// T_inj at sample `k` counted from the start of the injection [N·m].
    #[must_use]
    pub fn torque(&self, k: u64) -> f64 {
        let n = u64::from(self.window);
        let phase = (k % n) as f64 / n as f64;
        self.amplitude * crate::math::sin(2.0 * PI * phase)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::ConstantLoad;

    fn gains() -> ControllerGains {
        crate::reference::controller()
    }

    #[test]
    fn pi_law_and_feedforward() {
        let mut c = Controller::new(gains(), 0.003, 42.0, 1e-3).unwrap();
        let sp = Kinematics {
            position: 0.1,
            velocity: 2.0,
            acceleration: 100.0,
            jerk: 0.0,
        };
        let load = ConstantLoad::new(0.002).unwrap();
        // First sample: integral is still 0, so T = K_ps (K_pp e_p + θ̇* − θ̇) + J θ̈*.
        let cmd = c.update(&sp, 0.0, 1.0, Some((&load, &sp)), 0.0);
        let expected = 1.1 * (20.0 * 0.1 + 2.0 - 1.0) + 0.005 * 100.0;
        assert!((cmd.torque - expected).abs() < 1e-12);
        // Second sample: the integral holds e·t_s = 3e-3 rad.
        let cmd = c.update(&sp, 0.0, 1.0, None::<(&ConstantLoad, &Kinematics)>, 0.5);
        let expected = 1.1 * (20.0 * 0.1 - 1.0 + 50.0 * 3e-3) + 0.5;
        assert!((cmd.torque - expected).abs() < 1e-12);
    }

    #[test]
    fn saturates_and_does_not_wind_up() {
        let mut c = Controller::new(gains(), 0.003, 5.0, 1e-3).unwrap();
        let sp = Kinematics::rest(10.0);
        for _ in 0..1000 {
            let cmd = c.update(&sp, 0.0, 0.0, None::<(&ConstantLoad, &Kinematics)>, 0.0);
            assert!(cmd.saturated && cmd.torque == 5.0);
        }
        // The integral never grew, so the first unsaturated demand is the plain P part.
        let cmd = c.update(
            &Kinematics::rest(0.0),
            0.0,
            0.1,
            None::<(&ConstantLoad, &Kinematics)>,
            0.0,
        );
        assert!((cmd.torque - (-1.1 * 0.1)).abs() < 1e-12, "{cmd:?}");
    }

    #[test]
    fn injection_is_periodic_on_the_grid() {
        let inj = Injection::new(5.0, 80.0, 0.25e-3).unwrap();
        assert_eq!(inj.window(), 50);
        assert!(inj.torque(0).abs() < 1e-15);
        assert!((inj.torque(12) - 5.0 * (2.0 * PI * 12.0 / 50.0).sin()).abs() < 1e-12);
        assert_eq!(inj.torque(7), inj.torque(7 + 50 * 1000));
        assert!(matches!(
            Injection::new(5.0, 70.0, 0.25e-3),
            Err(TrackingWindowError::NotInteger { .. })
        ));
        assert!(Injection::new(-1.0, 80.0, 0.25e-3).is_err());
        assert!(Controller::new(gains(), 0.003, 42.0, 0.0).is_err());
    }
}

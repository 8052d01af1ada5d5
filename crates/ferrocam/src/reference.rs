//! The built-in reference pick-and-place unit: an offset slider-crank, direct drive, that
//! stands in for the machine of F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere,
//! A. Cuyt, M. Monte, K. Stockman, "On-line motion profile optimization for reciprocating
//! mechanisms", Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! (Vanbecelaere et al. 2022 below). With it, the cheb5 forward movement needs 21.3 N·m RMS
//! and 38.1 N·m peak, as the unit of that work did.

use crate::control::ControllerGains;
use crate::load::{SliderCrank, SliderCrankGeometry};
use crate::machine::{Axis, CycleTimes};
use crate::otg::{VaryingJerkLimits, VaryingLimits};
use crate::sim::{EstimationSettings, MeasurementConfig, SimulationConfig};

/// The reference machine in the closed loop: its axis, cycle and controller, feedforward on,
/// ideal sensors, no estimation.
#[must_use]
pub fn simulation() -> SimulationConfig {
    SimulationConfig {
        axis: axis(),
        cycle: cycle(),
        gains: controller(),
        feedforward: true,
        estimation: None,
        measurement: MeasurementConfig::IDEAL,
    }
}

/// Stroke Δθ from dead centre A to dead centre B: 173.8° \[rad\].
pub const STROKE: f64 = 173.8 * core::f64::consts::PI / 180.0;
/// Crank radius r \[m\].
pub const CRANK_RADIUS: f64 = 0.050;
/// Rod length l \[m\].
pub const ROD_LENGTH: f64 = 0.220;

/// Geometry of the reference slider-crank; the offset e (≈ 0.0482922 m) is derived from
/// the 173.8° stroke.
#[must_use]
pub fn geometry() -> SliderCrankGeometry {
    let offset = SliderCrankGeometry::offset_for_stroke(CRANK_RADIUS, ROD_LENGTH, STROKE)
        .unwrap_or(f64::NAN);
    SliderCrankGeometry {
        crank_radius: CRANK_RADIUS,
        rod_length: ROD_LENGTH,
        rod_com: 0.110,
        rod_mass: 0.300,
        rod_inertia: 0.00121,
        sledge_mass: 2.264,
        crank_inertia: 0.001134,
        offset,
    }
}

/// The reference mechanism, mounted horizontally (no load torque).
#[must_use]
pub fn load() -> SliderCrank {
    // The constants above are valid by construction; the test below proves it.
    match SliderCrank::new(geometry(), [0.0, 0.0]) {
        Ok(crank) => crank,
        Err(_) => unreachable!("the reference geometry is valid"),
    }
}

/// The reference axis: J_r = 3200 kg·mm², 42 N·m peak, t_s = 0.25 ms, k = 4220 N·m/rad,
/// b = 0.4 N·m·s/rad.
#[must_use]
pub fn axis() -> Axis {
    Axis {
        rotor_inertia: 0.0032,
        peak_torque: 42.0,
        sample_time: 0.25e-3,
        stiffness: 4220.0,
        damping: 0.4,
    }
}

/// The reference cycle: t_AB = 73.75 ms, t_B = 93.75 ms, t_BA = 57.5 ms, t_A = 75 ms
/// (300 ms in all) over the 173.8° stroke.
#[must_use]
pub fn cycle() -> CycleTimes {
    CycleTimes {
        stroke: STROKE,
        t_ab: 73.75e-3,
        t_b: 93.75e-3,
        t_ba: 57.5e-3,
        t_a: 75e-3,
    }
}

/// The reference controller (Vanbecelaere et al. 2022, §3.2): K_pp = 20 1/s, K_ps = 1.1 N·m·s/rad,
/// K_is = 50 1/s.
#[must_use]
pub fn controller() -> ControllerGains {
    ControllerGains {
        position_gain: 20.0,
        speed_gain: 1.1,
        integral_gain: 50.0,
    }
}

/// The reference estimation movement (Vanbecelaere et al. 2022, eq. 21): the backward movement of
/// cycle 2 slowed down ×10 with A = 5 N·m injected at f = 80 Hz (N = 50 at 0.25 ms).
/// x_est falls once the tracking error averaged over one injection period is within 3 mrad
/// (0.1 % of the stroke), or 0.5 s after the movement at the latest.
#[must_use]
pub fn estimation() -> EstimationSettings {
    EstimationSettings {
        cycle: 2,
        frequency: 80.0,
        amplitude: 5.0,
        slowdown: 10.0,
        settle_tolerance: 3e-3,
        max_settle_time: 0.5,
    }
}

/// Speed limit of the reference motor for time-optimal planning: 3000 rpm = 100π rad/s.
pub const SPEED_LIMIT: f64 = 100.0 * core::f64::consts::PI;

/// Torque-rate limit of the reference motor: its 42 N·m peak in 2 ms, 21 000 N·m/s.
pub const TORQUE_RATE_LIMIT: f64 = 21_000.0;

/// The reference axis as time-optimal limits without a torque-rate limit: direct drive
/// (G = 1), J_r as the constant inertia, ± the peak torque, ± [`SPEED_LIMIT`].
#[must_use]
pub fn varying_limits() -> VaryingLimits {
    let axis = axis();
    VaryingLimits::symmetric(
        axis.rotor_inertia,
        1.0,
        -axis.peak_torque,
        axis.peak_torque,
        SPEED_LIMIT,
    )
}

/// [`varying_limits`] with the torque-rate limit ± [`TORQUE_RATE_LIMIT`].
#[must_use]
pub fn varying_jerk_limits() -> VaryingJerkLimits {
    VaryingJerkLimits {
        base: varying_limits(),
        torque_rate_min: -TORQUE_RATE_LIMIT,
        torque_rate_max: TORQUE_RATE_LIMIT,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::Load;

    /// The reference unit's inertia figures, specified to 4 significant digits (so ±1e-6
    /// kg·m²).
    #[test]
    fn reproduces_the_spec_inertia_figures() {
        let crank = load();
        let deg = |d: f64| d * core::f64::consts::PI / 180.0;
        assert!((crank.geometry().offset - 0.0482922).abs() < 5e-8);
        assert!((crank.crank_angle_a() - deg(196.5034)).abs() < 1e-6);
        assert!((crank.stroke() - STROKE).abs() < 1e-12);
        for (theta_deg, expected) in [
            (0.0, 0.001384),
            (173.8, 0.001384),
            (40.0, 0.003539),
            (100.0, 0.008823),
            (140.0, 0.004332),
            (96.14, 0.008867),
        ] {
            let j = crank.inertia(deg(theta_deg)).0;
            assert!((j - expected).abs() < 1e-6, "J_l({theta_deg}°) = {j}");
        }
        // The maximum sits at 96.14°: the slope changes sign there.
        assert!(crank.inertia(deg(96.0)).1 > 0.0 && crank.inertia(deg(96.3)).1 < 0.0);
        assert!(axis().validate().is_ok() && cycle().validate().is_ok());
        assert!((cycle().period() - 0.3).abs() < 1e-15);
    }
}

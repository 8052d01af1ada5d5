//! A `#![no_std]` crate that links the ferrocam library with default features off.
//!
//! `cargo check -p nostd-check` fails with E0152 (duplicate lang item `panic_impl`) if
//! anything in the library pulls in `std`, because this crate defines its own panic handler.
#![no_std]

use core::panic::PanicInfo;

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    loop {}
}

/// Touches the real-time API so that it is type-checked in a `no_std` build.
pub fn touch() -> f64 {
    use ferrocam::load::{ConstantLoad, Load};
    let load = ConstantLoad::new(0.001)
        .map(|l| l.inertia(0.0).0)
        .unwrap_or(0.0);
    ferrocam::math::sqrt(load)
}

/// One sample through the on-line inertia estimator (SDFTs, conversion, selection, fit),
/// with its buffers on the stack: no heap, no `std`.
pub fn touch_estimator() -> f64 {
    use ferrocam::estimate::{
        EstimatorConfig, FitConfig, InertiaEstimator, Measurement, RootSelection,
    };
    let config = EstimatorConfig {
        axis: ferrocam::reference::axis(),
        frequency: 80.0,
        stroke: ferrocam::reference::STROKE,
        selection: RootSelection::Lower,
        fit: FitConfig::for_movement(5, 2300.0),
    };
    match InertiaEstimator::<64>::new(&config) {
        Ok(mut estimator) => {
            estimator
                .step(Measurement {
                    position: 0.0,
                    speed: 0.0,
                    torque: 1.0,
                    estimating: true,
                })
                .modulus
        }
        Err(_) => f64::NAN,
    }
}

/// Touches the profile, torque and optimizer API: the PTP cycle is evaluated per sample,
/// the optimizer runs without allocation.
pub fn touch_profiles() -> f64 {
    use ferrocam::profile::{Chebyshev, Direction, PtpCycle};
    use ferrocam::torque::{LoadTorque, TorqueProblem};
    let cycle = ferrocam::reference::cycle();
    let fwd = Chebyshev::cheb5(Direction::Forward);
    let position = PtpCycle::new(fwd, fwd.reversed(), cycle)
        .map(|c| c.at(0.01).kinematics.position)
        .unwrap_or(0.0);
    let load = ferrocam::reference::load();
    let rms = TorqueProblem::for_cycle(
        &load,
        0.0032,
        &cycle,
        Direction::Forward,
        LoadTorque::Neglect,
    )
    .ok()
    .and_then(|p| ferrocam::optimize::optimize(&p, Direction::Forward, 7, &Default::default()).ok())
    .map(|o| o.rms_after)
    .unwrap_or(0.0);
    position + rms
}

/// The delta robot's per-sample blocks (kinematics, inverse dynamics, path coefficients)
/// in a `no_std` build.
pub fn touch_delta() -> f64 {
    use ferrocam::robot::delta::{DeltaRobot, PathPoint, PlateMotion};
    let robot = DeltaRobot::reference();
    let position = [0.1, -0.8, 0.0];
    let torque = robot
        .inverse_dynamics(&PlateMotion {
            position,
            velocity: [1.0, 0.0, 0.0],
            acceleration: [0.0, 5.0, 0.0],
        })
        .map(|d| d.motor_torque[0])
        .unwrap_or(0.0);
    let path = robot
        .path_coefficients(&PathPoint {
            position,
            dp_ds: [1.0, 0.0, 0.0],
            d2p_ds2: [0.0; 3],
        })
        .map(|k| k.b[1])
        .unwrap_or(0.0);
    let back = robot
        .inverse_kinematics(position)
        .and_then(|theta| robot.forward_kinematics(theta))
        .map(|p| p[1])
        .unwrap_or(0.0);
    torque + path + back
}

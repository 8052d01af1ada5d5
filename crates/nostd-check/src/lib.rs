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
    let rms = TorqueProblem::for_cycle(&load, 0.0032, &cycle, Direction::Forward, LoadTorque::Neglect)
        .ok()
        .and_then(|p| {
            ferrocam::optimize::optimize(&p, Direction::Forward, 7, &Default::default()).ok()
        })
        .map(|o| o.rms_after)
        .unwrap_or(0.0);
    position + rms
}

//! The energy-optimal cheb7 profile of the built-in reference mechanism (a slider-crank
//! pick-and-place unit): the free coefficients p6, p7 that minimise the RMS motor torque of
//! the forward movement, against the cheb5 (3-4-5) profile.
//!
//! ```sh
//! cargo run --release -p ferrocam --example optimize_profile
//! ```

use ferrocam::optimize::{OptimizeOptions, optimize};
use ferrocam::profile::Direction;
use ferrocam::torque::{LoadTorque, TorqueProblem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (load, axis, cycle) = (
        ferrocam::reference::load(),
        ferrocam::reference::axis(),
        ferrocam::reference::cycle(),
    );
    let problem = TorqueProblem::for_cycle(
        &load,
        axis.rotor_inertia,
        &cycle,
        Direction::Forward,
        LoadTorque::Neglect,
    )?;
    let best = optimize(&problem, Direction::Forward, 7, &OptimizeOptions::default())?;
    println!(
        "p6..p7 = {:?}\nT_RMS {:.3} -> {:.3} N·m, T_max {:.3} -> {:.3} N·m in {} iterations",
        best.profile.free_coefficients(),
        best.rms_before,
        best.rms_after,
        best.peak_before,
        best.peak_after,
        best.iterations
    );
    Ok(())
}

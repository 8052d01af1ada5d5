//! The on-line inertia estimator on a simulated estimation movement: cycle 2's backward
//! movement of the reference axis is slowed ten times with 5 N·m injected at 80 Hz; the
//! estimator turns the measured speed and torque into a fitted Ĵ_l(θ), compared here with
//! the true load.
//!
//! ```sh
//! cargo run --release -p ferrocam --example estimate_inertia
//! ```

use ferrocam::estimate::{
    EstimatorConfig, FitConfig, InertiaEstimator, Measurement, RootSelection, fit_error,
};
use ferrocam::reference;
use ferrocam::sim::{Simulation, SimulationConfig, TwoMass};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let config = SimulationConfig {
        estimation: Some(reference::estimation()), // cycle 2, 80 Hz, 5 N·m, ×10
        ..reference::simulation()
    };
    let omega = 2.0 * std::f64::consts::PI * 80.0;
    let mut estimator: InertiaEstimator = InertiaEstimator::new(&EstimatorConfig {
        axis: config.axis,
        frequency: 80.0,
        stroke: reference::STROKE,
        selection: RootSelection::for_inertia_range(&config.axis, omega, 0.008867),
        // λ = 1 − 1/N_BA with N_BA = 10 t_BA / t_s samples in the movement.
        fit: FitConfig::for_movement(5, 10.0 * 0.0575 / config.axis.sample_time),
    })?;
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE)?;
    let mut sim = Simulation::cheb5(config, plant, reference::load())?;
    sim.check_run(2)?;
    sim.run_cycles_with(2, |_, s| {
        estimator.step(Measurement {
            position: s.theta_measured,
            speed: s.speed_measured,
            torque: s.torque_measured,
            estimating: s.flags.estimation,
        });
    });
    let fit = estimator.last_load().ok_or("no estimate")?;
    println!("Ĵ_l(φ) = Σ a_i φ^i, a = {:?} kg·m²", fit.coefficients());
    println!(
        "RMS error against the true load: {:.2} % of its mean",
        100.0 * fit_error(&fit, &reference::load(), reference::STROKE)
    );
    Ok(())
}

//! One point-to-point cycle of the reference axis in the closed loop (two-mass plant,
//! cascade controller with feedforward), with the RMS and peak torque and the tracking
//! error of each movement.
//!
//! ```sh
//! cargo run --release -p ferrocam --example simulate_cycle
//! ```

use ferrocam::reference;
use ferrocam::sim::{Simulation, TwoMass, phase_name, summarize};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let config = reference::simulation();
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE)?;
    let mut sim = Simulation::cheb5(config, plant, reference::load())?;
    // Refused before any step if the run would exceed the simulator's budget.
    let trace = sim.run_cycles(1)?;
    for m in summarize(&trace, config.axis.sample_time) {
        println!(
            "{:14} {:6.2} ms: T_RMS {:6.3} N·m, T_max {:6.3} N·m, tracking error <= {:.2} mrad{}",
            phase_name(m.phase),
            m.duration * 1e3,
            m.rms_torque,
            m.max_torque,
            m.max_tracking_error * 1e3,
            if m.saturated_samples > 0 {
                format!(", saturated in {} samples", m.saturated_samples)
            } else {
                String::new()
            }
        );
    }
    Ok(())
}

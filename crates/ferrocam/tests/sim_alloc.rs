//! The per-sample blocks (plant, controller, sequencer, sensors, injection) allocate
//! nothing: a counting global allocator watches `Simulation::step` over whole cycles,
//! including the estimation movement with injection and noisy sensors.

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations_during;
use ferrocam::reference;
use ferrocam::sim::{MeasurementConfig, Simulation, SimulationConfig, TwoMass};

#[test]
fn a_simulation_step_does_not_allocate() {
    let config = SimulationConfig {
        estimation: Some(reference::estimation()),
        measurement: MeasurementConfig::REALISTIC,
        ..reference::simulation()
    };
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE).unwrap();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    let mut injected = 0usize;
    let (count, ()) = allocations_during(|| {
        sim.run_cycles_with(3, |_, s| injected += usize::from(s.flags.estimation))
    });
    assert!(
        injected > 2000,
        "the estimation movement ran ({injected} samples)"
    );
    assert_eq!(count, 0);
}

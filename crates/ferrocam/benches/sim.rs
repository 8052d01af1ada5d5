//! Speed of the closed-loop simulator: the reference axis (`ferrocam::reference`) with the cascade
//! controller and feedforward, 3 cycles of 0.3 s at t_s = 0.25 ms (3600 samples, 0.9 s of
//! machine time). Target: ≥ 500× real time, i.e. ≤ 1.8 ms for the two-mass plant.

use ferrocam::load::SliderCrank;
use ferrocam::profile::Chebyshev;
use ferrocam::reference;
use ferrocam::sim::{OneMass, Plant, Simulation, TwoMass};

fn main() {
    divan::main();
}

fn simulation<P: Plant>(plant: P) -> Simulation<P, SliderCrank, Chebyshev> {
    match Simulation::cheb5(reference::simulation(), plant, reference::load()) {
        Ok(sim) => sim,
        Err(e) => panic!("{e}"),
    }
}

fn run<P: Plant>(mut sim: Simulation<P, SliderCrank, Chebyshev>) -> f64 {
    let mut sum = 0.0;
    sim.run_cycles_with(3, |_, s| sum += s.torque);
    sum
}

/// Two-mass plant (eq. 1, 2 RK4 sub-steps per sample), 3 cycles.
#[divan::bench]
fn two_mass_three_cycles(bencher: divan::Bencher) {
    let axis = reference::axis();
    let template = simulation(TwoMass::new(&axis, reference::load(), reference::STROKE).unwrap());
    bencher.with_inputs(|| template.clone()).bench_values(run);
}

/// One-mass plant (eq. 9), 3 cycles.
#[divan::bench]
fn one_mass_three_cycles(bencher: divan::Bencher) {
    let axis = reference::axis();
    let template = simulation(OneMass::new(&axis, reference::load(), reference::STROKE).unwrap());
    bencher.with_inputs(|| template.clone()).bench_values(run);
}

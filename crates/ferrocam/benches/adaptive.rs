//! Speed of the on-line loop on the reference mechanism (`ferrocam::reference`, noise preset): the whole
//! demo run (6 cycles with the payload change and the re-optimization, 2.66 s of machine
//! time) and the on-line solve alone (both movements, cheb7, on a fitted Ĵ_l), which must
//! fit into the rest time t_A = 75 ms (Vanbecelaere et al. 2022, §4.5).

use ferrocam::estimate::{EstimatorConfig, FitConfig, RootSelection};
use ferrocam::load::{PolynomialLoad, SliderCrank, SliderCrankGeometry};
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::profile::Phase;
use ferrocam::reference;
use ferrocam::sim::{
    AdaptiveRun, AdaptiveSettings, EventTime, MeasurementConfig, Payload, SimulationConfig,
    TwoMass, run_adaptive,
};
use ferrocam::torque::LoadTorque;

fn main() {
    divan::main();
}

fn estimator() -> EstimatorConfig {
    EstimatorConfig {
        axis: reference::axis(),
        frequency: 80.0,
        stroke: reference::STROKE,
        selection: RootSelection::Lower,
        fit: FitConfig::for_movement(5, 2300.0),
    }
}

fn demo_run() -> AdaptiveRun {
    let g = reference::geometry();
    let heavier = SliderCrank::new(
        SliderCrankGeometry {
            sledge_mass: 1.2 * g.sledge_mass,
            ..g
        },
        [0.0, 0.0],
    )
    .unwrap();
    let config = SimulationConfig {
        estimation: Some(reference::estimation()),
        measurement: MeasurementConfig::REALISTIC,
        ..reference::simulation()
    };
    let payload = Payload::new(reference::load(), heavier, 0.0032, reference::STROKE).unwrap();
    let plant = TwoMass::new(&config.axis, payload, reference::STROKE).unwrap();
    let change = EventTime {
        cycle: 4,
        phase: Phase::RestB,
        offset: 0.0,
    };
    run_adaptive(
        config,
        &estimator(),
        plant,
        reference::load(),
        &AdaptiveSettings::reference(6),
        Some(&change),
        &mut || 0.0,
    )
    .unwrap()
}

/// The demo's on-line run: 6 cycles, two estimations, two optimizations.
#[divan::bench(sample_count = 20)]
fn demo_six_cycles() -> usize {
    divan::black_box(demo_run()).trace.len()
}

/// The solve at the fall of x_est: both movements, cheb7 from cheb5, on the first fit.
#[divan::bench]
fn on_line_solve_both_movements(bencher: divan::Bencher) {
    let fit: PolynomialLoad = demo_run().updates[0].fit.unwrap();
    bencher.bench(|| {
        optimize_cycle(
            divan::black_box(&fit),
            0.0032,
            &reference::cycle(),
            7,
            LoadTorque::Include,
            &OptimizeOptions::default(),
        )
        .unwrap()
    });
}

//! Speed of the per-sample inertia estimator (target: ≤ 150 ns median per sample).
//!
//! `cargo bench -p ferrocam --bench estimate`

use divan::{Bencher, black_box};
use ferrocam::estimate::{
    EstimatorConfig, FitConfig, InertiaEstimator, Measurement, RootSelection,
};
use ferrocam::freq::modulus;
use ferrocam::load::Load;
use ferrocam::reference;

fn main() {
    divan::main();
}

const LEN: usize = 4096;

/// An exact two-mass response sweeping the stroke (as in the allocation test).
fn signals(frequency: f64) -> Vec<Measurement> {
    let axis = reference::axis();
    let omega = 2.0 * std::f64::consts::PI * frequency;
    let load = reference::load();
    (0..LEN)
        .map(|n| {
            let x = n as f64 / LEN as f64;
            let theta = reference::STROKE * 0.5 * (1.0 - (2.0 * std::f64::consts::PI * x).cos());
            let m = modulus(
                axis.rotor_inertia,
                load.inertia(theta).0,
                axis.stiffness,
                axis.damping,
                omega,
            );
            let wave = 2.5 * (omega * n as f64 * axis.sample_time).sin();
            Measurement {
                position: theta,
                speed: m * wave,
                torque: wave,
                estimating: true,
            }
        })
        .collect()
}

/// One sample through both sliding DFTs, the conversion, the selection and the fit update,
/// in the steady state of an estimation interval (every sample is fitted or thresholded).
/// Each timing sample averages 1000 consecutive steps (as a controller runs them); left to
/// itself divan times as few as 100, which on a shared VM makes the median wander by 1.5×.
#[divan::bench(args = [(80.0, 5), (160.0, 5), (80.0, 7)], sample_size = 1000)]
fn estimator_step(bencher: Bencher, (frequency, degree): (f64, usize)) {
    let axis = reference::axis();
    let omega = 2.0 * std::f64::consts::PI * frequency;
    let mut estimator: InertiaEstimator = InertiaEstimator::new(&EstimatorConfig {
        axis,
        frequency,
        stroke: reference::STROKE,
        selection: RootSelection::for_inertia_range(&axis, omega, 0.008867),
        fit: FitConfig::for_movement(degree, 2300.0),
    })
    .unwrap();
    let input = signals(frequency);
    for m in &input {
        estimator.step(*m);
    }
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) % LEN;
        estimator.step(black_box(input[i]))
    });
}

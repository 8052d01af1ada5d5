//! The per-sample estimator allocates nothing: 10⁶ samples through both sliding DFTs, the
//! conversion, the switching selection and the fit — including the edges of x_est, where
//! the fit is finished and restarted — under a counting global allocator. (In its own test
//! binary so that the allocator is local to it.)

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations_during;
use ferrocam::estimate::{
    EstimatorConfig, FitConfig, InertiaEstimator, Measurement, RootSelection,
};
use ferrocam::freq::modulus;
use ferrocam::load::Load;
use ferrocam::reference;

#[test]
fn a_million_samples_allocate_nothing() {
    let axis = reference::axis();
    let frequency = 160.0;
    let omega = 2.0 * std::f64::consts::PI * frequency;
    let load = reference::load();
    let mut estimator: InertiaEstimator = InertiaEstimator::new(&EstimatorConfig {
        axis,
        frequency,
        stroke: reference::STROKE,
        selection: RootSelection::for_inertia_range(&axis, omega, 0.008867),
        fit: FitConfig::for_movement(5, 2300.0),
    })
    .unwrap();
    // Synthetic exact two-mass response: torque A sin ωt, speed M(J_l(θ)) A sin ωt (the
    // phase of H does not change |X₁|), θ sweeping the stroke and back every 2400 samples;
    // x_est low for 600 of every 3000 samples.
    let mut fitted = 0usize;
    let mut finished = 0usize;
    let (count, ()) = allocations_during(|| {
        for n in 0..1_000_000u64 {
            let cycle = n % 3000;
            let estimating = cycle < 2400;
            let x = cycle as f64 / 2400.0;
            let theta = reference::STROKE * 0.5 * (1.0 - (2.0 * std::f64::consts::PI * x).cos());
            let jl = load.inertia(theta).0;
            let m = modulus(axis.rotor_inertia, jl, axis.stiffness, axis.damping, omega);
            let wave = 2.5 * (omega * n as f64 * axis.sample_time).sin();
            let e = estimator.step(Measurement {
                position: theta,
                speed: m * wave,
                torque: wave,
                estimating,
            });
            fitted += usize::from(e.fitted);
            finished += usize::from(cycle == 2400 && estimator.last_fit().is_some());
        }
    });
    assert_eq!(count, 0);
    // The loop did the real work: most samples were fitted and every interval finished.
    assert!(fitted > 600_000, "{fitted}");
    assert_eq!(finished, 333);
}

//! Time-optimal trajectories: continuous mode on the random 1-DoF set (and rsruckig on the
//! same set), sampled mode on the 0.05 rad case of A. Bäckström, "Time-Optimal
//! Control by Iterating Forward and Backward in Time", MSc thesis, Lund University, 2014,
//! §4.6, Fig. 4.31.
//!
//! `cargo bench -p ferrocam --bench otg`

use std::cell::Cell;

use divan::{Bencher, black_box};
use ferrocam::otg::{AxisState, ContinuousTrajectory, OtgAxis, OtgTarget, SampledTrajectory};
use rsruckig::prelude::*;

#[path = "../tests/common/otg_cases.rs"]
mod otg_cases;

fn main() {
    divan::main();
}

/// The first 1000 cases of the oracle test's random set (about 10 % of them start with
/// the brake pre-phase).
fn cases() -> Vec<otg_cases::Case> {
    let mut rng = otg_cases::Rng(0x005E_ED0F_0076);
    (0..1000).map(|_| otg_cases::case(&mut rng)).collect()
}

/// One case per iteration, cycling through the set: the median is per 1-DoF case.
#[divan::bench(sample_count = 2000, sample_size = 1)]
fn continuous_random_case(bencher: Bencher) {
    let set = cases();
    let i = Cell::new(0usize);
    bencher.bench_local(|| {
        let c = &set[i.get() % set.len()];
        i.set(i.get() + 1);
        ContinuousTrajectory::new(
            black_box(&c.axis),
            black_box(&c.start),
            black_box(&c.target),
        )
        .map(|t| t.duration())
    });
}

/// rsruckig's `calculate` on the same cases, for comparison.
#[divan::bench(sample_count = 2000, sample_size = 1)]
fn rsruckig_random_case(bencher: Bencher) {
    let set = cases();
    let inputs: Vec<_> = set.iter().map(otg_cases::ruckig_input).collect();
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 1e-3);
    let mut traj = Trajectory::new(None);
    let mut i = 0usize;
    bencher.bench_local(|| {
        let input = &inputs[i % inputs.len()];
        i += 1;
        let _ = otg.calculate(black_box(input), &mut traj);
        traj.get_duration()
    });
}

/// The 0.05 rad rest-to-rest case of Bäckström (2014), Fig. 4.31, in sampled mode (106 samples).
#[divan::bench]
fn sampled_0_05_rad() -> SampledTrajectory {
    let axis = OtgAxis::reference();
    let target = OtgTarget {
        position: 0.05,
        speed: 0.0,
    };
    SampledTrajectory::new(black_box(&axis), &AxisState::default(), black_box(&target)).unwrap()
}

/// The reference mechanism's forward stroke with its varying inertia (no torque-rate limit,
/// ±42 N·m, 314 rad/s): the plan alone, the mechanism built once outside the timing.
#[divan::bench]
fn varying_reference_stroke(bencher: Bencher) {
    let limits = ferrocam::reference::varying_limits();
    let load = ferrocam::reference::load();
    bencher.bench_local(|| {
        ferrocam::otg::rest_to_rest_duration(&load, black_box(&limits), 0.0, load.stroke()).unwrap()
    });
}

/// The same stroke with a torque-rate limit of 21 000 N·m/s (42 N·m in 2 ms).
#[divan::bench]
fn varying_reference_stroke_jerk_limited(bencher: Bencher) {
    let limits = ferrocam::reference::varying_jerk_limits();
    let load = ferrocam::reference::load();
    bencher.bench_local(|| {
        ferrocam::otg::VaryingJerkTrajectory::new(&load, black_box(&limits), 0.0, load.stroke())
            .unwrap()
            .duration()
    });
}

/// The jerk-limited stroke in the sampled mode, h = 0.25 ms (183 samples).
#[divan::bench]
fn varying_reference_stroke_sampled(bencher: Bencher) {
    let limits = ferrocam::reference::varying_jerk_limits();
    let load = ferrocam::reference::load();
    bencher.bench_local(|| {
        ferrocam::otg::VaryingSampledTrajectory::new(
            &load,
            black_box(&limits),
            0.0,
            load.stroke(),
            2.5e-4,
        )
        .unwrap()
        .duration()
    });
}

/// The same stroke without torque-rate limit as a trajectory: planned once, then the
/// state queried on the 0.4 ms grid (`VaryingTrajectory::at`, 110 samples).
#[divan::bench]
fn varying_reference_stroke_trajectory_grid(bencher: Bencher) {
    let limits = ferrocam::reference::varying_limits();
    let load = ferrocam::reference::load();
    let traj = ferrocam::otg::VaryingTrajectory::new(&load, &limits, 0.0, load.stroke()).unwrap();
    let n = (traj.duration() / 4e-4).ceil() as usize;
    bencher.bench_local(|| {
        (0..=n)
            .map(|k| black_box(&traj).at(k as f64 * 4e-4).unwrap().speed)
            .sum::<f64>()
    });
}

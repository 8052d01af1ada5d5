//! Multi-axis synchronisation: 3-DoF time synchronisation of constant-dynamics axes in
//! continuous mode on the random set of the oracle test, and rsruckig on the same cases
//! (`Synchronization::Time`), one case per iteration; and phase synchronisation of three
//! pendulum arms with position-dependent dynamics and no torque-rate limit (the straight
//! line through the path-constrained core).
//!
//! `cargo bench -p ferrocam --bench multi`

use std::cell::Cell;

use divan::{Bencher, black_box};
use ferrocam::load::ConstantLoad;
use ferrocam::otg::{Input, Mode, MultiTrajectory, Sync, plan_multi, plan_multi_into};
use rsruckig::prelude::*;

#[path = "../tests/common/arms.rs"]
mod arms;
#[path = "../tests/common/otg_cases.rs"]
mod otg_cases;

fn main() {
    divan::main();
}

/// The first 1000 3-DoF cases of the oracle test's set.
fn cases() -> Vec<[otg_cases::Case; 3]> {
    otg_cases::time_sync_cases(1000)
}

/// `plan_multi` with `Sync::Time`, one 3-DoF case per iteration.
#[divan::bench(sample_count = 3000, sample_size = 1)]
fn time_sync_3dof(bencher: Bencher) {
    let set: Vec<[Input<ConstantLoad>; 3]> = cases()
        .iter()
        .map(|c| c.each_ref().map(|c| otg_cases::input(c, Mode::Continuous)))
        .collect();
    let i = Cell::new(0usize);
    bencher.bench_local(|| {
        let axes = &set[i.get() % set.len()];
        i.set(i.get() + 1);
        plan_multi(black_box(axes), Sync::Time).map(|m| m.duration())
    });
}

/// `plan_multi_into` with `Sync::Time` into one result kept across the iterations (as
/// rsruckig's `calculate` writes into one trajectory), one 3-DoF case per iteration.
#[divan::bench(sample_count = 3000, sample_size = 1)]
fn time_sync_3dof_into(bencher: Bencher) {
    let set: Vec<[Input<ConstantLoad>; 3]> = cases()
        .iter()
        .map(|c| c.each_ref().map(|c| otg_cases::input(c, Mode::Continuous)))
        .collect();
    let mut out = MultiTrajectory::new();
    let mut i = 0usize;
    bencher.bench_local(|| {
        let axes = &set[i % set.len()];
        i += 1;
        let _ = plan_multi_into(black_box(axes), Sync::Time, &mut out);
        out.duration()
    });
}

/// rsruckig's `calculate` on the same cases.
#[divan::bench(sample_count = 3000, sample_size = 1)]
fn rsruckig_time_sync_3dof(bencher: Bencher) {
    let inputs: Vec<InputParameter<3>> = cases()
        .iter()
        .map(|c| otg_cases::ruckig_input_dofs(c.each_ref(), Synchronization::Time))
        .collect();
    let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 1e-3);
    let mut traj = Trajectory::new(None);
    let mut i = 0usize;
    bencher.bench_local(|| {
        let input = &inputs[i % inputs.len()];
        i += 1;
        let _ = otg.calculate(black_box(input), &mut traj);
        traj.get_duration()
    });
}

/// `plan_multi` with `Sync::Phase` on the three arms of `tests/otg_multi_line.rs`
/// (position-dependent inertia and load torque, no torque-rate limit).
#[divan::bench(sample_count = 300, sample_size = 1)]
fn phase_varying_3axes(bencher: Bencher) {
    let axes = arms::axes(None);
    bencher.bench_local(|| plan_multi(black_box(&axes), Sync::Phase).map(|m| m.duration()));
}

/// The line of `phase_varying_3axes` alone: `otg::path::plan_path` on its joint line,
/// without the axes' own one-axis plans that `plan_multi` adds for `axis_durations`.
#[divan::bench(sample_count = 300, sample_size = 1)]
fn joint_line_varying_3axes(bencher: Bencher) {
    use ferrocam::otg::path::{joint_line, plan_path};
    let axes = arms::axes(None);
    bencher.bench_local(|| {
        let line = joint_line(black_box(&axes)).unwrap();
        plan_path(&line).map(|p| p.duration())
    });
}

//! The delta robot per sample: inverse dynamics (target ≤ 1 µs, for torque feedforward in a
//! 4 kHz loop), inverse and forward kinematics, and the path coefficients of a planner.
//! Each iteration takes the next of 1000 points spread over the reference workspace.
//!
//! `cargo bench -p ferrocam --bench robot`

use std::cell::Cell;

use divan::{Bencher, black_box};
use ferrocam::robot::delta::{DeltaRobot, PathPoint, PlateMotion};

fn main() {
    divan::main();
}

/// 1000 plate motions on a spiral through the workspace (radius up to 0.35 m,
/// y from −0.95 to −0.65 m), with velocities and accelerations of a brisk move.
fn motions() -> Vec<PlateMotion> {
    (0..1000)
        .map(|k| {
            let s = f64::from(k) / 1000.0;
            let a = 40.0 * s;
            PlateMotion {
                position: [0.35 * s * a.cos(), -0.95 + 0.3 * s, 0.35 * s * a.sin()],
                velocity: [2.0 * a.sin(), 0.5, -2.0 * a.cos()],
                acceleration: [30.0 * a.cos(), -10.0, 30.0 * a.sin()],
            }
        })
        .collect()
}

/// Cycles through `items`, one per call.
fn cycle<T: Copy>(items: &[T]) -> impl FnMut() -> T + '_ {
    let i = Cell::new(0usize);
    move || {
        let item = items[i.get() % items.len()];
        i.set(i.get() + 1);
        item
    }
}

#[divan::bench(sample_count = 2000, sample_size = 100)]
fn inverse_dynamics(bencher: Bencher) {
    let robot = DeltaRobot::reference();
    let set = motions();
    let mut next = cycle(&set);
    bencher.bench_local(|| robot.inverse_dynamics(&black_box(next())));
}

#[divan::bench(sample_count = 2000, sample_size = 100)]
fn inverse_kinematics(bencher: Bencher) {
    let robot = DeltaRobot::reference();
    let set = motions();
    let mut next = cycle(&set);
    bencher.bench_local(|| robot.inverse_kinematics(black_box(next().position)));
}

#[divan::bench(sample_count = 2000, sample_size = 100)]
fn forward_kinematics(bencher: Bencher) {
    let robot = DeltaRobot::reference();
    let angles: Vec<_> = motions()
        .iter()
        .map(|m| robot.inverse_kinematics(m.position).unwrap())
        .collect();
    let mut next = cycle(&angles);
    bencher.bench_local(|| robot.forward_kinematics(black_box(next())));
}

#[divan::bench(sample_count = 2000, sample_size = 100)]
fn path_coefficients(bencher: Bencher) {
    let robot = DeltaRobot::reference();
    let points: Vec<_> = motions()
        .iter()
        .map(|m| PathPoint {
            position: m.position,
            dp_ds: m.velocity,
            d2p_ds2: m.acceleration,
        })
        .collect();
    let mut next = cycle(&points);
    bencher.bench_local(|| robot.path_coefficients(&black_box(next())));
}

/// One time-optimal straight-line move of the reference robot, (−0.15, −0.75, 0) →
/// (0.15, −0.75, 0) m, without torque-rate limit (target ≤ 200 µs) …
#[divan::bench(sample_count = 100, sample_size = 1)]
fn line_move(bencher: Bencher) {
    use ferrocam::robot::delta::{LinePath, MoveOptions, plan_move};
    let robot = DeltaRobot::reference();
    let line = LinePath::new([-0.15, -0.75, 0.0], [0.15, -0.75, 0.0]).unwrap();
    bencher.bench_local(|| {
        plan_move(&robot, black_box(&line), &MoveOptions::default())
            .unwrap()
            .duration()
    });
}

/// … and with it (target ≤ 2 ms).
#[divan::bench(sample_count = 50, sample_size = 1)]
fn line_move_rate_limited(bencher: Bencher) {
    use ferrocam::robot::delta::{LinePath, MoveOptions, plan_move};
    let robot = DeltaRobot::reference();
    let line = LinePath::new([-0.15, -0.75, 0.0], [0.15, -0.75, 0.0]).unwrap();
    let options = MoveOptions {
        torque_rate: true,
        ..MoveOptions::default()
    };
    bencher.bench_local(|| {
        plan_move(&robot, black_box(&line), &options)
            .unwrap()
            .duration()
    });
}

/// The path check alone (1025 points of workspace check and holding torques), part of
/// every move above.
#[divan::bench(sample_count = 100, sample_size = 1)]
fn line_path_check(bencher: Bencher) {
    use ferrocam::robot::delta::{LinePath, check_path};
    let robot = DeltaRobot::reference();
    let line = LinePath::new([-0.15, -0.75, 0.0], [0.15, -0.75, 0.0]).unwrap();
    bencher.bench_local(|| check_path(&robot, black_box(&line), 1e-3).unwrap());
}

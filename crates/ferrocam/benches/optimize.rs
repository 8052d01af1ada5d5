//! Speed of the torque objective, the optimizer and profile evaluation on the reference
//! mechanism (`ferrocam::reference`). Run: `cargo bench -p ferrocam --bench optimize`.

use divan::{Bencher, black_box};
use ferrocam::load::{Load, TableLoad, TablePoint};
use ferrocam::optimize::{OptimizeOptions, optimize};
use ferrocam::profile::{Chebyshev, Direction, MotionLaw, PtpCycle};
use ferrocam::reference;
use ferrocam::torque::{LoadTorque, TorqueProblem};

fn main() {
    divan::main();
}

fn forward_problem() -> TorqueProblem {
    TorqueProblem::for_cycle(
        &reference::load(),
        reference::axis().rotor_inertia,
        &reference::cycle(),
        Direction::Forward,
        LoadTorque::Neglect,
    )
    .expect("reference problem")
}

/// The reference mechanism as a load table in 1° steps plus the end point, like
/// `examples/reference-table.csv` (a CAD or multibody export).
fn reference_table() -> TableLoad {
    let crank = reference::load();
    let degrees = reference::STROKE.to_degrees();
    let rows: Vec<TablePoint> = (0..=degrees.floor() as usize)
        .map(|d| d as f64)
        .chain(core::iter::once(degrees))
        .map(|deg| TablePoint {
            theta: deg.to_radians(),
            inertia: crank.inertia(deg.to_radians()).0,
            torque: None,
        })
        .collect();
    TableLoad::new(&rows).expect("table")
}

fn forward_table_problem(table: &TableLoad) -> TorqueProblem {
    TorqueProblem::for_cycle(
        table,
        reference::axis().rotor_inertia,
        &reference::cycle(),
        Direction::Forward,
        LoadTorque::Neglect,
    )
    .expect("table problem")
}

/// One T_RMS + gradient evaluation of a cheb7 profile (the optimizer's inner step).
#[divan::bench]
fn objective_and_gradient_cheb7(bencher: Bencher) {
    let problem = forward_problem();
    let profile = Chebyshev::new(Direction::Forward, &[-0.0013, 0.0104]).expect("profile");
    let mut gradient = [0.0; 2];
    bencher
        .bench_local(|| black_box(&problem).rms_and_gradient(black_box(&profile), &mut gradient));
}

/// Setting up the objective: series of J and dJ/dφ from the slider-crank, rule choice.
#[divan::bench]
fn torque_problem_setup() -> TorqueProblem {
    forward_problem()
}

/// cheb7 forward optimization from cheb5, objective prepared (Vanbecelaere et al. 2022: 70 ms in MATLAB).
#[divan::bench]
fn cheb7_forward_optimization(bencher: Bencher) {
    let problem = forward_problem();
    let options = OptimizeOptions::default();
    bencher.bench_local(|| optimize(black_box(&problem), Direction::Forward, 7, &options));
}

/// cheb7 forward optimization including the objective's set-up from the load model.
#[divan::bench]
fn cheb7_forward_with_setup() {
    let problem = forward_problem();
    black_box(optimize(&problem, Direction::Forward, 7, &OptimizeOptions::default()).ok());
}

/// Setting up the objective from the 1° load table (spline; series to what it resolves).
#[divan::bench]
fn torque_problem_setup_table(bencher: Bencher) {
    let table = reference_table();
    bencher.bench_local(|| forward_table_problem(black_box(&table)));
}

/// cheb7 forward optimization on the 1° load table, objective prepared.
#[divan::bench]
fn cheb7_forward_optimization_table(bencher: Bencher) {
    let problem = forward_table_problem(&reference_table());
    let options = OptimizeOptions::default();
    bencher.bench_local(|| optimize(black_box(&problem), Direction::Forward, 7, &options));
}

/// cheb7 forward optimization on the 1° load table including the objective's set-up.
#[divan::bench]
fn cheb7_forward_with_setup_table(bencher: Bencher) {
    let table = reference_table();
    bencher.bench_local(|| {
        let problem = forward_table_problem(black_box(&table));
        optimize(&problem, Direction::Forward, 7, &OptimizeOptions::default()).ok()
    });
}

/// cheb15 forward optimization from cheb5, objective prepared.
#[divan::bench]
fn cheb15_forward_optimization(bencher: Bencher) {
    let problem = forward_problem();
    let options = OptimizeOptions::default();
    bencher.bench_local(|| optimize(black_box(&problem), Direction::Forward, 15, &options));
}

/// One sample of the PTP cycle with cheb7 profiles (the real-time set-point generator).
#[divan::bench]
fn ptp_cycle_sample(bencher: Bencher) {
    let fwd = Chebyshev::new(Direction::Forward, &[-0.0013, 0.0104]).expect("profile");
    let cycle = PtpCycle::new(fwd, fwd.reversed(), reference::cycle()).expect("cycle");
    let mut t = 0.0;
    bencher.bench_local(|| {
        t += 0.25e-3;
        black_box(cycle.at(black_box(t)))
    });
}

/// φ..φ''' of a degree-31 profile at one point.
#[divan::bench]
fn chebyshev31_evaluate(bencher: Bencher) {
    let free: Vec<f64> = (6..=31).map(|m| 1e-4 / m as f64).collect();
    let profile = Chebyshev::new(Direction::Forward, &free).expect("profile");
    bencher.bench_local(|| black_box(&profile).evaluate(black_box(0.3)));
}

//! The whole `ferrocam size` computation on the reference mechanism with the example motor
//! catalogue (the CLI's `size::compute` minus config parsing and file output): cycle
//! figures of the constrained cheb7 optimum, cheb5 and modified sine, the trade-off
//! (degrees 5, 7, 11; 11 time steps), the RMS-optimal gear ratio and ten motors rated.

use ferrocam::optimize::OptimizeOptions;
use ferrocam::profile::{Chebyshev, ClassicShape, Direction};
use ferrocam::sizing::{
    CatalogueMotor, CycleProblem, Gear, Motor, TorqueSpeedCurve, classic_cycle, cycle_figures,
    optimal_gear_ratio, optimized_cycle, rate_motors, tradeoff,
};
use ferrocam::torque::LoadTorque;

fn main() {
    divan::main();
}

const RPM: f64 = std::f64::consts::PI / 30.0;

/// One catalogue row: name, J_r, peak, rated, rpm, curve points [rpm, N·m].
type Row = (&'static str, f64, f64, f64, f64, [(f64, f64); 3]);

/// examples/motors.toml.
fn catalogue() -> Vec<CatalogueMotor> {
    let rows: [Row; 10] = [
        (
            "servo-1.3",
            0.00017,
            4.8,
            1.3,
            6000.0,
            [(0.0, 4.8), (3000.0, 4.8), (6000.0, 2.6)],
        ),
        (
            "servo-2.4",
            0.00033,
            8.5,
            2.4,
            6000.0,
            [(0.0, 8.5), (3000.0, 8.5), (6000.0, 4.5)],
        ),
        (
            "servo-4.5",
            0.00081,
            15.0,
            4.5,
            4500.0,
            [(0.0, 15.0), (2500.0, 15.0), (4500.0, 9.0)],
        ),
        (
            "servo-7",
            0.0014,
            24.0,
            7.0,
            4500.0,
            [(0.0, 24.0), (2500.0, 24.0), (4500.0, 14.0)],
        ),
        (
            "servo-10",
            0.0021,
            32.0,
            10.0,
            4000.0,
            [(0.0, 32.0), (2200.0, 32.0), (4000.0, 19.0)],
        ),
        (
            "servo-14",
            0.0032,
            42.0,
            14.0,
            3000.0,
            [(0.0, 42.0), (2000.0, 42.0), (3000.0, 30.0)],
        ),
        (
            "servo-20",
            0.0058,
            60.0,
            20.0,
            3000.0,
            [(0.0, 60.0), (2000.0, 60.0), (3000.0, 42.0)],
        ),
        (
            "servo-28",
            0.0095,
            84.0,
            28.0,
            3000.0,
            [(0.0, 84.0), (1800.0, 84.0), (3000.0, 55.0)],
        ),
        (
            "servo-40",
            0.015,
            120.0,
            40.0,
            2500.0,
            [(0.0, 120.0), (1500.0, 120.0), (2500.0, 80.0)],
        ),
        (
            "servo-56",
            0.021,
            170.0,
            56.0,
            2000.0,
            [(0.0, 170.0), (1200.0, 170.0), (2000.0, 115.0)],
        ),
    ];
    rows.iter()
        .map(|&(name, j, peak, rated, rpm, curve)| {
            let points = curve.map(|(n, t)| (n * RPM, t));
            let motor = Motor::new(j, peak, rated, rpm * RPM)
                .unwrap()
                .with_curve(TorqueSpeedCurve::new(&points).unwrap())
                .unwrap();
            CatalogueMotor {
                name: name.to_owned(),
                motor,
            }
        })
        .collect()
}

#[divan::bench(sample_count = 20)]
fn size_reference_with_catalogue(bencher: divan::Bencher) {
    let load = ferrocam::reference::load();
    let times = ferrocam::reference::cycle();
    let motor = Motor::new(0.0032, 42.0, 14.0, ferrocam::reference::SPEED_LIMIT).unwrap();
    let list = catalogue();
    let options = OptimizeOptions::default();
    bencher.bench_local(|| {
        let problem =
            CycleProblem::new(&load, &times, &motor, Gear::DIRECT, LoadTorque::Include).unwrap();
        let optimized = optimized_cycle(&problem, &motor, 7, &options).unwrap();
        let cheb5 = cycle_figures(
            &problem,
            &Chebyshev::cheb5(Direction::Forward),
            &Chebyshev::cheb5(Direction::Backward),
            &motor,
        )
        .unwrap();
        let sine = classic_cycle(&problem, &motor, ClassicShape::ModifiedSine).unwrap();
        let front = tradeoff(
            &load,
            &problem,
            &motor,
            LoadTorque::Include,
            &[5, 7, 11],
            11,
            &options,
        )
        .unwrap();
        let gear = optimal_gear_ratio(&problem, &motor, (0.25, 4.0), 7, &options).unwrap();
        let ratings = rate_motors(&problem, &list, Gear::DIRECT, 7, &options).unwrap();
        divan::black_box((optimized, cheb5, sine, front, gear, ratings))
    });
}

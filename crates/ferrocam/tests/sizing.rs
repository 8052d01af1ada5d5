//! Sizing against independent references: brute-force cycle RMS, a brute-force scan of the
//! constrained cheb7 optimum, closed forms for the shortest cheb5 movement and the
//! inertia-matching gear ratio.

use ferrocam::load::{ConstantLoad, Load, SliderCrank};
use ferrocam::optimize::{
    OptimizeOptions, optimize, optimize_within, shortest_duration, utilisation,
};
use ferrocam::profile::{Chebyshev, Direction, MotionLaw, Phase, PtpCycle};
use ferrocam::reference::{self, STROKE};
use ferrocam::sizing::{
    CycleProblem, Gear, Motor, cycle_figures, optimal_gear_ratio, time_optimal_minimum,
};
use ferrocam::torque::{LoadTorque, TorqueProblem};

/// The reference motor: the reference axis (J_r = 0.0032 kg·m², 42 N·m), 14 N·m
/// rated, 3000 rpm.
fn reference_motor() -> Motor {
    Motor::new(0.0032, 42.0, 14.0, reference::SPEED_LIMIT).unwrap()
}

/// Motor torque straight from the load model, with the gear's efficiency rule: the
/// independent reference for the series model of `TorqueProblem`.
fn motor_torque(load: &impl Load, motor: &Motor, gear: Gear, theta: f64, w: f64, a: f64) -> f64 {
    let (j, dj) = load.inertia(theta);
    let load_side = load.torque(theta) + 0.5 * dj * w * w + j * a;
    let factor = if load_side * w >= 0.0 {
        1.0 / (gear.ratio * gear.efficiency)
    } else {
        gear.efficiency / gear.ratio
    };
    motor.rotor_inertia * gear.ratio * a + factor * load_side
}

#[test]
fn cycle_rms_with_dwells_and_holding_torque_matches_brute_force() {
    // A slider-crank tilted 45° (gravity along and across the guide) through a lossy gear: load torque
    // in the dwells, power flowing both ways.
    let load = SliderCrank::new(reference::geometry(), [-6.94, -6.94]).unwrap();
    let gear = Gear::new(2.5, 0.9).unwrap();
    let motor = Motor::new(0.0006, 20.0, 6.0, 700.0).unwrap();
    let times = reference::cycle();
    let problem = CycleProblem::new(&load, &times, &motor, gear, LoadTorque::Include).unwrap();
    let options = OptimizeOptions::default();
    let forward = optimize(&problem.forward, Direction::Forward, 7, &options)
        .unwrap()
        .profile;
    let backward = optimize(&problem.backward, Direction::Backward, 7, &options)
        .unwrap()
        .profile;
    let figures = cycle_figures(&problem, &forward, &backward, &motor).unwrap();

    // Brute force: the midpoint rule on 200 000 intervals per phase of the cycle, torque
    // from the load model directly (the kinks where the power flow reverses leave an
    // O(h²) error, ~1e-11 relative here).
    let cycle = PtpCycle::new(forward, backward, times).unwrap();
    let edges = [
        0.0,
        times.t_ab,
        times.t_ab + times.t_b,
        times.t_ab + times.t_b + times.t_ba,
        times.period(),
    ];
    let mut sum = 0.0;
    let mut holding_seen = [false; 2];
    for phase in 0..4 {
        let (t0, t1) = (edges[phase], edges[phase + 1]);
        let n = 200_000;
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            let s = cycle.at(t0 + h * (i as f64 + 0.5));
            let k = s.kinematics;
            let t = motor_torque(&load, &motor, gear, k.position, k.velocity, k.acceleration);
            if matches!(s.phase, Phase::RestA | Phase::RestB) {
                holding_seen[usize::from(s.phase == Phase::RestB)] = true;
                assert!(t.abs() > 1e-3, "the dwell must carry a holding torque: {t}");
            }
            sum += t * t * h;
        }
    }
    assert!(holding_seen[0] && holding_seen[1]);
    let brute = (sum / times.period()).sqrt();
    let relative = (figures.rms_torque - brute).abs() / brute;
    println!(
        "cycle RMS {:.12} N·m, brute force {:.12} N·m, relative {:.2e}; holding A {:.4}, B {:.4} N·m",
        figures.rms_torque, brute, relative, figures.holding[0], figures.holding[1]
    );
    assert!(relative < 1e-8, "{relative:e}");
    // Holding torque: T_l/(G η) at both ends.
    let hold_a = load.torque(0.0) / (gear.ratio * gear.efficiency);
    assert!((figures.holding[0] - hold_a).abs() < 1e-12);
}

/// The smallest T_RMS of a cheb7 profile with peak ≤ 42 N·m by a zooming grid scan of
/// (p6, p7): 21 × 21 points, each level half the last's span around its best.
fn brute_force_cheb7(problem: &TorqueProblem, limit: f64, centre: (f64, f64)) -> (f64, f64, f64) {
    let mut best = (f64::INFINITY, centre.0, centre.1);
    let mut span = 0.02;
    for _ in 0..14 {
        let (c6, c7) = (best.1, best.2);
        for i in 0..=20 {
            for j in 0..=20 {
                let p6 = c6 + span * (f64::from(i) / 10.0 - 1.0);
                let p7 = c7 + span * (f64::from(j) / 10.0 - 1.0);
                let law = Chebyshev::new(Direction::Forward, &[p6, p7]).unwrap();
                let f = problem.figures(&law).unwrap();
                if f.peak <= limit && f.rms < best.0 {
                    best = (f.rms, p6, p7);
                }
            }
        }
        span *= 0.5;
    }
    best
}

#[test]
fn constrained_cheb7_meets_the_peak_at_the_smallest_rms() {
    let motor = reference_motor();
    let options = OptimizeOptions::default();
    // 51 ms: the unconstrained cheb7 optimum needs 44 N·m (21.113 N·m at
    // 73.75 ms, × (73.75/51)²); the shortest cheb7 movement is 49.4 ms.
    let problem = TorqueProblem::new(
        &reference::load(),
        0.0032,
        STROKE,
        0.051,
        LoadTorque::Neglect,
    )
    .unwrap();
    let free = optimize(&problem, Direction::Forward, 7, &options).unwrap();
    assert!(free.peak_after > 43.0, "{}", free.peak_after);
    let within = optimize_within(&problem, &motor, Direction::Forward, 7, &options).unwrap();
    assert!(within.constrained);
    let peak = within.figures.peak;
    assert!(peak <= 42.0 * (1.0 + 1e-9), "{peak}");
    assert!(
        peak >= 42.0 * (1.0 - 1e-6),
        "the limit must be active: {peak}"
    );
    let (rms, p6, p7) = brute_force_cheb7(&problem, 42.0, (-0.0014, 0.0104));
    let p = within.profile.free_coefficients();
    println!(
        "51 ms: unconstrained {:.6} N·m RMS / {:.4} N·m peak; constrained {:.9} N·m RMS / {:.12} N·m \
         peak, p = ({:.8}, {:.8}); brute force {rms:.9} N·m at ({p6:.8}, {p7:.8}); cost of the limit {:+.2} %",
        free.rms_after,
        free.peak_after,
        within.figures.rms,
        peak,
        p[0],
        p[1],
        100.0 * (within.figures.rms / free.rms_after - 1.0)
    );
    // The scan's grid is 2.4e-7 wide at the last level: its best feasible point can only
    // be worse than the true constrained optimum, by ≲ 1e-7 relative.
    assert!(
        within.figures.rms <= rms * (1.0 + 1e-9),
        "{} > {rms}",
        within.figures.rms
    );
    assert!(
        within.figures.rms >= rms * (1.0 - 1e-6),
        "{} << {rms}",
        within.figures.rms
    );
    assert!((p[0] - p6).abs() < 1e-5 && (p[1] - p7).abs() < 1e-5);

    // At a generous time the limits are not active: the unconstrained optimum, unchanged.
    let easy = problem.with_duration(reference::cycle().t_ab).unwrap();
    let free = optimize(&easy, Direction::Forward, 7, &options).unwrap();
    let within = optimize_within(&easy, &motor, Direction::Forward, 7, &options).unwrap();
    assert!(!within.constrained);
    assert_eq!(within.profile, free.profile);
    assert_eq!(within.figures.rms, free.rms_after);
}

#[test]
fn shortest_movements_approach_the_time_optimal_minimum() {
    let motor = reference_motor();
    let options = OptimizeOptions::default();
    let load = reference::load();
    let problem = TorqueProblem::new(&load, 0.0032, STROKE, 0.07375, LoadTorque::Neglect).unwrap();
    let minimum = time_optimal_minimum(
        &load,
        STROKE,
        &motor,
        Gear::DIRECT,
        LoadTorque::Neglect,
        Direction::Forward,
    )
    .unwrap();
    // cheb5 in closed form: without load torque the peak scales with 1/T², so
    // T_min = T √(T_max(T)/42) (the speed, 26 % of the limit, does not bind).
    let cheb5 = problem
        .figures(&Chebyshev::cheb5(Direction::Forward))
        .unwrap();
    let closed = 0.07375 * (cheb5.peak / 42.0).sqrt();
    let short5 = shortest_duration(&problem, &motor, Direction::Forward, 5, &options).unwrap();
    assert!(
        (short5.duration / closed - 1.0).abs() < 1e-8,
        "{} vs {closed}",
        short5.duration
    );
    let mut last = short5.duration;
    let mut report = format!(
        "time-optimal {:.6} ms; cheb5 {:.6} ms",
        minimum * 1e3,
        last * 1e3
    );
    for degree in [7, 11, 15] {
        let short =
            shortest_duration(&problem, &motor, Direction::Forward, degree, &options).unwrap();
        // Feasible at its time, and a higher degree (which contains the lower) is not slower.
        let at = problem.with_duration(short.duration).unwrap();
        let u = utilisation(&at, &short.profile, &motor);
        assert!(u.within_limits(), "{u:?}");
        assert!(
            u.worst() > 1.0 - 1e-7,
            "at the shortest time a limit binds: {u:?}"
        );
        assert!(short.duration <= last * (1.0 + 1e-9));
        assert!(short.duration >= minimum);
        report += &format!(
            "; cheb{degree} {:.6} ms ({:+.2} %)",
            short.duration * 1e3,
            100.0 * (short.duration / minimum - 1.0)
        );
        last = short.duration;
    }
    println!("{report}");
}

#[test]
fn gear_ratio_matches_the_inertia_match_closed_form() {
    let motor = reference_motor();
    let options = OptimizeOptions::default();
    let times = reference::cycle();
    let (j_load, j_rotor) = (0.05, motor.rotor_inertia);
    let load = ConstantLoad::new(j_load).unwrap();
    let problem =
        CycleProblem::new(&load, &times, &motor, Gear::DIRECT, LoadTorque::Neglect).unwrap();
    let choice = optimal_gear_ratio(&problem, &motor, (0.5, 20.0), 7, &options).unwrap();
    let closed = (j_load / j_rotor).sqrt();
    println!(
        "constant inertia: G* = {:.9}, closed form {closed:.9}",
        choice.ratio
    );
    assert!(
        (choice.ratio - closed).abs() < 1e-6,
        "{} vs {closed}",
        choice.ratio
    );

    let crank = reference::load();
    let problem =
        CycleProblem::new(&crank, &times, &motor, Gear::DIRECT, LoadTorque::Include).unwrap();
    let choice = optimal_gear_ratio(&problem, &motor, (0.25, 4.0), 7, &options).unwrap();
    println!(
        "reference mechanism: G* = {:.6}, cycle RMS {:.6} N·m against {:.6} N·m direct ({:+.3} %)",
        choice.ratio,
        choice.rms,
        choice.configured_rms,
        100.0 * (choice.rms / choice.configured_rms - 1.0)
    );
    assert!(choice.rms <= choice.configured_rms);
}

#[test]
fn utilisation_finds_the_true_peak() {
    // Against the optimizer's independent true-peak search (TorqueProblem::figures).
    let motor = reference_motor();
    let problem = TorqueProblem::new(
        &reference::load(),
        0.0032,
        STROKE,
        0.06,
        LoadTorque::Neglect,
    )
    .unwrap();
    for law in [
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::new(Direction::Forward, &[-0.0014, 0.0104]).unwrap(),
    ] {
        let u = utilisation(&problem, &law, &motor);
        let peak = problem.figures(&law).unwrap().peak;
        assert!(
            (u.torque * 42.0 - peak).abs() < 1e-9 * peak,
            "{} vs {peak}",
            u.torque * 42.0
        );
        // Peak speed against a fine grid of φ'.
        let grid = (0..=100_000)
            .map(|i| law.evaluate(-1.0 + 2e-5 * f64::from(i)).velocity.abs())
            .fold(0.0, f64::max)
            * STROKE
            / 0.06;
        assert!((u.peak_speed - grid).abs() < 1e-8 * grid);
    }
}

#[test]
fn a_lossless_gear_equals_the_load_reflected_by_hand() {
    // The load-side problem through G (η = 1) against the same load reflected to the motor
    // (J/G², J'/G³, T_l/G over the stroke × G) with direct drive: the same motor torque.
    let load = SliderCrank::new(reference::geometry(), [0.0, -9.81]).unwrap();
    let g = 3.0;
    let gear = Gear::new(g, 1.0).unwrap();
    let geared = TorqueProblem::new(&load, 0.0004, STROKE, 0.07, LoadTorque::Include)
        .unwrap()
        .with_drive(0.0004, gear)
        .unwrap();
    let by_hand = ferrocam::sizing::Reflected::new(load, g).unwrap();
    let direct =
        TorqueProblem::new(&by_hand, 0.0004, STROKE * g, 0.07, LoadTorque::Include).unwrap();
    let law = Chebyshev::new(Direction::Forward, &[-0.0014, 0.0104]).unwrap();
    for i in 0..=40 {
        let x = -1.0 + 0.05 * f64::from(i);
        let (a, b) = (geared.torque_at(&law, x), direct.torque_at(&law, x));
        assert!(
            (a - b).abs() < 1e-10 * (1.0 + b.abs()),
            "x = {x}: {a} vs {b}"
        );
    }
    let (a, b) = (geared.figures(&law).unwrap(), direct.figures(&law).unwrap());
    assert!((a.rms - b.rms).abs() < 1e-10 * b.rms && (a.peak - b.peak).abs() < 1e-9 * b.peak);
    assert!((geared.speed_scale() - direct.speed_scale()).abs() < 1e-12);
}

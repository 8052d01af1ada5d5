//! Time-optimal moves of the delta robot against an independent fine-grid phase plane
//! (tests/common/path_reference.rs), replays of the plans on the true inverse dynamics,
//! the worst-case and joint-line plans, the cycle, and bad inputs.

use ferrocam::otg::path::{PathDynamics, PathRow};
use ferrocam::robot::delta::{
    BlendedPath, DeltaError, DeltaParameters, DeltaRobot, Gate, JointLinePath, LinePath,
    MotorConstraints, MoveOptions, PlanError, PlateMotion, PlatePath, Reach, max_payload,
    plan_cycle, plan_move, worst_case_move,
};
use proptest::prelude::*;

#[path = "common/path_reference.rs"]
mod path_reference;

/// The reference line of the documentation.
const FROM: [f64; 3] = [-0.15, -0.75, 0.0];
const TO: [f64; 3] = [0.15, -0.75, 0.0];

fn rate_limited() -> MoveOptions {
    MoveOptions {
        torque_rate: true,
        ..MoveOptions::default()
    }
}

/// The planned duration against the fine grid (Richardson on 8000 and 16 000 intervals).
fn against_fine_grid<P: PlatePath + Clone>(robot: &DeltaRobot, path: &P) -> (f64, f64) {
    let planned = plan_move(robot, path, &MoveOptions::default()).unwrap();
    let c = MotorConstraints::new(robot, path, false);
    let rows = |s: f64| -> [PathRow; 3] { c.rows(s).unwrap() };
    let (reference, spread) = path_reference::extrapolated(&rows, &c.limits(), c.length(), 8000);
    let d = planned.duration();
    let rel = (d - reference).abs() / reference;
    println!(
        "{d} s, fine grid {reference} s (±{spread:e}), relative {rel:e}; {} nodes, {} evaluations",
        planned.trajectory().node_count(),
        planned.trajectory().evaluations()
    );
    (d, rel)
}

#[test]
fn the_reference_line_matches_the_fine_grid_and_axis_1_binds() {
    let robot = DeltaRobot::reference();
    let line = LinePath::new(FROM, TO).unwrap();
    let (d, rel) = against_fine_grid(&robot, &line);
    assert!(rel < 1e-6, "{rel}");
    // Measured: 0.100208237 s.
    assert!((d - 0.100_208_24).abs() < 1e-7, "{d}");
    let planned = plan_move(&robot, &line, &MoveOptions::default()).unwrap();
    let stretches = planned.stretches();
    for st in &stretches {
        println!("  {st:?}");
    }
    // Motor 1 throughout: its torque limit accelerating, its speed limit, its torque
    // limit braking.
    assert_eq!(stretches.len(), 3);
    assert!(
        stretches
            .iter()
            .all(|s| s.binding.is_some_and(|b| b.constraint == 0))
    );
}

#[test]
fn the_gate_through_its_zero_inertia_points_matches_the_fine_grid() {
    let robot = DeltaRobot::reference();
    let (there, back) = Gate::standard().paths().unwrap();
    for path in [there, back] {
        let (_, rel) = against_fine_grid(&robot, &path);
        assert!(rel < 1e-6, "{rel}");
    }
}

/// Blended three-point paths (waypoints, blend radius \[m\], payload \[kg\]) from a random
/// set, where the MVC changes from a pair of torque limits whose ceiling passes through a
/// pole to a speed limit between two samples of a slide. While that change was taken at
/// the pole, all but the sixth were refused ("the speed² is −0.0052") and the sixth
/// planned 6.7 % too fast (0.19287 s against 0.20679 s).
const BLENDED: [([[f64; 3]; 3], f64, f64); 7] = [
    (
        [
            [
                0.17372927330282045,
                -0.8175016078495501,
                -0.08548674773470194,
            ],
            [
                -0.08005263889413011,
                -0.6622524313900238,
                0.07854823007007428,
            ],
            [
                0.10094995666549511,
                -0.7705093428739274,
                -0.05159720714758004,
            ],
        ],
        0.029482453669403018,
        0.0,
    ),
    (
        [
            [
                -0.15313090645057664,
                -0.877132700590276,
                -0.03583783961431025,
            ],
            [
                0.21597702749939968,
                -0.6848742833331032,
                0.14087563845274065,
            ],
            [
                0.15664207043307177,
                -0.7362177705897468,
                -0.22391863893030817,
            ],
        ],
        0.023372788281678377,
        0.0,
    ),
    (
        [
            [
                0.23788075130536834,
                -0.7987500421976707,
                0.05969717921107748,
            ],
            [
                -0.2260703678837317,
                -0.8990897179486177,
                -0.01960952747921757,
            ],
            [0.12616791097732233, -0.8420342664458333, 0.2434106257206436],
        ],
        0.041059219965688794,
        0.0,
    ),
    (
        [
            [
                -0.19590957037672618,
                -0.8343105848747182,
                -0.22131700825650202,
            ],
            [
                0.13664391179344115,
                -0.6569273320939968,
                -0.00585964902481817,
            ],
            [
                -0.08707624758616261,
                -0.9447738241398194,
                -0.11067404899307137,
            ],
        ],
        0.03490699437796027,
        0.5,
    ),
    (
        [
            [
                -0.04010566013278177,
                -0.7015070336217042,
                -0.10552570978624887,
            ],
            [
                0.19848686566854146,
                -0.9179176149732531,
                0.09998738833414061,
            ],
            [
                -0.1273442423626584,
                -0.9193402669406849,
                -0.12138350624376981,
            ],
        ],
        0.025074058120804432,
        3.0,
    ),
    (
        [
            [0.16904023258852385, -0.762262409082717, -0.0648528501051941],
            [
                -0.07064901851301597,
                -0.8080815995467128,
                0.14391357991669823,
            ],
            [
                -0.0864482036793523,
                -0.6550604141390348,
                -0.06933530301726348,
            ],
        ],
        0.025605250204977077,
        0.5,
    ),
    (
        [
            [
                0.13241429844910557,
                -0.6706272499501514,
                0.20852323663904104,
            ],
            [0.2420352506698455, -0.8006822733518195, 0.08637174168442335],
            [
                -0.2474532645508144,
                -0.789889473037683,
                -0.19415559779188857,
            ],
        ],
        0.025816053872746412,
        0.5,
    ),
];

/// The robot at each of [`BLENDED`]'s payloads and its path.
fn blended() -> impl Iterator<Item = (DeltaRobot, BlendedPath)> {
    BLENDED.into_iter().map(|(waypoints, blend, payload)| {
        let robot = DeltaRobot::new(DeltaParameters {
            payload_mass: payload,
            ..DeltaParameters::reference()
        })
        .unwrap();
        (robot, BlendedPath::new(&waypoints, blend).unwrap())
    })
}

/// Against the fine grid of 64 000 intervals alone: on these paths the grid converges
/// unevenly where the MVC turns sharply (on the first, 0.217251415 s at 16 000 intervals,
/// 0.217251717 s at 64 000, 0.217251748 s at 256 000), so that the extrapolation from
/// 8000 and 16 000 overshoots by 4.6e-6; the 64 000 grid is within 3e-8 of the finest.
#[test]
fn blended_paths_whose_mvc_changes_limit_near_a_pole_match_the_fine_grid() {
    for (robot, path) in blended() {
        let d = plan_move(&robot, &path, &MoveOptions::default())
            .unwrap()
            .duration();
        let c = MotorConstraints::new(&robot, &path, false);
        let rows = |s: f64| -> [PathRow; 3] { c.rows(s).unwrap() };
        let reference = path_reference::duration(&rows, &c.limits(), c.length(), 64_000);
        let rel = (d - reference).abs() / reference;
        println!("{d} s, fine grid {reference} s, relative {rel:e}");
        assert!(rel < 1e-6, "{rel}");
    }
}

/// Replays a plan on the true inverse dynamics at `n` instants: the largest motor torque,
/// speed and torque rate (difference quotient) over their limits.
fn replay<P: PlatePath + Clone>(
    robot: &DeltaRobot,
    path: &P,
    options: &MoveOptions,
    n: usize,
) -> (f64, [f64; 3]) {
    let planned = plan_move(robot, path, options).unwrap();
    let p = robot.parameters();
    let dt = planned.duration() / n as f64;
    let mut worst = [0.0_f64; 3];
    let mut prev: Option<[f64; 3]> = None;
    for i in 0..=n {
        let st = planned.at(i as f64 * dt).unwrap();
        let full = robot
            .inverse_dynamics(&PlateMotion {
                position: st.position,
                velocity: st.velocity,
                acceleration: st.acceleration,
            })
            .unwrap();
        for k in 0..3 {
            let tau = full.motor_torque[k];
            worst[0] = worst[0].max(tau.abs() / p.motor_peak_torque);
            worst[1] = worst[1].max((p.gear * full.omega[k]).abs() / p.motor_max_speed);
            if let Some(prev) = prev {
                worst[2] = worst[2].max((tau - prev[k]).abs() / dt / p.motor_torque_rate);
            }
        }
        prev = Some(full.motor_torque);
    }
    (planned.duration(), worst)
}

#[test]
fn rate_limited_moves_keep_every_limit_on_the_true_dynamics() {
    let robot = DeltaRobot::reference();
    let line = LinePath::new(FROM, TO).unwrap();
    let (there, _) = Gate::standard().paths().unwrap();
    let free = plan_move(&robot, &line, &MoveOptions::default())
        .unwrap()
        .duration();
    let (d, worst) = replay(&robot, &line, &rate_limited(), 20_000);
    println!(
        "line: {d} s ({:+.2} % on {free} s), torque {:.12}, speed {:.12}, rate {:.12}",
        100.0 * (d / free - 1.0),
        worst[0],
        worst[1],
        worst[2]
    );
    assert!(worst.iter().all(|&w| w <= 1.0 + 1e-9), "{worst:?}");
    assert!(d > free && d < 1.05 * free);
    let (d, worst) = replay(&robot, &there, &rate_limited(), 20_000);
    println!(
        "gate: {d} s, torque {:.12}, speed {:.12}, rate {:.12}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w <= 1.0 + 1e-9), "{worst:?}");
    // Without the rate limit the torque jumps: the rate is unbounded, torque and speed
    // are kept to the profile's interpolation (1e-6).
    let (_, worst) = replay(&robot, &line, &MoveOptions::default(), 20_000);
    println!(
        "without rate limit: torque {:.12}, speed {:.12}, rate {:.1}",
        worst[0], worst[1], worst[2]
    );
    assert!(worst[0] <= 1.0 + 1e-5 && worst[1] <= 1.0 + 1e-5 && worst[2] > 10.0);
}

#[test]
fn the_worst_case_plan_is_slower_and_breaks_limits_with_a_rate_limit() {
    let robot = DeltaRobot::reference();
    let line = LinePath::new(FROM, TO).unwrap();
    let free = plan_move(&robot, &line, &MoveOptions::default())
        .unwrap()
        .duration();
    let worst = worst_case_move(&robot, &line, &MoveOptions::default()).unwrap();
    println!("worst case without rate limit: {worst:?}, optimum {free} s");
    assert!(worst.duration > free);
    assert!(worst.torque_ratio <= 1.0 + 1e-9 && worst.speed_ratio <= 1.0);
    let rate = plan_move(&robot, &line, &rate_limited())
        .unwrap()
        .duration();
    let worst = worst_case_move(&robot, &line, &rate_limited()).unwrap();
    println!(
        "worst case with rate limit: {worst:?}, ours {rate} s ({:.1} % shorter)",
        100.0 * (1.0 - rate / worst.duration)
    );
    assert!(worst.duration > rate);
}

#[test]
fn the_joint_line_is_slower_here_and_leaves_the_straight_line() {
    let robot = DeltaRobot::reference();
    let line = LinePath::new(FROM, TO).unwrap();
    let joint = JointLinePath::new(&robot, FROM, TO).unwrap();
    let cartesian = plan_move(&robot, &line, &MoveOptions::default())
        .unwrap()
        .duration();
    let (d, rel) = against_fine_grid(&robot, &joint);
    assert!(rel < 1e-6);
    let mut off = 0.0_f64;
    for i in 0..=1000 {
        let p = joint.point(f64::from(i) / 1000.0).unwrap().position;
        off = off.max(((p[1] - FROM[1]).powi(2) + (p[2] - FROM[2]).powi(2)).sqrt());
    }
    println!(
        "joint line {d} s against the Cartesian line {cartesian} s; the plate leaves the line by up to {:.2} mm",
        1e3 * off
    );
    assert!(off > 1e-3);
}

#[test]
fn the_standard_cycle() {
    let robot = DeltaRobot::reference();
    let gate = Gate::standard();
    let cycle = plan_cycle(&robot, &gate, &MoveOptions::default()).unwrap();
    let empty = DeltaRobot::new(DeltaParameters {
        payload_mass: 0.0,
        ..DeltaParameters::reference()
    })
    .unwrap();
    let light = plan_cycle(&empty, &gate, &MoveOptions::default()).unwrap();
    let m = max_payload(&robot, &gate, &MoveOptions::default()).unwrap();
    println!(
        "cycle {} s at 0.5 kg, {} s at 0 kg; the motors hold up to {m} kg",
        cycle.cycle_time(),
        light.cycle_time()
    );
    assert!(light.cycle_time() < cycle.cycle_time());
    assert!(m > 0.5 && m < 200.0);
    // Just above the largest payload the path check names where the motors give up.
    let heavy = DeltaRobot::new(DeltaParameters {
        payload_mass: m * 1.001,
        ..DeltaParameters::reference()
    })
    .unwrap();
    let err = plan_cycle(&heavy, &gate, &MoveOptions::default()).unwrap_err();
    assert!(matches!(err, PlanError::NotHoldable { .. }), "{err}");
    println!("{err}");
}

#[test]
fn bad_moves_name_the_point_and_the_arm() {
    let robot = DeltaRobot::reference();
    // Out of reach: the error names the end point and the arm.
    let far = LinePath::new(FROM, [0.0, -1.3, 0.0]).unwrap();
    let err = plan_move(&robot, &far, &MoveOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("the end point: arm 1 cannot reach"),
        "{err}"
    );
    // Reachable ends, but the line passes outside the workspace: named by s and position.
    let across = LinePath::new([0.55, -0.75, 0.0], [0.55, -0.75, 0.5]).unwrap();
    let err = plan_move(&robot, &across, &MoveOptions::default())
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(err.contains("at s = ") || err.starts_with("the "), "{err}");
    // Motors too weak for the payload.
    let weak = DeltaRobot::new(DeltaParameters {
        motor_peak_torque: 0.02,
        ..DeltaParameters::reference()
    })
    .unwrap();
    let err = plan_move(
        &weak,
        &LinePath::new(FROM, TO).unwrap(),
        &MoveOptions::default(),
    )
    .unwrap_err();
    println!("{err}");
    assert!(
        matches!(err, PlanError::NotHoldable { arm: 1.., .. }),
        "{err}"
    );
    assert!(LinePath::new(FROM, FROM).is_err());
    assert!(
        BlendedPath::new(&[FROM, TO, FROM], 0.01).is_err(),
        "reversal"
    );
    assert!(
        BlendedPath::new(&[FROM, [0.0, -0.7, 0.0], TO], 0.5).is_err(),
        "blend too long"
    );
}

/// A line whose ends are well inside the workspace but whose middle passes above it, where
/// arm 2 would have to fold (its attachment nearer its axis than |r1 − l2|): the plan and
/// the worst-case plan stop with `OffWorkspace` at the first checked point past the edge,
/// naming s, the plate position there, the arm and why.
#[test]
fn a_path_that_leaves_the_workspace_mid_way_is_named_where() {
    let robot = DeltaRobot::reference();
    let (from, to) = ([-0.4, -0.44, 0.0], [0.2, -0.44, 0.35]);
    for end in [from, to] {
        robot.check_workspace(end, 1e-3).unwrap();
    }
    let line = LinePath::new(from, to).unwrap();
    for rate in [false, true] {
        let options = MoveOptions {
            torque_rate: rate,
            ..MoveOptions::default()
        };
        let err = plan_move(&robot, &line, &options).unwrap_err();
        let text = err.to_string();
        println!("{text}");
        let PlanError::OffWorkspace { s, length, error } = err else {
            panic!("expected OffWorkspace, got {text}");
        };
        assert_eq!(length, line.length());
        // The reach fails from about 35 % of the line (0.695 m) to 65 %; the
        // first of the 65 check points past that edge is named.
        assert!(s > 0.3 * length && s < 0.4 * length, "{s} of {length}");
        let DeltaError::Unreachable {
            arm,
            position,
            reach: Reach::TooNear { distance, limit },
        } = error
        else {
            panic!("expected arm 2 too near its axis, got {error}");
        };
        assert_eq!(arm, 2);
        assert!(distance < limit, "{distance} {limit}");
        let on_line = line.point(s).unwrap().position;
        for k in 0..3 {
            assert!(
                (position[k] - on_line[k]).abs() < 1e-15,
                "{position:?} {on_line:?}"
            );
        }
        assert!(
            text.starts_with("the path leaves the workspace at s = ")
                && text.contains("arm 2 cannot reach the plate position (x, y, z) = ("),
            "{text}"
        );
        let worst = worst_case_move(&robot, &line, &options).unwrap_err();
        assert_eq!(worst.to_string(), text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Random lines, most of them partly outside the workspace: every plan either
    /// succeeds with a finite duration that keeps the torque and speed limits at its
    /// samples, or fails with a typed error — never a panic.
    #[test]
    fn random_lines_plan_or_fail_cleanly(
        a in prop::array::uniform3(-0.7f64..0.7), b in prop::array::uniform3(-0.7f64..0.7),
    ) {
        let robot = DeltaRobot::reference();
        let from = [a[0], -0.95 + 0.4 * a[1], a[2]];
        let to = [b[0], -0.95 + 0.4 * b[1], b[2]];
        let Ok(line) = LinePath::new(from, to) else { return Ok(()) };
        match plan_move(&robot, &line, &MoveOptions::default()) {
            Ok(m) => {
                prop_assert!(m.duration().is_finite() && m.duration() > 0.0);
                let p = robot.parameters();
                for i in 0..=50 {
                    let st = m.at(m.duration() * f64::from(i) / 50.0).unwrap();
                    for k in 0..3 {
                        prop_assert!(st.motor_torque[k].abs() <= p.motor_peak_torque * (1.0 + 1e-6));
                        prop_assert!(st.motor_speed[k].abs() <= p.motor_max_speed * (1.0 + 1e-6));
                    }
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

/// The worst excess of the profile's own interpolant over the path constraints at `n` + 1
/// instants, as fractions of the limits: [torque, speed]. The interpolant's s̈, not the
/// window's that `PlannedMove::at` takes where the profile accelerates or brakes.
fn interpolant_excess<P: PlatePath + Clone>(robot: &DeltaRobot, path: &P, n: usize) -> [f64; 2] {
    let planned = plan_move(robot, path, &MoveOptions::default()).unwrap();
    let c = MotorConstraints::new(robot, path, false);
    let limits = c.limits();
    let mut worst = [f64::NEG_INFINITY; 2];
    for i in 0..=n {
        let p = planned
            .trajectory()
            .at(planned.duration() * i as f64 / n as f64);
        let rows = c.rows(p.s).unwrap();
        for (r, l) in rows.iter().zip(&limits) {
            let torque = r.a * p.s_ddot + r.b * p.s_dot * p.s_dot + r.c;
            let span = l.torque.max - l.torque.min;
            worst[0] = worst[0].max((torque - l.torque.max).max(l.torque.min - torque) / span);
            let speed = r.d * p.s_dot;
            worst[1] = worst[1].max((speed - l.speed.max).max(l.speed.min - speed) / l.speed.max);
        }
    }
    worst
}

/// The profile's own interpolant keeps every motor's speed to 1e-9 and its torque to 1e-3
/// of the torque range (the interpolant's slope between nodes; the trajectory's samples
/// take s̈ from the window there). Before the changes of limit along a slide were located
/// and a corner kept its two slopes, the second line had a motor's speed 8.9e-4 over its
/// limit and the sixth blended path a torque 4945 times the torque range over it.
#[test]
fn the_profiles_own_interpolant_keeps_the_limits() {
    let reference = DeltaRobot::reference();
    let unloaded = DeltaRobot::new(DeltaParameters {
        payload_mass: 0.0,
        ..DeltaParameters::reference()
    })
    .unwrap();
    let lines = [
        (&reference, FROM, TO),
        (
            &unloaded,
            [
                0.115_744_730_775_451_5,
                -0.702_709_701_383_197_8,
                -0.216_004_056_692_424_17,
            ],
            [
                0.105_748_012_222_374_95,
                -0.739_110_882_684_026_1,
                0.079_070_050_833_939_75,
            ],
        ),
    ];
    for (robot, from, to) in lines {
        let excess = interpolant_excess(robot, &LinePath::new(from, to).unwrap(), 100_000);
        println!("line {from:?} → {to:?}: {excess:?}");
        assert!(excess[0] <= 1e-3 && excess[1] <= 1e-9, "{excess:?}");
    }
    for (robot, path) in blended() {
        let excess = interpolant_excess(&robot, &path, 100_000);
        println!("blended: {excess:?}");
        assert!(excess[0] <= 1e-3 && excess[1] <= 1e-9, "{excess:?}");
    }
}
